"""
Look-at targets of a pan–tilt unit (ik_core.look_at).

Every configuration that points the tool's axis at a point, and the generating one among them.
"""

from ik_core import Chain, load_urdf, UnsupportedChain
from ik_core.look_at import look_at
import numpy as np
import pytest

from .makers_data import MAKERS_DIR

PTU = MAKERS_DIR / 'flir_ptu_d46.urdf'


def _ray(chain, q, axis):
    T = chain.fk(q)
    d = T[:3, :3] @ (np.asarray(axis, dtype=float) / np.linalg.norm(axis))
    return T[:3, 3], d


def _check(chain, sol, p, axis, q=None):
    assert sol.count > 0, sol.reason
    for b in sol.q:
        o, d = _ray(chain, b, axis)
        s = (p - o) @ d
        assert s > 0 and np.linalg.norm(p - o - s * d) < 1e-9  # ahead, on the tool's axis
    if q is not None:
        assert np.abs(sol.q - q).max(axis=1).min() < 1e-9


def _camera_unit(above=0.08):
    """Return a pan–tilt (pan about z, tilt about y, meeting 0.2 m up) whose tool looks along x."""
    home = np.eye(4)
    home[:3, 3] = (0.0, 0.0, 0.2 + above)
    return Chain([[0, 0, 1], [0, 1, 0]], [[0, 0, 0.2], [0, 0, 0.2]], home,
                 limits=[[-3.0, 3.0], [-1.5, 1.5]])


def test_the_makers_pan_tilt_points_its_tool_axis_at_its_own_rays():
    chain = load_urdf(PTU)
    rng = np.random.default_rng(3)
    for _ in range(40):
        q = rng.uniform(chain.limits[:, 0], chain.limits[:, 1])
        o, d = _ray(chain, q, (1, 0, 0))
        p = o + rng.uniform(0.2, 5.0) * d
        _check(chain, look_at(chain, p), p, (1, 0, 0), q)


def test_a_camera_above_the_tilt_axis_gets_every_branch_without_limits():
    chain = _camera_unit()
    rng = np.random.default_rng(4)
    for axis in ((1, 0, 0), (0.6, 0.0, -0.8)):
        for _ in range(30):
            q = rng.uniform(chain.limits[:, 0], chain.limits[:, 1])
            o, d = _ray(chain, q, axis)
            p = o + rng.uniform(0.05, 3.0) * d
            sol = look_at(chain, p, axis=axis, respect_limits=False)
            _check(chain, sol, p, axis)
            assert np.abs(np.angle(np.exp(1j * (sol.q - q)))).max(axis=1).min() < 1e-9


def test_a_point_the_tool_axis_meets_twice_on_its_way_past_the_centre_gets_both():
    # the tool 0.1 m ahead of the centre and 0.05 m up, looking back along -x: its axis meets
    # the sphere through a point 0.07 m from the centre twice, each point two branches
    chain = _camera_unit()
    home = chain.home.copy()
    home[:3, 3] = (0.1, 0.0, 0.25)
    chain = Chain(chain.axes, chain.points, home, limits=chain.limits)
    c = np.array([0.0, 0.0, 0.2])
    p = c + np.array([0.0, 0.07, 0.0])
    sol = look_at(chain, p, axis=(-1, 0, 0), respect_limits=False)
    _check(chain, sol, p, (-1, 0, 0))
    assert sol.count == 4


def test_a_point_nearer_to_the_centre_than_the_tool_axis_passes_is_unreachable():
    chain = _camera_unit()
    sol = look_at(chain, [0.0, 0.01, 0.23])  # 0.03 m from the centre; the axis passes 0.08 away
    assert sol.count == 0 and sol.reason.startswith('unreachable')


def test_a_look_at_target_refused_for_a_point_at_the_centre_another_arm_and_skew_axes():
    chain = _camera_unit()
    with pytest.raises(ValueError, match='pan–tilt centre'):
        look_at(chain, [0.0, 0.0, 0.2])
    with pytest.raises(ValueError, match='axis must not be zero'):
        look_at(chain, [1.0, 0.0, 0.2], axis=(0, 0, 0))
    with pytest.raises(ValueError, match='three finite numbers'):
        look_at(chain, [1.0, np.nan, 0.2])
    skew = Chain([[0, 0, 1], [0, 1, 0]], [[0, 0, 0.2], [0.05, 0, 0.2]], np.eye(4))
    with pytest.raises(UnsupportedChain, match='axes meet; this one.s are skew'):
        look_at(skew, [1.0, 0.0, 0.2])
    with pytest.raises(UnsupportedChain, match='2-joint pan–tilt'):
        look_at(load_urdf(MAKERS_DIR.parent / 'custom_3R_new.urdf'), [1.0, 0.0, 0.2])
