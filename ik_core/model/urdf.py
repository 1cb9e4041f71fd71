"""
Load a revolute chain from URDF into POE form.

yourdfpy parses the URDF (:mod:`ik_core.model.urdf_model`, which adds the checks a robot file
needs); the file or text is read by :mod:`ik_core.model.urdf_source`; the default chain is found
by :mod:`ik_core.model.urdf_arm`.

Conventions
-----------
* The chain runs from ``base_link`` (default: the URDF's single root link) to ``tip_link``
  (default: the end of the arm, :func:`ik_core.model.urdf_arm.arm_tip`: the longest chain of
  moving joints, hand joints left out, ending on its tool frame).  The chain's base frame is
  ``base_link``'s frame; its tool frame is ``tip_link``'s frame.
* Joint origins are URDF ``<origin xyz rpy>``: ``rpy`` are X-Y-Z fixed angles,
  ``R = Rz(y) Ry(p) Rx(r)`` (the robotics cheat sheet).  A joint's ``<axis>`` is in the joint
  frame (URDF default ``1 0 0``); any non-zero axis is normalised (scaled by its largest
  component first, so ``0 1e200 0`` is the y axis).
* Revolute and continuous joints become POE joints; fixed joints are folded into the transforms
  between them.  Prismatic, planar and floating joints and joints of unknown type in the chain
  are refused naming the joint; off the chain they are ignored.
* A mimic joint in the chain (``<mimic joint multiplier offset>``) stays a joint of the chain,
  coupled to its master (``Chain.mimic``, :mod:`ik_core.model.mimic`); one with multiplier 0 is
  fixed at its offset and folded like a fixed joint.  Refused naming the joint: a master that is
  not a moving joint of the chain, mimic joints that loop, and a chain of more than
  :data:`MAX_FREE_JOINTS` moving joints with a mimic joint among them.  Mimic joints off the
  chain are ignored.
* Limits: ``revolute`` uses ``<limit lower upper>`` (an absent bound is unbounded), each within
  ±:data:`~ik_core.model.urdf_model.MAX_ANGLE_RAD`; ``continuous`` is ``(-inf, inf)``.
"""

from __future__ import annotations

import numpy as np

from .chain import Chain
from .mimic import resolve_masters
from .urdf_arm import arm_tip
from .urdf_model import MAX_ANGLE_RAD, read_model, UrdfModel
from .urdf_source import read_urdf_xml
from ..errors import UrdfError
from ..geometry import homogeneous, rodrigues, transform_inverse
from ..text import shorten, shorten_all

SUPPORTED_MOVING = ('revolute', 'continuous')
REJECTED_MOVING = ('prismatic', 'planar', 'floating')
# the most moving joints of a chain with mimic joints: they are solved as joints of their own
# (ik_core.mimic_route), and more than six leave a pose target a continuum of configurations
MAX_FREE_JOINTS = 6


def _select_chain(model: UrdfModel, base_link, tip_link):
    """Return ``(base_link, tip_link, joints)``: yourdfpy's joints from base to tip, in order."""
    if base_link is None:
        if len(model.roots) != 1:
            raise UrdfError(
                f'the URDF has {len(model.roots)} root links {shorten_all(model.roots)}; '
                'set base_link'
            )
        base_link = model.roots[0]
    elif base_link not in model.children:
        raise UrdfError(
            f"base_link '{shorten(base_link)}' is not a link of the URDF (links: "
            f'{shorten_all(model.links)})'
        )
    if tip_link is None:
        tip_link = arm_tip(model, base_link)
    elif tip_link not in model.children:
        raise UrdfError(
            f"tip_link '{shorten(tip_link)}' is not a link of the URDF (links: "
            f'{shorten_all(model.links)})'
        )
    path = []
    link = tip_link
    while link != base_link:
        joint = model.parent_joint.get(link)
        if joint is None:
            raise UrdfError(
                f"tip_link '{shorten(tip_link)}' is not below base_link '{shorten(base_link)}'"
            )
        path.append(joint)
        link = joint.parent
    return base_link, tip_link, path[::-1]


def _check_moving(j):
    """Refuse a joint of the chain that is not a plain revolute or continuous joint."""
    where = f"joint '{shorten(j.name)}'"
    if j.type in REJECTED_MOVING:
        why = (
            ' (SCARA arms and other arms with a prismatic joint are out of scope: '
            "ik_core's families are all-revolute)"
            if j.type == 'prismatic'
            else ''
        )
        raise UrdfError(
            f'{where} is {j.type}; only revolute and continuous joints are supported in the '
            f'chain{why}'
        )
    if j.type not in SUPPORTED_MOVING:
        raise UrdfError(f"{where} has unknown type '{shorten(j.type)}'")


def unit_axis(axis, where):
    """
    Return ``axis`` (3 finite numbers) normalised, without overflow or underflow.

    Scaled by its largest component first; :class:`UrdfError` naming ``where`` if it is zero.
    """
    axis = np.asarray(axis, dtype=float)
    if axis.shape != (3,) or not np.all(np.isfinite(axis)):
        raise UrdfError(f'{where} has an invalid axis {shorten(axis.tolist())}')
    scale = float(np.max(np.abs(axis)))
    if scale == 0.0:
        raise UrdfError(f'{where} has a zero axis (<axis xyz="0 0 0">): it names no direction')
    axis = axis / scale
    return axis / np.linalg.norm(axis)


def _limits(j, where):
    if j.type == 'continuous':
        return -np.inf, np.inf
    lo = None if j.limit is None else j.limit.lower
    hi = None if j.limit is None else j.limit.upper
    lo = -np.inf if lo is None else float(lo)
    hi = np.inf if hi is None else float(hi)
    for bound in (lo, hi):
        if np.isfinite(bound) and abs(bound) > MAX_ANGLE_RAD:
            raise UrdfError(
                f'{where} has limits lower={lo:g} upper={hi:g} beyond ±{MAX_ANGLE_RAD:g} rad '
                '(a joint that turns without bound is type continuous)'
            )
    if lo > hi:
        raise UrdfError(f'{where} has invalid limits lower={lo:g} upper={hi:g}')
    return lo, hi


def _mimic_of(j):
    """``(master, multiplier, offset)`` of a mimic joint (URDF defaults 1 and 0), else None."""
    if j.mimic is None:
        return None
    a = 1.0 if j.mimic.multiplier is None else float(j.mimic.multiplier)
    b = 0.0 if j.mimic.offset is None else float(j.mimic.offset)
    return j.mimic.joint or '', a, b


def _couplings(names, mimics, base_link, tip_link):
    """Return the chain's :class:`~ik_core.model.mimic.Mimic` couplings (UrdfError: refused)."""
    if not mimics:
        return ()
    try:
        mimic = resolve_masters(names, mimics)
    except ValueError as e:
        raise UrdfError(
            f"{e} ('{shorten(base_link)}' to '{shorten(tip_link)}')"
        ) from None
    if len(names) > MAX_FREE_JOINTS:
        raise UrdfError(
            f"joint '{shorten(names[mimic[0].joint])}' mimics joint "
            f"'{shorten(names[mimic[0].master])}': the chain's {len(names)} moving joints, its "
            f'mimic joints solved as joints of their own, are more than the {MAX_FREE_JOINTS} a '
            'pose determines; such a coupled chain reduces to no supported family'
        )
    return mimic


def _chain(model, base_link, tip_link, joints):
    T = np.eye(4)
    axes, points, names, limits, mimics = [], [], [], [], {}
    for j in joints:
        if j.origin is not None:  # bounded numbers (urdf_model): a product of them is finite
            T = T @ j.origin
        if j.type == 'fixed':
            continue
        _check_moving(j)
        where = f"joint '{shorten(j.name)}'"
        axis = unit_axis(j.axis, where)
        mimic = _mimic_of(j)
        if mimic is not None and mimic[1] == 0.0:  # a joint held at its offset: a fixed joint
            T = T @ homogeneous(rodrigues(axis, mimic[2]), np.zeros(3))
            continue
        axes.append(T[:3, :3] @ axis)
        points.append(T[:3, 3].copy())
        names.append(j.name)
        limits.append(_limits(j, where))
        if mimic is not None:
            mimics[j.name] = mimic
    if not axes:
        raise UrdfError(
            f"no revolute joint between '{shorten(base_link)}' and '{shorten(tip_link)}'"
        )
    chain = Chain(
        axes,
        points,
        T,
        joint_names=names,
        limits=limits,
        base_link=base_link,
        tip_link=tip_link,
        name=model.name,
        mimic=_couplings(names, mimics, base_link, tip_link),
    )
    chain.fixed_frames = _fixed_frames(model, base_link)
    return chain


def load_urdf(path_or_xml, base_link=None, tip_link=None) -> Chain:
    """
    Return a :class:`Chain` from a URDF file path or URDF XML text.

    Parameters
    ----------
    path_or_xml : str, bytes or os.PathLike
        A URDF file, or the XML text itself (a ``str`` starting with ``<``, parsed from its
        characters; ``bytes``, parsed as a document).
    base_link : str, optional
        The chain's first link; the tree's root by default.
    tip_link : str, optional
        The chain's last link; by default the end of the arm below ``base_link``
        (:mod:`ik_core.model.urdf_arm`).

    Returns
    -------
    Chain
        The revolute and continuous joints from ``base_link`` to ``tip_link`` in POE form,
        in ``base_link``'s frame, with the URDF's joint names and limits.

    Raises
    ------
    UrdfError
        A ``ValueError`` of one line naming the file and the joint or link at fault: not a
        regular file or too large, not XML, a number urdfdom would not read, repeated names,
        no joints, a loop, a missing link, an ambiguous tip, a prismatic/planar/floating joint
        or an unsolvable mimic joint in the chain, a zero axis, limits beyond the bound, a
        chain with no revolute joint.

    """
    root, label = read_urdf_xml(path_or_xml)
    try:
        model = read_model(root)
        return _chain(model, *_select_chain(model, base_link, tip_link))
    except UrdfError as e:
        raise UrdfError(f'{label}: {e}') from None


def _fixed_frames(model, base_link):
    """
    Links joined to ``base_link`` by fixed joints only: ``{link: pose of the link in base_link}``.

    Targets given in such a frame can be moved into the base frame without tf2.
    """
    out = {base_link: np.eye(4)}
    stack = [base_link]
    while stack:
        link = stack.pop()
        up = model.parent_joint.get(link)
        steps = [(j.child, j, False) for j in model.children[link] if j.type == 'fixed']
        if up is not None and up.type == 'fixed':
            steps.append((up.parent, up, True))
        for other, j, inverse in steps:
            if other in out:
                continue
            origin = np.eye(4) if j.origin is None else j.origin
            out[other] = out[link] @ (transform_inverse(origin) if inverse else origin)
            stack.append(other)
    return out
