"""
ik_core: analytic inverse kinematics of serial revolute arms, every branch.

Pure Python + numpy; never imports ROS.  Layers, bottom to top:
``geometry`` → ``model`` → (``numerics``) → ``solvers`` → ``branches``.

    from ik_core import Chain, load_urdf, solve, solve_batch, SOLVERS
    chain = load_urdf("urdf/custom_3R_new.urdf")
    sol = solve(chain, [1.7018, 0.0164, 1.8294])
    sol.q, sol.residual, sol.flags
"""

from .api import DEFAULT_POSITION_TOLERANCE, solve, solve_batch
from .branches import BatchSolution, Solution
from .errors import UnsupportedChain
from .look_at import look_at
from .model import Chain
from .model.urdf import load_urdf
from .options import SolveOptions
from .reasons import Reason, ReasonCode
from .self_motion import self_motion, SelfMotion
from .short_arms import ArmTarget
from .solvers import choose_solver, SOLVERS

__all__ = [
    'ArmTarget',
    'DEFAULT_POSITION_TOLERANCE',
    'SOLVERS',
    'BatchSolution',
    'Chain',
    'Reason',
    'ReasonCode',
    'SelfMotion',
    'SolveOptions',
    'Solution',
    'UnsupportedChain',
    'choose_solver',
    'load_urdf',
    'look_at',
    'self_motion',
    'solve',
    'solve_batch',
]
