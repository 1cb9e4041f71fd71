"""
Messages a hostile or careless sender could put on the node's subscribed topics.

:func:`variants` walks every field of a message type (nested messages
included, via the message classes' own field lists) and yields copies of
a valid message with one field set to an extreme value of its type: NaN,
±inf, ±1e308, subnormals and signed zeros for doubles; the ends of int32
and uint32; empty, 100 kB, control-character and non-ASCII strings; empty,
too short, too long, much too long and duplicated sequences.  Then a few
whole-message cases that no single field makes (an effort-only joint state,
stamps out of order).  The node test sends them all; the hypothesis
strategies draw from the same values.
"""

from __future__ import annotations

import copy
import importlib
import math

from hypothesis import strategies as st
import numpy as np

DOUBLES = (
    math.nan,
    math.inf,
    -math.inf,
    1e308,
    -1.7976931348623157e308,
    5e-324,
    -0.0,
    1e-300,
    1e200,
)
INT32 = (-(2**31), 2**31 - 1, -1, 0)
UINT32 = (0, 999_999_999, 1_000_000_000, 2**32 - 1)
LONG_TEXT = 'x' * 100_000
STRINGS = (
    '',
    LONG_TEXT,
    '\n[ERROR] [0.0] [ik_node]: forged',
    'é€😀 \t',
    'base_link',
    'camera_link',
)
PRIMITIVES = {
    'double': DOUBLES,
    'float': DOUBLES,
    'int32': INT32,
    'uint32': UINT32,
    'string': STRINGS,
}


def _message_class(type_name):
    package, name = type_name.split('/')
    return getattr(importlib.import_module(f'{package}.msg'), name)


def _sequence_variants(element, base_len, good):
    """Return lists for a ``sequence<element>`` field whose valid length is ``base_len``."""
    if element in PRIMITIVES:
        fill = good if good is not None else PRIMITIVES[element][-1]
        out = [[], [fill] * max(base_len - 1, 0), [fill] * (base_len + 1), [fill] * 10_000]
        out += [[v] + [fill] * (base_len - 1) for v in PRIMITIVES[element]]
        return out
    return [[], [_message_class(element)()] * (base_len + 1)]


def variants(base, good_sequence_values=None, prefix=''):
    """
    Yield ``(description, message)``: copies of ``base`` with one field (at any depth) extreme.

    ``good_sequence_values``: ``{field: value}`` used to fill primitive
    sequences to a wrong length (e.g. a joint name for ``name``).
    """
    good_sequence_values = good_sequence_values or {}
    for field, type_name in type(base).get_fields_and_field_types().items():
        path = prefix + field
        value = getattr(base, field)
        if type_name in PRIMITIVES:
            for v in PRIMITIVES[type_name]:
                m = copy.deepcopy(base)
                setattr(m, field, v)
                yield f'{path} = {_short(v)}', m
        elif type_name.startswith('sequence<'):
            element = type_name[len('sequence<'):-1]
            for seq in _sequence_variants(element, len(value), good_sequence_values.get(field)):
                m = copy.deepcopy(base)
                setattr(m, field, seq)
                yield f'{path} = [{len(seq)} items, first {_short(seq[0]) if seq else "-"}]', m
            if element not in PRIMITIVES and len(
                value
            ):  # one element of the sequence made extreme
                k = len(value) // 2
                for what, inner in variants(value[k], prefix=f'{path}[{k}].'):
                    m = copy.deepcopy(base)
                    getattr(m, field)[k] = inner
                    yield what, m
        elif '/' in type_name:
            for what, inner in variants(value, good_sequence_values, prefix=path + '.'):
                m = copy.deepcopy(base)
                setattr(m, field, inner)
                yield what, m


def _short(v):
    text = repr(v)
    return text if len(text) <= 24 else text[:20] + f'…({len(text)})'


def point_target(p):
    from geometry_msgs.msg import PointStamped

    m = PointStamped()
    m.point.x, m.point.y, m.point.z = (float(v) for v in p)
    return m


def pose_target(p, q=(0.0, 0.0, 0.0, 1.0)):
    from geometry_msgs.msg import PoseStamped

    m = PoseStamped()
    m.pose.position.x, m.pose.position.y, m.pose.position.z = (float(v) for v in p)
    o = m.pose.orientation
    o.x, o.y, o.z, o.w = (float(v) for v in q)
    return m


def path(points, q=(0.0, 0.0, 0.0, 1.0), stamps=None):
    from nav_msgs.msg import Path

    m = Path()
    for i, p in enumerate(points):
        ps = pose_target(p, q)
        if stamps is not None:
            ps.header.stamp.sec, ps.header.stamp.nanosec = (
                int(v) for v in divmod(int(stamps[i]), 10**9)
            )
        m.poses.append(ps)
    return m


def joint_state(names, positions):
    from sensor_msgs.msg import JointState

    return JointState(name=list(names), position=[float(v) for v in positions])


def whole_message_cases(names, points):
    """Cases no single field makes: effort-only states, duplicated names, stamps out of order."""
    from sensor_msgs.msg import JointState

    n = len(names)
    yield 'joint_states effort only', JointState(name=list(names), effort=[1.0] * n)
    yield 'joint_states velocity only', JointState(name=list(names), velocity=[1.0] * n)
    yield 'joint_states duplicate name', joint_state([names[0], *names], [0.1] * (n + 1))
    yield (
        'joint_states duplicate name, other value',
        joint_state([*names, names[-1]], [0.1] * n + [2.0]),
    )
    yield 'joint_states 2 positions for 3 names', joint_state(names, [0.1] * (n - 1))
    yield 'joint_states 10000 names', joint_state([f'j{i}' for i in range(10_000)], [0.0] * 10_000)
    yield 'joint_states 1 MB name', joint_state(['n' * 1_000_000, *names], [0.0] * (n + 1))
    yield 'joint_states NaN position', joint_state(names, [math.nan] * n)
    yield 'joint_states 1e300 position', joint_state(names, [1e300] * n)
    yield (
        'joint_states mismatched velocity',
        JointState(name=list(names), position=[0.0] * n, velocity=[0.0]),
    )
    yield 'joint_states only other joints', joint_state(['gripper'], [0.0])
    k = len(points)
    step = 10**8  # 0.1 s
    yield 'path stamps decreasing', path(points, stamps=[(k - i) * step for i in range(k)])
    yield 'path stamps equal but one', path(points, stamps=[0] * (k - 1) + [step])
    yield 'path stamps 1 ns apart', path(points, stamps=[10**9 + i for i in range(k)])
    yield 'path stamps over 40 days', path(points, stamps=[i * 10**15 for i in range(k)])
    yield 'path one zero quaternion', _with_pose(path(points), k // 2, (0.0, 0.0, 0.0, 0.0))
    yield 'path one NaN quaternion', _with_pose(path(points), k // 2, (math.nan, 0.0, 0.0, 1.0))
    yield 'path quaternion norm 1e200', path(points, q=(0.0, 0.0, 0.0, 1e200))
    yield 'path quaternion norm 1e-200', path(points, q=(0.0, 0.0, 1e-200, 1e-200))
    yield 'path 1 MB frame on one pose', _with_frame(path(points), k // 2, 'f' * 1_000_000)
    yield 'path all poses in an unknown frame', _with_frame(path(points), None, 'map')
    big = path([points[0]] * 50_000)
    yield 'path of 50000 poses', big


def _with_pose(m, i, q):
    o = m.poses[i].pose.orientation
    o.x, o.y, o.z, o.w = q
    return m


def _with_frame(m, i, frame):
    for k, p in enumerate(m.poses):
        if i is None or k == i:
            p.header.frame_id = frame
    return m


# ---------------------------------------------------------------- hypothesis strategies
def doubles():
    """Any double, its extremes weighted in."""
    return st.one_of(
        st.sampled_from(DOUBLES),
        st.floats(allow_nan=True, allow_infinity=True),
        st.floats(-10.0, 10.0),
    )


def strings():
    return st.one_of(
        st.sampled_from(STRINGS[:1] + STRINGS[2:] + ('x' * 5000,)), st.text(max_size=20)
    )


@st.composite
def stamps(draw):
    return draw(st.sampled_from(INT32) | st.integers(-(2**31), 2**31 - 1)), draw(
        st.sampled_from(UINT32) | st.integers(0, 2**32 - 1)
    )


@st.composite
def pose_stamped(draw, finite_sometimes=True):
    use_extremes = draw(st.booleans())
    number = doubles() if use_extremes else st.floats(-2.0, 2.0)
    m = pose_target([draw(number) for _ in range(3)], [draw(number) for _ in range(4)])
    m.header.stamp.sec, m.header.stamp.nanosec = draw(stamps())
    m.header.frame_id = draw(st.sampled_from(['', '', 'base_link']) | strings())
    return m


@st.composite
def point_stamped(draw):
    m = point_target([draw(doubles()) for _ in range(3)])
    m.header.frame_id = draw(st.sampled_from(['', 'base_link']) | strings())
    return m


@st.composite
def path_message(draw, max_len=40):
    from nav_msgs.msg import Path

    m = Path()
    m.header.frame_id = draw(st.sampled_from(['', 'base_link']) | strings())
    n = draw(st.integers(0, max_len))
    kind = draw(st.sampled_from(['drawn', 'clean', 'clean_timed', 'positions_only']))
    for i in range(n):
        if kind == 'drawn':
            m.poses.append(draw(pose_stamped()))
        else:
            q = (0.0, 0.0, 0.0, 0.0) if kind == 'positions_only' else (0.0, 0.0, 0.0, 1.0)
            ps = pose_target(draw(st.lists(st.floats(-2.0, 2.0), min_size=3, max_size=3)), q)
            if kind == 'clean_timed':
                ps.header.stamp.sec = i
            m.poses.append(ps)
    return m


@st.composite
def joint_state_message(draw, names):
    n = len(names)
    pool = list(names) + ['gripper', 'x' * 200, '']
    chosen = draw(st.lists(st.sampled_from(pool), max_size=n + 3) | st.just(list(names)))
    m = joint_state(chosen, [])
    size = draw(
        st.sampled_from([len(chosen), len(chosen), 0, max(len(chosen) - 1, 0), len(chosen) + 1])
    )
    m.position = [
        draw(doubles() if draw(st.booleans()) else st.floats(-3.0, 3.0)) for _ in range(size)
    ]
    for field in ('velocity', 'effort'):
        k = draw(st.sampled_from([0, 0, len(chosen), len(chosen) + 2]))
        setattr(m, field, [0.0] * k)
    return m


def random_unit_quaternions(rng, k):
    q = rng.normal(size=(k, 4))
    return q / np.linalg.norm(q, axis=1)[:, None]
