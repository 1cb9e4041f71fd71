"""
Rotation matrices: elementary rotations, Rodrigues, X-Y-Z fixed angles.

Conventions (the robotics cheat sheet, "Spatial Transformation"):

* Rotation matrices act on column vectors, ``v_A = R_AB @ v_B``.
* ``rot_x``, ``rot_y``, ``rot_z`` are the elementary rotations of the robotics cheat sheet.
* ``rodrigues(k, theta)`` is Rodrigues' formula
  ``R = cθ I + (1 - cθ) k kᵀ + sθ [k]×`` for a unit axis ``k``.
* X-Y-Z *fixed* angles ``(γ, β, α)`` about the fixed X, Y, Z axes in that
  order: ``R = Rz(α) Ry(β) Rx(γ)``.  This is exactly URDF's ``rpy``
  (roll = γ, pitch = β, yaw = α).

Angles are radians.  Functions accept an array of angles and then return a
stack of matrices with the angle array's shape in front.
"""

from __future__ import annotations

import numpy as np


def _stack(c, s, rows):
    """Build a (..., 3, 3) array from a nested list of expressions."""
    out = np.empty(np.shape(c) + (3, 3))
    for i, row in enumerate(rows):
        for j, val in enumerate(row):
            out[..., i, j] = val
    return out


def rot_x(theta):
    """Rotation about the X axis by ``theta`` (the robotics cheat sheet, Rx)."""
    c, s = np.cos(theta), np.sin(theta)
    return _stack(c, s, [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(theta):
    """Rotation about the Y axis by ``theta`` (the robotics cheat sheet, Ry)."""
    c, s = np.cos(theta), np.sin(theta)
    return _stack(c, s, [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(theta):
    """Rotation about the Z axis by ``theta`` (the robotics cheat sheet, Rz)."""
    c, s = np.cos(theta), np.sin(theta)
    return _stack(c, s, [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def skew(v):
    """Return the cross-product matrix ``[v]×`` of v: its product with w is v × w."""
    v = np.asarray(v, dtype=float)
    out = np.zeros(v.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def rodrigues(axis, theta):
    """
    Rotation by ``theta`` about the unit ``axis`` (the robotics cheat sheet, Rodrigues).

    ``axis`` has shape (3,); ``theta`` is a scalar or an array, the result
    (..., 3, 3).  The axis must be a unit vector: it is not normalised here,
    so that a caller's mistake is not silently hidden (use
    :func:`unit_vector` first).
    """
    k = np.asarray(axis, dtype=float)
    theta = np.asarray(theta, dtype=float)
    c, s = np.cos(theta)[..., None, None], np.sin(theta)[..., None, None]
    kkt = np.outer(k, k)
    return c * np.eye(3) + (1.0 - c) * kkt + s * skew(k)


def rotate_about_axis(axis, theta, v):
    """
    Rotate vector(s) ``v`` about the unit ``axis`` by ``theta``.

    Rodrigues' vector form (the robotics cheat sheet):
    ``v cθ + (1 - cθ)(k·v) k + (k × v) sθ``.  Broadcasts over ``theta`` and
    ``v`` (shape (..., 3)).
    """
    k = np.asarray(axis, dtype=float)
    v = np.asarray(v, dtype=float)
    theta = np.asarray(theta, dtype=float)[..., None]
    c, s = np.cos(theta), np.sin(theta)
    return v * c + (1.0 - c) * (v @ k)[..., None] * k + np.cross(k, v) * s


def unit_vector(v, what='vector'):
    """``v / |v|``; a zero, NaN or infinite vector is a ``ValueError``."""
    v = np.asarray(v, dtype=float)
    n = np.linalg.norm(v)
    if not np.isfinite(n) or n == 0.0:
        raise ValueError(f'{what} {v.tolist()} cannot be normalised (norm {n})')
    return v / n


def perpendicular_unit(v):
    """
    Return a unit vector ⟂ the unit vector ``v``: x with its v component removed.

    When ``v`` is near x, y is taken instead of x.

    The same for a given ``v`` everywhere it is used (the wrist's reference
    vector ⟂ axis 6, the frame on a joint axis), so fast and general paths agree.
    """
    v = np.asarray(v, dtype=float)
    a = np.array([1.0, 0.0, 0.0]) if abs(v[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = a - (a @ v) * v
    return x / np.linalg.norm(x)


def xyz_fixed_to_matrix(gamma, beta, alpha):
    """
    X-Y-Z fixed angles to a matrix: ``Rz(α) Ry(β) Rx(γ)`` (the robotics cheat sheet).

    Identical to URDF ``rpy = (γ, β, α)``.
    """
    return rot_z(alpha) @ rot_y(beta) @ rot_x(gamma)


def matrix_to_xyz_fixed(R, eps=1e-12):
    """
    Inverse of :func:`xyz_fixed_to_matrix`: returns ``(γ, β, α)``.

    The general solution of the robotics cheat sheet::

        β = atan2(-r31, sqrt(r11² + r21²)),  β ∈ [-π/2, π/2]
        α = atan2(r21, r11),  γ = atan2(r32, r33)

    (with ψ = sign(cβ) = +1 because the square root makes cβ ≥ 0).  At
    ``cβ = 0`` (β = ±π/2, gimbal lock) only α ∓ γ is defined; the
    convention of Craig is used: ``α = 0`` and ``γ = ±atan2(r12, r22)``.
    """
    R = np.asarray(R, dtype=float)
    cb = np.hypot(R[0, 0], R[1, 0])
    beta = np.arctan2(-R[2, 0], cb)
    if cb > eps:
        alpha = np.arctan2(R[1, 0], R[0, 0])
        gamma = np.arctan2(R[2, 1], R[2, 2])
    elif R[2, 0] < 0.0:  # β = +π/2: R = [[0, s(γ-α), c(γ-α)], [0, c(γ-α), -s(γ-α)], ...]
        beta, alpha = np.pi / 2, 0.0
        gamma = np.arctan2(R[0, 1], R[1, 1])
    else:  # β = -π/2
        beta, alpha = -np.pi / 2, 0.0
        gamma = -np.arctan2(R[0, 1], R[1, 1])
    return float(gamma), float(beta), float(alpha)


def is_rotation_matrix(R, tol=1e-9):
    """Return True when ``R`` is 3×3, orthonormal within ``tol`` and ``det R = +1``."""
    R = np.asarray(R, dtype=float)
    if R.shape != (3, 3) or not np.all(np.isfinite(R)):
        return False
    return bool(np.allclose(R.T @ R, np.eye(3), atol=tol) and abs(np.linalg.det(R) - 1.0) < tol)
