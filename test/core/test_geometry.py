"""
Layer 1: rotations, X-Y-Z fixed angles, transforms, quaternions.

SLERP (the robotics cheat sheet).
"""

from hypothesis import given, settings
from hypothesis import strategies as st
from ik_core.geometry import (
    homogeneous,
    matrix_to_xyz_fixed,
    quat_conjugate,
    quat_from_axis_angle,
    quat_from_matrix,
    quat_multiply,
    quat_rotate,
    quat_slerp,
    quat_to_matrix,
    rodrigues,
    rot_x,
    rot_y,
    rot_z,
    rotate_about_axis,
    transform_inverse,
    transform_point,
    unit_vector,
    xyz_fixed_to_matrix,
)
import numpy as np
import pytest

angles = st.floats(-np.pi, np.pi, allow_nan=False)
RNG = np.random.default_rng(2)


def random_unit(rng=RNG):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def test_elementary_rotations_match_seed_matrices():
    t = 0.3
    c, s = np.cos(t), np.sin(t)
    assert np.allclose(rot_x(t), [[1, 0, 0], [0, c, -s], [0, s, c]])
    assert np.allclose(rot_y(t), [[c, 0, s], [0, 1, 0], [-s, 0, c]])
    assert np.allclose(rot_z(t), [[c, -s, 0], [s, c, 0], [0, 0, 1]])


def test_elementary_rotations_batch_shape():
    assert rot_z(np.zeros((5, 2))).shape == (5, 2, 3, 3)


@given(angles)
def test_rodrigues_about_coordinate_axes_is_elementary(t):
    assert np.allclose(rodrigues([1, 0, 0], t), rot_x(t), atol=1e-15)
    assert np.allclose(rodrigues([0, 1, 0], t), rot_y(t), atol=1e-15)
    assert np.allclose(rodrigues([0, 0, 1], t), rot_z(t), atol=1e-15)


def test_rodrigues_matches_seed_matrix_and_vector_form():
    k, t = random_unit(), 1.1
    c, s, v = np.cos(t), np.sin(t), 1 - np.cos(t)
    kx, ky, kz = k
    seed = np.array(
        [
            [kx * kx * v + c, kx * ky * v - kz * s, kx * kz * v + ky * s],
            [kx * ky * v + kz * s, ky * ky * v + c, ky * kz * v - kx * s],
            [kx * kz * v - ky * s, ky * kz * v + kx * s, kz * kz * v + c],
        ]
    )
    assert np.allclose(rodrigues(k, t), seed, atol=1e-15)
    p = RNG.normal(size=3)
    assert np.allclose(rotate_about_axis(k, t, p), seed @ p)
    R = rodrigues(k, t)
    assert np.allclose(R.T @ R, np.eye(3)) and np.isclose(np.linalg.det(R), 1.0)


def test_unit_vector_rejects_zero_and_nan():
    with pytest.raises(ValueError):
        unit_vector([0, 0, 0])
    with pytest.raises(ValueError):
        unit_vector([np.nan, 0, 1])


@settings(max_examples=200)
@given(angles, st.floats(-np.pi / 2 + 1e-6, np.pi / 2 - 1e-6), angles)
def test_xyz_fixed_round_trip(g, b, a):
    R = xyz_fixed_to_matrix(g, b, a)
    assert np.allclose(xyz_fixed_to_matrix(*matrix_to_xyz_fixed(R)), R, atol=1e-9)
    g2, b2, a2 = matrix_to_xyz_fixed(R)
    assert np.isclose(b2, b, atol=1e-6)


def test_xyz_fixed_matches_seed_closed_form():
    g, b, a = 0.3, -0.7, 1.9
    ca, sa, cb, sb, cg, sg = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(g), np.sin(g)
    seed = np.array(
        [
            [ca * cb, ca * sb * sg - sa * cg, ca * sb * cg + sa * sg],
            [sa * cb, sa * sb * sg + ca * cg, sa * sb * cg - ca * sg],
            [-sb, cb * sg, cb * cg],
        ]
    )
    assert np.allclose(xyz_fixed_to_matrix(g, b, a), seed)


@pytest.mark.parametrize('beta', [np.pi / 2, -np.pi / 2])
def test_xyz_fixed_gimbal_lock(beta):
    """cβ = 0: only α ∓ γ is defined; α = 0 is returned and the matrix is reproduced."""
    R = xyz_fixed_to_matrix(0.4, beta, 1.3)
    g, b, a = matrix_to_xyz_fixed(R)
    assert a == 0.0 and np.isclose(b, beta)
    assert np.allclose(xyz_fixed_to_matrix(g, b, a), R, atol=1e-12)


def test_transform_inverse_and_compound():
    T1 = homogeneous(rodrigues(random_unit(), 0.7), RNG.normal(size=3))
    T2 = homogeneous(rodrigues(random_unit(), -2.0), RNG.normal(size=3))
    assert np.allclose(transform_inverse(T1) @ T1, np.eye(4), atol=1e-14)
    p = RNG.normal(size=3)
    assert np.allclose(transform_point(T1 @ T2, p), transform_point(T1, transform_point(T2, p)))
    batch = np.stack([T1, T2])
    assert np.allclose(transform_inverse(batch)[1], transform_inverse(T2))


def test_quaternion_product_matches_matrix_product():
    p = quat_from_axis_angle(random_unit(), 0.9)
    q = quat_from_axis_angle(random_unit(), -2.2)
    assert np.allclose(quat_to_matrix(quat_multiply(p, q)), quat_to_matrix(p) @ quat_to_matrix(q))
    assert np.allclose(quat_multiply(q, quat_conjugate(q)), [0, 0, 0, 1])


def test_quaternion_matches_rodrigues_and_rotates_vectors():
    k, t = random_unit(), 2.5
    q = quat_from_axis_angle(k, t)
    assert np.allclose(quat_to_matrix(q), rodrigues(k, t))
    v = RNG.normal(size=3)
    assert np.allclose(quat_rotate(q, v), rodrigues(k, t) @ v)


@pytest.mark.parametrize('t', [0.0, 1e-9, 0.5, np.pi - 1e-9, np.pi])
def test_quat_from_matrix_round_trip_including_half_turns(t):
    for k in (random_unit(), np.array([1.0, 0, 0]), np.array([0, 1.0, 0]), np.array([0, 0, 1.0])):
        R = rodrigues(k, t)
        q = quat_from_matrix(R)
        assert np.isclose(np.linalg.norm(q), 1.0)
        assert np.allclose(quat_to_matrix(q), R, atol=1e-12)


def test_slerp_endpoints_and_constant_speed():
    k = random_unit()
    q1 = quat_from_axis_angle(k, 0.2)
    q2 = quat_from_axis_angle(k, 1.4)
    mus = np.linspace(0, 1, 7)
    qs = quat_slerp(q1, q2, mus)
    assert np.allclose(qs[0], q1) and np.allclose(qs[-1], q2)
    for mu, q in zip(mus, qs):
        assert np.allclose(q, quat_from_axis_angle(k, 0.2 + mu * 1.2))


def test_slerp_matches_seed_formula():
    q1 = quat_from_axis_angle(random_unit(), 0.3)
    q2 = quat_from_axis_angle(random_unit(), 2.0)
    if q1 @ q2 < 0:
        q2 = -q2
    th = np.arccos(q1 @ q2)
    mu = 0.37
    seed = np.sin((1 - mu) * th) / np.sin(th) * q1 + np.sin(mu * th) / np.sin(th) * q2
    assert np.allclose(quat_slerp(q1, q2, mu), seed)


def test_slerp_takes_short_path_for_opposite_hemisphere():
    k = np.array([0, 0, 1.0])
    q1 = quat_from_axis_angle(k, 0.1)
    q2 = -quat_from_axis_angle(k, 0.5)  # same rotation as +, other hemisphere
    mid = quat_slerp(q1, q2, 0.5)
    assert np.allclose(quat_to_matrix(mid), rot_z(0.3))


def test_slerp_antipodal_is_the_same_rotation():
    q = quat_from_axis_angle(random_unit(), 1.0)
    out = quat_slerp(q, -q, np.linspace(0, 1, 5))
    assert np.all(np.isfinite(out))
    for r in out:
        assert np.allclose(quat_to_matrix(r), quat_to_matrix(q))


def test_slerp_near_parallel_stays_unit_and_finite():
    k = random_unit()
    q1 = quat_from_axis_angle(k, 0.5)
    q2 = quat_from_axis_angle(k, 0.5 + 1e-12)
    out = quat_slerp(q1, q2, np.linspace(0, 1, 5))
    assert np.all(np.isfinite(out))
    assert np.allclose(np.linalg.norm(out, axis=1), 1.0)
    assert np.allclose(out[2], q1, atol=1e-11)


def test_is_rotation_matrix():
    from ik_core.geometry import is_rotation_matrix

    assert is_rotation_matrix(rodrigues(random_unit(), 0.4))
    assert not is_rotation_matrix(np.diag([1.0, 1.0, -1.0]))  # a reflection
    assert not is_rotation_matrix(np.full((3, 3), np.nan))


def test_perpendicular_unit_is_unit_and_perpendicular():
    from ik_core.geometry import perpendicular_unit

    rng = np.random.default_rng(12)
    for v in list(rng.normal(size=(200, 3))) + [
        np.array([1.0, 0, 0]),
        np.array([0, 0, -1.0]),
        np.array([0.95, 0.3122, 0]),
    ]:
        v = v / np.linalg.norm(v)
        x = perpendicular_unit(v)
        assert abs(np.linalg.norm(x) - 1.0) < 1e-15 and abs(x @ v) < 1e-15


def test_quaternions_of_any_finite_size_normalise_without_overflow_or_underflow():
    from ik_core.geometry import quat_normalize

    half = np.array([0.5, -0.5, 0.5, 0.5])
    for scale in (1e200, 1e300, 1.7e308, 1e-200, 1e-310, 5e-324 / 0.5):
        u = quat_normalize(half * scale)
        assert np.allclose(u, half, atol=1e-15), scale
    # norm 2e308: a plain norm overflows
    assert np.allclose(quat_normalize([1e308, 1e308, 1e308, 1e308]), [0.5] * 4)
    stack = quat_normalize([[0, 0, 0, 3.0], [0, 4.0, 0, 0]])
    assert np.allclose(stack, [[0, 0, 0, 1], [0, 1, 0, 0]])


def test_zero_and_non_finite_quaternions_are_refused_in_their_own_words():
    from ik_core.geometry import quat_normalize, quat_unit

    with pytest.raises(ValueError, match='^zero quaternion'):
        quat_normalize([0.0, 0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match='^quaternion not finite: \\[nan'):
        quat_normalize([np.nan, 0.0, 0.0, 1.0])
    with pytest.raises(ValueError, match='^quaternion #2: zero quaternion'):
        quat_normalize([[0, 0, 0, 1.0], [1.0, 0, 0, 0], [0, 0, 0, 0]])
    u, reasons = quat_unit([[0, 0, 0, 1.0], [np.inf, 0, 0, 1.0], [0.0, 0, 0, -0.0]])
    assert reasons[0] == '' and 'not finite' in reasons[1]
    assert reasons[2].startswith('zero quaternion')
    assert np.all(np.isnan(u[1:])) and np.allclose(u[0], [0, 0, 0, 1])


def test_outside_text_is_shortened_and_made_printable():
    from ik_core.text import shorten, shorten_all, TEXT_LIMIT

    assert shorten('base_link') == 'base_link'
    long = 'x' * 1_000_000
    assert shorten(long) == 'x' * TEXT_LIMIT + '…(1000000 chars)'
    assert shorten('a\n[ERROR] forged') == 'a\\n[ERROR] forged'
    assert shorten_all(['j'] * 100).endswith('…(100 in all)]')
    assert len(shorten_all([long] * 100)) < 1000
