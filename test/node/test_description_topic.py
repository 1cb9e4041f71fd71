"""
ik_node with ``robot_description_topic``: the robot from a real std_msgs/String publisher.

Two node processes, started together (about 5 s of the module's cost): ``ik_desc_late``, whose
topic has no description when it starts, and ``ik_desc_early``, whose description is published
(transient local, as robot_state_publisher does) before the node exists.  The late node's test
walks through the states in order — no robot, a bad first description, a robot, a reload, a bad
reload — since each is the state the next one starts from.
"""

from ik_core import load_urdf, solve
import numpy as np
import pytest
from rcl_interfaces.msg import Log
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from .ros_helpers import Client, NodeProcess, REPO, spin_until

PROBE_3R = (1.7018, 0.0164, 1.8294)
LATCHED = QoSProfile(
    depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
)


def _urdf(name):
    return (REPO / 'urdf' / name).read_text()


class Described:
    """A node process on a description topic, its client, the topic's publisher and its log."""

    def __init__(self, ros_context, name, first=None):
        self.topic = f'/{name}_robot_description'
        self.client = Client(ros_context, name)
        node = self.client.node
        self.publisher = node.create_publisher(String, self.topic, LATCHED)
        if first is not None:  # before the node process exists
            self.publisher.publish(String(data=first))
        self.log = []
        rosout_qos = QoSProfile(
            depth=1000,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL,
        )
        node.create_subscription(
            Log, '/rosout', lambda m: m.name == name and self.log.append(m.msg), rosout_qos
        )
        self.proc = NodeProcess(name, [('robot_description_topic', self.topic)])

    def publish(self, text):
        subscribed = lambda: self.publisher.get_subscription_count() > 0  # noqa: E731
        assert spin_until(self.client.executor, subscribed)
        self.publisher.publish(String(data=text))

    def status_after(self, predicate, send=None, timeout=20.0):
        """
        Return the first /diagnostics status from now on that ``predicate`` accepts.

        ``predicate(message, values)``.

        ``send``: called every 0.5 s meanwhile (a target, so that the node reports).
        """
        c = self.client
        n0 = len(c.diagnostics)

        def found():
            return next(
                (
                    st
                    for st in c.diagnostics[n0:]
                    if predicate(st.message, {kv.key: kv.value for kv in st.values})
                ),
                None,
            )

        for _ in range(int(timeout / 0.5)):
            if send is not None:
                send()
            if spin_until(c.executor, lambda: found() is not None, 0.5):
                return found()
        return None

    def logged(self, words, timeout=10.0):
        """Return the first line of the node's log holding ``words``, or None."""
        spin_until(self.client.executor, lambda: any(words in m for m in self.log), timeout)
        return next((m for m in self.log if words in m), None)

    def stop(self):
        self.client.destroy()
        return self.proc.stop()


@pytest.fixture(scope='module')
def described(ros_context):
    late = Described(ros_context, 'ik_desc_late')
    early = Described(ros_context, 'ik_desc_early', first=_urdf('custom_3R_new.urdf'))
    yield late, early
    for d in (late, early):
        code, secs, out = d.stop()
        assert code == 0 and secs < 2.0, f'SIGINT: exit {code} after {secs:.2f} s\n{out}'


def _answered(client, stamp):
    return any(m.header.stamp.sec == stamp for m in client.solutions + client.chosen)


def test_a_description_published_before_the_node_started_is_its_robot(described):
    _, early = described
    c = early.client
    assert c.wait_connected(PROBE_3R), early.proc.stop()[2]
    chain = load_urdf(REPO / 'urdf' / 'custom_3R_new.urdf')
    stamp = c.send_point(PROBE_3R)
    branches, chosen = c.answer(stamp)
    want = solve(chain, np.array(PROBE_3R))
    assert len(branches) == want.count >= 1
    assert np.allclose(chain.fk(np.array(chosen))[:3, 3], PROBE_3R, atol=1e-6)
    st = early.status_after(lambda m, v: v.get('robot_descriptions_loaded') == '1')
    assert st is not None
    assert {kv.key: kv.value for kv in st.values}['robot'] == 'custom_3R_new'
    assert early.logged(f"robot from {early.topic}: 'custom_3R_new'") is not None


def test_targets_wait_for_a_robot_from_the_topic_which_is_reloaded_and_kept_when_bad(described):
    late, _ = described
    c = late.client
    assert c._matched(20.0), late.proc.stop()[2]

    # 1. no robot yet: targets and paths are refused with the reason, nothing is answered
    stamps = []
    st = late.status_after(
        lambda m, v: 'no robot loaded yet' in m and 'rejected: no robot' in v,
        send=lambda: stamps.append(c.send_point(PROBE_3R)),
    )
    assert st is not None and st.level == b'\x02', [d.message for d in c.diagnostics[-3:]]
    assert late.topic in st.message
    c.send_path([PROBE_3R, PROBE_3R])
    assert late.status_after(lambda m, v: v.get('paths rejected: no robot') == '1') is not None
    assert not any(_answered(c, s) for s in stamps)

    # 2. a malformed first description is refused: still no robot
    late.publish('<robot name="broken"><link name="a"')
    st = late.status_after(lambda m, v: v.get('robot_descriptions_refused') == '1')
    assert st is not None
    values = {kv.key: kv.value for kv in st.values}
    assert 'not well-formed XML' in values['robot_description_last_refused'], values
    assert values['robot'] == '' and values['robot_descriptions_loaded'] == '0'
    assert late.logged('still no robot') is not None

    # 3. the first good description: the robot, and targets are answered
    chain_3r = load_urdf(REPO / 'urdf' / 'custom_3R_new.urdf')
    late.publish(_urdf('custom_3R_new.urdf'))
    assert c.wait_connected(PROBE_3R), late.proc.stop()[2]
    assert 'solver auto: pieper' in late.logged(f"robot from {late.topic}: 'custom_3R_new'")
    stamp = c.send_point(PROBE_3R)
    branches, chosen = c.answer(stamp)
    assert len(branches) == solve(chain_3r, np.array(PROBE_3R)).count
    assert c.chosen[-1].name == chain_3r.joint_names

    # 4. a new description: reloaded, the solver chosen again and logged with its reason
    chain_6r = load_urdf(REPO / 'urdf' / 'dq_6r.urdf')
    q = np.array([0.3, -0.5, 0.4, 0.2, 0.6, -0.3])
    T = chain_6r.fk(q)
    late.publish(_urdf('dq_6r.urdf'))
    line = late.logged("'custom_3R_new' replaced by 'dq_6r'")
    assert line is not None and 'solver auto: paden_kahan' in line, late.log[-3:]
    st = late.status_after(lambda m, v: v.get('robot') == 'dq_6r')
    assert st is not None
    values = {kv.key: kv.value for kv in st.values}
    assert values['solver'] == 'paden_kahan' and values['robot_descriptions_loaded'] == '2'
    stamp = c.send_pose(T)
    branches, chosen = c.answer(stamp)
    assert any(np.allclose(b, q, atol=1e-6) for b in branches)
    assert np.allclose(chain_6r.fk(np.array(chosen)), T, atol=1e-6)

    # 5. a chain no solver handles (a 7-joint arm, no held joint): refused, dq_6r stays
    late.publish(_urdf('panda.urdf'))
    st = late.status_after(lambda m, v: v.get('robot_descriptions_refused') == '2')
    assert st is not None and st.level == b'\x02'
    values = {kv.key: kv.value for kv in st.values}
    assert 'no solver for the robot' in st.message and 'redundancy.joint' in st.message
    assert values['robot'] == 'dq_6r'
    assert late.logged("the robot stays 'dq_6r'") is not None
    stamp = c.send_pose(T)
    branches, chosen = c.answer(stamp)
    assert any(np.allclose(b, q, atol=1e-6) for b in branches)


def test_a_path_solved_for_a_robot_that_was_replaced_meanwhile_is_refused(ros_context):
    """In this process: the path thread's work, a reload, then the executor's publishing."""
    from geometry_msgs.msg import PoseStamped
    from ik_node.node import IkNode
    from nav_msgs.msg import Path as PathMsg
    from rclpy.serialization import serialize_message

    node = IkNode(
        context=ros_context,
        cli_args=[
            '--ros-args',
            '-r',
            '__node:=ik_desc_inproc',
            '-p',
            'robot_description_topic:=rd_inproc',
        ],
    )
    try:
        published = []
        node.pub_trajectory.publish = published.append
        node.on_robot_description(String(data=_urdf('custom_3R_new.urdf')))
        path = PathMsg()
        for p in (PROBE_3R, (1.70, 0.02, 1.83)):
            ps = PoseStamped()
            ps.pose.position.x, ps.pose.position.y, ps.pose.position.z = p
            path.poses.append(ps)
        job = (serialize_message(path), 1000, 50.0)
        node._solve_path(job)  # solved for custom_3R_new ...
        # ... replaced before it is published
        node.on_robot_description(String(data=_urdf('dq_6r.urdf')))
        node._publish_paths()
        assert not published
        extra = node.session.stats.extra
        assert extra['paths rejected: robot changed'] == '1'
        assert 'the robot changed while the path was solved' in node.session.stats.last_error
        node.on_robot_description(String(data=_urdf('custom_3R_new.urdf')))
        node._solve_path(job)  # solved and published for the robot there is now
        node._publish_paths()
        assert len(published) == 1
    finally:
        node.destroy_node()


def test_a_topic_name_rcl_cannot_resolve_is_refused_at_start_up(ros_context):
    from ik_node.node import IkNode, StartupError

    with pytest.raises(
        StartupError,
        match="robot_description_topic '1x' cannot be used: topic "
        'name token must not start with a number$',
    ):
        IkNode(
            context=ros_context,
            cli_args=[
                '--ros-args',
                '-r',
                '__node:=ik_desc_badname',
                '-p',
                'robot_description_topic:=1x',
            ],
        )
