"""
Per-branch flags: bit masks in the kernels, names in results.

Below every layer that sets them (the solvers' kernels) or reads them (branches,
the node), so that no layer imports one above it.

* ``joint{i}_free`` — joint i does not affect the target here (infinitely
  many solutions); the value returned is a documented representative.
* ``double_root`` — two solution branches merged (a tangent, near-singular configuration).
* ``wrist_singular`` — a 6R spherical wrist with axes 4 and 6 aligned: only
  q4 + q6 is determined (q4 = 0 is returned, with ``joint4_free``).
* ``refined`` — found on the idealized geometry of a near-degenerate chain
  and polished on the true chain.
* ``polished`` — the general 6R elimination's branch needed Newton steps on the
  FK equations larger than rounding cleanup (an ill-conditioned root).
"""

from __future__ import annotations

import functools

import numpy as np

from .numerics.jit import inline_kernel

# the FK check's modes (model.poe_kernel.fk_residual's ``is_pose``): the tool point, the whole
# pose, or
# the tool point and the tool's attitude (the base axis seen from the tool: the arms with a base
# yaw and fewer than six joints); a family's plan names its mode, the finalize kernels read it
CHECK_POINT, CHECK_POSE, CHECK_ATTITUDE = 0, 1, 2

DOUBLE_ROOT = 1
WRIST_SINGULAR = 2
REFINED = 4
POLISHED = 64
_JOINT_FREE_SHIFT = 8


@inline_kernel
def joint_free_flag(i):
    """
    Bit for "joint i (0-based) is free at this branch".

    Inlined into the kernels; Python code (no compile) shifts ``1`` by ``_JOINT_FREE_SHIFT + i``.
    """
    return 1 << (_JOINT_FREE_SHIFT + i)


def joint_free_bit(i):
    """Bit for "joint i (0-based) is free at this branch", in Python (no compile)."""
    return 1 << (_JOINT_FREE_SHIFT + i)


@functools.lru_cache(maxsize=4096)
def flag_names(bits: int, n: int) -> frozenset:
    """
    Return the names of the flag bits set in ``bits`` for an n-joint chain.

    The names are cached: a solve meets a handful of distinct values.
    """
    names = set()
    if bits & DOUBLE_ROOT:
        names.add('double_root')
    if bits & WRIST_SINGULAR:
        names.add('wrist_singular')
    if bits & REFINED:
        names.add('refined')
    if bits & POLISHED:
        names.add('polished')
    for i in range(n):
        if bits & (1 << (_JOINT_FREE_SHIFT + i)):
            names.add(f'joint{i + 1}_free')
    return frozenset(names)


def remap_joint_flags(bits, joints):
    """
    Flag bits (int64 array) of a chain derived from another, in the other's joint numbers.

    ``joints[r]`` is the 0-based joint of the other chain that joint r is (a reversed chain:
    ``n - 1 - r``; a chain with held joints: the free joints' indices).  The ``joint{r}_free``
    bits move to ``joints[r]``; the other bits stay.
    """
    bits = np.asarray(bits, dtype=np.int64)
    # no joint flag (the usual case): nothing to move; for the few rows of one target a Python scan
    # costs a tenth of np.any's reduction
    if bits.size <= 64:
        if not any(b >> _JOINT_FREE_SHIFT for b in bits.ravel().tolist()):
            return bits
    elif not np.any(bits >> _JOINT_FREE_SHIFT):
        return bits
    mask = 0
    out = np.zeros_like(bits)
    for r, j in enumerate(joints):
        b = 1 << (_JOINT_FREE_SHIFT + r)
        mask |= b
        out |= np.where(bits & b, np.int64(1 << (_JOINT_FREE_SHIFT + int(j))), np.int64(0))
    return out | (bits & ~np.int64(mask))


def singular_branches(bits):
    """
    Return where flag bits mark a singular branch: some joint free, or a singular wrist.

    ``bits``: an int64 array (any shape) of flag bits; returns a bool array of that shape.  The
    same branches whose flag names end in ``_free`` or are ``wrist_singular``.
    """
    bits = np.asarray(bits, dtype=np.int64)
    return ((bits >> _JOINT_FREE_SHIFT) != 0) | ((bits & WRIST_SINGULAR) != 0)
