"""
Command line for people without ROS: ``python -m ik_core solve ...``.

    python -m ik_core solve --urdf urdf/custom_3R_new.urdf --point 1.7018 0.0164 1.8294
    python -m ik_core solve --urdf urdf/puma560.urdf --pose 0.4 0.2 0.1 0 1.57 0
    python -m ik_core solve --urdf urdf/iiwa14.urdf --pose 0.5 0 0.6 0 3.1416 0 --hold joint3=0

prints every branch in radians (in degrees with ``--degrees``, which also reads the pose's
angles and the ``--hold`` values in degrees: :mod:`ik_core.cli_angles`) with its FK residual
and flags.  A 7-joint arm is solved with one joint held (``--hold NAME=VALUE``).  Exit status:
0 with at least one branch, 1 when the target is unreachable (the reason is
printed), 2 on a bad input or an unsupported chain: one line on stderr,
no traceback (a usage error too; ``--help`` shows the usage).

``python -m ik_core plot branches|path|cga ...`` writes pictures (see
:mod:`ik_core.plot.commands`); ``experiment dq_paper`` reproduces the dual-quaternion paper;
``reach`` writes a reachability or capability map (:mod:`ik_core.reach_command`).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from . import DEFAULT_POSITION_TOLERANCE, load_urdf, solve
from .cli_angles import (
    add_degrees_argument,
    add_hold_argument,
    AngleUnit,
    check_holds,
    parse_holds,
)
from .geometry import homogeneous, xyz_fixed_to_matrix
from .model.urdf_model import import_yourdfpy_without_meshes
from .solvers import choose_solver, SOLVERS
from .turn_copies import copies_left_out_words, MAX_BRANCHES


def add_target_arguments(parser):
    """
    Add the target options of ``solve`` and ``plot branches`` to a parser.

    ``--urdf`` and one of ``--point X Y Z`` / ``--pose X Y Z R P Yaw``.
    """
    parser.add_argument('--urdf', required=True, help='robot file')
    tgt = parser.add_mutually_exclusive_group(required=True)
    tgt.add_argument(
        '--point',
        nargs=3,
        type=float,
        metavar=('X', 'Y', 'Z'),
        help='position target in the base frame, m (3-joint arms)',
    )
    tgt.add_argument(
        '--pose',
        nargs=6,
        type=float,
        metavar=('X', 'Y', 'Z', 'R', 'P', 'Yaw'),
        help='pose target: position (m) and URDF rpy (X-Y-Z fixed angles; rad, deg with '
        '--degrees) (6-joint arms, 7 with --hold)',
    )
    add_hold_argument(parser)
    add_degrees_argument(parser)


def solve_target(args, solver, respect_limits=True, position_tolerance=None,
                 max_branches=MAX_BRANCHES):
    """
    Load the chain of ``args`` and solve its target: ``(chain, target, solution, why)``.

    The arguments of :func:`add_target_arguments` (``--hold`` and ``--degrees`` included);
    ``why`` says why the solver was chosen.  ``ValueError`` (``UnsupportedChain`` among them)
    for a bad input, a hold in the options' terms (:func:`ik_core.cli_angles.check_holds`).
    """
    from .model.held import held_chain, held_indices

    unit = AngleUnit(args.degrees)
    holds = parse_holds(args.hold, unit)
    chain = load_urdf(args.urdf, base_link=args.base_link, tip_link=args.tip_link)
    check_holds(chain, holds, solver, respect_limits, unit)
    solved = held_chain(chain, held_indices(chain, holds)) if holds else chain
    why = choose_solver(solved, solver).why
    if args.point is not None:
        target = np.array(args.point)
    else:
        rpy = [unit.read(v) for v in args.pose[3:]]
        target = homogeneous(xyz_fixed_to_matrix(*rpy), args.pose[:3])
    options = {} if position_tolerance is None else {'position_tolerance': position_tolerance}
    sol = solve(
        chain,
        target,
        solver=solver,
        respect_limits=respect_limits,
        fixed_joints=holds or None,
        max_branches=max_branches,
        **options,
    )
    if holds:
        held = ', '.join(f'{k} = {unit.text(v)}' for k, v in holds.items())
        why = f'{why}; held {held}'
    return chain, target, sol, why


class OneLineParser(argparse.ArgumentParser):
    """
    An ``ArgumentParser`` whose usage errors are one line (``prog: error: ...``) and exit 2.

    The usage text stays available with ``--help``; a user who mistyped an
    option gets the reason alone, as for every other bad input.
    """

    def error(self, message):
        """Print ``prog: error: message`` to stderr and exit 2."""
        self.exit(2, f'{self.prog}: error: {message}\n')


def _parser():
    p = OneLineParser(
        prog='python -m ik_core', description='Analytic IK: every branch, no initial guess.'
    )
    sub = p.add_subparsers(dest='command', required=True, parser_class=OneLineParser)
    s = sub.add_parser('solve', help='solve a point or pose target and print every branch')
    add_target_arguments(s)
    s.add_argument(
        '--solver', default='auto', choices=['auto', *SOLVERS], help='solver (default auto)'
    )
    s.add_argument('--base-link', default=None)
    s.add_argument('--tip-link', default=None)
    s.add_argument(
        '--no-limits',
        action='store_true',
        help='ignore joint limits (angles wrapped to (-pi, pi])',
    )
    s.add_argument(
        '--tolerance',
        type=float,
        default=DEFAULT_POSITION_TOLERANCE,
        help=f'FK check of every branch, m (default {DEFAULT_POSITION_TOLERANCE:g})',
    )
    s.add_argument(
        '--max-branches',
        type=int,
        default=MAX_BRANCHES,
        help='the most branches printed, 2π copies of joints that turn more than once included '
        f'(default {MAX_BRANCHES}; the rest are counted)',
    )
    e = sub.add_parser('experiment', help='reproduce a published experiment and write its plots')
    e.add_argument(
        'name',
        choices=['dq_paper'],
        help="dq_paper: Section 5 of the dual-quaternion paper (line and arc on the paper's arm)",
    )
    e.add_argument('--out', default='out', help='directory for the PNG files (default out/)')
    e.add_argument('--steps', type=int, default=50, help='control steps per segment (default 50)')
    e.add_argument('--solver', default='dual_quaternion', choices=['auto', *SOLVERS])
    warm = sub.add_parser(
        'warmup',
        help='compile the kernels into the cache, family by family, in parallel (each family '
        'also compiles on its first use)',
    )
    warm.add_argument(
        '--family',
        action='append',
        metavar='NAME',
        help='warm only this family (repeatable); an unknown name lists the families',
    )
    warm.add_argument(
        '--jobs', type=int, default=None, help='worker processes (default: one per core)'
    )
    from .plot import commands as plot_commands

    plot_commands.add_parsers(sub, SOLVERS)
    from . import reach_command

    reach_command.add_parser(sub, SOLVERS)
    return p


def format_solution(chain, sol, why, unit=None, max_branches=MAX_BRANCHES):
    """
    Return the text ``solve`` prints: the robot, the solver and why, every branch and residual.

    Angles in ``unit`` (an :class:`~ik_core.cli_angles.AngleUnit`; radians by default).
    """
    unit = unit or AngleUnit()
    lines = [
        f'robot {chain.name or "?"}: {chain.n} joints {chain.joint_names}, {chain.base_link} -> '
        f'{chain.tip_link}',
        f'solver {sol.solver} ({why})',
    ]
    if sol.count == 0:
        lines.append(f'0 branches: {sol.reason}')
        return '\n'.join(lines)
    lines.append(
        f'{sol.count} branches ({unit.word}; residual in m, for poses the larger of m and rad):'
    )
    if sol.copies_left_out:
        lines.append(copies_left_out_words(sol.copies_left_out, max_branches))
    head = (
        '  #  ' + ''.join(f'{name:>12}' for name in chain.joint_names) + '    residual      flags'
    )
    lines.append(head)
    for k in range(sol.count):
        angles = ''.join(f'{v:12.{unit.decimals}f}' for v in unit.show(sol.q[k]))
        flags = ','.join(sorted(sol.flags[k])) or '-'
        lines.append(f'  {k + 1:<3}{angles}    {sol.residual[k]:12.3e}  {flags}')
    return '\n'.join(lines)


def main(argv=None):
    args = _parser().parse_args(argv)
    if args.command != 'warmup':
        import_yourdfpy_without_meshes()  # reads URDF as kinematics only
    if args.command == 'warmup':
        from .warmup import warmup

        try:
            warmup(args.family, args.jobs)
        except ValueError as e:
            print(f'error: {e}', file=sys.stderr)
            return 2
        return 0
    if args.command == 'experiment':
        from .experiments import dq_paper

        dq_paper.main(args.out, steps=args.steps, solver=args.solver)
        return 0
    if args.command == 'reach':
        from . import reach_command

        return reach_command.run(args)
    if args.command == 'plot':
        from .plot import commands as plot_commands

        return plot_commands.run(args)
    try:
        chain, _, sol, why = solve_target(
            args,
            args.solver,
            respect_limits=not args.no_limits,
            position_tolerance=args.tolerance,
            max_branches=args.max_branches,
        )
    except ValueError as e:  # a bad input, or an unsupported chain (an UnsupportedChain)
        print(f'error: {e}', file=sys.stderr)
        return 2
    print(format_solution(chain, sol, why, AngleUnit(args.degrees), args.max_branches))
    return 0 if sol.count else 1


if __name__ == '__main__':
    sys.exit(main())
