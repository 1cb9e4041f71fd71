"""
urdf/general_6r.urdf: generated from its D–H table, FK as the table.

Auto solves it by general.
"""


from ik_core import Chain, load_urdf, solve
from ik_core.solvers import choose_solver
import numpy as np

from .kinematics_data import contains_config, URDF_DIR
from .tool_scripts import load_tool

PATH = URDF_DIR / 'general_6r.urdf'


def _generator():
    return load_tool('generate_general_6r_urdf')


def test_committed_file_is_the_generator_output():
    assert PATH.read_text() == _generator().urdf_text()


def test_fk_equals_the_dh_table_and_auto_uses_general():
    gen = _generator()
    chain = load_urdf(PATH)
    dh = Chain.from_dh(a=gen.A, alpha=np.radians(gen.ALPHA_DEG), d=gen.D)
    qs = np.random.default_rng(3).uniform(-np.pi, np.pi, (100, 6))
    assert np.allclose(chain.fk(qs), dh.fk(qs), atol=1e-12)
    assert np.allclose(chain.limits, [[-np.pi, np.pi]] * 6)
    choice = choose_solver(chain)
    assert choice.name == 'general' and 'no adjacent' not in choice.why
    for q in qs[:10]:
        sol = solve(chain, chain.fk(q))
        assert contains_config(sol.q, q) and np.all(sol.residual < 1e-9)
