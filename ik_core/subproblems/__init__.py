"""
Layer 3 of ik_core: subproblems, each returning every solution plus exactness flags.

* :func:`pk1_rotate_onto` — PK1, rotate p onto q about one axis (the lecture *Inverse Kinematics of
  3R Robots*)
* :func:`pk2_two_axes` — PK2, two intersecting axes (the lecture *Inverse Kinematics of 3R Robots*)
* :func:`pk3_circle_sphere` — PK3, a rotated point at a distance (the lecture *Inverse Kinematics
  of 3R Robots*)
* :func:`sp4_circle_plane` — rotated point at a height along a direction (beyond the 3R lecture)
* :func:`sp6_two_circles` — two angles in two circle–plane equations (beyond the 3R lecture)

Each is a compiled scalar kernel for one problem (the same name with ``_one``:
tuples in, a flat tuple out; kernels call these) and a batch function that runs
that kernel over broadcast arrays in a ``prange`` loop.  Conventions in :mod:`._common`.
"""

from ._common import PK_TOL
from .pk1_point_registration import pk1_rotate_onto, pk1_rotate_onto_one, PK1Result
from .pk2_two_axes import pk2_plane_terms_one, pk2_two_axes, pk2_two_axes_one, PK2Result
from .pk3_circle_sphere import pk3_circle_sphere, pk3_circle_sphere_one, PK3Result
from .sp4_circle_plane import sp4_circle_plane, sp4_circle_plane_one, SP4Result
from .sp6_two_circles import sp6_two_circles, sp6_two_circles_one, SP6Result

__all__ = [
    'PK_TOL',
    'PK1Result',
    'PK2Result',
    'PK3Result',
    'SP4Result',
    'SP6Result',
    'pk1_rotate_onto',
    'pk1_rotate_onto_one',
    'pk2_plane_terms_one',
    'pk2_two_axes',
    'pk2_two_axes_one',
    'pk3_circle_sphere',
    'pk3_circle_sphere_one',
    'sp4_circle_plane',
    'sp4_circle_plane_one',
    'sp6_two_circles',
    'sp6_two_circles_one',
]
