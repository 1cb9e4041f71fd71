"""
The registry of compiled families: one code per family kernel, one switch that runs it.

A solver that has a compiled kernel for a chain gives a :class:`KernelPlan` for it
(:meth:`kernel_plan`): the family's code, the chain's constants packed for the kernel,
how many candidate rows the kernel writes and how its reason codes read.
:func:`family_candidates` is the single place where a code selects its kernel (EAIK's
``KinematicClass`` switch, one short line per family); :mod:`ik_core.pipeline` runs it
and the compiled finalize for one target or a batch.

Every family kernel has the signature ``(consts, target (4, 4), out_q (rows, n),
out_flags (rows,)) -> (reason, detail0, detail1)``: a point target is the translation
column of ``target``; rows without a candidate are NaN; ``reason`` is 0 when there are
candidates, else a code the plan's ``reason_text`` words with the two details.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .base import Candidates
from .cga import cga_candidates, cga_spherical_wrist
from .dual_quaternion import dq_3r_candidates, dq_spherical_wrist_candidates
from .general import CANDIDATE_ROWS as GENERAL_ROWS
from .general import general_candidates
from .paden_kahan import (
    pk_3r_intersecting_12,
    pk_3r_intersecting_23,
    pk_3r_parallel_23,
    pk_wrist_intersecting_12,
    pk_wrist_intersecting_23,
    pk_wrist_parallel_23,
)
from .pieper import pieper_candidates
from .planar import planar_2r, planar_3r
from .spherical_wrist import wrist_center_one, WRIST_CONSTS, wrist_rows
from .three_parallel import tp_56_intersecting, tp_56_skew
from .yaw_pitch import yaw_pitch_4, yaw_pitch_5
from ..numerics.jit import batch_kernel, kernel, prange

PIEPER_3R = 1
PIEPER_SPHERICAL_WRIST = 2
FAMILY_NAMES = {
    PIEPER_3R: 'pieper: 3R position',
    PIEPER_SPHERICAL_WRIST: 'pieper: 6R, spherical wrist',
}
JOINTS = {PIEPER_3R: 3, PIEPER_SPHERICAL_WRIST: 6}
# paden_kahan: the 3R decompositions, each also before a spherical wrist (its generic first three
# are PIEPER_SPHERICAL_WRIST), and the two three-parallel variants
PK_3R_INTERSECTING_12, PK_3R_INTERSECTING_23, PK_3R_PARALLEL_23 = 3, 4, 5
PK_WRIST_INTERSECTING_12, PK_WRIST_INTERSECTING_23, PK_WRIST_PARALLEL_23 = 6, 7, 8
PK_THREE_PARALLEL_56_INTERSECTING, PK_THREE_PARALLEL_56_SKEW = 9, 10
FAMILY_NAMES.update(
    {
        PK_3R_INTERSECTING_12: 'paden_kahan: 3R, axes 1 and 2 intersecting',
        PK_3R_INTERSECTING_23: 'paden_kahan: 3R, axes 2 and 3 intersecting',
        PK_3R_PARALLEL_23: 'paden_kahan: 3R, axes 2 and 3 parallel',
        PK_WRIST_INTERSECTING_12: 'paden_kahan: 6R, spherical wrist, axes 1 and 2 intersecting',
        PK_WRIST_INTERSECTING_23: 'paden_kahan: 6R, spherical wrist, axes 2 and 3 intersecting',
        PK_WRIST_PARALLEL_23: 'paden_kahan: 6R, spherical wrist, axes 2 and 3 parallel',
        PK_THREE_PARALLEL_56_INTERSECTING: 'paden_kahan: 6R, axes 2, 3, 4 parallel, axes 5 and 6 '
        'intersecting',
        PK_THREE_PARALLEL_56_SKEW: 'paden_kahan: 6R, axes 2, 3, 4 parallel, axes 5 and 6 skew',
    }
)
JOINTS.update(
    {
        PK_3R_INTERSECTING_12: 3,
        PK_3R_INTERSECTING_23: 3,
        PK_3R_PARALLEL_23: 3,
        PK_WRIST_INTERSECTING_12: 6,
        PK_WRIST_INTERSECTING_23: 6,
        PK_WRIST_PARALLEL_23: 6,
        PK_THREE_PARALLEL_56_INTERSECTING: 6,
        PK_THREE_PARALLEL_56_SKEW: 6,
    }
)
# dual_quaternion: the paper's new 3R sub-problem, alone and before its spherical wrist
DQ_3R, DQ_SPHERICAL_WRIST = 11, 12
FAMILY_NAMES.update(
    {
        DQ_3R: 'dual_quaternion: 3R, axes 2 and 3 intersecting',
        DQ_SPHERICAL_WRIST: 'dual_quaternion: 6R, spherical wrist, axes 2 and 3 intersecting',
    }
)
JOINTS.update({DQ_3R: 3, DQ_SPHERICAL_WRIST: 6})
# paden_kahan: arms with fewer than six joints (flag codes 30-39)
PLANAR_2R, PLANAR_3R, YAW_PITCH_4, YAW_PITCH_5 = 30, 31, 32, 33
FAMILY_NAMES.update(
    {
        PLANAR_2R: 'paden_kahan: 2R planar, a point in the plane',
        PLANAR_3R: 'paden_kahan: 3R planar, a point and the tool angle',
        YAW_PITCH_4: 'paden_kahan: 4 joints, base yaw and three pitch axes: a point and the pitch',
        YAW_PITCH_5: 'paden_kahan: 5 joints, base yaw, three pitch axes, wrist roll: a point, '
        'pitch '
        'and roll',
    }
)
JOINTS.update({PLANAR_2R: 2, PLANAR_3R: 3, YAW_PITCH_4: 4, YAW_PITCH_5: 5})
# cga: the circle–circle meet for 3R position, alone and before a spherical wrist
CGA_3R, CGA_SPHERICAL_WRIST = 20, 21
FAMILY_NAMES.update(
    {
        CGA_3R: 'cga: 3R position, circle–circle meet',
        CGA_SPHERICAL_WRIST: 'cga: 6R, spherical wrist, circle–circle meet for the wrist centre',
    }
)
JOINTS.update({CGA_3R: 3, CGA_SPHERICAL_WRIST: 6})
# general: the Raghavan–Roth / Manocha–Canny elimination for any 6R arm
GENERAL_6R = 50
FAMILY_NAMES[GENERAL_6R] = 'general: 6R, Raghavan–Roth elimination'
JOINTS[GENERAL_6R] = 6


@dataclass(frozen=True)
class KernelPlan:
    """What the pipeline needs to run a compiled family on one chain."""

    code: int
    consts: np.ndarray
    rows: int
    reason_text: Callable[[int, float, float], str]
    check: int = -1  # the FK check's mode (branches.CHECK_*); -1: by the target's shape


@kernel
def pieper_spherical_wrist(consts, target, out_q, out_flags):
    """
    6R with a spherical wrist.

    Pieper for the wrist centre, then the wrist for each of its branches.

    ``consts``: the wrist's constants, then pieper's for the first three joints.  Up to 8 rows
    (position branch k gives rows 2k, 2k + 1).
    """
    q3 = np.empty((4, 3))
    f3 = np.empty(4, dtype=np.int64)
    reason, d0, d1 = pieper_candidates(
        consts[WRIST_CONSTS:], wrist_center_one(consts, target), q3, f3
    )
    wrist_rows(consts, target, q3, f3, out_q, out_flags)
    return reason, d0, d1


@kernel
def family_candidates(code, consts, target, out_q, out_flags):
    """Run the family kernel of ``code``: ``(rows written, reason, detail0, detail1)``."""
    if code == PIEPER_3R:
        reason, d0, d1 = pieper_candidates(
            consts, (target[0, 3], target[1, 3], target[2, 3]), out_q, out_flags
        )
        return 4, reason, d0, d1
    if code == PIEPER_SPHERICAL_WRIST:
        reason, d0, d1 = pieper_spherical_wrist(consts, target, out_q, out_flags)
        return 8, reason, d0, d1
    if code == PK_3R_INTERSECTING_12:
        return (4,) + pk_3r_intersecting_12(consts, target, out_q, out_flags)
    if code == PK_3R_INTERSECTING_23:
        return (4,) + pk_3r_intersecting_23(consts, target, out_q, out_flags)
    if code == PK_3R_PARALLEL_23:
        return (4,) + pk_3r_parallel_23(consts, target, out_q, out_flags)
    if code == PK_WRIST_INTERSECTING_12:
        return (8,) + pk_wrist_intersecting_12(consts, target, out_q, out_flags)
    if code == PK_WRIST_INTERSECTING_23:
        return (8,) + pk_wrist_intersecting_23(consts, target, out_q, out_flags)
    if code == PK_WRIST_PARALLEL_23:
        return (8,) + pk_wrist_parallel_23(consts, target, out_q, out_flags)
    if code == PK_THREE_PARALLEL_56_INTERSECTING:
        return (16,) + tp_56_intersecting(consts, target, out_q, out_flags)
    if code == PK_THREE_PARALLEL_56_SKEW:
        return (16,) + tp_56_skew(consts, target, out_q, out_flags)
    if code == DQ_3R:
        return (4,) + dq_3r_candidates(consts, target, out_q, out_flags)
    if code == DQ_SPHERICAL_WRIST:
        return (8,) + dq_spherical_wrist_candidates(consts, target, out_q, out_flags)
    if code == PLANAR_2R:
        return (2,) + planar_2r(consts, target, out_q, out_flags)
    if code == PLANAR_3R:
        return (2,) + planar_3r(consts, target, out_q, out_flags)
    if code == YAW_PITCH_4:
        return (4,) + yaw_pitch_4(consts, target, out_q, out_flags)
    if code == YAW_PITCH_5:
        return (8,) + yaw_pitch_5(consts, target, out_q, out_flags)
    if code == CGA_3R:
        return (8,) + cga_candidates(
            consts, (target[0, 3], target[1, 3], target[2, 3]), out_q, out_flags
        )
    if code == CGA_SPHERICAL_WRIST:
        return (16,) + cga_spherical_wrist(consts, target, out_q, out_flags)
    if code == GENERAL_6R:
        return (GENERAL_ROWS,) + general_candidates(consts, target, out_q, out_flags)
    return 0, -1, 0.0, 0.0


@batch_kernel
def family_candidates_batch(code, consts, targets, out_q, out_flags, reasons, details):
    """
    :func:`family_candidates` for every target (N, 4, 4) into (N, rows, n), (N, rows), (N,).

    (N, 2).
    """
    for i in prange(targets.shape[0]):
        rows, r, d0, d1 = family_candidates(code, consts, targets[i], out_q[i], out_flags[i])
        reasons[i] = r
        details[i, 0] = d0
        details[i, 1] = d1


def run_candidates(plan: KernelPlan, targets):
    """
    Return the raw candidates of ``plan`` for validated targets (N, 3) or (N, 4, 4).

    ``(q, flags, reasons)``.

    For the paths that handle candidates in Python (refinement of near-degenerate chains,
    a solver that feeds another's position candidates to its wrist); ``q`` (N, rows, n);
    ``reasons`` a :class:`ReasonWords`.
    """
    targets = np.asarray(targets, dtype=np.float64)
    N = targets.shape[0]
    poses = as_poses(targets)
    n = JOINTS[plan.code]
    q = np.empty((N, plan.rows, n))
    flags = np.empty((N, plan.rows), dtype=np.int64)
    reasons, details = np.empty(N, dtype=np.int64), np.empty((N, 2))
    # read-only, as the single-target pipeline passes them (a slice of its frozen array): one
    # compiled copy of every family kernel, not one per writeability
    consts = np.asarray(plan.consts, dtype=np.float64).ravel().view()
    consts.setflags(write=False)
    family_candidates_batch(N, plan.code, consts, poses, q, flags, reasons, details)
    return q, flags, ReasonWords(plan.reason_text, reasons, details)


def candidates(solver, chain, targets) -> Candidates:
    """
    ``solver``'s raw :class:`~ik_core.solvers.base.Candidates` on ``chain`` for validated targets.

    Every solver is its compiled family (``solver.kernel_plan(chain)``) run by
    :func:`run_candidates`; :func:`ik_core.branches.finalize` checks them by FK.
    """
    return Candidates(*run_candidates(solver.kernel_plan(chain), targets))


class ReasonWords:
    """
    The reasons of a batch's rows as words, worded when read (most rows are never read).

    ``words[i]`` is ``reason_text(codes[i], *details[i])``: "" for a row with candidates.
    """

    __slots__ = ('reason_text', 'codes', 'details')

    def __init__(self, reason_text, codes, details):
        self.reason_text = reason_text
        self.codes = codes
        self.details = details

    def __len__(self):
        return self.codes.shape[0]

    def __getitem__(self, i):
        return self.reason_text(
            int(self.codes[i]), float(self.details[i, 0]), float(self.details[i, 1])
        )

    def __iter__(self):
        return (self[i] for i in range(len(self)))


def as_poses(targets):
    """
    Return validated targets (N, 3) or (N, 4, 4) as (N, 4, 4) float64.

    A point is a translation column.
    """
    if targets.ndim == 3:
        return np.ascontiguousarray(targets, dtype=np.float64)
    poses = np.zeros((targets.shape[0], 4, 4))
    poses[:, :3, 3] = targets
    return poses
