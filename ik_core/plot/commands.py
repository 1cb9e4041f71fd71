"""
``python -m ik_core plot branches|path|cga``: the pictures from the command line.

    python -m ik_core plot branches --urdf urdf/custom_3R_new.urdf \
        --point 1.7018 0.0164 1.8294 --out out/branches.png
    python -m ik_core plot branches --urdf urdf/dq_6r.urdf --pose 0.6 0.5 0.7 0 0 0 \
        --out out/branches_6r.png
    python -m ik_core plot branches --urdf urdf/iiwa14.urdf --pose 0.5 0 0.6 0 3.1416 0 \
        --hold joint3=0.5 --out out/branches_iiwa14.png
    python -m ik_core plot path --preset dq_paper_line --out out/path.png
    python -m ik_core plot path --urdf urdf/custom_3R_new.urdf \
        --line 1.7018 0.0164 1.8294 1.8 0.0 1.9 --out out/line.png
    python -m ik_core plot path --urdf urdf/custom_3R_new.urdf \
        --arc 1.7018 0.0164 1.8294 1.533 -0.384 1.196 1.311 0.498 1.591
    python -m ik_core plot cga --urdf urdf/custom_3R_new.urdf --point 1.7018 0.0164 2.8294 \
        --out docs/cga_raised_target.png

Angles on the command line and in the text printed are radians, degrees with ``--degrees``
(:mod:`ik_core.cli_angles`); the pictures label angles in degrees.  ``--hold NAME=VALUE``
holds a joint (a 7-joint arm holds one).  Exit status: 0 when the picture is written and
every target (every path step) has a branch, 1 when it is written but a target or some steps
are unreachable, 2 on a bad input or an unsupported chain (nothing written).
"""

from __future__ import annotations

from pathlib import Path
import sys

import numpy as np

from ..cli_angles import add_degrees_argument, add_hold_argument, AngleUnit, JUMP_DEFAULT_RAD

URDF_DIR = Path(__file__).resolve().parents[2] / 'urdf'


def add_parsers(sub, solvers):
    """Add the ``plot`` command and its ``branches`` and ``path`` subcommands to ``sub``."""
    plot = sub.add_parser(
        'plot', help='write a PNG picture of every branch of a target, or of a path followed by IK'
    )
    kinds = plot.add_subparsers(dest='picture', required=True)
    b = kinds.add_parser('branches', help='the arm drawn once per IK branch of one target')
    from ..cli import add_target_arguments

    add_target_arguments(b)
    b.add_argument('--out', default='out/branches.png', help='PNG file (default out/branches.png)')
    p = kinds.add_parser(
        'path',
        help='a Cartesian path and its FK-verified path in 3D, the joint trajectories, jumps and '
        'singular steps',
    )
    src = p.add_mutually_exclusive_group(required=True)
    from ..presets import PRESETS

    src.add_argument(
        '--preset', choices=PRESETS, help='a named path (its robot unless --urdf is given)'
    )
    src.add_argument(
        '--line',
        nargs='+',
        type=float,
        metavar='XYZ',
        help='polyline through these points, 3 numbers each, m (2 points or more)',
    )
    src.add_argument(
        '--arc',
        nargs=9,
        type=float,
        metavar='XYZ',
        help='the arc from start through via to end: 9 numbers, m',
    )
    p.add_argument('--urdf', help='robot file (needed with --line and --arc)')
    p.add_argument('--steps', type=int, default=50, help='control steps per segment (default 50)')
    p.add_argument(
        '--rpy',
        nargs=3,
        type=float,
        metavar=('R', 'P', 'Yaw'),
        help='held tool orientation for 6-joint arms, URDF rpy in rad (deg with --degrees) '
        "(default: the preset's, else home)",
    )
    p.add_argument(
        '--rate', type=float, default=50.0, help='control rate, Hz, for the time axis (default 50)'
    )
    p.add_argument(
        '--jump',
        type=float,
        default=None,
        metavar='ANGLE',
        help=f'a larger joint step is marked as a jump, rad (deg with --degrees) '
        f'(default {JUMP_DEFAULT_RAD:.4f} rad = 10 deg)',
    )
    add_hold_argument(p)
    add_degrees_argument(p)
    p.add_argument(
        '--unit', choices=['m', 'mm'], default='m', help='length unit of the 3D panel (default m)'
    )
    p.add_argument(
        '--out',
        default=None,
        help='PNG file (default out/path_<preset>.png, out/path_line.png or out/path_arc.png)',
    )
    c = kinds.add_parser(
        'cga',
        help="the CGA picture of a 3R position target: C_B, C_A at home and at each branch's θ2, "
        'the torus, the meets',
    )
    c.add_argument('--urdf', required=True, help='robot file (a 3-joint chain)')
    c.add_argument(
        '--point',
        nargs=3,
        type=float,
        required=True,
        metavar=('X', 'Y', 'Z'),
        help='target point, m',
    )
    c.add_argument('--out', default='out/cga.png', help='PNG file (default out/cga.png)')
    add_degrees_argument(c)
    c.add_argument('--base-link', default=None)
    c.add_argument('--tip-link', default=None)
    for parser in (b, p):
        parser.add_argument(
            '--solver', default='auto', choices=['auto', *solvers], help='solver (default auto)'
        )
        parser.add_argument('--base-link', default=None)
        parser.add_argument('--tip-link', default=None)


def run(args):
    """Run ``plot branches`` or ``plot path``; returns the exit status."""
    from ..errors import UnsupportedChain

    try:
        return {'branches': _branches, 'path': _path, 'cga': _cga}[args.picture](args)
    except (UnsupportedChain, ValueError) as e:
        print(f'error: {e}', file=sys.stderr)
        return 2


def _branches(args):
    from .branches_figure import write_branches_figure
    from ..cli import format_solution, solve_target

    chain, target, sol, why = solve_target(args, args.solver)
    print(format_solution(chain, sol, why, AngleUnit(args.degrees)))
    out = write_branches_figure(args.out, chain, target, sol.q, reason=sol.reason)
    print(f'wrote {out}')
    return 0 if sol.count else 1


def _cga(args):
    from .cga_figure import write_cga_figure
    from .. import load_urdf, solve
    from ..cli import format_solution
    from ..solvers import choose_solver

    chain = load_urdf(args.urdf, base_link=args.base_link, tip_link=args.tip_link)
    why = choose_solver(chain, 'cga').why
    target = np.array(args.point, dtype=float)
    sol = solve(chain, target, solver='cga')
    print(format_solution(chain, sol, why, AngleUnit(args.degrees)))
    out = write_cga_figure(args.out, chain, target, sol.q, reason=sol.reason)
    print(f'wrote {out}')
    return 0 if sol.count else 1


def _path(args):
    from .path_figure import write_path_figure
    from .. import load_urdf
    from ..cli_angles import check_holds, parse_holds
    from ..experiments.dq_paper import run_path
    from ..geometry import xyz_fixed_to_matrix
    from ..paths import sample_arc, sample_polyline
    from ..presets import preset

    R = None
    if args.preset:
        pre = preset(args.preset, args.steps)
        urdf, points, R, name = (
            args.urdf or URDF_DIR / pre.robot,
            pre.points,
            pre.orientation,
            args.preset,
        )
    else:
        if not args.urdf:
            raise ValueError('--line and --arc need --urdf')
        if args.line is not None:
            if len(args.line) < 6 or len(args.line) % 3:
                raise ValueError(
                    '--line needs 3 numbers per point and at least two points, got '
                    f'{len(args.line)} numbers'
                )
            points, name = sample_polyline(np.reshape(args.line, (-1, 3)), args.steps), 'line'
        else:
            points, name = sample_arc(*np.reshape(args.arc, (3, 3)), args.steps), 'arc'
        urdf = args.urdf
    unit = AngleUnit(args.degrees)
    if args.rpy is not None:
        R = xyz_fixed_to_matrix(*(unit.read(v) for v in args.rpy))
    jump = JUMP_DEFAULT_RAD if args.jump is None else unit.read(args.jump)
    if not (np.isfinite(jump) and jump > 0):
        raise ValueError(f'--jump must be a finite angle above 0, got {args.jump}')
    holds = parse_holds(args.hold, unit)
    chain = load_urdf(urdf, base_link=args.base_link, tip_link=args.tip_link)
    check_holds(chain, holds, args.solver, True, unit)
    run_ = run_path(chain, name, points, args.solver, R, jump, fixed_joints=holds or None)
    report = run_.report
    print(f'{name} on {chain.name or urdf} ({len(points)} points, solver {args.solver})')
    print('  ' + report.summary(args.degrees).replace('\n', '\n  '))
    out = args.out or f'out/path_{args.preset or name}.png'
    write_path_figure(
        out,
        chain,
        points,
        report,
        run_.verified,
        unit=args.unit,
        title=f'{name} on {chain.name or "robot"}',
        rate_hz=args.rate,
    )
    print(f'wrote {out}')
    return 1 if report.unreachable else 0
