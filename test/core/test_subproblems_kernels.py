"""Layer 3's scalar kernels on IK-Geo-style setups; each batch against its kernel."""

import math
import os
import subprocess
import sys
import textwrap

from ik_core.subproblems import (
    pk1_rotate_onto,
    pk1_rotate_onto_one,
    pk2_plane_terms_one,
    pk2_two_axes,
    pk2_two_axes_one,
    pk3_circle_sphere,
    pk3_circle_sphere_one,
    sp4_circle_plane,
    sp4_circle_plane_one,
    sp6_two_circles,
    sp6_two_circles_one,
)
from ik_core.subproblems import setups as S
import numpy as np
import pytest

RNG = np.random.default_rng(15)
N = 400
SP6_KEYS = ('h1', 'h2', 'h3', 'h4', 'k1', 'k2', 'p1', 'p2', 'p3', 'p4', 'd1', 'd2')


def t(v):
    """Return a row as the kernels take it: a 3-tuple of Python floats."""
    return tuple(float(x) for x in v)


def wrapped(a, b):
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi)


def in_range(theta):
    return -math.pi < theta <= math.pi


def same(a, b):
    """Equal floats (NaN equal to NaN) or equal flags, and equal shapes."""
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and np.array_equal(a, b, equal_nan=a.dtype.kind == 'f')


# -- PK1
def test_pk1_kernel_recovers_the_generating_angle():
    prob = S.pk1_setup(RNG, N)
    for i in range(N):
        theta, exact, free = pk1_rotate_onto_one(t(prob['k'][i]), t(prob['p'][i]), t(prob['q'][i]))
        assert exact and not free and in_range(theta)
        assert wrapped(theta, prob['theta'][i]) < 1e-9


def test_pk1_kernel_least_squares_and_point_on_axis():
    prob = S.pk1_setup(RNG, N)
    q = prob['q'] * 1.7 + 0.3 * S.random_unit(RNG, N)
    theta = np.array(
        [pk1_rotate_onto_one(t(prob['k'][i]), t(prob['p'][i]), t(q[i])) for i in range(N)]
    )
    assert not np.any(theta[:, 1]) and not np.any(theta[:, 2])
    assert np.all(S.is_at_local_min(lambda th: S.pk1_error(dict(prob, q=q), th), theta[:, 0]))
    assert pk1_rotate_onto_one((0.0, 0.0, 1.0), (0.0, 0.0, 2.0), (0.0, 0.0, 2.0)) == (
        0.0,
        True,
        True,
    )
    assert pk1_rotate_onto_one((0.0, 0.0, 1.0), (0.0, 0.0, 2.0), (1.0, 0.0, 2.0)) == (
        0.0,
        False,
        True,
    )
    # q on the axis, p not: every θ is as close as any other, 0 returned, not free (p moves)
    assert pk1_rotate_onto_one((0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0)) == (
        0.0,
        False,
        False,
    )


def test_pk1_batch_is_the_kernel_row_by_row():
    prob = S.pk1_setup(RNG, N)
    k, p, q = prob['k'], prob['p'].copy(), prob['q'].copy()
    q[::3] = q[::3] * 1.2  # least squares
    p[1::7] = k[1::7] * 0.5  # p on the axis
    q[2::11] = k[2::11] * 0.5  # q on the axis
    b = pk1_rotate_onto(k, p, q)
    for i in range(N):
        r = pk1_rotate_onto_one(t(k[i]), t(p[i]), t(q[i]))
        assert same([b.theta[i], b.exact[i], b.free[i]], r)
    assert b.free.any() and not b.exact.all()


# -- PK2
def test_pk2_kernel_two_solutions_the_generator_among_them():
    prob = S.pk2_setup(RNG, N)
    for i in range(N):
        r = pk2_two_axes_one(t(prob['k1'][i]), t(prob['k2'][i]), t(prob['p'][i]), t(prob['q'][i]))
        count, exact = r[0], r[5]
        assert count == 2 and exact and not any(r[6:10])
        sols = [(r[1], r[2]), (r[3], r[4])]
        sub = {k: v[i:i + 1] for k, v in prob.items()}
        for (t1, t2), x in zip(sols, (r[10], r[11])):
            assert in_range(t1) and in_range(t2)
            assert S.pk2_error(sub, np.array([t1]), np.array([t2]))[0] < 1e-9
            # x is the intermediate point R(k2, θ2) p
            assert np.allclose(x, S.rotate(sub['k2'], np.array([t2]), sub['p'])[0], atol=1e-9)
        assert any(
            wrapped(t1, prob['theta1'][i]) < 1e-7 and wrapped(t2, prob['theta2'][i]) < 1e-7
            for t1, t2 in sols
        )


def test_pk2_kernel_infeasible_gives_one_closest_answer():
    prob = S.pk2_setup_ls(RNG, 100)
    for i in range(100):
        r = pk2_two_axes_one(t(prob['k1'][i]), t(prob['k2'][i]), t(prob['p'][i]), t(prob['q'][i]))
        assert (
            r[0] == 1
            and not r[5]
            and math.isnan(r[3])
            and math.isnan(r[4])
            and all(math.isnan(c) for c in r[11])
        )
        sub = {k: v[i:i + 1] for k, v in prob.items()}
        e0 = S.pk2_error(sub, np.array([r[1]]), np.array([r[2]]))[0]
        for d1, d2 in ((1e-5, 0), (-1e-5, 0), (0, 1e-5), (0, -1e-5)):
            assert e0 <= S.pk2_error(sub, np.array([r[1] + d1]), np.array([r[2] + d2]))[0] + 1e-12


def test_pk2_kernel_tangent_coincident_axes_and_points_on_axes():
    z, x, y = (0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)
    # tangent: p = x̂ on axis 2, q = ŷ: γ² = 0, one solution x = p, exact
    r = pk2_two_axes_one(z, x, x, y)
    assert (
        r[0] == 1
        and r[5]
        and r[1] == pytest.approx(math.pi / 2)
        and r[2] == 0.0
        and r[7]
        and math.isnan(r[3])
    )
    # coincident (here opposite) axes: θ2 = 0 and free, θ1 carries the rotation, x = p
    p, q = (1.0, 0.0, 0.5), (0.0, 1.0, 0.5)
    r = pk2_two_axes_one(z, (0.0, 0.0, -1.0), p, q)
    assert r[0] == 1 and r[5] and r[2] == 0.0 and r[7] and not r[6]
    assert r[1] == pytest.approx(math.pi / 2) and r[10] == p and all(math.isnan(c) for c in r[11])
    # |p| ≠ |q|: the direction-aligning angles, not exact
    r = pk2_two_axes_one(z, x, (0.0, 0.0, 1.0), (0.0, 2.0, 0.0))
    assert r[0] == 2 and not r[5]


def test_pk2_plane_terms_equal_the_docstring_formulas_where_those_are_well_conditioned():
    u, v, b = RNG.uniform(-1, 1, (3, 200))
    s2 = 1.0 - b * b  # |k1 × k2|² for unit axes
    rows = np.array([pk2_plane_terms_one(*map(float, args)) for args in zip(u, v, b, s2)])
    ok = s2 > 0.1
    a_ref, b_ref = (u - b * v) / s2, (v - b * u) / s2
    m_ref = a_ref**2 + b_ref**2 + 2 * a_ref * b_ref * b
    assert np.allclose(
        rows[ok], np.stack([a_ref, b_ref, m_ref], axis=1)[ok], rtol=1e-12, atol=1e-12
    )


def test_pk2_batch_is_the_kernel_row_by_row():
    prob = S.pk2_setup(RNG, N)
    ls = S.pk2_setup_ls(RNG, N // 8)
    for key in ('k1', 'k2', 'p', 'q'):
        prob[key][: N // 8] = ls[key]
    k1, k2, p, q = prob['k1'], prob['k2'], prob['p'], prob['q']
    sign = np.where(RNG.random((N // 8, 1)) < 0.5, 1.0, -1.0)
    k2[N // 8:N // 4] = k1[N // 8:N // 4] * sign  # coincident axes
    p[N // 4:N // 4 + 10] = k2[N // 4:N // 4 + 10]  # p on axis 2
    q[N // 4 + 10:N // 4 + 20] *= 1.5  # |p| ≠ |q|
    b = pk2_two_axes(k1, k2, p, q)
    for i in range(N):
        r = pk2_two_axes_one(t(k1[i]), t(k2[i]), t(p[i]), t(q[i]))
        assert r[0] == np.isfinite(b.theta1[i]).sum()
        assert same([b.theta1[i, 0], b.theta2[i, 0], b.theta1[i, 1], b.theta2[i, 1]], r[1:5])
        assert same(
            [b.exact[i], b.free1[i, 0], b.free2[i, 0], b.free1[i, 1], b.free2[i, 1]], r[5:10]
        )
        assert same(b.x[i], [r[10], r[11]])
    one = pk2_two_axes(k1[0], k2[0], p[0], q[0])
    assert one.theta1.shape == (1, 2) and one.x.shape == (1, 2, 3)


# -- PK3
def _pk3(prob, i):
    return pk3_circle_sphere_one(
        t(prob['k'][i]), t(prob['p'][i]), t(prob['q'][i]), float(prob['delta'][i])
    )


def test_pk3_kernel_recovers_the_generating_angle():
    prob = S.pk3_setup(RNG, N)
    for i in range(N):
        count, ta, tb, exact, free = _pk3(prob, i)
        assert exact and not free and count == 2 and in_range(ta) and in_range(tb)
        assert min(wrapped(ta, prob['theta'][i]), wrapped(tb, prob['theta'][i])) < 1e-6


def test_pk3_kernel_tangent_infeasible_and_free():
    prob = S.pk3_setup_tangent(RNG, 200)
    for i in range(200):
        count, ta, tb, exact, free = _pk3(prob, i)
        assert exact and not free
        assert S.pk3_error({k: v[i:i + 1] for k, v in prob.items()}, np.array([ta]))[0] < 1e-7
        assert count == 1 and math.isnan(tb) or wrapped(ta, tb) < 1e-6
    prob = S.pk3_setup_ls(RNG, 200)
    theta = []
    for i in range(200):
        count, ta, tb, exact, free = _pk3(prob, i)
        assert count == 1 and math.isnan(tb) and not exact and not free
        theta.append(ta)
    assert np.all(S.is_at_local_min(lambda th: S.pk3_error(prob, th), np.array(theta)))
    z = (0.0, 0.0, 1.0)
    r = pk3_circle_sphere_one(
        z, z, (1.0, 0.0, 1.0), 1.0
    )  # p on the axis, at distance 1 from q whatever θ
    assert r[0] == 1 and r[1] == 0.0 and math.isnan(r[2]) and r[3] and r[4]
    r = pk3_circle_sphere_one(z, z, (1.0, 0.0, 1.0), 3.0)
    assert r[0] == 1 and r[1] == 0.0 and not r[3] and r[4]


def test_pk3_batch_is_the_kernel_row_by_row_and_broadcasts():
    prob = S.pk3_setup(RNG, N)
    for src in (S.pk3_setup_tangent(RNG, N // 8), S.pk3_setup_ls(RNG, N // 8)):
        for key in ('k', 'p', 'q', 'delta'):
            prob[key][: N // 8] = src[key]
        prob = {key: np.roll(v, N // 8, axis=0) for key, v in prob.items()}
    prob['p'][-10:] = prob['k'][-10:] * 0.3  # p on the axis
    b = pk3_circle_sphere(prob['k'], prob['p'], prob['q'], prob['delta'])
    for i in range(N):
        r = _pk3(prob, i)
        assert r[0] == np.isfinite(b.theta[i]).sum()
        assert same([*b.theta[i], b.exact[i], b.free[i]], r[1:])
    k, p, q = (t(prob[key][0]) for key in ('k', 'p', 'q'))
    b = pk3_circle_sphere(k, p, q, prob['delta'])  # one circle, N distances
    assert b.theta.shape == (N, 2)
    for i in range(N):
        r = pk3_circle_sphere_one(k, p, q, float(prob['delta'][i]))
        assert same([*b.theta[i], b.exact[i], b.free[i]], r[1:])


# -- SP4
def _sp4(prob, i):
    return sp4_circle_plane_one(
        t(prob['h'][i]), t(prob['k'][i]), t(prob['p'][i]), float(prob['d'][i])
    )


def test_sp4_kernel_exact_tangent_infeasible_free():
    prob = S.sp4_setup(RNG, N)
    for i in range(N):
        count, ta, tb, exact, free = _sp4(prob, i)
        assert exact and not free and count == 2 and in_range(ta) and in_range(tb)
        assert min(wrapped(ta, prob['theta'][i]), wrapped(tb, prob['theta'][i])) < 1e-6
    # tangent: d at the top of the circle's heights, e = √(A² + B²): one exact solution, or, where
    # the
    # rounding of d leaves the tangent a hair inside, two within √ε of it (finalize merges them)
    h = k = None
    for i in range(50):
        h, k, p = (t(v) for v in (prob['h'][i], prob['k'][i], prob['p'][i]))
        kp = np.dot(k, p)
        A, B = np.dot(h, np.subtract(p, kp * np.array(k))), np.dot(h, np.cross(k, p))
        count, ta, tb, exact, free = sp4_circle_plane_one(
            h, k, p, float(np.dot(h, k) * kp + math.hypot(A, B))
        )
        assert exact and not free and wrapped(ta, math.atan2(B, A)) < 1e-7
        assert (count == 1 and math.isnan(tb)) or (
            count == 2 and wrapped(tb, math.atan2(B, A)) < 1e-7
        )
    ls = S.sp4_setup_ls(RNG, 200)
    theta = []
    for i in range(200):
        count, ta, tb, exact, free = _sp4(ls, i)
        assert count == 1 and not exact and not free
        theta.append(ta)
    assert np.all(S.is_at_local_min(lambda th: S.sp4_error(ls, th), np.array(theta)))
    z = (0.0, 0.0, 1.0)
    assert sp4_circle_plane_one(z, z, (1.0, 0.0, 0.5), 0.5)[3:] == (True, True)
    assert sp4_circle_plane_one(z, z, (1.0, 0.0, 0.5), 0.7)[3:] == (False, True)


def test_sp4_batch_is_the_kernel_row_by_row():
    prob = S.sp4_setup(RNG, N)
    ls = S.sp4_setup_ls(RNG, N // 8)
    for key in ('h', 'k', 'p', 'd'):
        prob[key][: N // 8] = ls[key]
    prob['k'][-10:] = prob['h'][-10:]  # height independent of θ
    b = sp4_circle_plane(prob['h'], prob['k'], prob['p'], prob['d'])
    for i in range(N):
        r = _sp4(prob, i)
        assert r[0] == np.isfinite(b.theta[i]).sum()
        assert same([*b.theta[i], b.exact[i], b.free[i]], r[1:])


# -- SP6
def _sp6(prob, i):
    args = [t(prob[k][i]) for k in SP6_KEYS[:10]] + [float(prob['d1'][i]), float(prob['d2'][i])]
    return sp6_two_circles_one(*args)


def test_sp6_kernel_recovers_the_generating_angles():
    prob = S.sp6_setup(RNG, N)
    for i in range(N):
        r = _sp6(prob, i)
        count, exact, degenerate = r[0], r[9], r[10]
        pairs = [(r[1 + 2 * j], r[2 + 2 * j]) for j in range(4)]
        found = [(t1, t2) for t1, t2 in pairs if not math.isnan(t1)]
        assert exact and not degenerate and count == len(found) >= 1
        sub = {k: v[i:i + 1] for k, v in prob.items()}
        for t1, t2 in found:
            assert in_range(t1) and in_range(t2)
            assert S.sp6_error(sub, np.array([t1]), np.array([t2]))[0] < 1e-8
        assert any(
            wrapped(t1, prob['theta1'][i]) < 1e-6 and wrapped(t2, prob['theta2'][i]) < 1e-6
            for t1, t2 in found
        )


def test_sp6_kernel_infeasible_and_degenerate():
    ls = S.sp6_setup_ls(RNG, 50)
    for i in range(50):
        r = _sp6(ls, i)
        assert r[0] == 0 and not r[9] and not r[10] and all(math.isnan(x) for x in r[1:9])
    prob = S.sp6_setup(RNG, 5)
    for key in ('p1', 'p2', 'p3', 'p4'):
        prob[key] = (prob['k1'] if key in ('p1', 'p3') else prob['k2']) * 0.7
    for i in range(5):
        r = _sp6(prob, i)
        assert r[0] == 0 and not r[9] and r[10]


def test_sp6_batch_is_the_kernel_row_by_row():
    n = 100
    prob = S.sp6_setup(RNG, n)
    ls = S.sp6_setup_ls(RNG, n // 8)
    for key in SP6_KEYS:
        prob[key][: n // 8] = ls[key]
    for key in ('p1', 'p2', 'p3', 'p4'):  # degenerate: every p on its axis
        prob[key][-5:] = (prob['k1'] if key in ('p1', 'p3') else prob['k2'])[-5:] * 0.7
    b = sp6_two_circles(*(prob[key] for key in SP6_KEYS))
    for i in range(n):
        r = _sp6(prob, i)
        assert r[0] == np.isfinite(b.theta1[i]).sum()
        assert same(np.stack([b.theta1[i], b.theta2[i]], axis=1).ravel(), r[1:9])
        assert same([b.exact[i], b.degenerate[i]], r[9:])


_PLAIN_PYTHON = textwrap.dedent("""
    import numpy as np
    from ik_core.subproblems import pk2_two_axes, pk3_circle_sphere, sp4_circle_plane
    from ik_core.subproblems import sp6_two_circles
    from ik_core.subproblems import setups as S
    from ik_core.subproblems.pk2_two_axes import pk2_two_axes_one
    assert hasattr(pk2_two_axes_one, 'py_func') == COMPILED  # a numba dispatcher, or the function
    rng = np.random.default_rng(5)
    out = {}
    p = S.pk2_setup(rng, 40)
    r = pk2_two_axes(p['k1'], p['k2'], p['p'], p['q'])
    out['pk2'] = np.concatenate([r.theta1, r.theta2], axis=1)
    p = S.pk3_setup_tangent(rng, 40)
    out['pk3'] = pk3_circle_sphere(p['k'], p['p'], p['q'], p['delta']).theta
    p = S.sp4_setup(rng, 40)
    out['sp4'] = sp4_circle_plane(p['h'], p['k'], p['p'], p['d']).theta
    p = S.sp6_setup(rng, 40)
    r = sp6_two_circles(*(p[k] for k in KEYS))
    out['sp6'] = np.concatenate([r.theta1, r.theta2], axis=1)
    np.savez(PATH, **out)
""")


def test_kernels_run_as_plain_python_with_jit_disabled_and_agree(tmp_path):
    """``NUMBA_DISABLE_JIT=1`` (debugging) runs the kernels as Python: the compiled answers."""
    results = {}
    for jit in ('0', '1'):
        path = str(tmp_path / f'jit{jit}.npz')
        code = f'KEYS, PATH, COMPILED = {SP6_KEYS!r}, {path!r}, {jit == "0"}\n' + _PLAIN_PYTHON
        env = dict(os.environ, NUMBA_DISABLE_JIT=jit)
        subprocess.run([sys.executable, '-c', code], check=True, env=env, timeout=300)
        results[jit] = np.load(path)
    for key in results['0'].files:
        a, b = results['0'][key], results['1'][key]
        assert np.array_equal(np.isnan(a), np.isnan(b)), key
        assert np.allclose(a, b, atol=1e-9, equal_nan=True), key
