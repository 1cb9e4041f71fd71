"""
Shared conventions of the subproblems.

* Every axis passes through the origin: callers subtract a point of the axis
  from their points first (the 3R lecture: "let ω be a unit axis through the origin").
* Each subproblem is one compiled scalar kernel, ``*_one``: vectors in as 3-tuples
  of floats, a flat tuple out (its layout in the kernel's docstring).  That kernel
  is the implementation; the public function of the same name without ``_one``
  is a batch: it broadcasts its inputs (:func:`as_batch`) and runs the kernel on
  every row in a ``prange`` loop (:func:`ik_core.numerics.jit.batch_kernel`: on
  numba's threads for long batches, on the calling thread for short ones).
* Batch inputs broadcast over a leading batch dimension: vectors (N, 3) or (3,),
  scalars (N,) or ().  Outputs have the batch dimension N (1 when nothing
  is batched).
* Feasibility is tested with ``PK_TOL`` relative to the problem's length
  scale (the largest input length); clamping (of an ``arccos`` argument, of a
  negative square) happens only inside that tolerance.  Outside it, the
  least-squares (closest) answer is returned and ``exact`` is False.
* A degenerate input never yields NaN: an angle that does not affect the
  result (a point on the axis, coincident axes) is returned as 0 and
  reported in ``free``.  An absent solution is NaN.
* Wrapped angles are in ``(-π, π]`` (:func:`ik_core.geometry.angles.wrap`).
"""

from __future__ import annotations

import math

import numpy as np

from ..numerics.jit import kernel

PK_TOL = 1e-9
# a squared length this close to 0 (relative) is 0: rounding, not geometry.  Taking
# the square root of rounding noise (±1e-16) would put a √ε = 1e-8 error into a
# tangent (double) solution; snapping keeps exact tangencies exact.
SNAP_SQ = 64 * np.finfo(float).eps


@kernel
def sqrt_snapped_one(x_sq, scale_sq):
    """√x for a squared length x; 0 where ``|x| ≤ SNAP_SQ · scale_sq`` or x < 0 (NaN stays NaN)."""
    if abs(x_sq) <= SNAP_SQ * scale_sq or x_sq < 0.0:
        return 0.0
    return math.sqrt(x_sq)


@kernel
def angle_pair(base, phi):
    """
    Return the solutions ``base ± φ`` of ``cos(θ − base) = cos φ``.

    As ``(count, base + φ, base − φ)``.

    Where φ is 0 or π (``|sin φ| < 1e-12``: a tangency, reached by clamping)
    the two coincide: count 1 and the second NaN.
    """
    if abs(math.sin(phi)) >= 1e-12:
        return 2, base + phi, base - phi
    return 1, base + phi, math.nan


def as_batch(*arrays, scalars=0):
    """
    Broadcast vectors (…, 3) and scalars to a common batch size N; returns 2-D / 1-D arrays.

    The last ``scalars`` arguments are scalars (shape () or (N,)), the others
    vectors (shape (3,) or (N, 3)) — said explicitly, because a batch of
    three scalars has the shape of one vector.  The results are C-contiguous
    writable float arrays (copies where a row was repeated), so that a batch
    kernel sees one array type, and is compiled once, whatever the caller passed.
    """
    arrs = [np.asarray(a, dtype=float) for a in arrays]
    first_scalar = len(arrs) - scalars
    n = 1
    for i, a in enumerate(arrs):
        if a.ndim == (1 if i >= first_scalar else 2):
            n = max(n, a.shape[0])
    out = []
    for i, a in enumerate(arrs):
        b = a.reshape(-1) if i >= first_scalar else a.reshape(-1, 3)
        if b.shape[0] != n:
            if b.shape[0] != 1:
                raise ValueError(f'cannot broadcast an input of shape {a.shape} to a batch of {n}')
            b = np.repeat(b, n, axis=0)
        elif not (b.flags.c_contiguous and b.flags.writeable):
            b = b.copy()
        out.append(b)
    return out
