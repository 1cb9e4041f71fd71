"""Scalar forms of PK1, PK2 and PK3 for the single-target fast paths (Python floats, tuples).

The same constructions as :mod:`.pk1_point_registration`, :mod:`.pk2_two_axes`
and :mod:`.pk3_circle_sphere` (axes through the origin; see those modules for
the derivations), but only for the *generic* case: each returns ``[]`` for a
clearly infeasible problem and None when the vectorized version would need
one of its special answers (a point on an axis, coincident axes, a tangent
or barely infeasible problem), and the caller then takes the vectorized path.
"""

from __future__ import annotations

import math

from ._common import PK_TOL
from .pk2_two_axes import pk2_plane_terms

# A problem infeasible by more than this (relative) has no answer that any FK check would pass:
# the scalar forms answer "no solution" themselves; closer calls go to the vectorized forms.
CLEARLY_INFEASIBLE = 1e-4


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def scale(s, a):
    return (s * a[0], s * a[1], s * a[2])


def norm(a):
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def rotate(k, th, v):
    """R(k, θ) v by Rodrigues (seed 002), k a unit axis through the origin."""
    c, s = math.cos(th), math.sin(th)
    kx, ky, kz = k
    vx, vy, vz = v
    d = (kx * vx + ky * vy + kz * vz) * (1.0 - c)
    return (vx * c + (ky * vz - kz * vy) * s + kx * d,
            vy * c + (kz * vx - kx * vz) * s + ky * d,
            vz * c + (kx * vy - ky * vx) * s + kz * d)


def poe_point(axes_rev, points_rev, x, q_rev):
    """A point carried by a POE chain: turned about each joint's line, the last joint first (Rodrigues, seed 002).

    ``axes_rev``, ``points_rev``: the joints' unit axes and axis points, last joint first; ``x`` the point at
    the zero configuration; ``q_rev`` the joint angles in the same order.  Written out: the fast paths' FK check.
    """
    x0, x1, x2 = x
    for (k0, k1, k2), (r0, r1, r2), th in zip(axes_rev, points_rev, q_rev):
        v0, v1, v2 = x0 - r0, x1 - r1, x2 - r2
        c, s = math.cos(th), math.sin(th)
        d = (k0 * v0 + k1 * v1 + k2 * v2) * (1.0 - c)
        x0 = r0 + v0 * c + (k1 * v2 - k2 * v1) * s + k0 * d
        x1 = r1 + v1 * c + (k2 * v0 - k0 * v2) * s + k1 * d
        x2 = r2 + v2 * c + (k0 * v1 - k1 * v0) * s + k2 * d
    return x0, x1, x2


def pk1(k, p, q):
    """θ with R(k, θ) p = q, or None if p is on the axis or the problem is not exact.

    (Written out without the vector helpers: the 6R fast path calls it ~30 times per pose.)
    """
    kx, ky, kz = k
    px, py, pz = p
    qx, qy, qz = q
    kp = kx * px + ky * py + kz * pz
    kq = kx * qx + ky * qy + kz * qz
    ax, ay, az = px - kp * kx, py - kp * ky, pz - kp * kz  # p ⟂ k
    bx, by, bz = qx - kq * kx, qy - kq * ky, qz - kq * kz  # q ⟂ k
    sc = max(math.sqrt(px * px + py * py + pz * pz), math.sqrt(qx * qx + qy * qy + qz * qz), 1e-300)
    rp = math.sqrt(ax * ax + ay * ay + az * az)
    rq = math.sqrt(bx * bx + by * by + bz * bz)
    tol = PK_TOL * sc
    if rp <= tol or abs(kp - kq) > tol or abs(rp - rq) > tol:
        return None
    return math.atan2(kx * (ay * bz - az * by) + ky * (az * bx - ax * bz) + kz * (ax * by - ay * bx), ax * bx + ay * by + az * bz)


def angle_about(k, p, q):
    """The angle that turns p to q about the unit axis k, without PK1's feasibility checks.

    ``atan2(k·(p × q), p·q − (k·p)(k·q))`` (the components along k drop out
    of both).  For points built to lie on the same circle about k, as PK2's
    intersection point is.
    """
    kx, ky, kz = k
    px, py, pz = p
    qx, qy, qz = q
    s = kx * (py * qz - pz * qy) + ky * (pz * qx - px * qz) + kz * (px * qy - py * qx)
    c = px * qx + py * qy + pz * qz - (kx * px + ky * py + kz * pz) * (kx * qx + ky * qy + kz * qz)
    return math.atan2(s, c)


def pk2(k1, k2, p, q):
    """[(θ1, θ2), ...] with R(k1, θ1) R(k2, θ2) p = q (two), or None outside the generic case."""
    n12 = cross(k1, k2)
    s2 = dot(n12, n12)
    if s2 <= PK_TOL * PK_TOL:
        return None
    np_, nq = norm(p), norm(q)
    if np_ <= 1e-300 or abs(np_ - nq) > PK_TOL * max(np_, nq):
        return None
    ip, iq = 1.0 / np_, 1.0 / nq
    b = dot(k1, k2)
    alpha, beta, m_sq = pk2_plane_terms(dot(k1, q) * iq, dot(k2, p) * ip, b, s2)  # stable for nearly parallel axes
    g2 = (1.0 - m_sq) / s2
    if g2 < -CLEARLY_INFEASIBLE:
        return []  # its closest answer misses by more than √1e-4 = 1 % of |p|: no FK check would pass it
    if g2 <= PK_TOL:  # tangent, or infeasible by a hair: the vectorized path's business
        return None
    g = math.sqrt(g2)
    out = []
    for sign in (1.0, -1.0):
        sg = sign * g
        x = tuple(np_ * (alpha * k1[i] + beta * k2[i] + sg * n12[i]) for i in range(3))
        # x lies on both circles by construction (g² > PK_TOL: well away from tangency), so PK1's checks would pass
        out.append((angle_about(k1, x, q), angle_about(k2, p, x)))
    return out


def pk3(k, p, q, delta):
    """[θ, θ'] with |R(k, θ) p - q| = δ (two), or None outside the generic case."""
    sc = max(norm(p), norm(q), abs(delta), 1e-300)
    ltol = PK_TOL * sc
    c = scale(dot(k, p), k)
    pp = sub(p, c)
    r = norm(pp)
    qc = sub(q, c)
    h = dot(k, qc)
    qp = sub(qc, scale(h, k))
    d = norm(qp)
    dp2 = delta * delta - h * h
    if r <= ltol or d <= ltol:
        return None
    cos_phi = (r * r + d * d - dp2) / (2.0 * r * d) if dp2 > 0.0 else 2.0
    if abs(cos_phi) >= 1.0 - 1e-12:
        # tangent or infeasible: how far does the closest answer miss?
        reach = math.sqrt(h * h + (r + d) ** 2) if cos_phi < 0.0 else math.sqrt(h * h + (r - d) ** 2)
        if abs(reach - delta) > CLEARLY_INFEASIBLE * sc:
            return []
        return None
    gamma = math.atan2(dot(k, cross(pp, qp)), dot(pp, qp))
    phi = math.acos(cos_phi)
    return [gamma + phi, gamma - phi]


def sp4(h, k, p, d):
    """[θ, θ'] with hᵀ R(k, θ) p = d (two), or None outside the generic case (see :mod:`.sp4_circle_plane`).

    ``[]`` when the plane misses the circle by more than ``CLEARLY_INFEASIBLE``
    (relative); None when the height does not depend on θ, or for a tangent
    or barely infeasible problem.
    """
    hx, hy, hz = h
    kx, ky, kz = k
    px, py, pz = p
    sc = max(math.sqrt(px * px + py * py + pz * pz), abs(d), 1e-300)
    kp = kx * px + ky * py + kz * pz
    A = hx * (px - kp * kx) + hy * (py - kp * ky) + hz * (pz - kp * kz)
    B = hx * (ky * pz - kz * py) + hy * (kz * px - kx * pz) + hz * (kx * py - ky * px)
    e = d - (hx * kx + hy * ky + hz * kz) * kp
    rho2 = A * A + B * B
    if rho2 <= (PK_TOL * sc) ** 2:
        return None  # free: the vectorized form's representative
    s2 = rho2 - e * e
    if s2 <= 1e-12 * rho2:  # tangent (φ ≲ 1e-6) or infeasible
        return [] if abs(e) - math.sqrt(rho2) > CLEARLY_INFEASIBLE * sc else None
    base = math.atan2(B, A)
    phi = math.atan2(math.sqrt(s2), e)
    return [_wrap(base + phi), _wrap(base - phi)]


def _wrap(a):
    """The angle wrapped to [-π, π), as the vectorized subproblems return angles."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi
