"""What a chain derives once: one entry per concept, shared by every solver that asks for it."""

from ik_core import choose_solver, load_urdf, UnsupportedChain
from ik_core.model.chain_cache import ChainCache, UNSET
from ik_core.model.families import classify_chain
from ik_core.solvers import SOLVERS
from ik_core.solvers.spherical_wrist import wrist_subchain
import pytest

from .kinematics_data import URDF_DIR


def test_a_new_cache_holds_nothing_and_once_builds_a_single_entry_once():
    cache = ChainCache()
    assert cache.family is UNSET and cache.plans == {} and len(cache.held) == 0
    calls = []
    assert cache.once('reach_bound', lambda: calls.append(1) or 2.5) == 2.5
    assert cache.once('reach_bound', lambda: calls.append(1) or 9.0) == 2.5
    assert calls == [1]
    # None is a value like any other (short_arm_family of a 6R is None)
    assert cache.once('short_arm_family', lambda: None) is None
    assert cache.once('short_arm_family', lambda: 'x') is None


def test_pieper_cga_and_paden_kahan_share_one_wrist_subchain_and_one_family():
    chain = load_urdf(URDF_DIR / 'puma560.urdf')
    for name in ('pieper', 'cga', 'paden_kahan'):
        SOLVERS[name].kernel_plan(chain)
    assert chain.cache.wrist_subchain is wrist_subchain(chain)
    assert classify_chain(chain) is chain.cache.family
    assert set(chain.cache.plans) == {'pieper', 'cga', 'paden_kahan'}


def test_a_refused_choice_is_kept_and_raised_again():
    chain = load_urdf(URDF_DIR / 'custom_3R_new_0.urdf')
    with pytest.raises(UnsupportedChain) as first:
        choose_solver(chain, 'pieper')
    with pytest.raises(UnsupportedChain) as again:
        choose_solver(chain, 'pieper')
    assert again.value is first.value
    assert any(v is first.value for v in chain.cache.choices.values())
