"""
What a long-running IK server does per target, without ROS (the node adapts this class).

:class:`IkSession` holds one chain and the server's settings (solver,
limits, tolerances, the orientation for point targets on 6-DOF arms) and
turns one target — a point or a pose in some frame — into a
:class:`TargetResult`: every branch, the chosen one, the time it took, or
the error.  Rules:

* **Frames**: an empty ``frame_id`` or the chain's base link is the base
  frame; a link rigidly attached to the base by fixed URDF joints is moved
  into it; any other frame is an error (there is no tf2 here).
* **Points on 6-DOF arms** become poses with ``tool_rpy`` (URDF rpy, X-Y-Z
  fixed angles) or, when it is unset, the home orientation.
* **Choice**: the branch closest (:func:`ik_core.branches.joint_distance`)
  to the reference: the newer of the latest external joint state and the last
  chosen branch (so a stream of targets without robot feedback follows its own
  answers, and a robot's fresh state takes over when it arrives), else the
  zero configuration.
* **Errors** (no branch is published): NaN/inf or malformed targets, an
  unknown frame, an unreachable target, and — with ``singular_policy =
  "reject"`` (the default) — a singular target, one where some branch has a
  free joint (infinitely many solutions; ``"representative"`` publishes the
  documented representatives instead, with a warning).
* **Joint states** (:meth:`IkSession.take_reference`): names and positions
  of the same length, no name twice, every chain joint named, its position
  finite and within ±``MAX_JOINT_POSITION`` rad; anything else is refused
  with a reason and counted (``joint_states rejected: <reason>``, or
  ``joint_states ignored: <reason>`` for legal messages that carry nothing
  for this chain).
* **Threads**: a path may be solved on one thread while targets are solved
  on another.  The session's state (reference, last answer, counters,
  settings) changes under one lock; a path's arithmetic runs outside it, in
  chunks of ``PATH_CHUNK`` targets, so that a long path never holds the
  interpreter for long (a target waits at most one chunk).
* **Outside text** (frame ids) is shortened where it is repeated
  (:func:`ik_core.text.shorten`).
* **Redundant arms** (7 joints): one joint is held (:meth:`IkSession.set_redundancy`), at a
  value in radians or ``"current"``: the held joint's position in the latest external joint
  state, before any the last answer's, else 0 clipped into its limits.  Every target and path
  is solved with that joint at that value (``fixed_joints`` of :func:`ik_core.solve`) and the
  branches are full vectors.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
import math
import threading
import time

import numpy as np

from .api import DEFAULT_POSITION_TOLERANCE, solve, solve_batch
from .branches import BatchSolution, closest_branch, continuous_joints
from .errors import UnsupportedChain
from .flags import singular_branches
from .geometry import homogeneous, xyz_fixed_to_matrix
from .look_at import check_look_axis, DEFAULT_LOOK_AXIS
from .look_at import look_at as look_at_point
from .model.held import held_chain
from .model.mimic import coupled
from .numerics.jit import PARALLEL_MIN_ROWS
from .options import solve_options
from .paths import (
    continuous_trajectory,
    finite_difference_velocities,
    follow_branches,
    index_ranges,
    PathReport,
    timestamps,
)
from .short_arms import check_partial_pose, DEFAULT_PARTIAL_POSE, short_arm_family
from .solvers import choose_solver, DEFAULT_STRUCTURE_TOLERANCE, SOLVERS, unknown_solver_words
from .solvers.base import validate_tolerances
from .solvers.redundancy import hold_refusal, holdable_words, PROBE_VALUES
from .text import REASON_LIMIT, shorten, shorten_all
from .turn_copies import copies_left_out_words, MAX_BRANCHES

_TWO_PI = 2.0 * math.pi

SINGULAR_POLICIES = ('reject', 'representative')
# rad: a joint state beyond this is refused (a double keeps 1e-10 rad below it; 1e300 would
# choose a branch at random)
MAX_JOINT_POSITION = 1e6
# path targets per solve_batch call: the interpreter is free between calls, and a chunk below
# PARALLEL_MIN_ROWS runs on the calling thread, so a long path (on its own thread in a server)
# leaves numba's pool and the other cores to the point targets
PATH_CHUNK = PARALLEL_MIN_ROWS - 1
# why a joint state is not taken: refused (malformed) or ignored (legal, nothing for this chain)
REFERENCE_REFUSED = ('length mismatch', 'duplicate names', 'not finite', 'out of range')
REFERENCE_IGNORED = ('no positions', 'other joints', 'own output')
# joint vectors a server published that are still known as its own when they come back: at 1 kHz,
# the joint_states queue's default depth (1000) and a path's stream behind it
OWN_OUTPUTS = 4096


class OwnOutputs:
    """
    The last ``size`` joint vectors a server published, to know them when they come back.

    A server whose output topic is also its input (``~/joint_states`` remapped to
    ``/joint_states``) receives its own answers, late by up to a queue's depth.  A joint state
    whose positions (in chain order) are bit for bit one of these is its own output: doubles
    cross the middleware unchanged, and a robot's measured state does not repeat an answer to
    the last bit (a simulator that copies the answers back is its own output too).
    """

    def __init__(self, size=OWN_OUTPUTS):
        self._order = deque()
        self._count = {}  # positions tuple -> how many of the kept ones are it
        self._size = size

    def add(self, q):
        """Remember ``q`` (a list of floats) as published."""
        key = tuple(q)
        self._order.append(key)
        self._count[key] = self._count.get(key, 0) + 1
        if len(self._order) > self._size:
            old = self._order.popleft()
            left = self._count[old] - 1
            if left:
                self._count[old] = left
            else:
                del self._count[old]

    def __contains__(self, q):
        return tuple(q) in self._count

    def __len__(self):
        return len(self._order)

    def clear(self):
        self._order.clear()
        self._count.clear()


@dataclass
class TargetResult:
    """One target's outcome.  ``ok`` False means: publish nothing, report ``error``."""

    ok: bool
    q: np.ndarray  # (k, n) every branch
    chosen: int | None
    flags: list
    error: str = ''
    warning: str = ''
    solve_us: float = 0.0
    target: np.ndarray | None = None  # in the base frame
    residual: np.ndarray = field(default_factory=lambda: np.empty(0))  # (k,) FK error per branch

    @property
    def chosen_q(self):
        return None if self.chosen is None else self.q[self.chosen]


@dataclass
class PathResult:
    """
    A solved path: ``ok`` only when every step has a branch.

    A trajectory with holes is not executable.
    """

    ok: bool
    report: PathReport | None
    q: np.ndarray  # (M, n) the followed branches, NaN rows where unreachable
    times: np.ndarray  # (M,) s from the start
    velocities: np.ndarray  # (M, n) rad/s by finite differences
    error: str = ''
    warning: str = ''  # published, with this to know (singular representatives)
    residual: np.ndarray = field(default_factory=lambda: np.empty(0))  # (M,) of the followed


@dataclass
class SessionStats:
    received: int = 0
    answered: int = 0
    errors: int = 0
    last_error: str = ''
    last_target: str = ''
    last_count: int = 0
    last_solve_us: float = 0.0
    last_ok: bool = True
    last_warning: str = ''
    extra: dict = field(default_factory=dict)


def value_reason(value):
    """None if ``value`` is ``"current"`` or a finite number of radians (or its text), else why."""
    if isinstance(value, str) and value.strip() == 'current':
        return None
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = math.nan
    if isinstance(value, bool) or not math.isfinite(v):
        return (
            'redundancy.value must be "current" or a finite number of radians, got '
            f'{shorten(repr(value))}'
        )
    return None


def _held_value(value):
    """Return ``"current"`` or the value in radians (validated by :func:`value_reason`)."""
    return 'current' if isinstance(value, str) and value.strip() == 'current' else float(value)


def _singular_steps(batch):
    """Return the steps of a solved path where some branch is singular (a free joint, a wrist)."""
    K = batch.q.shape[1]
    real = np.arange(K)[None, :] < batch.count[:, None]
    return np.flatnonzero(np.any(singular_branches(batch.flag_bits) & real, axis=1)).tolist()


def _solve_in_chunks(chain, targets, settings):
    """:func:`~ik_core.api.solve_batch` of ``targets``, ``PATH_CHUNK`` at a time, as one batch."""
    parts = [
        solve_batch(chain, targets[i:i + PATH_CHUNK], **settings)
        for i in range(0, targets.shape[0], PATH_CHUNK)
    ]
    if len(parts) == 1:
        return parts[0]
    K = max(p.q.shape[1] for p in parts)
    M, n = targets.shape[0], chain.n
    q, residual = np.full((M, K, n), np.nan), np.full((M, K), np.nan)
    bits = np.zeros((M, K), dtype=np.int64)
    i = 0
    for p in parts:
        m, k = p.q.shape[:2]
        q[i:i + m, :k], residual[i:i + m, :k], bits[i:i + m, :k] = (
            p.q,
            p.residual,
            p.flag_bits,
        )
        i += m
    return BatchSolution(
        q,
        np.concatenate([p.count for p in parts]),
        residual,
        bits,
        [r for p in parts for r in p.reasons],
        parts[0].solver,
    )


class IkSession:
    """
    A chain, its solver choice and settings, and the state that carries from target to target.

    What the node serves, without ROS: every change of state and settings holds ``lock``.

    Parameters
    ----------
    chain : Chain
        The arm.
    solver : str
        A name in :data:`ik_core.SOLVERS`, or ``"auto"``.
    respect_limits : bool
        As in :func:`ik_core.solve`.
    position_tolerance, structure_tolerance : float
        As in :func:`ik_core.solve`.
    tool_rpy : sequence of float, shape (3,), optional
        A fixed tool orientation (roll, pitch, yaw in rad) that point targets of a 6-joint arm
        are given; empty or None for none.
    singular_policy : {'reject', 'representative'}
        Whether a branch at a singular configuration is refused or kept as the representative
        of its family.
    partial_pose : {'closest', 'reject'}
        As in :func:`ik_core.solve`.
    redundancy_joint : str
        The joint a 7-joint arm holds ("" = none).
    redundancy_value : str or float
        ``"current"`` (the latest joint state's angle) or the held angle in radians.
    max_branches : int
        As in :func:`ik_core.solve`: the most branches one target gets (2π copies included);
        the attribute of that name may be set later.

    Raises
    ------
    ValueError
        For a bad tolerance, tool orientation, policy or held value.
    UnsupportedChain
        When no solver fits the chain, or the held joint leaves no solvable chain.

    """

    def __init__(
        self,
        chain,
        solver='auto',
        respect_limits=True,
        position_tolerance=DEFAULT_POSITION_TOLERANCE,
        tool_rpy=None,
        structure_tolerance=DEFAULT_STRUCTURE_TOLERANCE,
        singular_policy='reject',
        partial_pose=DEFAULT_PARTIAL_POSE,
        redundancy_joint='',
        redundancy_value='current',
        max_branches=MAX_BRANCHES,
    ):
        self.lock = threading.RLock()  # every change of state and settings; see the module doc
        validate_tolerances(position_tolerance, structure_tolerance)
        self.max_branches = solve_options(max_branches=max_branches).max_branches
        self.chain = chain
        self.loaded_limits = chain.limits  # the robot file's: narrowed ones stay inside them
        self.structure_tolerance = structure_tolerance
        self.held_joint, self.held_value = None, 'current'  # redundancy: see the module doc
        if redundancy_joint:
            reason = self.check_redundancy(redundancy_joint, redundancy_value, solver)
            if reason is not None:
                raise UnsupportedChain(solver, reason)
            self.held_joint = chain.joint_names.index(redundancy_joint)
            self.held_value = _held_value(redundancy_value)
        # raises if nothing fits: the caller must not run
        self.choice = choose_solver(self._choice_chain(), solver, structure_tolerance)
        self.solver = solver
        self.respect_limits = bool(respect_limits)
        self.position_tolerance = float(position_tolerance)
        self.tool_R = None
        self.look_axis = DEFAULT_LOOK_AXIS  # the tool-frame axis of look-at targets
        self.set_tool_rpy(tool_rpy)
        self.set_singular_policy(singular_policy)
        self.set_partial_pose(partial_pose)
        self.reference = None  # latest external joint state (n,)
        self.last_chosen = None
        self._events = 0  # orders external states and answers: the newer one is the reference
        self._reference_event = self._chosen_event = -1
        # rad: a larger step between consecutive answers is reported
        self.jump_threshold = np.radians(10.0)
        self.stats = SessionStats()
        self._continuous = continuous_joints(chain.limits).tolist()
        self.warm_up()

    def warm_up(self):
        """
        Solve the chain's home target once, off the record.

        So that the solver's kernels are loaded now.

        Loading compiled kernels from the cache takes a few hundred ms in a fresh process; a
        server pays it here, at start-up or when its solver is switched, instead of stalling
        the first targets it is sent.
        """
        home = self.chain.home
        # a writeable copy
        target = np.array(home[:3, 3] if self.target_kind() == 'point' else home)
        settings = {
            'solver': self.solver,
            'respect_limits': self.respect_limits,
            'position_tolerance': self.position_tolerance,
            'structure_tolerance': self.structure_tolerance,
            'fixed_joints': self._held(),
            'max_branches': self.max_branches,
        }
        solve(self.chain, target, **settings)
        # and a path's chunks and the branch following along it: else the first path would load
        # their kernels (~25 MB of machine code with every family), holding the interpreter
        chunk = solve_batch(self.chain, np.repeat(target[None], PATH_CHUNK, axis=0), **settings)
        follow_branches(self.chain, chunk)

    # ------------------------------------------------------------ redundancy
    def _choice_chain(self, joint=None):
        """
        Return the chain the solver is chosen for.

        The chain, or with the held joint at a generic value.
        """
        j = self.held_joint if joint is None else joint
        return self.chain if j is None else held_chain(self.chain, {j: PROBE_VALUES[0]})

    def target_kind(self):
        """
        ``"point"`` or ``"pose"``: what the chain's solver takes.

        A 7-joint arm with a held joint: poses.
        """
        return self.choice.solver.target_kind(self._choice_chain())

    def check_redundancy(self, joint, value, solver=None, limits=None):
        """
        Return None if joint ``joint`` may be held at ``value``, else why.

        ``joint`` is a name ("" = none); ``value`` is "current" or radians, inside the joint's
        limits: ``limits`` (n, 2) when given (limits about to be set), else the chain's.
        """
        if value_reason(value):
            return value_reason(value)
        if not joint:
            if self.chain.n == 7:
                holdable = holdable_words(
                    self.chain, solver or self.solver, self.structure_tolerance
                )
                return f'a 7-joint arm needs a held joint (redundancy.joint): one of {holdable}'
            return None
        if joint not in self.chain.joint_names:
            return (
                f'redundancy.joint {shorten(joint)!r} is not a joint of the chain '
                f'{shorten_all(self.chain.joint_names)}'
            )
        j = self.chain.joint_names.index(joint)
        lo, hi = (self.chain.limits if limits is None else np.asarray(limits))[j].tolist()
        if _held_value(value) != 'current' and not lo <= float(value) <= hi:
            return (
                f'redundancy.value {float(value):.6g} rad is outside the limits of '
                f'{shorten(joint)!r}, [{lo:.6g}, {hi:.6g}] rad'
            )
        solver = solver or getattr(self, 'solver', 'auto')
        reason = hold_refusal(self.chain, j, solver, self.structure_tolerance)
        if reason is not None:
            holdable = holdable_words(self.chain, solver, self.structure_tolerance)
            return (
                f'holding {shorten(joint)!r} leaves no solvable chain ({reason}); joints that '
                f'may be held: {holdable}'
            )
        return None

    def set_redundancy(self, joint, value):
        """
        Hold joint ``joint`` (a name; "" = none) at ``value`` ("current" or radians).

        Raises ``ValueError`` when it cannot be held there.
        """
        reason = self.check_redundancy(joint, value)
        if reason is not None:
            raise ValueError(reason)
        with self.lock:
            self.held_joint = self.chain.joint_names.index(joint) if joint else None
            self.held_value = _held_value(value)
            self.choice = choose_solver(
                self._choice_chain(), self.solver, self.structure_tolerance
            )
            self.warm_up()

    def _held(self):
        """``fixed_joints`` for the next solve ({index: rad}), or None when no joint is held."""
        j = self.held_joint
        if j is None:
            return None
        if self.held_value != 'current':
            return {j: self.held_value}
        if self.reference is not None:
            return {j: float(self.reference[j])}
        if self.last_chosen is not None:
            return {j: float(self.last_chosen[j])}
        lo, hi = self.chain.limits[j].tolist()
        return {j: min(max(0.0, lo), hi)}

    def redundancy_text(self):
        """Say what is held, for the diagnostics: ``"joint3 at 0.52 rad (current)"``, or ``""``."""
        held = self._held()
        if held is None:
            return ''
        ((j, v),) = held.items()
        how = 'current' if self.held_value == 'current' else 'set'
        return f'{shorten(self.chain.joint_names[j])} at {v:.6g} rad ({how})'

    # ------------------------------------------------------------ joint limits
    def limits_with(self, narrowed):
        """
        Return the chain's limits (n, 2) with ``narrowed`` ({joint: (lower, upper)} rad) applied.

        Joints not named keep the robot file's limits.  ``ValueError`` names the first pair that
        is not two numbers lower <= upper inside the robot file's limits, or a joint the chain
        does not have.
        """
        limits = np.array(self.loaded_limits, dtype=float)
        for name, pair in narrowed.items():
            if name not in self.chain.joint_names:
                raise ValueError(
                    f'joint_limits.{shorten(name)}: not a joint of the chain '
                    f'{shorten_all(self.chain.joint_names)}'
                )
            j = self.chain.joint_names.index(name)
            lo0, hi0 = self.loaded_limits[j].tolist()
            try:
                lo, hi = (float(v) for v in pair)
            except (TypeError, ValueError):
                lo = hi = math.nan
            if not (lo0 <= lo <= hi <= hi0):
                raise ValueError(
                    f'joint_limits.{shorten(name)} must be [lower, upper] rad with '
                    f"{lo0:.6g} <= lower <= upper <= {hi0:.6g} (the robot file's limits), got "
                    f'{shorten(list(pair) if isinstance(pair, (list, tuple)) else pair)}'
                )
            limits[j] = lo, hi
        return limits

    def set_limits(self, limits, redundancy=None):
        """
        Solve with joint limits ``limits`` (n, 2) rad from now on (see :meth:`limits_with`).

        ``redundancy``: ``(joint, value)`` to hold from now on too (as :meth:`set_redundancy`),
        checked against the new limits; else the held value must lie inside them.  The chain
        is rebuilt with the limits, its solver chosen again and its kernels loaded, once.
        ``ValueError`` if the held value falls outside them; nothing changes then.
        """
        limits = np.asarray(limits, dtype=float)
        if redundancy is None:
            joint = '' if self.held_joint is None else self.chain.joint_names[self.held_joint]
            redundancy = (joint, self.held_value)
        reason = self.check_redundancy(*redundancy, limits=limits)
        if reason is not None:
            raise ValueError(reason)
        joint, value = redundancy
        chain = self.chain.with_limits(limits)
        with self.lock:
            old = self.chain, self.choice, self.held_joint, self.held_value
            self.chain = chain
            self.held_joint = chain.joint_names.index(joint) if joint else None
            self.held_value = _held_value(value)
            try:
                self.choice = choose_solver(
                    self._choice_chain(), self.solver, self.structure_tolerance
                )
            except UnsupportedChain:
                self.chain, self.choice, self.held_joint, self.held_value = old
                raise
            self._continuous = continuous_joints(chain.limits).tolist()
            self.warm_up()

    # ------------------------------------------------------------ settings
    def check_solver(self, name):
        """None if ``name`` can serve this chain, else the reason it cannot."""
        if name != 'auto' and name not in SOLVERS:
            return unknown_solver_words(name)
        try:
            choose_solver(self._choice_chain(), name, self.structure_tolerance)
        except UnsupportedChain as e:
            return str(e)
        return None

    def set_solver(self, name):
        reason = self.check_solver(name)
        if reason is not None:
            raise ValueError(reason)
        with self.lock:
            self.choice = choose_solver(self._choice_chain(), name, self.structure_tolerance)
            self.solver = name
            self.warm_up()

    @staticmethod
    def check_tool_rpy(rpy):
        """None if ``rpy`` is empty or three finite numbers, else the reason."""
        if rpy is None or len(rpy) == 0:
            return None
        if len(rpy) != 3 or not np.all(np.isfinite(np.asarray(rpy, dtype=float))):
            got = list(rpy) if len(rpy) == 3 else f'{len(rpy)} numbers'
            return (
                'tool_orientation_rpy must be empty or three finite numbers (roll, pitch, yaw '
                f'in rad), got {got}'
            )
        return None

    def set_look_axis(self, axis):
        """Set the tool-frame axis that look-at targets point at their point."""
        reason = check_look_axis(axis)
        if reason is not None:
            raise ValueError(reason)
        with self.lock:
            self.look_axis = tuple(float(v) for v in axis)

    def set_tool_rpy(self, rpy):
        reason = self.check_tool_rpy(rpy)
        if reason is not None:
            raise ValueError(reason)
        R = None if rpy is None or len(rpy) == 0 else xyz_fixed_to_matrix(*[float(v) for v in rpy])
        with self.lock:
            self.tool_R = R

    def set_partial_pose(self, mode):
        """``'closest'`` or ``'reject'``: poses an arm with < 6 joints cannot take (short_arms)."""
        check_partial_pose(mode)
        self.partial_pose = mode

    def set_singular_policy(self, policy):
        if policy not in SINGULAR_POLICIES:
            raise ValueError(
                f'singular_policy must be one of {list(SINGULAR_POLICIES)}, got {policy!r}'
            )
        self.singular_policy = policy

    def set_reference(self, names, positions):
        """Take an external joint state: True, or False when :meth:`take_reference` does not."""
        return not self.take_reference(names, positions)[0]

    def take_reference(self, names, positions, echo=None):
        """
        Take an external joint state as the reference: ``('', '')``, or ``(label, why)`` if not.

        ``label`` is one of :data:`REFERENCE_REFUSED` (a malformed message) or
        :data:`REFERENCE_IGNORED` (no positions, none of the chain's joints, or
        one of ``echo``'s (an :class:`OwnOutputs`: the caller's own output coming back), and is
        counted in the diagnostics; extra joints are ignored.
        """
        label, why, q = self._reference_of(list(names), list(positions), echo)
        with self.lock:
            if label:
                self.refuse_reference(label, why)
                return label, why
            self.count('joint_states_used')
            self.reference = q
            self._events += 1
            self._reference_event = self._events
            return '', ''

    def _reference_of(self, names, positions, echo):
        """``(label, why, q)``: the chain's joint positions in a joint state, or why not."""
        if not positions and names:
            why = f'{len(names)} names, no positions (velocities or efforts only)'
            return 'no positions', why, None
        if len(positions) != len(names):
            return 'length mismatch', f'{len(names)} names but {len(positions)} positions', None
        index = {}
        for i, name in enumerate(names):
            if name in index:
                why = f'joint {shorten(name)!r} is named twice (positions {index[name]} and {i})'
                return 'duplicate names', why, None
            index[name] = i
        # a mimic joint follows its master (joint_state_publisher leaves mimic joints out)
        followers = {m.joint for m in self.chain.mimic}
        chain_names = self.chain.joint_names
        missing = [n for i, n in enumerate(chain_names) if n not in index and i not in followers]
        if missing:
            why = f'no position for {shorten_all(missing)} (the names: {shorten_all(names)})'
            return 'other joints', why, None
        q = np.array(
            [positions[index[n]] if n in index else 0.0 for n in self.chain.joint_names],
            dtype=float,
        )
        if followers:
            q = coupled(self.chain.mimic, q)
        bad = np.flatnonzero(~np.isfinite(q))
        if bad.size:
            i = bad[0]
            why = f'position of {shorten(self.chain.joint_names[i])!r} is {q[i]}'
            return 'not finite', why, None
        far = np.flatnonzero(np.abs(q) > MAX_JOINT_POSITION)
        if far.size:
            i = far[0]
            why = (
                f'position of {shorten(self.chain.joint_names[i])!r} is {q[i]:.6g} rad, '
                f'beyond ±{MAX_JOINT_POSITION:g} rad'
            )
            return 'out of range', why, None
        if echo is not None and q.tolist() in echo:
            return 'own output', 'one of our own published answers', None
        return '', '', q

    def refuse_reference(self, label, why):
        """Count a joint state not taken (by :meth:`take_reference`, or by the caller's checks)."""
        with self.lock:
            extra = self.stats.extra
            kind = 'rejected' if label in REFERENCE_REFUSED else 'ignored'
            key = f'joint_states {kind}: {label}'
            extra[key] = str(int(extra.get(key, 0)) + 1)
            if kind == 'rejected':
                extra['joint_states_last_rejected'] = why

    def count(self, key):
        """Add one to the diagnostics counter ``key``."""
        with self.lock:
            self.stats.extra[key] = str(int(self.stats.extra.get(key, 0)) + 1)

    def current_reference(self):
        """
        Return ``(q, source)``: the newer of the external joint state and the last answer.

        With neither, ``q`` is zero.
        """
        if self.reference is not None and self._reference_event > self._chosen_event:
            return self.reference, 'external joint_states'
        if self.last_chosen is not None:
            return np.array(self.last_chosen), 'last answer'
        return np.zeros(self.chain.n), 'zero configuration'

    def _reference_list(self):
        """
        :meth:`current_reference`'s q as a list of floats.

        The per-target path, without array round trips.
        """
        if self.reference is not None and self._reference_event > self._chosen_event:
            return self.reference.tolist()
        if self.last_chosen is not None:
            return self.last_chosen
        return [0.0] * self.chain.n

    def _difference(self, a, b):
        """
        :func:`~ik_core.branches.joint_difference` for one pair of joint lists.

        Wrapped on continuous joints.
        """
        out = []
        for x, y, wrap in zip(a, b, self._continuous):
            d = x - y
            if wrap:
                d -= _TWO_PI * math.floor((d + math.pi) / _TWO_PI)
            out.append(d)
        return out

    def _distance(self, a, b):
        """:func:`~ik_core.branches.joint_distance` (squared: the same order) for one pair."""
        return sum(d * d for d in self._difference(a, b))

    def _chose(self, q):
        self.last_chosen = [float(v) for v in q]
        self._events += 1
        self._chosen_event = self._events

    # ------------------------------------------------------------ targets
    def _to_base(self, frame_id):
        """
        Return the transform from ``frame_id`` to the base.

        None for the base itself (nothing to do).
        """
        if frame_id in ('', self.chain.base_link):
            return None
        T = self.chain.fixed_frames.get(frame_id)
        if T is None:
            known = shorten_all(sorted(self.chain.fixed_frames))
            raise ValueError(
                f"frame_id '{shorten(frame_id)}' is not the base "
                f"'{shorten(self.chain.base_link)}' or a frame fixed to it {known} "
                '(no tf2 here)'
            )
        return T

    def reject(self, error):
        """
        Return a target refused before it reached the session (a malformed message).

        It is counted as any other refused target.
        """
        with self.lock:
            self.stats.received += 1
            return self._fail(error)

    def _fail(self, error, target=None, solve_us=0.0):
        self.stats.errors += 1
        self.stats.last_error = error
        self.stats.last_ok = False
        return TargetResult(
            False,
            np.empty((0, self.chain.n)),
            None,
            [],
            error=error,
            solve_us=solve_us,
            target=target,
        )

    def solve_point(self, point, frame_id=''):
        """Return a PointStamped's content → :class:`TargetResult`."""
        with self.lock:
            return self._solve_point(point, frame_id)

    def _base_point(self, point, frame_id, what):
        """Return ``point`` (in ``frame_id``) in the base frame; ValueError naming ``what``."""
        p = np.asarray(point, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(
                f'{what} must be three finite numbers, got {shorten(np.asarray(point).tolist())}'
            )
        T_base = self._to_base(frame_id)
        return p if T_base is None else T_base[:3, :3] @ p + T_base[:3, 3]

    def _solve_point(self, point, frame_id):
        self.stats.received += 1
        try:
            p = self._base_point(point, frame_id, 'target point')
        except ValueError as e:
            return self._fail(str(e))
        self.stats.last_target = 'point [{:.6f}, {:.6f}, {:.6f}] m'.format(*p.tolist())
        if self.target_kind() == 'pose':
            R = self.tool_R if self.tool_R is not None else self.chain.home[:3, :3]
            return self._solve(homogeneous(R, p))
        return self._solve(p)

    def solve_look_at(self, point, frame_id=''):
        """
        Return the answer to a look-at target: the tool's axis pointed at ``point``.

        A pan–tilt unit's (:func:`ik_core.look_at.look_at`, the tool-frame axis
        :attr:`look_axis`) → :class:`TargetResult`.
        """
        with self.lock:
            self.stats.received += 1
            try:
                p = self._base_point(point, frame_id, 'look-at point')
            except ValueError as e:
                return self._fail(str(e))
            self.stats.last_target = 'look at [{:.6f}, {:.6f}, {:.6f}] m'.format(*p.tolist())
            return self._solve(p, look_at=True)

    def solve_pose(self, T, frame_id=''):
        """Return a PoseStamped's content (as a 4×4) → :class:`TargetResult`."""
        with self.lock:
            return self._solve_pose(T, frame_id)

    def _solve_pose(self, T, frame_id):
        self.stats.received += 1
        try:
            T = np.asarray(T, dtype=float)
            if T.shape != (4, 4) or not np.all(np.isfinite(T)):
                raise ValueError(f'target pose must be finite, got {T.tolist()}')
            T_base = self._to_base(frame_id)
            if T_base is not None:
                T = T_base @ T
            if self.target_kind() != 'pose' and short_arm_family(self.chain) is None:
                raise ValueError(
                    f'pose targets need a 6-joint arm; this chain has {self.chain.n} joints '
                    '(send a PointStamped to ~/target)'
                )
        except ValueError as e:
            return self._fail(str(e))
        self.stats.last_target = 'pose p=[{:.6f}, {:.6f}, {:.6f}] m'.format(*T[:3, 3].tolist())
        return self._solve(T)

    def _solve(self, target, look_at=False):
        t0 = time.perf_counter()
        try:
            if look_at:
                sol = look_at_point(
                    self.chain,
                    target,
                    self.look_axis,
                    respect_limits=self.respect_limits,
                    position_tolerance=self.position_tolerance,
                    max_branches=self.max_branches,
                )
            else:
                sol = solve(
                    self.chain,
                    target,
                    solver=self.solver,
                    respect_limits=self.respect_limits,
                    position_tolerance=self.position_tolerance,
                    structure_tolerance=self.structure_tolerance,
                    partial_pose=self.partial_pose,
                    fixed_joints=self._held(),
                    max_branches=self.max_branches,
                )
        except ValueError as e:  # NaN/inf, malformed pose, unsupported chain
            return self._fail(str(e), target, (time.perf_counter() - t0) * 1e6)
        us = (time.perf_counter() - t0) * 1e6
        self.stats.last_solve_us = us
        self.stats.last_count = sol.count
        if sol.count == 0:
            return self._fail(sol.reason, target, us)
        warning = ''
        free = sorted(
            {
                f
                for flags in sol.flags
                for f in flags
                if f.endswith('_free') or f == 'wrist_singular'
            }
        )
        if free:
            msg = f'singular target: {", ".join(free)} (infinitely many solutions)'
            if self.singular_policy == 'reject':
                return self._fail(msg + "; singular_policy is 'reject'", target, us)
            warning = msg + '; publishing the documented representatives'
        if sol.copies_left_out:
            note = copies_left_out_words(sol.copies_left_out, self.max_branches)
            warning = f'{warning}; {note}' if warning else note
        ref = self._reference_list()
        # many branches (joints that turn more than once): one vectorized distance
        if sol.count > 32:
            k = closest_branch(sol.q, np.asarray(ref), self.chain.limits)
            branches = {k: sol.q[k].tolist()}
        else:  # a few: plain floats beat numpy's per-call cost
            branches = sol.q.tolist()
            k = min(range(len(branches)), key=lambda i: self._distance(branches[i], ref))
        if self.last_chosen is not None:
            step = max(abs(d) for d in self._difference(branches[k], self.last_chosen))
            if step > self.jump_threshold:
                warning = (
                    warning + '; ' if warning else ''
                ) + f'joint jump of {np.degrees(step):.2f} deg from the previous answer'
        self._chose(sol.q[k])
        self.stats.answered += 1
        self.stats.last_ok = True
        self.stats.last_warning = warning
        return TargetResult(
            True,
            sol.q,
            k,
            sol.flags,
            warning=warning,
            solve_us=us,
            target=target,
            residual=sol.residual,
        )

    # ------------------------------------------------------------ paths
    def solve_path(self, targets, frames=None, times=None, rate_hz=50.0):
        """
        Solve a whole path and follow one continuous branch through it.

        ``targets``: (M, 3) points or (M, 4, 4) poses (for a 6-DOF arm, points
        take the tool orientation as :meth:`solve_point` does); ``frames``: one
        ``frame_id`` per target (default the base); ``times`` (M,) s, else
        ``i / rate_hz``.  The first step follows the reference (external joint
        state, else the last answer, else zero).  The report goes to the
        diagnostics; the path is ``ok`` only if every step is solved.  The
        solving runs outside the session's lock (see the module doc).
        """
        targets = np.asarray(targets, dtype=float)
        M = targets.shape[0]
        n = self.chain.n
        empty = PathResult(False, None, np.full((M, n), np.nan), np.zeros(M), np.zeros((M, n)))
        with self.lock:
            chain = self.chain  # one chain for the whole path: limits may be narrowed meanwhile
            self.stats.received += 1
            ref, _ = self.current_reference()
            settings = {
                'solver': self.solver,
                'respect_limits': self.respect_limits,
                'position_tolerance': self.position_tolerance,
                'structure_tolerance': self.structure_tolerance,
                'partial_pose': self.partial_pose,
                'fixed_joints': self._held(),
                'max_branches': self.max_branches,
            }
            pose_kind = self.target_kind() == 'pose'
            tool_R = self.tool_R if self.tool_R is not None else chain.home[:3, :3]
            jump_threshold = self.jump_threshold
            singular_policy = self.singular_policy
        try:
            if M == 0:
                raise ValueError('the path has no poses')
            tgt = self._path_targets(targets, frames, pose_kind, tool_R)
            t0 = time.perf_counter()
            batch = _solve_in_chunks(chain, tgt, settings)
            solve_us = (time.perf_counter() - t0) * 1e6
            times = timestamps(M, rate_hz) if times is None else np.asarray(times, dtype=float)
        except ValueError as e:
            empty.error = str(e)
            with self.lock:
                self._fail(str(e))
            return empty
        report = follow_branches(chain, batch, start_q=ref, jump_threshold=jump_threshold)
        singular = _singular_steps(batch)
        if report.unreachable:
            first, why = report.unreachable[0]
            msg = (
                f'path not followable: {len(report.unreachable)} of {M} steps unreachable '
                f'({report.as_dict()["path_unreachable_steps"]}); step {first}: {why}'
            )
            result = PathResult(False, report, report.q, times, np.zeros((M, n)), msg)
        elif singular and singular_policy == 'reject':
            msg = (
                f'path refused: {len(singular)} of {M} steps singular (infinitely many '
                f"solutions) at steps {index_ranges(singular)}; singular_policy is 'reject'"
            )
            result = PathResult(False, report, report.q, times, np.zeros((M, n)), msg)
        else:
            q = continuous_trajectory(report.q, chain.limits)
            result = PathResult(True, report, q, times, finite_difference_velocities(q, times))
            if singular:
                result.warning = (
                    f'singular steps {index_ranges(singular)} (infinitely many solutions): the '
                    'documented representatives'
                )
            rows = np.arange(M)
            result.residual = batch.residual[rows, np.maximum(report.chosen, 0)]
        with self.lock:
            self.stats.last_solve_us = solve_us
            self.stats.extra.update(report.as_dict())
            self.stats.last_target = f'path of {M} steps'
            self.stats.last_count = int(np.min(batch.count))
            if not result.ok:
                self._fail(result.error)
                return result
            self._chose(report.q[-1])
            self.stats.answered += 1
            self.stats.last_ok = True
            jumps = report.as_dict()['path_jumps']
            warnings = [result.warning] if result.warning else []
            if report.jumps:
                warnings.append(f'path joint jumps at steps {jumps}')
            self.stats.last_warning = '; '.join(warnings)
        return result

    def _path_targets(self, targets, frames, pose_kind, tool_R):
        """
        Return the path's targets in the base frame.

        As the solver takes them (points or poses).
        """
        M = targets.shape[0]
        frames = [''] * M if frames is None else list(frames)
        if len(frames) != M:
            raise ValueError(f'{len(frames)} frame ids for {M} path targets')
        base = None
        known = {}
        for i, f in enumerate(frames):  # a path in the base frame (usual) makes no transforms
            if f not in known:
                try:
                    known[f] = self._to_base(f)
                except ValueError as e:
                    raise ValueError(f'pose {i} of {M}: {e}') from None
            T = known[f]
            if T is not None:
                if base is None:
                    base = np.tile(np.eye(4), (M, 1, 1))
                base[i] = T
        if targets.ndim == 2:
            pts = targets
            if base is not None:
                pts = np.einsum('mij,mj->mi', base[:, :3, :3], targets) + base[:, :3, 3]
            if not pose_kind:
                return pts
            tgt = np.tile(np.eye(4), (M, 1, 1))
            tgt[:, :3, :3], tgt[:, :3, 3] = tool_R, pts
            return tgt
        tgt = targets if base is None else base @ targets
        return tgt if pose_kind else tgt[:, :3, 3]  # a 3R arm follows the positions of the poses

    # ------------------------------------------------------------ report
    def diagnostics(self):
        """``(level, message, {key: value})`` for /diagnostics; level 0 OK, 1 WARN, 2 ERROR."""
        with self.lock:
            return self._diagnostics()

    def _diagnostics(self):
        s = self.stats
        if not s.last_ok:
            level, message = 2, f'error: {shorten(s.last_error, REASON_LIMIT)}'
        elif s.last_warning:
            level, message = 1, shorten(s.last_warning, REASON_LIMIT)
        else:
            level, message = 0, 'ok' if s.received else 'waiting for targets'
        values = {
            'robot': shorten(self.chain.name),
            'joints': ', '.join(shorten(n) for n in self.chain.joint_names),
            'solver': self.choice.name,
            'solver_requested': self.solver,
            'solver_reason': self.choice.why,
            'last_target': s.last_target,
            'branches': str(s.last_count),
            'solve_time_us': f'{s.last_solve_us:.1f}',
            'last_error': shorten(s.last_error, REASON_LIMIT),
            'targets_received': str(s.received),
            'targets_answered': str(s.answered),
            'errors': str(s.errors),
            'reference': self.current_reference()[1],
            'redundancy': self.redundancy_text(),
        }
        values.update(s.extra)
        return level, message, values
