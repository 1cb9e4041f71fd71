"""A kernel compile is reported on /diagnostics while it runs, and its end is logged."""

import threading
import time

from ik_core.numerics.jit import say_compiling
from ik_node.compiling import CompileReport
from ik_node.node import IkNode
import numba
import pytest


def _wait_for(condition, timeout=10.0):
    end = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < end, 'timed out'
        time.sleep(0.02)


def test_a_compile_is_reported_once_a_second_until_done():
    published, logged = [], []
    report = CompileReport(lambda *status: published.append(status), logged.append)
    assert not report.active and not report.done()
    report.started("the family 'pieper: 3R position'", 20)
    report.started("the family 'the refinement'", None)  # a second one while the first runs
    assert report.active
    _wait_for(lambda: len(published) >= 2)
    level, message, values = published[-1]
    assert level == 1
    assert message.startswith(
        "compiling the kernels of the family 'pieper: 3R position', the family 'the "
        "refinement' (first use on this machine, usually about 20 s): "
    )
    assert values['compile_usual_s'] == '20' and float(values['compiling_for_s']) >= 0.0
    assert report.done() and not report.active
    count = len(published)
    time.sleep(1.5)
    assert len(published) == count  # the reporting thread has ended
    assert len(logged) == 1 and logged[0].startswith(
        "kernels of the family 'pieper: 3R position', the family 'the refinement' compiled in "
    )
    assert not report.done()  # nothing in progress: nothing logged again
    assert len(logged) == 1


@pytest.fixture
def node(ros_context):
    n = IkNode(context=ros_context, cli_args=['--ros-args', '-r', '__node:=ik_compile_report'])
    yield n
    n.destroy_node()


def test_a_compile_inside_a_callback_is_on_diagnostics_until_the_callback_returns(
    node, monkeypatch
):
    published = []
    monkeypatch.setattr(
        node.pub_diagnostics, 'publish', lambda m: published.append(m.status[0])
    )
    uncompiled = numba.njit(lambda x: x + 1)
    seen_compiling = threading.Event()

    def callback():
        # what a family's first use does: ik_core says it compiles, then compiles in this thread
        say_compiling(uncompiled, 'the family under test', 5)
        assert uncompiled(1) == 2
        _wait_for(lambda: sum('compiling' in s.message for s in published) >= 2)
        seen_compiling.set()

    node.guarded('a test callback', callback)
    assert seen_compiling.is_set() and not node.compiling.active
    reports = [s for s in published if 'compiling the kernels' in s.message]
    assert reports[0].level == b'\x01'
    assert reports[0].message.startswith(
        'compiling the kernels of the family under test (first use on this machine, usually '
        'about 5 s): '
    )
    assert {kv.key for kv in reports[0].values} >= {'compiling', 'compiling_for_s'}
    # then the node's usual status, at once
    assert 'compiling' not in published[-1].message
    assert published[-1].level == b'\x00'
