"""
Redundant arms (more than six joints): which joints may be held so that a solvable 6R remains.

A 7R arm has a one-parameter family of solutions for a pose (its self-motion); holding one
joint at a value leaves a 6R chain (:func:`ik_core.model.held.held_chain`) that one of the
solvers may support, and whether one does depends on the arm's geometry: on a Franka Panda,
holding joint 7 leaves joints 1–6, whose first three axes meet (a spherical shoulder,
solved reversed); holding joint 3 of a KUKA iiwa leaves axes 1 and 2 meeting before a
spherical wrist.  A joint counts as holdable when the chain that remains is supported at
both of :data:`PROBE_VALUES` (generic angles: a family that holds only at special values of
the held joint is not offered) and is not degenerate: a 6R whose first three axes meet in one
point and whose last three do (holding joint 4 of an iiwa) keeps the distance between the
two points fixed, so a pose is reached by a one-parameter family or not at all.
"""

from __future__ import annotations

from ..errors import UnsupportedChain
from ..model.families import classify_chain, SPHERICAL_WRIST
from ..model.held import held_chain
from ..model.reversal import reversed_chain

PROBE_VALUES = (0.4137, -1.2931)  # rad, generic angles of the held joint


def hold_refusal(chain, index, solver, structure_tolerance):
    """None if holding joint ``index`` leaves a 6R that ``solver`` supports, else the reason."""
    from . import choose_solver  # this module is imported by solvers/__init__ on demand

    for v in PROBE_VALUES:
        sub = held_chain(chain, {index: v})
        try:
            choose_solver(sub, solver, structure_tolerance)
        except UnsupportedChain as e:
            return f'at {chain.joint_names[index]} = {v:g} rad: {e.reason}'
        why = degenerate_6r(sub)
        if why:
            return f'at {chain.joint_names[index]} = {v:g} rad: {why}'
    return None


def degenerate_6r(chain):
    """
    Return why a 6R chain that a solver supports still has no finite set of branches.

    ``''`` when it has one; cached per chain.
    """
    return chain.cache.once('degenerate_6r', lambda: _degenerate_6r(chain))


def _degenerate_6r(chain):
    if chain.n != 6 or classify_chain(chain).name != SPHERICAL_WRIST:
        return ''
    if classify_chain(reversed_chain(chain)).name != SPHERICAL_WRIST:
        return ''
    return (
        'its first three axes meet in one point and so do its last three: the distance between '
        'the two points never changes, so a pose is reached by a one-parameter family of '
        'configurations (a free joint) or not at all'
    )


def holdable_joints(chain, solver='auto', structure_tolerance=1e-3):
    """
    Return the 0-based indices of the joints of a 7-joint ``chain`` that may be held (module doc).

    The list is cached per chain.
    """
    return chain.cache.get(
        'holdable',
        (solver, structure_tolerance),
        lambda: [
            i
            for i in range(chain.n)
            if hold_refusal(chain, i, solver, structure_tolerance) is None
        ],
    )


def holdable_words(chain, solver='auto', structure_tolerance=1e-3):
    """Return the holdable joints in words: ``"joint3, joint7"``, or ``"none"``."""
    joints = holdable_joints(chain, solver, structure_tolerance) if chain.n == 7 else []
    return ', '.join(repr(chain.joint_names[i]) for i in joints) if joints else 'none'


def redundant_refusal(chain, solver, structure_tolerance):
    """Why a chain of more than six joints is not solved as it is, and what to hold instead."""
    if chain.n != 7:
        return (
            f'{chain.n} joints: hold {chain.n - 6} of them with fixed_joints={{name: radians}} '
            'so that six remain'
        )
    return (
        f'7 joints are redundant (a pose leaves a one-parameter self-motion): hold one with '
        f'fixed_joints={{name: radians}} (or sweep it with self_motion); joints that leave a '
        f'solvable 6R: {holdable_words(chain, solver, structure_tolerance)}'
    )
