"""
Why a target has no branch: a :class:`Reason`, its words with a :class:`ReasonCode`.

Every reason ik_core gives (a Solution's ``reason``, a BatchSolution's ``reasons[i]``) is a
:class:`Reason`: a ``str``, the words as they always were, whose ``code`` says which kind of
reason it is, so that a client counts or branches on the code and not on the words (the node's
``/diagnostics`` counts ``rejected: <kind>`` by it).  ``''`` (no reason: the target has
branches) is :data:`ReasonCode.NONE`; :func:`reason_code` reads the code of either.
"""

from __future__ import annotations

import enum


class ReasonCode(enum.IntEnum):
    """The kinds of reason a target has no branch (module doc)."""

    NONE = 0  # the target has branches
    UNREACHABLE = 1  # no configuration reaches it (a subproblem has no real root, or it is far)
    DEGENERATE = 2  # the method is degenerate at this target (the general elimination's B, M(x3))
    OUTSIDE_LIMITS = 3  # it has branches, every one outside the joint limits
    FK_CHECK = 4  # candidates were found, none reproduces the target within the tolerance
    NOT_FINITE = 5  # a batch row with a NaN or infinite value
    NOT_RIGID = 6  # a batch row that is not a rigid transform
    POSE_NOT_TAKEN = 7  # an arm with fewer than six joints cannot take the pose (partial_pose)
    REFUSED = 8  # the row's options refuse it (a held value outside its limits, a refused hold)

    @property
    def key(self) -> str:
        """Return the code's words for counting (``'outside joint limits'``)."""
        return _KEYS[self]


_KEYS = {
    ReasonCode.NONE: 'none',
    ReasonCode.UNREACHABLE: 'unreachable',
    ReasonCode.DEGENERATE: 'degenerate',
    ReasonCode.OUTSIDE_LIMITS: 'outside joint limits',
    ReasonCode.FK_CHECK: 'FK check failed',
    ReasonCode.NOT_FINITE: 'not finite',
    ReasonCode.NOT_RIGID: 'not rigid',
    ReasonCode.POSE_NOT_TAKEN: 'pose on a short arm',
    ReasonCode.REFUSED: 'refused',
}


class Reason(str):
    """The words of a reason (a ``str``) with its :class:`ReasonCode` as ``code``."""

    def __new__(cls, code, words):
        self = super().__new__(cls, words)
        self.code = ReasonCode(code)
        return self

    def __reduce__(self):
        """Pickle with the code (``str``'s own reduce would drop it)."""
        return Reason, (int(self.code), str(self))

    def __repr__(self):
        return f'Reason({self.code.name}, {str.__repr__(self)})'


def reason_code(reason) -> ReasonCode:
    """Return the code of ``reason``: a :class:`Reason`'s, NONE for ``''``, else None."""
    if isinstance(reason, Reason):
        return reason.code
    return ReasonCode.NONE if reason == '' else None


def family_reason(words, code, *details, degenerate=()):
    """
    Return the :class:`Reason` of a family kernel's ``code`` (``''`` for 0).

    ``words`` {code: text with ``{0}``, ``{1}``… for ``details``}; every code is UNREACHABLE but
    those in ``degenerate`` (DEGENERATE).
    """
    if not code:
        return ''
    kind = ReasonCode.DEGENERATE if code in degenerate else ReasonCode.UNREACHABLE
    return Reason(kind, words[code].format(*details))
