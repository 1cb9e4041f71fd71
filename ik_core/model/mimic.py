"""
Mimic joints on a chain: joints whose angle follows another joint's.

A URDF ``<mimic joint="m" multiplier="a" offset="b"/>`` on joint j says ``q_j = a q_m + b``
(radians; ``a`` 1 and ``b`` 0 by default).  A chain keeps every moving joint from base to tip,
mimic joints included, in its POE form (:mod:`ik_core.model.chain`), and lists the couplings in
``Chain.mimic``: a joint vector of the chain is a full vector, its mimic entries at their
masters' values (:func:`coupled`).  The joints that are not mimic joints are the chain's
actuated joints.

A mimic joint of a mimic joint follows the first master of the line (``q_j = a_j (a_m q_r + b_m)
+ b_j``), so every coupling names an actuated master.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from ..text import shorten


@dataclass(frozen=True)
class Mimic:
    """Joint ``joint`` (0-based) follows actuated joint ``master``: ``multiplier q_m + offset``."""

    joint: int
    master: int
    multiplier: float
    offset: float

    def value(self, q):
        """Return this mimic joint's angle at joint vector(s) ``q`` (..., n), from its master's."""
        return self.multiplier * np.asarray(q)[..., self.master] + self.offset


def check_mimic(mimic, n):
    """
    Return ``mimic`` (Mimic items) as a tuple, checked against a chain of ``n`` joints.

    ``ValueError`` for an index outside the chain, a joint that mimics itself or a mimic
    joint, two couplings of one joint, a multiplier or offset that is not finite.
    """
    out = tuple(mimic)
    joints = [m.joint for m in out]
    if len(set(joints)) != len(joints):
        raise ValueError(f'a joint has two mimic couplings: {joints}')
    for m in out:
        if not (0 <= m.joint < n and 0 <= m.master < n):
            raise ValueError(f'mimic coupling {m} names a joint outside the {n} joints')
        if m.master == m.joint or m.master in joints:
            raise ValueError(f'mimic coupling {m}: its master must be an actuated joint')
        if not (math.isfinite(m.multiplier) and math.isfinite(m.offset)):
            raise ValueError(f'mimic coupling {m}: multiplier and offset must be finite')
    return out


def coupled(mimic, q):
    """
    Return joint vector(s) ``q`` (..., n) with every mimic joint set from its master.

    The actuated entries are kept as given; a new float array.
    """
    q = np.array(q, dtype=float)
    for m in mimic:
        q[..., m.joint] = m.value(q)
    return q


def resolve_masters(names, mimics):
    """
    Return the couplings of a chain's joints as :class:`Mimic` items, every master actuated.

    ``names``: the chain's joint names in order; ``mimics``: ``{joint name: (master name,
    multiplier, offset)}`` for its mimic joints.  ``ValueError`` naming the joint for a master
    that is not a moving joint of the chain, and for a line of mimic joints that loops.
    """
    index = {name: i for i, name in enumerate(names)}
    out = []
    for name, (master, a, b) in mimics.items():
        seen = [name]
        while master in mimics:  # follow the line to its actuated master
            if master in seen:
                raise ValueError(
                    f"joint '{shorten(name)}': its mimic joints loop ({shorten(' → '.join(seen))})"
                )
            seen.append(master)
            up, a2, b2 = mimics[master]
            a, b = a * a2, a * b2 + b
            master = up
        if master not in index:
            raise ValueError(
                f"joint '{shorten(name)}' mimics joint '{shorten(master)}', which is not a "
                'moving joint of the chain'
            )
        out.append(Mimic(index[name], index[master], float(a), float(b)))
    return tuple(sorted(out, key=lambda m: m.joint))
