"""
Plücker lines and their motion by dual quaternions.

The dual-quaternion paper, eqs. (5), (6), (16).

A line is ``l̂ = (r, m)``: unit direction ``r`` and moment ``m = p × r`` for
any point p of the line (eq. (16)); as a dual quaternion it is the pure
``[r, 0] + ε [m, 0]``.  ``r × m`` is the line's point closest to the origin.
A unit dual quaternion moves it by ``l̂' = q̂ l̂ q̂*`` (eq. (6), the
quaternion conjugate).  Arrays (…, 6) = ``[r, m]``; in kernels a 6-tuple.
"""

from __future__ import annotations

import numpy as np

from ._rows import broadcast_rows
from .dual_quaternions import dq, dq_conj_one, dq_mul_one, pure
from ..numerics.jit import kernel


@kernel
def dq_transform_line_one(q, line):
    """Eq. (6) for one line (6-tuple ``(r, m)``) and dual quaternion (8-tuple): ``q̂ l̂ q̂*``."""
    as_dq = (line[0], line[1], line[2], 0.0, line[3], line[4], line[5], 0.0)
    moved = dq_mul_one(dq_mul_one(q, as_dq), dq_conj_one(q))
    return (moved[0], moved[1], moved[2], moved[4], moved[5], moved[6])


@kernel
def _dq_transform_line_rows(q, line, out):
    for i in range(q.shape[0]):
        qi = (q[i, 0], q[i, 1], q[i, 2], q[i, 3], q[i, 4], q[i, 5], q[i, 6], q[i, 7])
        m = dq_transform_line_one(
            qi, (line[i, 0], line[i, 1], line[i, 2], line[i, 3], line[i, 4], line[i, 5])
        )
        for j in range(6):
            out[i, j] = m[j]


def plucker_line(point, direction):
    """``(r, m)`` of the line through ``point`` along ``direction`` (normalised)."""
    d = np.asarray(direction, dtype=float)
    r = d / np.linalg.norm(d, axis=-1, keepdims=True)
    return np.concatenate([r, np.cross(np.asarray(point, dtype=float), r)], axis=-1)


def line_as_dq(line):
    """Return the pure dual quaternion ``[r, 0] + ε [m, 0]`` of a line."""
    line = np.asarray(line, dtype=float)
    return dq(pure(line[..., :3]), pure(line[..., 3:]))


def dq_transform_line(q, line):
    """Eq. (6): ``l̂' = q̂ l̂ q̂*``; the moved line(s) (…, 6) (:func:`dq_transform_line_one`)."""
    lead, (q, line) = broadcast_rows((q, (8,)), (line, (6,)))
    out = np.empty((q.shape[0], 6))
    _dq_transform_line_rows(q, line, out)
    return out.reshape(lead + (6,))


def line_point(line):
    """Return the line's point closest to the origin, ``r × m``."""
    line = np.asarray(line, dtype=float)
    return np.cross(line[..., :3], line[..., 3:])


def line_distance(l1, l2):
    """
    Return the distance between two lines.

    It is ``|r1·m2 + r2·m1| / |r1 × r2|``, or ``|r × (m1 - m2)|`` if they are parallel.
    """
    r1, m1 = l1[..., :3], l1[..., 3:]
    r2, m2 = l2[..., :3], l2[..., 3:]
    cross = np.linalg.norm(np.cross(r1, r2), axis=-1)
    reciprocal = np.abs(np.sum(r1 * m2, axis=-1) + np.sum(r2 * m1, axis=-1))
    parallel = cross < 1e-12
    with np.errstate(invalid='ignore', divide='ignore'):
        skew = reciprocal / cross
    # parallel (same orientation up to sign): compare moments of equally oriented copies
    sign = np.sign(np.sum(r1 * r2, axis=-1))[..., None]
    par = np.linalg.norm(np.cross(r1, m1 - sign * m2), axis=-1)
    return np.where(parallel, par, skew)


def line_intersection(l1, l2, tol=1e-9):
    """
    Return the intersection point of two lines and whether they meet: ``(P, meets)``.

    Eq. (5) of the paper, ``P = r1 × m1 + ((r2 × m2)·r1) r1``, holds for
    *perpendicular* lines (the X and Z axes of a frame, its use there).  For
    any two non-parallel lines the foot on line 1 is
    ``P = p1 + s r1`` with ``p_i = r_i × m_i``, ``b = r1·r2`` and
    ``s = (p2·r1 + b p1·r2) / (1 - b²)`` (= eq. (5) when b = 0).  ``meets``
    is False when the lines are parallel or pass more than ``tol`` apart;
    ``P`` is then the foot of the common normal on line 1 (NaN if parallel).
    """
    r1, r2 = l1[..., :3], l2[..., :3]
    p1, p2 = line_point(l1), line_point(l2)
    b = np.sum(r1 * r2, axis=-1)
    denom = 1.0 - b * b
    parallel = denom < 1e-18
    with np.errstate(invalid='ignore', divide='ignore'):
        s = (np.sum(p2 * r1, axis=-1) + b * np.sum(p1 * r2, axis=-1)) / denom
    P = p1 + s[..., None] * r1
    P = np.where(parallel[..., None], np.nan, P)
    meets = ~parallel & (line_distance(l1, l2) <= tol)
    return P, meets
