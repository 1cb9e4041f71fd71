"""Fixtures: one rclpy context for the test process; ik_node subprocesses per robot."""

import numpy as np
import pytest
import rclpy

from .ros_helpers import Client, EXIT_BOUND_S, NodeProcess, REPO


@pytest.fixture(scope='session')
def ros_context():
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.shutdown(context=ctx)


def _node_and_client(ros_context, name, params, probe):
    proc = NodeProcess(name, params)
    client = Client(ros_context, name)
    if not client.wait_connected(probe):
        code, _, out = proc.stop()
        pytest.fail(f"ik_node '{name}' did not become discoverable (exit {code}):\n{out}")
    return proc, client


@pytest.fixture(scope='session')
def node_3r(ros_context):
    """ik_node on the default robot (custom_3R_new), under its own name."""
    proc, client = _node_and_client(ros_context, 'ik_node', [], (1.7018, 0.0164, 1.8294))
    yield client
    client.destroy()
    code, secs, out = proc.stop()
    assert code == 0 and secs < EXIT_BOUND_S, f'SIGINT: exit {code} after {secs:.2f} s\n{out}'


@pytest.fixture(scope='session')
def node_dq(ros_context):
    """ik_node on the dual-quaternion paper's arm (a 6-DOF spherical wrist), node name ik_dq."""
    proc, client = _node_and_client(
        ros_context, 'ik_dq', [('urdf_path', str(REPO / 'urdf' / 'dq_6r.urdf'))], (0.6, 0.5, 0.7)
    )
    yield client
    client.destroy()
    code, secs, out = proc.stop()
    assert code == 0 and secs < EXIT_BOUND_S, f'SIGINT: exit {code} after {secs:.2f} s\n{out}'


@pytest.fixture
def rng():
    return np.random.default_rng(17)
