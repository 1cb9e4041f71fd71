"""
A short arm as a longer one: virtual joints after its last joint, for a complete solver.

A 4- or 5-joint arm (fewer joints than a pose has components) that no family of
:mod:`ik_core.model.families` takes — a yaw–pitch–pitch–roll arm whose tool point is off its roll
axis, a short arm a few microradians off its family — is solved as the arm with ``m`` virtual
revolute joints appended (6 joints).  Conventions: product of exponentials in the base frame (as
:class:`~ik_core.model.chain.Chain`); the virtual joint ``k`` turns about
:data:`VIRTUAL_AXES` ``[k]`` through the home tool point plus ``scale ·``
:data:`VIRTUAL_OFFSETS` ``[k]``.

At zero virtual angles the augmented arm's FK is the short arm's, FK₆(q, 0) = FKₙ(q), so the
short arm's branches for a target it reaches are exactly the augmented arm's branches whose
virtual joints are at zero: a complete solver of the longer arm (the general elimination)
gives them all.  Its other branches (virtual joints not at zero)
are discarded.  The virtual axes are fixed, generic directions (no two parallel, none through
another's line), so that the augmented arm has finitely many branches for a target.
"""

from __future__ import annotations

import numpy as np

from .chain import Chain

# fixed generic unit directions and offsets (relative to the arm's size) of the virtual joints
VIRTUAL_AXES = np.array(
    [
        [0.267261241912424, 0.534522483824849, 0.801783725737273],
        [-0.639602149066831, 0.426401432711221, 0.639602149066831],
        [0.872871560943970, -0.218217890235992, 0.436435780471985],
        [0.154303349962092, 0.771516749810460, -0.617213399848368],
    ]
)
VIRTUAL_OFFSETS = np.array(
    [
        [0.31, -0.17, 0.23],
        [-0.29, 0.41, 0.13],
        [0.37, 0.19, -0.43],
        [-0.11, -0.47, 0.27],
    ]
)
# a branch of the augmented arm is the short arm's when every virtual joint is within this of 0
# (rad); it is then FK-checked on the short arm
VIRTUAL_ZERO = 1e-5
# a kept branch whose virtual joints are all within this of 0 (rad) is the short arm's as it is
# (its FK misses by about this times the arm's size); one further off is polished on the short
# arm first.  The general elimination's kept branches are within 1e-13 on the makers' short arms
VIRTUAL_EXACT = 1e-12


def augmented_chain(chain: Chain, joints: int) -> Chain:
    """
    Return ``chain`` with ``joints - chain.n`` virtual joints after its last, made on first use.

    No limits on any joint: the short arm's own limits apply when its branches are finalized.
    """

    def build():
        m = joints - chain.n
        if not 1 <= m <= len(VIRTUAL_AXES):
            raise ValueError(f'cannot augment a {chain.n}-joint arm to {joints} joints')
        tool = chain.home[:3, 3]
        axes = np.vstack([chain.axes, VIRTUAL_AXES[:m]])
        points = np.vstack([chain.points, tool + chain.scale * VIRTUAL_OFFSETS[:m]])
        names = [*chain.joint_names, *(f'virtual{k + 1}' for k in range(m))]
        return Chain(axes, points, chain.home, joint_names=names)

    return chain.cache.get('augmented', joints, build)


def short_arm_rows(q, n):
    """
    Return the short arm's columns of the augmented branches ``q`` (N, K, n + m), and masks.

    ``(q_short, keep, polish)``: NaN rows where a branch is not kept; ``keep`` (N, K) where each
    virtual joint is within :data:`VIRTUAL_ZERO` of zero, ``polish`` where it is kept but one is
    beyond :data:`VIRTUAL_EXACT`.
    """
    virtual = np.max(np.abs(np.angle(np.exp(1j * q[..., n:]))), axis=-1, initial=0.0)
    keep = virtual <= VIRTUAL_ZERO
    out = np.array(q[..., :n], dtype=np.float64, copy=True)
    out[~keep] = np.nan
    return out, keep, keep & (virtual > VIRTUAL_EXACT)
