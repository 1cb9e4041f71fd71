"""
Solver ``pieper``: Pieper's ordered elimination for 3R position IK.

The elimination is the lecture's (*Inverse Kinematics of 3R Robots*), run as a compiled kernel.

6R arms with a spherical wrist are solved by the robotics cheat sheet's decoupling (the wrist
centre by this quartic, the wrist by :mod:`.spherical_wrist`).

Convention: **standard D–H**, ``ⁱ⁻¹Tᵢ = Rz(θᵢ) Tz(dᵢ) Tx(aᵢ) Rx(αᵢ)``.  Any
chain (URDF, modified D–H) is first given standard D–H frames by
:func:`ik_core.model.dh.standard_dh_from_chain`, whose last frame's origin
is the tool point, so the target is ``O₃`` expressed in D–H frame 0.

The elimination (the 3R lecture, "Ordered elimination of joint variables"):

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

Implementation: :func:`pieper_candidates` is the kernel for one target (every case
above); :mod:`ik_core.solvers.registry` runs it, over a batch in a ``prange`` loop.  The chain's
constants are packed once into one float array (``PieperModel.packed``, layout in
the ``_C_*`` indices).  The Python functions ``target_invariants``,
``closure_conic``, ``closure_quartic`` and ``back_substitute`` expose the
kernels' intermediate quantities for tests and pictures.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math

import numpy as np

from .base import FamilySolver
from .spherical_wrist import (
    spherical_wrist_constants,
    spherical_wrist_support,
    wrist_subchain,
)
from ..flags import DOUBLE_ROOT, joint_free_flag
from ..geometry import transform_inverse
from ..geometry.angles import wrap
from ..model.dh import standard_dh_from_chain
from ..numerics import quartic_real_roots_one
from ..numerics.jit import inline_kernel, kernel
from ..reasons import family_reason

# Pieper's elimination needs |a1| and |sin α1| (when not 0) at least this large relative to the
# robot's size (a chain closer to a1 = 0 or α1 = 0 is solved on its idealized geometry and refined,
# see ik_core.solvers)
CONDITION_RATIO = 1e-3
# a model miss (relative) below this is rounding, already the ε of the coefficients: exact chains
# keep their near-real test
MODEL_MISS_ROUNDING = 1e-13
# the configurations at which pieper_model measures how far its D–H model is from the chain (fixed:
# deterministic)
_PROBE_Q = np.array([[0.0, 0.0, 0.0], [0.7, -1.9, 2.6], [-2.3, 1.1, -0.4], [2.9, 2.2, 1.3]])
# how far past |cos| = 1 the reduced problem (axes 1 ∥ 2) still takes the clamped θ2 as a candidate
REDUCED_SLACK = 1e-6
# how many times √(coefficient error / size) a double root's imaginary part may reach
DOUBLE_ROOT_SPLIT = 4.0
# a root pair whose imaginary part (relative to 1 + |t|², i.e. in θ) is below this is kept as a
# candidate (its real part polished, FK judging it): a double root splits by √(target rounding /
# the fold's curvature), and a flat fold (axes 2, 3 1e-4 rad from antiparallel) split exact
# tangents into ±1.3e-6 — the default 1e-6 had dropped them
NEAR_REAL_PAIR = 1e-4
# a closure whose coefficients are all below this many times their own error is taken as
# identically zero (joint 3 free)
FLAT_CLOSURE = 100.0
# below this relative t⁴ coefficient θ3 = π is also tried (a tangent near θ3 = π may split far)
NEAR_PI_LEAD = 1e-6
# Newton steps on the closure per candidate (and as many on its derivative for double roots)
POLISH_STEPS = 4

# reasons (codes the kernel returns; the words are the Python side's)
NO_REAL_THETA3 = 'unreachable: no real θ3 satisfies the closure E² + z_m² = F1² + F2²'
REASONS = {
    1: NO_REAL_THETA3,
    2: 'unreachable: height z = {0:.6g} m needs sin θ3 = {1:.6g}, outside [-1, 1]',
    3: 'unreachable: no θ2 satisfies E = F1 c2 + F2 s2 for the θ3 that give the target height',
}
_NO_REAL, _HEIGHT, _NO_THETA2 = 1, 2, 3
# the model's length tolerance relative to the chain's size (its constant _C_LTOL, in m)
LENGTH_TOL = 1e-9
_EPS = 2.220446049250313e-16

# layout of PieperModel.packed: scalars, then the affine vectors [k_c, k_s, k_1] of F1, F2, u_z,
# F3, F4, then base_inv's top rows (3×4) and the D–H θ offsets
_C_A1, _C_SA1, _C_CA1, _C_D1, _C_PAR12, _C_LTOL, _C_MISS, _C_F3G, _C_UZG = range(9)
_C_F1, _C_F2, _C_UZ, _C_F3, _C_F4 = 9, 12, 15, 18, 21
_C_BASE = 24
_C_OFF = 36
_C_SIZE = 39


@dataclass(frozen=True)
class PieperModel:
    """
    Per-chain constants of the elimination, computed once per chain.

    Affine functions of ``(c3, s3)`` are stored as coefficient vectors
    ``[k_c, k_s, k_1]``; ``packed`` holds all of them as one float array for
    the kernels.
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
    # how far the model's tool point is from the chain's, relative to the size; 0 at rounding level
    model_miss: float = 0.0
    # the sizes of F3's and u_z's constant terms before their terms cancel (d2² + d3² against 2 d2
    # c_α2 d3 when the D–H frames lie far out along nearly parallel axes 2, 3): their rounding is ε
    # times these, not ε times F3, u_z
    F3_gross: float = 0.0
    uz_gross: float = 0.0
    packed: np.ndarray = field(default=None, compare=False, repr=False)


def pieper_model(chain):
    """``(PieperModel, StandardDH)``: the constants of the elimination for a 3R chain."""
    dh = standard_dh_from_chain(chain)
    a1, a2, a3 = dh.a
    d1, d2, d3 = dh.d
    sa1, ca1 = np.sin(dh.alpha[0]), np.cos(dh.alpha[0])
    sa2, ca2 = np.sin(dh.alpha[1]), np.cos(dh.alpha[1])
    # the model is the chain only to rounding when the chain is exact; within the structure tests
    # (axes 1e-9 rad from parallel are taken as parallel, twists below 1e-12 snapped to 0) it may
    # miss by more, measured here once
    miss = (
        max(float(np.linalg.norm(dh.fk(q)[:3, 3] - chain.fk_position(q))) for q in _PROBE_Q)
        / chain.scale
    )
    snapped = sum(abs(v) for v in (sa1, ca1, sa2, ca2) if abs(v) < 1e-12)
    # exact zeros for exactly degenerate twists (sin(pi) is 1.2e-16, not 0)
    sa1 = 0.0 if abs(sa1) < 1e-12 else float(sa1)
    ca1 = 0.0 if abs(ca1) < 1e-12 else float(ca1)
    sa2 = 0.0 if abs(sa2) < 1e-12 else float(sa2)
    ca2 = 0.0 if abs(ca2) < 1e-12 else float(ca2)
    F1 = np.array([a3, 0.0, a2])
    F2 = np.array([0.0, -ca2 * a3, sa2 * d3])
    uz = np.array([0.0, sa2 * a3, d2 + ca2 * d3])
    u_sq = np.array(
        [2 * a2 * a3, 2 * d2 * sa2 * a3, a2**2 + d2**2 + a3**2 + d3**2 + 2 * d2 * ca2 * d3]
    )
    F3 = u_sq + np.array([0.0, 0.0, a1**2])
    F4 = ca1 * uz
    base_inv = transform_inverse(dh.base)
    m = PieperModel(
        a1=float(a1),
        s_alpha1=sa1,
        c_alpha1=ca1,
        d1=float(d1),
        F1=F1,
        F2=F2,
        uz=uz,
        F3=F3,
        F4=F4,
        base_inv=base_inv,
        theta_offset=dh.theta_offset.copy(),
        parallel_12=abs(sa1) < 1e-12,
        length_tol=LENGTH_TOL * chain.scale,
        model_miss=miss + snapped if miss + snapped > MODEL_MISS_ROUNDING else 0.0,
        F3_gross=float(a2**2 + d2**2 + a3**2 + d3**2 + 2 * abs(d2 * ca2 * d3) + a1**2),
        uz_gross=float(abs(d2) + abs(ca2 * d3)),
    )
    packed = np.concatenate(
        [
            [
                m.a1,
                m.s_alpha1,
                m.c_alpha1,
                m.d1,
                float(m.parallel_12),
                m.length_tol,
                m.model_miss,
                m.F3_gross,
                m.uz_gross,
            ],
            F1,
            F2,
            uz,
            F3,
            F4,
            base_inv[:3, :4].ravel(),
            m.theta_offset,
        ]
    )
    assert packed.shape == (_C_SIZE,)
    object.__setattr__(m, 'packed', packed)
    return m, dh


# -------------------------------------------------------------------------------------------
# kernels
@inline_kernel
def _affine(c, at, c3, s3):
    """Return the affine function stored at ``c[at:at+3]`` evaluated at (c3, s3)."""
    return c[at] * c3 + c[at + 1] * s3 + c[at + 2]


@kernel
def invariants_one(c, p):
    """
    Return ``(x, y, z, R)`` of a target point ``p`` in D–H frame 0.

    ``z`` is shifted by d1, and ``R = x² + y² + z²``.
    """
    b = _C_BASE
    x = c[b] * p[0] + c[b + 1] * p[1] + c[b + 2] * p[2] + c[b + 3]
    y = c[b + 4] * p[0] + c[b + 5] * p[1] + c[b + 6] * p[2] + c[b + 7]
    z = c[b + 8] * p[0] + c[b + 9] * p[1] + c[b + 10] * p[2] + c[b + 11] - c[_C_D1]
    return x, y, z, x * x + y * y + z * z


@kernel
def conic_one(c, R, z):
    """
    Return the closure ``E² + z_m² - F1² - F2²`` as its form ``(A, B, C, D, E, F)``.

    The form is ``(Q00, Q01, Q11, Q02, Q12, Q22)``.

    ``E = (R - F3)/(2 a1)`` and ``z_m = (z - F4)/sin α1`` are affine in ``[c3, s3, 1]``; the
    form is ``E Eᵀ + Z Zᵀ - F1 F1ᵀ - F2 F2ᵀ`` (the 3R lecture's conic
    ``A c² + 2A_xy c s + A_yy s² + 2B_x c + 2B_y s + C0``).
    """
    inv2a = 1.0 / (2.0 * c[_C_A1])
    inv_s = 1.0 / c[_C_SA1]
    e0, e1, e2 = -c[_C_F3] * inv2a, -c[_C_F3 + 1] * inv2a, (R - c[_C_F3 + 2]) * inv2a
    z0, z1, z2 = -c[_C_F4] * inv_s, -c[_C_F4 + 1] * inv_s, (z - c[_C_F4 + 2]) * inv_s
    f10, f11, f12 = c[_C_F1], c[_C_F1 + 1], c[_C_F1 + 2]
    f20, f21, f22 = c[_C_F2], c[_C_F2 + 1], c[_C_F2 + 2]
    return (
        e0 * e0 + z0 * z0 - f10 * f10 - f20 * f20,
        e0 * e1 + z0 * z1 - f10 * f11 - f20 * f21,
        e1 * e1 + z1 * z1 - f11 * f11 - f21 * f21,
        e0 * e2 + z0 * z2 - f10 * f12 - f20 * f22,
        e1 * e2 + z1 * z2 - f11 * f12 - f21 * f22,
        e2 * e2 + z2 * z2 - f12 * f12 - f22 * f22,
    )


@kernel
def quartic_one(A, B, C, D, E, F, out):
    """
    Return the quartic in ``t = tan(θ3/2)`` equal to ``(1+t²)² · conic``.

    Its coefficients are written descending into ``out`` (5,).

    t = tan(θ/2) maps [t², t, 1] to (1 + t²)·[c, s, 1] = M [t², t, 1] with
    M = [[-1, 0, 1], [0, 2, 0], [1, 0, 1]]: these are the coefficients of Mᵀ Q M.
    """
    AF = A + F
    out[0] = AF - 2.0 * D
    out[1] = 4.0 * (E - B)
    out[2] = 4.0 * C + 2.0 * (F - A)
    out[3] = 4.0 * (B + E)
    out[4] = AF + 2.0 * D


@kernel
def _conic_value(A, B, C, D, E, F, th):
    """
    g(θ), g'(θ), g''(θ) of the closure along the unit circle.

    g = A c² + 2B cs + C s² + 2D c + 2E s + F, g' = 2[(C - A) cs + B (c² - s²) - D s + E c],
    g'' = 2[(C - A)(c² - s²) - 4B cs - D c - E s].
    """
    c, s = math.cos(th), math.sin(th)
    cs, c2s2 = c * s, c * c - s * s
    g = A * c * c + 2.0 * B * cs + C * s * s + 2.0 * D * c + 2.0 * E * s + F
    dg = 2.0 * ((C - A) * cs + B * c2s2 - D * s + E * c)
    ddg = 2.0 * ((C - A) * c2s2 - 4.0 * B * cs - D * c - E * s)
    return g, dg, ddg


@kernel
def _newton_on_closure(A, B, C, D, E, F, th, conv, on_derivative):
    """
    Run Newton on g (or, ``on_derivative``, on g': a double root is where g and g' vanish).

    Returns ``(θ, |g(θ)|)``.

    Each step is kept only where it lowers |g|, until |g| ≤ conv; θ is an angle, so each
    step is wrapped (a step on a flat closure can be huge).
    """
    g, dg, ddg = _conic_value(A, B, C, D, E, F, th)
    best = abs(g)
    if best <= conv:
        return th, best
    num, den = (dg, ddg) if on_derivative else (g, dg)
    for _ in range(POLISH_STEPS):
        new = th - (num / den if den != 0.0 else 0.0)
        new = wrap(new)
        g, dg, ddg = _conic_value(A, B, C, D, E, F, new)
        if not abs(g) < best:
            break
        th, best = new, abs(g)
        if best <= conv:
            break
        num, den = (dg, ddg) if on_derivative else (g, dg)
    return th, best


@kernel
def polish_one(A, B, C, D, E, F, th, conv):
    """
    θ3 refined on the closure g(θ) = 0 itself.

    Newton on g, and where that stops above ``conv``, on g'.
    """
    best, g_best = _newton_on_closure(A, B, C, D, E, F, th, conv, False)
    if g_best > conv:
        alt, g_alt = _newton_on_closure(A, B, C, D, E, F, th, conv, True)
        if g_alt < g_best:
            return alt
    return best


@kernel
def _closure_rounding(c, R, z, magnitude):
    """
    Absolute rounding error of the closure's coefficients, from the sizes before cancellation.

    The conic is ``E² + z_m² - F1² - F2²`` with ``E = (R - F3)/(2 a1)`` and ``z_m = (z - F4)/sin
    α1`` (the lecture *Inverse Kinematics of 3R Robots*); ``magnitude`` bounds its terms' squares,
    so their products round by ``ε·magnitude``.  E and z_m themselves are differences: they carry
    ``ε (R + F3_gross)/(2|a1|)`` and ``ε (|z| + u_z gross)/|sin α1|``, times ``2√magnitude`` in the
    squares.  On ordinary arms this is ε·magnitude again; where the D–H frames lie far out (axes 2,
    3 within 1e-3 rad of parallel: d2 ≈ −d3 ≈ 400 m on a 0.24 m arm) it dominates — a tangent
    branch pair then splits into ±3e-5 i, not ±1e-8 i, and must still be kept.
    """
    eps = 2.220446049250313e-16
    dE = eps * (abs(R) + c[_C_F3G]) / (2.0 * abs(c[_C_A1]))
    dz = eps * (abs(z) + c[_C_UZG]) / abs(c[_C_SA1])
    return eps * magnitude + 2.0 * math.sqrt(magnitude) * (dE + dz)


@kernel
def _theta3_general(c, R, z, th, flags):
    """
    θ3 candidates (into ``th`` (4,), NaN-padded) from the closure quartic.

    Returns ``(conic, reason)``.
    """
    A, B, C, D, E, F = conic_one(c, R, z)
    b = np.empty(5)
    quartic_one(A, B, C, D, E, F, b)
    # the size the coefficients have before cancellation: |E|² + |z_m|² + |F1|² + |F2|² ~ L²
    sq = 0.0
    for k in range(3):
        sq += c[_C_F1 + k] ** 2 + c[_C_F2 + k] ** 2
    f3sq, f4sq = 0.0, 0.0
    for k in range(3):
        f3sq += c[_C_F3 + k] ** 2
        f4sq += c[_C_F4 + k] ** 2
    a1, sa1 = c[_C_A1], c[_C_SA1]
    magnitude = 4.0 * (sq + (R * R + f3sq) / (2.0 * a1) ** 2) + (z * z + f4sq) / (sa1 * sa1)
    # a double root splits into a complex pair of imaginary part ~ √(error of the coefficients /
    # their size); where they cancel far below their magnitude (axes 2 and 3 nearly coincident)
    # that exceeds NEAR_REAL_PAIR and a tangent branch would be dropped: such pairs are candidates
    # too (FK judges them).  The error is rounding plus the model's: a D–H model missing the chain
    # by model_miss of the size moves the closure by up to model_miss·magnitude (a tangent of a
    # 0.1 m arm with axes 2, 3 1e-11 rad from parallel split into ±2.3e-6 i)
    coef_err = _closure_rounding(c, R, z, magnitude) + c[_C_MISS] * magnitude
    big = 0.0
    for k in range(5):
        big = max(big, abs(b[k]))
    imag_tol = max(NEAR_REAL_PAIR, DOUBLE_ROOT_SPLIT * math.sqrt(coef_err / max(big, 1e-300)))
    roots = np.empty(4)
    degree = quartic_real_roots_one(b, imag_tol, 1e-13, magnitude, False, True, roots)
    # a closure within FLAT_CLOSURE times its own error of zero is zero: axes 2, 3 coinciding to
    # 1e-12 (not exactly) leave coefficients of rounding size, whose roots are noise; as for
    # exactly coincident axes, joint 3 is free (q3 = 0, not moved by the polish)
    if big <= FLAT_CLOSURE * coef_err or degree < 0:
        for k in range(4):
            th[k] = np.nan
        th[0] = c[_C_OFF + 2]
        flags[0] |= joint_free_flag(2)
        return A, B, C, D, E, F, 0
    n_nan, near_pi = 0, False
    for k in range(4):
        th[k] = 2.0 * math.atan(roots[k])
        if roots[k] != roots[k]:
            n_nan += 1
        elif abs(th[k]) > math.pi - 1e-3:
            near_pi = True
    # t = ∞ ⇔ θ3 = π: a root exactly when the t⁴ coefficient vanishes (degree < 4).  When it nearly
    # vanishes, a root near θ3 = π is a huge t, and a double one there (a tangent at θ3 ≈ π) may
    # split into a huge imaginary pair and be lost: θ3 = π is then a candidate too, polished and
    # judged by FK like every other
    lead = abs(b[0]) / max(big, 1e-300)
    if degree < 4 or (lead <= NEAR_PI_LEAD and not near_pi and n_nan > 0):
        for k in range(4):
            if th[k] != th[k]:
                th[k] = math.pi
                break
    # a double root may also split into two real roots (the target's rounding on a flat fold: 1e-5
    # rad apart) rather than a complex pair: real roots as close as a split pair's imaginary parts
    # are one tangent, flagged as such (each stays a candidate; FK and the merge judge them)
    for k in range(4):
        for m in range(k + 1, 4):
            if abs(th[k] - th[m]) <= 4.0 * imag_tol:
                flags[k] |= DOUBLE_ROOT
                flags[m] |= DOUBLE_ROOT
    conv = 1e-15 * magnitude
    any_real = False
    for k in range(4):
        if th[k] == th[k]:
            th[k] = polish_one(A, B, C, D, E, F, th[k], conv)
            any_real = True
    return A, B, C, D, E, F, 0 if any_real else _NO_REAL


@kernel
def back_substitution_one(c, x, y, z, R, th3, column):
    """
    θ1, θ2 for one θ3 candidate and the intermediate quantities.

    The 3R lecture, "Backpropagation".

    Returns ``(F1, F2, F3, E, z_m, C, angle_target2, angle_coeff2, θ2, angle_target1, angle_coeff1,
    θ1, flags)``: ``θ2 = atan2(z_m, E) - atan2(-F2, F1)``, ``θ1 = atan2(y, x) - atan2(C, a1 + E)``
    (D–H angles; representatives where a joint is free, see ``flags``).  Axes 1 ∥ 2 (the reduced
    problem): ``E = √(F1² + F2²) cos(θ2 - φ)``, ``φ = atan2(F2, F1)``; ``column`` 0, 1 take +acos,
    2, 3 −acos.
    """
    c3, s3 = math.cos(th3), math.sin(th3)
    F1, F2 = _affine(c, _C_F1, c3, s3), _affine(c, _C_F2, c3, s3)
    uz, F3 = _affine(c, _C_UZ, c3, s3), _affine(c, _C_F3, c3, s3)
    a1, sa1, ca1, tol = c[_C_A1], c[_C_SA1], c[_C_CA1], c[_C_LTOL]
    E = (R - F3) / (2.0 * a1)
    n2 = F1 * F1 + F2 * F2
    flags = 0
    th2_free = n2 <= tol * tol
    if th2_free:
        flags |= joint_free_flag(1)
    angle_coeff2 = math.atan2(-F2, F1)
    if c[_C_PAR12] != 0.0:
        ratio = E / math.sqrt(n2) if n2 > 0.0 else (np.inf if E != 0.0 else np.nan)
        # clamped just outside: a least-squares candidate (the FK check judges; refinement on a
        # near-parallel chain starts from it when the idealized problem is barely infeasible)
        reach = abs(ratio) <= 1.0 + REDUCED_SLACK
        sign = 1.0 if column < 2 else -1.0
        th2 = (
            math.atan2(F2, F1) + sign * math.acos(min(max(ratio, -1.0), 1.0))
            if ratio == ratio
            else np.nan
        )
        if th2_free:
            th2 = c[_C_OFF + 1]
        elif not reach:
            th2 = np.nan
        zm = F1 * math.sin(th2) - F2 * math.cos(th2)
        angle_target2 = math.atan2(zm, E)
    else:
        zm = (z - ca1 * uz) / sa1
        angle_target2 = math.atan2(zm, E)
        th2 = c[_C_OFF + 1] if th2_free else angle_target2 - angle_coeff2
    # θ1: (x, y) = Rz(θ1) (a1 + E, C)
    Cy = ca1 * zm - sa1 * uz
    angle_target1 = math.atan2(y, x)
    angle_coeff1 = math.atan2(Cy, a1 + E)
    if math.hypot(x, y) <= tol:
        th1 = c[_C_OFF]
        flags |= joint_free_flag(0)
    else:
        th1 = angle_target1 - angle_coeff1
    return (
        F1,
        F2,
        F3,
        E,
        zm,
        Cy,
        angle_target2,
        angle_coeff2,
        th2,
        angle_target1,
        angle_coeff1,
        th1,
        flags,
    )


@kernel
def pieper_candidates(c, p, out_q, out_flags):
    """
    Every candidate) for the point ``p``.

    Up to 4, into ``out_q`` (4, 3) NaN-padded, ``out_flags`` (4,.

    Returns ``(reason, detail0, detail1)``: ``reason`` 0 when there are candidates, else a key of
    :data:`REASONS` whose text ``detail0``, ``detail1`` fill in.
    """
    x, y, z, R = invariants_one(c, p)
    th = np.empty(4)
    for k in range(4):
        out_flags[k] = 0
    reason, d0, d1 = 0, 0.0, 0.0
    if c[_C_PAR12] != 0.0:
        # axes 1 ∥ 2: z = c_α1 u_z(θ3) gives s3 directly (c_α1² = 1)
        s3 = (c[_C_CA1] * z - c[_C_UZ + 2]) / c[_C_UZ + 1]
        # z carries rounding and the model's miss of the chain (axes 1, 2 within the structure
        # tests of parallel: model_miss of the size), so a height at the tangent s3 = ±1 may land
        # that far beyond it
        slack = (
            c[_C_MISS] * c[_C_LTOL] / LENGTH_TOL + _EPS * (abs(z) + c[_C_UZG])
        ) / abs(c[_C_UZ + 1])
        if abs(s3) <= 1.0 + 1e-12 + slack:
            base = math.asin(min(max(s3, -1.0), 1.0))
            th[0] = th[2] = base
            th[1] = th[3] = math.pi - base
        else:
            for k in range(4):
                th[k] = np.nan
            reason, d0, d1 = _HEIGHT, z, s3
    else:
        A, B, C, D, E, F, reason = _theta3_general(c, R, z, th, out_flags)
    found = False
    for k in range(4):
        th1, th2 = np.nan, np.nan
        if th[k] == th[k]:
            terms = back_substitution_one(c, x, y, z, R, th[k], k)
            th2, th1 = terms[8], terms[11]
            out_flags[k] |= terms[12]
        if th1 == th1 and th2 == th2 and th[k] == th[k]:
            out_q[k, 0] = th1 - c[_C_OFF]
            out_q[k, 1] = th2 - c[_C_OFF + 1]
            out_q[k, 2] = th[k] - c[_C_OFF + 2]
            found = True
        else:
            out_q[k, 0] = out_q[k, 1] = out_q[k, 2] = np.nan
    if not found and reason == 0:
        reason = _NO_THETA2
    return reason, d0, d1


def reason_text(code, d0, d1):
    """Return the words of a reason code of :func:`pieper_candidates` ('' for 0)."""
    return family_reason(REASONS, code, d0, d1)


# ------------------------------------------------------------------------- Python views for tests
def target_invariants(model: PieperModel, points):
    """``(x, y, z, R)`` (each (N,)) in D–H frame 0: z shifted by d1, ``R = x² + y² + z²``."""
    rows = np.array([invariants_one(model.packed, p) for p in np.asarray(points, dtype=float)])
    return rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 3]


def closure_conic(model: PieperModel, R, z):
    """
    Return the closure as a symmetric 3×3 form in ``[c3, s3, 1]`` per target.

    The forms are an array ``Q`` (N, 3, 3).
    """
    Q = np.empty((len(R), 3, 3))
    for i, (Ri, zi) in enumerate(zip(R, z)):
        A, B, C, D, E, F = conic_one(model.packed, float(Ri), float(zi))
        Q[i] = [[A, B, D], [B, C, E], [D, E, F]]
    return Q


def conic_coefficients(Q):
    """Return the 3R lecture's conic ``(A, 2A_xy, A_yy, 2B_x, 2B_y, C0)`` from the form ``Q``."""
    return np.stack(
        [Q[:, 0, 0], 2 * Q[:, 0, 1], Q[:, 1, 1], 2 * Q[:, 0, 2], 2 * Q[:, 1, 2], Q[:, 2, 2]],
        axis=1,
    )


def closure_quartic(Q):
    """Quartic in ``t = tan(θ3/2)`` (descending, (N, 5)) equal to ``(1+t²)² · conic``."""
    out = np.empty((Q.shape[0], 5))
    for i, q in enumerate(Q):
        quartic_one(q[0, 0], q[0, 1], q[1, 1], q[0, 2], q[1, 2], q[2, 2], out[i])
    return out


def scaled_quartic(b):
    """
    Return the quartic as the 3R lecture reports it.

    Sign chosen so that the t⁴ coefficient is positive.
    """
    b = np.atleast_2d(b)
    return b * np.where(b[:, :1] < 0, -1.0, 1.0)


_TERMS = (
    'F1',
    'F2',
    'F3',
    'E',
    'z_m',
    'C',
    'angle_target2',
    'angle_coeff2',
    'theta2',
    'angle_target1',
    'angle_coeff1',
    'theta1',
    'flags',
)


@dataclass
class BackSubstitution:
    """
    The intermediate quantities of the 3R lecture's back-substitution.

    Per candidate (N, K) (see back_substitution_one).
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
    """θ2 then θ1 for every θ3 candidate ``th3`` (N, K) (the 3R lecture, "Backpropagation")."""
    th3 = np.asarray(th3, dtype=float)
    out = np.empty(th3.shape + (len(_TERMS),))
    for i, k in np.ndindex(th3.shape):
        out[i, k] = back_substitution_one(
            model.packed, float(x[i]), float(y[i]), float(z[i]), float(R[i]), float(th3[i, k]), k
        )
    parts = {name: out[..., j] for j, name in enumerate(_TERMS)}
    parts['flags'] = parts['flags'].astype(np.int64)
    return BackSubstitution(**parts)


class PieperSolver(FamilySolver):
    """
    Pieper's ordered elimination for 3R position IK, and 6R arms with a spherical wrist.

    The elimination is the one of the lecture *Inverse Kinematics of 3R Robots*.
    """

    name = 'pieper'

    def target_kind(self, chain):
        return 'pose' if chain.n == 6 else 'point'

    def support(self, chain):
        if chain.n == 6:
            return spherical_wrist_support(chain, self.name, self.support)
        if chain.n != 3:
            return (
                'pieper solves 3-joint position IK and 6R arms with a spherical wrist; this '
                f'chain has {chain.n} joints'
            )
        model, dh = self._model(chain)
        tol = model.length_tol
        if abs(model.a1) < tol:
            if model.parallel_12:
                return 'axes 1 and 2 coincide: the chain is degenerate'
            return (
                f'axes 1 and 2 intersect (a1 = {model.a1:.3g} m): E = (R - F3)/(2 a1) is '
                'undefined; paden_kahan applies'
            )
        # the elimination divides by a1 and by sin α1: the closure's coefficients then carry
        # (size/a1)² and 1/sin²α1 times the rounding error (E² and z_m² cancel down to the conic);
        # below CONDITION_RATIO the branches would fail the FK check, so the chain goes to its
        # idealized family instead (then refined)
        if abs(model.a1) < CONDITION_RATIO * chain.scale:
            return (
                f'axes 1 and 2 nearly intersect (a1 = {model.a1:.3g} m, '
                f"{abs(model.a1) / chain.scale:.2g} of the robot's size, below "
                f'{CONDITION_RATIO:g}): E = (R - F3)/(2 a1) is ill-conditioned; paden_kahan '
                'applies to the idealized chain'
            )
        if not model.parallel_12 and abs(model.s_alpha1) < CONDITION_RATIO:
            return (
                f'axes 1 and 2 are nearly parallel (sin α1 = {model.s_alpha1:.3g}, below '
                f'{CONDITION_RATIO:g}): z_m = (z - F4)/sin α1 is '
                'ill-conditioned; the idealized chain (axes 1 and 2 parallel) is solved instead'
            )
        # the D–H frames sit on the common normals; between nearly parallel axes (sin α2 ≪ 1) its
        # feet lie ~size/sin α2 out along the axes: d2, d3 ~ 1e6 m on a 1 m arm at sin α2 = 8e-7,
        # and F3 = |u|² + a1² (terms d², cancelling down to size²) keeps only ε·(d/size)² of the
        # precision (branches 2e-4 m off); below size/CONDITION_RATIO the loss is at most ε·1e6 —
        # the same bound as for a1 and sin α1 above.  Such chains go to the idealized family.
        lever = float(max(np.max(np.abs(dh.d[:3])), np.max(np.abs(dh.a[:3]))))
        if lever > chain.scale / CONDITION_RATIO:
            sin23 = float(np.linalg.norm(np.cross(chain.axes[1], chain.axes[2])))
            return (
                f'the D–H frames lie {lever:.3g} m out along the axes ({lever / chain.scale:.3g} '
                "times the robot's size, above "
                f'1/{CONDITION_RATIO:g}; axes 2 and 3 at sin α2 = {sin23:.3g}): the elimination '
                'would cancel that squared of the precision; '
                'the idealized chain is solved instead'
            )
        if abs(dh.a[2]) < tol:
            return (
                'the tool point lies on axis 3: joint 3 does not move it, so 3R position IK is '
                'underdetermined'
            )
        if model.parallel_12 and abs(model.uz[1]) < tol:
            return (
                'axes 1 and 2 are parallel and the height of the tool never changes: the '
                'position workspace is planar'
            )
        return None

    def model_deviation(self, chain):
        """
        How far the D–H model of the (position) chain misses it.

        Relative to the size (0 at rounding level).
        """
        if chain.n == 6:
            return self.model_deviation(wrist_subchain(chain))
        return self._model(chain)[0].model_miss

    def _model(self, chain):
        return chain.cache.get('models', self.name, lambda: pieper_model(chain))

    def _plan(self, chain):
        from .registry import KernelPlan, PIEPER_3R, PIEPER_SPHERICAL_WRIST

        if chain.n == 6:
            consts = spherical_wrist_constants(chain, self._model(wrist_subchain(chain))[0].packed)
            return KernelPlan(PIEPER_SPHERICAL_WRIST, consts, 8, reason_text)
        return KernelPlan(PIEPER_3R, self._model(chain)[0].packed, 4, reason_text)
