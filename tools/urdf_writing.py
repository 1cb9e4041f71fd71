"""
The URDF text the generators in ``tools/`` share: numbers, joints, D–H links, the tool frame.

Each generator (``generate_*_urdf.py``, run from the repository root) imports this module from
its own directory.  Attribute values are passed as the text they are written as, so that each
generator keeps its own number format (``num`` here, or its own rounding).
"""

from __future__ import annotations

import math


def num(x: float) -> str:
    """Return a float as URDF text: its shortest exact repr, or ``0``."""
    return repr(float(x)) if x != 0.0 else '0'


def vec(values, fmt=num) -> str:
    """Return numbers as one space-separated attribute value."""
    return ' '.join(fmt(v) for v in values)


def limit_attributes(lower, upper, effort, velocity, fmt=num) -> str:
    """Return a ``<limit>``'s attributes; ``lower`` None for a joint without bounds."""
    bounds = '' if lower is None else f'lower="{fmt(lower)}" upper="{fmt(upper)}" '
    return f'{bounds}effort="{effort}" velocity="{velocity}"'


def joint(name, kind, parent, child, xyz, rpy, axis=None, limit=None) -> str:
    """
    Return a ``<joint>`` element (two-space indented).

    ``xyz``, ``rpy``, ``axis``: the attribute values as text; ``limit``: the ``<limit>``
    element's attributes (:func:`limit_attributes`), or None for no ``<limit>``.
    """
    lines = [
        f'  <joint name="{name}" type="{kind}">',
        f'    <parent link="{parent}"/>',
        f'    <child link="{child}"/>',
        f'    <origin xyz="{xyz}" rpy="{rpy}"/>',
    ]
    if axis is not None:
        lines.append(f'    <axis xyz="{axis}"/>')
    if limit is not None:
        lines.append(f'    <limit {limit}/>')
    lines.append('  </joint>')
    return '\n'.join(lines)


def dh_link(i, d, a, joint_radius, joint_length, offset_radius, joint_origin=False) -> str:
    """
    Return link i of a standard D–H arm: a cylinder on its joint axis, one along each offset.

    The offsets are row i's ``d`` (along z) and ``a`` (along x); ``joint_origin`` writes the
    joint cylinder's (identity) ``<origin>``.
    """
    origin = '      <origin xyz="0 0 0" rpy="0 0 0"/>\n' if joint_origin else ''
    lines = [
        f'  <link name="link{i}">',
        f'    <visual>\n{origin}      <geometry><cylinder radius="{joint_radius}" '
        f'length="{joint_length}"/></geometry>\n'
        '      <material name="blue"/>\n    </visual>',
    ]
    if d != 0.0:
        lines.append(
            f'    <visual>\n      <origin xyz="0 0 {num(d / 2)}" rpy="0 0 0"/>\n'
            f'      <geometry><cylinder radius="{offset_radius}" length="{num(abs(d))}"/>'
            '</geometry>\n      <material name="grey"/>\n    </visual>'
        )
    if a != 0.0:
        lines.append(
            f'    <visual>\n      <origin xyz="{num(a / 2)} 0 {num(d)}" '
            f'rpy="0 {num(math.pi / 2)} 0"/>\n'
            f'      <geometry><cylinder radius="{offset_radius}" length="{num(abs(a))}"/>'
            '</geometry>\n      <material name="grey"/>\n    </visual>'
        )
    lines.append('  </link>')
    return '\n'.join(lines)


def dh_arm(D, A, alpha, limit_of, link_of) -> list:
    """
    Return the joints, links and tool frame of a standard D–H arm, then ``</robot>``.

    ``T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)``: joint i's origin is row i-1 at θ = 0,
    ``xyz = (a, 0, d)``, ``rpy = (α, 0, 0)``, axis z; ``tool0`` is D–H frame n (a sphere).
    ``limit_of(i)`` gives joint i's ``<limit>`` attributes, ``link_of(i, d, a)`` link i.
    """
    parts = []
    parent, xyz, rx = 'base_link', (0.0, 0.0, 0.0), 0.0
    for i in range(1, len(D) + 1):
        parts.append(
            joint(
                f'joint{i}',
                'revolute',
                parent,
                f'link{i}',
                vec(xyz),
                vec((rx, 0.0, 0.0)),
                '0 0 1',
                limit_of(i),
            )
        )
        parts.append(link_of(i, D[i - 1], A[i - 1]))
        parent, xyz, rx = f'link{i}', (A[i - 1], 0.0, D[i - 1]), alpha[i - 1]
    parts.append(joint('tool_joint', 'fixed', parent, 'tool0', vec(xyz), vec((rx, 0.0, 0.0))))
    parts.append(
        '  <link name="tool0">\n    <visual>\n'
        '      <geometry><sphere radius="0.03"/></geometry>\n'
        '      <material name="orange"/>\n    </visual>\n  </link>'
    )
    parts.append('</robot>')
    return parts


def write(out, text) -> int:
    """Write ``text`` to the path ``out`` and say so; the generators' exit code (0)."""
    out.write_text(text)
    print(f'wrote {out}')
    return 0
