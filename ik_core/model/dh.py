"""
Denavit–Hartenberg parameters: both conventions, to and from the POE chain.

Conventions
-----------
* **Standard** D–H (the lecture *Inverse Kinematics of 3R Robots*): ``ⁱ⁻¹Tᵢ = Rz(θᵢ) Tz(dᵢ) Tx(aᵢ)
  Rx(αᵢ)``.
  Frame ``i`` sits on axis ``i+1``; joint ``i`` turns about ``z_{i-1}``.
* **Modified** D–H (Craig's *Introduction to Robotics: Mechanics and Control*): ``ⁱ⁻¹Tᵢ =
  Rx(α_{i-1}) Tx(a_{i-1}) Rz(θᵢ) Tz(dᵢ)``.
  Frame ``i`` sits on axis ``i``; the parameter lists are indexed so that
  ``alpha[i]``, ``a[i]`` are ``α_{i}``, ``a_{i}`` of the row of joint ``i+1``
  (the 0-based row ``i`` holds ``α_{i-1}, a_{i-1}, d_i`` of Craig's table).
* In both, ``θᵢ = qᵢ + theta_offset[i]``; ``base`` is a fixed transform before
  the first row, ``tool`` a fixed transform after the last.

:func:`chain_from_dh` evaluates the rows at ``q = 0`` to place each joint
axis (``z`` of the frame the joint turns about) in the base frame, which is
all the POE form needs.  :func:`standard_dh_from_chain` goes the other way
for solvers written in standard D–H (``pieper``): it places standard D–H
frames on the chain's axes along their common normals.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .chain import Chain, closest_points_of_lines
from ..geometry import homogeneous, rot_x, rot_z, transform_inverse, unit_vector


def dh_standard_transform(theta, d, a, alpha):
    """
    ``Rz(θ) Tz(d) Tx(a) Rx(α)`` (the lecture *Inverse Kinematics of 3R Robots*).

    Broadcasts over ``theta``.
    """
    theta = np.asarray(theta, dtype=float)
    T = homogeneous(rot_z(theta) @ rot_x(alpha), np.zeros(theta.shape + (3,)))
    c, s = np.cos(theta), np.sin(theta)
    T[..., 0, 3] = a * c
    T[..., 1, 3] = a * s
    T[..., 2, 3] = d
    return T


def dh_modified_transform(alpha_prev, a_prev, theta, d):
    """
    ``Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ) Tz(d)``.

    Craig's *Introduction to Robotics: Mechanics and Control*.
    """
    theta = np.asarray(theta, dtype=float)
    R = rot_x(alpha_prev) @ rot_z(theta)
    p = np.zeros(theta.shape + (3,))
    ca, sa = np.cos(alpha_prev), np.sin(alpha_prev)
    p[..., 0] = a_prev
    p[..., 1] = -sa * d
    p[..., 2] = ca * d
    return homogeneous(R, p)


@dataclass(frozen=True)
class StandardDH:
    """
    Standard D–H description of a chain, with its fixed base and tool transforms.

    ``fk(q) = base · Π Rz(qᵢ + theta_offset[i]) Tz(d[i]) Tx(a[i]) Rx(alpha[i]) · tool``
    equals the POE chain's FK.  ``base`` is frame 0 in the chain's base
    frame; ``tool`` is the tool frame in frame n.
    """

    a: np.ndarray
    alpha: np.ndarray
    d: np.ndarray
    theta_offset: np.ndarray
    base: np.ndarray
    tool: np.ndarray

    def frames(self, q):
        """Frames 0..n in the base frame for configuration ``q`` (n,): shape (n+1, 4, 4)."""
        n = len(self.a)
        out = np.empty((n + 1, 4, 4))
        out[0] = self.base
        for i in range(n):
            out[i + 1] = out[i] @ dh_standard_transform(
                q[i] + self.theta_offset[i], self.d[i], self.a[i], self.alpha[i]
            )
        return out

    def fk(self, q):
        """Tool pose for one configuration (n,)."""
        return self.frames(np.asarray(q, dtype=float))[-1] @ self.tool


def _row_lists(a, alpha, d, theta_offset):
    a = np.asarray(a, dtype=float).ravel()
    alpha = np.asarray(alpha, dtype=float).ravel()
    d = np.asarray(d, dtype=float).ravel()
    n = a.size
    theta_offset = (
        np.zeros(n) if theta_offset is None else np.asarray(theta_offset, dtype=float).ravel()
    )
    if not (alpha.size == d.size == theta_offset.size == n):
        raise ValueError(
            f'D-H lists differ in length: a {a.size}, alpha {alpha.size}, d {d.size}, '
            f'theta_offset {theta_offset.size}'
        )
    for name, v in (('a', a), ('alpha', alpha), ('d', d), ('theta_offset', theta_offset)):
        if not np.all(np.isfinite(v)):
            raise ValueError(f'D-H parameter {name} contains NaN or infinite values: {v.tolist()}')
    return a, alpha, d, theta_offset


def chain_from_dh(
    a,
    alpha,
    d,
    theta_offset=None,
    convention='standard',
    joint_limits=None,
    base=None,
    tool=None,
    **chain_kw,
):
    """
    Return a :class:`Chain` from D–H rows (angles in radians, lengths in metres).

    ``convention="standard"`` uses ``Rz(θ)Tz(d)Tx(a)Rx(α)`` per row;
    ``"modified"`` uses Craig's ``Rx(α_{i-1})Tx(a_{i-1})Rz(θ)Tz(d)`` (see the
    module docstring for the indexing).  ``base``/``tool`` are optional fixed
    4×4 transforms before the first and after the last row.
    """
    a, alpha, d, theta_offset = _row_lists(a, alpha, d, theta_offset)
    n = a.size
    T = np.eye(4) if base is None else np.asarray(base, dtype=float)
    tool = np.eye(4) if tool is None else np.asarray(tool, dtype=float)
    axes = np.empty((n, 3))
    points = np.empty((n, 3))
    if convention == 'standard':
        for i in range(n):
            axes[i], points[i] = T[:3, 2], T[:3, 3]  # joint i turns about z_{i-1}
            T = T @ dh_standard_transform(theta_offset[i], d[i], a[i], alpha[i])
    elif convention == 'modified':
        for i in range(n):
            T = T @ dh_modified_transform(alpha[i], a[i], theta_offset[i], d[i])
            axes[i], points[i] = T[:3, 2], T[:3, 3]  # joint i turns about z_i
    else:
        raise ValueError(f"unknown D-H convention {convention!r}: use 'standard' or 'modified'")
    return Chain(axes, points, T @ tool, limits=joint_limits, **chain_kw)


def _angle_about(u, v, axis):
    """Signed angle turning unit ``u`` into unit ``v`` about ``axis`` (both ⟂ axis)."""
    return float(np.arctan2(np.cross(u, v) @ axis, u @ v))


def _perpendicular(v, hint):
    """
    Return a unit vector ⟂ ``v``: ``hint`` with its ``v`` part removed.

    When ``hint`` is (nearly) along ``v``, another axis is taken instead.
    """
    for cand in (hint, np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), np.array([0, 0, 1.0])):
        w = cand - (cand @ v) * v
        nw = np.linalg.norm(w)
        if nw > 1e-6:
            return w / nw
    raise AssertionError('unreachable: some basis vector is not parallel to v')


def standard_dh_from_chain(chain: Chain) -> StandardDH:
    """
    Place standard D–H frames on a POE chain's axes.

    * ``z_{i-1}`` is joint i's axis, with its direction as given (so
      ``θᵢ = qᵢ + theta_offset[i]`` with no sign flips).
    * Frame 0's origin is the foot of the base origin on axis 1, its x the
      base x made ⟂ to axis 1 (for the custom 3R robot frame 0 *is* the base).
    * ``x_i`` runs along the common normal from axis i to axis i+1; for
      intersecting axes ``x_i = z_{i-1} × z_i``; for parallel axes the
      normal through frame i-1's origin is used (so ``d_i = 0`` there); for
      coincident axes ``x_i = x_{i-1}``.
    * The last frame n has ``z_n = z_{n-1}`` (``α_n = 0``) and its origin at
      the home tool point, so ``a_n`` is the tool point's distance from
      axis n: the position IK target is the origin of frame n.
    """
    n = chain.n
    tol = 1e-12 * chain.scale
    z = [chain.axes[0]]
    o0 = chain.points[0] + float((np.zeros(3) - chain.points[0]) @ z[0]) * z[0]
    x = [_perpendicular(z[0], np.array([1.0, 0.0, 0.0]))]
    o = [o0]
    a = np.zeros(n)
    alpha = np.zeros(n)
    d = np.zeros(n)
    off = np.zeros(n)
    tool_point = chain.home[:3, 3]
    for i in range(n):
        zp, xp, op = z[i], x[i], o[i]
        if i + 1 < n:
            zi = chain.axes[i + 1]
            c_prev, c_next, parallel = closest_points_of_lines(
                op, zp, chain.points[i + 1], zi, parallel_tol=1e-18
            )
            if parallel:
                c_prev = op
                c_next = chain.points[i + 1] + float((op - chain.points[i + 1]) @ zi) * zi
        else:
            zi = zp
            c_prev = op + float((tool_point - op) @ zp) * zp
            c_next = tool_point
        normal = c_next - c_prev
        cross = np.cross(zp, zi)
        # x_i must be ⟂ z_{i-1} (and z_i) to rounding: the difference of two nearby feet has lost
        # its direction (feet 1e-12 m apart on a 0.1 m arm: 1e-5 rad off, and α_i, θ_i built on it
        # missed the chain by 1e-6 m), so it only picks the sign of z_{i-1} × z_i (skew or
        # intersecting axes), or has its z_{i-1} part removed
        skew = i + 1 < n and not parallel and np.linalg.norm(cross) > 1e-12
        if not skew:
            normal = normal - float(normal @ zp) * zp
        dist = float(np.linalg.norm(normal))
        if skew:
            xi = unit_vector(cross)
            if dist > tol and normal @ xi < 0.0:
                xi = -xi
        elif dist > tol:
            xi = normal / dist
        else:
            xi = xp
        d[i] = float((c_prev - op) @ zp)
        off[i] = _angle_about(xp, xi, zp)
        a[i] = float((c_next - c_prev) @ xi)
        alpha[i] = _angle_about(zp, zi, xi)
        z.append(zi)
        x.append(xi)
        o.append(c_next)

    def frame(k):
        return homogeneous(np.column_stack([x[k], np.cross(z[k], x[k]), z[k]]), o[k])

    return StandardDH(a, alpha, d, off, frame(0), transform_inverse(frame(n)) @ chain.home)
