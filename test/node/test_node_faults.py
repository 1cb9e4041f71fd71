"""ik_node under faults: signals during a busy stream, a restart while clients keep publishing, bad robot files."""

import signal
import subprocess
from pathlib import Path

import numpy as np
import pytest

from ik_core import load_urdf

from .ros_helpers import IK_NODE, REPO, Client, NodeProcess, spin_until
from .soak import run_soak

BAD = REPO / "test" / "data" / "bad_urdf"


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_signal_during_a_busy_stream_exits_cleanly(ros_context, sig):
    """The signal arrives half-way through a 1 kHz mixed stream, most likely while a callback is solving."""
    proc = NodeProcess(f"ik_sig_{sig.name.lower()}")
    try:
        res = run_soak(ros_context, proc.name, proc.proc.pid, 1.0, drain=0.0, hooks={500: lambda: proc.proc.send_signal(sig)})
        assert not res.wrong
        proc.proc.wait(timeout=10.0)
    finally:
        code, secs, out = proc.stop(sig)
    assert code == 0, out
    # a callback still running when the signal shuts the context down cannot publish: one calm line, no error
    assert "Traceback" not in out and "internal error" not in out and "[ERROR]" not in out and "Failed to publish" not in out, out


def test_restart_while_a_client_keeps_publishing(ros_context):
    """The node is stopped and started again under the same name; the client's publisher never goes away."""
    chain = load_urdf(REPO / "urdf" / "custom_3R_new.urdf")
    rng = np.random.default_rng(21)
    proc = NodeProcess("ik_restart")
    client = Client(ros_context, "ik_restart")
    try:
        assert client.wait_connected(), proc.stop()[2]
        sent = {}
        for _ in range(20):
            p = chain.fk_position(rng.uniform(-np.pi, np.pi, 3))
            sent[client.send_point(p)] = p
        spin_until(client.executor, lambda: all(any(m.header.stamp.sec == s for m in client.chosen) for s in sent), 5.0)
        code, _, out = proc.stop()
        assert code == 0, out
        for _ in range(10):  # published while no node runs: lost, never answered wrongly later
            p = chain.fk_position(rng.uniform(-np.pi, np.pi, 3))
            sent[client.send_point(p)] = p
        proc = NodeProcess("ik_restart")
        assert client.wait_connected(), proc.stop()[2]
        for _ in range(20):
            p = chain.fk_position(rng.uniform(-np.pi, np.pi, 3))
            sent[client.send_point(p)] = p
        last = max(sent)
        assert spin_until(client.executor, lambda: any(m.header.stamp.sec == last for m in client.chosen), 10.0)
        for m in client.chosen + client.solutions:
            if m.header.stamp.sec in sent:
                assert np.linalg.norm(chain.fk_position(np.array(m.position)) - sent[m.header.stamp.sec]) <= 1e-6
        assert proc.proc.poll() is None
    finally:
        client.destroy()
        code, _, out = proc.stop()
        assert code == 0, out


# each corpus file: the node exits non-zero at start-up and its log names the problem (urdf file, expected words)
CORPUS = [
    ("not_xml.urdf", "not well-formed XML"),
    ("no_joints.urdf", "no joints"),
    ("loop.urdf", "loop"),
    ("prismatic_in_chain.urdf", "joint 'slider' is prismatic"),
    ("mimic_in_chain.urdf", "joint 'j2' mimics joint 'j1'"),
    ("zero_axis.urdf", "joint 'j1' has a zero axis"),
    ("nan_axis.urdf", "joint 'j1' has an invalid axis"),
    ("missing_parent_link.urdf", "parent link 'ghost_link', which does not exist"),
    ("two_leaves.urdf", "tip is ambiguous; set tip_link"),
    ("seven_dof.urdf", "7 joints"),
]


def test_the_corpus_covers_every_bad_file():
    assert sorted(name for name, _ in CORPUS) == sorted(p.name for p in BAD.glob("*.urdf"))


@pytest.mark.parametrize("name,expect", CORPUS)
def test_bad_robot_file_stops_the_node_at_start_up_with_a_readable_reason(name, expect):
    r = subprocess.run([IK_NODE, "--ros-args", "-r", "__node:=ik_badfile", "-p", f"urdf_path:={BAD / name}"],
                       capture_output=True, text=True, timeout=30)
    log = r.stdout + r.stderr
    assert r.returncode == 1, log
    line = next((ln for ln in log.splitlines() if expect in ln), None)
    assert line is not None and "[ERROR]" in line and name in line, log
    assert "Traceback" not in log, log
    assert Path(BAD / name).is_file()
