"""The warmup's table of families: every family once, each with a chain and solver that run it."""

from ik_core.pipeline import COMPILE_SECONDS
from ik_core.solvers import choose_solver
from ik_core.solvers.registry import FAMILIES as REGISTRY
from ik_core.warmup import FAMILIES, family_chains, SHARED


def test_every_family_has_a_chain_and_solver_that_run_it():
    chains = family_chains()
    assert sorted(FAMILIES) == sorted(f.name for f in REGISTRY.values())
    for family, (chain_name, solver) in FAMILIES.items():
        choice = choose_solver(chains[chain_name], solver)
        assert not choice.refine, family
        assert REGISTRY[choice.solver.kernel_plan(choice.chain).code].name == family


def test_every_family_has_its_compile_seconds_for_the_announcement():
    assert sorted(COMPILE_SECONDS) == sorted(f.name for f in REGISTRY.values())
    assert all(0 < s < 120 for s in COMPILE_SECONDS.values())


def test_warmup_leaves_the_compile_helper_switch_as_it_found_it(monkeypatch):
    import os

    from ik_core.shared_stages import HELPER_SWITCH
    from ik_core.warmup import warmup

    monkeypatch.delenv(HELPER_SWITCH, raising=False)
    warmup([SHARED], jobs=1, echo=lambda line: None)
    assert HELPER_SWITCH not in os.environ  # later families of this process keep their helper
    monkeypatch.setenv(HELPER_SWITCH, '1')
    warmup([SHARED], jobs=1, echo=lambda line: None)
    assert os.environ[HELPER_SWITCH] == '1'
