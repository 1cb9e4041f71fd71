"""
The makers' URDF files (urdf/makers/, docs/robots.md): what ``solver='auto'`` does with each.

Prints one markdown table row per file: the robot, its joints, the family and solver auto chooses,
the route (exact: solved as it is; refined: solved on an idealized copy within the structure
tolerance, then refined on the true chain; reversed: solved from tool to base; virtual joints: a
short arm solved as the arm with them appended), the median µs per
``solve`` call, the branches found by auto against the general elimination's on the same poses
(summed), how often the generating configuration was among auto's branches, and the largest
residual of auto's branches.  7R arms are solved with one joint held (test/core/makers_data.py
names it): "µs" is the call with the held joint at each pose's own value (a new value every call),
"µs one hold" the same arm with the held joint at one value for every pose (poses generated
with it there).  Short arms auto refuses get the refusal's first words.

Poses: FK of random configurations over each joint's whole range (seed 0); branches are wrapped
(``respect_limits=False``) so the two solvers' sets compare one to one.  Timings are one run on
this machine, not a claim: run ``.venv/bin/python bench/makers_files.py [--poses N]`` from the
repository root (after ``make install``; the first run compiles the kernels).
"""

from __future__ import annotations

import argparse
import importlib
from pathlib import Path
import sys
import time

from ik_core import solve, UnsupportedChain
from ik_core.model.families import classify_chain
from ik_core.model.held import held_chain
from ik_core.solvers import choose_solver, DEFAULT_STRUCTURE_TOLERANCE
from marked_sections import markers, write_section
import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

# the files' table and checks, shared with test/core/test_makers_urdfs.py
md = importlib.import_module('test.core.makers_data')

ONE_HOLD = 0.5  # rad: the held value of the "one hold" column (inside every arm's limits)
HEADER = (
    '| file | robot | joints | auto: solver (family) | route | µs | µs one hold '
    '| branches auto / general | generating found | max residual |'
)


def _family(choice):
    """Return the solver and family auto runs: a refined choice's at the structure tolerance."""
    fam = classify_chain(
        choice.chain,
        length_tol=DEFAULT_STRUCTURE_TOLERANCE * choice.chain.scale,
        angle_tol=DEFAULT_STRUCTURE_TOLERANCE,
    ) if choice.refine else classify_chain(choice.chain)
    if choice.name == 'general':
        return 'general'
    return f'{choice.name} ({fam.name}: {fam.position})'


def _route(choice):
    words = [w for w, on in (('reversed', choice.reversed), ('refined', choice.refine)) if on]
    if choice.augmented:
        words.append(f'{choice.augmented} virtual joints')
    return ', '.join(words) or 'exact'


def _first_reason(reason):
    """Return paden_kahan's sentence of a refusal (the family solver of short arms)."""
    if 'paden_kahan: ' in reason:
        reason = reason.split('paden_kahan: ', 1)[1]
    return reason.split(';')[0].split('.  ')[0]


def _median_us(calls):
    times = []
    for call in calls:
        t = time.perf_counter()
        call()
        times.append(time.perf_counter() - t)
    return 1e6 * float(np.median(times))


def _one_hold_us(maker, chain, qs):
    """Median µs of auto on the poses of ``qs`` with the held joint at ONE_HOLD in every one."""
    fixed = qs.copy()
    fixed[:, maker.hold] = ONE_HOLD
    held = {chain.joint_names[maker.hold]: ONE_HOLD}

    def call(T):
        return solve(chain, T, respect_limits=False, fixed_joints=held)

    targets = chain.fk(fixed)
    call(targets[0])
    return _median_us([lambda T=T: call(T) for T in targets])


def _row(maker, poses):
    chain = md.load(maker)
    qs = md.random_configurations(chain, np.random.default_rng(0), poses)
    sub = (
        chain if maker.hold is None else held_chain(chain, {maker.hold: float(qs[0, maker.hold])})
    )
    try:
        choice = choose_solver(sub, 'auto')
    except UnsupportedChain as e:
        reason = _first_reason(e.reason)
        return f'| `{maker.file}` | {maker.robot} | {chain.n} | refused: {reason} | refused |' + (
            ' – |' * 5
        )
    if chain.n < 6:  # a short arm auto takes: its own poses, no general elimination to compare
        found = sum(md.contains(md.solve_pose(maker, chain, q, 'auto').q, q) for q in qs)
        us = _median_us([lambda q=q: md.solve_pose(maker, chain, q, 'auto') for q in qs])
        return (
            f'| `{maker.file}` | {maker.robot} | {chain.n} | {_family(choice)} | '
            f'{_route(choice)} | {us:.0f} | – | – | {found}/{poses} | – |'
        )
    auto = [md.solve_pose(maker, chain, q, 'auto') for q in qs]  # compiles, fills caches
    general = [md.solve_pose(maker, chain, q, 'general') for q in qs]
    # new poses: on a 7R arm a held value never seen before in every call
    fresh = md.random_configurations(chain, np.random.default_rng(1), poses)
    us = _median_us([lambda q=q: md.solve_pose(maker, chain, q, 'auto') for q in fresh])
    one = '–' if maker.hold is None else f'{_one_hold_us(maker, chain, qs):.0f}'
    n_auto = sum(a.q.shape[0] for a in auto)
    n_general = sum(g.q.shape[0] for g in general)
    lost = sum(len(md.missing(g.q[g.residual <= md.EXACT], a.q)) for a, g in zip(auto, general))
    found = sum(md.contains(a.q, q) for a, q in zip(auto, qs))
    worst = max((float(a.residual.max()) for a in auto if a.q.shape[0]), default=float('nan'))
    return (
        f'| `{maker.file}` | {maker.robot} | {chain.n} | {_family(choice)} | {_route(choice)} | '
        f'{us:.0f} | {one} | {n_auto} / {n_general}'
        + (f' ({lost} missed)' if lost else '')
        + ' | '
        f'{found}/{poses} | {worst:.1e} |'
    )


def main():
    """Print the table, and write it as the ``makers_files`` section of bench/RESULTS.md."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--poses', type=int, default=30, help='poses per arm (default 30)')
    parser.add_argument('--out', default=str(REPO / 'bench' / 'RESULTS.md'),
                        help="the results file ('' for none)")
    args = parser.parse_args()
    rows = [HEADER, '|' + ' --- |' * HEADER.count(' | ') + ' --- |']
    for maker in md.MAKERS:
        rows.append(_row(maker, args.poses))
        print(rows[-1] if len(rows) > 3 else '\n'.join(rows), flush=True)
    begin, end = markers('makers_files')
    text = '\n'.join([
        begin,
        "## Makers' files (bench/makers_files.py)",
        '',
        f'{args.poses} poses per arm; "µs" the median solve() call, a 7R arm with its held joint '
        'at a new value every call; "µs one hold" at one value (the module doc of '
        'bench/makers_files.py).',
        '',
        *rows,
        end,
        '',
    ])
    if args.out:
        write_section(Path(args.out), 'makers_files', text)


if __name__ == '__main__':
    main()
