"""
The kinematic chain in product-of-exponentials (POE) form.

Conventions
-----------
* All joints are revolute.  Joint ``i`` (0-based in code, 1-based in the
  seeds) turns about the unit axis ``axes[i]`` through the point
  ``points[i]``, both in the **base frame at the zero configuration**.
* ``home`` is the tool frame's pose in the base frame at ``q = 0``.
* Forward kinematics (Murray, Li and Sastry, *A Mathematical Introduction to Robotic Manipulation*:
  the POE formula that the 3R lecture's
  geometric method uses)::

      T(q) = exp(ξ1 q1) exp(ξ2 q2) ... exp(ξn qn) · home,
      exp(ξ θ) = [[R(h, θ), (I - R(h, θ)) p], [0, 1]]

  with ``R(h, θ)`` Rodrigues' rotation (the robotics cheat sheet).
* Positive ``q`` turns right-handedly about ``axes[i]``; radians; metres.
* ``limits[i] = (lower, upper)``; ``(-inf, inf)`` for a continuous joint.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
import math

import numpy as np

from .chain_cache import ChainCache
from .mimic import check_mimic
from .poe_kernel import poe_point_rows, poe_pose_rows
from ..geometry import skew

# rad: an angle this close outside a joint's limits counts as inside (and is clipped onto them);
# limits wider than one turn by more than this let a joint take several turns of one angle
LIMIT_TOLERANCE = 1e-9
# |RᵀR − I|, |det R − 1| and |last row − (0, 0, 0, 1)| of a chain's home pose
HOME_RIGID_TOLERANCE = 1e-9
# how the branches of a chain are brought into its joint limits (ik_core.branches, step 4)
LIMITS_NONE = 0  # no limits to apply: the wrapped branches as they are
LIMITS_SHIFT = 1  # no joint turns more than once: at most one 2π copy of each branch
LIMITS_COPIES = 2  # some joint may turn more than once: every 2π copy inside the limits


@dataclass(frozen=True)
class ChainArrays:
    """
    A chain's data as the kernels take it, built once per chain (:attr:`Chain.arrays`).

    ``axes`` (n, 3), ``points`` (n, 3), ``home`` (4, 4) and ``limits`` (n, 2): C-contiguous
    float64 copies of the chain's, read-only.  ``multi_turn``: some joint's limits are finite
    and wider than one turn (by more than :data:`LIMIT_TOLERANCE`).  ``wrapped_inside``: every
    joint's limits hold every wrapped angle (-π, π].  ``max_copies``: the most 2π copies of
    one branch that step 4 can return (the product over joints of the most copies of one
    angle that fit in ``[lo - LIMIT_TOLERANCE, hi + LIMIT_TOLERANCE]``); 1 when no joint
    turns more than once.
    """

    axes: np.ndarray
    points: np.ndarray
    home: np.ndarray
    limits: np.ndarray
    multi_turn: bool
    wrapped_inside: bool
    max_copies: int

    @classmethod
    def of(cls, axes, points, home, limits) -> 'ChainArrays':
        """Return the arrays of a chain given by its POE data and limits."""
        arrs = [np.array(a, dtype=np.float64, order='C') for a in (axes, points, home, limits)]
        for a in arrs:
            a.setflags(write=False)
        lo, hi = arrs[3][:, 0], arrs[3][:, 1]
        finite = np.isfinite(lo) & np.isfinite(hi)
        multi_turn = bool(np.any(finite & (hi - lo > 2.0 * math.pi + LIMIT_TOLERANCE)))
        wrapped_inside = bool(np.all((lo <= -math.pi) & (hi >= math.pi)))
        max_copies = 1
        if multi_turn:
            for a, b in zip(lo[finite].tolist(), hi[finite].tolist()):
                max_copies *= _most_copies(a, b)
        return cls(*arrs, multi_turn, wrapped_inside, max_copies)

    def limit_mode(self, respect_limits: bool) -> int:
        """:data:`LIMITS_NONE`, :data:`LIMITS_SHIFT` or :data:`LIMITS_COPIES` for this chain."""
        if not respect_limits:
            return LIMITS_NONE
        if self.multi_turn:
            return LIMITS_COPIES
        return LIMITS_NONE if self.wrapped_inside else LIMITS_SHIFT


def _most_copies(lo, hi):
    """
    Return the most angles ``v + 2πk`` of one v inside ``[lo - tol, hi + tol]`` (finite limits).

    ``floor(w / 2π) + 1`` with ``w = hi - lo + 2 tol``, plus one when w / 2π lies within
    rounding of the next integer (the kernels compute the copies' range with rounding).
    """
    turns = (hi - lo + 2.0 * LIMIT_TOLERANCE) / (2.0 * math.pi)
    most = math.floor(turns) + 1
    return most + 1 if math.floor(turns * (1.0 + 1e-12) + 1e-12) > math.floor(turns) else most


@dataclass(frozen=True)
class AxisRelation:
    """
    How two joint axes lie relative to each other at the zero configuration.

    ``kind`` is one of ``"coincident"``, ``"parallel"``, ``"intersecting"``,
    ``"skew"``.  ``distance`` is the length of the common normal;
    ``point_i``/``point_j`` are its feet on axis i and axis j (for parallel
    axes the normal through ``points[i]``).  ``angle`` is the angle between
    the axis directions in [0, π/2].
    """

    i: int
    j: int
    kind: str
    distance: float
    point_i: np.ndarray
    point_j: np.ndarray
    angle: float


def closest_points_of_lines(p1, h1, p2, h2, parallel_tol=1e-12):
    """
    Feet of the common normal of lines ``p1 + s h1`` and ``p2 + t h2``.

    Unit directions.  With ``n = h1 × h2`` (accurate even for nearly parallel
    lines, unlike ``1 - (h1·h2)²``)::

        s = ((p2 - p1) × h2) · n / |n|²,   t = ((p2 - p1) × h1) · n / |n|²

    For parallel lines (``|n|² < parallel_tol``) the normal through ``p1`` is
    returned.  Returns ``(c1, c2, parallel)``.  In Python floats: the structure tests call this
    for every pair of axes of every chain (each held value of a 7-joint arm makes one), where
    numpy's per-call cost on 3-vectors is most of the time.
    """
    p1, h1, p2, h2 = (np.asarray(v, dtype=float) for v in (p1, h1, p2, h2))
    a, b = h1.tolist(), h2.tolist()
    n = _cross3(a, b)
    nn = _dot3(n, n)
    w = (p2 - p1).tolist()
    if nn < parallel_tol:
        c1 = np.array(p1, dtype=float)
        c2 = p2 + _dot3((p1 - p2).tolist(), b) * h2
        return c1, c2, True
    s = _dot3(_cross3(w, b), n) / nn
    t = _dot3(_cross3(w, a), n) / nn
    return p1 + s * h1, p2 + t * h2, False


def _cross3(a, b):
    """Return ``a × b`` of two 3-sequences of floats, as a tuple."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot3(a, b):
    """Return ``a · b`` of two 3-sequences of floats."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


class Chain:
    """
    A serial revolute chain: POE data, joint names and limits, FK, structure queries.

    The product-of-exponentials form of Murray, Li and Sastry, *A Mathematical Introduction to
    Robotic Manipulation*: every vector is in the base frame at the home configuration (all
    joint angles zero), lengths in metres, angles in radians.

    Parameters
    ----------
    axes : array_like, shape (n, 3)
        Joint i's axis direction ``h_i``; normalized here (a zero axis is refused).
    points : array_like, shape (n, 3)
        A point ``p_i`` on joint i's axis.
    home : array_like, shape (4, 4)
        The tool pose at the home configuration; a rigid transform.
    joint_names : sequence of str, optional
        One per joint; ``joint1`` … ``jointn`` by default.
    limits : array_like, shape (n, 2), optional
        (lower, upper) per joint in radians; ±inf where a joint has none (the default).
    base_link, tip_link : str
        The frames the chain runs between (the URDF link names).
    name : str
        The robot's name.
    mimic : sequence of Mimic, optional
        Joints whose angle follows another joint's (:mod:`ik_core.model.mimic`); a joint vector
        is then a full vector with them at their masters' values.

    Attributes
    ----------
    n : int
        The number of joints.
    axes, points, home, limits : numpy.ndarray
        As given (axes normalized), read-only.
    fixed_frames : dict of str to numpy.ndarray, shape (4, 4)
        Frames rigidly attached to the base, as poses in the base frame.

    Raises
    ------
    ValueError
        For no joints, mismatched shapes, a NaN or infinite entry, a home pose that is not a
        rigid transform, a zero axis, or limits that are not (lower <= upper) pairs; the message
        names the offending value.

    """

    def __init__(
        self,
        axes,
        points,
        home,
        joint_names=None,
        limits=None,
        base_link='base_link',
        tip_link='tool0',
        name='',
        mimic=(),
    ):
        axes = np.array(axes, dtype=float).reshape(-1, 3)
        points = np.array(points, dtype=float).reshape(-1, 3)
        home = np.array(home, dtype=float)
        n = axes.shape[0]
        if n == 0:
            raise ValueError('a chain needs at least one revolute joint')
        if points.shape != (n, 3):
            raise ValueError(f'{n} axes but {points.shape[0]} axis points')
        if home.shape != (4, 4):
            raise ValueError(f'home pose must be 4x4, got shape {home.shape}')
        for name_, arr in (('axes', axes), ('points', points), ('home', home)):
            if not np.all(np.isfinite(arr)):
                raise ValueError(f'chain {name_} contain NaN or infinite values: {arr.tolist()}')
        rot = home[:3, :3]
        if (
            np.abs(rot.T @ rot - np.eye(3)).max() > HOME_RIGID_TOLERANCE
            or abs(np.linalg.det(rot) - 1.0) > HOME_RIGID_TOLERANCE
            or np.abs(home[3] - [0.0, 0.0, 0.0, 1.0]).max() > HOME_RIGID_TOLERANCE
        ):
            # FK turns two columns of the home rotation and takes the third as their cross product
            raise ValueError(
                'home pose must be a rigid transform (orthonormal, right-handed rotation; last '
                'row '
                f'0 0 0 1), got {home.tolist()}'
            )
        norms = np.linalg.norm(axes, axis=1)
        if np.any(norms < 1e-12):
            bad = int(np.argmin(norms))
            raise ValueError(f'joint {bad + 1} has a zero axis {axes[bad].tolist()}')
        self.axes = axes / norms[:, None]
        self.points = points
        self.home = home
        self.joint_names = (
            list(joint_names) if joint_names is not None else [f'joint{i + 1}' for i in range(n)]
        )
        if len(self.joint_names) != n:
            raise ValueError(f'{n} joints but {len(self.joint_names)} joint names')
        if limits is None:
            limits = np.tile([-np.inf, np.inf], (n, 1))
        limits = np.array(limits, dtype=float).reshape(n, 2)
        if np.any(np.isnan(limits)) or np.any(limits[:, 0] > limits[:, 1]):
            raise ValueError(f'joint limits must be (lower <= upper) pairs, got {limits.tolist()}')
        self.limits = limits
        self.base_link = base_link
        self.tip_link = tip_link
        self.name = name
        self.mimic = check_mimic(mimic, n)
        # what is derived from the structure (fixed at load time), made on first use
        self.cache = ChainCache()
        # frames rigidly attached to the base ({name: pose in the base frame}); URDF fills it
        self.fixed_frames = {base_link: np.eye(4)}
        for arr in (self.axes, self.points, self.home, self.limits):
            arr.setflags(write=False)

    # ------------------------------------------------------------------ basics
    @property
    def n(self) -> int:
        """Return the number of joints."""
        return self.axes.shape[0]

    @cached_property
    def arrays(self) -> ChainArrays:
        """
        Return this chain's :class:`ChainArrays`.

        Its POE data and limits as the kernels take them.
        """
        return ChainArrays.of(self.axes, self.points, self.home, self.limits)

    @cached_property
    def scale(self) -> float:
        """
        Return a characteristic length of the robot (m), for relative tolerances.

        The largest distance from the base origin to an axis point or the home
        tool point; 1.0 for a robot of zero size.
        """
        pts = np.vstack([self.points, self.home[:3, 3]])
        s = float(np.max(np.linalg.norm(pts, axis=1)))
        return s if s > 0.0 else 1.0

    def with_limits(self, limits):
        """
        Return the same chain with other joint limits (n, 2), rad; its fixed frames kept.

        A new chain (its derived data computed afresh: the solver choice, the kernels'
        constants and the limit handling depend on the limits); ``ValueError`` as the
        constructor's for limits that are not (lower <= upper) pairs.
        """
        other = Chain(
            self.axes,
            self.points,
            self.home,
            self.joint_names,
            limits,
            self.base_link,
            self.tip_link,
            self.name,
            self.mimic,
        )
        other.fixed_frames = dict(self.fixed_frames)
        return other

    @cached_property
    def free(self) -> 'Chain':
        """
        Return this chain without its mimic couplings: each mimic joint a joint of its own.

        The chain itself when it has none (:mod:`ik_core.mimic_route` solves a coupled chain on
        this one).
        """
        if not self.mimic:
            return self
        other = Chain(
            self.axes,
            self.points,
            self.home,
            self.joint_names,
            self.limits,
            self.base_link,
            self.tip_link,
            self.name,
        )
        other.fixed_frames = dict(self.fixed_frames)
        return other

    def __repr__(self):
        return (
            f'Chain(name={self.name!r}, n={self.n}, joints={self.joint_names}, '
            f'base={self.base_link!r}, tip={self.tip_link!r})'
        )

    @classmethod
    def from_dh(
        cls,
        a,
        alpha,
        d,
        theta_offset=None,
        convention='standard',
        joint_limits=None,
        base=None,
        tool=None,
        **kw,
    ):
        """
        Build a chain from D–H parameters; see :func:`ik_core.model.dh.chain_from_dh`.

        Parameters
        ----------
        a, alpha, d : array_like, shape (n,)
            The D–H rows: link lengths (m), twists (rad) and offsets (m).
        theta_offset : array_like, shape (n,), optional
            The joint angle of each row at the chain's zero configuration (rad); zeros by default.
        convention : {'standard', 'modified'}
            Standard D–H, ``Rz(θ) Tz(d) Tx(a) Rx(α)`` per row, or the modified D–H of Craig's
            *Introduction to Robotics: Mechanics and Control*, ``Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ)
            Tz(d)``.
        joint_limits : array_like, shape (n, 2), optional
            (lower, upper) per joint in radians.
        base, tool : array_like, shape (4, 4), optional
            Fixed transforms before the first row and after the last.
        **kw
            Passed to :class:`Chain` (``joint_names``, ``base_link``, ``tip_link``, ``name``).

        Returns
        -------
        Chain

        Raises
        ------
        ValueError
            For an unknown convention or rows of different lengths.

        """
        from .dh import chain_from_dh

        return chain_from_dh(a, alpha, d, theta_offset, convention, joint_limits, base, tool, **kw)

    # ------------------------------------------------------------------ FK
    def check_q(self, q):
        """``q`` as a float array of shape (n,) or (N, n); ``ValueError`` otherwise."""
        q = np.asarray(q, dtype=float)
        if q.shape[-1:] != (self.n,) or q.ndim > 2:
            raise ValueError(
                f'joint vector must have shape ({self.n},) or (N, {self.n}), got {q.shape}'
            )
        if not np.all(np.isfinite(q)):
            raise ValueError(f'joint vector contains NaN or infinite values: {q.tolist()}')
        return q

    @cached_property
    def _screw_constants(self):
        """
        Return per joint ``K = [h]×``, ``K²``, ``K p`` and ``K² p``.

        Rodrigues as ``R = I + sθ K + (1 - cθ) K²``.
        """
        K = skew(self.axes)
        K2 = K @ K
        return (
            K,
            K2,
            np.einsum('nij,nj->ni', K, self.points),
            np.einsum('nij,nj->ni', K2, self.points),
        )

    def joint_exponentials(self, q):
        """
        ``exp(ξ_i q_i)`` for every joint: shape (..., n, 4, 4).

        ``R = I + sin q K + (1 - cos q) K²`` (Rodrigues, the robotics cheat sheet) and
        ``t = (I - R) p = -(sin q K p + (1 - cos q) K² p)``, with the K terms
        precomputed per chain.
        """
        q = np.asarray(q, dtype=float)
        K, K2, Kp, K2p = self._screw_constants
        s, v = np.sin(q)[..., None, None], (1.0 - np.cos(q))[..., None, None]
        E = np.zeros(q.shape + (4, 4))
        E[..., :3, :3] = np.eye(3) + s * K + v * K2
        E[..., :3, 3] = -(s[..., 0] * Kp + v[..., 0] * K2p)
        E[..., 3, 3] = 1.0
        return E

    def fk(self, q):
        """
        Return the tool pose(s) in the base frame.

        The compiled POE product (:mod:`ik_core.model.poe_kernel`), row by row.

        Parameters
        ----------
        q : array_like, shape (n,) or (N, n)
            Joint angles in radians.

        Returns
        -------
        numpy.ndarray, shape (4, 4) or (N, 4, 4)
            The tool pose of each configuration.

        Raises
        ------
        ValueError
            For another shape or a NaN or infinite angle.

        """
        q = np.ascontiguousarray(self.check_q(q))
        a = self.arrays
        rows = q.reshape(-1, self.n)
        out = np.empty((rows.shape[0], 4, 4))
        poe_pose_rows(rows.shape[0], a.axes, a.points, a.home, rows, out)
        return out[0] if q.ndim == 1 else out

    def fk_position(self, q):
        """Tool point(s) only, shape (3,) or (N, 3)."""
        q = np.ascontiguousarray(self.check_q(q))
        a = self.arrays
        rows = q.reshape(-1, self.n)
        out = np.empty((rows.shape[0], 3))
        poe_point_rows(rows.shape[0], a.axes, a.points, a.home, rows, out)
        return out[0] if q.ndim == 1 else out

    def skeleton(self, q):
        """
        Joint positions and axes at ``q`` for drawing the arm.

        See :func:`ik_core.model.skeleton.skeleton`.
        """
        from .skeleton import skeleton

        return skeleton(self, q)

    # ------------------------------------------------------------------ structure
    def axis_relation(self, i, j, tol=None, angle_tol=1e-9) -> AxisRelation:
        """
        Relation of joint axes ``i`` and ``j`` (0-based) at the zero configuration.

        Lengths are compared with ``tol`` (default ``1e-9 · scale``), directions
        with ``angle_tol`` (radians).  For adjacent axes (``j = i + 1``) the
        relation is the same in every configuration (both axes move together
        with joint i's link); for non-adjacent ones it holds at ``q = 0`` and
        may change with the joints between them (PUMA axes 4 and 6 coincide at
        ``q5 = 0`` only).
        """
        tol = 1e-9 * self.scale if tol is None else tol
        hi, hj = self.axes[i], self.axes[j]
        pi, pj = self.points[i], self.points[j]
        n = _cross3(hi.tolist(), hj.tolist())
        sin_angle = math.sqrt(_dot3(n, n))
        angle = math.asin(min(sin_angle, 1.0))
        ci, cj, parallel = closest_points_of_lines(pi, hi, pj, hj, parallel_tol=angle_tol**2)
        d = (cj - ci).tolist()
        dist = math.sqrt(_dot3(d, d))
        if parallel:
            kind = 'coincident' if dist < tol else 'parallel'
        else:
            kind = 'intersecting' if dist < tol else 'skew'
        return AxisRelation(i, j, kind, dist, ci, cj, angle)

    def structure(self):
        """Every pair of axes: a dict ``{(i, j): AxisRelation}`` for i < j."""
        return {
            (i, j): self.axis_relation(i, j) for i in range(self.n) for j in range(i + 1, self.n)
        }
