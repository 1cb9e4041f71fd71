"""
Compiled conversions of the short arms' targets: canonical targets and branch offsets.

The conventions are :mod:`ik_core.short_arms`'s (base frame, radians; ``n`` the direction of
the parallel axes, ``R0`` and ``p0`` the home tool orientation and point, ``k1`` joint 1's
axis, ``R(k, θ)`` a right-handed rotation about k).  One target per kernel call; the
``*_rows`` loops run it over a batch.

* :func:`canonical_target_one` — the target the family's kernel and FK check take: the
  given point projected onto the plane the tool point moves in (planar arms), and a rotation
  the arm can take whose controlled angle is the given one (the 3R planar arm's tool angle,
  the 4-joint arm's pitch); the 5-joint arm takes the pose as it is.
* :func:`offset_one` — how far a branch's FK is from the given target: the position error
  (m) and the rotation angle (rad; 0 for a point).
"""

from __future__ import annotations

import math

from ..geometry.vec3 import cross, dot, norm, rotate, sub
from ..model.poe_kernel import poe_frame, rotation_error
from ..numerics.jit import batch_kernel, inline_kernel, kernel, prange

# the families' codes in these kernels (short_arms.FAMILY_CODES maps the family names)
PLANAR_2R_CODE, PLANAR_3R_CODE, YAW_PITCH_4_CODE, YAW_PITCH_5_CODE = 0, 1, 2, 3
# below this length the 4-joint arm's attitude has no pitch (its base axis along the pitch axis)
PITCH_UNDEFINED = 1e-9


@kernel
def _write_pose(n, phi, R0, p, out):
    """``out`` (4, 4) = [R(n, φ) R0, p; 0 0 0 1]."""
    for c in range(3):
        col = rotate(n, phi, (R0[0, c], R0[1, c], R0[2, c]))
        out[0, c], out[1, c], out[2, c] = col
        out[3, c] = 0.0
    out[0, 3], out[1, 3], out[2, 3] = p
    out[3, 3] = 1.0


@inline_kernel
def _rotation_product(A, B, r, c):
    """Entry (r, c) of A Bᵀ for (3, 3) arrays."""
    return A[r, 0] * B[c, 0] + A[r, 1] * B[c, 1] + A[r, 2] * B[c, 2]


@kernel
def canonical_target_one(family, n, R0, p0, k1, position, rotation, out):
    """
    Write the canonical target of one given target into ``out`` (4, 4) (module doc).

    ``family`` a ``*_CODE``; ``n``, ``k1`` (3,) unit axes; ``R0`` (3, 3), ``p0`` (3,) the home
    tool orientation and point; ``position`` (3,) and ``rotation`` (3, 3) the given target
    (a point: ``rotation`` is not read, the 2R arm only).  For the 2R arm only ``out``'s
    translation is the target (a point).  Returns False (and ``out`` NaN) when the 4-joint
    arm's pitch is undefined: the given attitude's base axis along the pitch axis.
    """
    nn = (n[0], n[1], n[2])
    p = (position[0], position[1], position[2])
    if family == PLANAR_2R_CODE or family == PLANAR_3R_CODE:
        h = (p[0] - p0[0]) * nn[0] + (p[1] - p0[1]) * nn[1] + (p[2] - p0[2]) * nn[2]
        p = (p[0] - h * nn[0], p[1] - h * nn[1], p[2] - h * nn[2])  # onto the tool point's plane
    if family == PLANAR_2R_CODE:
        _write_pose(nn, 0.0, R0, p, out)
        return True
    if family == YAW_PITCH_5_CODE:
        for r in range(3):
            for c in range(3):
                out[r, c] = rotation[r, c]
            out[3, r] = 0.0
        out[0, 3], out[1, 3], out[2, 3] = p
        out[3, 3] = 1.0
        return True
    if family == PLANAR_3R_CODE:
        # M = Rg R0ᵀ; the rotation about n closest to M: atan2(vee(M)·n, tr M - nᵀ M n)
        nMn = 0.0
        for r in range(3):
            for c in range(3):
                nMn += nn[r] * _rotation_product(rotation, R0, r, c) * nn[c]
        v = (
            _rotation_product(rotation, R0, 2, 1) - _rotation_product(rotation, R0, 1, 2),
            _rotation_product(rotation, R0, 0, 2) - _rotation_product(rotation, R0, 2, 0),
            _rotation_product(rotation, R0, 1, 0) - _rotation_product(rotation, R0, 0, 1),
        )
        trace = (
            _rotation_product(rotation, R0, 0, 0)
            + _rotation_product(rotation, R0, 1, 1)
            + _rotation_product(rotation, R0, 2, 2)
        )
        phi = math.atan2(dot(v, nn), trace - nMn)
        _write_pose(nn, phi, R0, p, out)
        return True
    # the 4-joint arm: the attitude at home, R0 Rgᵀ k1, its part the pitch axes turn, its angle
    k = (k1[0], k1[1], k1[2])
    g = (
        rotation[0, 0] * k[0] + rotation[1, 0] * k[1] + rotation[2, 0] * k[2],
        rotation[0, 1] * k[0] + rotation[1, 1] * k[1] + rotation[2, 1] * k[2],
        rotation[0, 2] * k[0] + rotation[1, 2] * k[1] + rotation[2, 2] * k[2],
    )  # Rgᵀ k1
    v = (
        R0[0, 0] * g[0] + R0[0, 1] * g[1] + R0[0, 2] * g[2],
        R0[1, 0] * g[0] + R0[1, 1] * g[1] + R0[1, 2] * g[2],
        R0[2, 0] * g[0] + R0[2, 1] * g[1] + R0[2, 2] * g[2],
    )
    vn = dot(v, nn)
    v = (v[0] - vn * nn[0], v[1] - vn * nn[1], v[2] - vn * nn[2])
    if not norm(v) > PITCH_UNDEFINED:
        for r in range(4):
            for c in range(4):
                out[r, c] = math.nan
        return False
    phi = math.atan2(dot(cross(v, k), nn), dot(v, k))
    _write_pose(nn, phi, R0, p, out)
    return True


@batch_kernel
def canonical_target_rows(family, n, R0, p0, k1, positions, rotations, out, ok):
    """
    Run :func:`canonical_target_one` for every row.

    ``positions`` (N, 3) and ``rotations`` (N, 3, 3) into ``out`` (N, 4, 4) and ``ok`` (N,).
    """
    for i in prange(positions.shape[0]):
        ok[i] = canonical_target_one(family, n, R0, p0, k1, positions[i], rotations[i], out[i])


@kernel
def offset_one(axes, points, home, q, target, is_pose):
    """
    ``(position error m, rotation angle rad)`` of the FK of ``q`` (n,) against ``target``.

    ``target`` (4, 4); ``is_pose`` False: only its translation is read (the angle is 0).
    """
    x, y, z, p = poe_frame(axes, points, home, q)
    dp = norm(sub(p, (target[0, 3], target[1, 3], target[2, 3])))
    return dp, rotation_error(x, y, z, target) if is_pose else 0.0


@batch_kernel
def offset_rows(axes, points, home, q, targets, is_pose, out):
    """Run :func:`offset_one` for each row: ``q`` (M, n), ``targets`` (M, 4, 4), ``out`` (M, 2)."""
    for i in prange(q.shape[0]):
        out[i, 0], out[i, 1] = offset_one(axes, points, home, q[i], targets[i], is_pose)
