"""
Run one benchmark: every solver in the same process on the same targets.

Ours and the peers a user would pick instead (EAIK, IK-Geo, Robotics Toolbox ik_LM / ikine_LM /
analytic_ik, ikpy, PyBullet).
Prints a table per robot and writes bench/RESULTS.md. Run by ``make bench`` in its own venv
(.venv-bench) with the peers from PyPI.

Per robot, 10^4 targets are made by FK of random configurations (seed 0); random general 6R arms
(``--random-arms``, standard D–H from seeds 1, 2, 3) get ``--random-n`` targets each. For every
solver: per-call median and p99 µs (over the first ``--calls`` targets; ``--slow-calls`` for the
Python numerical peers), batched µs per target at the full N where the solver has a batch form (the
best of 3 runs), the success rate (some returned solution reproduces the target within 1e-6 m and
1e-6 rad, by *our* FK), mean branches found against the true count (the most any analytic solver
found for that target with a residual of at most ``EXACT`` = 1e-9: near a singular pose
``general`` can also return a near-solution whose residual is only within the tolerance, which is
not a branch the others miss), how often the generating configuration is among them, and the worst
residual of the returned solutions. Numerical peers get the zero configuration and a random
configuration as initial guesses (two rows). A peer that cannot solve a robot gets a row that says
what happened.  The speed targets are printed as pass / falls-short lines from the same run (never
asserted: these machines are noisy).
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
import importlib.metadata as md
from pathlib import Path
import platform
import re
import subprocess
import time

from ik_core import Chain, load_urdf, solve, solve_batch, SOLVERS
from ik_core.branches import rotation_angle
from ik_core.model.dh import standard_dh_from_chain
from ik_core.model.families import classify_chain, THREE_PARALLEL
import numpy as np

REPO = Path(__file__).resolve().parents[1]
ROBOTS = [
    'custom_3R_new',
    'custom_3R_new_0',
    'puma560',
    'dq_6r',
    'ur5e',
    'irb6640',
    'panda',
    'iiwa14',
    'gen3',
    'general_6r',
]
# 7-DOF arms: the joint held (0-based) and its value (rad, inside its limits) for every target; the
# targets come from configurations with that joint at that value, so the generating one is findable
HOLDS = {'panda': (6, 0.5), 'iiwa14': (2, 0.5), 'gen3': (2, 0.5)}
# random general 6R arms (standard D–H, seeds 1, 2, …): the general elimination next to the peers'
# search solvers
RANDOM_ARM_SEEDS = (1, 2, 3)
TOL = 1e-6
EXACT = 1e-9  # a branch counted in the true count: exact to rounding, not only within TOL


@dataclass
class Row:
    solver: str
    median_us: float = np.nan
    p99_us: float = np.nan
    batch_us: float = np.nan
    success: float = np.nan
    branches: float = np.nan
    true_count: float = np.nan
    generating: float = np.nan
    worst: float = np.nan
    note: str = ''


def residuals(chain, Q, target):
    """FK error (max of m and rad for poses) of each row of Q against one target."""
    if len(Q) == 0:
        return np.zeros(0)
    T = chain.fk(np.asarray(Q, dtype=float).reshape(-1, chain.n))
    if np.ndim(target) == 1:
        return np.linalg.norm(T[:, :3, 3] - target, axis=1)
    dp = np.linalg.norm(T[:, :3, 3] - target[:3, 3], axis=1)
    return np.maximum(dp, rotation_angle(np.einsum('ji,njk->nik', target[:3, :3], T[:, :3, :3])))


def score(name, chain, targets, q_true, per_target, times, true_counts, batch_us=np.nan, note=''):
    """Return a Row from the solutions each call returned (list of (k, n) arrays)."""
    ok = gen = 0
    found, worst = [], 0.0
    for tgt, qt, Q in zip(targets, q_true, per_target):
        Q = np.asarray(Q, dtype=float).reshape(-1, chain.n)
        Q = Q[np.all(np.isfinite(Q), axis=1)]
        r = residuals(chain, Q, tgt)
        good = Q[r <= TOL]
        ok += len(good) > 0
        found.append(len(good))
        if len(r):
            worst = max(worst, float(np.max(r)))
        d = (
            np.abs(np.mod(good - qt + np.pi, 2 * np.pi) - np.pi)
            if len(good)
            else np.zeros((0, chain.n))
        )
        gen += bool(len(good)) and bool(np.any(np.all(d < 1e-6, axis=1)))
    n = len(per_target)
    return Row(
        name,
        np.median(times),
        np.percentile(times, 99),
        batch_us,
        ok / n,
        np.mean(found),
        np.mean(true_counts[:n]),
        gen / n,
        worst,
        note,
    )


def timed_calls(fn, targets):
    out, us = [], []
    for t in targets:
        t0 = time.perf_counter()
        out.append(fn(t))
        us.append((time.perf_counter() - t0) * 1e6)
    return out, np.array(us)


# batches are timed as the best of 3 runs, ours and EAIK's alike (the first run pays for fresh
# memory pages)
BATCH_REPEATS = 3


def best_of(repeats, fn):
    """
    Return ``(result, µs)``: the last result and the fastest of ``repeats`` runs.

    µs is the shortest of the ``repeats`` timed runs of ``fn()``.
    """
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, (time.perf_counter() - t0) * 1e6)
    return out, best


# ------------------------------------------------------------------ ours
def ours(chain, targets, q_true, calls, fixed=None):
    """
    Return our solvers' rows.

    ``fixed`` ({joint: rad}) holds a joint of a 7-DOF arm for every target.
    """
    from ik_core.model.held import held_chain
    from ik_core.solvers import choose_solver

    rows, true = [], None
    solved = chain if fixed is None else held_chain(chain, fixed)
    names = ['auto'] + [s for s in SOLVERS if _chooses(choose_solver, solved, s)]
    for name in names:
        bat, batch_us = best_of(
            BATCH_REPEATS,
            lambda: solve_batch(
                chain, targets, solver=name, respect_limits=False, fixed_joints=fixed
            ),
        )
        batch_us /= len(targets)
        per, us = timed_calls(
            lambda t: solve(chain, t, solver=name, respect_limits=False, fixed_joints=fixed).q,
            targets[:calls],
        )
        counts = np.sum(np.nan_to_num(bat.residual, nan=np.inf) <= EXACT, axis=1)
        true = counts if true is None else np.maximum(true, counts)
        rows.append((name, per, us, batch_us, counts))
    return rows, true


def _chooses(choose_solver, chain, name):
    """Return True when solver ``name`` takes ``chain`` (as it is or reversed)."""
    try:
        choose_solver(chain, name)
    except ValueError:
        return False
    return True


# ------------------------------------------------------------------ peers
def hp_of(chain):
    """
    IK-Geo's H (n, 3) and P (n+1, 3) of a POE chain.

    And the tool rotation it assumes (identity).
    """
    P = np.vstack(
        [chain.points[0], np.diff(chain.points, axis=0), chain.home[:3, 3] - chain.points[-1]]
    )
    return chain.axes.copy(), P


def eaik_rows(chain, targets, q_true, calls, true, fixed=None):
    from eaik.IK_HP import HPRobot

    if chain.n == 3:
        return [
            Row(
                'EAIK',
                note='not run: EAIK takes 4x4 poses of 6-DOF (and some 1-5 DOF) arms; a 3R '
                'position target has no orientation',
            )
        ]
    H, P = hp_of(chain)
    robot = HPRobot(H, P) if fixed is None else HPRobot(H, P, fixed_axes=list(fixed.items()))
    RM = chain.home[:3, :3]
    conv = targets.copy()
    # EAIK's tool frame has the last joint's orientation
    conv[:, :3, :3] = targets[:, :3, :3] @ RM.T

    def full(Q):
        """
        Return EAIK's branches as full vectors.

        With fixed axes EAIK returns the free joints' angles only.
        """
        Q = np.asarray(Q, dtype=float).reshape(
            -1, np.asarray(Q).shape[-1] if np.size(Q) else chain.n
        )
        if fixed is None or Q.shape[1] == chain.n:
            return Q
        out = np.empty((Q.shape[0], chain.n))
        free = [j for j in range(chain.n) if j not in fixed]
        out[:, free] = Q
        for j, v in fixed.items():
            out[:, j] = v
        return out

    per, us = timed_calls(lambda T: full(robot.IK(T).Q), conv[:calls])
    _, batch_us = best_of(BATCH_REPEATS, lambda: robot.IK_batched(conv, 2))
    batch_us /= len(conv)
    fam = robot.getKinematicFamily()
    return [
        score(
            'EAIK',
            chain,
            targets[:calls],
            q_true,
            per,
            us,
            true,
            batch_us,
            f'{fam}; batch = IK_batched, 2 threads',
        )
    ]


# the residual (m, rad) within which IK-Geo's 2D search (gen_six_dof) counts as running on an arm
SEARCH_TOL = 1e-3
# the ik_geo constructors tried, per family of ours (None: every other 6R arm)
IKGEO_CONSTRUCTORS = {
    THREE_PARALLEL: ('three_parallel_two_intersecting', 'three_parallel'),
    None: ('spherical_two_parallel', 'spherical_two_intersecting', 'spherical', 'gen_six_dof'),
}


def ikgeo_rows(chain, targets, q_true, calls, true, fixed=None):
    import ik_geo

    # the ik-geo package has no 7-DOF constructor: it solves the 6R that the hold leaves
    if fixed is not None:
        from ik_core.model.held import free_indices, held_chain

        free = free_indices(chain, fixed)
        rows = ikgeo_rows(held_chain(chain, fixed), targets, q_true[:, free], calls, true)
        return [
            Row(
                r.solver,
                r.median_us,
                r.p99_us,
                r.batch_us,
                r.success,
                r.branches,
                r.true_count,
                r.generating,
                r.worst,
                r.note + f'; on the 6R left by holding joint {list(fixed)[0] + 1}',
            )
            for r in rows
        ]
    if chain.n != 6:
        return [Row('IK-Geo', note='not run: the ik-geo package solves 6- and 7-DOF arms only')]
    H, P = hp_of(chain)
    RM = chain.home[:3, :3]
    # ik_geo passes rotations as lists of columns
    cols = lambda T: (T[:3, :3] @ RM.T).T.tolist()  # noqa: E731
    probe = targets[0]
    for ctor in IKGEO_CONSTRUCTORS.get(classify_chain(chain).name, IKGEO_CONSTRUCTORS[None]):
        robot = getattr(ik_geo.Robot, ctor)(H.tolist(), P.tolist())
        sols = robot.get_ik(cols(probe), probe[:3, 3].tolist())
        # a search solver (gen_six_dof) flags every answer least-squares and stops its search
        # near 1e-4: it runs when an answer is within SEARCH_TOL of the probe, and its rows are
        # scored at TOL like every other
        if any(
            (not ls or ctor == 'gen_six_dof')
            and np.all(np.isfinite(q))
            and residuals(chain, [q], probe)[0] < (SEARCH_TOL if ctor == 'gen_six_dof' else TOL)
            for q, ls in sols
        ):
            break
    else:
        return [Row('IK-Geo', note='no ik_geo robot constructor reproduced a probe pose')]
    per, us = timed_calls(
        lambda T: [q for q, ls in robot.get_ik(cols(T), T[:3, 3].tolist())], targets[:calls]
    )
    return [
        score(
            'IK-Geo',
            chain,
            targets[:calls],
            q_true,
            per,
            us,
            true,
            note=f'ik_geo.Robot.{ctor} (Rust'
            + ('; a 2D search, least-squares answers' if ctor == 'gen_six_dof' else '')
            + '); no batch form',
        )
    ]


def rtb_rows(chain, targets, q_true, calls, true, rng):
    import roboticstoolbox as rtb
    from spatialmath import SE3

    dh = standard_dh_from_chain(chain)
    links = [
        rtb.RevoluteDH(d=d, a=a, alpha=al, offset=o)
        for a, al, d, o in zip(dh.a, dh.alpha, dh.d, dh.theta_offset)
    ]
    # ik_LM ignores a DHRobot's tool: targets are moved to the flange
    robot = rtb.DHRobot(links, base=SE3(dh.base, check=False))
    tool_inv = np.linalg.inv(dh.tool)
    rows = []
    mask = [1, 1, 1, 0, 0, 0] if chain.n == 3 else [1] * 6
    for guess in ('zero', 'random'):
        q0s = (
            np.zeros((calls, chain.n))
            if guess == 'zero'
            else rng.uniform(-np.pi, np.pi, (calls, chain.n))
        )
        it = iter(q0s)

        def call(t):
            T = (
                t @ tool_inv
                if np.ndim(t) == 2
                else np.block([[np.eye(3), t[:, None]], [np.zeros((1, 3)), np.ones((1, 1))]])
            )
            sol = robot.ik_LM(
                T, q0=next(it), mask=mask, tol=1e-13, ilimit=100, slimit=1, joint_limits=False
            )
            return np.asarray(sol.q)[None] if sol.success else np.zeros((0, chain.n))

        per, us = timed_calls(call, targets[:calls])
        rows.append(
            score(
                f'RTB ik_LM ({guess} guess)',
                chain,
                targets[:calls],
                q_true,
                per,
                us,
                true,
                note='C++ Levenberg-Marquardt, one solution, tol=1e-13',
            )
        )
    return rows


def rtb_analytic_rows(chain, targets, q_true, calls, true):
    """
    Return the rows of RTB's closed-form ``DHRobot.analytic_ik()``.

    Symbolic derivation once, then every solution per pose.
    """
    import roboticstoolbox as rtb
    from spatialmath import SE3

    dh = standard_dh_from_chain(chain)
    links = [
        rtb.RevoluteDH(d=d, a=a, alpha=al, offset=o)
        for a, al, d, o in zip(dh.a, dh.alpha, dh.d, dh.theta_offset)
    ]
    robot = rtb.DHRobot(links, base=SE3(dh.base, check=False))
    t0 = time.perf_counter()
    solver = robot.analytic_ik()
    derive_s = time.perf_counter() - t0
    tool_inv = np.linalg.inv(dh.tool)
    per, us = timed_calls(
        lambda t: np.asarray(solver.solve(t @ tool_inv, joint_limits=False).q).reshape(
            -1, chain.n
        ),
        targets[:calls],
    )
    return [
        score(
            'RTB analytic_ik',
            chain,
            targets[:calls],
            q_true,
            per,
            us,
            true,
            note=f'{type(solver).__name__}, every solution; symbolic derivation {derive_s:.1f} s '
            'once',
        )
    ]


def rtb_python_rows(chain, targets, q_true, calls, true, rng):
    """
    Return the rows of RTB's pure-Python ``ikine_LM``.

    A Python numerical peer: the ≥ 100× target is measured against it.
    """
    import roboticstoolbox as rtb
    from spatialmath import SE3

    dh = standard_dh_from_chain(chain)
    links = [
        rtb.RevoluteDH(d=d, a=a, alpha=al, offset=o)
        for a, al, d, o in zip(dh.a, dh.alpha, dh.d, dh.theta_offset)
    ]
    robot = rtb.DHRobot(links, base=SE3(dh.base, check=False))
    tool_inv = np.linalg.inv(dh.tool)
    mask = [1, 1, 1, 0, 0, 0] if chain.n == 3 else [1] * 6
    rows = []
    for guess in ('zero', 'random'):
        q0s = (
            np.zeros((calls, chain.n))
            if guess == 'zero'
            else rng.uniform(-np.pi, np.pi, (calls, chain.n))
        )
        it = iter(q0s)

        def call(t):
            T = (
                t @ tool_inv
                if np.ndim(t) == 2
                else np.block([[np.eye(3), t[:, None]], [np.zeros((1, 3)), np.ones((1, 1))]])
            )
            sol = robot.ikine_LM(
                SE3(T, check=False),
                q0=next(it),
                mask=mask,
                tol=1e-13,
                ilimit=100,
                slimit=1,
                joint_limits=False,
            )
            return np.asarray(sol.q)[None] if sol.success else np.zeros((0, chain.n))

        per, us = timed_calls(call, targets[:calls])
        rows.append(
            score(
                f'RTB ikine_LM ({guess} guess)',
                chain,
                targets[:calls],
                q_true,
                per,
                us,
                true,
                note='Python Levenberg-Marquardt, one solution',
            )
        )
    return rows


def target_lines(results, extras):
    """
    Return the speed targets as pass / falls-short lines.

    From the rows of this run (ours and the peers, same process).
    """

    def row(robot, name):
        return next((r for r in results.get(robot, []) if r.solver == name), None)

    def line(ok, text):
        return f'- {"PASS" if ok else "FALLS SHORT"}: {text}'

    out = ['## Speed targets, from this run', '']
    for robot in ('puma560', 'dq_6r', 'ur5e'):
        r, e = row(robot, 'ik_node auto'), row(robot, 'EAIK')
        if r and e and np.isfinite(e.median_us):
            out.append(
                line(
                    r.median_us <= e.median_us,
                    f'6R {robot}, one pose through solve(), every branch: median '
                    f'{r.median_us:.1f} µs '
                    f'vs EAIK {e.median_us:.1f} µs (target: no slower)',
                )
            )
        if r and e and np.isfinite(e.batch_us):
            out.append(
                line(
                    r.batch_us <= 0.5 * e.batch_us,
                    f'6R {robot}, solve_batch N = 10⁴: {r.batch_us:.2f} µs/pose vs EAIK '
                    'IK_batched '
                    f'(2 threads) {e.batch_us:.2f} µs/pose (target ≤ 0.5×)',
                )
            )
    e = row('dq_6r', 'EAIK')
    for robot in ('custom_3R_new', 'custom_3R_new_0'):
        r = row(robot, 'ik_node auto')
        if r and e:
            out.append(
                line(
                    r.median_us <= 0.5 * e.median_us,
                    f"3R {robot}, one point through solve(): {r.median_us:.1f} µs vs 0.5 × EAIK's "
                    f'dq_6r call {0.5 * e.median_us:.1f} µs',
                )
            )
        if r:
            out.append(
                line(
                    r.batch_us <= 0.3,
                    f'3R {robot}, solve_batch N = 10⁴: {r.batch_us:.2f} µs/target (target ≤ 0.3 '
                    'µs)',
                )
            )
    for robot in [r for r in results if r.startswith('random_general_6r') or r == 'general_6r']:
        r = row(robot, 'ik_node auto')
        if r is None:
            continue
        out.append(
            line(
                r.median_us <= 100.0 and r.generating == 1.0,
                f'general 6R {robot}, one pose through solve(), every branch: median '
                f'{r.median_us:.1f} µs, generating '
                f'configuration found {r.generating:.1%} (target ≤ 100 µs, 100%)',
            )
        )
        for peer in ('EAIK', 'IK-Geo'):
            p = row(robot, peer)
            if p and np.isfinite(p.median_us):
                out.append(
                    line(
                        r.median_us <= p.median_us,
                        f'general 6R {robot}: {r.median_us:.1f} µs vs {peer} {p.median_us:.1f} µs '
                        f'({p.note}; branches {r.branches:.2f} vs {p.branches:.2f}; target: '
                        'faster)',
                    )
                )
    for robot, rows in results.items():
        mine = [r for r in rows if r.solver.startswith('ik_node ') and r.solver != 'ik_node auto']
        if len(mine) > 1:
            fastest = min(r.median_us for r in mine)
            worst = max(mine, key=lambda r: r.median_us)
            out.append(
                line(
                    worst.median_us <= 3 * fastest,
                    f'{robot}: every solver within 3× of the fastest per call (slowest '
                    f'{worst.solver.split()[1]} {worst.median_us:.1f} µs, fastest {fastest:.1f} '
                    'µs)',
                )
            )
    for robot in results:  # the CGA solver against the elimination it reformulates
        c, p = row(robot, 'ik_node cga'), row(robot, 'ik_node pieper')
        if c and p:
            out.append(
                line(
                    c.median_us <= 3 * p.median_us and c.batch_us <= 3 * p.batch_us,
                    f'{robot}: cga within 3× of pieper (per call {c.median_us:.1f} vs '
                    f'{p.median_us:.1f} µs, batch '
                    f'{c.batch_us:.2f} vs {p.batch_us:.2f} µs/target)',
                )
            )
    for robot, (reach_us, far_us) in extras.get('unreachable', {}).items():
        out.append(
            line(
                far_us <= 2 * reach_us,
                f'{robot}: an unreachable target {far_us:.1f} µs vs a reachable one '
                f'{reach_us:.1f} µs '
                f'(target ≤ 2×)',
            )
        )
    for robot in results:
        r = row(robot, 'ik_node auto')
        complete = r is not None and r.success == 1.0 and r.branches >= r.true_count
        for peer, factor in (
            ('ikpy (zero guess)', 100),
            ('RTB ikine_LM (zero guess)', 100),
            ('RTB ik_LM (zero guess)', 10),
            ('PyBullet (zero guess)', 10),
        ):
            p = row(robot, peer)
            if r and p and np.isfinite(p.median_us):
                ratio = p.median_us / r.median_us
                out.append(
                    line(
                        ratio >= factor and complete,
                        f'{robot}: {ratio:.0f}× faster per call than {peer.split(" (")[0]} '
                        f'({p.median_us:.0f} vs {r.median_us:.1f} µs), every branch: '
                        f'{"yes" if complete else "no"} (target ≥ {factor}×)',
                    )
                )
    out += [
        '',
        "Where one call's time goes (median µs; `auto`; Python entry = the options' plan lookup "
        "and the target's type",
        "checks; compiled call = the plan's kernel called directly: numba's dispatch, the "
        "target's checks, the family",
        'kernel and finalize; compiled work = the same inside compiled code, without the '
        'dispatch; Solution = the',
        "output array and the result object; floor = solve() with the plan's kernel replaced by "
        'a compiled function',
        'that only returns a branch count: what a call costs before it solves anything):',
        '',
        '| robot | solve() | Python entry | compiled call | of it compiled work | Solution '
        '| floor |',
        '|---|---|---|---|---|---|---|',
    ]
    for robot, (total, entry, call, work, floor) in extras.get('breakdown', {}).items():
        out.append(
            f'| {robot} | {total:.1f} | {entry:.1f} | {call:.1f} | {work:.1f} | '
            f'{total - entry - call:.1f} | {floor:.1f} |'
        )
    return '\n'.join(out) + '\n'


def breakdown(chain, targets, calls=2000):
    """
    Return (solve(), Python entry, compiled call, compiled work, floor) median µs of ``auto``.

    Each over ``calls`` single calls.

    The compiled call is :class:`~ik_core.pipeline.Plan`'s kernel called directly (numba's
    dispatch of its three arguments included); the compiled work is the same kernel's time inside
    compiled code (a compiled loop over the targets, divided by their number); the floor is
    solve() with the plan's kernel replaced by a compiled function that only returns a branch
    count: everything a call costs but the solving.
    """
    from ik_core.api import _plan
    from ik_core.options import solve_options
    import numba

    def med_over(inputs, fn):
        fn(inputs[0])
        us = []
        for t in inputs[:calls]:
            t0 = time.perf_counter()
            fn(t)
            us.append((time.perf_counter() - t0) * 1e6)
        return float(np.median(us))

    targets = np.ascontiguousarray(targets)
    total = med_over(targets, lambda t: solve(chain, t))
    plan = _plan(chain, solve_options())
    whole = med_over(targets, plan.solve)
    out = np.empty(plan.out_size)
    call = med_over(targets, lambda t: plan.run(plan.blob, t, out))
    work = compiled_work(plan, targets[:calls])
    # the floor: the same solve() calls with the plan's kernel replaced by one that only returns
    # a real call's branch count (the Solution is then cut from the output array as it was made)
    count = plan.run(plan.blob, targets[0], out)
    run = plan.run
    plan.run = numba.njit(lambda blob, target, out: count)
    try:
        floor = med_over(targets, lambda t: solve(chain, t))
    finally:
        plan.run = run
    return total, total - whole, call, work, floor


def compiled_work(plan, targets, repeats=5):
    """Median over ``repeats`` of µs per target of ``plan``'s kernel run in a compiled loop."""
    import numba

    @numba.njit
    def loop(run, blob, targets, out):
        total = 0
        for i in range(targets.shape[0]):
            total += run(blob, targets[i], out)
        return total

    out = np.empty(plan.out_size)
    loop(plan.run, plan.blob, targets, out)
    us = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        loop(plan.run, plan.blob, targets, out)
        us.append((time.perf_counter() - t0) * 1e6 / len(targets))
    return float(np.median(us))


def unreachable_times(chain, targets, calls=500):
    """
    (reachable, unreachable) median µs of solve().

    The targets, and the same moved 1.5 reach bounds out.
    """
    from ik_core.solvers.base import reach_bound

    far = targets[:calls].copy()
    shift = 1.5 * reach_bound(chain)
    if far.ndim == 3:
        far[:, 0, 3] += shift
    else:
        far[:, 0] += shift
    out = []
    for batch in (targets[:calls], far):
        _, us = timed_calls(lambda t: solve(chain, t).q, batch)
        out.append(float(np.median(us)))
    return tuple(out)


# peers run only for some robots (slow to set up, or only meaningful there)
EXTRA_PEERS = {'ur5e': (rtb_analytic_rows,)}


def ikpy_rows(chain, urdf, targets, q_true, calls, true, rng):
    import warnings

    import ikpy.chain

    with warnings.catch_warnings():
        warnings.simplefilter('ignore')
        full = ikpy.chain.Chain.from_urdf_file(str(urdf), base_elements=[chain.base_link])
        mask = [lk.joint_type != 'fixed' for lk in full.links]
        full = ikpy.chain.Chain(full.links, active_links_mask=mask)
    active = np.flatnonzero(mask)
    rows = []
    for guess in ('zero', 'random'):
        q0s = (
            np.zeros((calls, chain.n))
            if guess == 'zero'
            else rng.uniform(-np.pi, np.pi, (calls, chain.n))
        )
        it = iter(q0s)

        def call(t):
            init = np.zeros(len(full.links))
            init[active] = next(it)
            if np.ndim(t) == 1:
                sol = full.inverse_kinematics(t, initial_position=init)
            else:
                sol = full.inverse_kinematics(
                    t[:3, 3], t[:3, :3], orientation_mode='all', initial_position=init
                )
            return np.asarray(sol)[active][None]

        per, us = timed_calls(call, targets[:calls])
        rows.append(
            score(
                f'ikpy ({guess} guess)',
                chain,
                targets[:calls],
                q_true,
                per,
                us,
                true,
                note='scipy optimizer, one solution',
            )
        )
    return rows


def pybullet_rows(chain, urdf, targets, q_true, calls, true, rng):
    import pybullet as p

    cid = p.connect(p.DIRECT)
    body = p.loadURDF(str(urdf), useFixedBase=True, physicsClientId=cid)
    joints, tip = [], None
    for j in range(p.getNumJoints(body, physicsClientId=cid)):
        info = p.getJointInfo(body, j, physicsClientId=cid)
        if info[2] == p.JOINT_REVOLUTE:
            joints.append(j)
        if info[12].decode() == chain.tip_link:
            tip = j
    rows = []
    for guess in ('zero', 'random'):
        q0s = (
            np.zeros((calls, chain.n))
            if guess == 'zero'
            else rng.uniform(-np.pi, np.pi, (calls, chain.n))
        )
        it = iter(q0s)

        def call(t):
            for j, v in zip(joints, next(it)):
                p.resetJointState(body, j, v, physicsClientId=cid)
            if np.ndim(t) == 1:
                sol = p.calculateInverseKinematics(
                    body,
                    tip,
                    t.tolist(),
                    maxNumIterations=200,
                    residualThreshold=1e-10,
                    physicsClientId=cid,
                )
            else:
                from ik_core.geometry import quat_from_matrix

                sol = p.calculateInverseKinematics(
                    body,
                    tip,
                    t[:3, 3].tolist(),
                    quat_from_matrix(t[:3, :3]).tolist(),
                    maxNumIterations=200,
                    residualThreshold=1e-10,
                    physicsClientId=cid,
                )
            return np.asarray(sol)[None]

        per, us = timed_calls(call, targets[:calls])
        rows.append(
            score(
                f'PyBullet ({guess} guess)',
                chain,
                targets[:calls],
                q_true,
                per,
                us,
                true,
                note='damped least squares, 200 iterations, one solution',
            )
        )
    p.disconnect(cid)
    return rows


def run_peer(fn, *args):
    name = fn.__name__.replace('_rows', '')
    try:
        return fn(*args)
    except Exception as e:  # a peer that cannot handle a robot gets a row that says so
        return [Row(name, note=f'failed: {type(e).__name__}: {str(e)[:120]}')]


def fmt(rows, robot):
    head = (
        f'| {robot} | median µs/call | p99 µs/call | batch µs/target | success | branches / true '
        '| generating found | worst residual | note |'
    )
    lines = [head, '|' + '---|' * 9]
    for r in rows:
        f = lambda v, spec: (  # noqa: E731
            '–' if v is None or (isinstance(v, float) and np.isnan(v)) else format(v, spec)
        )  # noqa: E731
        lines.append(
            f'| {r.solver} | {f(r.median_us, ".1f")} | {f(r.p99_us, ".1f")} | '
            f'{f(r.batch_us, ".2f")} | {f(r.success, ".1%")} | '
            f'{f(r.branches, ".2f")} / {f(r.true_count, ".2f")} | {f(r.generating, ".1%")} | '
            f'{f(r.worst, ".1e")} | {r.note} |'
        )
    return '\n'.join(lines)


def machine():
    try:
        cpu = next(
            line.split(':', 1)[1].strip()
            for line in subprocess.run(
                ['lscpu'], capture_output=True, text=True
            ).stdout.splitlines()
            if line.startswith('Model name')
        )
    except Exception:
        cpu = platform.processor() or 'unknown CPU'
    import os

    versions = []
    for pkg in ('numpy', 'eaik', 'ik-geo', 'roboticstoolbox-python', 'ikpy', 'pybullet'):
        try:
            versions.append(f'{pkg} {md.version(pkg)}')
        except md.PackageNotFoundError:
            versions.append(f'{pkg} not installed')
    return f'{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}; ' + ', '.join(
        versions
    )


def random_general_arm(seed):
    """
    Return a random 6R arm in standard D–H with no special structure (every a_i, α_i away from 0).

    About 1 m.
    """
    rng = np.random.default_rng(seed)
    a = rng.uniform(0.05, 0.5, 6) * rng.choice([-1, 1], 6)
    alpha = rng.uniform(0.3, np.pi - 0.3, 6) * rng.choice([-1, 1], 6)
    return Chain.from_dh(a=a, alpha=alpha, d=rng.uniform(-0.5, 0.5, 6))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--n', type=int, default=10_000, help='targets per robot (default 10^4)')
    ap.add_argument('--calls', type=int, default=1000, help='single calls timed for fast solvers')
    ap.add_argument(
        '--slow-calls', type=int, default=100, help='single calls timed for ikpy and PyBullet'
    )
    ap.add_argument('--robots', nargs='*', default=ROBOTS)
    ap.add_argument(
        '--analytic-only',
        action='store_true',
        help='ours, EAIK and IK-Geo only (no numerical peers)',
    )
    ap.add_argument(
        '--random-arms',
        nargs='*',
        type=int,
        default=list(RANDOM_ARM_SEEDS),
        help='seeds of the random general 6R arms (none: skip them)',
    )
    ap.add_argument('--random-n', type=int, default=2000, help='targets per random general arm')
    ap.add_argument('--out', default=str(REPO / 'bench' / 'RESULTS.md'))
    args = ap.parse_args()
    sections = [
        f'# Benchmark results\n\n{time.strftime("%Y-%m-%d")} on {machine()}.\n',
        f'{args.n} targets per robot by FK of random configurations (seed 0); single calls timed '
        'on the first '
        f'{args.calls} ({args.slow_calls} for ikpy and PyBullet); success = a solution within '
        f'{TOL:g} m / rad by our FK.\n',
    ]
    results, extras = {}, {}
    arms = [(robot, REPO / 'urdf' / f'{robot}.urdf') for robot in args.robots]
    arms += [(f'random_general_6r_{seed}', seed) for seed in args.random_arms]
    for robot, source in arms:
        chain = random_general_arm(source) if isinstance(source, int) else load_urdf(source)
        n = args.n if not isinstance(source, int) else min(args.n, args.random_n)
        rng = np.random.default_rng(0)
        q_true = rng.uniform(-np.pi, np.pi, (n, chain.n))
        fixed = None
        if robot in HOLDS:
            j, v = HOLDS[robot]
            q_true[:, j] = v
            fixed = {j: v}
        T = chain.fk(q_true)
        targets = T[:, :3, 3].copy() if chain.n == 3 else T
        our_rows, true = ours(chain, targets, q_true, min(args.calls, n), fixed)
        held = '' if fixed is None else f'; joint {j + 1} held at {v:g} rad'
        rows = [
            score(
                f'ik_node {name}',
                chain,
                targets[: args.calls],
                q_true,
                per,
                us,
                true,
                batch_us,
                'every branch' + held,
            )
            for name, per, us, batch_us, _ in our_rows
        ]
        rows += run_peer(eaik_rows, chain, targets, q_true, args.calls, true, fixed)
        rows += run_peer(ikgeo_rows, chain, targets, q_true, args.calls, true, fixed)
        # numerical peers do not hold a joint of a 7-DOF arm
        if args.analytic_only or fixed is not None:
            table = fmt(rows, robot)
            print(table + '\n', flush=True)
            sections.append(table + '\n')
            results[robot] = rows
            continue
        rows += run_peer(rtb_rows, chain, targets, q_true, args.calls, true, rng)
        for extra in EXTRA_PEERS.get(robot, ()):
            rows += run_peer(extra, chain, targets, q_true, args.calls, true)
        rows += run_peer(rtb_python_rows, chain, targets, q_true, args.slow_calls, true, rng)
        if not isinstance(source, int):  # ikpy and PyBullet read URDF files
            rows += run_peer(ikpy_rows, chain, source, targets, q_true, args.slow_calls, true, rng)
            rows += run_peer(
                pybullet_rows, chain, source, targets, q_true, args.slow_calls, true, rng
            )
        table = fmt(rows, robot)
        print(table + '\n', flush=True)
        sections.append(table + '\n')
        results[robot] = rows
        extras.setdefault('breakdown', {})[robot] = breakdown(chain, targets)
        extras.setdefault('unreachable', {})[robot] = unreachable_times(chain, targets)
    targets_md = target_lines(results, extras)
    print(targets_md)
    sections.insert(2, targets_md)
    out = Path(args.out)
    # sections other scripts write between marker comments (bench/robustness.py: <!--
    # robustness:begin/end -->) are kept
    kept = re.finditer(
        r'<!-- (\w+):begin -->.*?<!-- \1:end -->\n?',
        out.read_text() if out.is_file() else '',
        re.S,
    )
    out.write_text('\n'.join(sections + [m.group(0) for m in kept]))
    print(f'wrote {args.out}')


if __name__ == '__main__':
    main()
