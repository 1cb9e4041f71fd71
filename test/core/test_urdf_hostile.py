"""
Hostile URDFs: each refused in one line naming the file and the element at fault, or loaded.

In the API (``load_urdf``) and the command line (``python -m ik_core solve``, in this process);
the node's start-up and its description topic are tested in test/node/test_hostile_urdf_node.py.
"""

import os

from ik_core import load_urdf
from ik_core.errors import UrdfError
from ik_core.model.urdf_model import parse_decimals
from ik_core.model.urdf_source import MAX_URDF_BYTES
import numpy as np
import pytest

from .cli_in_process import run_in_process
from .hostile_urdf import HOSTILE, LOADED, MAX_MESSAGE_CHARS, REFUSED


def _one_line_refusal(source, words, label):
    with pytest.raises(UrdfError) as e:
        load_urdf(source)
    text = str(e.value)
    assert words in text, text
    assert text.startswith(f'{label}: ') and '\n' not in text, text
    assert len(text) <= MAX_MESSAGE_CHARS, len(text)
    return text


def test_the_corpus_lists_every_hostile_file():
    assert sorted([*REFUSED, *LOADED]) == sorted(p.name for p in HOSTILE.glob('*.urdf'))


@pytest.mark.parametrize('name,words', sorted(REFUSED.items()))
def test_a_hostile_file_is_refused_in_one_line_naming_file_and_element(name, words):
    _one_line_refusal(HOSTILE / name, words, str(HOSTILE / name))


@pytest.mark.parametrize('name,words', sorted(REFUSED.items()))
def test_a_hostile_text_is_refused_in_one_line_without_echoing_it(name, words):
    text = (HOSTILE / name).read_text(encoding='utf-8')
    _one_line_refusal(text, words, '<xml string>')


def test_an_axis_of_1e200_is_the_y_axis():
    chain = load_urdf(HOSTILE / 'axis_1e200.urdf')
    assert np.allclose(chain.axes, [[0, 0, 1], [0, 1, 0]], atol=0)


def test_tiny_and_huge_axes_are_normalised_without_overflow():
    text = (HOSTILE / 'axis_1e200.urdf').read_text()
    for xyz, unit in [('0 1e-300 0', [0, 1, 0]), ('3e200 0 4e200', [0.6, 0, 0.8])]:
        chain = load_urdf(text.replace('0 1e200 0', xyz))
        assert np.allclose(chain.axes[1], unit, atol=1e-15), xyz


def test_a_text_declaring_iso_8859_1_is_read_from_its_characters():
    path = HOSTILE / 'latin1_declared.urdf'
    assert load_urdf(path).joint_names == ['j1', 'gelenk_ä']  # a file: its declaration decodes it
    text = path.read_bytes().decode('latin-1')  # text: already characters, the declaration moot
    assert 'encoding="ISO-8859-1"' in text
    assert load_urdf(text).joint_names == ['j1', 'gelenk_ä']
    assert load_urdf(text.encode('latin-1')).joint_names == ['j1', 'gelenk_ä']  # bytes: a file's


def test_a_byte_order_mark_is_stripped_from_files_and_text():
    path = HOSTILE / 'byte_order_mark.urdf'
    assert load_urdf(path).joint_names == ['j1', 'j2']
    text = path.read_text(encoding='utf-8')
    assert text.startswith('\ufeff<?xml')
    assert load_urdf(text).joint_names == ['j1', 'j2']
    assert load_urdf('\ufeff\n  ' + text.lstrip('\ufeff')).joint_names == ['j1', 'j2']


def test_an_external_entity_is_not_resolved():
    chain = load_urdf(HOSTILE / 'external_entity.urdf')
    assert chain.joint_names == ['j1', 'j2']


def test_text_that_is_no_file_is_refused_without_echoing_all_of_it():
    for text, words in [
        ('robot ' * 40, 'does not exist'),  # not XML, and no such file
        ('robot ' * 2000, 'cannot be read: File name too long'),
        ('a\0b', 'cannot be read'),
    ]:
        with pytest.raises(UrdfError, match=words) as e:
            load_urdf(text)
        assert len(str(e.value)) <= MAX_MESSAGE_CHARS and '\n' not in str(e.value)


@pytest.mark.parametrize('kind', ['directory', 'fifo', 'device'])
def test_a_special_file_is_refused_as_not_a_regular_file_without_reading_it(tmp_path, kind):
    if kind == 'directory':
        path, what = tmp_path, 'a directory'
    elif kind == 'fifo':
        path, what = tmp_path / 'robot.urdf', 'a FIFO'
        os.mkfifo(path)  # no writer: reading it would block
    else:
        path, what = '/dev/zero', 'a character device'  # reading it would never end
    with pytest.raises(UrdfError, match=f'is not a regular file: it is {what}'):
        load_urdf(path)


def test_a_file_over_the_size_cap_is_refused_without_reading_it(tmp_path):
    path = tmp_path / 'huge.urdf'
    with open(path, 'wb') as f:
        f.truncate(MAX_URDF_BYTES + 1)  # sparse: no disk used, and not read
    with pytest.raises(UrdfError, match=f'{MAX_URDF_BYTES + 1} bytes, more than {MAX_URDF_BYTES}'):
        load_urdf(path)


def test_text_and_bytes_over_the_size_cap_are_refused():
    text = '<robot name="r">' + ' ' * MAX_URDF_BYTES + '</robot>'
    for source in (text, text.encode()):
        with pytest.raises(UrdfError, match=f'more than {MAX_URDF_BYTES}'):
            load_urdf(source)


@pytest.mark.parametrize(
    'text,values', [('1 -2.5 +3', [1, -2.5, 3]), ('.5 5. 1e-3', [0.5, 5, 1e-3]),
                    ('\t1E+2\n 0 0 ', [100, 0, 0])]
)
def test_numbers_urdfdom_reads_are_read(text, values):
    assert parse_decimals(text, 3) == values


@pytest.mark.parametrize(
    'text', ['1_0 0 0', '\u0661 0 0', '１ 0 0', 'inf 0 0', 'nan 0 0', '0x10 0 0', '1,5 0 0',
             '1e 0 0', '1 2', '1 2 3 4', '1\u20032 3']
)
def test_numbers_urdfdom_does_not_read_are_refused(text):
    with pytest.raises(UrdfError, match='must be 3 numbers'):
        parse_decimals(text, 3)


def _fixed_chain(n_fixed):
    """Return URDF text: one revolute joint, then ``n_fixed`` fixed links in a chain."""
    links = ''.join(f'<link name="f{i}"/>' for i in range(n_fixed))
    joints = ''.join(
        f'<joint name="fj{i}" type="fixed"><parent link="f{i - 1}"/><child link="f{i}"/>'
        '<origin xyz="0.0001 0 0"/></joint>'
        for i in range(1, n_fixed)
    )
    return (
        f'<robot name="long"><link name="base_link"/>{links}'
        '<joint name="j1" type="revolute"><parent link="base_link"/><child link="f0"/>'
        f'<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
        f'{joints}</robot>'
    )


def test_a_chain_of_20000_fixed_links_loads():
    """The tree is walked in linear time (bench/urdf_load.py times it)."""
    chain = load_urdf(_fixed_chain(20000))
    assert chain.joint_names == ['j1'] and chain.tip_link == 'f19999'
    assert np.isclose(chain.home[0, 3], 1.9999)
    assert len(chain.fixed_frames) == 1  # the base; every other link is below the joint


def test_the_cli_refuses_every_hostile_file_with_exit_2_and_one_line():
    for name, words in sorted(REFUSED.items()):
        r = run_in_process('solve', '--urdf', HOSTILE / name, '--point', '1', '0', '1')
        assert r.returncode == 2 and r.stdout == '', (name, r.stdout, r.stderr)
        assert r.stderr.count('\n') == 1 and words in r.stderr, (name, r.stderr)
        assert len(r.stderr) <= MAX_MESSAGE_CHARS + len('error: \n'), (name, len(r.stderr))


def test_the_cli_refuses_special_files_with_exit_2_and_one_line(tmp_path):
    os.mkfifo(tmp_path / 'fifo.urdf')
    for path in ('/dev/zero', tmp_path / 'fifo.urdf'):
        r = run_in_process('solve', '--urdf', path, '--point', '1', '0', '1')
        assert r.returncode == 2 and r.stderr.count('\n') == 1, r.stderr
        assert 'is not a regular file' in r.stderr, r.stderr
