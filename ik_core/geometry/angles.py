"""Angle wrapping: the one convention of ik_core, ``(-π, π]``.

:func:`wrap` is a scalar kernel (kernels call it); :func:`wrap_angle` is the same
function compiled as a numpy ufunc, for arrays of any shape (NaN stays NaN).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from ..numerics.jit import kernel

TWO_PI = 2.0 * math.pi


def _wrap(a):
    """The angle a wrapped to (-π, π]: a − 2πk for the integer k that puts it there."""
    if a != a:
        return a  # NaN (an absent candidate) stays NaN, without a floating-point warning
    w = a - TWO_PI * np.floor((a + math.pi) / TWO_PI)  # [-π, π); np.floor stays a float (math.floor is an int)
    return math.pi if w == -math.pi else w


wrap = kernel(_wrap)
wrap_angle = numba.vectorize(['float64(float64)'], cache=True)(_wrap)
