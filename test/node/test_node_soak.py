"""
ik_node under 1 kHz mixed traffic.

Every valid target answered, no invalid one, memory flat.

Beside the targets, joint states (100 Hz) and paths (5 Hz), valid and malformed in every way the
node refuses: each malformed one counted under its reason, each valid path's trajectory
back.

10 s by default; ``IK_SOAK_LONG=1`` for 60 s.  The figures go to stdout (``-s``);
bench/robustness.py runs the same driver for the record in bench/RESULTS.md.

Why the node runs with ``qos.depth`` 10000 here, not its default 1000: at a
depth of d, a target is lost when the node falls more than d targets behind,
and whether it does is a matter of CPU time, not of correctness.  On
this shared 2-core machine (other suites running, load ~3) the node lagged
by up to 3.6 s before it took queued targets in batches, and at depth 100 it
still loses valid ones, more or fewer with the machine's load (1-2 % in 10 s
runs, 1-12 % in 60 s runs; every loss before its callback: its
``targets_received`` falls short, every answer it publishes arrives).  That
figure is measured, not asserted, by bench/robustness.py.  With a history
that holds the whole 10 s stream on both sides (the client's too), reliable
delivery may lose nothing, so every valid target must be answered: strict.
(60 s at 1 kHz would overflow it only if the node fell 10 s behind.)
"""

import os
import signal

from .ros_helpers import NodeProcess
from .soak import JOINT_STATE_KINDS, PATH_KINDS, run_soak, SOAK_MAX_POSES

SECONDS = 60.0 if os.environ.get('IK_SOAK_LONG') == '1' else 10.0
DEPTH = 10_000  # node and client history: 10 s of 1 kHz


def test_soak_mixed_traffic_at_1khz_with_solver_switches(ros_context):
    proc = NodeProcess(
        'ik_soak',
        [
            ('qos.sensor_data', 'false'),
            ('qos.depth', str(DEPTH)),
            ('trajectory.max_poses', str(SOAK_MAX_POSES)),
        ],
    )
    try:
        # drain: a bound on the wait for a lagging node, not a timing requirement
        res = run_soak(
            ros_context,
            'ik_soak',
            proc.proc.pid,
            SECONDS,
            switch_solver=True,
            depth=DEPTH,
            drain=60.0,
            side_traffic=True,
        )
        alive = proc.proc.poll() is None
    finally:
        code, _, out = proc.stop(signal.SIGTERM)
    print(
        f'\nsoak {SECONDS:.0f} s at {res.rate:.0f} Hz: sent {res.sent}, answered {res.answered}, '
        f'missing valid {res.valid_missing}, '
        f'rejected by the node {res.rejected}, switches {res.param_switches}, drain '
        f'{res.drain_seconds:.2f} s, '
        f'node CPU {res.node_cpu:.1f} s, RSS {res.rss_before:.1f} -> {res.rss_after:.1f} MB; '
        f'joint states {res.joint_states_sent}, paths {res.paths_sent}, '
        f'trajectories {len(res.trajectories)}'
    )
    assert alive, out
    assert code == 0, out
    assert 'internal error' not in out and 'Traceback' not in out, out
    # no invalid target answered, every answer reaches its target
    assert not res.wrong, res.wrong[:5]
    assert res.solutions_for_invalid == 0
    assert res.valid_missing == 0, (res.sent, res.answered, res.node_values)
    invalid = sum(res.sent.values()) - res.sent['valid']
    rejected = res.rejected
    # every invalid target reached the node and was refused
    assert sum(rejected.values()) == invalid, (
        res.sent,
        rejected,
    )
    assert rejected.get('not finite', 0) == res.sent['nan'] + res.sent['inf'], (res.sent, rejected)
    assert rejected.get('unknown frame', 0) == res.sent['wrong_frame'], (res.sent, rejected)
    assert res.rss_after - res.rss_before < 20.0, (res.rss_before, res.rss_after)
    # the side traffic: every kind sent, each counted where it belongs, every valid path solved
    assert set(res.joint_states_sent) == set(JOINT_STATE_KINDS)
    assert set(res.paths_sent) == set(PATH_KINDS)
    values = res.node_values
    for kinds, sent in ((JOINT_STATE_KINDS, res.joint_states_sent), (PATH_KINDS, res.paths_sent)):
        for key in {k for k in kinds.values() if k}:
            want = sum(n for kind, n in sent.items() if kinds[kind] == key)
            assert int(values.get(key, 0)) == want, (key, want, values)
    assert res.trajectories == res.valid_path_stamps
    expected = {v for v in PATH_KINDS.values() if v}
    unexpected = [k for k in values if k.startswith('paths rejected: ') and k not in expected]
    assert not unexpected, values
