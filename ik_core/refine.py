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
"""

from __future__ import annotations

import numpy as np

from .branches import rotation_angle
from .geometry.angles import wrap_angle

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


def _rotation_log(R):
    """Axis-angle vectors of rotation matrices (M, 3, 3) → (M, 3)."""
    angle = rotation_angle(R)
    v = np.stack(
        [R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0], R[:, 1, 0] - R[:, 0, 1]], axis=1
    )
    s = np.sin(angle)
    with np.errstate(invalid='ignore', divide='ignore'):
        out = np.where((s > 1e-9)[:, None], v * (angle / (2.0 * s))[:, None], 0.5 * v)
    near_pi = angle > np.pi - 1e-6
    if np.any(near_pi):  # axis from the symmetric part
        for m in np.flatnonzero(near_pi):
            B = (R[m] + np.eye(3)) / 2.0
            k = np.argmax(np.diag(B))
            axis = B[:, k] / np.sqrt(max(B[k, k], 1e-300))
            out[m] = axis * angle[m]
    return out


def jacobian_and_pose(chain, q):
    """Base-frame Jacobian (M, 6, n) and tool pose (M, 4, 4) at configurations q (M, n)."""
    E = chain.joint_exponentials(q)
    M, n = q.shape
    T = np.broadcast_to(np.eye(4), (M, 4, 4)).copy()
    omegas = np.empty((M, n, 3))
    origins = np.empty((M, n, 3))
    for i in range(n):
        omegas[:, i] = T[:, :3, :3] @ chain.axes[i]
        origins[:, i] = T[:, :3, :3] @ chain.points[i] + T[:, :3, 3]
        T = T @ E[:, i]
    pose = T @ chain.home
    p = pose[:, :3, 3]
    J = np.empty((M, 6, n))
    J[:, :3] = np.swapaxes(np.cross(omegas, p[:, None, :] - origins), 1, 2)
    J[:, 3:] = np.swapaxes(omegas, 1, 2)
    return J, pose


def _pose_error(chain, x, tgt, pose_target):
    """
    Return the Jacobian and the error ``[p_d - p; log(R_d Rᵀ)]`` at x (M, n).

    Position rows only for point targets.
    """
    J, pose = jacobian_and_pose(chain, x)
    if pose_target:
        return J, np.concatenate(
            [
                tgt[:, :3, 3] - pose[:, :3, 3],
                _rotation_log(tgt[:, :3, :3] @ np.swapaxes(pose[:, :3, :3], 1, 2)),
            ],
            axis=1,
        )
    return J[:, :3], tgt - pose[:, :3, 3]


def refine_branches(
    chain, q, targets, iterations=REFINE_ITERATIONS, max_iterations=REFINE_MAX_ITERATIONS
):
    """
    Gauss–Newton polish of candidates ``q`` (N, K, n) toward ``targets`` (N, 3) or (N, 4, 4).

    ``iterations`` steps for every candidate, then up to ``max_iterations`` in all for those not
    converged; still :data:`UNCONVERGED` off by then, a candidate is dropped (NaN).
    """
    N, K, n = q.shape
    flat = q.reshape(N * K, n).copy()
    ok = np.all(np.isfinite(flat), axis=1)
    if not np.any(ok):
        return q
    tgt = np.repeat(targets, K, axis=0)[ok]
    x = flat[ok]
    pose_target = tgt.ndim == 3
    active = np.arange(x.shape[0])  # the rows still iterating
    for it in range(max(iterations, max_iterations)):
        J, err = _pose_error(chain, x[active], tgt[active], pose_target)
        if it >= iterations:  # past the common budget: only the rows not converged
            going = np.max(np.abs(err), axis=1) >= 1e-12 * chain.scale
            active, J, err = active[going], J[going], err[going]
            if active.size == 0:
                break
        elif np.max(np.abs(err)) < 1e-15 * chain.scale:
            break
        step = x[active] + np.einsum('mij,mj->mi', np.linalg.pinv(J, rcond=1e-10), err)
        x[active] = wrap_angle(step)  # angles stay in (-π, π]: no digits lost to turns
    # the budget ran out: rows still not converged are dropped (NaN), not left for the FK tolerance
    # to pass
    else:
        _, err = _pose_error(chain, x[active], tgt[active], pose_target)
        x[active[np.max(np.abs(err), axis=1) >= UNCONVERGED * chain.scale]] = np.nan
    flat[ok] = x
    out = flat.reshape(N, K, n)
    _drop_wanderers(q, out)
    if K > 1:
        _collapse_tangent_pairs(chain, q, out, targets)
    return out


def _collapse_tangent_pairs(chain, start, end, targets):
    """
    Two candidates from nearby starts that end within ``TANGENT_MERGE`` rad.

    One branch, slowly reached (in place).

    At a tangent the Jacobian is singular and Gauss–Newton converges linearly: a tangent pair of
    the idealized chain can end 2e-6 rad apart, both inside the FK tolerance, too far apart to
    merge (a fifth branch where there are four).  The one with the larger error takes the other's
    angles, so finalize merges them and flags ``double_root``, as at a tangent of an exact chain.
    """
    N, K, n = end.shape
    i, j = np.triu_indices(K, 1)
    with np.errstate(invalid='ignore'):
        near_end = _wrapped_gap(end[:, i], end[:, j]) < TANGENT_MERGE
        near_start = _wrapped_gap(start[:, i], start[:, j]) <= WANDER_START
        hit = near_end & near_start
    if not np.any(hit):
        return
    t, p = np.nonzero(hit)
    err = np.full((N, K), np.inf)
    rows = np.unique(t)
    flat = end[rows].reshape(-1, n)
    ok = np.all(np.isfinite(flat), axis=1)
    tgt = np.repeat(targets[rows], K, axis=0)
    e = np.full(flat.shape[0], np.inf)
    e[ok] = np.max(np.abs(_pose_error(chain, flat[ok], tgt[ok], tgt.ndim == 3)[1]), axis=1)
    err[rows] = e.reshape(rows.size, K)
    for tt, a, b in zip(t.tolist(), i[p].tolist(), j[p].tolist()):
        keep, drop = (a, b) if err[tt, a] <= err[tt, b] else (b, a)
        end[tt, drop] = end[tt, keep]


def _wrapped_gap(a, b):
    """Return the largest wrap-aware joint difference of configurations a, b (…, n)."""
    return np.max(np.abs(wrap_angle(a - b)), axis=-1)


def _drop_wanderers(start, end):
    """
    Set to NaN the refined candidates that converged onto another candidate's branch.

    Those that started far from it, in place.

    Two candidates ending within ``TANGENT_MERGE`` would be merged by finalize and flagged
    ``double_root`` (a tangent), or, 2e-6 rad apart after a slow approach, returned twice; when
    they started more than ``WANDER_START`` rad apart they are not a tangent pair but one candidate
    wandering onto the other's branch: the one that moved more is dropped, and the branch keeps its
    own flags.
    """
    N, K, n = end.shape
    if K < 2:
        return
    i, j = np.triu_indices(K, 1)
    with np.errstate(invalid='ignore'):
        # reached exactly or slowly (a singular Jacobian there)
        same_end = _wrapped_gap(end[:, i], end[:, j]) < TANGENT_MERGE
        far_start = _wrapped_gap(start[:, i], start[:, j]) > WANDER_START
        hit = same_end & far_start
        if not np.any(hit):
            return
        moved = _wrapped_gap(end, start)
    t, p = np.nonzero(hit)
    loser = np.where(moved[t, i[p]] >= moved[t, j[p]], i[p], j[p])
    end[t, loser] = np.nan
