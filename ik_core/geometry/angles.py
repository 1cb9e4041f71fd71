"""
Angle wrapping: the one convention of ik_core, ``(-π, π]``.

:func:`wrap` is a scalar kernel (kernels call it); :func:`wrap_angle` applies it to
an array of any shape (NaN stays NaN).
"""

from __future__ import annotations

import math

import numpy as np

from ..numerics.jit import kernel

TWO_PI = 2.0 * math.pi


def _wrap(a):
    """Return the angle a wrapped to (-π, π]: a − 2πk for the integer k that puts it there."""
    if a != a:
        return a  # NaN (an absent candidate) stays NaN, without a floating-point warning
    # [-π, π); np.floor stays a float (math.floor is an int)
    w = a - TWO_PI * np.floor((a + math.pi) / TWO_PI)
    return math.pi if w == -math.pi else w


wrap = kernel(_wrap)


@kernel
def _wrap_all(flat, out):
    for i in range(flat.shape[0]):
        out[i] = wrap(flat[i])


def wrap_angle(q):
    """
    Return :func:`wrap` of every angle of ``q`` (any shape; NaN stays NaN).

    The result is a float array of ``q``'s shape.
    """
    a = np.asarray(q, dtype=np.float64)
    out = np.empty(a.shape)
    _wrap_all(np.ascontiguousarray(a).reshape(-1), out.reshape(-1))
    return out
