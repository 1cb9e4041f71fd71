"""
Load a revolute chain from URDF into POE form.

The XML is parsed with lxml and its kinematic elements read by :mod:`ik_core.model.urdf_xml`.

Conventions
-----------
* The chain runs from ``base_link`` (default: the URDF's single root link)
  to ``tip_link`` (default: the single leaf below the base).  The chain's
  base frame is ``base_link``'s frame; its tool frame is ``tip_link``'s frame.
* Joint origins are URDF ``<origin xyz rpy>``: ``rpy`` are X-Y-Z fixed
  angles, ``R = Rz(y) Ry(p) Rx(r)`` (the robotics cheat sheet).  A joint's ``<axis>`` is in
  the joint frame (URDF default ``1 0 0``) and is normalised.
* Revolute and continuous joints become POE joints; fixed joints are folded
  into the transforms between them.  Prismatic, planar and floating joints,
  and mimic joints, are rejected with a ``ValueError`` naming the joint.
* Limits: ``revolute`` uses ``<limit lower upper>``; ``continuous`` is
  ``(-inf, inf)``.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from .chain import Chain
from .urdf_xml import read_urdf_tree, UrdfTree
from ..geometry import transform_inverse
from ..text import shorten, shorten_all

SUPPORTED_MOVING = ('revolute', 'continuous')
REJECTED_MOVING = ('prismatic', 'planar', 'floating')


def _read_urdf_text(path_or_xml) -> tuple[bytes, str]:
    """Return the URDF as bytes and a label for messages (the path, or '<xml string>')."""
    if isinstance(path_or_xml, bytes):
        return path_or_xml, '<xml string>'
    if isinstance(path_or_xml, Path) or (
        isinstance(path_or_xml, str) and not path_or_xml.lstrip().startswith('<')
    ):
        path = os.fspath(path_or_xml)
        if os.path.isdir(path):
            raise ValueError(f'URDF file {path!r} is a directory, not a file')
        if not os.path.isfile(path):
            raise ValueError(
                f'URDF file {path!r} does not exist (and the argument is not URDF XML text)'
            )
        try:
            with open(path, 'rb') as f:
                return f.read(), path
        except OSError as e:  # unreadable (permissions, I/O)
            raise ValueError(f'URDF file {path!r} cannot be read: {e.strerror or e}') from None
    if isinstance(path_or_xml, str):
        return path_or_xml.encode('utf-8'), '<xml string>'
    raise ValueError(f'load_urdf takes a path or URDF XML text, got {type(path_or_xml).__name__}')


def _parse(text: bytes, label: str) -> UrdfTree:
    from lxml import etree

    try:
        root = etree.fromstring(text, parser=etree.XMLParser(remove_blank_text=True))
    except etree.XMLSyntaxError as e:
        raise ValueError(f'{label}: URDF is not well-formed XML: {e}') from None
    if root.tag != 'robot':
        raise ValueError(f'{label}: URDF root element must be <robot>, got <{shorten(root.tag)}>')
    try:
        return read_urdf_tree(root)
    except ValueError as e:
        raise ValueError(f'{label}: {e}') from None


def _chain_joints(robot, base_link, tip_link, label):
    """Return the URDF joints from ``base_link`` down to ``tip_link``, in order."""
    links = list(robot.links)
    link_set = set(links)
    parent_joint = {}
    for j in robot.joints:
        for role, lk in (('parent', j.parent), ('child', j.child)):
            if lk not in link_set:
                raise ValueError(
                    f"{label}: joint '{shorten(j.name)}' names {role} link '{shorten(lk)}', "
                    'which does not exist'
                )
        if j.child in parent_joint:
            raise ValueError(
                f"{label}: link '{shorten(j.child)}' has two parent joints "
                f"('{shorten(parent_joint[j.child].name)}' and '{shorten(j.name)}'): "
                'a URDF must be a tree (closed loops are not allowed)'
            )
        parent_joint[j.child] = j
    if not robot.joints:
        raise ValueError(f'{label}: the URDF has no joints')
    # Cycle check: walking up from any link must end at a root.
    for lk in links:
        seen = set()
        cur = lk
        while cur in parent_joint:
            if cur in seen:
                raise ValueError(
                    f"{label}: the joints form a closed loop through link '{shorten(cur)}'"
                )
            seen.add(cur)
            cur = parent_joint[cur].parent
    roots = [lk for lk in links if lk not in parent_joint]
    if base_link is None:
        if len(roots) != 1:
            raise ValueError(
                f'{label}: the URDF has {len(roots)} root links {shorten_all(roots)}; set '
                'base_link'
            )
        base_link = roots[0]
    elif base_link not in link_set:
        raise ValueError(
            f"{label}: base_link '{shorten(base_link)}' is not a link of the URDF (links: "
            f'{shorten_all(links)})'
        )
    children = {}
    for j in robot.joints:
        children.setdefault(j.parent, []).append(j.child)
    if tip_link is None:
        leaves, stack = [], [base_link]
        while stack:
            lk = stack.pop()
            kids = children.get(lk, [])
            if not kids and lk != base_link:
                leaves.append(lk)
            stack.extend(kids)
        if len(leaves) != 1:
            raise ValueError(
                f"{label}: {len(leaves)} leaf links below '{shorten(base_link)}' "
                f'{shorten_all(sorted(leaves))}: the '
                'tip is ambiguous; set tip_link'
            )
        tip_link = leaves[0]
    elif tip_link not in link_set:
        raise ValueError(
            f"{label}: tip_link '{shorten(tip_link)}' is not a link of the URDF (links: "
            f'{shorten_all(links)})'
        )
    path = []
    cur = tip_link
    while cur != base_link:
        if cur not in parent_joint:
            raise ValueError(
                f"{label}: tip_link '{shorten(tip_link)}' is not below base_link "
                f"'{shorten(base_link)}'"
            )
        j = parent_joint[cur]
        path.append(j)
        cur = j.parent
    return base_link, tip_link, path[::-1]


def load_urdf(path_or_xml, base_link=None, tip_link=None) -> Chain:
    """
    Return a :class:`Chain` from a URDF file path or URDF XML text.

    Parameters
    ----------
    path_or_xml : str or os.PathLike
        A URDF file, or the XML text itself.
    base_link : str, optional
        The chain's first link; the tree's root by default.
    tip_link : str, optional
        The chain's last link; the one leaf below ``base_link`` by default.

    Returns
    -------
    Chain
        The revolute and continuous joints from ``base_link`` to ``tip_link`` in POE form,
        in ``base_link``'s frame, with the URDF's joint names and limits.

    Raises
    ------
    ValueError
        For every problem, naming the file and the joint or link at fault: not XML, no
        joints, a loop, a missing link, an ambiguous tip, a prismatic/planar/floating or mimic
        joint in the chain, a zero or non-finite axis, a chain with no revolute joint.

    """
    text, label = _read_urdf_text(path_or_xml)
    robot = _parse(text, label)
    base_link, tip_link, joints = _chain_joints(robot, base_link, tip_link, label)
    T = np.eye(4)
    axes, points, names, limits = [], [], [], []
    for j in joints:
        origin = j.origin
        if not np.all(np.isfinite(origin)):
            raise ValueError(f"{label}: joint '{shorten(j.name)}' has a non-finite <origin>")
        T = T @ origin
        if j.kind == 'fixed':
            continue
        if j.kind in REJECTED_MOVING:
            why = (
                ' (SCARA arms and other arms with a prismatic joint are out of scope: '
                "ik_core's families are all-revolute)"
                if j.kind == 'prismatic'
                else ''
            )
            raise ValueError(
                f"{label}: joint '{shorten(j.name)}' is {j.kind}; only revolute and "
                f'continuous joints are supported in the chain{why}'
            )
        if j.kind not in SUPPORTED_MOVING:
            raise ValueError(
                f"{label}: joint '{shorten(j.name)}' has unknown type '{shorten(j.kind)}'"
            )
        if j.mimic is not None:
            raise ValueError(
                f"{label}: joint '{shorten(j.name)}' mimics joint '{shorten(j.mimic)}'; mimic "
                'joints inside the chain are not supported'
            )
        axis = np.asarray(j.axis if j.axis is not None else [1.0, 0.0, 0.0], dtype=float)
        if axis.shape != (3,) or not np.all(np.isfinite(axis)):
            raise ValueError(
                f"{label}: joint '{shorten(j.name)}' has an invalid axis {axis.tolist()}"
            )
        norm = float(np.linalg.norm(axis))
        if norm < 1e-12:
            raise ValueError(f"{label}: joint '{shorten(j.name)}' has a zero axis")
        axes.append(T[:3, :3] @ (axis / norm))
        points.append(T[:3, 3].copy())
        names.append(j.name)
        if j.kind == 'continuous':
            limits.append((-np.inf, np.inf))
        else:
            lo = -np.inf if j.lower is None else j.lower
            hi = np.inf if j.upper is None else j.upper
            if np.isnan(lo) or np.isnan(hi) or lo > hi:
                raise ValueError(
                    f"{label}: joint '{shorten(j.name)}' has invalid limits lower={lo} upper={hi}"
                )
            limits.append((lo, hi))
    if not axes:
        raise ValueError(
            f"{label}: no revolute joint between '{shorten(base_link)}' and "
            f"'{shorten(tip_link)}'"
        )
    name = robot.name or ''
    chain = Chain(
        axes,
        points,
        T,
        joint_names=names,
        limits=limits,
        base_link=base_link,
        tip_link=tip_link,
        name=name,
    )
    chain.fixed_frames = _fixed_frames(robot, base_link)
    return chain


def _fixed_frames(robot, base_link):
    """
    Links joined to ``base_link`` by fixed joints only: ``{link: pose of the link in base_link}``.

    Targets given in such a frame can be moved into the base frame without tf2.
    """
    out = {base_link: np.eye(4)}
    fixed = [j for j in robot.joints if j.kind == 'fixed']
    changed = True
    while changed:
        changed = False
        for j in fixed:
            origin = j.origin
            if j.parent in out and j.child not in out:
                out[j.child] = out[j.parent] @ origin
                changed = True
            elif j.child in out and j.parent not in out:
                out[j.parent] = out[j.child] @ transform_inverse(origin)
                changed = True
    return out
