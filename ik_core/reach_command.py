"""
``python -m ik_core reach``: a reachability or capability map from the command line.

    python -m ik_core reach --urdf urdf/custom_3R_new.urdf --box -3 -3 -1 3 3 4 \
        --step 0.1 --out 3r.npz
    python -m ik_core reach --urdf urdf/ur5e.urdf --box -1 -1 -0.5 1 1 1.2 --step 0.05
                            --orientations 16 --out ur5e.npz --png ur5e.png

Writes the map (:class:`ik_core.reach.ReachMap`, ``.npz``) and, with ``--png``, its picture,
and prints the name of each file written.  ``--out`` names the file; a name that does not end
in ``.npz`` and is not an existing file (or device) gets ``.npz`` appended, as numpy does.
The chunks run on a Dask ``LocalCluster`` of ``--workers`` processes (default: this
machine's cores; 0: in this process, no Dask), or on the existing cluster at
``--scheduler tcp://HOST:PORT``; a progress bar on stderr.  Exit status 0 when the map is
written; 2 on a bad input, an output that cannot be created among them (one line on stderr,
checked before any work, nothing written); 1 when writing the map or picture fails (a full
disk: one line on stderr, a partly written new file removed).
"""

from __future__ import annotations

import math
import os
import sys

from .cli_angles import add_degrees_argument
from .reach import MAX_SAMPLES, MAX_VOXELS


def add_parser(sub, solvers):
    """Add the ``reach`` command to the subparsers ``sub``."""
    r = sub.add_parser('reach', help='reachability (points) or capability (poses) map over a box')
    r.add_argument('--urdf', required=True, help='robot file')
    r.add_argument(
        '--box',
        nargs=6,
        type=float,
        required=True,
        metavar=('XMIN', 'YMIN', 'ZMIN', 'XMAX', 'YMAX', 'ZMAX'),
        help='m, base frame',
    )
    r.add_argument('--step', type=float, required=True, help='voxel edge, m')
    ori = r.add_mutually_exclusive_group()
    ori.add_argument(
        '--rpy',
        nargs=3,
        type=float,
        metavar=('R', 'P', 'Y'),
        help='one tool orientation, URDF rpy in rad, deg with --degrees (arms of 4 joints or '
        'more; default: the home orientation)',
    )
    ori.add_argument(
        '--orientations',
        type=int,
        metavar='N',
        help='N orientations spread evenly over SO(3) (super-Fibonacci spiral)',
    )
    r.add_argument(
        '--hold',
        action='append',
        default=[],
        metavar='NAME=VALUE',
        help='hold a joint at VALUE rad, deg with --degrees (7-joint arms; default: see '
        'docs/reachability.md)',
    )
    add_degrees_argument(r)
    r.add_argument(
        '--workers',
        type=int,
        default=None,
        help="local Dask worker processes (default: this machine's cores; 0: no Dask)",
    )
    r.add_argument(
        '--scheduler',
        default=None,
        metavar='ADDRESS',
        help='tcp://HOST:PORT of an existing Dask scheduler instead of a local cluster',
    )
    r.add_argument(
        '--timeout',
        type=float,
        default=10.0,
        help='seconds to wait for --scheduler before giving up (default 10)',
    )
    r.add_argument(
        '--max-voxels',
        type=int,
        default=MAX_VOXELS,
        help=f'refuse a grid of more voxels (default {MAX_VOXELS})',
    )
    r.add_argument(
        '--max-samples',
        type=int,
        default=MAX_SAMPLES,
        help='refuse a map of more samples, voxels x orientations (the targets solved; '
        f"voxels for a point arm) (default {MAX_SAMPLES}); one voxel's orientations must "
        'also fit one chunk of 8192 samples',
    )
    r.add_argument('--solver', default='auto', choices=['auto', *solvers])
    r.add_argument('--base-link', default=None)
    r.add_argument('--tip-link', default=None)
    r.add_argument(
        '--out',
        required=True,
        help='the map file; .npz is appended to a new name without it (the name written is '
        'printed)',
    )
    r.add_argument('--png', default=None, help='also draw the map into this PNG file')


def output_name(out):
    """Return the file a map named ``out`` is written to: ``out``, or ``out.npz`` when new."""
    out = os.fspath(out)
    if out.endswith('.npz') or os.path.exists(out):
        return out
    return out + '.npz'


def _check_writable(path, what):
    """
    Raise ``OSError`` (with ``what`` and the reason) unless ``path`` can be opened for writing.

    An existing file is opened for appending (nothing truncated); a new one is created and
    removed again.  A directory, a missing directory, or a place the user may not write is
    refused here, before the map is computed.
    """
    if os.path.isdir(path):
        raise OSError(f'cannot write the {what} to {path}: it is a directory')
    try:
        if os.path.exists(path):
            open(path, 'ab').close()
        else:
            open(path, 'xb').close()
            os.remove(path)
    except OSError as e:
        raise OSError(f'cannot write the {what} to {path}: {e.strerror or e}') from None


def _write(path, what, write):
    """Call ``write(file)`` on ``path`` opened for writing; ``OSError`` names ``what``."""
    new = not os.path.exists(path)
    try:
        with open(path, 'wb') as f:
            write(f)
    except OSError as e:
        if new and os.path.isfile(path):
            os.remove(path)  # no half-written map left behind
        raise OSError(f'cannot write the {what} to {path}: {e.strerror or e}') from None


def run(args):
    """Run ``reach``; the exit status."""
    from . import load_urdf
    from .cli_angles import AngleUnit, parse_holds
    from .errors import UnsupportedChain
    from .geometry import xyz_fixed_to_matrix
    from .reach import (
        check_samples,
        CHUNK_SAMPLES,
        connect,
        reachability_map,
        rotations_of,
        text_progress,
        voxel_grid,
    )

    try:
        if args.workers is not None and args.scheduler is not None:
            raise ValueError('give --workers or --scheduler, not both')
        if args.workers is not None and args.workers < 0:
            raise ValueError(f'--workers must be 0 (no Dask) or more, got {args.workers}')
        if not (math.isfinite(args.timeout) and args.timeout > 0):
            raise ValueError(
                f'--timeout must be a finite number of seconds above 0, got {args.timeout}'
            )
        if args.max_voxels < 1:
            raise ValueError(f'--max-voxels must be 1 or more, got {args.max_voxels}')
        if args.max_samples < 1:
            raise ValueError(f'--max-samples must be 1 or more, got {args.max_samples}')
        if args.rpy is not None and not all(math.isfinite(v) for v in args.rpy):
            raise ValueError(f'--rpy must be finite, got {args.rpy}')
        chain = load_urdf(args.urdf, base_link=args.base_link, tip_link=args.tip_link)
        unit = AngleUnit(args.degrees)
        orientations = (
            args.orientations
            if args.orientations is not None
            else xyz_fixed_to_matrix(*(unit.read(v) for v in args.rpy))
            if args.rpy is not None
            else None
        )
        holds = parse_holds(args.hold, unit) if args.hold else None
        # refused here, before a cluster starts
        centers, _ = voxel_grid(args.box, args.step, args.max_voxels)
        check_samples(chain, centers.shape[0], orientations, args.max_samples, CHUNK_SAMPLES)
        rotations_of(chain, orientations)
        out = output_name(args.out)
        _check_writable(out, 'map')
        if args.png and os.path.isdir(args.png):
            raise OSError(f'cannot write the picture to {args.png}: it is a directory')
        client = None
        if args.workers != 0:
            client = connect(args.scheduler, args.workers or None, args.timeout)
        try:
            m = reachability_map(
                chain,
                args.box,
                args.step,
                orientations,
                client,
                holds,
                args.solver,
                args.max_voxels,
                progress=text_progress(),
                urdf=args.urdf,
                max_samples=args.max_samples,
            )
        finally:
            if client is not None:
                cluster = client.cluster if args.scheduler is None else None
                client.close()
                if cluster is not None:
                    cluster.close()
    except (ValueError, UnsupportedChain, OSError) as e:
        print(f'error: {e}', file=sys.stderr)
        return 2
    try:
        _write(out, 'map', m.save)
    except OSError as e:
        print(f'error: {e}', file=sys.stderr)
        return 1
    reached = float((m.reachable > 0).mean()) * 100.0
    kind = (
        f'{len(m.reachable)} voxels'
        if m.rotations.shape[0] == 0
        else f'{len(m.reachable)} voxels x {m.rotations.shape[0]} orientations'
    )
    held = ', '.join(f'{k} = {unit.text(v)}' for k, v in m.fixed_joints.items())
    print(
        f'wrote {out}: {kind} = {m.samples} samples in {m.seconds:.1f} s '
        f'({m.samples / max(m.seconds, 1e-9):.0f} samples/s); {reached:.1f} % of the voxels '
        f'reached' + (f'; held {held}' if held else '')
    )
    if args.png:
        from .plot.reach_figure import write_reach_figure

        try:
            png = write_reach_figure(args.png, m, chain)
        except OSError as e:
            reason = e.strerror or e
            print(f'error: cannot write the picture to {args.png}: {reason}', file=sys.stderr)
            return 1
        print(f'wrote {png}')
    return 0
