"""
Broadcasting for the numpy faces of the geometry kernels.

A kernel works on one quaternion, dual quaternion or line; its numpy face takes
arrays with any leading dimensions, broadcasts them, runs a row loop over the
kernel and gives the result the broadcast leading shape.
"""

from __future__ import annotations

import numpy as np


def broadcast_rows(*items):
    """
    Broadcast ``(array, trailing shape)`` pairs over their leading dimensions.

    The trailing shape is what one row is: ``(4,)`` for a quaternion, ``(4, 4)`` for
    a transform, ``()`` for a scalar.  Returns ``(lead shape, arrays)``, each array
    C-contiguous, writable float64 of shape ``(M,) + trailing`` (M rows: one
    compiled type of row loop whatever the caller passed).
    """
    arrays = [np.asarray(a, dtype=np.float64) for a, _ in items]
    leads = []
    for a, (_, trailing) in zip(arrays, items):
        k = len(trailing)
        if a.ndim < k or a.shape[a.ndim - k:] != tuple(trailing):
            raise ValueError(f'expected rows of shape {tuple(trailing)}, got shape {a.shape}')
        leads.append(a.shape[: a.ndim - k])
    lead = np.broadcast_shapes(*leads)
    rows = int(np.prod(lead, dtype=np.int64))
    out = []
    for a, (_, trailing) in zip(arrays, items):
        full = np.broadcast_to(a, lead + tuple(trailing))
        out.append(np.require(full, np.float64, ['C', 'W']).reshape((rows,) + tuple(trailing)))
    return lead, out
