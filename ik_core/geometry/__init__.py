"""Layer 1 of ik_core: rotations, transforms and quaternions as plain functions."""

from .quaternions import (
    quat_conjugate,
    quat_from_axis_angle,
    quat_from_matrix,
    quat_multiply,
    quat_normalize,
    quat_rotate,
    quat_slerp,
    quat_to_matrix,
    quat_unit,
)
from .rotations import (
    is_rotation_matrix,
    matrix_to_xyz_fixed,
    rodrigues,
    rot_x,
    rot_y,
    rot_z,
    rotate_about_axis,
    skew,
    perpendicular_unit,
    unit_vector,
    xyz_fixed_to_matrix,
)
from .transforms import homogeneous, transform_inverse, transform_point, translation

__all__ = [
    "homogeneous",
    "is_rotation_matrix",
    "matrix_to_xyz_fixed",
    "quat_conjugate",
    "quat_from_axis_angle",
    "quat_from_matrix",
    "quat_multiply",
    "quat_normalize",
    "quat_rotate",
    "quat_slerp",
    "quat_to_matrix",
    "quat_unit",
    "rodrigues",
    "rot_x",
    "rot_y",
    "rot_z",
    "rotate_about_axis",
    "skew",
    "transform_inverse",
    "transform_point",
    "translation",
    "perpendicular_unit",
    "unit_vector",
    "xyz_fixed_to_matrix",
]

from .dual_quaternions import (  # noqa: E402
    dq,
    dq_combined_conjugate,
    dq_conjugate,
    dq_dual_conjugate,
    dq_from_screw,
    dq_from_transform,
    dq_multiply,
    dq_norm,
    dq_to_transform,
    dq_transform_point,
    pure,
)
from .plucker import dq_transform_line, line_as_dq, line_distance, line_intersection, line_point, plucker_line  # noqa: E402

__all__ += [
    "dq",
    "dq_combined_conjugate",
    "dq_conjugate",
    "dq_dual_conjugate",
    "dq_from_screw",
    "dq_from_transform",
    "dq_multiply",
    "dq_norm",
    "dq_to_transform",
    "dq_transform_line",
    "dq_transform_point",
    "line_as_dq",
    "line_distance",
    "line_intersection",
    "line_point",
    "plucker_line",
    "pure",
]
