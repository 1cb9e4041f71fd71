"""
Angles and held joints as the command lines (``python -m ik_core``, ``ik_stream``) take them.

One convention, the node's and the API's: angles are read and printed in radians; a person
who prefers degrees passes ``--degrees``, and then every angle the command reads (``--hold``
values, a pose's roll-pitch-yaw, ``--jump``) and prints (branches, joint steps) is in degrees.
Pictures label their angles in degrees either way.

``--hold NAME=VALUE`` (repeatable) holds a joint at VALUE, which is how a 7-joint arm is solved
from the command line (``fixed_joints`` of :func:`ik_core.solve`).  The refusals of such a hold
are worded here, in the options' terms, since ik_core's own messages speak of
``fixed_joints={name: radians}`` for the API's users.
"""

from __future__ import annotations

import math

import numpy as np

JUMP_DEFAULT_RAD = math.radians(10.0)  # a larger joint change between steps is a jump


class AngleUnit:
    """Radians (``degrees=False``) or degrees: how a command reads and prints its angles."""

    def __init__(self, degrees=False):
        self.degrees = bool(degrees)
        self.symbol = 'deg' if self.degrees else 'rad'
        self.word = 'degrees' if self.degrees else 'radians'
        self.decimals = 3 if self.degrees else 5  # about the same resolution: 1.7e-5 rad

    def show(self, rad):
        """Return ``rad`` (radians, scalar or array) in this unit."""
        return np.degrees(rad) if self.degrees else np.asarray(rad, dtype=float)

    def read(self, value):
        """Return ``value``, given in this unit, in radians."""
        return math.radians(value) if self.degrees else float(value)

    def text(self, rad, decimals=None):
        """Return ``rad`` as ``'<number> <symbol>'``."""
        d = self.decimals if decimals is None else decimals
        return f'{float(self.show(rad)):.{d}f} {self.symbol}'


def add_degrees_argument(parser):
    """Add ``--degrees`` to ``parser``."""
    parser.add_argument(
        '--degrees',
        action='store_true',
        help='read and print angles in degrees (default: radians, as the node and the API)',
    )


def add_hold_argument(parser):
    """Add ``--hold NAME=VALUE`` (repeatable) to ``parser``."""
    parser.add_argument(
        '--hold',
        action='append',
        default=[],
        metavar='NAME=VALUE',
        help='hold joint NAME at VALUE (radians; degrees with --degrees), repeatable: how a '
        '7-joint arm is solved',
    )


def parse_holds(items, unit=None):
    """
    Return ``{joint name: radians}`` from ``--hold NAME=VALUE`` items, ``unit`` the VALUE's.

    ``ValueError`` in the option's terms for an item that is not NAME=VALUE with a finite
    number, or a joint given twice.
    """
    unit = unit or AngleUnit()
    out = {}
    for item in items:
        name, sep, value = item.partition('=')
        try:
            v = float(value)
        except ValueError:
            v = math.nan
        if not sep or not name or not math.isfinite(v):
            raise ValueError(f'--hold takes NAME=VALUE ({unit.word}, finite), got {item!r}')
        if name in out:
            raise ValueError(f'--hold: joint {name!r} is given twice')
        out[name] = unit.read(v)
    return out


def check_holds(chain, holds, solver='auto', respect_limits=True, unit=None):
    """
    Refuse, in the options' terms, holds that ik_core would refuse with its API's words.

    ``ValueError`` for a joint name the chain does not have, a value outside the joint's
    limits (when they are respected), or an arm of more than six joints with fewer than
    ``n - 6`` joints held (naming the joints a 7-joint arm may hold).
    """
    from .model.chain import LIMIT_TOLERANCE
    from .solvers.redundancy import holdable_words

    unit = unit or AngleUnit()
    for name, v in holds.items():
        if name not in chain.joint_names:
            raise ValueError(
                f'--hold {name}=...: the chain has no joint {name!r} (its joints: '
                f'{", ".join(chain.joint_names)})'
            )
        lo, hi = chain.limits[chain.joint_names.index(name)].tolist()
        if respect_limits and not lo - LIMIT_TOLERANCE <= v <= hi + LIMIT_TOLERANCE:
            d = unit.decimals
            raise ValueError(
                f"--hold {name}={float(unit.show(v)):.{d}f}: outside the joint's limits "
                f'[{float(unit.show(lo)):.{d}f}, {float(unit.show(hi)):.{d}f}] {unit.symbol} '
                '(--no-limits ignores the limits)'
            )
    missing = chain.n - 6 - len(holds)
    if missing > 0:
        if chain.n == 7:
            raise ValueError(
                '7 joints are redundant (a pose leaves a one-parameter self-motion): hold one '
                'with --hold NAME=VALUE; joints that leave a solvable 6R: '
                f'{holdable_words(chain, solver)}'
            )
        raise ValueError(
            f'{chain.n} joints: hold {chain.n - 6} of them with --hold NAME=VALUE (repeatable) '
            'so that six remain'
        )
