"""
The registry of compiled families: one code per family kernel, one switch that runs it.

A solver that has a compiled kernel for a chain gives a :class:`KernelPlan` for it
(:meth:`kernel_plan`): the family's code, the chain's constants packed for the kernel,
how many candidate rows the kernel writes and how its reason codes read.
:data:`FAMILY_KERNELS` is the single place where a code names its kernel (EAIK's
``KinematicClass``); :mod:`ik_core.pipeline` compiles, per family and on first use, the
pipeline that runs it and the compiled finalize for one target or a batch.

Every family kernel has the signature ``(consts, target (4, 4), out_q (rows, n),
out_flags (rows,)) -> (reason, detail0, detail1)``: a point target is the translation
column of ``target``; rows without a candidate are NaN; ``reason`` is 0 when there are
candidates, else a code the plan's ``reason_text`` words with the two details.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .cga import cga_candidates, cga_spherical_wrist
from .dual_quaternion import dq_3r_candidates, dq_spherical_wrist_candidates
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
from ..numerics.jit import inline_kernel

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


@inline_kernel
def pieper_3r(consts, target, out_q, out_flags):
    """Run Pieper's quartic for a 3R chain's position: the translation column of ``target``."""
    return pieper_candidates(consts, (target[0, 3], target[1, 3], target[2, 3]), out_q, out_flags)


@inline_kernel
def cga_3r(consts, target, out_q, out_flags):
    """Run the circle–circle meet for the position of a 3R chain: the translation of ``target``."""
    return cga_candidates(consts, (target[0, 3], target[1, 3], target[2, 3]), out_q, out_flags)


@inline_kernel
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


# each family's name, as ``python -m ik_core warmup --family`` and the cache's entries take it
FAMILY_IDS = {
    PIEPER_3R: 'pieper_3r',
    PIEPER_SPHERICAL_WRIST: 'pieper_spherical_wrist',
    PK_3R_INTERSECTING_12: 'pk_3r_intersecting_12',
    PK_3R_INTERSECTING_23: 'pk_3r_intersecting_23',
    PK_3R_PARALLEL_23: 'pk_3r_parallel_23',
    PK_WRIST_INTERSECTING_12: 'pk_wrist_intersecting_12',
    PK_WRIST_INTERSECTING_23: 'pk_wrist_intersecting_23',
    PK_WRIST_PARALLEL_23: 'pk_wrist_parallel_23',
    PK_THREE_PARALLEL_56_INTERSECTING: 'pk_three_parallel_56_intersecting',
    PK_THREE_PARALLEL_56_SKEW: 'pk_three_parallel_56_skew',
    DQ_3R: 'dq_3r',
    DQ_SPHERICAL_WRIST: 'dq_spherical_wrist',
    PLANAR_2R: 'planar_2r',
    PLANAR_3R: 'planar_3r',
    YAW_PITCH_4: 'yaw_pitch_4',
    YAW_PITCH_5: 'yaw_pitch_5',
    CGA_3R: 'cga_3r',
    CGA_SPHERICAL_WRIST: 'cga_spherical_wrist',
    GENERAL_6R: 'general_6r',
}
# the one place where a family code names its kernel (EAIK's ``KinematicClass``)
FAMILY_KERNELS = {
    PIEPER_3R: pieper_3r,
    PIEPER_SPHERICAL_WRIST: pieper_spherical_wrist,
    PK_3R_INTERSECTING_12: pk_3r_intersecting_12,
    PK_3R_INTERSECTING_23: pk_3r_intersecting_23,
    PK_3R_PARALLEL_23: pk_3r_parallel_23,
    PK_WRIST_INTERSECTING_12: pk_wrist_intersecting_12,
    PK_WRIST_INTERSECTING_23: pk_wrist_intersecting_23,
    PK_WRIST_PARALLEL_23: pk_wrist_parallel_23,
    PK_THREE_PARALLEL_56_INTERSECTING: tp_56_intersecting,
    PK_THREE_PARALLEL_56_SKEW: tp_56_skew,
    DQ_3R: dq_3r_candidates,
    DQ_SPHERICAL_WRIST: dq_spherical_wrist_candidates,
    PLANAR_2R: planar_2r,
    PLANAR_3R: planar_3r,
    YAW_PITCH_4: yaw_pitch_4,
    YAW_PITCH_5: yaw_pitch_5,
    CGA_3R: cga_3r,
    CGA_SPHERICAL_WRIST: cga_spherical_wrist,
    GENERAL_6R: general_candidates,
}
