"""
Write the URDFs of four arms from the makers' D–H tables.

``urdf/panda.urdf``, ``urdf/iiwa14.urdf``, ``urdf/gen3.urdf`` and ``urdf/irb6640.urdf``.

Every arm is a D–H table (:data:`ARMS`), lengths in metres, angles in degrees here:

* **Franka Emika Panda**, Craig's modified D–H as Franka publishes it (FCI documentation,
  "Robot and interface specifications", Denavit–Hartenberg parameters), ``T_i =
  Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i)``: a = (0, 0, 0, 0.0825, -0.0825, 0, 0.088), d = (0.333,
  0, 0.316, 0, 0.384, 0, 0), α = (0, -90, 90, 90, -90, 90, 90); the flange 0.107 m along z_7.
  Limits from franka_description's ``panda/joint_limits.yaml`` (the same as the FCI page).
* **KUKA LBR iiwa 14 R820**, standard D–H ``T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)``: d = (0.36, 0,
  0.42, 0, 0.4, 0, 0.126) (the flange), a = 0, α = (-90, 90, 90, -90, -90, 90, 0) — the link
  lengths of KUKA's data sheet (0.36 + 0.42 + 0.4 + 0.126 m, as iiwa_stack's ``iiwa14.xacro`` sums
  them: 0.1575 + 0.2025, 0.2045 + 0.2155, 0.1845 + 0.2155, 0.081 + 0.045); limits ±170, ±120, ±170,
  ±120, ±170, ±120, ±175°.
* **Kinova Gen3 7-DOF**, standard D–H of Kinova's Gen3 user guide (classic D–H table, 7 DoF), after
  a base transform Rx(180°): d = (-(0.1564 + 0.1284), -(0.0054 + 0.0064), -(0.2104 + 0.2104),
  -(0.0064 + 0.0064), -(0.2084 + 0.1059), 0, -(0.1059 + 0.0615)), a = 0, α = (90, 90, 90, 90, 90,
  90, 180), θ offsets (0, 180, 180, 180, 180, 180, 180); joints 1, 3, 5, 7 continuous, limits of
  joints 2, 4, 6 ±2.24, ±2.57, ±2.09 rad (ros_kortex's
  ``GEN3-7DOF-NOVISION_FOR_URDF_ARM_V12.urdf``).
* **ABB IRB 6640-180/2.55**, standard D–H of ABB's product specification dimensions (the
  product-of-exponentials form IK-Geo and the General Robotics Toolbox test with: h = (z, y, y, x,
  y, x), p = (0.78 z, 0.32 x, 1.075 z, 0.2 z, 1.1425 x, 0.2 x)): d = (0.78, 0, 0, 1.1425, 0, 0.2),
  a = (0.32, 1.075, 0.2, 0, 0, 0), α = (-90, 0, -90, 90, -90, 0), θ offsets (0, -90, 0, 0, 0, 0);
  limits ±170, -65/+85, -180/+70, ±300, ±120, ±360° (ABB's product specification; the same as
  ROS-Industrial's ``irb6640_macro.xacro`` in radians).

In the URDF, joint i's origin is the fixed part of the table between joint i - 1's axis and
joint i's (standard: the previous row ``Rz(offset) Tz(d) Tx(a) Rx(α)``; modified: ``Tz(d_{i-1})
Rx(α_{i-1}) Tx(a_{i-1}) Rz(offset)``), each joint turns about its own z, and ``tool0`` is the
table's last frame (with the flange).  Visuals: a cylinder on each joint axis.  Run ``python
tools/generate_arm_urdfs.py`` from the repository root; the tests check that the committed files
equal this script's output and that their FK equals the D–H table's.
"""

from __future__ import annotations

import math
from pathlib import Path
import sys

import numpy as np
from urdf_writing import joint, limit_attributes, vec

URDF_DIR = Path(__file__).resolve().parents[1] / 'urdf'
DEG = math.pi / 180.0

ARMS = {
    'panda': {
        'title': "Franka Emika Panda, Craig (modified) D-H from Franka's FCI documentation",
        'convention': 'modified',
        'a': (0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088),
        'd': (0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0),
        'alpha': (0.0, -90.0, 90.0, 90.0, -90.0, 90.0, 90.0),
        'offset': (0.0,) * 7,
        'tool_d': 0.107,
        'base_rx': 0.0,
        'limits': (
            (-2.8973, 2.8973),
            (-1.7628, 1.7628),
            (-2.8973, 2.8973),
            (-3.0718, -0.0698),
            (-2.8973, 2.8973),
            (-0.0175, 3.7525),
            (-2.8973, 2.8973),
        ),
        'effort': (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0),
        'velocity': (2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61),
    },
    'iiwa14': {
        'title': "KUKA LBR iiwa 14 R820, standard D-H (link lengths of KUKA's data sheet)",
        'convention': 'standard',
        'a': (0.0,) * 7,
        'd': (0.36, 0.0, 0.42, 0.0, 0.4, 0.0, 0.126),
        'alpha': (-90.0, 90.0, 90.0, -90.0, -90.0, 90.0, 0.0),
        'offset': (0.0,) * 7,
        'tool_d': 0.0,
        'base_rx': 0.0,
        'limits': tuple((-v * DEG, v * DEG) for v in (170, 120, 170, 120, 170, 120, 175)),
        'effort': (320.0, 320.0, 176.0, 176.0, 110.0, 40.0, 40.0),
        'velocity': tuple(v * DEG for v in (85, 85, 100, 75, 130, 135, 135)),
    },
    'gen3': {
        'title': "Kinova Gen3 7-DOF, standard D-H of Kinova's Gen3 user guide (base Rx(180 deg))",
        'convention': 'standard',
        'a': (0.0,) * 7,
        'd': (
            -(0.1564 + 0.1284),
            -(0.0054 + 0.0064),
            -(0.2104 + 0.2104),
            -(0.0064 + 0.0064),
            -(0.2084 + 0.1059),
            0.0,
            -(0.1059 + 0.0615),
        ),
        'alpha': (90.0, 90.0, 90.0, 90.0, 90.0, 90.0, 180.0),
        'offset': (0.0, 180.0, 180.0, 180.0, 180.0, 180.0, 180.0),
        'tool_d': 0.0,
        'base_rx': 180.0,
        'limits': (
            (-math.inf, math.inf),
            (-2.24, 2.24),
            (-math.inf, math.inf),
            (-2.57, 2.57),
            (-math.inf, math.inf),
            (-2.09, 2.09),
            (-math.inf, math.inf),
        ),
        'effort': (39.0, 39.0, 39.0, 39.0, 9.0, 9.0, 9.0),
        'velocity': (1.3963, 1.3963, 1.3963, 1.3963, 1.2218, 1.2218, 1.2218),
    },
    'irb6640': {
        'title': "ABB IRB 6640-180/2.55, standard D-H of ABB's product specification dimensions",
        'convention': 'standard',
        'a': (0.32, 1.075, 0.2, 0.0, 0.0, 0.0),
        'd': (0.78, 0.0, 0.0, 1.1425, 0.0, 0.2),
        'alpha': (-90.0, 0.0, -90.0, 90.0, -90.0, 0.0),
        'offset': (0.0, -90.0, 0.0, 0.0, 0.0, 0.0),
        'tool_d': 0.0,
        'base_rx': 0.0,
        'limits': (
            (-170 * DEG, 170 * DEG),
            (-65 * DEG, 85 * DEG),
            (-180 * DEG, 70 * DEG),
            (-300 * DEG, 300 * DEG),
            (-120 * DEG, 120 * DEG),
            (-360 * DEG, 360 * DEG),
        ),
        'effort': (0.0,) * 6,
        'velocity': tuple(v * DEG for v in (100, 90, 90, 170, 140, 190)),
    },
}


def _rx(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _rz(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def _tx(v):
    T = np.eye(4)
    T[0, 3] = v
    return T


def _tz(v):
    T = np.eye(4)
    T[2, 3] = v
    return T


def joint_origins(arm):
    """
    Return the fixed transforms before each joint and the tool's (module doc).

    (n + 1) 4×4 matrices.
    """
    n = len(arm['a'])
    a, d = arm['a'], arm['d']
    alpha = [v * DEG for v in arm['alpha']]
    off = [v * DEG for v in arm['offset']]
    out = []
    if arm['convention'] == 'standard':
        prev = _rx(arm['base_rx'] * DEG)
        for i in range(n):
            out.append(prev)
            prev = _rz(off[i]) @ _tz(d[i]) @ _tx(a[i]) @ _rx(alpha[i])
        out.append(prev @ _tz(arm['tool_d']))
    else:
        prev_d = 0.0
        for i in range(n):
            out.append(_rx(arm['base_rx'] * DEG) if i == 0 else np.eye(4))
            out[-1] = out[-1] @ _tz(prev_d) @ _rx(alpha[i]) @ _tx(a[i]) @ _rz(off[i])
            prev_d = d[i]
        out.append(_tz(prev_d + arm['tool_d']))
    return out


def rpy_of(R):
    """URDF rpy (X-Y-Z fixed angles: R = Rz(y) Ry(p) Rx(r)) of a rotation matrix."""
    p = math.atan2(-R[2, 0], math.hypot(R[0, 0], R[1, 0]))
    if math.hypot(R[0, 0], R[1, 0]) < 1e-12:
        return math.atan2(-R[1, 2], R[1, 1]), p, 0.0
    return math.atan2(R[2, 1], R[2, 2]), p, math.atan2(R[1, 0], R[0, 0])


def _num(x):
    x = float(x)
    if abs(x) < 1e-15:
        return '0'
    return repr(round(x, 15))


def _xyz_rpy(T):
    return vec(T[:3, 3], _num), vec(rpy_of(T[:3, :3]), _num)


def urdf_text(name):
    """Return the URDF of arm ``name`` as a string."""
    arm = ARMS[name]
    n = len(arm['a'])
    G = joint_origins(arm)
    parts = [
        '<?xml version="1.0"?>',
        '<!--',
        '  Generated by tools/generate_arm_urdfs.py: do not edit by hand.',
        f'  {arm["title"]}:',
        f'    convention = {arm["convention"]}',
        f'    a      = {arm["a"]} m',
        f'    d      = {tuple(round(v, 6) for v in arm["d"])} m',
        f'    alpha  = {arm["alpha"]} deg',
        f'    offset = {arm["offset"]} deg',
        f'    base Rx = {arm["base_rx"]} deg, flange {arm["tool_d"]} m along the last z',
        '  Joint i turns about its own z; tool0 is the last D-H frame.',
        '-->',
        f'<robot name="{name}">',
        '  <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>',
        '  <material name="orange"><color rgba="0.95 0.5 0.1 1"/></material>',
        '  <link name="base_link">\n    <visual>\n      <geometry><cylinder radius="0.06" '
        'length="0.04"/></geometry>\n      <material name="grey"/>\n    </visual>\n  </link>',
    ]
    parent = 'base_link'
    for i in range(n):
        lo, hi = arm['limits'][i]
        kind = 'continuous' if math.isinf(lo) else 'revolute'
        limit = limit_attributes(
            None if kind == 'continuous' else lo,
            hi,
            _num(arm['effort'][i]),
            _num(arm['velocity'][i]),
            fmt=_num,
        )
        parts.append(
            joint(f'joint{i + 1}', kind, parent, f'link{i + 1}', *_xyz_rpy(G[i]), '0 0 1', limit)
        )
        parts.append(
            f'  <link name="link{i + 1}">\n    <visual>\n      <geometry><cylinder '
            'radius="0.04" length="0.1"/></geometry>\n      <material name="grey"/>\n'
            '    </visual>\n  </link>'
        )
        parent = f'link{i + 1}'
    parts.append(joint('tool_joint', 'fixed', parent, 'tool0', *_xyz_rpy(G[n])))
    parts.append(
        '  <link name="tool0">\n    <visual>\n      <geometry><sphere radius="0.02"/>'
        '</geometry>\n      <material name="orange"/>\n    </visual>\n  </link>'
    )
    parts.append('</robot>')
    return '\n'.join(parts) + '\n'


def main(argv=None) -> int:
    for name in ARMS:
        out = URDF_DIR / f'{name}.urdf'
        out.write_text(urdf_text(name))
        print(f'wrote {out}')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
