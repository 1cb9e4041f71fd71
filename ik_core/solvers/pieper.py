"""Solver ``pieper``: Pieper's ordered elimination (seed 000) for 3R position IK.

6R arms with a spherical wrist are solved by seed 002's decoupling (the wrist
centre by this quartic, the wrist by :mod:`.spherical_wrist`).

Convention: **standard D–H**, ``ⁱ⁻¹Tᵢ = Rz(θᵢ) Tz(dᵢ) Tx(aᵢ) Rx(αᵢ)``.  Any
chain (URDF, modified D–H) is first given standard D–H frames by
:func:`ik_core.model.dh.standard_dh_from_chain`, whose last frame's origin
is the tool point, so the target is ``O₃`` expressed in D–H frame 0.

The elimination (seed 000, "Ordered elimination of joint variables"):

* ``u(θ3) = [a2, 0, d2] + Rx(α2)[a3 c3, a3 s3, d3]``  (every θ3 term);
  ``F1 = u_x = a2 + a3 c3``, ``F2 = -u_y = s_α2 d3 - c_α2 a3 s3``,
  ``u_z = d2 + s_α2 a3 s3 + c_α2 d3`` (the lecture's ``C`` when c_α1 = 0).
* Remove θ1 with its invariants: shifted ``z = z_e - d1``,
  ``R = ρ² + z² = x² + y² + z²``.  Then (derived here in general, the
  lecture's robot has ``c_α1 = 0``)::

      R = 2 a1 (F1 c2 + F2 s2) + F3,          F3 = a1² + |u|²
      z = s_α1 (F1 s2 - F2 c2) + F4,          F4 = c_α1 u_z

* ``E = (R - F3)/(2 a1) = F1 c2 + F2 s2`` and
  ``z_m = (z - F4)/s_α1 = F1 s2 - F2 c2``; squaring and adding removes θ2:
  ``E² + z_m² = F1² + F2²`` — a conic in ``(c3, s3)`` because every term
  is affine in ``c3, s3``:
  ``A c² + 2A_xy c s + A_yy s² + 2B_x c + 2B_y s + C0 = 0``.
* ``t = tan(θ3/2)`` turns it into the quartic ``b4 t⁴ + … + b0 = 0``
  (reported scaled so that ``b4 > 0``); ``θ3 = π`` (``t = ∞``) is checked
  separately: it is a root exactly when ``b4 = 0``.  Real roots come from
  :func:`ik_core.numerics.quartic_real_roots` and are polished on the
  trigonometric closure itself (Newton in θ3, well conditioned near π).
* Back-substitution by oriented angles:
  ``θ2 = atan2(z_m, E) - atan2(-F2, F1)`` and
  ``θ1 = atan2(y, x) - atan2(C, a1 + E)`` with ``C = c_α1 z_m - s_α1 u_z``
  (the y-coordinate before joint 1 turns; the lecture's ``C = u_z``).

Degenerate cases, each with its own path:

* ``a1 = 0`` (axes 1 and 2 intersect): ``E`` is undefined →
  ``UnsupportedChain`` pointing at ``paden_kahan``.
* ``s_α1 = 0`` (axes 1 ∥ 2): the height equation loses θ2 and reads
  ``z = c_α1 u_z(θ3)``, linear in ``s3``: solved directly for θ3 (two
  roots ``asin``, ``π - asin``), then ``E = F1 c2 + F2 s2`` for θ2 (two
  roots ``atan2(F2, F1) ± acos(E/√(F1²+F2²))``).  If also ``s_α2 a3 = 0``
  the height never changes: ``UnsupportedChain`` (planar position workspace).
* ill-conditioned D–H data (``|a1|`` or ``|sin α1|`` below ``CONDITION_RATIO``
  of the size, or D–H offsets beyond ``size / CONDITION_RATIO`` — axes 2 and 3
  nearly parallel put the common normal's feet far out): ``UnsupportedChain``,
  and the chain is solved on its idealized family, then refined.
* tool point on axis 3 (``a3 = 0`` with the tool frame built as above):
  θ3 does not move the tool → ``UnsupportedChain``.
* ``F1² + F2² = 0`` at a root (the point ``u`` is on axis 2): θ2 is not
  identifiable; the branch returns q2 = 0 as representative, flagged
  ``joint2_free``.
* target on the joint-1 axis (``ρ = 0``): every θ1 works; q1 = 0 is returned
  as the representative, flagged ``joint1_free``.
* closure identically zero (every θ3 works, a measure-zero set of targets):
  q3 = 0 representative, flagged ``joint3_free``.
* unreachable target: no real root → zero branches, with the reason.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..branches import Candidates, joint_free_flag
from ..geometry import transform_inverse
from ..model.dh import standard_dh_from_chain
from ..model.families import SPHERICAL_WRIST, classify_chain
from ..numerics import quartic_real_roots
from .pieper_single import DOUBLE_ROOT_SPLIT, FLAT_CLOSURE, NEAR_PI_LEAD, NEAR_REAL_PAIR, NO_REAL_THETA3
from .spherical_wrist import position_subchain, wrist_center_targets, wrist_candidates

# Pieper's elimination needs |a1| and |sin α1| (when not 0) at least this large relative to the robot's size
# (a chain closer to a1 = 0 or α1 = 0 is solved on its idealized geometry and refined, see ik_core.solvers)
CONDITION_RATIO = 1e-3
# a model miss (relative) below this is rounding, already the ε of the coefficients: exact chains keep their near-real test
MODEL_MISS_ROUNDING = 1e-13
# the configurations at which pieper_model measures how far its D–H model is from the chain (fixed: deterministic)
_PROBE_Q = np.array([[0.0, 0.0, 0.0], [0.7, -1.9, 2.6], [-2.3, 1.1, -0.4], [2.9, 2.2, 1.3]])
# how far past |cos| = 1 the reduced problem (axes 1 ∥ 2) still takes the clamped θ2 as a candidate
REDUCED_SLACK = 1e-6



@dataclass(frozen=True)
class PieperModel:
    """Per-chain constants of the elimination, precomputed once.

    Affine functions of ``(c3, s3)`` are stored as coefficient vectors
    ``[k_c, k_s, k_1]``.
    """

    a1: float
    s_alpha1: float
    c_alpha1: float
    d1: float
    F1: np.ndarray
    F2: np.ndarray
    uz: np.ndarray
    F3: np.ndarray
    F4: np.ndarray
    base_inv: np.ndarray
    theta_offset: np.ndarray
    parallel_12: bool
    length_tol: float
    model_miss: float = 0.0  # how far the model's tool point is from the chain's, relative to the size; 0 at rounding level
    # the sizes of F3's and u_z's constant terms before their terms cancel (d2² + d3² against 2 d2 c_α2 d3 when the D–H
    # frames lie far out along nearly parallel axes 2, 3): their rounding is ε times these, not ε times F3, u_z
    F3_gross: float = 0.0
    uz_gross: float = 0.0


def pieper_model(chain):
    """``(PieperModel, StandardDH)``: the constants of the elimination for a 3R chain."""
    dh = standard_dh_from_chain(chain)
    a1, a2, a3 = dh.a
    d1, d2, d3 = dh.d
    sa1, ca1 = np.sin(dh.alpha[0]), np.cos(dh.alpha[0])
    sa2, ca2 = np.sin(dh.alpha[1]), np.cos(dh.alpha[1])
    # the model is the chain only to rounding when the chain is exact; within the structure tests (axes 1e-9 rad from
    # parallel are taken as parallel, twists below 1e-12 snapped to 0) it may miss by more, measured here once
    miss = max(float(np.linalg.norm(dh.fk(q)[:3, 3] - chain.fk_position(q))) for q in _PROBE_Q) / chain.scale
    snapped = sum(abs(v) for v in (sa1, ca1, sa2, ca2) if abs(v) < 1e-12)
    # exact zeros for exactly degenerate twists (sin(pi) is 1.2e-16, not 0)
    sa1 = 0.0 if abs(sa1) < 1e-12 else sa1
    ca1 = 0.0 if abs(ca1) < 1e-12 else ca1
    sa2 = 0.0 if abs(sa2) < 1e-12 else sa2
    ca2 = 0.0 if abs(ca2) < 1e-12 else ca2
    F1 = np.array([a3, 0.0, a2])
    F2 = np.array([0.0, -ca2 * a3, sa2 * d3])
    uz = np.array([0.0, sa2 * a3, d2 + ca2 * d3])
    u_sq = np.array([2 * a2 * a3, 2 * d2 * sa2 * a3, a2**2 + d2**2 + a3**2 + d3**2 + 2 * d2 * ca2 * d3])
    F3 = u_sq + np.array([0.0, 0.0, a1**2])
    F4 = ca1 * uz
    return PieperModel(
        a1=a1,
        s_alpha1=sa1,
        c_alpha1=ca1,
        d1=d1,
        F1=F1,
        F2=F2,
        uz=uz,
        F3=F3,
        F4=F4,
        base_inv=transform_inverse(dh.base),
        theta_offset=dh.theta_offset.copy(),
        parallel_12=abs(sa1) < 1e-12,
        length_tol=1e-9 * chain.scale,
        model_miss=miss + snapped if miss + snapped > MODEL_MISS_ROUNDING else 0.0,
        F3_gross=float(a2**2 + d2**2 + a3**2 + d3**2 + 2 * abs(d2 * ca2 * d3) + a1**2),
        uz_gross=float(abs(d2) + abs(ca2 * d3)),
    ), dh


def _affine(v, c, s):
    """Evaluate affine coefficient vector(s) ``v`` (..., 3) at (c, s)."""
    return v[..., 0] * c + v[..., 1] * s + v[..., 2]


def target_invariants(model: PieperModel, points):
    """``(x, y, z, R)`` in D–H frame 0: z shifted by d1, ``R = x² + y² + z²``."""
    p = points @ model.base_inv[:3, :3].T + model.base_inv[:3, 3]
    x, y, z = p[:, 0], p[:, 1], p[:, 2] - model.d1
    return x, y, z, x * x + y * y + z * z


def closure_conic(model: PieperModel, R, z):
    """The closure ``E² + z_m² - F1² - F2²`` as a symmetric 3×3 form in ``[c3, s3, 1]``.

    Returns ``Q`` (N, 3, 3); the conic coefficients of seed 000 are
    ``A = Q00, 2A_xy = 2Q01, A_yy = Q11, 2B_x = 2Q02, 2B_y = 2Q12, C0 = Q22``.
    """
    N = R.shape[0]
    E = np.tile(-model.F3 / (2.0 * model.a1), (N, 1))
    E[:, 2] += R / (2.0 * model.a1)
    Zm = np.tile(-model.F4 / model.s_alpha1, (N, 1))
    Zm[:, 2] += z / model.s_alpha1
    Q = E[:, :, None] * E[:, None, :] + Zm[:, :, None] * Zm[:, None, :]
    Q -= np.outer(model.F1, model.F1) + np.outer(model.F2, model.F2)
    return Q


def conic_coefficients(Q):
    """Seed 000's conic ``(A, 2A_xy, A_yy, 2B_x, 2B_y, C0)`` from the form ``Q``."""
    return np.stack([Q[:, 0, 0], 2 * Q[:, 0, 1], Q[:, 1, 1], 2 * Q[:, 0, 2], 2 * Q[:, 1, 2], Q[:, 2, 2]], axis=1)


def closure_quartic(Q):
    """Quartic in ``t = tan(θ3/2)`` (descending, (N, 5)) equal to ``(1+t²)² · conic``."""
    # t = tan(θ/2) maps [t², t, 1] to (1 + t²)·[c, s, 1] = M [t², t, 1], M = [[-1, 0, 1], [0, 2, 0], [1, 0, 1]]:
    # the coefficients of Mᵀ Q M, written out (A B C D E F = Q00 Q01 Q11 Q02 Q12 Q22)
    A, B, C, D, E, F = Q[:, 0, 0], Q[:, 0, 1], Q[:, 1, 1], Q[:, 0, 2], Q[:, 1, 2], Q[:, 2, 2]
    out = np.empty((Q.shape[0], 5))
    AF = A + F
    out[:, 0] = AF - 2.0 * D
    out[:, 1] = 4.0 * (E - B)
    out[:, 2] = 4.0 * C + 2.0 * (F - A)
    out[:, 3] = 4.0 * (B + E)
    out[:, 4] = AF + 2.0 * D
    return out


def scaled_quartic(b):
    """The quartic as the seed reports it: sign chosen so that the t⁴ coefficient is positive."""
    b = np.atleast_2d(b)
    sign = np.where(b[:, :1] < 0, -1.0, 1.0)
    return b * sign


def _conic_value(coef, th):
    """g(θ), g'(θ), g''(θ) of the closure along the unit circle; ``th`` (N, K).

    With ``(A, B, C, D, E, F) = (Q00, Q01, Q11, Q02, Q12, Q22)``::

        g   = A c² + 2B cs + C s² + 2D c + 2E s + F
        g'  = 2[(C - A) cs + B (c² - s²) - D s + E c]
        g'' = 2[(C - A)(c² - s²) - 4B cs - D c - E s]
    """
    A, B, C, D, E, F = coef
    c, s = np.cos(th), np.sin(th)
    cs, c2s2 = c * s, c * c - s * s
    g = A * c * c + 2.0 * B * cs + C * s * s + 2.0 * D * c + 2.0 * E * s + F
    dg = 2.0 * ((C - A) * cs + B * c2s2 - D * s + E * c)
    ddg = 2.0 * ((C - A) * c2s2 - 4.0 * B * cs - D * c - E * s)
    return g, dg, ddg


def closure_rounding(model: PieperModel, R, z, magnitude):
    """Absolute rounding error of the closure's coefficients (per target), from the sizes before cancellation.

    The conic is ``E² + z_m² - F1² - F2²`` with ``E = (R - F3)/(2 a1)`` and ``z_m = (z - F4)/sin α1``
    (seed 000); ``magnitude`` bounds its terms' squares, so their products round by ``ε·magnitude``.  E and
    z_m themselves are differences: they carry ``ε (R + F3_gross)/(2|a1|)`` and ``ε (|z| + u_z gross)/|sin α1|``,
    times ``2√magnitude`` in the squares.  On ordinary arms this is ε·magnitude again; where the D–H frames
    lie far out (axes 2, 3 within 1e-3 rad of parallel: d2 ≈ −d3 ≈ 400 m on a 0.24 m arm) it dominates —
    a tangent branch pair then splits into ±3e-5 i, not ±1e-8 i, and must still be kept.
    """
    eps = np.finfo(float).eps
    dE = eps * (np.abs(R) + model.F3_gross) / (2.0 * abs(model.a1))
    dz = eps * (np.abs(z) + model.uz_gross) / abs(model.s_alpha1)
    return eps * magnitude + 2.0 * np.sqrt(magnitude) * (dE + dz)


def polish_theta3(Q, th, iterations=4, converged=0.0):
    """Refine θ3 candidates on the closure ``g(θ) = 0`` itself.

    Newton on ``g`` (simple roots), each step kept only where it lowers
    ``|g|``, until ``|g| ≤ converged``; then, only for the candidates still
    above that, Newton on ``g'`` (a double root is a tangent point, where
    ``g`` and ``g'`` vanish together and Newton on ``g`` alone is slow),
    keeping whichever of the two ends lower.  Each step works on the
    candidates still unconverged only (a candidate whose step was refused
    would be refused again: it stops too), so a batch pays for its few hard
    roots only.  NaN entries (no candidate) are returned as they are.
    """
    Qc = np.stack([Q[:, 0, 0], Q[:, 0, 1], Q[:, 1, 1], Q[:, 0, 2], Q[:, 1, 2], Q[:, 2, 2]], axis=1)  # (N, 6): A B C D E F
    rows = np.broadcast_to(np.arange(th.shape[0])[:, None], th.shape)
    conv = np.broadcast_to(np.asarray(converged, dtype=float).reshape(-1, 1), th.shape)

    def newton(start, use_derivative, only=None):
        cur = start.copy()
        flat_cur = cur.ravel()
        active = np.arange(cur.size) if only is None else only  # flat indices still to improve
        g, dg, ddg = _conic_value(tuple(Qc[rows.ravel()[active]].T), flat_cur[active])
        g_abs = np.full(cur.shape, np.inf)
        flat_g = g_abs.ravel()
        flat_g[active] = np.abs(g)
        keep = flat_g[active] > conv.ravel()[active]
        num, den = ((dg, ddg) if use_derivative else (g, dg))
        active, num, den = active[keep], num[keep], den[keep]
        for _ in range(iterations):
            if active.size == 0:
                break
            coef = tuple(Qc[rows.ravel()[active]].T)
            with np.errstate(divide="ignore", invalid="ignore"):
                new = flat_cur[active] - np.where(den != 0.0, num / den, 0.0)
            new = new - (2.0 * np.pi) * np.round(new / (2.0 * np.pi))  # an angle: a step on a flat closure can be huge
            g_n, dg_n, ddg_n = _conic_value(coef, new)
            better = np.abs(g_n) < flat_g[active]
            idx = active[better]
            flat_cur[idx] = new[better]
            flat_g[idx] = np.abs(g_n[better])
            keep = better & (np.abs(g_n) > conv.ravel()[active])
            active = active[keep]
            num, den = ((dg_n, ddg_n) if use_derivative else (g_n, dg_n))
            num, den = num[keep], den[keep]
        return cur, g_abs

    finite = np.flatnonzero(np.isfinite(th.ravel()))  # NaN slots (no candidate) stay NaN, unpolished
    best, g_best = newton(th, False, finite)
    hard = finite[g_best.ravel()[finite] > conv.ravel()[finite]]
    if hard.size:
        alt, g_alt = newton(th, True, hard)
        take = g_alt < g_best
        best = np.where(take, alt, best)
    return best


class PieperSolver:
    """Pieper's ordered elimination for 3R position IK (seed 000)."""

    name = "pieper"

    def target_kind(self, chain):
        return "pose" if chain.n == 6 else "point"

    def support(self, chain):
        if chain.n == 6:
            fam = classify_chain(chain)
            if fam.name != SPHERICAL_WRIST:
                return f"pieper solves 3R position IK and 6R arms with a spherical wrist; {fam.reason}"
            reason = self.support(self._wrist_subchain(chain, fam))
            return None if reason is None else f"spherical wrist, but for the first three joints: {reason}"
        if chain.n != 3:
            return f"pieper solves 3-joint position IK and 6R arms with a spherical wrist; this chain has {chain.n} joints"
        model, dh = self._model(chain)
        tol = model.length_tol
        if abs(model.a1) < tol:
            if model.parallel_12:
                return "axes 1 and 2 coincide: the chain is degenerate"
            return f"axes 1 and 2 intersect (a1 = {model.a1:.3g} m): E = (R - F3)/(2 a1) is undefined; paden_kahan applies"
        # the elimination divides by a1 and by sin α1: the closure's coefficients then carry (size/a1)² and
        # 1/sin²α1 times the rounding error (E² and z_m² cancel down to the conic); below CONDITION_RATIO the
        # branches would fail the FK check, so the chain goes to its idealized family instead (then refined)
        if abs(model.a1) < CONDITION_RATIO * chain.scale:
            return (f"axes 1 and 2 nearly intersect (a1 = {model.a1:.3g} m, {abs(model.a1) / chain.scale:.2g} of the robot's size, below "
                    f"{CONDITION_RATIO:g}): E = (R - F3)/(2 a1) is ill-conditioned; paden_kahan applies to the idealized chain")
        if not model.parallel_12 and abs(model.s_alpha1) < CONDITION_RATIO:
            return (f"axes 1 and 2 are nearly parallel (sin α1 = {model.s_alpha1:.3g}, below {CONDITION_RATIO:g}): z_m = (z - F4)/sin α1 is "
                    "ill-conditioned; the idealized chain (axes 1 and 2 parallel) is solved instead")
        # the D–H frames sit on the common normals; between nearly parallel axes (sin α2 ≪ 1) its feet lie ~size/sin α2
        # out along the axes: d2, d3 ~ 1e6 m on a 1 m arm at sin α2 = 8e-7, and F3 = |u|² + a1² (terms d², cancelling
        # down to size²) keeps only ε·(d/size)² of the precision (branches 2e-4 m off); below size/CONDITION_RATIO the
        # loss is at most ε·1e6 — the same bound as for a1 and sin α1 above.  Such chains go to the idealized family.
        lever = float(max(np.max(np.abs(dh.d[:3])), np.max(np.abs(dh.a[:3]))))
        if lever > chain.scale / CONDITION_RATIO:
            sin23 = float(np.linalg.norm(np.cross(chain.axes[1], chain.axes[2])))
            return (f"the D–H frames lie {lever:.3g} m out along the axes ({lever / chain.scale:.3g} times the robot's size, above "
                    f"1/{CONDITION_RATIO:g}; axes 2 and 3 at sin α2 = {sin23:.3g}): the elimination would cancel that squared of the precision; "
                    "the idealized chain is solved instead")
        if abs(dh.a[2]) < tol:
            return "the tool point lies on axis 3: joint 3 does not move it, so 3R position IK is underdetermined"
        if model.parallel_12 and abs(model.uz[1]) < tol:
            return "axes 1 and 2 are parallel and the height of the tool never changes: the position workspace is planar"
        return None

    def model_deviation(self, chain):
        """How far the D–H model of the (position) chain misses it, relative to the size (0 at rounding level)."""
        if chain.n == 6:
            return self.model_deviation(self._wrist_subchain(chain, classify_chain(chain)))
        return self._model(chain)[0].model_miss

    def solve_single(self, chain, point, tolerance, respect_limits):
        """One 3R point target by the scalar fast path, or None to take the general path."""
        if chain.n != 3:
            return None
        cache = chain.solver_cache
        if "pieper_single" not in cache:
            from .pieper_single import SingleTarget

            cache["pieper_single"] = SingleTarget(chain, self._model(chain)[0])
        return cache["pieper_single"].solve(point.tolist(), tolerance, respect_limits, chain.joint_names)

    def _wrist_subchain(self, chain, fam):
        cache = chain.solver_cache
        if "pieper_wrist_subchain" not in cache:
            cache["pieper_wrist_subchain"] = position_subchain(chain, fam.wrist_center)
        return cache["pieper_wrist_subchain"]

    def _model(self, chain):
        cache = chain.solver_cache
        if "pieper" not in cache:
            cache["pieper"] = pieper_model(chain)
        return cache["pieper"]

    # ---------------------------------------------------------------- θ3
    def theta3_candidates(self, model, R, z):
        """θ3 candidates (N, 4) NaN-padded, per-target flags and reasons."""
        N = R.shape[0]
        flags = np.zeros((N, 4), dtype=np.int64)
        if model.parallel_12:
            return self._theta3_parallel(model, z, flags)
        Q = closure_conic(model, R, z)
        b = closure_quartic(Q)
        # the size the coefficients have before cancellation: |E|² + |z_m|² + |F1|² + |F2|² ~ L²
        magnitude = 4.0 * (np.sum(model.F1**2) + np.sum(model.F2**2) + (R**2 + np.sum(model.F3**2)) / (2 * model.a1) ** 2)
        magnitude = magnitude + (z**2 + np.sum(model.F4**2)) / model.s_alpha1**2
        roots, degree = quartic_real_roots(b, imag_tol=NEAR_REAL_PAIR, zero_scale=magnitude, polish=False, half_angle=True)  # polished on the closure below
        # a double root splits into a complex pair of imaginary part ~ √(error of the coefficients / their size); where they
        # cancel far below their magnitude (axes 2 and 3 nearly coincident) that exceeds the default near-real test
        # and a tangent branch would be dropped: keep such pairs as candidates (the FK check still judges them).  The
        # error is rounding (ε·magnitude) plus the model's: a D–H model missing the chain by model_miss of the size
        # (axes within 1e-9 rad taken as parallel) moves the closure by up to model_miss·magnitude — a target on the
        # boundary of the true chain's workspace may lie that far outside the model's (a tangent branch of a 0.1 m arm
        # with axes 2, 3 1e-11 rad from parallel split into t = ±2.3e-6 i and was lost); exact chains: ε alone
        coef_err = closure_rounding(model, R, z, magnitude) + model.model_miss * magnitude
        imag_tol = DOUBLE_ROOT_SPLIT * np.sqrt(coef_err / np.maximum(np.max(np.abs(b), axis=1), 1e-300))
        for i in np.flatnonzero(imag_tol > NEAR_REAL_PAIR).tolist():
            r, dg = quartic_real_roots(b[i : i + 1], imag_tol=float(imag_tol[i]), zero_scale=magnitude[i : i + 1], polish=False,
                                       half_angle=True)
            roots[i], degree[i] = r[0], dg[0]
        # a closure within FLAT_CLOSURE times its own error of zero is zero: axes 2, 3 coinciding to 1e-12 (not exactly)
        # leave coefficients of rounding size, whose roots are noise; as for exactly coincident axes, joint 3 is free
        flat = np.max(np.abs(b), axis=1) <= FLAT_CLOSURE * coef_err
        if np.any(flat):
            degree = np.where(flat, -1, degree)
            roots[flat] = np.nan
        th = 2.0 * np.arctan(roots)
        # t = ∞ ⇔ θ3 = π: a root exactly when the t⁴ coefficient vanishes (degree < 4).  When it nearly
        # vanishes, a root near θ3 = π is a huge t, and a double one there (a tangent at θ3 ≈ π) may split
        # into a huge imaginary pair and be lost: θ3 = π is then a candidate too, polished on the closure
        # below and judged by FK like every other
        lead = np.abs(b[:, 0]) / np.maximum(np.max(np.abs(b), axis=1), 1e-300)
        at_pi = ((degree >= 0) & (degree < 4)) | ((degree == 4) & (lead <= NEAR_PI_LEAD)
                                                  & ~np.any(np.abs(th) > np.pi - 1e-3, axis=1) & np.any(np.isnan(th), axis=1))
        if np.any(at_pi):
            slot = np.argmax(np.isnan(th), axis=1)
            th[at_pi, slot[at_pi]] = np.pi
        zero = degree < 0
        th = polish_theta3(Q, th, converged=1e-15 * magnitude)
        if np.any(zero):  # after the polish: the representative is not moved along a (nearly) zero closure
            th[zero] = np.nan
            th[zero, 0] = model.theta_offset[2]  # q3 = 0
            flags[zero, 0] |= joint_free_flag(2)
        reasons = ["" if ok else NO_REAL_THETA3 for ok in np.any(np.isfinite(th), axis=1).tolist()]
        return th, flags, reasons

    def _theta3_parallel(self, model, z, flags):
        """Axes 1 ∥ 2: ``z = c_α1 u_z(θ3)`` gives s3 directly."""
        s3 = (model.c_alpha1 * z - model.uz[2]) / model.uz[1]  # c_α1² = 1
        N = z.shape[0]
        th = np.full((N, 4), np.nan)
        ok = np.abs(s3) <= 1.0 + 1e-12
        base = np.arcsin(np.clip(s3, -1.0, 1.0))
        th[ok, 0] = th[ok, 2] = base[ok]
        th[ok, 1] = th[ok, 3] = np.pi - base[ok]
        reasons = ["" if ok[i] else f"unreachable: height z = {z[i]:.6g} m needs sin θ3 = {s3[i]:.6g}, outside [-1, 1]" for i in range(N)]
        return th, flags, reasons

    # ---------------------------------------------------------------- all
    def candidates(self, chain, targets):
        if chain.n == 6:
            fam = classify_chain(chain)
            sub = self._wrist_subchain(chain, fam)
            c3 = self.candidates(sub, wrist_center_targets(chain, fam.wrist_center, targets))
            q, flags = wrist_candidates(chain, c3.q, c3.flags, targets)
            return Candidates(q, flags, c3.reasons)
        return self._candidates_3r(chain, targets)

    def _candidates_3r(self, chain, points):
        model, _ = self._model(chain)
        x, y, z, R = target_invariants(model, points)
        th3, flags, reasons = self.theta3_candidates(model, R, z)
        terms = back_substitute(model, x, y, z, R, th3)
        flags |= terms.flags
        if model.parallel_12:
            for i in np.flatnonzero(~np.any(np.isfinite(terms.theta2), axis=1) & np.any(np.isfinite(th3), axis=1)).tolist():
                reasons[i] = "unreachable: no θ2 satisfies E = F1 c2 + F2 s2 for the θ3 that give the target height"
        theta = np.stack([terms.theta1, terms.theta2, th3], axis=-1)
        q = theta - model.theta_offset
        q[~np.all(np.isfinite(theta), axis=-1)] = np.nan
        return Candidates(q, flags, reasons)


@dataclass
class BackSubstitution:
    """The intermediate quantities of seed 000's back-substitution, per candidate (N, K).

    ``angle_target2 = atan2(z_m, E)``, ``angle_coeff2 = atan2(-F2, F1)``,
    ``theta2 = angle_target2 - angle_coeff2``; ``angle_target1 = atan2(y, x)``,
    ``angle_coeff1 = atan2(C, a1 + E)``, ``theta1 = angle_target1 - angle_coeff1``
    (D–H angles, radians; representatives where a joint is free, see ``flags``).
    """

    F1: np.ndarray
    F2: np.ndarray
    F3: np.ndarray
    E: np.ndarray
    z_m: np.ndarray
    C: np.ndarray
    angle_target2: np.ndarray
    angle_coeff2: np.ndarray
    theta2: np.ndarray
    angle_target1: np.ndarray
    angle_coeff1: np.ndarray
    theta1: np.ndarray
    flags: np.ndarray


def back_substitute(model: PieperModel, x, y, z, R, th3) -> BackSubstitution:
    """θ2 then θ1 for every θ3 candidate ``th3`` (N, K) (seed 000, "Backpropagation")."""
    c3, s3 = np.cos(th3), np.sin(th3)
    F1, F2, uz = _affine(model.F1, c3, s3), _affine(model.F2, c3, s3), _affine(model.uz, c3, s3)
    F3 = _affine(model.F3, c3, s3)
    E = (R[:, None] - F3) / (2.0 * model.a1)
    n2 = F1 * F1 + F2 * F2
    tol = model.length_tol
    flags = np.zeros(th3.shape, dtype=np.int64)
    th2_free = n2 <= tol * tol
    flags |= np.where(th2_free, joint_free_flag(1), 0)
    angle_coeff2 = np.arctan2(-F2, F1)
    if model.parallel_12:
        # reduced problem: E = √n2 cos(θ2 - φ), φ = atan2(F2, F1); columns 0,1 take +acos, 2,3 -acos
        with np.errstate(invalid="ignore", divide="ignore"):
            ratio = E / np.sqrt(n2)
        reach = np.abs(ratio) <= 1.0 + REDUCED_SLACK  # clamped just outside: a least-squares candidate (the FK check judges; refinement
        # on a near-parallel chain starts from it when the idealized problem is barely infeasible)
        sign = np.array([1.0, 1.0, -1.0, -1.0])[: th3.shape[1]]
        th2 = np.arctan2(F2, F1) + sign * np.arccos(np.clip(ratio, -1.0, 1.0))
        th2 = np.where(th2_free, model.theta_offset[1], np.where(reach, th2, np.nan))
        zm = F1 * np.sin(th2) - F2 * np.cos(th2)
        angle_target2 = np.arctan2(zm, E)
    else:
        zm = (z[:, None] - model.c_alpha1 * uz) / model.s_alpha1
        angle_target2 = np.arctan2(zm, E)
        th2 = np.where(th2_free, model.theta_offset[1], angle_target2 - angle_coeff2)
    # θ1: (x, y) = Rz(θ1) (a1 + E, C)
    C = model.c_alpha1 * zm - model.s_alpha1 * uz
    th1_free = np.broadcast_to((np.hypot(x, y) <= tol)[:, None], th3.shape)
    angle_target1 = np.broadcast_to(np.arctan2(y, x)[:, None], th3.shape)
    angle_coeff1 = np.arctan2(C, model.a1 + E)
    th1 = np.where(th1_free, model.theta_offset[0], angle_target1 - angle_coeff1)
    flags |= np.where(th1_free, joint_free_flag(0), 0)
    return BackSubstitution(F1, F2, F3, E, zm, C, angle_target2, angle_coeff2, th2, angle_target1, angle_coeff1, th1, flags)
