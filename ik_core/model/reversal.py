"""
The reversed chain: the same arm described from the tool to the base.

Product of exponentials (Murray, Li, Sastry, *A Mathematical Introduction to Robotic
Manipulation*, eq. 3.3 and Prop. 2.21 for the adjoint)::

    T(q)⁻¹ = M⁻¹ e^{-ξn qn} … e^{-ξ1 q1} = e^{ξ'1 q'1} … e^{ξ'n q'n} M⁻¹,
    ξ'k = Ad_{M⁻¹}(-ξ_{n+1-k}),   q'k = q_{n+1-k}

since ``M⁻¹ e^{ξ θ} = e^{Ad_{M⁻¹} ξ θ} M⁻¹``.  Joint k of the reversed chain is joint
n + 1 - k of the chain turned by the same angle about the same line, expressed in the
home tool frame and with its direction negated (so each joint keeps its angle and its
limits).  Its base is the tool frame at q = 0, its tool the base frame, its home pose
M⁻¹, and a target T of the chain is the target T⁻¹ of the reversed chain.  A PUMA
described from tool to base (a spherical shoulder) reverses to an arm with a spherical
wrist.
"""

from __future__ import annotations

import numpy as np

from .chain import Chain


def reversed_chain(chain: Chain) -> Chain:
    """Return the chain from tool to base (module doc), built once and kept in ``chain.cache``."""
    return chain.cache.once('reversed', lambda: _reverse(chain))


def _reverse(chain: Chain) -> Chain:
    R, t = chain.home[:3, :3], chain.home[:3, 3]
    home = np.eye(4)
    home[:3, :3] = R.T
    home[:3, 3] = -R.T @ t
    axes = -(chain.axes[::-1] @ R)  # rows Rᵀ(-h)
    points = (chain.points[::-1] - t) @ R  # rows Rᵀ(p - t)
    return Chain(
        axes,
        points,
        home,
        joint_names=chain.joint_names[::-1],
        limits=chain.limits[::-1],
        base_link=chain.tip_link,
        tip_link=chain.base_link,
        name=chain.name,
    )


def inverse_poses(poses):
    """Rigid transforms (N, 4, 4) inverted: ``[Rᵀ, -Rᵀ t]``."""
    R = poses[:, :3, :3]
    out = np.zeros_like(poses)
    out[:, :3, :3] = np.swapaxes(R, 1, 2)
    out[:, :3, 3] = -np.einsum('nji,nj->ni', R, poses[:, :3, 3])
    out[:, 3, 3] = 1.0
    return out
