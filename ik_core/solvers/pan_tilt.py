"""
The pan–tilt family: 2 joints whose axes meet at a point c, a point target, by PK2.

Convention: the POE chain (no D–H), angles are the joint angles; ``k_1``, ``k_2`` the unit
axes, ``c`` the point where they meet, ``p0`` the home tool point.  Both joints turn every point
about c (the 3R lecture's "axes 1, 2 meet at c"), so the tool point reaches ``p`` exactly when
``R(k_1, θ1) R(k_2, θ2) (p0 - c) = p - c``: Paden–Kahan subproblem 2, two (θ1, θ2) (one at a
tangent, ``double_root``; a free angle where ``p - c`` or ``p0 - c`` lies on an axis,
``joint{i}_free`` with the representative 0).  A point the arm can reach lies on the sphere of
radius ``|p0 - c|`` about c; PK2 answers any other with the direction-aligning angles, which the
FK check refuses, and the reason gives both distances.
"""

from __future__ import annotations

import numpy as np

from ..flags import DOUBLE_ROOT, joint_free_flag
from ..geometry.vec3 import norm, sub, vec_at
from ..numerics.jit import kernel
from ..reasons import family_reason
from ..subproblems import pk2_two_axes_one, PK_TOL

# constants of pan_tilt_2r: axes 1 and 2, the meeting point c, the tool point p0
_T_AXES, _T_C, _T_TOOL = 0, 6, 9
PAN_TILT_CONSTS = 12

PAN_TILT_PK2 = 1
REASONS = {
    PAN_TILT_PK2: 'unreachable: the point is {0:.6g} m from where the axes meet, the tool point '
    '{1:.6g} m (PK2 infeasible)',
}


def reason_text(code, d0, d1):
    """Return the words of a reason code of the pan–tilt kernel ('' for 0)."""
    return family_reason(REASONS, code, d0, d1)


def pan_tilt_constants(chain, c):
    """Return the packed constants (``PAN_TILT_CONSTS`` floats) of a pan–tilt meeting at ``c``."""
    out = np.concatenate([chain.axes[:2].ravel(), np.asarray(c, dtype=float), chain.home[:3, 3]])
    assert out.shape == (PAN_TILT_CONSTS,)
    return out


@kernel
def pan_tilt_2r(consts, target, out_q, out_flags):
    """
    Family kernel (registry signature): the pan–tilt's two branches for the point of ``target``.

    Rows of ``out_q`` (2, 2) and ``out_flags`` (2,); a second row NaN where PK2 has one solution.
    """
    k1, k2 = vec_at(consts, _T_AXES), vec_at(consts, _T_AXES + 3)
    c, p0 = vec_at(consts, _T_C), vec_at(consts, _T_TOOL)
    p = (target[0, 3], target[1, 3], target[2, 3])
    r = pk2_two_axes_one(k1, k2, sub(p0, c), sub(p, c), PK_TOL)
    one = r[0] == 1 and not (r[6] or r[7])
    for m in range(2):
        t1, t2, f1, f2 = (r[1], r[2], r[6], r[7]) if m == 0 else (r[3], r[4], r[8], r[9])
        out_q[m, 0], out_q[m, 1] = t1, t2
        out_flags[m] = (
            (joint_free_flag(0) if f1 else 0)
            | (joint_free_flag(1) if f2 else 0)
            | (DOUBLE_ROOT if one and m == 0 else 0)
        )
    if not r[5]:
        return PAN_TILT_PK2, norm(sub(p, c)), norm(sub(p0, c))
    return 0, 0.0, 0.0
