"""Robots and helpers shared by the core tests (numbers from docs/reference_cases.md)."""

from pathlib import Path

from ik_core import Chain
import numpy as np

URDF_DIR = Path(__file__).resolve().parents[2] / 'urdf'
CUSTOM_3R_A1 = {'': 1.0, '_800': 0.8, '_600': 0.6, '_400': 0.4, '_0': 0.0}
SEED_Q_DEG = (-35.0, -10.0, -170.0)


def custom_3r_dh(a1):
    """
    Return the 3R lecture's robot in standard D–H.

    A = (a1, 2, 1.5), α = (-90, 90, 0)°, d = (1, 1.25, 0.75).
    """
    return Chain.from_dh(
        a=[a1, 2.0, 1.5], alpha=np.radians([-90.0, 90.0, 0.0]), d=[1.0, 1.25, 0.75]
    )


def puma560_modified():
    """PUMA 560 in Craig's modified D–H (docs/reference_cases.md)."""
    return Chain.from_dh(
        a=[0, 0, 0.4318, 0.0203, 0, 0],
        alpha=np.radians([0, -90, 0, -90, 90, -90]),
        d=[0, 0, 0.15005, 0.4318, 0, 0],
        convention='modified',
    )


def puma560_standard():
    """Return the same PUMA 560 written by hand in standard D–H (rows shifted by one)."""
    return Chain.from_dh(
        a=[0, 0.4318, 0.0203, 0, 0, 0],
        alpha=np.radians([-90, 0, -90, 90, -90, 0]),
        d=[0, 0, 0.15005, 0.4318, 0, 0],
        convention='standard',
    )


UR5E_DH = {
    'd': [0.1625, 0, 0, 0.1333, 0.0997, 0.0996],
    'a': [0, -0.425, -0.3922, 0, 0, 0],
    'alpha': np.radians([90, 0, 0, 90, -90, 0]),
}


def ur5e_dh():
    """
    Return the UR5e in standard D–H (docs/reference_cases.md): three parallel axes 2, 3, 4.

    Axes 5 and 6 meet.
    """
    return Chain.from_dh(**UR5E_DH)


def wrapped_close(q1, q2, tol):
    """Wrap-aware: every joint of q1 within tol of q2."""
    d = np.mod(np.asarray(q1) - np.asarray(q2) + np.pi, 2 * np.pi) - np.pi
    return bool(np.all(np.abs(d) < tol))


def contains_config(branches, q, tol=1e-6):
    return any(wrapped_close(b, q, tol) for b in branches)


def random_standard_3r(rng, scale=None):
    """Return a random standard-D–H 3R chain at a random scale in [1e-2, 1e2] m."""
    scale = 10 ** rng.uniform(-2, 2) if scale is None else scale
    a = scale * rng.uniform(0.1, 1.0, 3) * rng.choice([-1, 1], 3)
    alpha = rng.uniform(-np.pi, np.pi, 3)
    d = scale * rng.uniform(-1.0, 1.0, 3)
    return Chain.from_dh(a=a, alpha=alpha, d=d, theta_offset=rng.uniform(-np.pi, np.pi, 3)), scale


def _unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def random_3r_family(rng, family, scale=1.0, tool=None):
    """
    Return a random 3R chain of a family: axes (3, 3), points (3, 3) and a tool point (3,).

    ``3r_intersecting_12``, ``3r_intersecting_23``, ``3r_parallel_23`` or ``3r_generic``.
    """
    axes = [_unit(rng) for _ in range(3)]
    points = [scale * rng.normal(size=3) for _ in range(3)]
    if family == '3r_intersecting_12':
        points[1] = points[0] + scale * rng.normal() * axes[0]
    elif family == '3r_intersecting_23':
        points[2] = points[1] + scale * rng.normal() * axes[1]
    elif family == '3r_parallel_23':
        axes[2] = axes[1] * rng.choice([-1.0, 1.0])
    tool = scale * rng.normal(size=3) if tool is None else tool
    return np.array(axes), np.array(points), tool


def random_pose(rng, scale=1.0):
    from ik_core.geometry import homogeneous, rodrigues

    return homogeneous(
        rodrigues(_unit(rng), rng.uniform(-np.pi, np.pi)), scale * rng.normal(size=3)
    )


def random_3r_chain(rng, family, scale=None):
    scale = 10 ** rng.uniform(-1, 1) if scale is None else scale
    axes, points, tool = random_3r_family(rng, family, scale)
    home = random_pose(rng)
    home[:3, 3] = tool
    return Chain(axes, points, home), scale


def random_spherical_wrist_6r(rng, position_family, scale=None):
    """
    Return a random 6R arm whose axes 4, 5, 6 meet at a random w.

    The first three of a 3R family.
    """
    scale = 10 ** rng.uniform(-1, 1) if scale is None else scale
    w = scale * rng.normal(size=3)
    axes3, points3, _ = random_3r_family(rng, position_family, scale, tool=w)
    axes = np.vstack([axes3, [_unit(rng) for _ in range(3)]])
    points = np.vstack([points3, [w, w, w]])
    home = random_pose(rng, scale)
    return Chain(axes, points, home), scale


def same_branch_sets(qa, qb, tol=1e-6):
    """Each branch of one set is in the other (wrap-aware)."""
    return (
        len(qa) == len(qb)
        and all(contains_config(qb, q, tol) for q in qa)
        and all(contains_config(qa, q, tol) for q in qb)
    )


# The new robots' D–H tables as their makers publish them (tools/generate_arm_urdfs.py cites them)
def panda_dh():
    """
    Franka Emika Panda, Craig's modified D–H (Franka's FCI documentation).

    The flange 0.107 m on z7.
    """
    tool = np.eye(4)
    tool[2, 3] = 0.107
    return Chain.from_dh(
        a=[0, 0, 0, 0.0825, -0.0825, 0, 0.088],
        alpha=np.radians([0, -90, 90, 90, -90, 90, 90]),
        d=[0.333, 0, 0.316, 0, 0.384, 0, 0],
        convention='modified',
        tool=tool,
    )


def iiwa14_dh():
    """KUKA LBR iiwa 14 R820, standard D–H: d = (0.36, 0, 0.42, 0, 0.4, 0, 0.126), a = 0."""
    return Chain.from_dh(
        a=[0] * 7,
        alpha=np.radians([-90, 90, 90, -90, -90, 90, 0]),
        d=[0.36, 0, 0.42, 0, 0.4, 0, 0.126],
    )


def gen3_dh():
    """
    Kinova Gen3 7-DOF, the classic D–H table of Kinova's user guide.

    Base Rx(π), θ offsets π on joints 2–7.
    """
    base = np.diag([1.0, -1.0, -1.0, 1.0])
    d = [
        -(0.1564 + 0.1284),
        -(0.0054 + 0.0064),
        -(0.2104 + 0.2104),
        -(0.0064 + 0.0064),
        -(0.2084 + 0.1059),
        0.0,
        -(0.1059 + 0.0615),
    ]
    return Chain.from_dh(
        a=[0] * 7,
        alpha=np.radians([90, 90, 90, 90, 90, 90, 180]),
        d=d,
        theta_offset=np.radians([0] + [180] * 6),
        base=base,
    )


def irb6640_dh():
    """
    ABB IRB 6640-180/2.55.

    Standard D–H of ABB's dimensions (0.78, 0.32, 1.075, 0.2, 1.1425, 0.2 m).
    """
    return Chain.from_dh(
        a=[0.32, 1.075, 0.2, 0, 0, 0],
        alpha=np.radians([-90, 0, -90, 90, -90, 0]),
        d=[0.78, 0, 0, 1.1425, 0, 0.2],
        theta_offset=np.radians([0, -90, 0, 0, 0, 0]),
    )


def irb6640_poe():
    """
    Return the IRB 6640-180/2.55 as IK-Geo's test robot.

    Axes h = (z, y, y, x, y, x), offsets p01 … p6T.

    ``(axes (6, 3), points (6, 3), tool point (3,))``: joint i's point is p01 + … + p(i-1)i, with
    p = (0.78z, 0.32x, 1.075z, 0.2z, 1.1425x, 0.2x, 0).
    """
    x, y, z = np.eye(3)
    offsets = np.array([0.78 * z, 0.32 * x, 1.075 * z, 0.2 * z, 1.1425 * x, 0.2 * x])
    points = np.cumsum(offsets, axis=0)
    return np.array([z, y, y, x, y, x]), points, points[-1]
