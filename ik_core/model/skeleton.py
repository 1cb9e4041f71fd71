"""
The arm as a stick figure: where every joint axis is in a given configuration.

Shared by the branch pictures (:mod:`ik_core.plot`) and the node's RViz
markers, so both draw the same arm.

Conventions
-----------
* Everything is in the chain's **base frame**, metres; ``q`` in radians.
* Joint ``i``'s axis in configuration ``q`` is the zero-configuration axis
  (``chain.axes[i]`` through ``chain.points[i]``) moved by the joints before
  it: ``T_i = exp(ξ1 q1) ... exp(ξ_{i-1} q_{i-1})`` (POE, see
  :mod:`ik_core.model.chain`).  Joint ``i``'s own rotation does not move its
  axis.
* The drawn joint position is the moved ``chain.points[i]``: for a URDF
  chain the joint's ``<origin>``, for a D–H chain the point the conversion
  chose on the axis.
* The stick figure's polyline runs base origin → joint 1 → ... → joint n →
  tool point (``n + 2`` vertices); coincident vertices (a spherical wrist)
  give zero-length segments.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Skeleton:
    """
    Joint positions and axes of one or many configurations, base frame.

    ``joints`` (..., n, 3) m; ``axes`` (..., n, 3) unit vectors; ``tool``
    (..., 3) m, the tool frame's origin (equal to ``chain.fk_position(q)``).
    """

    joints: np.ndarray
    axes: np.ndarray
    tool: np.ndarray

    @property
    def polyline(self):
        """Return the base origin, every joint, tool point: (..., n + 2, 3) m."""
        base = np.zeros(self.tool.shape)[..., None, :]
        return np.concatenate([base, self.joints, self.tool[..., None, :]], axis=-2)


def skeleton(chain, q):
    """
    Return the :class:`Skeleton` of ``chain`` at ``q``.

    A ``q`` of shape (n,) gives one arm, of shape (N, n) N arms.
    """
    q = chain.check_q(q)
    E = chain.joint_exponentials(q)  # (..., n, 4, 4)
    T = np.broadcast_to(np.eye(4), q.shape[:-1] + (4, 4)).copy()
    joints = np.empty(q.shape + (3,))
    axes = np.empty(q.shape + (3,))
    for i in range(chain.n):
        joints[..., i, :] = T[..., :3, :3] @ chain.points[i] + T[..., :3, 3]
        axes[..., i, :] = T[..., :3, :3] @ chain.axes[i]
        T = T @ E[..., i, :, :]
    tool = (T @ chain.home)[..., :3, 3]
    return Skeleton(joints, axes, tool)
