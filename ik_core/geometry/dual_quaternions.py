"""
Unit dual quaternions for rigid motions.

Chen, Zielinska, Wang and Ge, *Solution of an inverse kinematics problem using dual quaternions*,
Section 2.

Storage: an array (..., 8) = ``[real, dual]``, each half a quaternion stored
**scalar last** ``[x, y, z, w]`` like :mod:`.quaternions` (the paper writes
them scalar first, ``q = (q0, q_V)``).  ``q̂ = q_r + ε q_d`` with ``ε² = 0``.

* Product: ``(a + εb)(c + εd) = ac + ε(ad + bc)``.
* Conjugates: quaternion ``q̂* = q_r* + ε q_d*``; dual ``q̂• = q_r - ε q_d``;
  combined ``q̂⋄ = q_r* - ε q_d*``.
* Norm: ``q̂ q̂* = |q_r|² + ε 2 q_r·q_d`` (a dual number); unit when
  ``|q_r| = 1`` and ``q_r·q_d = 0``.
* Screw (eq. (4)): rotation θ about the line with unit direction r through
  point p (moment ``m = p × r``, eq. (16)) and translation k along it::

      q̂ = [cos(θ/2), sin(θ/2) r] + ε [-(k/2) sin(θ/2), sin(θ/2) m + (k/2) cos(θ/2) r]

* A rigid transform (R, t) is ``q̂ = q_R + ε ½ t q_R`` (eq. (3): translate
  after rotating); points move by ``1 + ε x ↦ q̂ (1 + ε x) q̂⋄``.

The product, the screw, the transform's dual quaternion and the motion of a point are
compiled kernels on one dual quaternion, an 8-tuple ``(real, dual)`` in the storage
order above (``*_one``, for the solvers' kernels); the functions without ``_one`` run
them over arrays.
"""

from __future__ import annotations

import math

import numpy as np

from ._rows import broadcast_rows
from .quaternions import (
    pure_one,
    quat_conjugate,
    quat_from_matrix_one,
    quat_mul_one,
    quat_multiply,
    quat_to_matrix,
)
from ..numerics.jit import kernel


@kernel
def dq_real_one(q):
    """Return the real part of an 8-tuple dual quaternion, a 4-tuple."""
    return (q[0], q[1], q[2], q[3])


@kernel
def dq_dual_one(q):
    """Return the dual part of an 8-tuple dual quaternion, a 4-tuple."""
    return (q[4], q[5], q[6], q[7])


@kernel
def dq_one(r, d):
    """Return the 8-tuple ``r + ε d`` of two 4-tuples."""
    return (r[0], r[1], r[2], r[3], d[0], d[1], d[2], d[3])


@kernel
def dq_mul_one(a, b):
    """``(a_r + ε a_d)(b_r + ε b_d) = a_r b_r + ε(a_r b_d + a_d b_r)`` for 8-tuples."""
    ar, ad, br, bd = dq_real_one(a), dq_dual_one(a), dq_real_one(b), dq_dual_one(b)
    d1, d2 = quat_mul_one(ar, bd), quat_mul_one(ad, br)
    dual = (d1[0] + d2[0], d1[1] + d2[1], d1[2] + d2[2], d1[3] + d2[3])
    return dq_one(quat_mul_one(ar, br), dual)


@kernel
def dq_conj_one(q):
    """Quaternion conjugate ``q̂* = q_r* + ε q_d*`` of an 8-tuple (the inverse of a unit one)."""
    return (-q[0], -q[1], -q[2], q[3], -q[4], -q[5], -q[6], q[7])


@kernel
def dq_combined_conj_one(q):
    """Return the combined conjugate ``q̂⋄ = q_r* - ε q_d*`` of an 8-tuple."""
    return (-q[0], -q[1], -q[2], q[3], q[4], q[5], q[6], -q[7])


@kernel
def dq_from_screw_one(r, p, theta, pitch):
    """Eq. (4) for one angle: θ about the line (unit ``r`` through ``p``), ``pitch·θ`` along it."""
    m = (p[1] * r[2] - p[2] * r[1], p[2] * r[0] - p[0] * r[2], p[0] * r[1] - p[1] * r[0])  # p × r
    k = pitch * theta
    c, s = math.cos(theta / 2.0), math.sin(theta / 2.0)
    h = (k / 2.0) * c
    return (
        s * r[0],
        s * r[1],
        s * r[2],
        c,
        s * m[0] + h * r[0],
        s * m[1] + h * r[1],
        s * m[2] + h * r[2],
        -(k / 2.0) * s,
    )


@kernel
def dq_from_transform_one(T):
    """
    Return the unit dual quaternion ``q_R + ε ½ t q_R`` of a rigid transform ``T``.

    ``T`` is a 4×4 array.
    """
    qr = quat_from_matrix_one(T)
    d = quat_mul_one((T[0, 3], T[1, 3], T[2, 3], 0.0), qr)
    return dq_one(qr, (0.5 * d[0], 0.5 * d[1], 0.5 * d[2], 0.5 * d[3]))


@kernel
def dq_transform_point_one(q, x):
    """Return the point ``x`` (3-tuple) moved by ``q``: the dual part of ``q̂ (1 + ε x) q̂⋄``."""
    point = dq_one((0.0, 0.0, 0.0, 1.0), pure_one(x))
    moved = dq_mul_one(dq_mul_one(q, point), dq_combined_conj_one(q))
    return (moved[4], moved[5], moved[6])


@kernel
def _dq_mul_rows(a, b, out):
    for i in range(a.shape[0]):
        ai = (a[i, 0], a[i, 1], a[i, 2], a[i, 3], a[i, 4], a[i, 5], a[i, 6], a[i, 7])
        bi = (b[i, 0], b[i, 1], b[i, 2], b[i, 3], b[i, 4], b[i, 5], b[i, 6], b[i, 7])
        r = dq_mul_one(ai, bi)
        for j in range(8):
            out[i, j] = r[j]


@kernel
def _dq_from_screw_rows(r, p, theta, pitch, out):
    for i in range(r.shape[0]):
        q = dq_from_screw_one(
            (r[i, 0], r[i, 1], r[i, 2]), (p[i, 0], p[i, 1], p[i, 2]), theta[i], pitch[i]
        )
        for j in range(8):
            out[i, j] = q[j]


@kernel
def _dq_from_transform_rows(T, out):
    for i in range(T.shape[0]):
        q = dq_from_transform_one(T[i])
        for j in range(8):
            out[i, j] = q[j]


@kernel
def _dq_transform_point_rows(q, x, out):
    for i in range(q.shape[0]):
        qi = (q[i, 0], q[i, 1], q[i, 2], q[i, 3], q[i, 4], q[i, 5], q[i, 6], q[i, 7])
        p = dq_transform_point_one(qi, (x[i, 0], x[i, 1], x[i, 2]))
        out[i, 0], out[i, 1], out[i, 2] = p[0], p[1], p[2]


def _halves(q):
    q = np.asarray(q, dtype=float)
    return q[..., :4], q[..., 4:]


def dq(real, dual):
    """Assemble ``real + ε dual`` from two (…, 4) quaternions."""
    return np.concatenate([np.asarray(real, dtype=float), np.asarray(dual, dtype=float)], axis=-1)


def pure(v):
    """Return the pure quaternion ``[v, 0]`` of vector(s) (…, 3)."""
    v = np.asarray(v, dtype=float)
    return np.concatenate([v, np.zeros(v.shape[:-1] + (1,))], axis=-1)


def dq_multiply(a, b):
    """``(a_r + ε a_d)(b_r + ε b_d) = a_r b_r + ε(a_r b_d + a_d b_r)`` (:func:`dq_mul_one`)."""
    lead, (a, b) = broadcast_rows((a, (8,)), (b, (8,)))
    out = np.empty_like(a)
    _dq_mul_rows(a, b, out)
    return out.reshape(lead + (8,))


def dq_conjugate(q):
    """Quaternion conjugate ``q̂* = q_r* + ε q_d*`` (used for lines, eq. (6))."""
    r, d = _halves(q)
    return dq(quat_conjugate(r), quat_conjugate(d))


def dq_dual_conjugate(q):
    """Dual conjugate ``q̂• = q_r - ε q_d``."""
    r, d = _halves(q)
    return dq(r, -d)


def dq_combined_conjugate(q):
    """Return the combined conjugate ``q̂⋄ = q_r* - ε q_d*`` (used for points)."""
    r, d = _halves(q)
    return dq(quat_conjugate(r), -quat_conjugate(d))


def dq_norm(q):
    """
    Return the dual-number norm ``(|q_r|, q_r·q_d / |q_r|)`` of ``q̂``.

    It is ``(1, 0)`` for a unit dual quaternion.
    """
    r, d = _halves(q)
    n = np.linalg.norm(r, axis=-1)
    return n, np.sum(r * d, axis=-1) / n


def dq_from_screw(direction, point, theta, pitch=0.0):
    """
    Eq. (4): rotation θ about the line (unit ``direction`` through ``point``).

    The screw also translates by ``pitch·θ`` along the line.

    ``theta`` may be an array; the result has its shape plus (8,) (:func:`dq_from_screw_one`
    on every row; direction, point and pitch broadcast with it).
    """
    lead, (r, p, theta, pitch) = broadcast_rows(
        (direction, (3,)), (point, (3,)), (theta, ()), (pitch, ())
    )
    out = np.empty((r.shape[0], 8))
    _dq_from_screw_rows(r, p, theta, pitch, out)
    return out.reshape(lead + (8,))


def dq_from_transform(T):
    """Return the unit dual quaternions ``q_R + ε ½ t q_R`` of rigid transforms (…, 4, 4)."""
    lead, (T,) = broadcast_rows((T, (4, 4)))
    out = np.empty((T.shape[0], 8))
    _dq_from_transform_rows(T, out)
    return out.reshape(lead + (8,))


def dq_to_transform(q):
    """Return the 4×4 transform of a unit dual quaternion: ``R(q_r)``, ``t = 2 q_d q_r*``."""
    r, d = _halves(q)
    T = np.zeros(np.shape(r)[:-1] + (4, 4))
    T[..., :3, :3] = quat_to_matrix(r)
    T[..., :3, 3] = 2.0 * quat_multiply(d, quat_conjugate(r))[..., :3]
    T[..., 3, 3] = 1.0
    return T


def dq_transform_point(q, x):
    """Move point(s) ``x`` (…, 3): the dual part of ``q̂ (1 + ε x) q̂⋄`` (``*_one`` kernel)."""
    lead, (q, x) = broadcast_rows((q, (8,)), (x, (3,)))
    out = np.empty((q.shape[0], 3))
    _dq_transform_point_rows(q, x, out)
    return out.reshape(lead + (3,))
