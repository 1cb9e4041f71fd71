"""
Named Cartesian paths for demos, tests and the ``ik_stream`` client (metres, base frame).

* ``dq_paper_line`` — the dual-quaternion paper's line segments on ``dq_6r`` (50 steps per segment,
  home
  orientation).
* ``dq_paper_arc`` — the dual-quaternion paper's arc on ``dq_6r`` as read in
  :mod:`ik_core.experiments.dq_paper`
  (its end is out of reach); tool held turned -90° about z.
* ``dq_demo_arc`` — a reachable half circle on ``dq_6r``.
* ``custom_3r_arc`` — an arc on ``custom_3R_new`` from the lecture's target that crosses a branch
  merge: 4 branches for its first steps, then 2 (two branches meet and vanish near step 4).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .experiments import dq_paper
from .paths import sample_arc, sample_polyline

CUSTOM_3R_ARC = (
    np.array([1.7018, 0.0164, 1.8294]),
    np.array([1.533, -0.384, 1.196]),
    np.array([1.311, 0.498, 1.591]),
)


@dataclass(frozen=True)
class Preset:
    name: str
    robot: str  # the URDF in urdf/ it is meant for
    points: np.ndarray  # (M, 3)
    orientation: np.ndarray | None  # (3, 3) held tool orientation for 6-DOF arms, None: the node's


def preset(name, steps=50):
    """Return the named :class:`Preset` sampled with ``steps`` per segment."""
    if name == 'dq_paper_line':
        return Preset(
            name, 'dq_6r.urdf', sample_polyline(dq_paper.LINE_WAYPOINTS, steps), np.eye(3)
        )
    if name == 'dq_paper_arc':
        return Preset(name, 'dq_6r.urdf', dq_paper.paper_arc_points(steps), dq_paper.ARC_TOOL_R)
    if name == 'dq_demo_arc':
        return Preset(name, 'dq_6r.urdf', dq_paper.demo_arc_points(steps), np.eye(3))
    if name == 'custom_3r_arc':
        return Preset(name, 'custom_3R_new.urdf', sample_arc(*CUSTOM_3R_ARC, steps), None)
    raise ValueError(f'unknown preset {name!r}; choose one of {PRESETS}')


PRESETS = ('dq_paper_line', 'dq_paper_arc', 'dq_demo_arc', 'custom_3r_arc')
