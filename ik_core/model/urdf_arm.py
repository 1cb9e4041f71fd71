"""
The default chain of a URDF: from its base to the end of the arm, when no ``tip_link`` is given.

Makers' files hang more than the arm on the tree: frames on fixed joints (ROS-Industrial's
``base`` off ``base_link``, ``flange`` and ``tool0`` after the last link), a hand with fingers
(Franka's ``panda_hand`` and its two finger joints), cameras.  :func:`arm_tip` finds the arm:

1. **Hand joints are not the arm's**: a moving joint whose name holds ``finger``, ``gripper``
   or ``hand`` (any case), and everything below it, is left out.
2. **The longest chain of moving joints**: from the base, follow at each link the branch with
   the most moving joints below it (fixed joints count zero, so a leaf on a fixed joint never
   competes with the arm).  Where two or more branches tie:

   * if the chain above has more moving joints than each of them, they are the fingers of a
     hand on the tool link (side branches of equal length), and the arm ends above them;
   * else the tip is ambiguous (two arms on one torso): :class:`~ik_core.errors.UrdfError`
     naming the end of each chain.

3. **The tool frame on that chain's end**: among the links fixed to the last moving joint's
   child (its fixed tail, reached through fixed joints only), the first (nearest) named
   ``*tool0``, then ``*end_effector*``, then ``*flange``; if there is none, the tail is followed
   while it has one branch, to its leaf (Franka's ``panda_hand_tcp``) or to the link where it
   branches.

The search is linear in the size of the tree.
"""

from __future__ import annotations

from ..errors import UrdfError
from ..text import shorten, shorten_all

HAND_WORDS = ('finger', 'gripper', 'hand')
# the tool frames a chain prefers to end on, in order: a test on the lower-case link name
TOOL_FRAMES = (
    lambda name: name.endswith('tool0'),
    lambda name: 'end_effector' in name,
    lambda name: name.endswith('flange'),
)


def is_moving(joint) -> bool:
    """Whether ``joint`` (yourdfpy's) moves: any type but ``fixed``."""
    return joint.type != 'fixed'


def is_hand_joint(joint) -> bool:
    """Whether ``joint`` is a hand's or a gripper's: moving, its name holding a hand word."""
    name = joint.name.lower()
    return is_moving(joint) and any(word in name for word in HAND_WORDS)


def _arm_joints(model, link):
    return [j for j in model.children[link] if not is_hand_joint(j)]


def _moving_heights(model, base):
    """``{link: most moving joints on a path down from it}``, for the links below ``base``."""
    order, stack = [], [base]
    while stack:  # depth-first preorder: every link before its children
        link = stack.pop()
        order.append(link)
        stack.extend(j.child for j in _arm_joints(model, link))
    height = {}
    for link in reversed(order):
        height[link] = max(
            (height[j.child] + is_moving(j) for j in _arm_joints(model, link)), default=0
        )
    return height


def _walk(model, height, link, moving, on_tie):
    """
    Follow the longest moving chain down from ``link`` (``moving`` joints above it).

    Returns ``(last, moving)``: the child of the chain's last moving joint (``link`` if there
    is none below it) and the chain's moving joints.  ``on_tie(link, joints, moving)`` is
    called where branches tie and are not a hand's; it returns the joint to follow.
    """
    last = link
    while True:
        carrying = [
            (height[j.child] + is_moving(j), j)
            for j in _arm_joints(model, link)
            if height[j.child] + is_moving(j) > 0
        ]
        if not carrying:
            return last, moving
        best = max(c for c, _ in carrying)
        top = [j for c, j in carrying if c == best]
        if len(top) > 1:
            if moving > best:  # a hand's fingers off the tool link: the arm ends above them
                return last, moving
            joint = on_tie(link, top, moving)
        else:
            joint = top[0]
        link = joint.child
        if is_moving(joint):
            moving += 1
            last = link


def _tool_frame(model, last):
    """Return the tip in the fixed tail of ``last``: a preferred tool frame, else its end."""
    tail, queue = [], [last]
    for link in queue:  # breadth first: nearest first
        tail.append(link)
        queue.extend(j.child for j in model.children[link] if not is_moving(j))
    for preferred in TOOL_FRAMES:
        found = next((lk for lk in tail if preferred(lk.lower())), None)
        if found is not None:
            return found
    link = last
    while True:
        fixed = [j for j in model.children[link] if not is_moving(j)]
        if len(fixed) != 1:
            return link
        link = fixed[0].child


def arm_tip(model, base_link) -> str:
    """
    Return the default ``tip_link`` below ``base_link`` (the rule of this module).

    :class:`UrdfError` if no moving joint is below ``base_link``, or two moving chains of
    equal length are (naming both).
    """
    height = _moving_heights(model, base_link)

    def ambiguous(link, joints, moving):
        ends = [
            _tool_frame(model, _walk(model, height, j.child, moving + is_moving(j), first)[0])
            for j in joints
        ]
        length = moving + height[joints[0].child] + is_moving(joints[0])
        raise UrdfError(
            f"{len(joints)} moving chains of {length} joint{'s' if length > 1 else ''} "
            f"below '{shorten(base_link)}' (branching at '{shorten(link)}') end in "
            f'{shorten_all(ends)}: the tip is ambiguous; set tip_link'
        )

    def first(link, joints, moving):
        return joints[0]

    last, moving = _walk(model, height, base_link, 0, ambiguous)
    if moving == 0:
        raise UrdfError(
            f"no moving joint below '{shorten(base_link)}' (hand joints, named "
            f"{'/'.join(HAND_WORDS)}, are not an arm's); set base_link and tip_link"
        )
    return _tool_frame(model, last)
