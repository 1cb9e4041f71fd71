"""
A URDF's kinematic tree as yourdfpy parses it, with the checks a robot file needs.

yourdfpy (the product card's URDF package) parses the ``<robot>`` element into its model
(``yourdfpy.Robot``: links, and joints with type, parent, child, ``origin`` 4 × 4, ``axis``,
``limit``, ``mimic``); :class:`UrdfModel` holds that model and its tree.  yourdfpy is imported
on the first load: it imports trimesh, which imports every optional package of its own it finds
(scipy.spatial, networkx, shapely, rtree, embree, PIL, ...), about a second and 60 MB; a process
that never loads a URDF does not pay it, and one that never loads a mesh can hide those packages
first (:func:`import_yourdfpy_without_meshes`, as the node and the CLI do; ``bench/urdf_load.py``
measures both).

What yourdfpy does not check, and a robot file needs, is checked here:

* **Numbers as urdfdom reads them** (:func:`check_joint_numbers`, before yourdfpy sees them):
  the numbers of a joint's ``<origin>``, ``<axis>``, ``<limit>`` and ``<mimic>`` are ASCII
  C-locale decimals (``-1.5``, ``.5``, ``2e-3``), finite.  Python's ``float`` also takes
  ``1_0``, ``inf``, ``nan`` and non-ASCII digits (``١٢``); urdfdom does not, and neither does
  this reader.  Origin coordinates are bounded by :data:`MAX_ORIGIN_M`, angles by
  :data:`MAX_ANGLE_RAD`: finite but absurd values (``1e300``) are refused, not carried into FK.
* **Names**: every link and joint has one, and no two links (no two joints) share it.
* **A tree**: every joint's links exist, no link has two parent joints, no closed loop.

Every refusal is a :class:`~ik_core.errors.UrdfError` naming the element at fault (the caller
adds the file), with outside text shortened (:func:`ik_core.text.shorten`).  The checks and the
tree are linear in the number of links and joints.
"""

from __future__ import annotations

from dataclasses import dataclass
import math
import re

from ..errors import UrdfError
from ..text import shorten, shorten_all

# m: the largest |coordinate| of a joint's <origin xyz>; real arms are metres, the largest
# kilometres; beyond this a number is a typo or an attack, and its FK would lose all precision
MAX_ORIGIN_M = 1e6
# rad: the largest |angle| of an <origin rpy> or a joint limit (159 turns); wider limits give
# no arm anything a continuous joint does not, and their 2π copies multiply branches
MAX_ANGLE_RAD = 1e3
# the largest |multiplier| of a <mimic>: gear ratios between joints are small numbers
MAX_MIMIC_MULTIPLIER = 1e3

# one number as urdfdom's strToDouble reads it (an istream in the classic "C" locale): ASCII
# digits, an optional sign, point and exponent; no inf, nan, hex, underscores or other digits
_DECIMAL = re.compile(r'[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?', re.ASCII)
_SPACE = re.compile(r'[ \t\r\n]+')
_GRAMMAR = 'decimal numbers as urdfdom reads them, such as -1.5 or 2e-3'

# {element: ((attribute, count, bound, unit), ...)}: a joint's numbers checked before yourdfpy
_JOINT_NUMBERS = {
    'origin': (('xyz', 3, MAX_ORIGIN_M, 'm'), ('rpy', 3, MAX_ANGLE_RAD, 'rad')),
    'axis': (('xyz', 3, None, ''),),
    'limit': tuple((name, 1, None, '') for name in ('lower', 'upper', 'effort', 'velocity')),
    'mimic': (('multiplier', 1, MAX_MIMIC_MULTIPLIER, ''), ('offset', 1, MAX_ANGLE_RAD, 'rad')),
}


def parse_decimals(text, count):
    """
    Return the ``count`` floats of the attribute text ``text``, read as urdfdom reads them.

    :class:`UrdfError` saying why not (the caller names the attribute).
    """
    parts = _SPACE.split(text.strip(' \t\r\n'))
    if len(parts) != count or not all(_DECIMAL.fullmatch(p) for p in parts):
        what = f'must be {count} numbers' if count > 1 else 'is not a number'
        raise UrdfError(f'{what} ({_GRAMMAR})')
    values = [float(p) for p in parts]
    if not all(math.isfinite(v) for v in values):
        raise UrdfError('is out of range (not a finite number)')
    return values


def _joint_label(element):
    name = element.get('name')
    if not name:
        raise UrdfError('a <joint> has no name')
    return f"joint '{shorten(name)}'"


def _check_numbers(where, sub):
    """Refuse the numbers of ``sub``, one of a joint's elements, that urdfdom would not read."""
    for attribute, count, bound, unit in _JOINT_NUMBERS[sub.tag]:
        text = sub.get(attribute)
        if text is None:
            continue
        try:
            values = parse_decimals(text, count)
        except UrdfError as e:
            raise UrdfError(f'{where}: <{sub.tag} {attribute}="{shorten(text)}"> {e}') from None
        if bound is not None and any(abs(v) > bound for v in values):
            raise UrdfError(
                f'{where}: <{sub.tag} {attribute}="{shorten(text)}"> is beyond ±{bound:g} {unit}'
            )


def check_joint_numbers(root):
    """Refuse a ``<joint>`` whose kinematic numbers or links urdfdom would not read."""
    for element in root.iterfind('link'):
        if not element.get('name'):
            raise UrdfError('a <link> has no name')
    for joint in root.iterfind('joint'):
        where = _joint_label(joint)
        if not joint.get('type'):
            raise UrdfError(f'{where} has no type')
        seen = set()
        for sub in joint:  # the first of each element is the one read, as yourdfpy reads it
            tag = sub.tag
            if tag in seen:
                continue
            seen.add(tag)
            if tag in _JOINT_NUMBERS:
                _check_numbers(where, sub)
        for role in ('parent', 'child'):
            sub = joint.find(role)
            if sub is None or not sub.get('link'):
                raise UrdfError(f'{where} has no <{role} link="...">')


# trimesh's optional packages: it imports each one it finds, and falls back without it
TRIMESH_OPTIONAL = (
    'scipy.spatial', 'scipy.sparse', 'scipy.optimize', 'scipy.interpolate', 'scipy.ndimage',
    'scipy.stats', 'scipy.signal', 'scipy.cluster', 'networkx', 'shapely', 'rtree', 'embreex',
    'manifold3d', 'mapbox_earcut', 'PIL', 'svg', 'xxhash', 'charset_normalizer', 'sympy',
    'pyglet', 'jsonschema', 'requests', 'httpx', 'collada', 'meshio', 'openctm', 'colorlog',
)


def import_yourdfpy_without_meshes():
    """
    Import yourdfpy with trimesh's optional packages (:data:`TRIMESH_OPTIONAL`) hidden.

    For a process that owns its imports and never loads a mesh (the node, the CLI): a URDF is
    read as kinematics only, so trimesh's geometry packages are never used, and hiding them
    makes the import about 0.1 s and 10 MB instead of about a second and 60 MB.  They stay
    importable afterwards; trimesh in this process keeps its fallbacks for them.  Nothing is
    hidden when yourdfpy is imported already.
    """
    import sys

    if 'yourdfpy' in sys.modules:
        return
    hidden = [name for name in TRIMESH_OPTIONAL if name not in sys.modules]
    for name in hidden:
        sys.modules[name] = None  # import raises ImportError, find_spec returns None
    try:
        import yourdfpy  # noqa: F401
    finally:
        for name in hidden:
            if sys.modules.get(name, 0) is None:
                del sys.modules[name]


def _yourdfpy_robot(root):
    """Return yourdfpy's model (``yourdfpy.Robot``) of the checked ``<robot>`` element."""
    from yourdfpy import URDF

    if root.get('name') is None:  # yourdfpy requires one; urdfdom's name is only a label
        root.set('name', '')
    try:
        # the parsing step of URDF.load, given the element parsed here: URDF.load would parse
        # the text again with entity resolution on, and retry malformed XML in recover mode
        return URDF._parse_robot(xml_element=root)
    except (ValueError, TypeError, KeyError, AttributeError, IndexError) as e:
        raise UrdfError(f'yourdfpy cannot read it: {shorten(e, 200)}') from None


def _repeated(names):
    seen, repeated = set(), []
    for name in names:
        if name in seen and name not in repeated:
            repeated.append(name)
        seen.add(name)
    return repeated


@dataclass
class UrdfModel:
    """
    A URDF's tree: yourdfpy's model and the maps of its tree.

    ``robot``: the ``yourdfpy.Robot``; ``links``: the link names in document order;
    ``joints``: yourdfpy's joints in document order (``joint.mimic`` is yourdfpy's
    ``Mimic(joint, multiplier, offset)`` or ``None``); ``parent_joint``: ``{link: the joint
    whose child it is}``; ``children``: ``{link: the joints whose parent it is}``; ``roots``:
    the links without a parent joint.
    """

    robot: object
    links: list
    joints: list
    parent_joint: dict
    children: dict
    roots: list

    @property
    def name(self):
        """Return the ``<robot name>`` (empty when the file gives none)."""
        return self.robot.name or ''


def read_model(root) -> UrdfModel:
    """Return the :class:`UrdfModel` of a ``<robot>`` element; :class:`UrdfError` if refused."""
    check_joint_numbers(root)
    robot = _yourdfpy_robot(root)
    links = [lk.name for lk in robot.links]
    joints = list(robot.joints)
    for kind, names in (('link', links), ('joint', [j.name for j in joints])):
        repeated = _repeated(names)
        if repeated:
            raise UrdfError(
                f'{kind} names repeated: {shorten_all(repeated)}; every {kind} needs a name '
                'of its own'
            )
    if not joints:
        raise UrdfError('the URDF has no joints')
    link_set = set(links)
    parent_joint, children = {}, {lk: [] for lk in links}
    for j in joints:
        for role, lk in (('parent', j.parent), ('child', j.child)):
            if lk not in link_set:
                raise UrdfError(
                    f"joint '{shorten(j.name)}' names {role} link '{shorten(lk)}', which does "
                    'not exist'
                )
        if j.child in parent_joint:
            raise UrdfError(
                f"link '{shorten(j.child)}' has two parent joints "
                f"('{shorten(parent_joint[j.child].name)}' and '{shorten(j.name)}'): a URDF must "
                'be a tree (closed loops are not allowed)'
            )
        parent_joint[j.child] = j
        children[j.parent].append(j)
    roots = [lk for lk in links if lk not in parent_joint]
    _check_no_loop(links, roots, parent_joint, children)
    return UrdfModel(robot, links, joints, parent_joint, children, roots)


def _check_no_loop(links, roots, parent_joint, children):
    """Every link is reached from a root: else some joints form a closed loop."""
    reached, stack = set(roots), list(roots)
    while stack:
        for j in children[stack.pop()]:
            if j.child not in reached:
                reached.add(j.child)
                stack.append(j.child)
    if len(reached) == len(links):
        return
    link = next(lk for lk in links if lk not in reached)
    seen = set()
    while link not in seen:  # up from an unreached link: its parents end on the loop
        seen.add(link)
        link = parent_joint[link].parent
    raise UrdfError(f"the joints form a closed loop through link '{shorten(link)}'")
