"""The API's answers to bad arguments: empty and partly bad batches, tolerances."""

from ik_core import load_urdf, solve, solve_batch, UnsupportedChain
import numpy as np
import pytest

from .kinematics_data import URDF_DIR

SEED = [1.7018, 0.0164, 1.8294]


@pytest.fixture(scope='module')
def chain3():
    return load_urdf(URDF_DIR / 'custom_3R_new.urdf')


@pytest.fixture(scope='module')
def chain6():
    return load_urdf(URDF_DIR / 'puma560.urdf')


def test_an_empty_batch_gives_an_empty_result_of_the_right_shapes(chain3, chain6):
    for chain, targets in ((chain3, np.zeros((0, 3))), (chain6, np.zeros((0, 4, 4)))):
        bat = solve_batch(chain, targets)
        n = chain.n
        assert bat.q.shape == (0, 0, n) and bat.count.shape == (0,)
        assert bat.residual.shape == (0, 0)
        assert bat.flag_bits.shape == (0, 0) and bat.reasons == [] and len(bat) == 0
        assert bat.flags == [] and bat.solver
    with pytest.raises(UnsupportedChain, match='takes pose targets'):  # the kind is still checked
        solve_batch(chain6, np.zeros((0, 3)))
    with pytest.raises(ValueError, match='shape'):
        solve_batch(chain3, np.zeros((0, 2)))


def test_bad_rows_get_zero_branches_and_their_reason_the_others_are_solved(chain3, chain6):
    rows = np.array([SEED, [np.nan, 0.0, 1.0], SEED, [0.0, np.inf, 0.0], [30.0, 0.0, 0.0]])
    bat = solve_batch(chain3, rows)
    assert bat.count.tolist() == [4, 0, 4, 0, 0]
    assert 'NaN or infinite' in bat.reasons[1] and 'NaN or infinite' in bat.reasons[3]
    assert bat.reasons[0] == bat.reasons[2] == '' and 'unreachable' in bat.reasons[4]
    good = solve_batch(chain3, rows[[0]])
    assert np.allclose(bat.q[0, :4], good.q[0, :4]) and bat.solver == good.solver
    assert np.all(np.isnan(bat.q[1])) and bat[1].count == 0
    T = chain6.fk(np.array([0.1, -0.4, 0.3, 0.2, 0.5, -0.1]))
    skew = T.copy()
    skew[0, 1] += 0.1  # not a rotation
    bat = solve_batch(chain6, np.stack([T, skew, T]))
    assert bat.count[1] == 0 and 'not a rigid transform' in bat.reasons[1]
    assert bat.count[0] == bat.count[2] > 0
    all_bad = solve_batch(chain3, np.full((3, 3), np.nan))
    assert all_bad.count.tolist() == [0, 0, 0] and all_bad.q.shape == (3, 0, 3)


def test_strict_batches_raise_on_the_first_bad_row(chain3):
    with pytest.raises(ValueError, match='target #1 contains NaN'):
        solve_batch(chain3, [SEED, [np.nan, 0.0, 0.0]], strict=True)
    assert solve_batch(chain3, [SEED], strict=True).count.tolist() == [4]


BAD_POSITION_TOLERANCES = [float('nan'), float('inf'), -float('inf'), -1e-6, 0.0, 'x', None]


@pytest.mark.parametrize('value', BAD_POSITION_TOLERANCES)
def test_a_bad_position_tolerance_is_refused_not_answered_unreachable(chain3, value):
    with pytest.raises(ValueError, match='position_tolerance must be'):
        solve(chain3, SEED, position_tolerance=value)
    with pytest.raises(ValueError, match='position_tolerance must be'):
        solve_batch(chain3, [SEED], position_tolerance=value)


@pytest.mark.parametrize('value', [float('nan'), float('inf'), -1e-3, 'abc'])
def test_a_bad_structure_tolerance_is_refused(chain3, value):
    with pytest.raises(ValueError, match='structure_tolerance must be'):
        solve(chain3, SEED, structure_tolerance=value)
    with pytest.raises(ValueError, match='structure_tolerance must be'):
        solve_batch(chain3, [SEED], structure_tolerance=value)


def test_structure_tolerance_zero_means_exact_families_only(chain3):
    assert solve(chain3, SEED, structure_tolerance=0.0).count == 4


def test_single_targets_still_raise(chain3):
    with pytest.raises(ValueError, match='NaN'):
        solve(chain3, [np.nan, 0.0, 0.0])


def test_read_only_targets_are_solved_as_writeable_ones():
    """
    A read-only target (chain.home, a message's buffer) is another numba type.

    It is copied, not compiled for.

    Found when the node's warm-up passed ``chain.home`` itself and the compile of the read-only
    variant failed in a kernel that assigns a block of the pose.
    """
    chain = load_urdf(URDF_DIR / 'dq_6r.urdf')
    T = chain.fk(np.array([0.3, -0.2, 0.5, 0.1, 0.4, -0.6]))
    frozen = T.copy()
    frozen.setflags(write=False)
    one, ref = solve(chain, frozen), solve(chain, T)
    assert one.count == ref.count > 0 and np.array_equal(one.q, ref.q)
    rows = np.repeat(T[None], 3, axis=0)
    rows_frozen = rows.copy()
    rows_frozen.setflags(write=False)
    assert np.array_equal(solve_batch(chain, rows_frozen).q, solve_batch(chain, rows).q)
    assert solve(chain, chain.home).count >= 1  # the home pose itself, read-only by construction
