"""
Targets of arms with fewer than six joints: the components they control, and the rest.

A 2R planar arm controls a point in its plane; a 3R planar arm that point and the tool angle;
a 4-joint arm with a base yaw and three pitch axes a point and the pitch; the 5-joint arm of
that kind (a wrist roll after the pitch axes) a point, the pitch and the roll (families in
:mod:`ik_core.model.families`, kernels in :mod:`ik_core.solvers.planar` and
:mod:`ik_core.solvers.yaw_pitch`).  A target may be

* an :class:`ArmTarget` naming those components (nothing else is asked);
* a pose (4, 4) — the node's PoseStamped — of which the controlled components are used;
* a point (3,) for the 2R arm (the other arms need their angles: a pose or an ArmTarget).

Conventions (base frame, radians).  ``n`` is the direction of the parallel axes (joint 1's
for the planar arms, joint 2's for the yaw-pitch arms), ``R0`` the home tool orientation,
``R(k, θ)`` a right-handed rotation about k.

* ``tool_angle`` (3R): the tool's rotation about n from home, ``R = R(n, tool_angle) R0``.
* ``pitch`` (4 and 5 joints): the tool's rotation about the pitch axes from home, the sum of
  the pitch joints' angles (axes oriented as joint 2's), ``R = R(k1, yaw) R(n, pitch) R0``.
* ``roll`` (5 joints): the rotation about joint 5's axis (at home) after the pitch,
  ``R = R(k1, yaw) R(n, pitch) R(k5, roll) R0``.

The yaw is what the point leaves: the arm controls the tool's *attitude* (the base axis seen
from the tool, ``Rᵀ k1``, as an aircraft's pitch and roll are the gravity direction in its
body frame), so a branch that reaches back over the base with the same attitude is a branch
too.  Of a pose, the planar arms take the point projected onto their plane and (3R) the
rotation about n closest to the pose's; the 4-joint arm the pitch of the pose's attitude
projected onto the plane the arm can turn it in; the 5-joint arm the whole attitude.

**partial_pose.**  A pose's uncontrolled components (the yaw, the 4-joint arm's roll, a planar
arm's height above its plane and tilt) may not be ones the arm can take.  Each branch's
``offset`` (position error in m, rotation angle in rad, of its FK against the given pose; the
rotation 0 for a point) says how far.  ``'closest'`` (the default) answers every branch that
reaches the controlled components, with those offsets: the pose comes most often from tools
made for six joints (a planner, a teleoperation device, the node's PoseStamped with a fixed
orientation), and the closest pose the arm can take, with the distance reported, is what such
a user needs; ``'reject'`` keeps only the branches that reproduce the whole given pose within
the FK tolerance, and answers a pose the arm cannot take with zero branches and that distance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import UnsupportedChain
from .geometry import homogeneous, rodrigues
from .model.families import (
    classify_chain,
    PLANAR_2R,
    PLANAR_3R,
    SHORT_ARMS,
    YAW_PITCH_4,
    YAW_PITCH_5,
)
from .reasons import Reason, ReasonCode
from .solvers.base import validate_target_rows, validate_targets
from .solvers.short_arm_targets import (
    canonical_target_rows,
    offset_rows,
    PLANAR_2R_CODE,
    PLANAR_3R_CODE,
    YAW_PITCH_4_CODE,
    YAW_PITCH_5_CODE,
)

PARTIAL_POSE_MODES = ('closest', 'reject')
DEFAULT_PARTIAL_POSE = 'closest'

CONTROLLED = {
    PLANAR_2R: 'the point in its plane',
    PLANAR_3R: 'the point in its plane and the tool angle',
    YAW_PITCH_4: 'the point and the pitch',
    YAW_PITCH_5: 'the point, the pitch and the roll',
}
FAMILY_CODES = {
    PLANAR_2R: PLANAR_2R_CODE,
    PLANAR_3R: PLANAR_3R_CODE,
    YAW_PITCH_4: YAW_PITCH_4_CODE,
    YAW_PITCH_5: YAW_PITCH_5_CODE,
}
_ANGLES = {
    PLANAR_2R: (),
    PLANAR_3R: ('tool_angle',),
    YAW_PITCH_4: ('pitch',),
    YAW_PITCH_5: ('pitch', 'roll'),
}


@dataclass(frozen=True)
class ArmTarget:
    """
    The components an arm with fewer than six joints controls (module doc, conventions).

    Parameters
    ----------
    position : tuple of float, shape (3,)
        The tool point in the base frame, m.
    pitch : float, optional
        The tool's pitch (rad): the 4- and 5-joint arms.
    roll : float, optional
        The tool's roll about its own axis (rad): the 5-joint arm.
    tool_angle : float, optional
        The tool's angle in the arm's plane (rad): the 3R planar arm.

    The components the arm does not control stay None.

    """

    position: tuple
    pitch: float | None = None
    roll: float | None = None
    tool_angle: float | None = None


def check_partial_pose(mode):
    """Raise ``ValueError`` unless ``mode`` is one of :data:`PARTIAL_POSE_MODES`."""
    if mode not in PARTIAL_POSE_MODES:
        raise ValueError(f'partial_pose must be one of {list(PARTIAL_POSE_MODES)}, got {mode!r}')


def short_arm_family(chain):
    """Return the chain's family name if it is an arm with fewer than six joints, else None."""

    def family():
        name = classify_chain(chain).name
        return name if name in SHORT_ARMS else None

    return chain.cache.once('short_arm_family', family)


def _pitch_axis(chain, family):
    return chain.axes[0] if family in (PLANAR_2R, PLANAR_3R) else chain.axes[1]


def canonical_targets(chain, family, kind, arr):
    """
    Return the targets the family's kernel and FK check take, from validated ``arr`` of ``kind``.

    ``arr`` (N, 3) points or (N, 4, 4) poses.  Returns (N, 3) points (2R) or (N, 4, 4) poses
    whose controlled components are the given ones and whose others the arm can take (module
    doc).  A row whose pitch is undefined (4 joints: the pose's base axis along the tool's pitch
    axis) is NaN.  A point for an arm that needs angles is ``UnsupportedChain`` (as a point for a
    6-joint arm is).
    """
    if kind == 'point' and family != PLANAR_2R:
        raise UnsupportedChain(
            'paden_kahan',
            f'a {chain.n}-joint {family} arm takes pose targets '
            f'(it controls {CONTROLLED[family]}): give a pose (4, 4) or an '
            f'ArmTarget with {" and ".join(_ANGLES[family])}, not a point',
        )
    arr = np.asarray(arr, dtype=np.float64)
    N = arr.shape[0]
    if kind == 'point':
        positions, rotations = np.ascontiguousarray(arr), np.zeros((N, 3, 3))
    else:
        positions = np.ascontiguousarray(arr[:, :3, 3])
        rotations = np.ascontiguousarray(arr[:, :3, :3])
    out = np.empty((N, 4, 4))
    ok = np.empty(N, dtype=np.bool_)
    home = chain.home
    canonical_target_rows(
        N,
        FAMILY_CODES[family],
        np.ascontiguousarray(_pitch_axis(chain, family)),
        np.ascontiguousarray(home[:3, :3]),
        np.ascontiguousarray(home[:3, 3]),
        np.ascontiguousarray(chain.axes[0]),
        positions,
        rotations,
        out,
        ok,
    )
    return out[:, :3, 3].copy() if family == PLANAR_2R else out


def from_arm_target(chain, family, target: ArmTarget):
    """
    Return the kernel's target, (3,) or (4, 4), of an :class:`ArmTarget`.

    A misfit: ``ValueError``.
    """
    p = np.asarray(target.position, dtype=float)
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ValueError(
            f'ArmTarget.position must be three finite numbers, got {target.position!r}'
        )
    wanted = _ANGLES[family]
    given = {a: getattr(target, a) for a in ('pitch', 'roll', 'tool_angle')}
    for name, value in given.items():
        if (value is None) == (name in wanted):
            need = ' and '.join(wanted) if wanted else 'no angle'
            raise ValueError(
                f'a {chain.n}-joint {family} arm controls {CONTROLLED[family]}: its '
                f'ArmTarget takes {need}, got {name}={value!r}'
            )
        if value is not None and not np.isfinite(float(value)):
            raise ValueError(f'ArmTarget.{name} must be finite, got {value!r}')
    n, R0 = _pitch_axis(chain, family), chain.home[:3, :3]
    if family == PLANAR_2R:
        return canonical_targets(chain, family, 'point', p[None])[0]
    if family == PLANAR_3R:
        R = rodrigues(n, float(target.tool_angle)) @ R0
        return canonical_targets(chain, family, 'pose', homogeneous(R, p)[None])[0]
    R = rodrigues(n, float(target.pitch))
    if family == YAW_PITCH_5:
        R = R @ rodrigues(chain.axes[4], float(target.roll))
    return homogeneous(R @ R0, p)


def convert(chain, family, target, batch):
    """
    ``(canonical, given)``: the kernel's targets, the validated given ones (an ArmTarget: None).

    ``canonical`` keeps the given shape (one target or a batch); a single target whose pitch is
    undefined is a ``ValueError``.
    """
    if isinstance(target, ArmTarget):
        if batch:
            raise ValueError(
                'solve_batch takes (N, 3) points or (N, 4, 4) poses; ArmTarget is for solve'
            )
        return from_arm_target(chain, family, target), None
    if batch:
        kind, arr, bad = validate_target_rows(target)
        if kind == 'point' and family != PLANAR_2R:
            canonical_targets(chain, family, kind, arr[:0])  # raises: this arm needs angles
        rows = sorted(bad)
        good = np.array(arr, dtype=float)
        if kind == 'pose':
            good[rows] = np.eye(4)  # solved below as any pose, then given back for their reasons
        out = canonical_targets(chain, family, kind, good)
        if rows:
            out[rows] = arr[rows] if out.shape[1:] == arr.shape[1:] else np.nan
        return out, (kind, arr)
    kind, arr = validate_targets(target, batch=False)
    out = canonical_targets(chain, family, kind, arr)
    if not np.all(np.isfinite(out)):
        raise ValueError(
            f"the pose's attitude has no pitch for this arm: its base axis is along "
            f"the tool's pitch axis (target {np.asarray(target).tolist()})"
        )
    return out[0], (kind, arr)


def offsets(chain, kind, given, q):
    """
    (M, 2): each branch's FK against its given target, position error (m) and rotation (rad).

    ``q`` (M, n) branches, ``given`` (M, 3) points or (M, 4, 4) poses (the target of each row);
    the rotation is 0 for a point.
    """
    M = q.shape[0]
    out = np.zeros((M, 2))
    if M == 0:
        return out
    targets = np.zeros((M, 4, 4))
    if kind == 'point':
        targets[:, :3, 3] = given
    else:
        targets[:] = given
    a = chain.arrays
    offset_rows(
        M,
        a.axes,
        a.points,
        a.home,
        np.ascontiguousarray(q, dtype=np.float64),
        targets,
        kind == 'pose',
        out,
    )
    return out


def _refusal(family, count, off):
    best = int(np.argmin(np.max(off, axis=1)))
    return Reason(
        ReasonCode.POSE_NOT_TAKEN,
        f"partial_pose is 'reject' and the arm cannot take the given pose: it controls "
        f'{CONTROLLED[family]}; the closest of its {count} branches is {off[best, 0]:.4g} m '
        f'and {off[best, 1]:.4g} rad from it',
    )


def apply_partial_pose(chain, family, sol, kind, given, mode, tolerance):
    """
    Attach each branch's ``offset`` to ``sol``; ``'reject'`` keeps those within ``tolerance``.

    ``given`` the validated target with its batch axis, (1, 3) or (1, 4, 4).
    """
    off = offsets(chain, kind, np.repeat(given, sol.count, axis=0), sol.q)
    sol.offset = off
    if mode != 'reject' or sol.count == 0:
        return sol
    keep = np.max(off, axis=1) <= tolerance
    if not np.any(keep):
        sol.reason = _refusal(family, sol.count, off)
    sol.keep(keep)
    return sol


def apply_partial_pose_batch(chain, family, bat, kind, given, mode, tolerance):
    """:func:`apply_partial_pose` for a batch: ``bat.offset`` (N, K, 2), NaN-padded."""
    N, K, n = bat.q.shape
    off = np.full((N, K, 2), np.nan)
    rows, cols = np.nonzero(np.arange(K)[None, :] < bat.count[:, None])
    off[rows, cols] = offsets(chain, kind, given[rows], bat.q[rows, cols])
    bat.offset = off
    if mode != 'reject' or K == 0:
        return bat
    keep = np.max(np.nan_to_num(off, nan=np.inf), axis=2) <= tolerance
    order = np.argsort(~keep, axis=1, kind='stable')  # kept branches first, in their order
    take = np.take_along_axis
    count = keep.sum(axis=1)
    for i in np.flatnonzero((count == 0) & (bat.count > 0)).tolist():
        bat.reasons[i] = _refusal(family, int(bat.count[i]), off[i, : bat.count[i]])
    pad = np.arange(K)[None, :] >= count[:, None]
    bat.q = np.where(pad[..., None], np.nan, take(bat.q, order[..., None], axis=1))
    bat.residual = np.where(pad, np.nan, take(bat.residual, order, axis=1))
    bat.flag_bits = np.where(pad, 0, take(bat.flag_bits, order, axis=1))
    bat.offset = np.where(pad[..., None], np.nan, take(off, order[..., None], axis=1))
    bat.count = count
    return bat
