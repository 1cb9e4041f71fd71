"""
Reachability and capability maps (ik_core.reach): against a loop of solve, on Dask, bad input.

Cost: the 2-process LocalCluster is started once for the module (~5 s with its workers
loading the cached kernels); every map here has at most a few thousand samples.
"""

from ik_core import load_urdf, solve
from ik_core.cli import main as cli_main
from ik_core.geometry.angles import wrap_angle
from ik_core.reach import (
    connect,
    default_hold,
    reachability_map,
    ReachMap,
    so3_grid,
    voxel_grid,
    within_limits,
)
from ik_core.refine import jacobian_and_pose
import numpy as np
import pytest


@pytest.fixture(scope='module')
def chains(urdf_dir):
    return {
        name: load_urdf(str(urdf_dir / f'{name}.urdf'))
        for name in ('custom_3R_new', 'ur5e', 'iiwa14')
    }


@pytest.fixture(scope='module')
def cluster():
    """Start a LocalCluster of 2 worker processes, one thread each, for this module's tests."""
    pytest.importorskip('distributed')
    client = connect(workers=2)
    yield client
    client.close()
    client.cluster.close()


CASES = {  # chain, box, step, orientations
    'custom_3R_new': ((-2.5, -2.5, -1.0, 2.5, 2.5, 3.5), 0.75, None),
    'ur5e': ((-0.9, -0.9, -0.4, 0.9, 0.9, 1.0), 0.3, 2),
    'iiwa14': ((-0.9, -0.9, 0.0, 0.9, 0.9, 1.2), 0.4, 2),
}


def _distinct_mod_2pi(q):
    """Keep the configurations of ``q`` (k, n) that differ modulo 2π (1e-7 rad apart: the same)."""
    out = []
    for row in wrap_angle(q):
        if not any(np.max(np.abs(wrap_angle(row - o))) < 1e-7 for o in out):
            out.append(row)
    return np.array(out).reshape(-1, q.shape[1])


def _loop_of_solve(chain, m):
    """``(reachable, branches, sigma_min)`` per voxel of ``m`` by one ``solve`` per sample."""
    R = m.rotations
    reach, branches, sigma = [], [], []
    for c in m.centers:
        targets = (
            [c]
            if R.shape[0] == 0
            else [np.block([[r, c[:, None]], [np.zeros((1, 3)), np.ones((1, 1))]]) for r in R]
        )
        counts, s = [], np.inf
        for t in targets:
            sol = solve(chain, t, fixed_joints=m.fixed_joints or None)  # joint limits respected
            q = _distinct_mod_2pi(sol.q)
            counts.append(len(q))
            if len(q):
                J, _ = jacobian_and_pose(chain, q)
                s = min(
                    s,
                    float(
                        np.linalg.svd(J[:, :3] if R.shape[0] == 0 else J, compute_uv=False)[
                            :, -1
                        ].min()
                    ),
                )
        reach.append(np.mean(np.array(counts) > 0))
        branches.append(np.mean(counts))
        sigma.append(s if np.isfinite(s) else np.nan)
    return np.array(reach), np.array(branches), np.array(sigma)


@pytest.mark.parametrize('name', CASES)
def test_map_equals_a_loop_of_solve(chains, name):
    chain = chains[name]
    box, step, ori = CASES[name]
    m = reachability_map(chain, box, step, orientations=ori)
    reach, branches, sigma = _loop_of_solve(chain, m)
    assert 0 < np.mean(m.reachable > 0) < 1  # the box holds reached and unreached voxels
    np.testing.assert_array_equal(m.reachable, reach)
    np.testing.assert_array_equal(m.branches, branches)
    np.testing.assert_allclose(m.sigma_min, sigma, rtol=1e-9, atol=1e-12)
    assert np.array_equal(np.isnan(m.sigma_min), m.reachable == 0)
    assert m.samples == m.centers.shape[0] * max(1, 0 if ori is None else ori)


def test_seven_joint_arm_holds_joint_3_of_the_iiwa_and_7_of_the_panda(chains, urdf_dir):
    assert default_hold(chains['iiwa14']) == {'joint3': 0.0}
    assert default_hold(load_urdf(str(urdf_dir / 'panda.urdf'))) == {'joint7': 0.0}
    assert default_hold(chains['ur5e']) == {}


def test_branches_count_once_modulo_2pi_on_the_ur5e(chains):
    """The UR5e's joints span ±2π, so solve lists each branch 2^6 times: the map counts it once."""
    chain = chains['ur5e']
    m = reachability_map(chain, (0.3, 0.1, 0.2, 0.4, 0.2, 0.3), 0.1, orientations=1)
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = m.rotations[0], m.centers[0]
    sol = solve(chain, T)
    assert m.branches[0] == len(_distinct_mod_2pi(sol.q)) and sol.count > m.branches[0] > 0


def test_within_limits_takes_any_2pi_copy(chains):
    chain = chains['custom_3R_new']
    lo, hi = chain.limits[:, 0], chain.limits[:, 1]
    inside = np.clip(np.zeros(3), lo, hi)
    assert within_limits(chain, inside[None])[0]
    if np.all(np.isfinite(hi)) and np.all(hi - lo < 2 * np.pi):
        assert not within_limits(chain, (hi + 0.5 * (2 * np.pi - (hi - lo)))[None])[0]


@pytest.mark.parametrize('name', ['custom_3R_new', 'ur5e'])
def test_the_same_map_from_a_local_cluster_of_two_workers(chains, cluster, name):
    chain = chains[name]
    box, step, ori = CASES[name]
    here = reachability_map(chain, box, step, orientations=ori, chunk_samples=64)
    seen = []
    there = reachability_map(
        chain,
        box,
        step,
        orientations=ori,
        client=cluster,
        chunk_samples=64,
        progress=lambda done, total: seen.append((done, total)),
    )
    for key in ('centers', 'reachable', 'branches', 'sigma_min'):
        assert np.array_equal(getattr(here, key), getattr(there, key), equal_nan=True), key
    assert len(seen) > 1 and seen[-1][0] == seen[-1][1]  # one progress call per chunk


def test_save_and_load_keep_the_map_and_its_inputs(chains, tmp_path):
    m = reachability_map(
        chains['iiwa14'], CASES['iiwa14'][0], 0.6, orientations=2, urdf='urdf/iiwa14.urdf'
    )
    m.save(tmp_path / 'm.npz')
    back = ReachMap.load(tmp_path / 'm.npz')
    for key in ('centers', 'reachable', 'branches', 'sigma_min', 'box', 'rotations'):
        assert np.array_equal(getattr(m, key), getattr(back, key), equal_nan=True), key
    assert (back.shape, back.step, back.robot, back.base_link, back.fixed_joints, back.urdf) == (
        m.shape,
        m.step,
        'iiwa14',
        m.base_link,
        {'joint3': 0.0},
        'urdf/iiwa14.urdf',
    )
    assert back.orientation_method == 'super-fibonacci' and back.joint_names == m.joint_names


def test_so3_grid_is_rotations_spread_over_so3():
    R = so3_grid(200)
    assert np.allclose(R @ np.swapaxes(R, 1, 2), np.eye(3), atol=1e-12) and np.allclose(
        np.linalg.det(R), 1.0
    )
    # evenly spread: the mean of the rotation matrices of a uniform sample of SO(3) is 0
    assert np.abs(R.mean(axis=0)).max() < 0.05
    # and no two samples close: the smallest angle between two of 200 is far above random pairs'
    cos = (np.einsum('aij,bij->ab', R, R) - 1.0) / 2.0
    np.fill_diagonal(cos, -1.0)
    assert np.degrees(np.arccos(np.clip(cos.max(), -1, 1))) > 10.0


@pytest.mark.parametrize(
    'box, step, words',
    [
        ((0, 0, 0, 0, 1, 1), 0.1, 'empty in x'),
        ((0, 0, 0, 1, -1, 1), 0.1, 'inverted in y'),
        ((0, 0, np.nan, 1, 1, 1), 0.1, 'finite'),
        ((0, 0, 0, 1, 1), 0.1, 'six numbers'),
        ((0, 0, 0, 1, 1, 1), 0.0, 'above 0'),
        ((0, 0, 0, 1, 1, 1), -0.1, 'above 0'),
        ((0, 0, 0, 1, 1, 1), np.nan, 'above 0'),
        ((0, 0, 0, 1, 1, 1), 0.001, 'more than the limit of 1000000'),
    ],
)
def test_bad_grids_are_refused(box, step, words):
    with pytest.raises(ValueError, match=words):
        voxel_grid(box, step)


def test_the_voxel_limit_is_stated_and_can_be_raised():
    with pytest.raises(ValueError, match='8 x 8 x 8 = 512 voxels, more than the limit of 100'):
        voxel_grid((0, 0, 0, 1, 1, 1), 0.125, max_voxels=100)
    centers, shape = voxel_grid((0, 0, 0, 1, 1, 1), 0.125, max_voxels=512)
    assert shape == (8, 8, 8) and np.allclose(
        centers[:2], [[0.0625, 0.0625, 0.0625], [0.0625, 0.0625, 0.1875]]
    )


def test_bad_orientations_and_holds_are_refused(chains):
    with pytest.raises(ValueError, match='takes point targets'):
        reachability_map(chains['custom_3R_new'], CASES['custom_3R_new'][0], 1.0, orientations=4)
    with pytest.raises(ValueError, match='not a rotation'):
        reachability_map(chains['ur5e'], CASES['ur5e'][0], 1.0, orientations=2 * np.eye(3))
    with pytest.raises(ValueError, match='positive integer'):
        reachability_map(chains['ur5e'], CASES['ur5e'][0], 1.0, orientations=0)
    with pytest.raises(ValueError, match='outside its limits'):
        reachability_map(
            chains['iiwa14'], CASES['iiwa14'][0], 1.0, orientations=1, fixed_joints={'joint3': 4.0}
        )


def test_an_unreachable_scheduler_is_a_clear_error_not_a_hang():
    pytest.importorskip('distributed')
    with pytest.raises(
        ValueError, match='cannot reach the Dask scheduler at tcp://127.0.0.1:9 within 1 s'
    ):
        connect('tcp://127.0.0.1:9', timeout=1.0)


@pytest.mark.parametrize(
    'args, words',
    [
        (['--box', '0', '0', '0', '1', '1', '1', '--step', '0'], 'step must be'),
        (['--box', '1', '0', '0', '0', '1', '1', '--step', '0.1'], 'inverted in x'),
        (['--box', '0', '0', '0', '1', '1', 'nan', '--step', '0.1'], 'finite'),
        (['--box', '0', '0', '0', '1', '1', '1', '--step', '0.005'], '--max-voxels'),
        (
            [
                '--box',
                '0',
                '0',
                '0',
                '1',
                '1',
                '1',
                '--step',
                '0.5',
                '--scheduler',
                'tcp://127.0.0.1:9',
                '--timeout',
                '1',
            ],
            'cannot reach the Dask scheduler',
        ),
        (
            [
                '--box',
                '0',
                '0',
                '0',
                '1',
                '1',
                '1',
                '--step',
                '0.5',
                '--workers',
                '0',
                '--hold',
                'joint3',
            ],
            'NAME=VALUE',
        ),
    ],
)
def test_cli_bad_input_exits_2_with_one_line(urdf_dir, tmp_path, capsys, args, words):
    out = tmp_path / 'm.npz'
    code = cli_main(
        ['reach', '--urdf', str(urdf_dir / 'custom_3R_new.urdf'), *args, '--out', str(out)]
    )
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and words in err[0] and not out.exists(), err


def test_cli_writes_the_map_and_its_picture(urdf_dir, tmp_path, capsys):
    out, png = tmp_path / 'm.npz', tmp_path / 'm.png'
    code = cli_main(
        [
            'reach',
            '--urdf',
            str(urdf_dir / 'ur5e.urdf'),
            '--box',
            '-0.9',
            '-0.9',
            '-0.4',
            '0.9',
            '0.9',
            '1.0',
            '--step',
            '0.3',
            '--rpy',
            '0',
            '3.14159',
            '0',
            '--workers',
            '0',
            '--out',
            str(out),
            '--png',
            str(png),
        ]
    )
    assert code == 0, capsys.readouterr().err
    m = ReachMap.load(out)
    assert (
        m.orientation_method == 'given'
        and m.rotations.shape == (1, 3, 3)
        and m.urdf.endswith('ur5e.urdf')
    )
    assert png.stat().st_size > 10_000


def test_chunks_are_within_the_sample_limit_and_a_multiple_of_the_workers():
    from ik_core.reach import chunk_bounds

    rng = np.random.default_rng(4)
    for _ in range(300):
        voxels, per = int(rng.integers(1, 20000)), int(rng.integers(1, 40))
        limit, threads = int(rng.integers(per, 20000)), int(rng.integers(1, 9))
        bounds = chunk_bounds(voxels, per, limit, threads)
        assert bounds[0][0] == 0 and bounds[-1][1] == voxels
        assert all(b0[1] == b1[0] for b0, b1 in zip(bounds, bounds[1:]))
        sizes = [b - a for a, b in bounds]
        assert min(sizes) >= 1 and max(sizes) - min(sizes) <= 1
        assert max(sizes) * per <= limit
        assert len(bounds) % threads == 0 or len(bounds) == voxels
    assert len(chunk_bounds(8379, 16, 8192, 2)) == 18  # 17 before: 9 rounds on 2 workers
