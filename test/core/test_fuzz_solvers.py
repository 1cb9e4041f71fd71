"""
Property-based fuzzing of every solver on degenerate and near-degenerate robots.

Strategies are in :mod:`fuzz_strategies`.  The default profile is bounded and
deterministic (``derandomize=True``) so CI sees the same examples every run;
``IK_FUZZ_LONG=1`` runs a long randomized profile.

Families: 3R chains (D–H, exact and near degeneracies), 6R spherical-wrist arms, and 6R arms of the
UR family (``6r_three_parallel``: axes 2 ∥ 3 ∥ 4, axes 5 and 6 intersecting or skew; generated
without joint limits, so no branch is expanded over a ±2π range).

Invariants on every example and every solver that accepts the chain
(``auto``, ``pieper``, ``paden_kahan``, ``dual_quaternion``, ``cga``), through both
``solve`` (the compiled single-target pipeline) and ``solve_batch`` (the batch kernels):

* no exception except ``UnsupportedChain`` (and then for both entry points);
* no NaN in any result; every branch reproduces the target within
  ``position_tolerance`` by an independent FK; zero branches come with a reason;
* the generating configuration is among the branches, when the target
  determines it: within 1e-6 rad for a well-conditioned target, and within
  ``TANGENT_BOUND`` at a (near-)double root — see below;
* the two entry points agree;
* scaling the robot and target by 1000 (and the tolerance with them) gives
  the same angles.

The achievable bound at a tangent.  At a double root the FK error grows with
the *square* of the angle error, so a branch off by δ rad misses the target
by ~ size · δ²: the subproblems' tangency tolerance (``PK_TOL`` = 1e-9,
relative, on γ² and cos φ) and the quartic's double root (split into a
complex pair of imaginary part √ε) leave the merged branch up to
√PK_TOL ≈ 3e-5 rad from the tangent configuration while its FK error is
1e-9 · size or less.  No solver here can do better than the conditioning of
the problem, so at (near-)double roots the test asserts ``TANGENT_BOUND`` =
1e-4 rad, not 1e-6 — or √(position_tolerance / size) on robots smaller than
0.1 m, where the FK tolerance itself admits a branch that far from the tangent
(a 1 cm robot: 1e-2 rad; fuzzing met 1.7e-4 rad there).  On a 6R arm the wrist turns an error δ of
joints 1–3 into up to δ / σ of its own (the smallest singular value of the wrist axes' Jacobian),
so joints 4–6 are held to that.  Targets that do not determine their configuration are not held to
it: a joint flagged free (infinitely many solutions), a chain whose Jacobian is nearly
rank-deficient everywhere (two axes almost coincident: σ₂ < 1e-4 · size), a singular set that is
flat rather than a simple fold, and — on idealized (near-degenerate) chains — configurations near a
singularity, where refinement may converge to the neighbouring branch (documented in
docs/solvers.md).
"""

import os

from hypothesis import given, HealthCheck, settings
from hypothesis import strategies as st
from ik_core import Chain, choose_solver, solve, solve_batch, UnsupportedChain
from ik_core.solvers import DEFAULT_STRUCTURE_TOLERANCE
import numpy as np
import pytest

from .fuzz_strategies import (
    branch_matches,
    cases,
    conditioning,
    dh_3r_chains,
    fk_error,
    math_isclose_sets,
    SOLVER_NAMES,
    TARGET_KINDS_3R,
    TARGET_KINDS_6R,
    three_parallel_cases,
    wrist_6r_chains,
    wrist_sigma,
)

TOL = 1e-6
TANGENT_BOUND = 1e-4
TANGENT_KINDS = ('double_root', 'near_double_root', 'outside')

settings.register_profile(
    'ik_default',
    max_examples=300,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=[
        HealthCheck.too_slow,
        HealthCheck.filter_too_much,
        HealthCheck.data_too_large,
    ],
)
settings.register_profile(
    'ik_long', max_examples=5000, deadline=None, suppress_health_check=list(HealthCheck)
)
PROFILE = 'ik_long' if os.environ.get('IK_FUZZ_LONG') == '1' else 'ik_default'
# a RuntimeWarning (overflow, division by zero, invalid value) is a finding too
pytestmark = pytest.mark.filterwarnings('error::RuntimeWarning')


def _tangent_bound(case):
    """
    TANGENT_BOUND, or √(TOL / size) when larger.

    At a tangent the FK check itself admits that much (small robots).
    """
    return max(TANGENT_BOUND, float(np.sqrt(TOL / case.chain.scale)))


def _has_free(sol):
    return any(f.endswith('_free') or f == 'wrist_singular' for flags in sol.flags for f in flags)


def _determined(case, choice):
    """
    Which bound the generating configuration is held to.

    1e-6, TANGENT_BOUND, or None (not determined; see module doc).
    """
    if case.q_gen is None:
        return None
    sigma, fold = conditioning(case)
    if sigma[1] <= 1e-4:
        return None  # nearly rank-deficient everywhere: two axes almost coincide
    if sigma[2] > 1e-4:
        if choice.refine and sigma[2] <= 1e-2:
            # near a singularity on an idealized chain: refinement may pick the neighbour
            return None
        return TOL if case.kind not in TANGENT_KINDS else _tangent_bound(case)
    if case.kind in TANGENT_KINDS and fold > 1e-2 and not choice.refine:
        return _tangent_bound(case)
    return None


def check_case(case, solver):
    """
    Every invariant of the module docstring for one case and one solver.

    Returns the Solution or None (unsupported).
    """
    chain, target = case.chain, case.target
    try:
        sol = solve(chain, target, solver=solver)
    except UnsupportedChain:
        try:
            solve_batch(chain, target[None], solver=solver)
        except UnsupportedChain:
            return None
        raise AssertionError('solve refused the chain but solve_batch accepted it')
    bat = solve_batch(chain, target[None], solver=solver)
    choice = choose_solver(chain, solver)
    for name, q, res, reason in (
        ('solve', sol.q, sol.residual, sol.reason),
        ('solve_batch', bat[0].q, bat[0].residual, bat.reasons[0]),
    ):
        assert np.all(np.isfinite(q)) and np.all(np.isfinite(res)), (name, q, res)
        if len(q):
            dp, ang = fk_error(chain, q, target)
            assert np.all(dp <= TOL) and np.all(ang <= TOL), (name, dp, ang)
        else:
            assert reason, name
    bound = _determined(case, choice)
    # an aligned wrist at q5 = 0 fixes only q4 ± q6 (flagged wrist_singular where the solver sees
    # it exactly)
    extra = (
        {'wrist_singular'}
        if case.kind == 'wrist_singular' and case.notes.get('wrist') == 'aligned'
        else set()
    )
    if bound is not None and not _has_free(sol):
        per_joint = bound
        if bound > TOL and chain.n == 6 and case.notes.get('family') != 'three_parallel':
            # a tangent of joints 1-3 leaves them `bound` off; the wrist turns that into bound /
            # wrist_sigma
            per_joint = np.array(
                [bound] * 3 + [bound / min(max(wrist_sigma(chain, case.q_gen), 1e-12), 1.0)] * 3
            )
        for name, s in (('solve', sol), ('solve_batch', bat[0])):
            assert any(
                branch_matches(q, f | extra, case.q_gen, per_joint) for q, f in zip(s.q, s.flags)
            ), (name, solver, per_joint, s.q, s.reason)
        # the two paths agree branch for branch when the FK tolerance is small against the robot;
        # on a robot of
        # 2e-6 m (lengths of 1e-6 m drawn at scale 1) a 1e-6 m tolerance admits near-solutions that
        # one path
        # polishes into the tolerance and the other does not (found by the long profile)
        if bound == TOL and TOL <= 1e-4 * chain.scale:
            assert sol.count == bat.count[0] and math_isclose_sets(sol.q, bat[0].q, 1e-9), (
                sol.q,
                bat[0].q,
            )
    return sol


def _run_all_solvers(case, solvers=SOLVER_NAMES):
    return [s for s in solvers if check_case(case, s) is not None]


@settings(settings.get_profile(PROFILE))
@given(cases(dh_3r_chains(), TARGET_KINDS_3R))
def test_fuzz_3r_chains_every_solver(case):
    _run_all_solvers(case)


@settings(
    settings.get_profile(PROFILE), max_examples=settings.get_profile(PROFILE).max_examples // 3
)
@given(cases(wrist_6r_chains(), TARGET_KINDS_6R))
def test_fuzz_6r_spherical_wrists_every_solver(case):
    _run_all_solvers(case)


@settings(
    settings.get_profile(PROFILE), max_examples=settings.get_profile(PROFILE).max_examples // 3
)
@given(three_parallel_cases())
def test_fuzz_6r_three_parallel_every_solver(case):
    """
    UR-family arms (axes 2 ∥ 3 ∥ 4; axes 5, 6 intersecting or skew; exact or nearly).

    No joint limits.

    ``near`` tilts axes 3 and 4 by near/scale rad: well inside the structure tolerance the arm must
    be solved (idealized and refined if not exact); far outside it, it is no longer of the family,
    and every solver must refuse it (``UnsupportedChain``, checked in :func:`check_case`).  Found
    by the long profile: near = 1e-4 m on a 1.7 cm arm tilts the axes by 0.46°, and the test
    expected a solution.
    """
    solved = _run_all_solvers(case)
    tilt = case.notes['near'] / case.scale
    if tilt <= 0.1 * DEFAULT_STRUCTURE_TOLERANCE:
        assert 'paden_kahan' in solved
    elif tilt >= 10.0 * DEFAULT_STRUCTURE_TOLERANCE:
        # no longer of the family: every structured solver refuses it; auto may take it by general
        assert [s for s in solved if s not in ('auto', 'general')] == [], solved


def _scaled(chain, k):
    home = chain.home.copy()
    home[:3, 3] *= k
    return Chain(chain.axes, chain.points * k, home)


@settings(
    settings.get_profile(PROFILE), max_examples=settings.get_profile(PROFILE).max_examples // 3
)
@given(
    st.one_of(
        cases(st.one_of(dh_3r_chains(), wrist_6r_chains()), ('random',)),
        three_parallel_cases().filter(lambda c: c.kind == 'random'),
    )
)
def test_fuzz_units_do_not_matter(case):
    """The robot and the target scaled by 1000 (and the tolerance with them): the same branches."""
    big = _scaled(case.chain, 1000.0)
    target = case.target * 1000.0 if case.target.shape == (3,) else case.target.copy()
    if target.shape == (4, 4):
        target[:3, 3] *= 1000.0
    for solver in SOLVER_NAMES:
        try:
            small = solve(case.chain, case.target, solver=solver)
        except UnsupportedChain:
            continue
        large = solve(big, target, solver=solver, position_tolerance=TOL * 1000.0)
        if _determined(case, choose_solver(case.chain, solver)) != TOL:
            continue
        assert math_isclose_sets(small.q, large.q, 1e-6), (solver, small.q, large.q)
