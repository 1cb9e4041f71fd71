"""
The makers' URDF files in ``urdf/makers/`` (docs/robots.md, "Makers' files") and how to check them.

Shared by test/core/test_makers_urdfs.py and bench/makers_files.py.  Each file is as its maker
(or the description package named in docs/robots.md) publishes it; this module only says which
link ends the arm, which joint of a 7-joint arm is held, and which tips a default chain finder
may take.

Conventions: joint indices 0-based; angles in radians; a configuration is drawn uniformly over
each joint's limits, an unbounded (continuous) joint over [-π, π].
"""

from dataclasses import dataclass
from pathlib import Path

from ik_core import load_urdf, solve
import numpy as np

MAKERS_DIR = Path(__file__).resolve().parents[2] / 'urdf' / 'makers'

# a returned branch reproduces its pose to this (m and rad): solve's default position tolerance
RESIDUAL_TOLERANCE = 1e-6
# a branch of the general elimination counts as one that must be found when its residual is at most
# this: near a singular pose it can also return a near-solution only within the tolerance
EXACT = 1e-9
# two branches are the same when every joint agrees modulo 2π to this (rad)
SAME_BRANCH = 1e-6


@dataclass(frozen=True)
class MakerFile:
    """One maker's file: its arm, and how the tests take it."""

    file: str
    robot: str
    joints: tuple  # the arm's joints, base to tip, as the file names them
    tip: str  # the link that ends the arm (the tool frame the maker provides; the default tip)
    hold: int = None  # 7-joint arms: the joint held (index)

    @property
    def path(self):
        """Return the file in urdf/makers/."""
        return MAKERS_DIR / self.file

    @property
    def n(self):
        """Return the number of arm joints."""
        return len(self.joints)


def _names(prefix, count, first=1):
    return tuple(f'{prefix}{i}' for i in range(first, first + count))


MAKERS = (
    MakerFile(
        'franka_fer.urdf',
        'Franka Emika Panda (FER)',
        _names('fer_joint', 7),
        'fer_hand_tcp',
        hold=6,
    ),
    MakerFile(
        'kuka_lbr_iiwa_14_r820.urdf',
        'KUKA LBR iiwa 14 R820',
        _names('joint_a', 7),
        'tool0',
        hold=2,
    ),
    MakerFile(
        'kinova_gen3_7dof.urdf',
        'Kinova Gen3 7-DOF',
        _names('joint_', 7),
        'end_effector_link',
        hold=2,
    ),
    MakerFile(
        'rethink_sawyer.urdf',
        'Rethink Robotics Sawyer',
        _names('right_j', 7, first=0),
        'right_hand',
        hold=2,
    ),
    MakerFile(
        'ur5e.urdf',
        'Universal Robots UR5e',
        (
            'shoulder_pan_joint',
            'shoulder_lift_joint',
            'elbow_joint',
            'wrist_1_joint',
            'wrist_2_joint',
            'wrist_3_joint',
        ),
        'tool0',
    ),
    MakerFile(
        'abb_irb120_3_58.urdf',
        'ABB IRB 120-3/0.58',
        _names('joint_', 6),
        'tool0',
    ),
    MakerFile(
        'rtb_puma560.urdf',
        'PUMA 560 (Robotics Toolbox)',
        _names('j', 6),
        'link7',
    ),
    MakerFile(
        'fanuc_lrmate200id.urdf',
        'FANUC LR Mate 200iD',
        _names('joint_', 6),
        'tool0',
    ),
    MakerFile(
        'so101_new_calib.urdf',
        'SO-101',
        ('shoulder_pan', 'shoulder_lift', 'elbow_flex', 'wrist_flex', 'wrist_roll'),
        'gripper_frame_link',
    ),
    MakerFile(
        'kinova_mico_m1n4s200.urdf',
        'Kinova Mico 4-DOF (m1n4s200)',
        _names('m1n4s200_joint_', 4),
        'm1n4s200_end_effector',
    ),
    MakerFile(
        'kinova_jaco_j2n4s300.urdf',
        'Kinova Jaco 4-DOF (j2n4s300)',
        _names('j2n4s300_joint_', 4),
        'j2n4s300_end_effector',
    ),
    MakerFile(
        'quanser_qarm.urdf',
        'Quanser QArm',
        ('YAW', 'SHOULDER', 'ELBOW', 'WRIST'),
        'END-EFFECTOR',
    ),
    MakerFile(
        'rtb_al5d.urdf',
        'Lynxmotion AL5D (Robotics Toolbox)',
        _names('j', 4),
        'link4',
    ),
    MakerFile(
        'flir_ptu_d46.urdf',
        'FLIR PTU-D46 pan-tilt unit',
        ('ptu_pan', 'ptu_tilt'),
        'ptu_mount_link',
    ),
)
BY_FILE = {m.file: m for m in MAKERS}
# the arms whose poses the general elimination solves: 6R, and 7R with a joint held
SOLVED = tuple(m for m in MAKERS if m.n in (6, 7))
SHORT = tuple(m for m in MAKERS if m.n < 6)


def load(maker):
    """Return the arm's chain, its tip given."""
    return load_urdf(maker.path, tip_link=maker.tip)


def random_configurations(chain, rng, count):
    """Return ``count`` configurations (count, n), uniform over the limits ([-π, π] if none)."""
    lo = np.where(np.isfinite(chain.limits[:, 0]), chain.limits[:, 0], -np.pi)
    hi = np.where(np.isfinite(chain.limits[:, 1]), chain.limits[:, 1], np.pi)
    return rng.uniform(lo, hi, (count, chain.n))


def angle_distance(a, b):
    """Return the largest joint difference of ``a`` and ``b`` modulo 2π (rad); broadcasts."""
    d = np.abs(np.asarray(a) - np.asarray(b)) % (2 * np.pi)
    return np.minimum(d, 2 * np.pi - d).max(axis=-1)


def contains(branches, q, tol=SAME_BRANCH):
    """Tell whether ``q`` (n,) is among ``branches`` (k, n) modulo 2π."""
    return len(branches) > 0 and bool(angle_distance(branches, q).min() <= tol)


def missing(expected, found, tol=SAME_BRANCH):
    """Return the rows of ``expected`` that are not among ``found`` modulo 2π (m, n)."""
    return np.array([q for q in expected if not contains(found, q, tol)]).reshape(
        -1, np.shape(expected)[-1]
    )


def solve_pose(maker, chain, q, solver):
    """
    Return the Solution of ``solver`` for the tool pose of ``q`` (its point for a 2-joint arm).

    A 7R arm's held joint is held at ``q``'s value.  Branches are wrapped to (-π, π]
    (``respect_limits=False``), so that two solvers' sets compare one to one.
    """
    held = None if maker.hold is None else {chain.joint_names[maker.hold]: float(q[maker.hold])}
    target = chain.fk(q)
    if chain.n == 2:
        target = target[:3, 3]
    return solve(chain, target, solver=solver, respect_limits=False, fixed_joints=held)
