"""
``ik_stream`` refuses user errors before it touches ROS: exit 2, one line, no traceback.

Exit 1 stays what it means: steps that were not answered (or a jump).
"""

from pathlib import Path
import subprocess
import sys

from ik_node import stream
import pytest

IK_STREAM = str(Path(sys.executable).parent / 'ik_stream')
LINE = ['line', '--from', '1.7', '0.0', '1.8', '--to', '1.8', '0.0', '1.9']

CASES = [
    (LINE + ['--steps', '-5'], '--steps must be from 1 to 10000'),
    (LINE + ['--steps', '0'], '--steps must be from 1 to 10000'),
    (LINE + ['--rate', '0'], '--rate must be from 0.1 to 1000 Hz, got 0'),
    (LINE + ['--rate', 'nan'], '--rate must be from 0.1 to 1000 Hz, got nan'),
    (LINE + ['--rate', '-10'], '--rate must be from 0.1 to 1000 Hz, got -10'),
    (LINE + ['--rate', 'inf'], '--rate must be from 0.1 to 1000 Hz, got inf'),
    (LINE + ['--rate', '1e300'], '--rate must be from 0.1 to 1000 Hz'),
    (LINE + ['--timeout', 'nan'], '--timeout must be'),
    (LINE + ['--jump', '-1'], '--jump must be from 1e-06 to 6.28319 rad, got -1'),
    (LINE + ['--jump', '720', '--degrees'], '--jump must be from 5.72958e-05 to 360 deg, got 720'),
    (LINE + ['--jump', 'nan'], '--jump must be'),
    (['line', '--from', 'nan', '0', '1', '--to', '1', '0', '1'], '--from/--start must be'),
    (['line', '--from', '0', '0', '1', '--via', '0', 'inf', '1', '--to', '1', '0', '1'], '--via'),
    (
        ['arc', '--start', '0', '0', '0', '--via', '1', '1', '1', '--end', '2', '2', '2'],
        'collinear',
    ),
    (['line', '--from', '0', '0', '1'], 'ik_stream line needs --from and --to'),
    (['arc', '--start', '0', '0', '0', '--end', '1', '1', '1'], 'needs --start, one --via and'),
    ([], 'give a shape (line, arc) or --preset'),
    (['circle'], "invalid choice: 'circle'"),
    (LINE + ['--steps', '5.5'], "invalid int value: '5.5'"),
    (['line', '--from', '0', '0'], 'expected 3 arguments'),
]


@pytest.mark.parametrize('args,words', CASES)
def test_user_errors_exit_2_in_one_line(args, words, capsys):
    """Each case through ``main`` in this process: argparse's exit, its one line on stderr."""
    with pytest.raises(SystemExit) as exit_info:
        stream.main(args)
    out, err = capsys.readouterr()
    assert exit_info.value.code == 2, (args, exit_info.value.code, out, err)
    assert err.startswith('ik_stream: error: ') and err.count('\n') == 1, err
    assert words in err and 'Traceback' not in err and out == '', err


def test_the_installed_script_exits_2_in_one_line():
    """The console script itself, once: the exit code and the line a shell sees."""
    args, words = CASES[2]
    r = subprocess.run([IK_STREAM, *args], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2, (args, r.returncode, r.stdout, r.stderr)
    assert r.stderr.startswith('ik_stream: error: ') and r.stderr.count('\n') == 1, r.stderr
    assert words in r.stderr and 'Traceback' not in r.stderr and r.stdout == '', r.stderr
