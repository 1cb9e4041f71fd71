"""
Layer 4 of ik_core: the solvers, each a composition of the layers below.

:data:`SOLVERS` maps a solver's name to its instance.  ``"auto"`` is not a
solver of its own: :func:`choose_solver` picks, from the chain's structure,
the first solver in :data:`AUTO_ORDER` that supports the chain.

Near-degenerate chains: when no solver supports the chain exactly but the
chain is within ``structure_tolerance`` of a supported family (a calibrated
URDF whose axes miss intersecting by 1e-4 m), ``auto`` solves a 6R chain
deviating by :data:`GENERAL_FROM` or more with the general elimination on the
true chain (complete there, where refinement loses branches; a target where
the elimination finds a double root or no branch is also solved idealized and
refined, which names a self-motion).  Otherwise the
choice carries an *idealized* copy of the chain to solve on, and
``refine=True``: every branch is then polished on the true chain
(:mod:`ik_core.refine`) and checked by FK.

Reversed chains: a 6R chain that no solver supports as given, but whose reversed chain
(:func:`ik_core.model.reversal.reversed_chain`: tool to base) one does, is solved that way
(``reversed=True``, ``chain`` the reversed chain): the target inverted, the branches'
columns reversed back into the chain's joint order and their flags renamed to its joint
numbers, then checked by FK on the chain itself (the plan's ``reverse``, :mod:`ik_core.pipeline`).

Short arms no family takes (a yaw–pitch–pitch–roll arm, a pan–tilt unit, a 5-joint arm a few
microradians off its family): ``auto`` solves the arm with virtual joints appended
(:mod:`ik_core.model.augmented`; ``augmented`` > 0, ``chain`` the longer arm) and keeps its
branches with the virtual joints at zero.

Chains of more than six joints are refused, naming the joints that may be held
(:mod:`ik_core.solvers.redundancy`; ``fixed_joints`` of :func:`ik_core.solve`).
"""

from __future__ import annotations

from dataclasses import dataclass

from .cga import CgaSolver
from .dual_quaternion import DualQuaternionSolver
from .general import GeneralSolver
from .paden_kahan import PadenKahanSolver
from .pieper import PieperSolver
from ..errors import UnsupportedChain
from ..model.augmented import augmented_chain
from ..model.chain import Chain
from ..model.families import classify_chain, idealize, UNSUPPORTED
from ..model.reversal import reversed_chain
from ..text import shorten

SOLVERS = {
    s.name: s
    for s in (
        PieperSolver(),
        PadenKahanSolver(),
        DualQuaternionSolver(),
        CgaSolver(),
        GeneralSolver(),
    )
}

# Preference of "auto": the geometric decomposition (shorter, exploits the
# structure), then the generic elimination, then the dual-quaternion method
# (it solves a subset of paden_kahan's families, with more arithmetic); the general 6R
# elimination last, after the structured families, reversed and idealized (it solves every
# 6R arm, with the most arithmetic).  cga is chosen only when asked for.
AUTO_ORDER = ('paden_kahan', 'pieper', 'dual_quaternion', 'general')
STRUCTURED = AUTO_ORDER[:-1]

# relative to the chain's size (lengths) and in radians (directions)
DEFAULT_STRUCTURE_TOLERANCE = 1e-3
# a chain of an exact family deviating from it by more than this (relative to its size, or rad: the
# family's relative_deviation, the larger of its pairs' misses) is still solved on its idealized
# copy and refined; a URDF's rounding (1e-16 of its size) stays exact.  Relative, not in metres:
# axes 1e-12 m apart on a 1 cm arm are 1e-10 of its size, enough for the dual-quaternion
# trilateration to miss tangent targets by that much if taken as exact.
REFINE_DEVIATION = 1e-12


# a 6R chain near a family by at least this much (relative to its size, or rad) is solved by the
# general elimination on the true chain, not on its idealized copy refined: from about 1e-4
# refinement loses branches (a branch of the true chain with no idealized branch near it, where
# the position Jacobian is nearly singular), while below 1e-9 the elimination's own conditioning
# loses some (test_near_family_chains: both measured from 1e-12 to 1e-3)
GENERAL_FROM = 1e-8
GENERAL_FROM_WORDS = (
    'solved completely there by the general elimination, not idealized and refined'
)


def _general_is_complete_here(chain, solver, fam):
    """Return True if auto solves ``chain``, ``fam``'s near-family 6R, by general on itself."""
    deviation = fam.relative_deviation or fam.deviation
    return (
        solver == 'auto'
        and chain.n == 6
        and deviation >= GENERAL_FROM
        and SOLVERS['general'].support(chain) is None
    )


@dataclass
class SolverChoice:
    """The solver to run, the chain to run it on, and why."""

    solver: object
    why: str
    chain: Chain
    refine: bool = False
    deviation: float = 0.0
    # ``chain`` is the reversed chain (tool to base): solved for the inverse target
    reversed: bool = False  # noqa: A003 (the field's name in every caller)
    # the general elimination on a near-family chain: the idealized-and-refined choice that also
    # solves its targets where the elimination finds a double root (points of a self-motion it
    # does not name) or no branch (ik_core.refined_route.complete_singular_rows)
    singular: 'SolverChoice | None' = None
    # ``chain`` is the short arm with this many virtual joints appended (ik_core.model.augmented)
    augmented: int = 0

    @property
    def name(self):
        return self.solver.name


def unknown_solver_words(solver):
    """Say that ``solver`` is no solver's name, and name the solvers."""
    return f'unknown solver {shorten(solver)!r}; choose one of {["auto", *SOLVERS]}'


def _idealized(chain, tol):
    def build():
        fam = classify_chain(chain, length_tol=tol * chain.scale, angle_tol=tol)
        return fam, None if fam.name == UNSUPPORTED else idealize(chain, fam)

    return chain.cache.get('idealized', tol, build)


def choose_solver(
    chain, solver='auto', structure_tolerance=DEFAULT_STRUCTURE_TOLERANCE
) -> SolverChoice:
    """
    Return the :class:`SolverChoice` for ``solver`` on ``chain``.

    The choice depends only on the chain's structure, so it is made once per chain and
    remembered.

    Parameters
    ----------
    chain : Chain
        The arm.
    solver : str
        A name in :data:`SOLVERS`, or ``"auto"``: the first solver in order of structure that
        supports the chain (as given, or reversed from tool to base).
    structure_tolerance : float
        Relative tolerance of the structure tests (intersecting, parallel axes); a chain within
        it of a solvable family is solved idealized and refined on the true chain.

    Returns
    -------
    SolverChoice
        The solver, the chain it runs on, why it was chosen, and whether it is refined or
        reversed.

    Raises
    ------
    UnsupportedChain
        When no solver asked for supports the chain; the message has every solver's measured
        reason.
    ValueError
        For an unknown solver name.

    """

    def build():
        try:
            return _choose(chain, solver, structure_tolerance)
        except (UnsupportedChain, ValueError) as e:
            return e

    choice = chain.cache.get('choices', (solver, structure_tolerance), build)
    if isinstance(choice, Exception):
        raise choice
    return choice


def _choose(chain, solver, structure_tolerance):
    if solver != 'auto' and solver not in SOLVERS:
        raise ValueError(unknown_solver_words(solver))
    if chain.n > 6:
        from .redundancy import redundant_refusal  # it chooses solvers for the chains that remain

        raise UnsupportedChain(solver, redundant_refusal(chain, solver, structure_tolerance))
    names = STRUCTURED if solver == 'auto' else (solver,)
    asked = 'auto: ' if solver == 'auto' else 'requested: '
    # a pose target's chain is also tried from tool to base (the inverse target); each solver
    # on the chain as given first, then reversed, so a structured family reversed still comes
    # before a solver later in the order
    rev = reversed_chain(chain) if chain.n == 6 else None
    refusals = []
    for name in names:
        reason = SOLVERS[name].support(chain)
        if reason is None:
            return _exact_choice(
                chain, SOLVERS[name], f'{asked}{name} supports this chain', refusals, False
            )
        if rev is not None:
            rev_reason = SOLVERS[name].support(rev)
            if rev_reason is None:
                return _exact_choice(
                    rev,
                    SOLVERS[name],
                    f'{asked}{name} supports this chain reversed ({REVERSED_WORDS})',
                    refusals + [f'{name}: {reason}'],
                    True,
                )
            reason += f'; reversed: {rev_reason}'
        refusals.append(f'{name}: {reason}')
    for c, reverse in ((chain, False), (rev, True)):
        if c is None:
            continue
        fam, ideal = _idealized(c, structure_tolerance)
        if ideal is not None:
            for name in names:
                if SOLVERS[name].support(ideal) is None:
                    how = f' reversed ({REVERSED_WORDS})' if reverse else ''
                    why = (
                        f'{asked}{name} on the idealized chain{how} ({fam.reason}; the true '
                        'chain deviates by '
                        f'{fam.deviation:.3g}), branches refined on the true chain'
                    )
                    refined = SolverChoice(
                        SOLVERS[name],
                        why,
                        ideal,
                        refine=True,
                        deviation=fam.deviation,
                        reversed=reverse,
                    )
                    if not _general_is_complete_here(chain, solver, fam):
                        return refined
                    return SolverChoice(
                        SOLVERS['general'],
                        f'auto: general on the true chain ({fam.reason}, but the chain deviates '
                        f'by {fam.deviation:.3g} from it: {GENERAL_FROM_WORDS})',
                        chain,
                        singular=refined,
                    )
    if solver != 'auto':
        raise UnsupportedChain(solver, refusals[0].split(': ', 1)[1])
    augmented = _augmented_choice(chain, structure_tolerance, refusals)
    if augmented is not None:
        return augmented
    reason = SOLVERS['general'].support(chain)
    if reason is None:
        fam = classify_chain(chain)
        return SolverChoice(
            SOLVERS['general'],
            f'auto: general supports this chain ({fam.reason}); not ' + '; '.join(refusals),
            chain,
        )
    refusals.append(f'general: {reason}')
    raise UnsupportedChain('auto', 'no solver supports this chain — ' + '; '.join(refusals))


# the joints a short arm is augmented to, by its joint count: a pose for 4 and 5 joints (the
# general elimination); every 2-joint arm is of a family (planar, or pan–tilt)
AUGMENTED_JOINTS = {4: 6, 5: 6}


def _augmented_choice(chain, structure_tolerance, refusals):
    """
    Return auto's choice for a short arm no family takes: its augmented arm's solver, or None.

    :mod:`ik_core.model.augmented`: the arm with virtual joints appended, solved completely,
    its branches with the virtual joints at zero kept.
    """
    joints = AUGMENTED_JOINTS.get(chain.n)
    if joints is None:
        return None
    longer = augmented_chain(chain, joints)
    try:
        inner = choose_solver(longer, 'general', structure_tolerance)
    except UnsupportedChain:
        return None
    return SolverChoice(
        inner.solver,
        f'auto: {inner.name} on the arm with {joints - chain.n} virtual joints after its last '
        f'({joints} joints for a pose), its branches with the virtual joints at zero; not '
        + '; '.join(refusals),
        longer,
        augmented=joints - chain.n,
    )


# how a reversed choice reads: what is solved, and how its joints are numbered
REVERSED_WORDS = 'from tool to base for the inverse target; its joint k is joint 7 - k'


def _exact_choice(chain, s, why, refusals, reverse):
    """
    Return the choice of solver ``s``, which supports ``chain``.

    ``s`` supports the chain as given or its reversed chain.
    """
    fam = classify_chain(chain)
    why += f' ({fam.reason})'
    if refusals:
        why += '; not ' + '; '.join(refusals)
    if s.name == 'general':  # the elimination runs on the chain's own lines, exact or not
        return SolverChoice(s, why, chain, reversed=reverse)
    if fam.pairs and fam.relative_deviation > REFINE_DEVIATION:
        # within the exactness tests (1e-9 of the size, 1e-9 rad) but not exact: taken as exact,
        # the branches miss by up to that much — 2e-6 m on a 1000 m arm, above a 1e-6 m tolerance
        # (42 of 50 poses lost) — so the idealized copy is solved and the branches refined on the
        # true chain
        ideal = idealize(chain, fam)
        if s.support(ideal) is None:
            return SolverChoice(
                s,
                f'{why}; the chain deviates by {fam.deviation:.3g} from it: solved idealized, '
                'refined',
                ideal,
                refine=True,
                deviation=fam.deviation,
                reversed=reverse,
            )
    miss = s.model_deviation(chain)
    if miss > REFINE_DEVIATION:
        # the solver's own model (pieper's D–H frames) misses the chain: between axes 1.8e-8 rad
        # from parallel the common normal's foot is ill-defined, and a 1000 km arm's model missed
        # by 2e-9 of its size (2 mm, above a 1 mm tolerance: no branch) — the model's branches are
        # refined on the true chain
        return SolverChoice(
            s,
            why
            + f'; its model misses the chain by {miss:.3g} of its size: branches refined on the '
            'true chain',
            chain,
            refine=True,
            deviation=miss,
            reversed=reverse,
        )
    return SolverChoice(s, why, chain, reversed=reverse)


__all__ = ['AUTO_ORDER', 'DEFAULT_STRUCTURE_TOLERANCE', 'SOLVERS', 'SolverChoice', 'choose_solver']
