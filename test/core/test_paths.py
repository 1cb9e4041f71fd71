"""Layer 5 paths: samplers, SLERP poses, timing, and branch continuity reports."""

from ik_core import Chain, load_urdf, solve_batch
from ik_core.branches import BatchSolution, continuous_joints, joint_difference
from ik_core.geometry import quat_from_axis_angle, quat_to_matrix, rot_z
from ik_core.paths import (
    arc_through,
    continuous_trajectory,
    finite_difference_velocities,
    follow_branches,
    sample_arc,
    sample_arc_center,
    sample_line,
    sample_polyline,
    sample_polyline_poses,
    timestamps,
)
from ik_core.presets import CUSTOM_3R_ARC, preset, PRESETS
import numpy as np
import pytest

from .kinematics_data import URDF_DIR

RNG = np.random.default_rng(8)


def test_line_and_polyline_spacing():
    pts = sample_line([0, 0, 0], [1, 2, 2], 50)
    assert pts.shape == (51, 3) and np.allclose(np.diff(np.linalg.norm(pts, axis=1)), 3 / 50)
    corners = np.array([[0, 0, 0], [1, 0, 0], [1, 3, 0.0]])
    per = sample_polyline(corners, 10)
    assert (
        per.shape == (21, 3)
        and np.allclose(per[10], corners[1])
        and np.allclose(per[-1], corners[-1])
    )
    even = sample_polyline(corners, 8, per_segment=False)  # total length 4: equal parts of 0.5
    assert even.shape == (9, 3)
    seg = np.linalg.norm(np.diff(even, axis=0), axis=1)
    assert np.allclose(seg[[0, 1, 3, 4, 5, 6, 7]], 0.5)  # the corner splits one part
    with pytest.raises(ValueError):
        sample_polyline([[0, 0, 0]], 5)


def test_arc_through_three_points_hits_all_three_with_equal_spacing():
    for _ in range(50):
        a, b, c = RNG.normal(size=(3, 3))
        pts = sample_arc(a, b, c, 200)
        assert np.allclose(pts[0], a) and np.allclose(pts[-1], c)
        step = np.linalg.norm(pts[1] - pts[0])
        # via lies on the arc, between two samples
        assert np.min(np.linalg.norm(pts - b, axis=1)) <= step
        center, axis, angle = arc_through(a, b, c)
        r = np.linalg.norm(pts - center, axis=1)
        assert np.allclose(r, r[0])
        assert np.allclose(
            np.linalg.norm(np.diff(pts, axis=0), axis=1), np.linalg.norm(pts[1] - pts[0])
        )
        fine = sample_arc_center(center, axis, a, angle, 4000)
        assert np.min(np.linalg.norm(fine - b, axis=1)) <= np.linalg.norm(fine[1] - fine[0])
    with pytest.raises(ValueError, match='collinear'):
        sample_arc([0, 0, 0], [1, 1, 1], [2, 2, 2])


def test_slerp_poses_endpoints_and_midpoint():
    A, B = np.eye(4), np.eye(4)
    B[:3, :3] = rot_z(1.2)
    B[:3, 3] = [1, 0, 0]
    poses = sample_polyline_poses(np.stack([A, B]), 4)
    assert np.allclose(poses[0], A) and np.allclose(poses[-1], B)
    assert np.allclose(poses[2][:3, :3], rot_z(0.6)) and np.allclose(poses[2][:3, 3], [0.5, 0, 0])
    C = np.eye(4)
    C[:3, :3] = quat_to_matrix(quat_from_axis_angle([1, 0, 0], 0.4))
    held = sample_polyline_poses(np.stack([C, C]), 5)
    assert np.allclose(held[:, :3, :3], C[:3, :3])


def test_timestamps_and_velocities():
    t = timestamps(5, 50.0)
    assert np.allclose(t, [0, 0.02, 0.04, 0.06, 0.08])
    q = np.stack([np.sin(t), 2 * t], axis=1)
    v = finite_difference_velocities(q, t)
    assert np.allclose(v[:, 1], 2.0)
    with pytest.raises(ValueError):
        timestamps(3, 0.0)
    limits = np.array([[-np.inf, np.inf], [-1.0, 1.0]])
    jumpy = np.array([[3.1, 0.0], [-3.1, 0.0]])
    assert np.allclose(continuous_trajectory(jumpy, limits)[1, 0], 2 * np.pi - 3.1)


def test_custom_3r_arc_crosses_a_branch_merge_and_the_report_names_it():
    chain = load_urdf(URDF_DIR / 'custom_3R_new.urdf')
    pr = preset('custom_3r_arc')
    assert np.allclose(pr.points[0], CUSTOM_3R_ARC[0]) and np.allclose(
        pr.points[-1], CUSTOM_3R_ARC[2]
    )
    report = follow_branches(chain, solve_batch(chain, pr.points))
    assert report.count_changes == [(4, 4, 2)]
    assert not report.unreachable
    assert 'branch count changes at step 4: 4 -> 2' in report.summary()
    assert report.as_dict()['path_count_changes'] == '4: 4->2'


def test_unreachable_steps_and_jumps_are_reported():
    chain = load_urdf(URDF_DIR / 'custom_3R_new.urdf')
    pts = sample_line([1.7018, 0.0164, 1.8294], [30.0, 0.0, 0.0], 20)
    report = follow_branches(chain, solve_batch(chain, pts))
    assert report.unreachable and all('unreachable' in why for _, why in report.unreachable)
    assert report.as_dict()['path_unreachable_steps'].endswith('20')
    jumpy = follow_branches(
        chain,
        solve_batch(chain, np.array([[1.7018, 0.0164, 1.8294], [-1.7, 0.3, 1.0]])),
        jump_threshold=0.1,
    )
    assert jumpy.jumps and jumpy.jumps[0][0] == 1


def _closest_rule(batch, start, limits):
    """Return the rule of follow_branches applied step by step (numpy per step): chosen, steps."""
    chosen, steps, prev, prev_ok = [], [], start, False
    for i, k in enumerate(batch.count):
        if k == 0:
            chosen.append(-1)
            steps.append(np.nan)
            prev_ok = False
            continue
        diff = np.abs(joint_difference(batch.q[i, :k], prev, limits))
        j = int(np.argmin(np.linalg.norm(diff, axis=1)))
        chosen.append(j)
        steps.append(float(np.max(diff[j])) if prev_ok else np.nan)
        prev, prev_ok = batch.q[i, j], True
    return np.array(chosen), np.array(steps)


def test_the_compiled_branch_following_keeps_the_rule_through_gaps_and_wrapped_joints():
    # joints 1 and 3 continuous (wrapped differences), 2 with limits (plain ones)
    limits = [(-np.inf, np.inf), (-2.0, 2.0), (-np.inf, np.inf)]
    chain = Chain.from_dh(
        a=[0.3, 0.2, 0.1], alpha=[0.5, 0.4, 0.0], d=[0.0, 0.1, 0.0], joint_limits=limits
    )
    assert list(continuous_joints(chain.limits)) == [True, False, True]
    for seed in range(20):
        rng = np.random.default_rng(seed)
        M, K = 60, 4
        count = rng.integers(0, K + 1, M)
        q = np.full((M, K, 3), np.nan)
        for i in range(M):
            q[i, : count[i]] = rng.uniform(-3.5, 3.5, (count[i], 3))
        batch = BatchSolution(
            q, count, np.zeros((M, K)), np.zeros((M, K), dtype=np.int64), ['gap'] * M, 'test'
        )
        start = rng.uniform(-3, 3, 3)
        report = follow_branches(chain, batch, start_q=start, jump_threshold=1.0)
        chosen, steps = _closest_rule(batch, start, chain.limits)
        np.testing.assert_array_equal(report.chosen, chosen)
        np.testing.assert_allclose(report.steps, steps, rtol=0, atol=1e-15)
        solved = chosen >= 0
        np.testing.assert_array_equal(report.q[solved], q[solved, chosen[solved]])
        assert np.all(np.isnan(report.q[~solved]))
        assert [i for i, _ in report.unreachable] == list(np.flatnonzero(count == 0))
        assert [i for i, _ in report.jumps] == list(np.flatnonzero(np.nan_to_num(steps) > 1.0))
        first = int(np.flatnonzero(solved)[0])
        expected = np.max(np.abs(joint_difference(q[first, chosen[first]], start, chain.limits)))
        assert report.start_offset == pytest.approx(expected, abs=1e-15)


def test_presets_exist():
    for name in PRESETS:
        assert preset(name, 10).points.shape[1] == 3
    with pytest.raises(ValueError):
        preset('nope')


def test_times_from_stamps_take_a_timing_or_refuse_it():
    from ik_core.paths import times_from_stamps

    assert times_from_stamps([0, 0, 0]) is None and times_from_stamps([5]) is None  # the rate's
    times = times_from_stamps([10**9, 10**9 + 2 * 10**8, 2 * 10**9])
    assert np.allclose(times, [0.0, 0.2, 1.0])
    for stamps, words in (
        ([0, 2 * 10**8, 10**8], "pose 2's stamp (0.100000000 s) is not"),
        ([0, 0, 10**8], "pose 1's stamp (0.000000000 s) is not after"),
        ([0, 1, 2], 'is only 1e-09 s after'),
        ([0, 10**14], 'more than 86400 s'),
    ):
        with pytest.raises(ValueError, match=words.replace('(', r'\(').replace(')', r'\)')):
            times_from_stamps(stamps)
