"""Shared conventions of the subproblems.

* Every axis passes through the origin: callers subtract a point of the axis
  from their points first (seed 000: "let ω be a unit axis through the origin").
* Inputs broadcast over a leading batch dimension: vectors (N, 3) or (3,),
  scalars (N,) or ().  Outputs have the batch dimension N (1 when nothing
  is batched).
* Feasibility is tested with ``PK_TOL`` relative to the problem's length
  scale (the largest input length); clamping (of an ``arccos`` argument, of a
  negative square) happens only inside that tolerance.  Outside it, the
  least-squares (closest) answer is returned and ``exact`` is False.
* A degenerate input never yields NaN: an angle that does not affect the
  result (a point on the axis, coincident axes) is returned as 0 and
  reported in ``free``.
"""

import numpy as np

PK_TOL = 1e-9
# a squared length this close to 0 (relative) is 0: rounding, not geometry.  Taking
# the square root of rounding noise (±1e-16) would put a √ε = 1e-8 error into a
# tangent (double) solution; snapping keeps exact tangencies exact.
SNAP_SQ = 64 * np.finfo(float).eps


def sqrt_snapped(x_sq, scale_sq):
    """√x for a squared length, 0 where ``|x| ≤ SNAP_SQ · scale_sq`` or x < 0."""
    return np.where(np.abs(x_sq) <= SNAP_SQ * scale_sq, 0.0, np.sqrt(np.maximum(x_sq, 0.0)))


def as_batch(*arrays, scalars=0):
    """Broadcast vectors (…, 3) and scalars to a common batch size N; returns 2-D / 1-D arrays.

    The last ``scalars`` arguments are scalars (shape () or (N,)), the others
    vectors (shape (3,) or (N, 3)) — said explicitly, because a batch of
    three scalars has the shape of one vector.
    """
    arrs = [np.asarray(a, dtype=float) for a in arrays]
    is_scalar = [i >= len(arrs) - scalars for i in range(len(arrs))]
    n = 1
    for a, sc in zip(arrs, is_scalar):
        if (a.ndim == 2 and not sc) or (a.ndim == 1 and sc):
            n = max(n, a.shape[0])
    out = []
    for a, sc in zip(arrs, is_scalar):
        if sc:
            out.append(np.full(n, float(a)) if a.ndim == 0 else np.broadcast_to(a, (n,)))
        else:
            out.append(np.broadcast_to(a.reshape(-1, 3), (n, 3)))
    return out


def dot(a, b):
    return np.einsum("ij,ij->i", a, b)


def norm(a):
    return np.sqrt(dot(a, a))


def angle_pair(base, phi, ok):
    """The solutions ``base ± φ`` of ``cos(θ - base) = cos φ`` as an (N, 2) array.

    Rows where ``ok`` is False stay NaN; where ``φ`` is 0 or π (the two
    coincide: a tangency, reached by clamping) only the first slot is set.
    """
    theta = np.full((base.shape[0], 2), np.nan)
    theta[ok, 0] = base[ok] + phi[ok]
    two = ok & (np.abs(np.sin(phi)) >= 1e-12)
    theta[two, 1] = base[two] - phi[two]
    return theta
