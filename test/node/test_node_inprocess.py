"""The node object in this process (rclpy, no subprocess): a bug in a callback is reported, not fatal."""

import numpy as np
import pytest
import rclpy
from geometry_msgs.msg import PointStamped

from ik_node.node import IkNode


@pytest.fixture
def node(ros_context):
    n = IkNode(context=ros_context, cli_args=["--ros-args", "-r", "__node:=ik_inproc"])
    yield n
    n.destroy_node()


def test_an_internal_error_is_reported_and_the_node_keeps_answering(node, monkeypatch):
    published = []
    # the node reuses one JointState (publish serializes it at once): keep what each publish was given
    monkeypatch.setattr(node.pub_joint_states, "publish", lambda m: published.append(list(m.position)))
    monkeypatch.setattr(node.pub_solutions, "publish", lambda m: None)
    real = node.session.solve_point

    def broken(*a, **k):
        raise RuntimeError("simulated bug")

    monkeypatch.setattr(node.session, "solve_point", broken)
    msg = PointStamped()
    msg.point.x, msg.point.y, msg.point.z = 1.7018, 0.0164, 1.8294
    node.on_target(msg)  # must not raise
    level, message, values = node.session.diagnostics()
    assert level == 2 and "internal error in ~/target: RuntimeError: simulated bug" in message
    assert not published
    monkeypatch.setattr(node.session, "solve_point", real)
    node.on_target(msg)
    assert len(published) == 1 and np.allclose(np.degrees(published[0]), (-14.652, -6.606, -147.603), atol=2e-3)
    assert rclpy.ok(context=node.context)
