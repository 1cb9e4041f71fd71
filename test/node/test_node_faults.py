"""
ik_node under faults: signals during a busy stream, a restart while clients keep publishing.

Also a publisher killed mid-stream, subscribers that come and go, and bad robot files.
"""

from pathlib import Path
import re
import signal
import subprocess
import sys

from ik_core import load_urdf
import numpy as np
import pytest
import rclpy
from rclpy.qos import qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from .ros_helpers import Client, IK_NODE, NodeProcess, REPO, spin_until, start_ups
from .soak import run_soak
from .target_publisher import target_of

BAD = REPO / 'test' / 'data' / 'bad_urdf'


# rclpy's own noise at interpreter exit: a Task whose __init__ the signal interrupted is collected
# and its Future.__del__ reads an attribute never set (rclpy/task.py; seen once in CI, 1 of 2
# signals)
_RCLPY_TASK_GC = re.compile(
    r'Exception ignored in: <function Future.__del__ at 0x[0-9a-f]+>\n'
    r'Traceback \(most recent call last\):\n(?:  .*\n)+?'
    r"AttributeError: 'Task' object has no attribute '_exception'\n?"
)


def _without_rclpy_task_gc_noise(out):
    return _RCLPY_TASK_GC.sub('', out)


@pytest.mark.parametrize('sig', [signal.SIGTERM, signal.SIGINT])
def test_signal_during_a_busy_stream_exits_cleanly(ros_context, sig):
    """
    The signal arrives half-way through a 1 kHz mixed stream.

    Most likely while a callback is solving.
    """
    proc = NodeProcess(f'ik_sig_{sig.name.lower()}')
    try:
        res = run_soak(
            ros_context,
            proc.name,
            proc.proc.pid,
            1.0,
            drain=0.0,
            hooks={500: lambda: proc.proc.send_signal(sig)},
        )
        assert not res.wrong
        proc.proc.wait(timeout=10.0)
    finally:
        code, secs, out = proc.stop(sig)
    assert code == 0, out
    out = _without_rclpy_task_gc_noise(out)
    # a callback still running when the signal shuts the context down cannot publish: one calm
    # line, no error
    assert (
        'Traceback' not in out
        and 'internal error' not in out
        and '[ERROR]' not in out
        and 'Failed to publish' not in out
    ), out


def test_restart_while_a_client_keeps_publishing(ros_context):
    """
    The node is stopped and started again under the same name.

    The client's publisher never goes away.
    """
    chain = load_urdf(REPO / 'urdf' / 'custom_3R_new.urdf')
    rng = np.random.default_rng(21)
    proc = NodeProcess('ik_restart')
    client = Client(ros_context, 'ik_restart')
    try:
        assert client.wait_connected(), proc.stop()[2]
        sent = {}
        for _ in range(20):
            p = chain.fk_position(rng.uniform(-np.pi, np.pi, 3))
            sent[client.send_point(p)] = p
        spin_until(
            client.executor,
            lambda: all(any(m.header.stamp.sec == s for m in client.chosen) for s in sent),
            5.0,
        )
        code, _, out = proc.stop()
        assert code == 0, out
        for _ in range(10):  # published while no node runs: lost, never answered wrongly later
            p = chain.fk_position(rng.uniform(-np.pi, np.pi, 3))
            sent[client.send_point(p)] = p
        proc = NodeProcess('ik_restart')
        assert client.wait_connected(), proc.stop()[2]
        for _ in range(20):
            p = chain.fk_position(rng.uniform(-np.pi, np.pi, 3))
            sent[client.send_point(p)] = p
        last = max(sent)
        assert spin_until(
            client.executor, lambda: any(m.header.stamp.sec == last for m in client.chosen), 10.0
        )
        for m in client.chosen + client.solutions:
            if m.header.stamp.sec in sent:
                assert (
                    np.linalg.norm(
                        chain.fk_position(np.array(m.position)) - sent[m.header.stamp.sec]
                    )
                    <= 1e-6
                )
        assert proc.proc.poll() is None
    finally:
        client.destroy()
        code, _, out = proc.stop()
        assert code == 0, out


def _wrong_answers(chain, messages, target_of_stamp):
    """
    Answers (JointState) whose FK misses the target their stamp names.

    Stamps not in ``target_of_stamp`` are skipped.
    """
    wrong = []
    for m in messages:
        p = target_of_stamp(m.header.stamp.sec)
        if p is not None and np.linalg.norm(chain.fk_position(np.array(m.position)) - p) > 1e-6:
            wrong.append(m.header.stamp.sec)
    return wrong


def _start_publisher(node_name, first_stamp, rate_hz=200):
    return subprocess.Popen(
        [
            sys.executable,
            '-m',
            'test.node.target_publisher',
            node_name,
            str(first_stamp),
            str(rate_hz),
        ],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )


def test_a_publisher_killed_mid_stream_then_a_new_one(ros_context):
    """
    A separate client process is SIGKILLed while publishing.

    The node goes on and answers its successor.
    """
    chain = load_urdf(REPO / 'urdf' / 'custom_3R_new.urdf')
    first = {'killed': 10_000_000, 'new': 20_000_000}
    proc = NodeProcess('ik_pubkill')
    client = Client(ros_context, 'ik_pubkill')
    publishers = []

    def answers(who):
        return [
            m for m in client.chosen if first[who] <= m.header.stamp.sec < first[who] + 1_000_000
        ]

    def target_of_stamp(stamp):
        return target_of(chain, stamp) if stamp >= first['killed'] else None

    try:
        assert client.wait_connected(), proc.stop()[2]
        publishers.append(_start_publisher('ik_pubkill', first['killed']))
        assert spin_until(client.executor, lambda: len(answers('killed')) >= 200, 30.0), (
            publishers[-1].stdout.read()
        )
        publishers[-1].kill()  # SIGKILL: no goodbye to the node, its writer just stops
        publishers[-1].wait()
        publishers.append(_start_publisher('ik_pubkill', first['new']))
        assert spin_until(client.executor, lambda: len(answers('new')) >= 200, 30.0), publishers[
            -1
        ].stdout.read()
        assert proc.proc.poll() is None
        assert not _wrong_answers(chain, client.chosen + client.solutions, target_of_stamp)
    finally:
        for p in publishers:
            if p.poll() is None:
                p.kill()
                p.wait()
        client.destroy()
        code, _, out = proc.stop()
    assert code == 0, out
    assert 'internal error' not in out and 'Traceback' not in out, out


def test_subscribers_that_come_and_go_while_targets_stream(ros_context):
    """
    20 times: a subscriber to ~/joint_states appears (reliable or best effort).

    Hears a few answers, goes away.
    """
    chain = load_urdf(REPO / 'urdf' / 'custom_3R_new.urdf')
    rng = np.random.default_rng(33)
    proc = NodeProcess('ik_subflap')
    client = Client(ros_context, 'ik_subflap')
    sent, heard = {}, []
    try:
        assert client.wait_connected(), proc.stop()[2]
        for cycle in range(20):
            extra = rclpy.create_node(f'flapping_subscriber_{cycle}', context=ros_context)
            qos = (
                qos_profile_sensor_data
                if cycle % 2
                else QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
            )
            sub = extra.create_subscription(
                JointState, '/ik_subflap/joint_states', heard.append, qos
            )
            client.executor.add_node(extra)
            spin_until(client.executor, lambda: sub.get_publisher_count() > 0, 5.0)
            for _ in range(10):
                p = chain.fk_position(rng.uniform(-np.pi, np.pi, 3))
                sent[client.send_point(p)] = p
                spin_until(client.executor, lambda: False, 0.005)
            if cycle % 4 < 2:
                extra.destroy_subscription(sub)  # the subscription goes, its node stays a moment
                spin_until(client.executor, lambda: False, 0.01)
            client.executor.remove_node(extra)
            extra.destroy_node()
        assert spin_until(
            client.executor, lambda: set(sent) <= {m.header.stamp.sec for m in client.chosen}, 10.0
        ), sorted(set(sent) - {m.header.stamp.sec for m in client.chosen})[:10]
        assert proc.proc.poll() is None
        assert heard  # the transient subscribers were served too
        assert not _wrong_answers(chain, client.chosen + client.solutions + heard, sent.get)
    finally:
        client.destroy()
        code, _, out = proc.stop()
    assert code == 0, out
    assert 'internal error' not in out and 'Traceback' not in out, out


# each corpus file: the node exits non-zero at start-up and its log names the problem (urdf file,
# expected words)
CORPUS = [
    ('not_xml.urdf', 'not well-formed XML'),
    ('no_joints.urdf', 'no joints'),
    ('loop.urdf', 'loop'),
    ('prismatic_in_chain.urdf', "joint 'slider' is prismatic"),
    ('mimic_master_off_chain.urdf', "joint 'j2' mimics joint 'side', which is not"),
    ('zero_axis.urdf', "joint 'j1' has a zero axis"),
    ('nan_axis.urdf', 'joint \'j1\': <axis xyz="0 nan 1"> must be 3 numbers'),
    ('missing_parent_link.urdf', "parent link 'ghost_link', which does not exist"),
    ('two_leaves.urdf', 'tip is ambiguous; set tip_link'),
    ('seven_dof.urdf', '7 joints'),
]


def test_the_corpus_covers_every_bad_file():
    assert sorted(name for name, _ in CORPUS) == sorted(p.name for p in BAD.glob('*.urdf'))


@pytest.fixture(scope='module')
def corpus_start_ups():
    """Every corpus file's start-up, in one process: ``{name: (exit code, log)}``."""
    cases = [
        ['--ros-args', '-r', '__node:=ik_badfile', '-p', f'urdf_path:={BAD / name}']
        for name, _ in CORPUS
    ]
    return dict(zip((name for name, _ in CORPUS), start_ups(cases)))


def _refused_with(code, log, name, expect):
    assert code == 1, log
    line = next((ln for ln in log.splitlines() if expect in ln), None)
    assert line is not None and '[ERROR]' in line and name in line, log
    assert 'Traceback' not in log, log


@pytest.mark.parametrize('name,expect', CORPUS)
def test_bad_robot_file_stops_the_node_at_start_up_with_a_readable_reason(
    name, expect, corpus_start_ups
):
    assert Path(BAD / name).is_file()
    _refused_with(*corpus_start_ups[name], name, expect)


def test_the_installed_node_exits_1_on_a_bad_robot_file():
    """
    The console script itself, once.

    Its exit code and its log (the others run in one process).
    """
    name, expect = CORPUS[0]
    r = subprocess.run(
        [IK_NODE, '--ros-args', '-r', '__node:=ik_badfile', '-p', f'urdf_path:={BAD / name}'],
        capture_output=True,
        text=True,
        timeout=30,
    )
    _refused_with(r.returncode, r.stdout + r.stderr, name, expect)


# main() of a node that signals itself just before it creates its publishers and subscriptions:
# rclpy's handler shuts the context down, and the next creation fails
_SIGNAL_DURING_SETUP = """
import os, signal, sys
import ik_node.node as n
setup = n.IkNode._setup
def signalled_setup(self):
    os.kill(os.getpid(), signal.{sig})
    setup(self)
n.IkNode._setup = signalled_setup
sys.exit(n.main(['ik_node', '--ros-args', '-r', '__node:=ik_sig_setup_{sig}']))
"""


@pytest.mark.parametrize('sig', ['SIGINT', 'SIGTERM'])
def test_a_signal_during_start_up_is_a_stop_with_exit_0_and_no_traceback(sig):
    r = subprocess.run(
        [sys.executable, '-c', _SIGNAL_DURING_SETUP.format(sig=sig)],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=REPO,
    )
    out = r.stdout + r.stderr
    assert r.returncode == 0 and 'Traceback' not in out and '[ERROR]' not in out, out
