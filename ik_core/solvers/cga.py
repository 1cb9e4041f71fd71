"""
Solver ``cga``: 3R position IK as the meet of two circles in conformal geometric algebra.

After the lecture's "Advanced formulation · geometric preview" and "CGA view" slides (the lecture
*Inverse Kinematics of 3R Robots*), adapted there from Nayak & Salunkhe, *Inverse kinematic
solution for generic 3R positional robots using Conformal Geometric Algebra*.  6R arms with a
spherical wrist are solved by the robotics cheat sheet's decoupling: the wrist centre by this
construction, the wrist by :mod:`.spherical_wrist`.

Conventions
-----------
POE chain (:mod:`ik_core.model.chain`): joint i turns about the unit axis ``ω_i`` through ``r_i``,
``R_i(θ)`` is that rotation of space, ``p`` the home tool point, ``q = 0`` the home configuration;
angles in radians, lengths in metres.  The conformal model is G(4,1) (signature (4, 1, 0)) with
``e∞·e0 = -1``: a point is ``X(x) = x + ½x² e∞ + e0``; the sphere of centre c and radius ρ is
``Σ = X(c) - ½ρ² e∞`` and the plane of unit normal n through c is ``Π = n + (n·c) e∞`` (inner
product null space: ``X(x)·Σ = -½(|x - c|² - ρ²)``, ``X(x)·Π = n·(x - c)``).  A circle is the
bivector ``K = Σ ∧ Π`` (its sphere and its plane), ``C = K*`` the trivector of three of its points;
the rotation ``R_i(θ)`` is the rotor ``M_i(θ) = T_i exp(-½θ ω_i I₃) T̃_i`` (``T_i`` the translator
to ``r_i``), acting as ``V ↦ M V M̃``.

The construction (the slides)
-----------------------------
``R1(θ1) R2(θ2) R3(θ3) p = p_d`` holds exactly when ``x := R1(-θ1) p_d = R2(θ2) R3(θ3) p``, i.e.
when ``x`` lies both on the target circle ``C_B = Orb_ω1(p_d)`` (about axis 1 through p_d) and on
``C_A(θ2) = M2(θ2) C_A M̃2(θ2)``, the home circle ``C_A = Orb_ω3(p)`` carried by joint 2.  So θ2 is
where the two circles meet; then θ3 from ``R3(θ3) p = R2(-θ2) x`` and θ1 from ``R1(θ1) x = p_d``
(both PK1).

Derivation of the polynomial in tan(θ2/2) (the part the slides defer)
--------------------------------------------------------------------
*The meet.*  Two circles in general position span all of space, so their meet is taken with the
pseudoscalar as join: ``X(θ2) = C_A(θ2) ∨ C_B = (K_A(θ2) ∧ K_B)*``, a vector orthogonal to the four
vectors ``Σ_A, Π_A, Σ_B, Π_B``.  A point lies on both circles iff it is orthogonal to all four,
i.e. iff it is a multiple of X and null: the circles meet iff ``X·X = 0`` (the one common point is
then X itself), and not at all where ``X·X ≠ 0``.  Where ``K_A ∧ K_B = 0`` (X = 0) the circles lie
on one sphere or plane and the meet, taken in that sphere, is the point pair of C_B with Σ_A
(below).

*Coordinates on C_B.*  With b the centre of C_B (p_d projected on axis 1), ρB its radius,
``e1 = (p_d - b)/ρB`` and ``e2 = ω1 × e1``, the points of C_B are ``x(φ) = b + ρB(cos φ e1 + sin φ
e2)`` and ``X(x(φ)) = cos φ w1 + sin φ w2 + w3`` with ``w1 = ρB(e1 + (b·e1)e∞)``, ``w2 = ρB(e2 +
(b·e2)e∞)``, ``w3 = X(b) + ½ρB² e∞``: the points of C_B span the 3-space W = K_B* of metric
``diag(ρB², ρB², -ρB²)`` in the basis w.  X lies in W (it is orthogonal to Σ_B and Π_B), and a
vector V's products with the points of C_B are ``X(x(φ))·V = ℓ(V)·(cos φ, sin φ, 1)`` with ``ℓ(V) =
(V·w1, V·w2, V·w3)``.  For the sphere and plane of C_A(θ2) (centre a, radius ρA, normal n)::

    ℓ_S = (ρB (a - b)·e1,  ρB (a - b)·e2,  -½(ρB² + |a - b|² - ρA²))        (ℓ(Σ_A))
    ℓ_P = (ρB n·e1,        ρB n·e2,        n·(b - a))                        (ℓ(Π_A))

X ⟂ Σ_A, Π_A makes X's coordinates in the basis w proportional to ``N = ℓ_S × ℓ_P``, so

    X·X = κ ρB² (N_1² + N_2² - N_3²) =: κ ρB² F(θ2)        (κ > 0, the same for every θ2),

and at a root the common point is ``cos φ = N_1/N_3``, ``sin φ = N_2/N_3`` (Cramer's rule on
``ℓ_S·m = ℓ_P·m = 0``, ``m = (cos φ, sin φ, 1)``).

*Dependence on θ2.*  Joint 2 moves the circle's centre ``a(θ2) = R2(θ2) a0`` and normal
``n(θ2) = Rot(ω2, θ2) ω3`` (a0 the centre of C_A); each is affine in (c2, s2) = (cos θ2, sin θ2):
``v(θ2) = v_∥ + c2 v_⊥ + s2 ω2 × v`` about ``r2``.  So is every entry of ℓ_S, ℓ_P:
``|a - b|²`` because ``|a_⊥| = |ω2 × a_⊥|`` and ``a_⊥ ⟂ ω2 × a_⊥`` (the c2², s2² terms add to one),
and ``n·(b - a) = n·(b - r2) - ω3·(a0 - r2)`` because a rotation keeps ``n·(a - r2)``.  Their cross
product N has c2², c2 s2, s2² terms, but ``K_A(θ2) = M2 K_A M̃2`` is affine in (c2, s2) (the rotor
is ``cos ½θ2 - sin ½θ2 L2``, quadratic in the half angle) and N is linear in K_A (ℓ is linear, the
cross product of two restrictions is that of their wedge), so the second harmonics cancel:
with ``ℓ_S = S_c c2 + S_s s2 + S_1`` and ``ℓ_P = P_c c2 + P_s s2 + P_1``::

    N(θ2) = N_c c2 + N_s s2 + N_1,    N_c = S_c × P_1 + S_1 × P_c,    N_s = S_s × P_1 + S_1 × P_s,
                                      N_1 = S_1 × P_1 + ½(S_c × P_c + S_s × P_s)

(``S_c × P_c = S_s × P_s`` and ``S_c × P_s = -S_s × P_c``: the rotation turns the plane of
``S_c, S_s`` by 90°, which keeps its area element).  Hence, with ``M = [N_c N_s N_1]`` and
``J = diag(1, 1, -1)``, ``F(θ2) = [c2, s2, 1] Q [c2, s2, 1]ᵀ`` with ``Q = Mᵀ J M`` — a conic in
(c2, s2), as pieper's closure is in (c3, s3) — and t = tan(θ2/2), ``(1 + t²)[c2, s2, 1] =
[1 - t², 2t, 1 + t²]``, turns ``(1 + t²)² F`` into the quartic
``b4 t⁴ + b3 t³ + b2 t² + b1 t + b0``::

    b4 = Q00 + Q22 - 2 Q02,   b3 = 4(Q12 - Q01),   b2 = 4 Q11 + 2(Q22 - Q00),
    b1 = 4(Q01 + Q12),        b0 = Q00 + Q22 + 2 Q02.

Its real roots are the θ2 where the meet is real (θ2 = π, t = ∞, exactly when b4 = 0); at most
four, as the circle C_B cuts the torus swept by C_A(θ2) in at most four points of a generic arm.

Degenerate cases
----------------
* tangent meet: a double root of the quartic (C_B touches the torus) — one branch where two merge,
  flagged ``double_root`` by the finalize merge; within a cospherical meet, a point pair of one
  point (the circles touch) flags ``double_root`` itself.
* cospherical circles (N(θ2) = 0 at a root, X = 0): the meet is the point pair of C_B with the
  sphere (or the plane, whichever restriction is non-zero) of C_A(θ2): ``ℓ·(cos φ, sin φ, 1) = 0``,
  ``φ = atan2(ℓ_2, ℓ_1) ± acos(-ℓ_3 / |ℓ_12|)``: two points (real pair), one (``double_root``), or
  none (imaginary pair).  F vanishes doubly there (it is quadratic in N), so θ2 is refined where N
  itself vanishes (Newton on N·N').  On arms whose axes 1 and 3 stay coplanar (the dual-quaternion
  paper's: axis 3 meets axis 2 and both are ⟂ ω2 as axis 1 is) the circles are mirror images in
  that plane and every real meet is of this kind.
* coinciding circles (ℓ_S = ℓ_P = 0 at a root): every point of C_B is common, θ1 and θ3 turn
  together; ``φ = 0`` (θ1 = 0) is the representative, flagged ``joint1_free``.
* target on axis 1 (ρB = 0, C_B a point): F ≡ 0; the point b must lie on C_A(θ2): on its sphere
  ``|b - a(θ2)|² = ρA²``, affine in (c2, s2), two θ2; θ1 is free (0, ``joint1_free``), the plane
  condition is left to the FK check.
* tool on axis 3 (ρA = 0, C_A a point): joint 3 does not move the tool, ``UnsupportedChain``; so
  are
  chains with coinciding axes 1, 2 or 2, 3 (the meet is then the same for every θ2).
* F identically zero for one target (every θ2 meets): θ2 = 0 representative, ``joint2_free``.
* unreachable: no real root (``X·X ≠ 0`` for every θ2), zero branches with that reason.

Implementation: :func:`cga_candidates` is the compiled kernel for one target (the arithmetic of
the derivation, no multivectors); :mod:`ik_core.solvers.registry` runs it, over a batch in its
``prange`` loop.  ``test/core/test_cga.py`` checks every step — circles, rotor sandwich, meet,
X·X — against the ``clifford`` library's G(4,1).  The Python functions below the kernels expose
its intermediate quantities for the tests and the pictures (:mod:`ik_core.plot.cga_figure`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math

import numpy as np

from .base import FamilySolver
from .pieper import polish_one, quartic_one
from .spherical_wrist import (
    spherical_wrist_constants,
    spherical_wrist_support,
    wrist_center_one,
    WRIST_CONSTS,
    wrist_rows,
    wrist_subchain,
)
from ..flags import DOUBLE_ROOT, joint_free_flag
from ..geometry.angles import wrap
from ..geometry.vec3 import cross, dot, norm, rotate, sub, vec_at
from ..numerics import quartic_real_roots_one
from ..numerics.jit import inline_kernel, kernel
from ..reasons import family_reason
from ..subproblems import PK_TOL
from ..subproblems.pk1_point_registration import pk1_rotate_onto_one

# a root pair whose imaginary part (relative to 1 + |t|², i.e. in θ2) is below this is kept as a
# candidate (its real part polished on the conic, FK judging it): a tangent meet splits by
# √(rounding) into a pair
NEAR_REAL_PAIR = 1e-4
# |N| at a root below this fraction of its coefficients' size: the circles are cospherical there
# (X = 0) and the meet is a point pair.  N vanishes linearly at a cospherical root, which the
# quartic has double, so it is polished only to ~√ε in θ2 and N to ~1e-8 of its size: the cut sits
# above that
COSPHERICAL = 1e-6
# a restriction ℓ below this fraction of its size (L² for ℓ_S, L for ℓ_P; L the robot's size) is
# zero
FLAT_RESTRICTION = 1e-6
# a conic whose coefficients are all below this many ε of its magnitude is identically zero (joint
# 2 free)
FLAT_CONIC = 1e3
ROWS = 8  # two per root of the quartic (a cospherical meet is a point pair)
POLISH_STEPS = 6  # Newton steps refining a cospherical root

REASONS = {
    1: 'unreachable: C_A(θ2) never meets C_B — the meet X(θ2) = C_A(θ2) ∨ C_B has X·X ≠ 0 for '
    'every θ2',
    2: 'unreachable: the target is on axis 1 and no θ2 puts it on C_A(θ2) (|b - a(θ2)|² = ρA² '
    'needs '
    'cos = {0:.6g})',
    3: 'unreachable: at every θ2 where the circles meet they are cospherical with an imaginary '
    'point pair',
}
_NO_MEET, _AXIS1_MISS, _IMAGINARY_PAIR = 1, 2, 3

# layout of CgaModel.packed: axes and points (ω_i, r_i), the home tool point, then the affine forms
# [c, s, 1] of C_A(θ2)'s centre a(θ2) and normal n(θ2) (3 vectors each), ω3·(a0 - r2), ρA²,
# tolerances
_K_W1, _K_R1, _K_W2, _K_R2, _K_W3, _K_R3, _K_P = 0, 3, 6, 9, 12, 15, 18
_K_AC, _K_AS, _K_A1 = 21, 24, 27
_K_NC, _K_NS, _K_N1 = 30, 33, 36
_K_NA, _K_RHOA2, _K_LTOL, _K_SCALE = 39, 40, 41, 42
_K_SIZE = 43


@dataclass(frozen=True)
class CgaModel:
    """Per-chain constants: the home circle C_A and how joint 2 carries it."""

    a0: np.ndarray  # centre of C_A
    rho_a: float  # radius of C_A
    packed: np.ndarray = field(default=None, compare=False, repr=False)


def _rotation_parts(w, r, v, is_point):
    """
    ``[v_c, v_s, v_1]`` with ``Rot(w, θ) v = v_c cos θ + v_s sin θ + v_1``.

    About the line through r.
    """
    u = v - r if is_point else v
    par = w * (w @ u)
    return u - par, np.cross(w, u), par + (r if is_point else 0.0)


def cga_model(chain) -> CgaModel:
    """Return the per-chain constants of :func:`cga_candidates` for a 3R chain."""
    w, r = chain.axes[:3], chain.points[:3]
    p = chain.home[:3, 3]
    a0 = r[2] + w[2] * (w[2] @ (p - r[2]))
    rho_a = float(np.linalg.norm(p - a0))
    ac, as_, a1 = _rotation_parts(w[1], r[1], a0, True)
    nc, ns, n1 = _rotation_parts(w[1], r[1], w[2], False)
    packed = np.concatenate(
        [
            w[0],
            r[0],
            w[1],
            r[1],
            w[2],
            r[2],
            p,
            ac,
            as_,
            a1,
            nc,
            ns,
            n1,
            [w[2] @ (a0 - r[1]), rho_a**2, 1e-9 * chain.scale, chain.scale],
        ]
    )
    assert packed.shape == (_K_SIZE,)
    return CgaModel(a0=a0, rho_a=rho_a, packed=packed)


# -------------------------------------------------------------------------------------------
# kernels
@kernel
def target_circle_one(c, p):
    """C_B = Orb_ω1(p_d): ``(b, ρB, e1, e2)`` — centre, radius and the in-plane frame of its φ."""
    w1, r1 = vec_at(c, _K_W1), vec_at(c, _K_R1)
    d = sub(p, r1)
    h = dot(w1, d)
    b = (r1[0] + h * w1[0], r1[1] + h * w1[1], r1[2] + h * w1[2])
    u = sub(p, b)
    rho = norm(u)
    if rho > 0.0:
        e1 = (u[0] / rho, u[1] / rho, u[2] / rho)
    else:  # any unit vector ⟂ ω1: the circle is the point b
        k = 0 if abs(w1[0]) < 0.9 else 1
        t = (
            (1.0 - w1[0] * w1[0], -w1[1] * w1[0], -w1[2] * w1[0])
            if k == 0
            else (-w1[0] * w1[1], 1.0 - w1[1] * w1[1], -w1[2] * w1[1])
        )
        nt = norm(t)
        e1 = (t[0] / nt, t[1] / nt, t[2] / nt)
    return b, rho, e1, cross(w1, e1)


@kernel
def restrictions_one(c, b, rho, e1, e2, out):
    """
    ℓ_S, ℓ_P (rows of ``out`` (6, 3): components, columns the affine form [c2, s2, 1]).

    Row k < 3 is component k of ``ℓ(Σ_A(θ2))``, row 3 + k of ``ℓ(Π_A(θ2))`` (module docstring).
    """
    rb2 = vec_at(c, _K_R2)
    ac, as_, a1 = vec_at(c, _K_AC), vec_at(c, _K_AS), vec_at(c, _K_A1)
    nc, ns, n1 = vec_at(c, _K_NC), vec_at(c, _K_NS), vec_at(c, _K_N1)
    d1 = sub(a1, b)  # a - b = ac c2 + as s2 + d1
    br = sub(b, rb2)
    # ℓ_S
    out[0, 0], out[0, 1], out[0, 2] = rho * dot(ac, e1), rho * dot(as_, e1), rho * dot(d1, e1)
    out[1, 0], out[1, 1], out[1, 2] = rho * dot(ac, e2), rho * dot(as_, e2), rho * dot(d1, e2)
    # |a - b|² = 2 ac·d1 c2 + 2 as·d1 s2 + |ac|² + |d1|²  (|ac| = |as|, ac ⟂ as)
    out[2, 0] = -dot(ac, d1)
    out[2, 1] = -dot(as_, d1)
    out[2, 2] = -0.5 * (rho * rho + dot(ac, ac) + dot(d1, d1) - c[_K_RHOA2])
    # ℓ_P; n·(b - a) = n·(b - r2) - ω3·(a0 - r2)
    out[3, 0], out[3, 1], out[3, 2] = rho * dot(nc, e1), rho * dot(ns, e1), rho * dot(n1, e1)
    out[4, 0], out[4, 1], out[4, 2] = rho * dot(nc, e2), rho * dot(ns, e2), rho * dot(n1, e2)
    out[5, 0], out[5, 1], out[5, 2] = dot(nc, br), dot(ns, br), dot(n1, br) - c[_K_NA]


@inline_kernel
def _col(L, row0, j):
    return (L[row0, j], L[row0 + 1, j], L[row0 + 2, j])


@kernel
def meet_form_one(L, out):
    """
    Write N(θ2) = N_c c2 + N_s s2 + N_1 into ``out`` (3, 3), its columns N_c, N_s, N_1.

    They are made from the restrictions ``L`` (6, 3).
    """
    sc, ss, s1 = _col(L, 0, 0), _col(L, 0, 1), _col(L, 0, 2)
    pc, ps, p1 = _col(L, 3, 0), _col(L, 3, 1), _col(L, 3, 2)
    a, b = cross(sc, p1), cross(s1, pc)
    cc, sps = cross(sc, pc), cross(ss, ps)
    e, f = cross(ss, p1), cross(s1, ps)
    g = cross(s1, p1)
    for k in range(3):
        out[k, 0] = a[k] + b[k]
        out[k, 1] = e[k] + f[k]
        out[k, 2] = g[k] + 0.5 * (cc[k] + sps[k])


@kernel
def meet_conic_one(M):
    """F = N_1² + N_2² - N_3² as the form ``(Q00, Q01, Q11, Q02, Q12, Q22)`` in [c2, s2, 1]."""
    q = np.zeros((3, 3))
    for i in range(3):
        for j in range(3):
            q[i, j] = M[0, i] * M[0, j] + M[1, i] * M[1, j] - M[2, i] * M[2, j]
    return q[0, 0], q[0, 1], q[1, 1], q[0, 2], q[1, 2], q[2, 2]


@inline_kernel
def _affine_at(L, row, c2, s2):
    return L[row, 0] * c2 + L[row, 1] * s2 + L[row, 2]


@kernel
def _joint_angles(c, p, b, rho, e1, e2, phi, th2, out_q, row):
    """θ1 = -φ (x = x(φ) on C_B) and θ3 from ``R3(θ3) p = R2(-θ2) x`` (PK1) into ``out_q[row]``."""
    cp, sp = math.cos(phi), math.sin(phi)
    x = (
        b[0] + rho * (cp * e1[0] + sp * e2[0]),
        b[1] + rho * (cp * e1[1] + sp * e2[1]),
        b[2] + rho * (cp * e1[2] + sp * e2[2]),
    )
    r2, r3 = vec_at(c, _K_R2), vec_at(c, _K_R3)
    y = rotate(vec_at(c, _K_W2), -th2, sub(x, r2))
    y = (y[0] + r2[0] - r3[0], y[1] + r2[1] - r3[1], y[2] + r2[2] - r3[2])
    th3 = pk1_rotate_onto_one(vec_at(c, _K_W3), sub(vec_at(c, _K_P), r3), y, PK_TOL)[0]
    out_q[row, 0] = -phi if rho > 0.0 else 0.0
    out_q[row, 1] = th2
    out_q[row, 2] = th3


@kernel
def _point_pair(L, row0, c2, s2, size):
    """
    Return the φ of the point pair ``ℓ·(cos φ, sin φ, 1) = 0`` (ℓ rows row0.. of L at θ2).

    The result is ``(n, φa, φb)``: n = 2 (real pair), 1 (one point: tangent), 0 (imaginary),
    -1 (ℓ below ``FLAT_RESTRICTION`` of ``size``: every φ).
    """
    l1, l2, l3 = (
        _affine_at(L, row0, c2, s2),
        _affine_at(L, row0 + 1, c2, s2),
        _affine_at(L, row0 + 2, c2, s2),
    )
    h = math.hypot(l1, l2)
    if h + abs(l3) <= FLAT_RESTRICTION * size:
        return -1, 0.0, 0.0
    if h == 0.0:
        return 0, 0.0, 0.0
    ratio = -l3 / h
    psi = math.atan2(l2, l1)
    if abs(ratio) > 1.0 + FLAT_RESTRICTION:
        return 0, 0.0, 0.0
    # one point, clamped (θ2 polished to ~√ε)
    if abs(abs(ratio) - 1.0) <= 1e-9 or abs(ratio) > 1.0:
        return 1, psi + math.acos(min(max(ratio, -1.0), 1.0)), 0.0
    da = math.acos(ratio)
    return 2, psi + da, psi - da


@kernel
def _cospherical_root(M, th):
    """
    θ2 refined to the zero of N (a cospherical meet).

    Newton on ``h = N·N'``, the derivative of ½|N|².

    F = N J N vanishes doubly where N does, so the quartic's root carries ~√ε; the minimum of |N|²
    is a simple root of h and is found to rounding (both roots of the double pair land on it).
    """
    for _ in range(POLISH_STEPS):
        c2, s2 = math.cos(th), math.sin(th)
        h, dh = 0.0, 0.0
        for k in range(3):
            n = M[k, 0] * c2 + M[k, 1] * s2 + M[k, 2]
            dn = -M[k, 0] * s2 + M[k, 1] * c2
            ddn = -M[k, 0] * c2 - M[k, 1] * s2
            h += n * dn
            dh += dn * dn + n * ddn
        if dh == 0.0:
            break
        step = h / dh
        th -= step
        if abs(step) <= 1e-15:
            break
    return th


@kernel
def _on_axis1(c, p, b, e1, e2, L, out_q, out_flags):
    """
    Solve ρB = 0: θ2 from ``ℓ_S3(θ2) = 0`` (b on the sphere of C_A(θ2)).

    θ1 is free.  Returns the reason.
    """
    al, be, ga = L[2, 0], L[2, 1], L[2, 2]
    h = math.hypot(al, be)
    ratio = -ga / h if h > 0.0 else np.inf
    if abs(ratio) > 1.0 + 1e-9:
        return _AXIS1_MISS, ratio
    psi = math.atan2(be, al)
    da = math.acos(min(max(ratio, -1.0), 1.0))
    for j in range(2):
        _joint_angles(c, p, b, 0.0, e1, e2, 0.0, psi + (da if j == 0 else -da), out_q, j)
        out_flags[j] = joint_free_flag(0)
    return 0, 0.0


@kernel
def cga_candidates(c, p, out_q, out_flags):
    """
    Every candidate) for the point ``p``.

    Up to ``ROWS``, into ``out_q`` (8, 3) NaN-padded, ``out_flags`` (8,.

    Returns ``(reason, detail0, detail1)``: 0 when there are candidates, else a key of
    :data:`REASONS`. Root k of the quartic writes rows 2k (its meet point, or the first of a point
    pair) and 2k + 1.
    """
    for k in range(ROWS):
        out_flags[k] = 0
        out_q[k, 0] = out_q[k, 1] = out_q[k, 2] = np.nan
    b, rho, e1, e2 = target_circle_one(c, p)
    L = np.empty((6, 3))
    restrictions_one(c, b, rho, e1, e2, L)
    if rho <= c[_K_LTOL]:
        r, d0 = _on_axis1(c, p, b, e1, e2, L, out_q, out_flags)
        return r, d0, 0.0
    M = np.empty((3, 3))
    meet_form_one(L, M)
    A, B, C, D, E, F = meet_conic_one(M)
    magnitude = 0.0
    for i in range(3):
        for j in range(3):
            magnitude += M[i, j] * M[i, j]
    quartic = np.empty(5)
    quartic_one(A, B, C, D, E, F, quartic)
    big = 0.0
    for k in range(5):
        big = max(big, abs(quartic[k]))
    th = np.empty(4)
    flags2 = 0
    if big <= FLAT_CONIC * 2.220446049250313e-16 * magnitude:
        # every θ2 meets: θ2 = 0 represents them
        for k in range(4):
            th[k] = np.nan
        th[0] = 0.0
        flags2 = joint_free_flag(1)
    else:
        roots = np.empty(4)
        degree = quartic_real_roots_one(
            quartic, NEAR_REAL_PAIR, 1e-13, magnitude, False, True, roots
        )
        for k in range(4):
            th[k] = 2.0 * math.atan(roots[k])
        if degree < 4:  # t = ∞ is a root: θ2 = π
            for k in range(4):
                if th[k] != th[k]:
                    th[k] = math.pi
                    break
        conv = 1e-15 * magnitude
        for k in range(4):
            if th[k] == th[k]:
                th[k] = polish_one(A, B, C, D, E, F, th[k], conv)
    found, any_root = False, False
    for k in range(4):
        th2 = th[k]
        if th2 != th2:
            continue
        any_root = True
        c2, s2 = math.cos(th2), math.sin(th2)
        n1, n2, n3 = (
            M[0, 0] * c2 + M[0, 1] * s2 + M[0, 2],
            M[1, 0] * c2 + M[1, 1] * s2 + M[1, 2],
            M[2, 0] * c2 + M[2, 1] * s2 + M[2, 2],
        )
        if (
            math.sqrt(n1 * n1 + n2 * n2 + n3 * n3) > COSPHERICAL * math.sqrt(magnitude)
            and n3 != 0.0
        ):
            # X = N^k w_k: the common point, cos φ = N1/N3, sin φ = N2/N3
            sg = 1.0 if n3 > 0.0 else -1.0
            _joint_angles(c, p, b, rho, e1, e2, math.atan2(sg * n2, sg * n1), th2, out_q, 2 * k)
            out_flags[2 * k] = flags2
            found = True
            continue
        # cospherical: the point pair of C_B with the sphere of C_A(θ2) (or its plane if ℓ_S = 0),
        # at the θ2 where N vanishes; the double root's twin lands there too and is skipped
        th2 = _cospherical_root(M, th2)
        c2, s2 = math.cos(th2), math.sin(th2)
        twin = False
        for j in range(k):
            if out_q[2 * j, 1] == out_q[2 * j, 1] and abs(wrap(out_q[2 * j, 1] - th2)) <= 1e-12:
                twin = True
        if twin:
            found = True
            continue
        size = c[_K_SCALE]
        count, pa, pb = _point_pair(L, 0, c2, s2, size * size)
        if count == -1:
            count, pa, pb = _point_pair(L, 3, c2, s2, size)
        if count == -1:  # the circles coincide: φ = 0 represents every common point
            _joint_angles(c, p, b, rho, e1, e2, 0.0, th2, out_q, 2 * k)
            out_flags[2 * k] = flags2 | joint_free_flag(0)
            found = True
        elif count >= 1:
            _joint_angles(c, p, b, rho, e1, e2, pa, th2, out_q, 2 * k)
            out_flags[2 * k] = flags2 | (DOUBLE_ROOT if count == 1 else 0)
            if count == 2:
                _joint_angles(c, p, b, rho, e1, e2, pb, th2, out_q, 2 * k + 1)
                out_flags[2 * k + 1] = flags2
            found = True
    if found:
        return 0, 0.0, 0.0
    return (_IMAGINARY_PAIR if any_root else _NO_MEET), 0.0, 0.0


@kernel
def cga_spherical_wrist(consts, target, out_q, out_flags):
    """
    6R with a spherical wrist: cga for the wrist centre, the wrist under each of its rows.

    ``consts``: the wrist's constants, then cga's for the first three joints.  Up to 16 rows
    (position row k gives rows 2k, 2k + 1).
    """
    q3 = np.empty((ROWS, 3))
    f3 = np.empty(ROWS, dtype=np.int64)
    reason, d0, d1 = cga_candidates(
        consts[WRIST_CONSTS:], wrist_center_one(consts, target), q3, f3
    )
    wrist_rows(consts, target, q3, f3, out_q, out_flags)
    return reason, d0, d1


def reason_text(code, d0, d1):
    """Return the words of a reason code of :func:`cga_candidates` ('' for 0)."""
    return family_reason(REASONS, code, d0, d1)


# ------------------------------------------------------------------------- Python views for tests
@dataclass
class MeetTerms:
    """
    One target's intermediate quantities (module docstring).

    C_B, ℓ_S, ℓ_P, N, the conic, the quartic.
    """

    b: np.ndarray
    rho_b: float
    e1: np.ndarray
    e2: np.ndarray
    restrictions: np.ndarray  # (6, 3): ℓ_S rows 0-2, ℓ_P rows 3-5, columns [c2, s2, 1]
    meet: np.ndarray  # (3, 3): N = columns [N_c, N_s, N_1]
    conic: tuple  # (Q00, Q01, Q11, Q02, Q12, Q22)
    quartic: np.ndarray  # (5,) in t = tan(θ2/2), descending

    def N(self, theta2):
        """Return the meet's coordinates N at θ2, (3,)."""
        return self.meet @ [math.cos(theta2), math.sin(theta2), 1.0]

    def F(self, theta2):
        """Return the meet's square N_1² + N_2² - N_3² at θ2 (∝ X·X)."""
        n = self.N(theta2)
        return float(n[0] ** 2 + n[1] ** 2 - n[2] ** 2)


def meet_terms(model: CgaModel, point) -> MeetTerms:
    """Return the kernel's intermediate quantities for one target point."""
    c = model.packed
    b, rho, e1, e2 = target_circle_one(c, tuple(float(v) for v in point))
    L = np.empty((6, 3))
    restrictions_one(c, b, rho, e1, e2, L)
    M = np.empty((3, 3))
    meet_form_one(L, M)
    Q = meet_conic_one(M)
    quartic = np.empty(5)
    quartic_one(*Q, quartic)
    return MeetTerms(np.array(b), rho, np.array(e1), np.array(e2), L, M, Q, quartic)


def circle_at(model: CgaModel, chain, theta2):
    """C_A(θ2): ``(centre, normal, radius)`` (the home circle carried by joint 2)."""
    c = model.packed
    m = np.array([math.cos(theta2), math.sin(theta2), 1.0])
    centre = (
        np.column_stack([c[_K_AC:_K_AC + 3], c[_K_AS:_K_AS + 3], c[_K_A1:_K_A1 + 3]]) @ m
    )
    normal = (
        np.column_stack([c[_K_NC:_K_NC + 3], c[_K_NS:_K_NS + 3], c[_K_N1:_K_N1 + 3]]) @ m
    )
    return centre, normal, model.rho_a


class CgaSolver(FamilySolver):
    """
    The circle–circle meet of the 3R lecture's CGA preview.

    For 3R position IK and 6R spherical wrists.
    """

    name = 'cga'

    def target_kind(self, chain):
        return 'pose' if chain.n == 6 else 'point'

    def support(self, chain):
        if chain.n == 6:
            return spherical_wrist_support(chain, self.name, self.support)
        if chain.n != 3:
            return (
                'cga solves 3-joint position IK and 6R arms with a spherical wrist; this chain '
                f'has {chain.n} joints'
            )
        tol = 1e-9 * chain.scale
        w, r = chain.axes, chain.points
        for i in (0, 1):
            par = np.linalg.norm(np.cross(w[i], w[i + 1]))
            dist = np.linalg.norm(np.cross(r[i + 1] - r[i], w[i]))
            if par < 1e-9 and dist < tol:
                return (
                    f'axes {i + 1} and {i + 2} coincide: the chain is degenerate (the meet is '
                    'the same for every θ2)'
                )
        model = self._model(chain)
        if model.rho_a < tol:
            return (
                'the tool point lies on axis 3: the home circle C_A has zero radius, joint 3 '
                'does not move the '
                'tool, so 3R position IK is underdetermined'
            )
        return None

    def model_deviation(self, chain):
        """0: the construction works on the POE chain itself (no model of it to miss)."""
        return 0.0

    def _model(self, chain):
        return chain.cache.get('models', self.name, lambda: cga_model(chain))

    def _plan(self, chain):
        from .registry import CGA_3R, CGA_SPHERICAL_WRIST, KernelPlan

        if chain.n == 6:
            consts = spherical_wrist_constants(chain, self._model(wrist_subchain(chain)).packed)
            return KernelPlan(CGA_SPHERICAL_WRIST, consts, 2 * ROWS, reason_text)
        return KernelPlan(CGA_3R, self._model(chain).packed, ROWS, reason_text)
