"""
Hypothesis strategies for the solver fuzz tests.

Chains per family, targets per kind, the invariants.

A drawn case is a :class:`Case`: a chain (3R in standard or modified D–H with
exact and near degeneracies, a 6R spherical-wrist arm in POE form, or a 6R arm
of the UR family — :func:`three_parallel_cases`), one
target and, when the target was made by FK, the configuration that generated
it.  Hypothesis draws the discrete choices (family, which parameters are
degenerate and how, the scale, the target kind) and one integer seed for the
continuous geometry, so every failing example is reproducible from its
printed draws.

Target kinds:

* ``random`` — FK of a random configuration (the generating one is known);
* ``double_root`` — FK of a configuration where the position Jacobian of
  the first three joints is singular (an elbow fully stretched or folded, a
  tangent of the closure: two branches merge there);
* ``near_double_root`` — the same configuration moved by 1e-9 to 1e-3 rad
  along the singular direction (two branches about to merge);
* ``outside`` — the double-root target pushed 1e-9 to 1e-3 (relative to the
  robot's size) across the singular surface, to the side where it may be
  unreachable (no generating configuration);
* ``on_axis1`` — a point on the joint-1 axis at a reachable distance
  (infinitely many θ1), from a configuration whose tool point lies there
  when one exists;
* ``home`` — the zero configuration;
* ``far`` — ten robot sizes away (unreachable).
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math

from hypothesis import strategies as st
from ik_core import Chain
from ik_core.geometry import homogeneous, rodrigues
from ik_core.refine import jacobian_and_pose
import numpy as np

LENGTH_KINDS = ('random', 'random', 'zero', 'tiny')
ALPHA_KINDS = ('random', 'random', 'zero', 'pi', 'tiny', 'pi_minus_tiny', 'half_pi')
TARGET_KINDS_3R = (
    'random',
    'double_root',
    'near_double_root',
    'outside',
    'on_axis1',
    'home',
    'far',
)
TARGET_KINDS_6R = ('random', 'double_root', 'near_double_root', 'wrist_singular', 'home', 'far')
SOLVER_NAMES = ('auto', 'pieper', 'paden_kahan', 'dual_quaternion', 'cga')


@dataclass
class Case:
    """A chain, a target and how both were made (for the failure report)."""

    chain: Chain
    target: np.ndarray
    kind: str
    q_gen: np.ndarray | None
    scale: float
    notes: dict = field(default_factory=dict)

    def __repr__(self):
        c = self.chain
        return (
            f'Case(kind={self.kind!r}, scale={self.scale:.3g}, notes={self.notes}, '
            f'q_gen={None if self.q_gen is None else self.q_gen.tolist()},\n'
            f'  axes={c.axes.tolist()},\n  points={c.points.tolist()},\n  home={c.home.tolist()}'
            f',\n  target={self.target.tolist()})'
        )


def _unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def _length(kind, rng, scale, tiny):
    if kind == 'zero':
        return 0.0
    if kind == 'tiny':
        return tiny * rng.choice([-1.0, 1.0])
    return scale * rng.uniform(0.2, 1.0) * rng.choice([-1.0, 1.0])


def _alpha(kind, rng, tiny_angle):
    return {
        'zero': 0.0,
        'pi': np.pi,
        'tiny': tiny_angle,
        'pi_minus_tiny': np.pi - tiny_angle,
        'half_pi': np.pi / 2 * rng.choice([-1.0, 1.0]),
    }.get(kind, rng.uniform(-np.pi, np.pi))


@st.composite
def dh_3r_chains(draw):
    """
    Return a 3R chain from D–H rows, each length exactly zero, tiny (1e-12..1e-4 m) or ordinary.

    Each twist 0, π, near them or random.

    Returns ``(chain, scale, notes)``.
    """
    seed = draw(st.integers(0, 2**32 - 1))
    scale = 10.0 ** draw(st.floats(-3.0, 3.0))
    a_kinds = [draw(st.sampled_from(LENGTH_KINDS)) for _ in range(3)]
    d_kinds = [draw(st.sampled_from(LENGTH_KINDS)) for _ in range(3)]
    alpha_kinds = [draw(st.sampled_from(ALPHA_KINDS)) for _ in range(2)]
    tiny = 10.0 ** -draw(st.integers(4, 12))
    convention = draw(st.sampled_from(('standard', 'modified')))
    chain = build_dh_3r_chain(seed, scale, a_kinds, d_kinds, alpha_kinds, tiny, convention)
    return (
        chain,
        scale,
        {
            'seed': seed,
            'a': a_kinds,
            'd': d_kinds,
            'alpha': alpha_kinds,
            'tiny': tiny,
            'convention': convention,
        },
    )


def build_dh_3r_chain(seed, scale, a_kinds, d_kinds, alpha_kinds, tiny, convention):
    """Return the chain :func:`dh_3r_chains` draws, from its notes (for regression tests)."""
    rng = np.random.default_rng(seed)
    a = [_length(k, rng, scale, tiny) for k in a_kinds]
    d = [_length(k, rng, scale, tiny) for k in d_kinds]
    alpha = [
        _alpha(k, rng, tiny / max(scale, 1e-300) if tiny < scale else tiny) for k in alpha_kinds
    ] + [rng.uniform(-np.pi, np.pi)]
    offset = rng.uniform(-np.pi, np.pi, 3)
    tool = homogeneous(rodrigues(_unit(rng), rng.uniform(-np.pi, np.pi)), np.zeros(3))
    chain = Chain.from_dh(
        a=a, alpha=alpha, d=d, theta_offset=offset, convention=convention, tool=tool
    )
    return chain


@st.composite
def wrist_6r_chains(draw):
    """
    Return a 6R arm whose axes 4, 5, 6 meet at w.

    The first three of a 3R family (exact, near or generic), wrist axes random or aligned.

    ``aligned``: axis 6 = axis 4 at home (the wrist is singular at q5 = 0, as on most arms).
    Returns ``(chain, scale, notes)``.
    """
    seed = draw(st.integers(0, 2**32 - 1))
    scale = 10.0 ** draw(st.floats(-3.0, 3.0))
    family = draw(
        st.sampled_from(('intersecting_12', 'intersecting_23', 'parallel_23', 'generic'))
    )
    near = draw(st.sampled_from((0.0, 0.0, 1e-12, 1e-9, 1e-6, 1e-4)))
    wrist = draw(st.sampled_from(('random', 'aligned')))
    chain = build_wrist_6r_chain(seed, scale, family, near, wrist)
    return chain, scale, {'seed': seed, 'family': family, 'near': near, 'wrist': wrist}


def build_wrist_6r_chain(seed, scale, family, near, wrist):
    """Return the chain :func:`wrist_6r_chains` draws, from its notes (for regression tests)."""
    rng = np.random.default_rng(seed)
    w = scale * rng.normal(size=3)
    axes = [_unit(rng) for _ in range(3)]
    points = [scale * rng.normal(size=3) for _ in range(3)]
    if family == 'intersecting_12':
        points[1] = points[0] + scale * rng.normal() * axes[0] + near * _unit(rng)
    elif family == 'intersecting_23':
        points[2] = points[1] + scale * rng.normal() * axes[1] + near * _unit(rng)
    elif family == 'parallel_23':
        axes[2] = axes[1] * rng.choice([-1.0, 1.0]) + near / scale * _unit(rng)
        axes[2] /= np.linalg.norm(axes[2])
    w4 = _unit(rng)
    w5 = _unit(rng)
    w5 = w5 - (w5 @ w4) * w4
    w5 /= np.linalg.norm(w5)
    w6 = w4 * rng.choice([-1.0, 1.0]) if wrist == 'aligned' else _unit(rng)
    home = homogeneous(
        rodrigues(_unit(rng), rng.uniform(-np.pi, np.pi)), w + scale * rng.normal(size=3)
    )
    chain = Chain(np.vstack([axes, [w4, w5, w6]]), np.vstack([points, [w, w, w]]), home)
    return chain


@st.composite
def three_parallel_6r_chains(draw):
    """
    Return a 6R arm of the UR family.

    Axes 2 ∥ 3 ∥ 4 (exactly or nearly), axes 5 and 6 intersecting or skew (also nearly).

    ``wrist="ur_like"``: axes 1 and 5 ⟂ the parallel direction h and axis 6 ⟂ axis 5, as on the UR
    arms (the wrist is singular where axis 6 turns parallel to h); ``"random"``: any directions.
    ``near``: axes 3 and 4 tilted by near/scale rad from h, and (``56_intersecting``) axis 6 moved
    ``near`` m off axis 5.  No joint limits.  Returns ``(chain, scale, notes)``.
    """
    seed = draw(st.integers(0, 2**32 - 1))
    scale = 10.0 ** draw(st.floats(-3.0, 3.0))
    variant = draw(st.sampled_from(('56_intersecting', '56_intersecting', '56_skew')))
    near = draw(st.sampled_from((0.0, 0.0, 1e-12, 1e-9, 1e-6, 1e-4)))
    wrist = draw(st.sampled_from(('ur_like', 'random')))
    chain = build_three_parallel_chain(seed, scale, variant, near, wrist)
    return (
        chain,
        scale,
        {
            'seed': seed,
            'family': 'three_parallel',
            'variant': variant,
            'near': near,
            'wrist': wrist,
        },
    )


def build_three_parallel_chain(seed, scale, variant, near, wrist):
    """
    Return the chain :func:`three_parallel_6r_chains` draws.

    From its notes (for regression tests).
    """
    rng = np.random.default_rng(seed)
    h = _unit(rng)

    def perp(v):
        x = _unit(rng)
        x = x - (x @ v) * v
        return x / np.linalg.norm(x)

    h1 = perp(h) if wrist == 'ur_like' else _unit(rng)
    h5 = perp(h) if wrist == 'ur_like' else _unit(rng)
    h6 = perp(h5) if wrist == 'ur_like' else _unit(rng)
    tilt = [near / scale * _unit(rng) for _ in range(2)]
    h3 = h * rng.choice([-1.0, 1.0]) + tilt[0]
    h4 = h * rng.choice([-1.0, 1.0]) + tilt[1]
    axes = [h1, h, h3 / np.linalg.norm(h3), h4 / np.linalg.norm(h4), h5, h6]
    points = [scale * rng.normal(size=3) for _ in range(5)]
    if variant == '56_intersecting':
        points.append(points[4] + scale * rng.normal() * h5 + near * _unit(rng))
    else:
        points.append(
            points[4] + scale * rng.uniform(0.2, 1.0) * perp(h5) + scale * rng.normal() * h5
        )
    home = homogeneous(
        rodrigues(_unit(rng), rng.uniform(-np.pi, np.pi)), points[5] + scale * rng.normal(size=3)
    )
    chain = Chain(np.array(axes), np.array(points), home)
    return chain


@st.composite
def three_parallel_cases(draw):
    """
    Return a :class:`Case` on a UR-family arm.

    FK of a random configuration, home, a wrist-singular pose (axis 6 ∥ h), or far.
    """
    chain, scale, notes = draw(three_parallel_6r_chains())
    kind = draw(st.sampled_from(('random', 'random', 'wrist_singular', 'home', 'far')))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    q = rng.uniform(-np.pi, np.pi, 6)
    if kind == 'home':
        q = np.zeros(6)
    elif kind == 'far':
        return Case(chain, _far(chain, rng, chain.fk), kind, None, scale, notes)
    elif kind == 'wrist_singular':
        # θ5 turning axis 6 (as moved by joint 5 alone, at q5 = 0 ⟂ h5 on ur_like wrists) onto ±h
        h, h5, h6 = chain.axes[1], chain.axes[4], chain.axes[5]
        if notes['wrist'] != 'ur_like':
            kind = 'random'
        else:
            q[4] = float(np.arctan2(np.cross(h6, h) @ h5, h6 @ h)) + rng.choice([0.0, np.pi])
    return Case(chain, chain.fk(q), kind, q, scale, dict(notes, eps=None))


def position_jacobian_det(chain, q):
    """
    Det of the 3×3 position Jacobian of the first three joints at q (M, n).

    Tool point: home point, or w for 6R.
    """
    J, _ = jacobian_and_pose(chain, q)
    return np.linalg.det(J[:, :3, :3])


def _position_point_jacobian(chain, q, point):
    """
    Return the 3×3 Jacobian of the point carried by joints 1–3 at ``q`` (3,).

    ``point`` is given in the joint-3 link, at home.
    """
    from ik_core.model.chain import Chain as _Chain

    sub = _Chain(chain.axes[:3], chain.points[:3], homogeneous(np.eye(3), point))
    J, pose = jacobian_and_pose(sub, np.asarray(q[:3], dtype=float)[None])
    return J[0, :3], pose[0, :3, 3]


def singular_configuration(chain, rng, point):
    """
    Return a configuration of joints 1–3 (q1 random) where the Jacobian of ``point`` is singular.

    Or None.

    Scans q3 (then q2) on a grid for a sign change of the determinant and
    bisects it to rounding.  The determinant does not depend on q1.
    """
    from ik_core.model.chain import Chain as _Chain

    sub = _Chain(chain.axes[:3], chain.points[:3], homogeneous(np.eye(3), point))
    q1, q2 = rng.uniform(-np.pi, np.pi, 2)
    grid = np.linspace(-np.pi, np.pi, 181)
    for which in (2, 1):
        Q = np.tile([q1, q2, rng.uniform(-np.pi, np.pi)], (grid.size, 1))
        Q[:, which] = grid
        det = position_jacobian_det(sub, Q)
        change = np.flatnonzero(np.sign(det[:-1]) * np.sign(det[1:]) < 0)
        if change.size == 0:
            continue
        k = int(rng.choice(change))
        lo, hi = Q[k].copy(), Q[k + 1].copy()
        f_lo = position_jacobian_det(sub, lo[None])[0]
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            f_mid = position_jacobian_det(sub, mid[None])[0]
            if f_mid == 0.0:
                lo = hi = mid
                break
            if np.sign(f_mid) == np.sign(f_lo):
                lo, f_lo = mid, f_mid
            else:
                hi = mid
        return 0.5 * (lo + hi)
    return None


def wrist_point(chain):
    """
    Return the point whose position the first three joints decide.

    The tool point (3R) or the wrist centre w (6R).
    """
    return chain.home[:3, 3] if chain.n == 3 else chain.points[3]


@st.composite
def cases(draw, chains, kinds):
    """Return a :class:`Case`: a chain from ``chains`` and a target of a kind from ``kinds``."""
    chain, scale, notes = draw(chains)
    kind = draw(st.sampled_from(kinds))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    eps_exp = draw(st.integers(3, 9))  # 1e-3 .. 1e-9
    n = chain.n
    q = rng.uniform(-np.pi, np.pi, n)
    notes = dict(notes, eps=10.0**-eps_exp)
    fk = (lambda q_: chain.fk_position(q_)) if n == 3 else chain.fk
    if kind == 'home':
        q = np.zeros(n)
    elif kind in ('double_root', 'near_double_root', 'outside'):
        q_sing = singular_configuration(chain, rng, wrist_point(chain))
        if q_sing is None:
            kind = 'random'
        else:
            q[:3] = q_sing
            if kind != 'double_root':
                J, _ = _position_point_jacobian(chain, q, wrist_point(chain))
                U, S, Vt = np.linalg.svd(J)
                notes['sigma_min'] = float(S[-1])
                if kind == 'near_double_root':
                    q[:3] = q[:3] + 10.0**-eps_exp * Vt[-1] * rng.choice([-1.0, 1.0])
                else:
                    target = fk(q)
                    shift = 10.0**-eps_exp * chain.scale * U[:, -1] * rng.choice([-1.0, 1.0])
                    if n == 3:
                        target = target + shift
                    else:
                        target = target.copy()
                        target[:3, 3] += shift
                    return Case(chain, target, kind, None, scale, notes)
    elif kind == 'wrist_singular':
        # aligned wrists: axes 4 and 6 line up; random wrists: an ordinary configuration
        q[4] = 0.0
    elif kind == 'on_axis1':
        s = rng.uniform(-1.0, 1.0) * chain.scale
        return Case(chain, chain.points[0] + s * chain.axes[0], kind, None, scale, notes)
    elif kind == 'far':
        return Case(chain, _far(chain, rng, fk), kind, None, scale, notes)
    return Case(chain, fk(q), kind, q, scale, notes)


def _far(chain, rng, fk):
    target = fk(np.zeros(chain.n))
    shift = 10.0 * (chain.scale + np.max(np.linalg.norm(chain.points, axis=1)) + 1.0) * _unit(rng)
    if chain.n == 3:
        return target + shift
    target = target.copy()
    target[:3, 3] += shift
    return target


def wrapped_diff(a, b):
    """Per-joint a - b wrapped to (-π, π]."""
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    return (d + np.pi) % (2 * np.pi) - np.pi


def branch_matches(q_branch, flags, q_gen, tol):
    """
    Return a branch is the generating configuration within ``tol`` rad.

    Ignoring joints flagged free.

    A singular wrist (``wrist_singular``: axes 4 and 6 in line) determines only
    q4 ± q6, so joint 6 is not compared there either (FK has checked the pose).
    """
    n = len(q_gen)
    skip = {i for i in range(n) if f'joint{i + 1}_free' in flags}
    if 'wrist_singular' in flags:
        skip |= {3, 5}
    keep = [i for i in range(n) if i not in skip]
    tol = np.broadcast_to(np.asarray(tol, dtype=float), (n,))[keep]  # one bound, or one per joint
    return bool(
        np.all(np.abs(wrapped_diff(np.asarray(q_branch)[keep], np.asarray(q_gen)[keep])) <= tol)
    )


def wrist_sigma(chain, q):
    """
    Smallest singular value of the wrist's angular Jacobian (axes 4, 5, 6 as placed at q).

    0 at a wrist singularity.

    A position branch off by δ rad (a tangent of joints 1–3) turns R123 by ~δ, which moves the
    wrist angles by up to δ / wrist_sigma.
    """
    J, _ = jacobian_and_pose(chain, np.asarray(q, dtype=float)[None])
    return float(np.linalg.svd(J[0, 3:, 3:], compute_uv=False)[-1])


def fk_error(chain, q, target):
    """
    Independent FK check of branches q (k, n).

    Position error (m) and, for poses, rotation error (rad).
    """
    T = chain.fk(np.atleast_2d(q))
    if target.shape == (3,):
        return np.linalg.norm(T[:, :3, 3] - target, axis=1), np.zeros(len(T))
    dp = np.linalg.norm(T[:, :3, 3] - target[:3, 3], axis=1)
    Rerr = np.einsum('ji,njk->nik', target[:3, :3], T[:, :3, :3])
    ang = np.arccos(np.clip((np.trace(Rerr, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0))
    return dp, ang


def math_isclose_sets(qa, qb, tol):
    """Each branch of one set is within tol (wrap-aware, per joint) of a branch of the other."""
    qa, qb = np.atleast_2d(qa), np.atleast_2d(qb)
    if len(qa) != len(qb):
        return False
    return all(any(np.all(np.abs(wrapped_diff(x, y)) <= tol) for y in qb) for x in qa) and all(
        any(np.all(np.abs(wrapped_diff(x, y)) <= tol) for y in qa) for x in qb
    )


__all__ = [
    'Case',
    'SOLVER_NAMES',
    'TARGET_KINDS_3R',
    'TARGET_KINDS_6R',
    'branch_matches',
    'cases',
    'dh_3r_chains',
    'fk_error',
    'math_isclose_sets',
    'math',
    'singular_configuration',
    'three_parallel_6r_chains',
    'three_parallel_cases',
    'wrist_6r_chains',
    'wrapped_diff',
]


def conditioning(case):
    """
    How well the generating configuration is determined by the target.

    ``(sigma, fold)``, relative to the robot's size.

    UR-family arms (no wrist centre): ``sigma`` are the largest and the two smallest singular
    values of the full 6×6 Jacobian at ``q_gen`` (position rows divided by the size), and ``fold``
    is 0.

    ``sigma``: the singular values of the position Jacobian of joints 1–3 at
    ``q_gen`` (for 6R, of the wrist centre).  ``fold``: at a singular
    configuration, how fast the smallest singular value grows along the
    singular direction (per rad); a simple fold (an elbow stretched or
    folded) has ``fold`` of order 1, a nearly degenerate chain (two axes
    almost coincident) has a flat singular set and ``fold`` ≈ 0 — there a
    branch within the FK tolerance may lie far from ``q_gen`` in angle.
    """
    if case.notes.get('family') == 'three_parallel':
        J, _ = jacobian_and_pose(case.chain, np.asarray(case.q_gen, dtype=float)[None])
        J = J[0].copy()
        J[:3] /= case.chain.scale
        S = np.linalg.svd(J, compute_uv=False)
        return S[[0, -2, -1]], 0.0
    point = wrist_point(case.chain)
    J, _ = _position_point_jacobian(case.chain, case.q_gen, point)
    U, S, Vt = np.linalg.svd(J)
    h = 1e-3
    grow = []
    for sgn in (-1.0, 1.0):
        q = np.array(case.q_gen, dtype=float)
        q[:3] += sgn * h * Vt[-1]
        grow.append(
            np.linalg.svd(_position_point_jacobian(case.chain, q, point)[0], compute_uv=False)[-1]
        )
    return S / case.chain.scale, (min(grow) - S[-1]) / (h * case.chain.scale)
