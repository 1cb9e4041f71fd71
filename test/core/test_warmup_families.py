"""The warmup's table of families: every family once, each with a chain and solver that run it."""

from ik_core.pipeline import COMPILE_SECONDS
from ik_core.solvers import choose_solver
from ik_core.solvers.registry import FAMILIES as REGISTRY
from ik_core.warmup import FAMILIES, family_chains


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
