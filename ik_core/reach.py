"""
Reachability and capability maps: which voxels of a box an arm reaches, and how well.

A map samples a box (base frame, metres) on a voxel grid and solves every sample with
:func:`ik_core.solve_batch`:

* 2- and 3-joint arms take the voxel centres as point targets;
* arms with four joints or more take poses: each voxel centre with every rotation of
  ``orientations`` (one given tool orientation, the home one by default, or N rotations spread
  evenly over SO(3) by :func:`so3_grid`).  A 7-joint arm holds one joint
  (:func:`default_hold`, or ``fixed_joints``); arms with 4 or 5 joints are solved for the
  components of each pose they control (``partial_pose='closest'``).

A branch is counted once modulo 2π, when one of its 2π copies is inside the joint limits
(:func:`within_limits`): ``solve`` lists every copy within the limits, and a joint of range
±2π (the UR arms') would count each branch twice per joint.  Per voxel the map holds
``reachable`` (the fraction of its orientations with at least one such branch; 0 or 1 for
points), ``branches`` (the mean branch count over its orientations) and ``sigma_min`` (the
smallest singular value of the Jacobian, over every branch of every orientation of the voxel;
NaN where nothing is reached).  The Jacobian is the whole chain's (held joints included), base
frame, its position rows only for point targets:
``sigma_min`` is in metres per radian for points and mixes m/rad and rad/rad for poses.

The work is cut into chunks of voxels, each one ``solve_batch`` call (:func:`map_chunk`).
Without a Dask client they run in this process, one after another; with a
``distributed.Client`` (a ``LocalCluster`` on this machine or an existing cluster) each
chunk is a task, run on one thread of a worker (numba's threads are set to one inside a task:
the parallelism is the cluster's).  The map is the same either way.  The file format
(:meth:`ReachMap.save`) is described in ``docs/reachability.md``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math
import sys
import time
import zipfile

import numpy as np

from .geometry import quat_to_matrix
from .text import shorten

MAX_VOXELS = 1_000_000  # a larger grid is refused unless the caller raises the limit
# voxels x orientations (the targets solved) above this are refused unless the caller raises
# the limit: minutes of work at the tens of thousands of samples a second of two cores
MAX_SAMPLES = 10_000_000
CHUNK_SAMPLES = 8192  # targets per solve_batch call (one Dask task)
HOLD_PREFERENCE = (2, 6)  # 0-based joints a 7-joint arm holds first (see default_hold)
# the golden ratios of the super-Fibonacci spiral: psi is the real root of psi**4 = psi + 4
_PHI = math.sqrt(2.0)
_PSI = 1.533751168755204288118041


def so3_grid(count):
    """
    ``count`` rotation matrices (count, 3, 3) spread evenly over SO(3), deterministic.

    The super-Fibonacci spiral of M. Alexa, *Super-Fibonacci Spirals: Fast, Low-Discrepancy
    Sampling of SO(3)*, CVPR 2022 (its Algorithm 1): sample ``i`` is the unit quaternion
    ``(r sin a, r cos a, R sin b, R cos b)`` with ``s = i + 1/2``, ``r = sqrt(s / count)``,
    ``R = sqrt(1 - s / count)``, ``a = 2 pi s / sqrt(2)``, ``b = 2 pi s / psi`` (psi**4 = psi + 4).
    The quaternions are read as (x, y, z, w).  ``count`` = 1 gives one rotation, not the identity.
    """
    count = _positive_int(count, 'orientations')
    s = np.arange(count, dtype=float) + 0.5
    r, R = np.sqrt(s / count), np.sqrt(1.0 - s / count)
    a, b = 2.0 * np.pi * s / _PHI, 2.0 * np.pi * s / _PSI
    return quat_to_matrix(
        np.stack([r * np.sin(a), r * np.cos(a), R * np.sin(b), R * np.cos(b)], axis=1)
    )


def _positive_int(value, name):
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValueError(f'{name} must be a positive integer, got {value!r}')
    return int(value)


def voxel_grid(box, step, max_voxels=MAX_VOXELS):
    """
    Voxel centres ``(M, 3)`` and the voxel counts per axis ``(nx, ny, nz)`` of ``box``.

    ``box`` is ``(xmin, ymin, zmin, xmax, ymax, zmax)`` in metres, ``step`` the voxel edge (m).
    Each axis has ``ceil(extent / step)`` voxels, the first starting at the box's minimum, so
    the last one may stick out of the box by less than a step.  Centres are ordered with z
    fastest, then y, then x (``centers.reshape(nx, ny, nz, 3)``).  Raises ``ValueError`` for a
    box that is not six finite numbers with each maximum above its minimum, a step that is
    not a finite number above 0, or more voxels than ``max_voxels``.
    """
    try:
        b = np.asarray(box, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(
            f'box must be six numbers XMIN YMIN ZMIN XMAX YMAX ZMAX, got {box!r}'
        ) from None
    if b.shape != (6,):
        raise ValueError(
            f'box must be six numbers XMIN YMIN ZMIN XMAX YMAX ZMAX, got shape {b.shape}'
        )
    if not np.all(np.isfinite(b)):
        raise ValueError(f'box must be finite, got {b.tolist()}')
    lo, hi = b[:3], b[3:]
    for axis, (a, c) in zip('xyz', zip(lo, hi)):
        if not c > a:
            raise ValueError(
                f'the box is {"empty" if c == a else "inverted"} in {axis}: '
                f'{axis}max = {c:g} must be above {axis}min = {a:g} m'
            )
    if isinstance(step, bool) or not isinstance(step, (int, float, np.floating, np.integer)):
        raise ValueError(f'step must be a number of metres, got {step!r}')
    step = float(step)
    if not (math.isfinite(step) and step > 0):
        raise ValueError(f'step must be a finite number of metres above 0, got {step!r}')
    resolution = float(np.spacing(np.abs(b).max()))
    if step <= 4.0 * resolution:
        raise ValueError(
            f'step {step:g} m is below the resolution of the numbers of the box '
            f'({resolution:.3g} m): its voxel centres would coincide'
        )
    # counted in floats first: a tiny step makes more voxels per axis than an int64 holds
    with np.errstate(over='ignore'):
        per_axis = np.maximum(1.0, np.ceil((hi - lo) / step - 1e-9))
        total = float(np.prod(per_axis))  # inf when the product overflows: refused below
    if not total <= max_voxels:
        n = ' x '.join(f'{c:.0f}' if c < 1e15 else f'{c:.3g}' for c in per_axis)
        many = f'{total:.0f}' if total < 1e15 else f'{total:.3g}' if math.isfinite(total) else (
            'more than 1e308'
        )
        raise ValueError(
            f'step {step:g} m makes {n} = {many} voxels, '
            f'more than the limit of {max_voxels} (take a larger step, or raise the limit: '
            'max_voxels, --max-voxels)'
        )
    counts = per_axis.astype(np.int64)
    axes = [lo[k] + (np.arange(counts[k]) + 0.5) * step for k in range(3)]
    grid = np.stack(np.meshgrid(*axes, indexing='ij'), axis=-1).reshape(-1, 3)
    return grid, tuple(int(c) for c in counts)


def check_samples(chain, voxels, orientations, max_samples=MAX_SAMPLES, chunk_samples=None):
    """
    Refuse a map of more samples (voxels x orientations) than ``max_samples``: ``ValueError``.

    Checked before any rotation is made, so that a huge ``orientations`` count costs nothing.
    ``orientations`` as :func:`rotations_of` takes it; a point-target arm has one sample per
    voxel.  With ``chunk_samples`` given, one voxel's orientations must also fit one chunk
    (a chunk is one ``solve_batch`` call holding every branch of its samples in memory).
    """
    if takes_points(chain) or orientations is None:
        per = 1
    elif isinstance(orientations, (int, np.integer)) and not isinstance(orientations, bool):
        per = _positive_int(orientations, 'orientations')
    else:
        shape = np.shape(orientations)
        per = 1 if len(shape) < 3 else int(shape[0])
    total = voxels * per
    if total > max_samples:
        raise ValueError(
            f'{voxels} voxels x {per} orientations = {total} samples, more than the limit of '
            f'{max_samples} (fewer orientations or a larger step, or raise the limit: '
            'max_samples, --max-samples)'
        )
    if chunk_samples is not None and per > chunk_samples:
        raise ValueError(
            f'{per} orientations per voxel is more than one chunk of {chunk_samples} samples '
            f'holds (give at most {chunk_samples})'
        )
    return total


def takes_points(chain):
    """Tell whether ``chain``'s samples are point targets (2 or 3 joints) or poses (False)."""
    return chain.n <= 3


def default_hold(chain, solver='auto'):
    """
    Return the joint a 7-joint arm holds in a map when none is given: ``{name: radians}``.

    ``{}`` for an arm that is not a 7-joint one.

    Among the joints whose hold leaves a 6R that a solver supports
    (:func:`ik_core.solvers.redundancy.holdable_joints`), the first of joint 3 (the upper-arm
    roll, the usual redundancy parameter of S-R-S arms) and joint 7 (the flange roll) whose
    remaining 6R a structured solver takes (not ``general``, which is slower), else the first
    of those two holdable, else the first holdable joint.  Held at 0 rad, or at the middle of
    its limits when 0 is outside them.  A hold of the elbow (joint 4) or of joint 1 is never
    the default: it would fix the shoulder-wrist distance or the base rotation, and the map
    would be that of a different robot.  This gives joint 3 for the KUKA iiwa and the Kinova
    Gen3, joint 7 for the Franka Panda.
    """
    if chain.n != 7:
        return {}
    from .model.held import held_chain
    from .solvers import choose_solver
    from .solvers.redundancy import holdable_joints

    holdable = holdable_joints(chain, solver)
    if not holdable:
        return {}  # solve_batch refuses the chain and names the reason

    def structured(i):
        return choose_solver(held_chain(chain, {i: 0.4137}), solver).name != 'general'

    preferred = [i for i in HOLD_PREFERENCE if i in holdable]
    pick = next(
        (i for i in preferred if structured(i)), preferred[0] if preferred else holdable[0]
    )
    lo, hi = chain.limits[pick].tolist()
    value = 0.0 if lo <= 0.0 <= hi else 0.5 * (lo + hi)
    return {chain.joint_names[pick]: value}


def rotations_of(chain, orientations):
    """
    Return the rotations (R, 3, 3) of a map's pose samples, or (0, 3, 3) for a point-target arm.

    ``orientations``: None (the home tool orientation), an int N (:func:`so3_grid`), a
    rotation (3, 3) or rotations (R, 3, 3).  A point-target arm takes None only.
    """
    if takes_points(chain):
        if orientations is not None:
            raise ValueError(f'a {chain.n}-joint arm takes point targets: give no orientations')
        return np.zeros((0, 3, 3))
    if orientations is None:
        return chain.home[:3, :3].copy()[None]
    if isinstance(orientations, (int, np.integer)) and not isinstance(orientations, bool):
        return so3_grid(orientations)
    try:
        R = np.array(orientations, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(
            f'orientations must be a count or rotation matrices, got {orientations!r}'
        ) from None
    if R.shape == (3, 3):
        R = R[None]
    if R.ndim != 3 or R.shape[1:] != (3, 3) or R.shape[0] == 0:
        raise ValueError(
            'orientations must be a count, a (3, 3) rotation or (R, 3, 3) rotations, '
            f'got shape {R.shape}'
        )
    if not np.all(np.isfinite(R)):
        raise ValueError('orientations must be finite')
    err = np.abs(R @ np.swapaxes(R, 1, 2) - np.eye(3)).max(axis=(1, 2))
    det = np.linalg.det(R)
    bad = np.flatnonzero((err > 1e-6) | (det < 0))
    if bad.size:
        raise ValueError(
            f'orientation {int(bad[0])} is not a rotation '
            f'(|R Rt - I| = {err[bad[0]]:.2g}, det {det[bad[0]]:.3g})'
        )
    return R


def within_limits(chain, q):
    """
    (k,) bool: whether some 2π copy of each configuration ``q`` (k, n) is inside the joint limits.

    Per joint, a copy ``q + 2πm`` lies in ``[lo, hi]`` (widened by the chain's limit tolerance)
    for an integer ``m`` exactly when ``ceil((lo - q) / 2π) <= floor((hi - q) / 2π)``.
    """
    from .model.chain import LIMIT_TOLERANCE

    lo, hi = chain.limits[:, 0] - LIMIT_TOLERANCE, chain.limits[:, 1] + LIMIT_TOLERANCE
    two_pi = 2.0 * np.pi
    return np.all(np.ceil((lo - q) / two_pi) <= np.floor((hi - q) / two_pi), axis=1)


def map_chunk(chain, centers, rotations, fixed_joints=None, solver='auto', threads=None):
    """
    ``(reachable, branches, sigma_min)`` (V,) each for the voxel centres ``centers`` (V, 3).

    One :func:`ik_core.solve_batch` call over every sample of the chunk (the voxels times
    ``rotations``, or the voxels as points when ``rotations`` is empty); see the module doc
    for what the three values are.  ``threads`` given: numba's
    threads of this thread are set to it first (a Dask task sets 1).
    """
    from .api import solve_batch
    from .refine import jacobian_and_pose

    if threads is not None:
        from .numerics.jit import set_threads

        set_threads(threads)
    V, R = centers.shape[0], rotations.shape[0]
    if R == 0:
        targets, per = np.ascontiguousarray(centers, dtype=float), 1
    else:
        targets = np.broadcast_to(np.eye(4), (V, R, 4, 4)).copy()
        targets[:, :, :3, :3] = rotations[None]
        targets[:, :, :3, 3] = centers[:, None, :]
        targets, per = targets.reshape(V * R, 4, 4), R
    # branches modulo 2π (respect_limits=False: each once, wrapped to (-π, π]), kept when one of
    # their 2π copies is inside the limits: a joint of range ±2π would count each branch 2^n times
    bat = solve_batch(
        chain, targets, solver=solver, respect_limits=False, fixed_joints=fixed_joints or None
    )
    rows = np.arange(bat.q.shape[1])[None, :] < bat.count[:, None]
    inside = rows.copy()
    inside[rows] = within_limits(chain, bat.q[rows])
    kept = inside.sum(axis=1)
    count = kept.reshape(V, per)
    sigma = np.full(V * per, np.inf)
    q = bat.q[inside]  # every branch kept, target-major
    if q.shape[0]:
        J, _ = jacobian_and_pose(chain, q)
        s = np.linalg.svd(J[:, :3] if R == 0 else J, compute_uv=False)[:, -1]
        np.minimum.at(sigma, np.repeat(np.arange(V * per), kept), s)
    sigma = sigma.reshape(V, per).min(axis=1)
    sigma[~np.isfinite(sigma)] = np.nan
    return (count > 0).mean(axis=1), count.mean(axis=1), sigma


@dataclass
class ReachMap:
    """
    A reachability (points) or capability (poses) map and the inputs that made it.

    ``centers`` (M, 3) m, base frame; ``reachable``, ``branches``, ``sigma_min`` (M,) as in
    the module doc; ``shape`` the voxels per axis (``centers.reshape(*shape, 3)``); ``box``
    (6,) m; ``step`` m; ``rotations`` (R, 3, 3) (R = 0 for point targets);
    ``orientation_method`` ``'points'``, ``'home'``, ``'given'`` or ``'super-fibonacci'``;
    ``fixed_joints`` {name: rad} held; ``robot``, ``base_link``, ``tip_link``, ``joint_names``,
    ``solver``, ``urdf`` (the robot file, when known); ``seconds`` the time it took.
    """

    centers: np.ndarray
    reachable: np.ndarray
    branches: np.ndarray
    sigma_min: np.ndarray
    shape: tuple
    box: np.ndarray
    step: float
    rotations: np.ndarray
    orientation_method: str
    robot: str
    base_link: str
    tip_link: str
    joint_names: list
    fixed_joints: dict = field(default_factory=dict)
    solver: str = 'auto'
    urdf: str = ''
    seconds: float = float('nan')

    @property
    def samples(self):
        """How many targets were solved: voxels times orientations (voxels for points)."""
        return self.centers.shape[0] * max(self.rotations.shape[0], 1)

    def save(self, path):
        """
        Write the map in ``.npz`` form to ``path`` (numpy arrays only: no pickle to load).

        ``path``: a file name (numpy appends ``.npz`` when it does not end so) or a binary file.
        """
        np.savez_compressed(
            path,
            centers=self.centers,
            reachable=self.reachable,
            branches=self.branches,
            sigma_min=self.sigma_min,
            shape=np.array(self.shape, dtype=np.int64),
            box=self.box,
            step=np.float64(self.step),
            orientations=self.rotations,
            orientation_method=np.str_(self.orientation_method),
            robot=np.str_(self.robot),
            base_link=np.str_(self.base_link),
            tip_link=np.str_(self.tip_link),
            joint_names=np.array(self.joint_names, dtype=str),
            fixed_joint_names=np.array(list(self.fixed_joints), dtype=str),
            fixed_joint_values=np.array(list(self.fixed_joints.values()), dtype=float),
            solver=np.str_(self.solver),
            urdf=np.str_(self.urdf),
            seconds=np.float64(self.seconds),
        )

    @classmethod
    def load(cls, path):
        """Read a map written by :meth:`save`; ``ValueError`` names what is wrong with the file."""
        try:
            with np.load(path, allow_pickle=False) as f:
                d = {k: f[k] for k in f.files}
        except (OSError, ValueError, EOFError, zipfile.BadZipFile) as e:
            raise ValueError(f'cannot read the map {shorten(path)}: {shorten(e, 200)}') from None
        need = (
            'centers',
            'reachable',
            'branches',
            'sigma_min',
            'shape',
            'box',
            'step',
            'orientations',
            'base_link',
        )
        missing = [k for k in need if k not in d]
        if missing:
            raise ValueError(f'{path} is not a reachability map: no {", ".join(missing)}')
        c = np.asarray(d['centers'], dtype=float)
        M = c.shape[0] if c.ndim == 2 and c.shape[1] == 3 else -1
        if M < 0 or any(np.shape(d[k]) != (M,) for k in ('reachable', 'branches', 'sigma_min')):
            raise ValueError(
                f'{path}: centers must be (M, 3) and reachable, branches, sigma_min (M,)'
            )
        if not np.all(np.isfinite(c)):
            raise ValueError(f'{path}: centers must be finite')

        def text(key):
            return str(d[key]) if key in d else ''

        try:
            return cls._of_arrays(d, c, text)
        except (TypeError, ValueError, KeyError, IndexError) as e:  # a field of the wrong shape
            raise ValueError(f'{shorten(path)} is not a readable map: {shorten(e, 200)}') from None

    @classmethod
    def _of_arrays(cls, d, c, text):
        names = [str(n) for n in d.get('fixed_joint_names', [])]
        values = [float(v) for v in d.get('fixed_joint_values', [])]
        return cls(
            c,
            d['reachable'].astype(float),
            d['branches'].astype(float),
            d['sigma_min'].astype(float),
            tuple(int(v) for v in d['shape']),
            d['box'].astype(float),
            float(d['step']),
            d['orientations'].astype(float),
            text('orientation_method'),
            text('robot'),
            text('base_link'),
            text('tip_link'),
            [str(n) for n in d.get('joint_names', [])],
            dict(zip(names, values)),
            text('solver') or 'auto',
            text('urdf'),
            float(d['seconds']) if 'seconds' in d else float('nan'),
        )


def chunk_bounds(voxels, per, chunk_samples, threads):
    """
    Return the chunks' ``(start, stop)`` voxel ranges: at most ``chunk_samples`` samples each.

    ``per`` samples per voxel.  The chunk count is rounded up to a multiple of ``threads`` (the
    cluster's worker threads), at most one chunk per voxel, and the sizes differ by at most one
    voxel, so that the last round of tasks keeps every worker busy: 17 chunks on 2 workers take
    9 rounds, 18 of them also 9.
    """
    per_chunk = max(1, int(chunk_samples) // per)
    count = -(-voxels // per_chunk)
    count = max(1, min(voxels, -(-count // threads) * threads))
    edges = [voxels * k // count for k in range(count + 1)]
    return list(zip(edges[:-1], edges[1:]))


def reachability_map(
    chain,
    box,
    step,
    orientations=None,
    client=None,
    fixed_joints=None,
    solver='auto',
    max_voxels=MAX_VOXELS,
    chunk_samples=CHUNK_SAMPLES,
    progress=None,
    urdf='',
    max_samples=MAX_SAMPLES,
):
    """
    Map ``chain`` over ``box`` (m, base frame) on voxels of ``step`` m: a :class:`ReachMap`.

    ``orientations`` as :func:`rotations_of` takes it (pose-target arms only).
    ``client``: a ``distributed.Client`` whose workers run the chunks, or None to run them
    in this process.  ``fixed_joints`` ({name: rad}) is held for every sample; a 7-joint
    arm without it holds :func:`default_hold`'s joint.  ``progress(done, total)`` is called
    as chunks finish.  ``max_voxels`` caps the grid, ``max_samples`` the voxels times the
    orientations (:func:`check_samples`).  ``ValueError`` for a bad box, step or orientation,
    too many voxels or samples, and
    ``UnsupportedChain`` for a chain no solver takes (both before any work starts).
    """
    from .api import solve_batch

    t0 = time.perf_counter()
    centers, shape = voxel_grid(box, step, max_voxels)
    check_samples(chain, centers.shape[0], orientations, max_samples, chunk_samples)
    rotations = rotations_of(chain, orientations)
    if fixed_joints is None:
        fixed_joints = default_hold(chain, solver)
    fixed_joints = _checked_hold(chain, fixed_joints)
    # one sample solved here first, so that a chain no solver takes, or a bad hold, is refused
    # before any task
    probe = (
        centers[:1]
        if rotations.shape[0] == 0
        else np.concatenate(
            [np.concatenate([rotations[0], centers[0][:, None]], axis=1), [[0.0, 0.0, 0.0, 1.0]]]
        )[None]
    )
    solve_batch(chain, probe, solver=solver, fixed_joints=fixed_joints or None)
    per = max(rotations.shape[0], 1)
    threads = 1 if client is None else max(1, sum(client.nthreads().values()))
    chunks = [
        centers[a:b] for a, b in chunk_bounds(centers.shape[0], per, chunk_samples, threads)
    ]
    if client is None:
        parts = []
        for k, chunk in enumerate(chunks):
            parts.append(map_chunk(chain, chunk, rotations, fixed_joints, solver))
            if progress:
                progress(k + 1, len(chunks))
    else:
        parts = _run_on_cluster(client, chain, chunks, rotations, fixed_joints, solver, progress)
    reachable, branches, sigma = (np.concatenate([p[j] for p in parts]) for j in range(3))
    method = (
        'points'
        if rotations.shape[0] == 0
        else 'home'
        if orientations is None
        else 'super-fibonacci'
        if isinstance(orientations, (int, np.integer))
        else 'given'
    )
    return ReachMap(
        centers,
        reachable,
        branches,
        sigma,
        shape,
        np.asarray(box, dtype=float),
        float(step),
        rotations,
        method,
        chain.name or '',
        chain.base_link or '',
        chain.tip_link or '',
        list(chain.joint_names),
        fixed_joints,
        solver,
        str(urdf),
        time.perf_counter() - t0,
    )


def _checked_hold(chain, fixed_joints):
    """
    Return ``fixed_joints`` as ``{name: rad}``.

    ``ValueError`` for a bad joint or a value outside its limits.
    """
    from .model.chain import LIMIT_TOLERANCE
    from .model.held import held_indices

    if not fixed_joints:
        return {}
    held = held_indices(chain, fixed_joints)
    for i, v in held.items():
        lo, hi = chain.limits[i].tolist()
        if not lo - LIMIT_TOLERANCE <= v <= hi + LIMIT_TOLERANCE:
            raise ValueError(
                f'held joint {chain.joint_names[i]!r} = {v!r} rad is outside its '
                f'limits [{lo:g}, {hi:g}] rad'
            )
    return {chain.joint_names[i]: float(v) for i, v in held.items()}


def _run_on_cluster(client, chain, chunks, rotations, fixed_joints, solver, progress):
    """Every chunk as one task on ``client``'s workers; the results in chunk order."""
    from distributed import as_completed

    # hash=False: a second map of the same chain must not reuse keys the first one releases
    chain_f, rot_f = client.scatter([chain, rotations], broadcast=True, hash=False)
    futures = [
        client.submit(map_chunk, chain_f, chunk, rot_f, fixed_joints, solver, 1, pure=False)
        for chunk in chunks
    ]
    for done, fut in enumerate(as_completed(futures), 1):
        if fut.status == 'error':
            fut.result()  # raises the task's exception here
        if progress:
            progress(done, len(futures))
    return client.gather(futures)


def connect(scheduler=None, workers=None, timeout=10.0):
    """
    Connect a ``distributed.Client`` to ``scheduler``, or to a new ``LocalCluster``.

    ``scheduler``: ``tcp://HOST:PORT`` of an existing cluster; None: a ``LocalCluster`` of
    ``workers`` processes (default: this machine's cores), one thread each.
    Raises ``ValueError`` with the reason when dask is missing or the scheduler cannot be
    reached within ``timeout`` seconds.  Close the client (and its cluster) when done.
    """
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise ValueError(
            "maps on Dask need dask.distributed: pip install 'dask[distributed]' "
            '(make installs it)'
        ) from None
    if scheduler is not None:
        try:
            return Client(scheduler, timeout=f'{timeout}s')
        except (
            OSError,
            TimeoutError,
        ) as e:  # TimeoutError is an OSError; a refused connection too
            raise ValueError(
                f'cannot reach the Dask scheduler at {scheduler} within {timeout:g} s: {e}'
            ) from None
        except (ValueError, TypeError) as e:  # a malformed address
            raise ValueError(f'bad Dask scheduler address {scheduler!r}: {e}') from None
    import os

    workers = _positive_int(workers, 'workers') if workers is not None else (os.cpu_count() or 1)
    cluster = LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=':0'
    )  # any free port: several maps at once
    return Client(cluster)


def text_progress(stream=sys.stderr, width=40):
    """Make a ``progress(done, total)`` that draws a bar on ``stream`` (in place on a terminal)."""
    tty = stream.isatty()
    t0 = time.perf_counter()
    last = [-1]

    def update(done, total):
        frac = done / total if total else 1.0
        if not tty and int(frac * 10) == last[0] and done != total:
            return  # a log file gets a line per 10 %
        last[0] = int(frac * 10)
        bar = '#' * int(frac * width)
        line = f'[{bar:<{width}}] {done}/{total} chunks, {time.perf_counter() - t0:.1f} s'
        stream.write(('\r' + line) if tty else line + '\n')
        if tty and done == total:
            stream.write('\n')
        stream.flush()

    return update
