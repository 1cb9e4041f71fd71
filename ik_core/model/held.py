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
"""

from __future__ import annotations

import math

import numpy as np

from .chain import Chain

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
    q = np.zeros(chain.n)
    for i, v in held.items():
        q[i] = v
    E = chain.joint_exponentials(q)
    G = np.eye(4)
    axes, points, free = [], [], []
    for j in range(chain.n):
        if j in held:
            G = G @ E[j]
            continue
        axes.append(G[:3, :3] @ chain.axes[j])
        points.append(G[:3, :3] @ chain.points[j] + G[:3, 3])
        free.append(j)
    return Chain(
        axes,
        points,
        G @ chain.home,
        joint_names=[chain.joint_names[j] for j in free],
        limits=chain.limits[free],
        base_link=chain.base_link,
        tip_link=chain.tip_link,
        name=chain.name,
    )


def free_indices(chain: Chain, held: dict) -> list:
    """Return the 0-based indices of the joints not in ``held``, in order."""
    return [j for j in range(chain.n) if j not in held]
