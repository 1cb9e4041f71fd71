"""
The registry of compiled families: one :class:`Family` per family kernel, named once.

A solver that has a compiled kernel for a chain gives a :class:`KernelPlan` for it
(:meth:`kernel_plan`): the family's code, the chain's constants packed for the kernel,
how many candidate rows the kernel writes and how its reason codes read.
:data:`FAMILIES` is the single place where a code names its kernel, its name and its words
(EAIK's ``KinematicClass``); :mod:`ik_core.pipeline` compiles, per family and on first use, the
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
    pk_position_roll_4,
    pk_wrist_intersecting_12,
    pk_wrist_intersecting_23,
    pk_wrist_parallel_23,
)
from .pan_tilt import pan_tilt_2r
from .pieper import pieper_candidates
from .planar import planar_2r, planar_3r
from .spherical_wrist import wrist_center_one, WRIST_CONSTS, wrist_rows
from .three_parallel import tp_56_intersecting, tp_56_skew
from .yaw_pitch import yaw_pitch_4, yaw_pitch_5
from ..numerics.jit import inline_kernel

PIEPER_3R = 1
PIEPER_SPHERICAL_WRIST = 2
# paden_kahan: the 3R decompositions, each also before a spherical wrist (its generic first three
# are PIEPER_SPHERICAL_WRIST), and the two three-parallel variants
PK_3R_INTERSECTING_12, PK_3R_INTERSECTING_23, PK_3R_PARALLEL_23 = 3, 4, 5
PK_WRIST_INTERSECTING_12, PK_WRIST_INTERSECTING_23, PK_WRIST_PARALLEL_23 = 6, 7, 8
PK_THREE_PARALLEL_56_INTERSECTING, PK_THREE_PARALLEL_56_SKEW = 9, 10
# dual_quaternion: the paper's new 3R sub-problem, alone and before its spherical wrist
DQ_3R, DQ_SPHERICAL_WRIST = 11, 12
# paden_kahan: arms with fewer than six joints (flag codes 30-39)
PLANAR_2R, PLANAR_3R, YAW_PITCH_4, YAW_PITCH_5 = 30, 31, 32, 33
PAN_TILT_2R, POSITION_ROLL_4 = 34, 35
# cga: the circle–circle meet for 3R position, alone and before a spherical wrist
CGA_3R, CGA_SPHERICAL_WRIST = 20, 21
# general: the Raghavan–Roth / Manocha–Canny elimination for any 6R arm
GENERAL_6R = 50
# the codes are FAMILIES' keys (below, after the kernels)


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


@dataclass(frozen=True)
class Family:
    """
    One compiled family, named once.

    ``code`` the number a plan packs (:data:`FAMILIES`' key), ``name`` the one
    ``python -m ik_core warmup --family`` and the kernel cache's entries take, ``words`` the one a
    log line says, ``joints`` its chains' joints and ``kernel`` its family kernel (the one place a
    code names its kernel, as EAIK's ``KinematicClass``).
    """

    code: int
    name: str
    words: str
    joints: int
    kernel: object


FAMILIES = {
    f.code: f
    for f in (
        Family(
            PIEPER_3R,
            'pieper_3r',
            'pieper: 3R position',
            3,
            pieper_3r,
        ),
        Family(
            PIEPER_SPHERICAL_WRIST,
            'pieper_spherical_wrist',
            'pieper: 6R, spherical wrist',
            6,
            pieper_spherical_wrist,
        ),
        Family(
            PK_3R_INTERSECTING_12,
            'pk_3r_intersecting_12',
            'paden_kahan: 3R, axes 1 and 2 intersecting',
            3,
            pk_3r_intersecting_12,
        ),
        Family(
            PK_3R_INTERSECTING_23,
            'pk_3r_intersecting_23',
            'paden_kahan: 3R, axes 2 and 3 intersecting',
            3,
            pk_3r_intersecting_23,
        ),
        Family(
            PK_3R_PARALLEL_23,
            'pk_3r_parallel_23',
            'paden_kahan: 3R, axes 2 and 3 parallel',
            3,
            pk_3r_parallel_23,
        ),
        Family(
            PK_WRIST_INTERSECTING_12,
            'pk_wrist_intersecting_12',
            'paden_kahan: 6R, spherical wrist, axes 1 and 2 intersecting',
            6,
            pk_wrist_intersecting_12,
        ),
        Family(
            PK_WRIST_INTERSECTING_23,
            'pk_wrist_intersecting_23',
            'paden_kahan: 6R, spherical wrist, axes 2 and 3 intersecting',
            6,
            pk_wrist_intersecting_23,
        ),
        Family(
            PK_WRIST_PARALLEL_23,
            'pk_wrist_parallel_23',
            'paden_kahan: 6R, spherical wrist, axes 2 and 3 parallel',
            6,
            pk_wrist_parallel_23,
        ),
        Family(
            PK_THREE_PARALLEL_56_INTERSECTING,
            'pk_three_parallel_56_intersecting',
            'paden_kahan: 6R, axes 2, 3, 4 parallel, axes 5 and 6 intersecting',
            6,
            tp_56_intersecting,
        ),
        Family(
            PK_THREE_PARALLEL_56_SKEW,
            'pk_three_parallel_56_skew',
            'paden_kahan: 6R, axes 2, 3, 4 parallel, axes 5 and 6 skew',
            6,
            tp_56_skew,
        ),
        Family(
            DQ_3R,
            'dq_3r',
            'dual_quaternion: 3R, axes 2 and 3 intersecting',
            3,
            dq_3r_candidates,
        ),
        Family(
            DQ_SPHERICAL_WRIST,
            'dq_spherical_wrist',
            'dual_quaternion: 6R, spherical wrist, axes 2 and 3 intersecting',
            6,
            dq_spherical_wrist_candidates,
        ),
        Family(
            CGA_3R,
            'cga_3r',
            'cga: 3R position, circle–circle meet',
            3,
            cga_3r,
        ),
        Family(
            CGA_SPHERICAL_WRIST,
            'cga_spherical_wrist',
            'cga: 6R, spherical wrist, circle–circle meet for the wrist centre',
            6,
            cga_spherical_wrist,
        ),
        Family(
            PLANAR_2R,
            'planar_2r',
            'paden_kahan: 2R planar, a point in the plane',
            2,
            planar_2r,
        ),
        Family(
            PLANAR_3R,
            'planar_3r',
            'paden_kahan: 3R planar, a point and the tool angle',
            3,
            planar_3r,
        ),
        Family(
            YAW_PITCH_4,
            'yaw_pitch_4',
            'paden_kahan: 4 joints, base yaw and three pitch axes: a point and the pitch',
            4,
            yaw_pitch_4,
        ),
        Family(
            YAW_PITCH_5,
            'yaw_pitch_5',
            'paden_kahan: 5 joints, base yaw, three pitch axes, wrist roll: a point, pitch and '
            'roll',
            5,
            yaw_pitch_5,
        ),
        Family(
            PAN_TILT_2R,
            'pan_tilt_2r',
            'paden_kahan: 2 joints, axes not parallel (a pan–tilt unit): a point',
            2,
            pan_tilt_2r,
        ),
        Family(
            POSITION_ROLL_4,
            'position_roll_4',
            'paden_kahan: 4 joints, the tool point on axis 4: a 3R position and the roll',
            4,
            pk_position_roll_4,
        ),
        Family(
            GENERAL_6R,
            'general_6r',
            'general: 6R, Raghavan–Roth elimination',
            6,
            general_candidates,
        ),
    )
}
