"""
Holding joints of a chain at fixed values: the chain of the joints that remain.

Product of exponentials (Murray, Li, Sastry, *A Mathematical Introduction to Robotic
Manipulation*, eq. 3.3; Prop. 2.21 for the adjoint): with joint k held at v its factor
``H = e^{ξk v}`` is a constant, and ``H e^{ξ θ} = e^{Ad_H ξ θ} H`` moves it past every later
factor, so::

    T(q) = e^{ξ1 q1} … e^{ξ_{k-1} q_{k-1}} · e^{ξ'_{k+1} q_{k+1}} … e^{ξ'n qn} · H M,
    ξ'j = Ad_H ξj  (axis R_H h_j through H p_j)

Several held joints compose the same way, ``H = H_{k1} H_{k2} …`` from the first held joint
on (each held factor is the original twist's exponential, since ``e^{Ad_G ξ v} G = G e^{ξ v}``).
The remaining chain keeps the free joints' names and limits, in order; its geometry (which
axes meet or are parallel) may depend on the held values.

Holding the first or the last joint moves the target, not the chain: with joint 1 held,
``T(q) = e^{ξ1 v} · T0(q2 … qn)`` (``T0`` the remaining chain at v = 0), so ``T0 = e^{-ξ1 v} T``;
with joint n held, ``T(q) = T0(q1 … q_{n-1}) · M⁻¹ e^{ξn v} M`` (``T0`` with home ``M``), so
``T0 = T · M⁻¹ e^{-ξn v} M`` (:func:`end_held_target`).  The remaining chain is the same for every
held value.

Holding a middle joint moves the later joints' lines, so the remaining chain depends on the value;
:func:`held_arrays` computes it in compiled code, and :func:`held_structure` the relations that can
change with the value (between an axis before the held joint and one after it), so that a caller
can tell whether two held values give chains of one structure
(:class:`ik_core.held_joints.MiddleHold`).
"""

from __future__ import annotations

import math

import numpy as np

from .chain import Chain
from .poe_kernel import joint_exponential, product4
from ..numerics.jit import kernel

# remaining chains kept per chain (a sweep's samples, a node's current values)
HELD_CACHE_SIZE = 256


def held_indices(chain: Chain, fixed_joints) -> dict:
    """
    ``fixed_joints`` ({joint name or 0-based index: radians}) as ``{index: value}``, validated.

    ``ValueError`` naming the key or value for an unknown name, an index out of range, a
    joint given twice, a value that is not a finite number, or no joint left free.
    """
    if not hasattr(fixed_joints, 'items'):
        raise ValueError(
            f'fixed_joints must be a mapping {{joint name or index: radians}}, '
            f'got {fixed_joints!r}'
        )
    out = {}
    for key, value in fixed_joints.items():
        if isinstance(key, str):
            if key not in chain.joint_names:
                raise ValueError(
                    f'fixed_joints: no joint named {key!r} (the joints: {chain.joint_names})'
                )
            i = chain.joint_names.index(key)
        elif isinstance(key, (int, np.integer)) and not isinstance(key, bool):
            i = int(key)
            if not 0 <= i < chain.n:
                raise ValueError(f'fixed_joints: joint index {i} is outside 0 … {chain.n - 1}')
        else:
            raise ValueError(
                f'fixed_joints: a key is a joint name or a 0-based index, got {key!r}'
            )
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ValueError(
                f'fixed_joints: the value of {key!r} must be a number of radians, got {value!r}'
            ) from None
        if not math.isfinite(v):
            raise ValueError(f'fixed_joints: the value of {key!r} must be finite, got {value!r}')
        if i in out:
            raise ValueError(f'fixed_joints: joint {chain.joint_names[i]!r} is given twice')
        out[i] = v
    if len(out) >= chain.n:
        raise ValueError(f'fixed_joints holds all {chain.n} joints: none is left to solve for')
    return dict(sorted(out.items()))


def held_chain(chain: Chain, held: dict) -> Chain:
    """
    Return the chain of the free joints with ``held`` ({index: value}) fixed (module doc), cached.

    The last :data:`HELD_CACHE_SIZE` distinct holds are kept in ``chain.cache.held``.
    """
    return chain.cache.get_recent(
        'held', tuple(held.items()), lambda: _held_chain(chain, held), HELD_CACHE_SIZE
    )


def _held_chain(chain, held):
    """Build :func:`held_chain`'s chain (uncached)."""
    axes, points, home = held_geometry(chain, held)
    free = free_indices(chain, held)
    return Chain(
        axes,
        points,
        home,
        joint_names=[chain.joint_names[j] for j in free],
        limits=chain.limits[free],
        base_link=chain.base_link,
        tip_link=chain.tip_link,
        name=chain.name,
    )


def held_geometry(chain: Chain, held: dict):
    """Return the remaining chain's axes (m, 3), points (m, 3) and home (4, 4) (module doc)."""
    mask = np.zeros(chain.n, dtype=np.bool_)
    q = np.zeros(chain.n)
    for i, v in held.items():
        mask[i], q[i] = True, v
    m = chain.n - len(held)
    axes, points, home = np.empty((m, 3)), np.empty((m, 3)), np.empty((4, 4))
    a = chain.arrays
    held_arrays(a.axes, a.points, a.home, mask, q, axes, points, home)
    return axes, points, home


@kernel
def held_arrays(axes, points, home, held, q, out_axes, out_points, out_home):
    """
    Write the chain of the free joints into ``out_axes``, ``out_points`` (m, 3) and ``out_home``.

    ``held`` (n,) booleans, ``q`` (n,) the held values (radians; the others unread).  The module
    doc's ``H``, the product of the held joints' exponentials from the first on
    (:func:`~ik_core.model.poe_kernel.joint_exponential`), moves every later free joint's line
    (axis ``R_H h``, point ``H p``) and the home pose (``H M``).
    """
    n = axes.shape[0]
    G = np.eye(4)
    E = np.zeros((4, 4))
    GE = np.empty((4, 4))
    m = 0
    for j in range(n):
        h, p = axes[j], points[j]
        if held[j]:
            joint_exponential(h, p, q[j], E)
            product4(G, E, GE)
            G[:, :] = GE
            continue
        for r in range(3):
            out_axes[m, r] = G[r, 0] * h[0] + G[r, 1] * h[1] + G[r, 2] * h[2]
            out_points[m, r] = G[r, 0] * p[0] + G[r, 1] * p[1] + G[r, 2] * p[2] + G[r, 3]
        m += 1
    product4(G, home, out_home)


@kernel
def held_structure(axes, points, home, first_after, thresholds, out):
    """
    Write the structure code of each pair of axes ``i < first_after <= j`` into ``out``.

    ``axes``, ``points`` (m, 3) and ``home`` (4, 4) a remaining chain (:func:`held_arrays`), the
    joint held between its axes ``first_after − 1`` and ``first_after``: those pairs' relations
    change with the held value, the others do not.  A pair's code is
    ``b(sin angle) + (T + 1) · b(distance / scale)``, ``b(x)`` the number of the ``T`` ascending
    ``thresholds`` at most ``x``, the distance that of the lines (of the common normal, or between
    parallel lines) and the scale :attr:`~ik_core.model.chain.Chain.scale`'s.  Equal codes: every
    structure test at those thresholds (which pairs meet, are parallel, deviate by how much)
    answers the same.  Return the scale.
    """
    m = axes.shape[0]
    scale = math.sqrt(home[0, 3] ** 2 + home[1, 3] ** 2 + home[2, 3] ** 2)
    for j in range(m):
        scale = max(scale, math.sqrt(points[j, 0] ** 2 + points[j, 1] ** 2 + points[j, 2] ** 2))
    if scale <= 0.0:
        scale = 1.0
    T = thresholds.shape[0]
    k = 0
    for i in range(first_after):
        for j in range(first_after, m):
            a, b = axes[i], axes[j]
            nx = a[1] * b[2] - a[2] * b[1]
            ny = a[2] * b[0] - a[0] * b[2]
            nz = a[0] * b[1] - a[1] * b[0]
            sine = math.sqrt(nx * nx + ny * ny + nz * nz)
            wx = points[j, 0] - points[i, 0]
            wy = points[j, 1] - points[i, 1]
            wz = points[j, 2] - points[i, 2]
            if sine > 1e-9:
                d = abs(wx * nx + wy * ny + wz * nz) / sine
            else:  # parallel: the distance from point j to line i
                cx = wy * a[2] - wz * a[1]
                cy = wz * a[0] - wx * a[2]
                cz = wx * a[1] - wy * a[0]
                d = math.sqrt(cx * cx + cy * cy + cz * cz)
            bs = bd = 0
            for t in range(T):
                if sine >= thresholds[t]:
                    bs += 1
                if d / scale >= thresholds[t]:
                    bd += 1
            out[k] = bs + (T + 1) * bd
            k += 1
    return scale


def free_indices(chain: Chain, held: dict) -> list:
    """Return the 0-based indices of the joints not in ``held``, in order."""
    return [j for j in range(chain.n) if j not in held]


def end_hold_constants(chain: Chain, joint: int) -> np.ndarray:
    """
    Return the constants of :func:`end_held_target` for ``joint`` (0 or n − 1): (56,) float64.

    ``K = [h]×`` (9), ``K²`` (9), ``K p`` (3), ``K² p`` (3) of the joint, the home ``M`` (16) and
    ``M⁻¹`` (16), C-ordered.
    """
    K, K2, Kp, K2p = (c[joint] for c in chain._screw_constants)
    M = chain.home
    Minv = np.eye(4)
    Minv[:3, :3] = M[:3, :3].T
    Minv[:3, 3] = -M[:3, :3].T @ M[:3, 3]
    return np.concatenate([K.ravel(), K2.ravel(), Kp, K2p, M.ravel(), Minv.ravel()])


@kernel
def end_held_target(c, first, v, target, out):
    """
    Write into ``out`` the remaining chain's target with the first (or last) joint at ``v``.

    ``target`` (4, 4); ``first``: the first joint is held, else the last.
    ``out = e^{-ξ v} target`` (first joint) or ``target · M⁻¹ e^{-ξ v} M`` (last joint), with
    ``e^{ξ v} = [R, t]``, ``R = I + sin v K + (1 − cos v) K²``, ``t = −(sin v K p + (1 − cos v)
    K² p)`` (Rodrigues; module doc); ``c`` from :func:`end_hold_constants`.
    """
    s, w = math.sin(v), 1.0 - math.cos(v)
    E = np.zeros((4, 4))  # the inverse of e^{ξ v}: [Rᵀ, −Rᵀ t]
    for i in range(3):
        for j in range(3):
            E[j, i] = (1.0 if i == j else 0.0) + s * c[3 * i + j] + w * c[9 + 3 * i + j]
    for i in range(3):
        t = -(s * c[18 + i] + w * c[21 + i])
        for j in range(3):
            E[j, 3] -= E[j, i] * t
    E[3, 3] = 1.0
    if first:
        product4(E, target, out)
    else:
        EM, G = np.empty((4, 4)), np.empty((4, 4))
        product4(E, c[24:40].reshape((4, 4)), EM)
        product4(c[40:56].reshape((4, 4)), EM, G)
        product4(target, G, out)
