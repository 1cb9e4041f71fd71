"""
ik_node on hostile URDFs (test/data/hostile_urdf): refused in one line, never a traceback.

At start-up (``urdf_path``): exit 1, one ``[ERROR]`` line naming the file and the fault.  On the
``robot_description_topic``: a counted refusal, in this process, the node serving on.
"""

import os

from ik_node.node import IkNode
import pytest
from std_msgs.msg import String

from .ros_helpers import REPO, start_ups
from ..core.hostile_urdf import HOSTILE, MAX_MESSAGE_CHARS, REFUSED

# what the node's own words add around ik_core's message: the log prefix, 'cannot load ...'
NODE_PREFIX_CHARS = 200


@pytest.fixture(scope='module')
def hostile_start_ups(tmp_path_factory):
    """Every refused file's start-up, and /dev/zero's and a FIFO's, in one process."""
    fifo = tmp_path_factory.mktemp('fifo') / 'robot.urdf'
    os.mkfifo(fifo)
    cases = {name: (str(HOSTILE / name), words) for name, words in REFUSED.items()}
    cases['/dev/zero'] = ('/dev/zero', 'is not a regular file: it is a character device')
    cases['fifo'] = (str(fifo), 'is not a regular file: it is a FIFO')
    runs = start_ups(
        [['--ros-args', '-r', '__node:=ik_hostile', '-p', f'urdf_path:={path}']
         for path, _ in cases.values()]
    )
    return {name: (path, words, run) for (name, (path, words)), run in zip(cases.items(), runs)}


@pytest.mark.parametrize('name', [*sorted(REFUSED), '/dev/zero', 'fifo'])
def test_a_hostile_robot_file_stops_the_node_at_start_up_in_one_line(name, hostile_start_ups):
    path, words, (code, log) = hostile_start_ups[name]
    assert code == 1, log
    errors = [ln for ln in log.splitlines() if '[ERROR]' in ln]
    assert len(errors) == 1, log
    assert words in errors[0] and os.path.basename(path) in errors[0], log
    assert len(errors[0]) <= MAX_MESSAGE_CHARS + NODE_PREFIX_CHARS, len(errors[0])
    assert 'Traceback' not in log, log


@pytest.fixture(scope='module')
def described_node(ros_context):
    node = IkNode(
        context=ros_context,
        cli_args=['--ros-args', '-r', '__node:=ik_hostile_topic', '-p',
                  'robot_description_topic:=rd_hostile'],
    )
    yield node
    node.destroy_node()


def test_each_hostile_description_on_the_topic_is_a_counted_one_line_refusal(described_node):
    node = described_node
    for name, words in sorted(REFUSED.items()):
        before = node.description.refused
        node.on_robot_description(String(data=(HOSTILE / name).read_text(encoding='utf-8')))
        assert node.description.refused == before + 1, name
        refused = node.description.last_refused
        assert words in refused and '\n' not in refused, (name, refused)
        assert len(refused) <= MAX_MESSAGE_CHARS + NODE_PREFIX_CHARS, (name, len(refused))


def test_a_description_declaring_iso_8859_1_is_read_from_its_characters(described_node):
    node = described_node
    text = (REPO / 'urdf' / 'custom_3R_new.urdf').read_text()
    text = text.replace('<?xml version="1.0"?>', '<?xml version="1.0" encoding="ISO-8859-1"?>')
    text = text.replace('"joint2"', '"gelenk_ä"')
    assert 'encoding="ISO-8859-1"' in text and 'gelenk_ä' in text
    node.on_robot_description(String(data=text))
    assert node.session is not None, node.description.last_refused
    assert node.session.chain.joint_names == ['joint1', 'gelenk_ä', 'joint3']


def test_a_description_that_is_a_path_is_refused_not_read(described_node):
    node = described_node
    before = node.description.refused
    node.on_robot_description(String(data=str(HOSTILE / 'axis_1e200.urdf')))
    assert node.description.refused == before + 1
    assert 'not URDF XML text' in node.description.last_refused
