"""
The pan–tilt family: 2 joints whose axes are not parallel, a point target, by SP4 and PK1.

Convention: the POE chain (no D–H), angles are the joint angles; ``k_i`` the unit axes through
``r_i``, ``p0`` the home tool point.  The tool point reaches ``p`` when joint 2 turns it to a
point ``y = R(k_2, θ2)(p0 - r_2) + r_2`` that joint 1 turns onto ``p``; joint 1 keeps a point's
height along its axis, so ``k_1ᵀ R(k_2, θ2)(p0 - r_2) = k_1ᵀ (p - r_2)``: subproblem 4
(circle–plane, the 3R lecture's planar-elbow step), at most two θ2, every solution among them.
Then PK1 about axis 1 turns ``y`` onto ``p`` (θ1), exactly where ``y`` has ``p``'s distance from
axis 1.  Axes that meet (a pan–tilt unit) or miss each other (skew) alike.

Flags: a tangent of subproblem 4 (one θ2 where there are generically two) ``double_root``; the
tool point on axis 2 leaves θ2 free (``joint2_free``, the representative 0), a target on axis 1
θ1 (``joint1_free``).  A point the arm cannot reach gets the least-squares candidates, which the
FK check refuses, and the reason says which step was not exact.
"""

from __future__ import annotations

import numpy as np

from ..flags import DOUBLE_ROOT, joint_free_flag
from ..geometry.vec3 import add, cross, dot, norm, rotate, sub, vec_at
from ..numerics.jit import kernel
from ..reasons import family_reason
from ..subproblems import pk1_rotate_onto_one, PK_TOL, sp4_circle_plane_one

# constants of pan_tilt_2r: axis 1 and its point, axis 2 and its point, the tool point p0
_T_K1, _T_R1, _T_K2, _T_R2, _T_TOOL = 0, 3, 6, 9, 12
PAN_TILT_CONSTS = 15

PAN_TILT_SP4, PAN_TILT_PK1 = 1, 2
REASONS = {
    PAN_TILT_SP4: 'unreachable: joint 2 cannot bring the tool point to the height {0:.6g} m of '
    'the target along axis 1 (circle-plane infeasible)',
    PAN_TILT_PK1: 'unreachable: the tool point cannot be {0:.6g} m from axis 1, as the target is '
    '(PK1 inexact)',
}


def reason_text(code, d0, d1):
    """Return the words of a reason code of the pan–tilt kernel ('' for 0)."""
    return family_reason(REASONS, code, d0, d1)


def pan_tilt_constants(chain):
    """Return the packed constants (``PAN_TILT_CONSTS`` floats) of a 2-joint chain."""
    out = np.concatenate(
        [chain.axes[0], chain.points[0], chain.axes[1], chain.points[1], chain.home[:3, 3]]
    )
    assert out.shape == (PAN_TILT_CONSTS,)
    return out


@kernel
def pan_tilt_2r(consts, target, out_q, out_flags):
    """
    Family kernel (registry signature): the two branches for the point of ``target``.

    Rows of ``out_q`` (2, 2) and ``out_flags`` (2,); a second row NaN where subproblem 4 has one
    solution.
    """
    k1, r1 = vec_at(consts, _T_K1), vec_at(consts, _T_R1)
    k2, r2 = vec_at(consts, _T_K2), vec_at(consts, _T_R2)
    p0 = vec_at(consts, _T_TOOL)
    p = (target[0, 3], target[1, 3], target[2, 3])
    _, ta, tb, exact2, free2 = sp4_circle_plane_one(
        k1, k2, sub(p0, r2), dot(k1, sub(p, r2)), PK_TOL
    )
    merged = ta == ta and tb != tb and not free2
    exact1 = False
    for m in range(2):
        out_q[m, 0], out_q[m, 1], out_flags[m] = np.nan, np.nan, 0
        t2 = ta if m == 0 else tb
        if t2 != t2:
            continue
        y = add(rotate(k2, t2, sub(p0, r2)), r2)
        t1, ex1, free1 = pk1_rotate_onto_one(k1, sub(y, r1), sub(p, r1), PK_TOL)
        exact1 = exact1 or ex1
        out_q[m, 0], out_q[m, 1] = t1, t2
        out_flags[m] = (
            (joint_free_flag(0) if free1 else 0)
            | (joint_free_flag(1) if free2 else 0)
            | (DOUBLE_ROOT if merged else 0)
        )
    if not exact2:
        return PAN_TILT_SP4, dot(k1, sub(p, r1)), 0.0
    return (0 if exact1 else PAN_TILT_PK1), norm(cross(k1, sub(p, r1))), 0.0
