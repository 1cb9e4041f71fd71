"""
Compiled forward kinematics of one configuration: the POE formula of :mod:`ik_core.model.chain`.

``T(q) = exp(ξ1 q1) … exp(ξn qn) · home`` on plain arrays, as the kernels take a chain
(:class:`~ik_core.model.chain.ChainArrays`): ``axes`` (n, 3) unit axes, ``points`` (n, 3) a
point on each axis, ``home`` (4, 4) the tool pose at q = 0, ``q`` (n,) radians.

The product is applied from the right: the home frame is turned about the last joint's line,
then the next to last, and so on, each turn by Rodrigues' formula
(:func:`~ik_core.geometry.vec3.rotate_cs`) about a line through ``points[i]``:
``x ↦ p_i + R(h_i, q_i)(x − p_i)`` for a point, ``v ↦ R(h_i, q_i) v`` for a direction.
"""

from __future__ import annotations

import math

from ..flags import CHECK_ATTITUDE
from ..geometry.vec3 import add, cross, dot, norm, rotate_cs, sub
from ..numerics.jit import batch_kernel, kernel, prange


@kernel
def poe_frame(axes, points, home, q):
    """
    Return the tool frame at ``q``: ``(x, y, z, p)``, 3-tuples.

    ``x``, ``y``, ``z`` are the columns of the rotation R(q), ``p`` the position: ``T(q) =
    [[x y z p], [0 0 0 1]]``.  ``x``, ``y`` and ``p`` are turned joint by joint; ``z = x × y``
    (the home rotation is orthonormal and right-handed, so its columns stay so).
    """
    x = (home[0, 0], home[1, 0], home[2, 0])
    y = (home[0, 1], home[1, 1], home[2, 1])
    p = (home[0, 3], home[1, 3], home[2, 3])
    for i in range(axes.shape[0] - 1, -1, -1):
        h = (axes[i, 0], axes[i, 1], axes[i, 2])
        o = (points[i, 0], points[i, 1], points[i, 2])
        c, s = math.cos(q[i]), math.sin(q[i])
        x = rotate_cs(h, c, s, x)
        y = rotate_cs(h, c, s, y)
        p = add(o, rotate_cs(h, c, s, sub(p, o)))
    return x, y, cross(x, y), p


@kernel
def poe_pose(axes, points, home, q, out):
    """Write the tool pose T(q) into ``out`` (4, 4)."""
    x, y, z, p = poe_frame(axes, points, home, q)
    for r in range(3):
        out[r, 0] = x[r]
        out[r, 1] = y[r]
        out[r, 2] = z[r]
        out[r, 3] = p[r]
        out[3, r] = 0.0
    out[3, 3] = 1.0


@kernel
def poe_point(axes, points, home, q):
    """
    Return the tool point of T(q) as a 3-tuple.

    The home point turned about each joint's line.
    """
    p = (home[0, 3], home[1, 3], home[2, 3])
    for i in range(axes.shape[0] - 1, -1, -1):
        h = (axes[i, 0], axes[i, 1], axes[i, 2])
        o = (points[i, 0], points[i, 1], points[i, 2])
        p = add(o, rotate_cs(h, math.cos(q[i]), math.sin(q[i]), sub(p, o)))
    return p


@batch_kernel
def poe_pose_rows(axes, points, home, q, out):
    """:func:`poe_pose` for every row of ``q`` (N, n) into ``out`` (N, 4, 4)."""
    for i in prange(q.shape[0]):
        poe_pose(axes, points, home, q[i], out[i])


@batch_kernel
def poe_point_rows(axes, points, home, q, out):
    """:func:`poe_point` for every row of ``q`` (N, n) into ``out`` (N, 3)."""
    for i in prange(q.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = poe_point(axes, points, home, q[i])


@kernel
def fk_residual(axes, points, home, q, target, is_pose):
    """
    FK error of one configuration ``q`` (n,) against ``target`` (4, 4).

    The FK check of :mod:`ik_core.branches`, step 1.

    ``is_pose``: ``max(|Δp|, rotation angle)``, the angle of ``R_targetᵀ R(q)`` by atan2 as
    :func:`ik_core.branches.rotation_angle`; else ``|Δp|`` (a point target: only the translation
    column of ``target`` is read).  ``is_pose == CHECK_ATTITUDE`` (the arms with a base yaw and
    fewer than six joints, :mod:`ik_core.solvers.yaw_pitch`): ``max(|Δp|, angle between Rᵀ k1 and
    R_targetᵀ k1)``, ``k1`` joint 1's axis — the tool's attitude, whatever its yaw.
    """
    t = (target[0, 3], target[1, 3], target[2, 3])
    if not is_pose:
        return norm(sub(poe_point(axes, points, home, q), t))
    x, y, z, p = poe_frame(axes, points, home, q)
    dp = norm(sub(p, t))
    if is_pose == CHECK_ATTITUDE:
        k = (axes[0, 0], axes[0, 1], axes[0, 2])
        a = (dot(x, k), dot(y, k), dot(z, k))  # the base axis seen from the tool: Rᵀ k1
        b = (
            target[0, 0] * k[0] + target[1, 0] * k[1] + target[2, 0] * k[2],
            target[0, 1] * k[0] + target[1, 1] * k[1] + target[2, 1] * k[2],
            target[0, 2] * k[0] + target[1, 2] * k[1] + target[2, 2] * k[2],
        )
        angle = math.atan2(norm(cross(a, b)), dot(a, b))
        return dp if dp >= angle else angle
    angle = rotation_error(x, y, z, target)
    return dp if dp >= angle else angle


@kernel
def rotation_error(x, y, z, target):
    """
    Return the angle (rad) of ``R_targetᵀ R`` for R = [x y z] (3-tuples) and ``target`` (4, 4).

    By atan2 of the rotation's sine and cosine (accurate near 0, as
    :func:`ik_core.branches.rotation_angle`).
    """
    tx = (target[0, 0], target[1, 0], target[2, 0])
    ty = (target[0, 1], target[1, 1], target[2, 1])
    tz = (target[0, 2], target[1, 2], target[2, 2])
    cos = (dot(tx, x) + dot(ty, y) + dot(tz, z) - 1.0) / 2.0
    v = (dot(tz, y) - dot(ty, z), dot(tx, z) - dot(tz, x), dot(ty, x) - dot(tx, y))
    return math.atan2(0.5 * norm(v), cos)


@kernel
def joint_exponential(h, r, theta, out):
    """
    Write ``e^{ξ θ}`` of the joint with unit axis ``h`` through ``r`` into ``out`` (4, 4).

    ``[R, (I − R) r]``, ``R = I + sin θ K + (1 − cos θ) K²``, ``K = [h]×`` (Rodrigues).
    """
    s, w = math.sin(theta), 1.0 - math.cos(theta)
    k = ((0.0, -h[2], h[1]), (h[2], 0.0, -h[0]), (-h[1], h[0], 0.0))
    for a in range(3):
        for b in range(3):
            k2 = k[a][0] * k[0][b] + k[a][1] * k[1][b] + k[a][2] * k[2][b]
            out[a, b] = (1.0 if a == b else 0.0) + s * k[a][b] + w * k2
    for a in range(3):
        out[a, 3] = r[a] - (out[a, 0] * r[0] + out[a, 1] * r[1] + out[a, 2] * r[2])
        out[3, a] = 0.0
    out[3, 3] = 1.0


@kernel
def product4(a, b, out):
    """``out = a b`` for 4 × 4 matrices (``out`` another array than ``a`` and ``b``)."""
    for i in range(4):
        for j in range(4):
            out[i, j] = (
                a[i, 0] * b[0, j] + a[i, 1] * b[1, j] + a[i, 2] * b[2, j] + a[i, 3] * b[3, j]
            )
