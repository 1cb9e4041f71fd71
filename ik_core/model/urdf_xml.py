"""
The kinematic elements of a URDF, read from its XML with lxml.

What :func:`~ik_core.model.urdf.load_urdf` needs of a URDF is its tree: the robot's name, its
links' names and its joints (name, type, parent and child link, ``<origin>``, ``<axis>``,
``<limit lower upper>``, ``<mimic joint>``).  Visuals, collisions, inertias, meshes and
transmissions are not read.  (yourdfpy reads all of it, and importing it imports trimesh and
scipy.spatial: 1.1 s of every process that loads a robot, the node's start-up included.  The
tests check this reader's FK against yourdfpy's on every shipped robot.)

Conventions (the URDF specification):

* ``<origin xyz="x y z" rpy="r p y"/>``: the child joint frame in the parent link frame,
  ``R = Rz(y) Ry(p) Rx(r)`` (X-Y-Z fixed angles, the robotics cheat sheet); a missing
  ``<origin>`` or attribute is zero.
* ``<axis xyz>`` in the joint frame, ``None`` when absent (URDF's default ``1 0 0`` is applied by
  the caller); not normalised here.
* ``<limit>``: ``lower`` and ``upper`` in radians, ``None`` when absent.

Every problem is a ``ValueError`` naming the element at fault; the caller adds the file.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..geometry.rotations import xyz_fixed_to_matrix
from ..text import shorten


@dataclass(frozen=True)
class UrdfJoint:
    """One ``<joint>``: its frame in the parent link (``origin`` 4 × 4), axis, limits, mimic."""

    name: str
    kind: str  # the joint's type attribute: revolute, continuous, fixed, prismatic, ...
    parent: str
    child: str
    origin: np.ndarray
    axis: np.ndarray | None
    lower: float | None
    upper: float | None
    mimic: str | None  # the joint it mimics


@dataclass(frozen=True)
class UrdfTree:
    """A URDF's name, link names and joints, in document order."""

    name: str
    links: list
    joints: list


def _numbers(element, attribute, count, where):
    """Return the ``count`` floats of ``element``'s ``attribute`` (zeros when absent)."""
    text = element.get(attribute)
    if text is None:
        return np.zeros(count)
    parts = text.split()
    try:
        values = np.array([float(p) for p in parts])
    except ValueError:
        values = None
    if values is None or values.shape != (count,):
        raise ValueError(
            f'{where}: <{element.tag} {attribute}="{shorten(text)}"> must be {count} numbers'
        )
    return values


def _optional_number(element, attribute, where):
    text = None if element is None else element.get(attribute)
    if text is None:
        return None
    try:
        return float(text)
    except ValueError:
        raise ValueError(
            f'{where}: <limit {attribute}="{shorten(text)}"> is not a number'
        ) from None


def _link_name(joint, role, where):
    element = joint.find(role)
    name = None if element is None else element.get('link')
    if not name:
        raise ValueError(f'{where} has no <{role} link="...">')
    return name


def _joint(element):
    name = element.get('name')
    if not name:
        raise ValueError('a <joint> has no name')
    where = f"joint '{shorten(name)}'"
    kind = element.get('type')
    if not kind:
        raise ValueError(f'{where} has no type')
    origin = np.eye(4)
    o = element.find('origin')
    if o is not None:
        xyz = _numbers(o, 'xyz', 3, where)
        r, p, y = _numbers(o, 'rpy', 3, where)
        origin[:3, :3] = xyz_fixed_to_matrix(r, p, y)
        origin[:3, 3] = xyz
    a = element.find('axis')
    limit = element.find('limit')
    mimic = element.find('mimic')
    return UrdfJoint(
        name=name,
        kind=kind,
        parent=_link_name(element, 'parent', where),
        child=_link_name(element, 'child', where),
        origin=origin,
        axis=None if a is None else _numbers(a, 'xyz', 3, where),
        lower=_optional_number(limit, 'lower', where),
        upper=_optional_number(limit, 'upper', where),
        mimic=None if mimic is None else (mimic.get('joint') or ''),
    )


def read_urdf_tree(root) -> UrdfTree:
    """Return the :class:`UrdfTree` of a parsed ``<robot>`` element (an lxml element)."""
    links = []
    for element in root.findall('link'):
        name = element.get('name')
        if not name:
            raise ValueError('a <link> has no name')
        links.append(name)
    return UrdfTree(
        name=root.get('name') or '',
        links=links,
        joints=[_joint(element) for element in root.findall('joint')],
    )
