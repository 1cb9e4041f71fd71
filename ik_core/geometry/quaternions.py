"""
Unit quaternions for rotations, and SLERP (the robotics cheat sheet, "Quaternions").

Storage order is **scalar last**, ``q = [x, y, z, w] = [k sin(θ/2), cos(θ/2)]``
as in the robotics cheat sheet and in ``geometry_msgs/Quaternion``.  ``q`` and ``-q`` are the
same rotation.  Products follow Hamilton's rule ``i² = j² = k² = ijk = -1``,
so ``quat_to_matrix(quat_multiply(p, q)) == quat_to_matrix(p) @ quat_to_matrix(q)``.
All functions broadcast over leading dimensions.

The product and the matrix-to-quaternion conversion are compiled kernels on one
quaternion, a 4-tuple ``(x, y, z, w)`` (:func:`quat_mul_one`, :func:`quat_from_matrix_one`,
for the solvers' kernels); :func:`quat_multiply` and :func:`quat_from_matrix` run them
over arrays.
"""

from __future__ import annotations

import math

import numpy as np

from ._rows import broadcast_rows
from ..numerics.jit import kernel


@kernel
def pure_one(v):
    """Return the pure quaternion ``(v, 0)`` of a 3-vector."""
    return (v[0], v[1], v[2], 0.0)


@kernel
def quat_mul_one(p, q):
    """
    Hamilton product ``p q`` of two 4-tuples (scalar last).

    ``(p_w q_v + q_w p_v + p_v × q_v, p_w q_w − p_v·q_v)``.
    """
    px, py, pz, pw = p[0], p[1], p[2], p[3]
    qx, qy, qz, qw = q[0], q[1], q[2], q[3]
    return (
        pw * qx + qw * px + (py * qz - pz * qy),
        pw * qy + qw * py + (pz * qx - px * qz),
        pw * qz + qw * pz + (px * qy - py * qx),
        pw * qw - (px * qx + py * qy + pz * qz),
    )


@kernel
def _quat_mul_rows(p, q, out):
    for i in range(p.shape[0]):
        pi, qi = (p[i, 0], p[i, 1], p[i, 2], p[i, 3]), (q[i, 0], q[i, 1], q[i, 2], q[i, 3])
        r = quat_mul_one(pi, qi)
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = r[0], r[1], r[2], r[3]


def quat_multiply(p, q):
    """Hamilton product ``p q`` (scalar-last storage): :func:`quat_mul_one` on every row."""
    lead, (p, q) = broadcast_rows((p, (4,)), (q, (4,)))
    out = np.empty_like(p)
    _quat_mul_rows(p, q, out)
    return out.reshape(lead + (4,))


def quat_conjugate(q):
    """``q* = [-x, -y, -z, w]``; the inverse of a unit quaternion."""
    q = np.asarray(q, dtype=float)
    return np.concatenate([-q[..., :3], q[..., 3:]], axis=-1)


def quat_from_axis_angle(axis, theta):
    """``[k sin(θ/2), cos(θ/2)]`` for a unit axis ``k``."""
    k = np.asarray(axis, dtype=float)
    half = 0.5 * np.asarray(theta, dtype=float)[..., None]
    return np.concatenate([k * np.sin(half), np.cos(half)], axis=-1)


def quat_to_matrix(q):
    """
    Rotation matrix of a unit quaternion.

    The robotics cheat sheet's matrix in q1..q4 = x, y, z, w.
    """
    q = np.asarray(q, dtype=float)
    x, y, z, w = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    R = np.empty(q.shape[:-1] + (3, 3))
    R[..., 0, 0] = 1 - 2 * (y * y + z * z)
    R[..., 0, 1] = 2 * (x * y - z * w)
    R[..., 0, 2] = 2 * (x * z + y * w)
    R[..., 1, 0] = 2 * (x * y + z * w)
    R[..., 1, 1] = 1 - 2 * (x * x + z * z)
    R[..., 1, 2] = 2 * (y * z - x * w)
    R[..., 2, 0] = 2 * (x * z - y * w)
    R[..., 2, 1] = 2 * (y * z + x * w)
    R[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return R


@kernel
def quat_from_matrix_one(R):
    """
    Return the unit quaternion ``(x, y, z, w)``, ``w >= 0``, of the rotation block of ``R``.

    ``R`` is 3×3 or 4×4.

    Shepperd's method: of the four candidate formulas the one with the largest
    pivot (``1 + tr R`` or ``1 + 2 r_ii - tr R``; the first on ties) is used, so the
    result is accurate for every rotation including 180° ones.
    """
    tr = R[0, 0] + R[1, 1] + R[2, 2]
    k, best = 0, tr
    for i in range(3):
        if R[i, i] > best:
            k, best = i + 1, R[i, i]
    if k == 0:
        s = 2.0 * math.sqrt(max(1.0 + tr, 0.0))
        x, y, z = (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s
        w = 0.25 * s
    else:
        i = k - 1
        j, m = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * math.sqrt(max(1.0 + R[i, i] - R[j, j] - R[m, m], 0.0))
        a, b, c = 0.25 * s, (R[j, i] + R[i, j]) / s, (R[m, i] + R[i, m]) / s  # components i, j, m
        w = (R[m, j] - R[j, m]) / s
        if i == 0:
            x, y, z = a, b, c
        elif i == 1:
            x, y, z = c, a, b
        else:
            x, y, z = b, c, a
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if w < 0.0:
        n = -n
    return (x / n, y / n, z / n, w / n)


@kernel
def _quat_from_matrix_rows(R, out):
    for i in range(R.shape[0]):
        q = quat_from_matrix_one(R[i])
        out[i, 0], out[i, 1], out[i, 2], out[i, 3] = q[0], q[1], q[2], q[3]


def quat_from_matrix(R):
    """
    Return the unit quaternions (…, 4), ``w >= 0``, of rotations (…, 3, 3).

    Each is computed by Shepperd's method, as in :func:`quat_from_matrix_one`.
    """
    lead, (R,) = broadcast_rows((R, (3, 3)))
    out = np.empty((R.shape[0], 4))
    _quat_from_matrix_rows(R, out)
    return out.reshape(lead + (4,))


ZERO_QUATERNION = 'zero quaternion (x, y, z, w all 0): it names no rotation'


def quat_unit(q):
    """
    Return the unit quaternions of ``q`` (..., 4), and why any of them has none.

    Each quaternion is divided by its largest absolute component before its
    norm is taken, so that no square overflows (norm 1e200) or underflows
    (norm 1e-200, or subnormal components): any finite quaternion other
    than zero has a unit quaternion.

    Returns
    -------
    unit : ndarray (..., 4)
        The unit quaternions; NaN where there is none.
    reasons : list of str
        One per quaternion (in C order of the leading axes): ``''``, or
        ``'not finite: [...]'``, or :data:`ZERO_QUATERNION`.

    """
    q = np.asarray(q, dtype=float)
    flat = q.reshape(-1, 4)
    finite = np.all(np.isfinite(flat), axis=1)
    with np.errstate(invalid='ignore'):
        scale = np.max(np.abs(flat), axis=1)
    ok = finite & (scale > 0.0)
    u = np.full(flat.shape, np.nan)
    scaled = flat[ok] / scale[ok, None]
    u[ok] = scaled / np.linalg.norm(scaled, axis=1)[:, None]
    reasons = [''] * flat.shape[0]
    for i in np.flatnonzero(~ok).tolist():
        reasons[i] = ZERO_QUATERNION if finite[i] else f'quaternion not finite: {flat[i].tolist()}'
    return u.reshape(q.shape), reasons


def quat_normalize(q):
    """
    Return the unit quaternion(s) of ``q`` (..., 4).

    Without overflow or underflow (see :func:`quat_unit`).

    Raises ``ValueError`` naming the first quaternion (``#i`` in a stack)
    that is zero or not finite.
    """
    u, reasons = quat_unit(q)
    bad = next((i for i, r in enumerate(reasons) if r), None)
    if bad is not None:
        raise ValueError(f'quaternion #{bad}: {reasons[bad]}' if np.ndim(q) > 1 else reasons[bad])
    return u


def quat_rotate(q, v):
    """
    Rotate vector(s) ``v`` by unit quaternion ``q``: ``q [v, 0] q*``.

    The robotics cheat sheet.
    """
    q = np.asarray(q, dtype=float)
    v = np.asarray(v, dtype=float)
    qv, w = q[..., :3], q[..., 3:]
    t = 2.0 * np.cross(qv, v)
    return v + w * t + np.cross(qv, t)


def quat_slerp(q1, q2, mu, parallel_tol=1e-9):
    """
    Spherical linear interpolation (the robotics cheat sheet).

    ::

        Slerp(q1, q2; μ) = sin((1-μ)θ)/sin θ · q1 + sin(μθ)/sin θ · q2,  cos θ = q1·q2

    ``μ = 0`` gives ``q1`` and ``μ = 1`` gives ``q2`` (note that the robotics cheat sheet's
    translation line ``μ t1 + (1-μ) t2`` runs the other way; this module
    uses one direction for both).  Special cases:

    * antipodal hemisphere (``q1·q2 < 0``): ``q2`` is negated, so the path
      is the short one (``q`` and ``-q`` are the same rotation); exactly
      antipodal inputs are therefore the same rotation and interpolate
      to a constant;
    * near-parallel (``1 - |q1·q2| < parallel_tol``): ``sin θ → 0``, the
      normalised linear interpolation is used instead.

    ``mu`` may be an array; the result then has shape ``mu.shape + (4,)``.
    """
    q1 = np.asarray(q1, dtype=float)
    q2 = np.asarray(q2, dtype=float)
    q1 = q1 / np.linalg.norm(q1)
    q2 = q2 / np.linalg.norm(q2)
    dot = float(q1 @ q2)
    if dot < 0.0:
        q2, dot = -q2, -dot
    mu = np.asarray(mu, dtype=float)[..., None]
    if 1.0 - dot < parallel_tol:
        q = (1.0 - mu) * q1 + mu * q2
        return q / np.linalg.norm(q, axis=-1, keepdims=True)
    theta = np.arccos(min(dot, 1.0))
    s = np.sin(theta)
    return (np.sin((1.0 - mu) * theta) / s) * q1 + (np.sin(mu * theta) / s) * q2
