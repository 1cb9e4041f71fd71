"""With NUMBA_DISABLE_JIT=1 every kernel runs as plain Python and gives the compiled answers."""

import json
import os
import subprocess
import sys

from ik_core import load_urdf, solve, solve_batch
import numpy as np

from .kinematics_data import URDF_DIR

SCRIPT = r"""
import json, sys
import numpy as np
from ik_core import load_urdf, solve, solve_batch
out = {}
for name, target in json.loads(sys.argv[1]).items():
    chain = load_urdf(sys.argv[2] + '/' + name + '.urdf')
    t = np.array(target)
    sol = solve(chain, t)
    bat = solve_batch(chain, t[None])
    out[name] = [sol.q.tolist(), sorted(map(sorted, sol.flags)), bat.count.tolist()]
print(json.dumps(out))
"""


def test_plain_python_kernels_give_the_compiled_branches():
    targets = {}
    for name in ('custom_3R_new',):  # (a 6R arm runs minutes in plain Python)
        chain = load_urdf(URDF_DIR / f'{name}.urdf')
        T = chain.fk(np.array([0.3, -0.7, 1.1, 0.4, -0.9, 0.2][: chain.n]))
        targets[name] = (T[:3, 3] if chain.n == 3 else T).tolist()
    env = dict(os.environ, NUMBA_DISABLE_JIT='1')
    r = subprocess.run(
        [sys.executable, '-c', SCRIPT, json.dumps(targets), str(URDF_DIR)],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stderr
    plain = json.loads(r.stdout)
    for name, target in targets.items():
        chain = load_urdf(URDF_DIR / f'{name}.urdf')
        sol = solve(chain, np.array(target))
        q, flags, count = plain[name]
        assert np.allclose(q, sol.q, atol=1e-12)
        assert flags == sorted(map(sorted, sol.flags))
        assert count == [sol.count] == solve_batch(chain, np.array(target)[None]).count.tolist()
