"""
Newton refinement of analytic branches on the true chain (near-degenerate robots).

A calibrated URDF whose axes miss intersecting by 1e-4 m is solved on its
*idealized* geometry (:func:`ik_core.model.families.idealize`); each branch
is then polished on the true chain by a few Gauss–Newton steps — this is the
only iteration in the package, and it starts from an analytic answer, never
from a guess.  The step uses the POE Jacobian in the base frame: column i is
``[ω_i × (p - r_i); ω_i]`` at the current configuration (position rows only
for point targets), with the pose error ``[p_d - p; log(R_d Rᵀ)]``.
A candidate still off by ``UNCONVERGED`` of the size after
``REFINE_MAX_ITERATIONS`` steps is dropped: it has no counterpart on the true
chain and is wandering (left in, it could stop near another branch, inside
the FK tolerance but not close enough to merge — an inexact duplicate).
Angles stay in [-π, π] at every step.  Candidates ending within
``TANGENT_MERGE`` of each other are one branch: dropped if they came from
far away (a wanderer), collapsed onto the better one if they came from
nearby (a tangent pair, which converges only linearly).
Whatever the outcome, :func:`ik_core.branches.finalize` checks every branch
by FK afterwards.

One target's candidates are refined by one compiled kernel (:func:`refine_target`: the steps,
then the wanderers and the tangent pairs); :func:`refine_branches` runs it over a batch.  The
Jacobian is :func:`jacobian_kernel`'s, the one the path and reachability reports take too
(:func:`jacobian_and_pose`).
"""

from __future__ import annotations

import math

import numpy as np

from .geometry.angles import wrap
from .model.poe_kernel import joint_exponential, product4
from .numerics.complete_pivoting import lu_complete, lu_solve_complete
from .numerics.jit import batch_kernel, kernel, prange

REFINE_ITERATIONS = 15
# candidates not converged after REFINE_ITERATIONS keep iterating, alone, up to this many: a
# candidate of the idealized chain with no counterpart on the true one wanders off and may stop
# near another branch, inside the FK tolerance but not within MERGE_TOL of it — a duplicate that is
# not exact (a 33 m UR-like arm: 2.7e-4 m off after 15 steps, converged onto the other branch, and
# so merged with it, after 30)
REFINE_MAX_ITERATIONS = 60
# still this far off (relative to the size) after REFINE_MAX_ITERATIONS: no branch of the true
# chain here, dropped
UNCONVERGED = 1e-10
# candidates that start this far apart (rad, some joint) and end on one branch: one wandered there
# (_drop_wanderers)
WANDER_START = 0.1
# candidates from nearby starts ending this close (rad, every joint): a tangent pair reached slowly
# (_collapse_tangent_pairs)
TANGENT_MERGE = 1e-4
# the steps: an error below this (relative to the size) within the first REFINE_ITERATIONS steps,
# or below DONE_LATE after them, is converged; singular values below PINV_RCOND of the largest are
# cut from the pseudo-inverse
DONE_EARLY = 1e-15
DONE_LATE = 1e-12
PINV_RCOND = 1e-10
# a square Jacobian whose LU pivots (complete pivoting) are at least this far from singular (the
# smallest over the largest) takes the step by the LU solve: the pseudo-inverse's step to rounding,
# at a fraction of an SVD's cost
LU_RATIO = 1e-8


@kernel
def jacobian_kernel(axes, points, home, q, J, pose):
    """
    Write the base-frame Jacobian ``J`` (6, n) and the tool pose ``pose`` (4, 4) at ``q`` (n,).

    Column i is ``[ω_i × (p − r_i); ω_i]``: joint i's axis ``ω_i`` through ``r_i`` as the joints
    before it move them, ``p`` the tool point.  The POE product from the base, each joint's
    :func:`~ik_core.model.poe_kernel.joint_exponential`.
    """
    n = q.shape[0]
    T = np.eye(4)
    E = np.empty((4, 4))
    TE = np.empty((4, 4))
    origins = np.empty((n, 3))
    for i in range(n):
        h, r = axes[i], points[i]
        for a in range(3):
            J[3 + a, i] = T[a, 0] * h[0] + T[a, 1] * h[1] + T[a, 2] * h[2]
            origins[i, a] = T[a, 0] * r[0] + T[a, 1] * r[1] + T[a, 2] * r[2] + T[a, 3]
        joint_exponential(h, r, q[i], E)
        product4(T, E, TE)
        T[:, :] = TE
    product4(T, home, pose)
    for i in range(n):
        dx = pose[0, 3] - origins[i, 0]
        dy = pose[1, 3] - origins[i, 1]
        dz = pose[2, 3] - origins[i, 2]
        J[0, i] = J[4, i] * dz - J[5, i] * dy
        J[1, i] = J[5, i] * dx - J[3, i] * dz
        J[2, i] = J[3, i] * dy - J[4, i] * dx


@kernel
def _pose_error(axes, points, home, q, target, is_pose, J, err):
    """
    Write the Jacobian ``J`` (6, n) and the error ``err`` at ``q``; return its largest entry.

    ``err``: ``[p_d − p; log(R_d Rᵀ)]`` (6,) for a pose target, ``p_d − p`` in its first three
    entries for a point (the translation column of ``target`` (4, 4)).  The rotation's log by its
    angle (atan2, accurate near 0) and, within 1e-6 of π, its axis from the symmetric part.
    """
    pose = np.empty((4, 4))
    jacobian_kernel(axes, points, home, q, J, pose)
    for a in range(3):
        err[a] = target[a, 3] - pose[a, 3]
    m = 3
    if is_pose:
        m = 6
        M = np.empty((3, 3))  # R_d Rᵀ
        for a in range(3):
            for b in range(3):
                M[a, b] = (
                    target[a, 0] * pose[b, 0] + target[a, 1] * pose[b, 1]
                    + target[a, 2] * pose[b, 2]
                )
        v0, v1, v2 = M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]
        cos = (M[0, 0] + M[1, 1] + M[2, 2] - 1.0) / 2.0
        angle = math.atan2(0.5 * math.sqrt(v0 * v0 + v1 * v1 + v2 * v2), cos)
        sin = math.sin(angle)
        f = angle / (2.0 * sin) if sin > 1e-9 else 0.5
        err[3], err[4], err[5] = v0 * f, v1 * f, v2 * f
        if angle > math.pi - 1e-6:  # the axis from the symmetric part (R + I) / 2
            k = 0
            for a in range(1, 3):
                if M[a, a] > M[k, k]:
                    k = a
            d = math.sqrt(max((M[k, k] + 1.0) / 2.0, 1e-300))
            for a in range(3):
                err[3 + a] = (M[a, k] + (1.0 if a == k else 0.0)) / 2.0 / d * angle
    size = 0.0
    for a in range(m):
        size = max(size, abs(err[a]))
    return size


@kernel
def _gap(a, b):
    """Return the largest wrapped joint difference of configurations ``a``, ``b`` (NaN: NaN)."""
    out = 0.0
    for j in range(a.shape[0]):
        d = abs(wrap(a[j] - b[j]))
        if d != d:
            return d
        out = max(out, d)
    return out


@kernel
def refine_target(axes, points, home, scale, target, is_pose, start, out, iterations,
                  max_iterations):
    """
    Refine one target's candidates ``start`` (K, n) into ``out`` (K, n) (module doc).

    ``target`` (4, 4) (a point: its translation column, ``is_pose`` False); ``scale`` the
    chain's size (m).  NaN rows stay NaN; a candidate still :data:`UNCONVERGED` off after
    ``max(iterations, max_iterations)`` steps becomes NaN; then :func:`_drop_wanderers` and
    :func:`_collapse_tangent_pairs`.
    """
    K, n = start.shape
    m = 6 if is_pose else 3
    J = np.empty((6, n))
    Jm = np.empty((m, n))
    err = np.empty(6)
    rhs = np.empty((m, 1))
    step = np.empty((m, 1))
    rp = np.empty(m, dtype=np.int64)
    cp = np.empty(n, dtype=np.int64)
    steps = max(iterations, max_iterations)
    for k in range(K):
        x = start[k].copy()
        if _gap(x, x) != 0.0:  # a NaN entry: no candidate
            out[k] = x
            continue
        done = False
        for it in range(steps):
            size = _pose_error(axes, points, home, x, target, is_pose, J, err)
            if size < (DONE_LATE if it >= iterations else DONE_EARLY) * scale:
                done = True
                break
            Jm[:, :] = J[:m]
            if m == n and lu_complete(Jm, rp, cp) >= LU_RATIO:
                for a in range(m):
                    rhs[a, 0] = err[a]
                lu_solve_complete(Jm, rp, cp, rhs, step)
                for j in range(n):
                    x[j] = wrap(x[j] + step[j, 0])
                continue
            Jm[:, :] = J[:m]
            P = np.linalg.pinv(Jm, PINV_RCOND)
            for j in range(n):
                d = 0.0
                for a in range(m):
                    d += P[j, a] * err[a]
                x[j] = wrap(x[j] + d)
        if not done:
            size = _pose_error(axes, points, home, x, target, is_pose, J, err)
            if size >= UNCONVERGED * scale:
                x[:] = np.nan
        out[k] = x
    _drop_wanderers(start, out)
    if K > 1:
        _collapse_tangent_pairs(axes, points, home, target, is_pose, start, out)


@kernel
def _drop_wanderers(start, end):
    """
    Set to NaN the refined candidates that converged onto another candidate's branch.

    Two candidates ending within :data:`TANGENT_MERGE` would be merged by finalize and flagged
    ``double_root`` (a tangent), or, 2e-6 rad apart after a slow approach, returned twice; when
    they started more than :data:`WANDER_START` rad apart they are not a tangent pair but one
    candidate wandering onto the other's branch: the one that moved more is dropped (every pair
    judged on the candidates as refined, then the losers dropped), and the branch keeps its own
    flags.
    """
    K = start.shape[0]
    lose = np.zeros(K, dtype=np.bool_)
    for a in range(K):
        for b in range(a + 1, K):
            if _gap(end[a], end[b]) < TANGENT_MERGE and _gap(start[a], start[b]) > WANDER_START:
                lose[a if _gap(end[a], start[a]) >= _gap(end[b], start[b]) else b] = True
    for k in range(K):
        if lose[k]:
            end[k] = np.nan


@kernel
def _collapse_tangent_pairs(axes, points, home, target, is_pose, start, end):
    """
    Two candidates from nearby starts that end within :data:`TANGENT_MERGE` rad: one branch.

    At a tangent the Jacobian is singular and Gauss–Newton converges linearly: a tangent pair of
    the idealized chain can end 2e-6 rad apart, both inside the FK tolerance, too far apart to
    merge (a fifth branch where there are four).  The one with the larger error (measured before
    any is moved) takes the other's angles, so finalize merges them and flags ``double_root``, as
    at a tangent of an exact chain.
    """
    K, n = end.shape
    hit = np.zeros((K, K), dtype=np.bool_)
    any_hit = False
    for a in range(K):
        for b in range(a + 1, K):
            if _gap(end[a], end[b]) < TANGENT_MERGE and _gap(start[a], start[b]) <= WANDER_START:
                hit[a, b] = any_hit = True
    if not any_hit:
        return
    J = np.empty((6, n))
    e = np.empty(6)
    err = np.full(K, np.inf)
    for k in range(K):
        if _gap(end[k], end[k]) == 0.0:
            err[k] = _pose_error(axes, points, home, end[k], target, is_pose, J, e)
    for a in range(K):
        for b in range(a + 1, K):
            if hit[a, b]:
                keep, drop = (a, b) if err[a] <= err[b] else (b, a)
                end[drop] = end[keep]


@batch_kernel
def _refine_rows(axes, points, home, scale, targets, is_pose, start, out, iterations,
                 max_iterations):
    """:func:`refine_target` for every target of ``targets`` (N, 4, 4); ``start`` (N, K, n)."""
    for t in prange(targets.shape[0]):
        refine_target(axes, points, home, scale, targets[t], is_pose, start[t], out[t],
                      iterations, max_iterations)


@batch_kernel
def _jacobian_rows(axes, points, home, q, J, poses):
    """:func:`jacobian_kernel` for every row of ``q`` (M, n) into ``J`` (M, 6, n), ``poses``."""
    for i in prange(q.shape[0]):
        jacobian_kernel(axes, points, home, q[i], J[i], poses[i])


def jacobian_and_pose(chain, q):
    """Base-frame Jacobian (M, 6, n) and tool pose (M, 4, 4) at configurations q (M, n)."""
    q = np.ascontiguousarray(q, dtype=np.float64)
    M, n = q.shape
    J, poses = np.empty((M, 6, n)), np.empty((M, 4, 4))
    a = chain.arrays
    _jacobian_rows(M, a.axes, a.points, a.home, q, J, poses)
    return J, poses


def refine_branches(
    chain, q, targets, iterations=REFINE_ITERATIONS, max_iterations=REFINE_MAX_ITERATIONS
):
    """
    Gauss–Newton polish of candidates ``q`` (N, K, n) toward ``targets`` (N, 3) or (N, 4, 4).

    ``iterations`` steps for every candidate (fewer when it converges), then up to
    ``max_iterations`` in all for those not converged; still :data:`UNCONVERGED` off by then, a
    candidate is dropped (NaN).  Returns the refined candidates, a new array.
    """
    q = np.ascontiguousarray(q, dtype=np.float64)
    targets = np.asarray(targets, dtype=np.float64)
    N = q.shape[0]
    is_pose = targets.ndim == 3
    if is_pose:
        poses = np.ascontiguousarray(targets)
    else:
        poses = np.zeros((N, 4, 4))
        poses[:, :3, 3] = targets
    out = np.empty_like(q)
    a = chain.arrays
    _refine_rows(N, a.axes, a.points, a.home, float(chain.scale), poses, is_pose, q, out,
                 int(iterations), int(max_iterations))
    return out
