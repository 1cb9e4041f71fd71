"""
Small compiled vector helpers on 3-tuples of floats, for the kernels.

A vector is a tuple ``(x, y, z)`` (numba keeps it in registers); a 3×3 matrix is a
float array ``(3, 3)``.  Every kernel of ik_core uses these instead of writing the
arithmetic out again.
"""

from __future__ import annotations

import math

from ..numerics.jit import inline_kernel, kernel


@inline_kernel
def vec_at(c, i):
    """Return the 3-vector ``(c[i], c[i + 1], c[i + 2])`` of a flat float array."""
    return (c[i], c[i + 1], c[i + 2])


@kernel
def vec(a):
    """Return the first three entries of a float array as a vector."""
    return (a[0], a[1], a[2])


@kernel
def add(a, b):
    """Sum a + b."""
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@kernel
def sub(a, b):
    """Difference a − b."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@kernel
def scale(s, a):
    """Product s a with a scalar s."""
    return (s * a[0], s * a[1], s * a[2])


@kernel
def div(a, s):
    """Quotient a / s with a scalar s (each component divided, as numpy's ``a / s``)."""
    return (a[0] / s, a[1] / s, a[2] / s)


@kernel
def axpy(s, a, b):
    """Scaled sum s a + b."""
    return (s * a[0] + b[0], s * a[1] + b[1], s * a[2] + b[2])


@kernel
def dot(a, b):
    """Dot product aᵀb."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@kernel
def cross(a, b):
    """Cross product a × b."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@kernel
def norm(a):
    """Length |a|."""
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


@kernel
def rotate_cs(k, c, s, v):
    """
    R(k, θ) v by Rodrigues' formula (the cheat sheet's), given c = cos θ and s = sin θ.

    ``k`` a unit axis through the origin.
    """
    d = (k[0] * v[0] + k[1] * v[1] + k[2] * v[2]) * (1.0 - c)
    return (
        v[0] * c + (k[1] * v[2] - k[2] * v[1]) * s + k[0] * d,
        v[1] * c + (k[2] * v[0] - k[0] * v[2]) * s + k[1] * d,
        v[2] * c + (k[0] * v[1] - k[1] * v[0]) * s + k[2] * d,
    )


@kernel
def rotate(k, theta, v):
    """R(k, θ) v by Rodrigues' formula, k a unit axis through the origin."""
    return rotate_cs(k, math.cos(theta), math.sin(theta), v)


@kernel
def mat_vec(m, v):
    """M v for a (3, 3) (or larger: its upper-left block) float array M."""
    return (
        m[0, 0] * v[0] + m[0, 1] * v[1] + m[0, 2] * v[2],
        m[1, 0] * v[0] + m[1, 1] * v[1] + m[1, 2] * v[2],
        m[2, 0] * v[0] + m[2, 1] * v[1] + m[2, 2] * v[2],
    )


@kernel
def mat_t_vec(m, v):
    """Mᵀ v for a (3, 3) (or larger: its upper-left block) float array M."""
    return (
        m[0, 0] * v[0] + m[1, 0] * v[1] + m[2, 0] * v[2],
        m[0, 1] * v[0] + m[1, 1] * v[1] + m[2, 1] * v[2],
        m[0, 2] * v[0] + m[1, 2] * v[1] + m[2, 2] * v[2],
    )
