"""Layer 0 of ik_core: numerics (compiled root finding, the kernel settings)."""

from .polynomial import quartic_real_roots, quartic_real_roots_one

__all__ = ['quartic_real_roots', 'quartic_real_roots_one']
