"""
``launch/ik_node.launch.py`` without ROS launch (no PyPI wheel of ``launch``/``launch_ros``).

Statically: the file declares its arguments with ``DeclareLaunchArgument`` and reads them with
``LaunchConfiguration``.  Then run: it is imported with small stand-ins for the four launch
classes (recording what they are given), its description generated, and the node it builds
checked for the parameters each set of arguments gives.  The parameter file and package.xml
are checked beside it.
"""

import ast
import importlib.util
from pathlib import Path
import sys
import types
import xml.etree.ElementTree as ET

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
LAUNCH = REPO / 'launch' / 'ik_node.launch.py'
ARGUMENTS = {'urdf_path', 'tip_link', 'robot_description_topic', 'solver', 'params_file'}


def _called(tree, name):
    return [
        n
        for n in ast.walk(tree)
        if isinstance(n, ast.Call) and getattr(n.func, 'id', getattr(n.func, 'attr', '')) == name
    ]


def test_the_launch_file_declares_and_reads_its_arguments():
    tree = ast.parse(LAUNCH.read_text())
    assert len(_called(tree, 'DeclareLaunchArgument')) >= 2
    assert _called(tree, 'LaunchConfiguration') and _called(tree, 'OpaqueFunction')
    overrides = next(
        n.value
        for n in ast.walk(tree)
        if isinstance(n, ast.Assign) and getattr(n.targets[0], 'id', '') == 'OVERRIDES'
    )
    declared = {k.value for k in overrides.keys} | {
        c.args[0].value
        for c in _called(tree, 'DeclareLaunchArgument')
        if c.args and isinstance(c.args[0], ast.Constant)
    }
    assert declared == ARGUMENTS


class _Record:

    def __init__(self, *args, **kwargs):
        self.args, self.kwargs = args, kwargs


class _LaunchConfiguration(_Record):

    def perform(self, context):
        return context[self.args[0]]


@pytest.fixture
def launch_file(monkeypatch):
    """Import the launch file with stand-ins for launch, launch_ros and ament_index_python."""
    modules = {
        'launch': types.ModuleType('launch'),
        'launch.actions': types.ModuleType('launch.actions'),
        'launch.substitutions': types.ModuleType('launch.substitutions'),
        'launch_ros': types.ModuleType('launch_ros'),
        'launch_ros.actions': types.ModuleType('launch_ros.actions'),
        'ament_index_python': types.ModuleType('ament_index_python'),
        'ament_index_python.packages': types.ModuleType('ament_index_python.packages'),
    }
    modules['launch'].LaunchDescription = type('LaunchDescription', (_Record,), {})
    modules['launch.actions'].DeclareLaunchArgument = type('DeclareLaunchArgument', (_Record,), {})
    modules['launch.actions'].OpaqueFunction = type('OpaqueFunction', (_Record,), {})
    modules['launch.substitutions'].LaunchConfiguration = _LaunchConfiguration
    modules['launch_ros.actions'].Node = type('Node', (_Record,), {})
    modules['ament_index_python.packages'].get_package_share_directory = lambda name: str(REPO)
    for name, module in modules.items():
        monkeypatch.setitem(sys.modules, name, module)
    spec = importlib.util.spec_from_file_location('ik_node_launch', LAUNCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _node_of(launch_file, **given):
    description = launch_file.generate_launch_description()
    actions = description.args[0]
    declared = {
        a.args[0]: a.kwargs['default_value']
        for a in actions
        if type(a).__name__ == 'DeclareLaunchArgument'
    }
    assert set(declared) == ARGUMENTS
    assert all(a.kwargs.get('description') for a in actions if 'default_value' in a.kwargs)
    (opaque,) = [a for a in actions if type(a).__name__ == 'OpaqueFunction']
    (node,) = opaque.kwargs['function']({**declared, **given})
    assert (node.kwargs['package'], node.kwargs['executable']) == ('ik_node', 'ik_node')
    return node.kwargs['parameters']


def test_without_arguments_the_node_gets_the_package_params_file_alone(launch_file):
    assert _node_of(launch_file) == [str(REPO / 'config' / 'ik_node.yaml')]


def test_arguments_given_override_the_params_file(launch_file):
    assert _node_of(launch_file, urdf_path='/robots/arm.urdf', tip_link='tool0', solver='') == [
        str(REPO / 'config' / 'ik_node.yaml'),
        {'urdf_path': '/robots/arm.urdf', 'tip_link': 'tool0'},  # an empty one is left out
    ]
    assert _node_of(
        launch_file, params_file='', robot_description_topic='/robot_description'
    ) == [{'robot_description_topic': '/robot_description'}]
    assert _node_of(launch_file, params_file='/my.yaml', solver='pieper') == [
        '/my.yaml',
        {'solver': 'pieper'},
    ]


def test_the_params_file_does_not_pin_a_robot():
    text = (REPO / 'config' / 'ik_node.yaml').read_text()
    params = yaml.safe_load(text)['ik_node']['ros__parameters']
    robot = {'urdf_path', 'robot_description', 'robot_description_topic', 'base_link', 'tip_link'}
    assert not robot & set(params) and 'custom_3R_new' not in text


def test_package_xml_declares_what_the_launch_file_imports():
    depends = {e.text for e in ET.parse(REPO / 'package.xml').getroot().iter('exec_depend')}
    assert {'launch', 'launch_ros', 'ament_index_python'} <= depends
