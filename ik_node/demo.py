"""
``make run``'s demo: ik_node answering the 3R lecture's target, with a run-time solver switch.

It starts ik_node on the default robot, sends the lecture's target, prints every
branch, switches the solver at run time, streams an arc to it with
``ik_stream`` (as points, then as one Path), and stops the node by its pid.
Then it draws the target's branches (as the node returned them) to
``out/branches_seed.png`` and the paper's line path to
``out/path_dq_paper_line.png``, and prints where they are.

Every ROS process here stays on this host: SHM transport, localhost
discovery, and a ROS domain of its own (the Makefile exports them; run by
hand, they are set here before rclpy starts).
"""

from __future__ import annotations

import os
from pathlib import Path
import random
import shutil
import signal
import subprocess
import sys
import time

SEED_TARGET = (1.7018, 0.0164, 1.8294)
URDF_DIR = Path(__file__).resolve().parents[1] / 'urdf'
OUT_DIR = Path('out')


def _ros_env():
    os.environ.setdefault('FASTDDS_BUILTIN_TRANSPORTS', 'SHM')
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    os.environ.setdefault('ROS_DOMAIN_ID', str(random.randint(1, 101)))


def write_pictures(seed_branches, seed_chosen, out_dir=OUT_DIR):
    """
    Write the pictures of the demo into out/ and print where they are.

    They are out/branches_seed.png (the node's branches of the seed target) and
    out/path_dq_paper_line.png.
    """
    from ik_core import load_urdf
    from ik_core.experiments.dq_paper import run_path
    from ik_core.plot.branches_figure import write_branches_figure
    from ik_core.plot.path_figure import write_path_figure
    from ik_core.presets import preset

    print('$ pictures (python -m ik_core plot branches|path)')
    chain = load_urdf(URDF_DIR / 'custom_3R_new.urdf')
    chosen = seed_branches.index(seed_chosen) if seed_chosen in seed_branches else None
    f1 = write_branches_figure(
        out_dir / 'branches_seed.png',
        chain,
        SEED_TARGET,
        seed_branches,
        chosen=chosen,
        title=f'custom_3R_new: the {len(seed_branches)} branches ik_node returned for the '
        "lecture's target",
    )
    line = preset('dq_paper_line')
    arm = load_urdf(URDF_DIR / line.robot)
    run = run_path(arm, 'dq_paper_line', line.points, 'auto', line.orientation)
    f2 = write_path_figure(
        out_dir / 'path_dq_paper_line.png',
        arm,
        line.points,
        run.report,
        run.verified,
        unit='mm',
        title="dq_6r: the dual-quaternion paper's line (the dual-quaternion paper, Figs. 5-6)",
        rate_hz=50.0,
    )
    print(f'  wrote {f1.resolve()}\n  wrote {f2.resolve()}')


def main():
    _ros_env()
    from geometry_msgs.msg import PointStamped
    import numpy as np
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from sensor_msgs.msg import JointState

    exe = shutil.which('ik_node', path=os.path.dirname(sys.executable)) or 'ik_node'
    print(
        f'$ ik_node   (ROS_DOMAIN_ID={os.environ["ROS_DOMAIN_ID"]}, '
        'FASTDDS_BUILTIN_TRANSPORTS=SHM, discovery LOCALHOST)'
    )
    node_proc = subprocess.Popen(
        [exe], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )
    print(f'  started ik_node, pid {node_proc.pid}')
    rclpy.init()
    client = rclpy.create_node('ik_demo_client')
    ex = SingleThreadedExecutor()
    ex.add_node(client)
    solutions, chosen = [], []
    sub_solutions = client.create_subscription(
        JointState, '/ik_node/solutions', solutions.append, 10
    )
    sub_chosen = client.create_subscription(JointState, '/ik_node/joint_states', chosen.append, 10)
    pub = client.create_publisher(PointStamped, '/ik_node/target', 10)
    params = client.create_client(SetParameters, '/ik_node/set_parameters')

    def spin_until(pred, timeout=20.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end and not pred():
            ex.spin_once(timeout_sec=0.02)
        return pred()

    def ask(stamp):
        msg = PointStamped()
        msg.header.stamp.sec = stamp
        msg.point.x, msg.point.y, msg.point.z = SEED_TARGET
        # offered again until answered: the first answer can beat graph matching
        for _ in range(50):
            pub.publish(msg)
            if spin_until(lambda: any(m.header.stamp.sec == stamp for m in chosen), 0.2):
                break
        else:
            print('  no answer!')
            return [], None
        spin_until(lambda: False, 0.05)
        mine = []
        for m in solutions:  # a resent target is answered twice: keep each branch once
            if m.header.stamp.sec == stamp and all(
                list(m.position) != list(o.position) for o in mine
            ):
                mine.append(m)
        pick = next(m for m in chosen if m.header.stamp.sec == stamp)
        print(f'  {len(mine)} branches on /ik_node/solutions (degrees):')
        for m in mine:
            mark = (
                '   <- chosen (/ik_node/joint_states)'
                if list(m.position) == list(pick.position)
                else ''
            )
            print(
                '    '
                + '  '.join(f'{n}={v:9.3f}' for n, v in zip(m.name, np.degrees(m.position)))
                + mark
            )
        return [list(m.position) for m in mine], list(pick.position)

    def set_solver(name):
        req = SetParameters.Request(
            parameters=[
                Parameter(
                    name='solver',
                    value=ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=name),
                )
            ]
        )
        fut = params.call_async(req)
        spin_until(fut.done, 10.0)
        r = fut.result().results[0]
        print(
            f'$ set solver := {name}: ' + ('accepted' if r.successful else f'refused: {r.reason}')
        )

    ok = spin_until(
        lambda: (
            pub.get_subscription_count() > 0
            and sub_chosen.get_publisher_count() > 0
            and sub_solutions.get_publisher_count() > 0
            and params.service_is_ready()
        )
    )
    if not ok:
        node_proc.kill()
        print(node_proc.communicate()[0])
        return 1
    print(f"$ publish /ik_node/target {SEED_TARGET} (the 3R lecture's target, m)")
    seed_branches, seed_chosen = ask(1)
    set_solver('pieper')
    print(f'$ publish /ik_node/target {SEED_TARGET}')
    ask(2)
    set_solver('paden_kahan')
    stream = shutil.which('ik_stream', path=os.path.dirname(sys.executable)) or 'ik_stream'
    print(
        '$ ik_stream --preset custom_3r_arc --rate 100 --quiet   (an arc across a branch merge, '
        'streamed to the node)'
    )
    r = subprocess.run(
        [stream, '--preset', 'custom_3r_arc', '--rate', '100', '--quiet'],
        capture_output=True,
        text=True,
        timeout=60,
    )
    print('  ' + r.stdout.strip().replace('\n', '\n  '))
    print('$ ik_stream --preset custom_3r_arc --as-path --quiet')
    r = subprocess.run(
        [stream, '--preset', 'custom_3r_arc', '--as-path', '--quiet'],
        capture_output=True,
        text=True,
        timeout=60,
    )
    print('  ' + r.stdout.strip().replace('\n', '\n  '))
    ex.remove_node(client)
    client.destroy_node()
    rclpy.shutdown()
    node_proc.send_signal(signal.SIGINT)
    out, _ = node_proc.communicate(timeout=5)
    print(f'$ kill -INT {node_proc.pid}: ik_node exited with code {node_proc.returncode}')
    print('  node log:')
    for line in out.strip().splitlines():
        print('    ' + (line if len(line) < 200 else line[:197] + '...'))
    write_pictures(seed_branches, seed_chosen)
    print(
        '\nik_core alone: python -m ik_core solve --urdf urdf/custom_3R_new.urdf --point 1.7018 '
        '0.0164 1.8294'
    )
    return 0 if node_proc.returncode == 0 else 1


if __name__ == '__main__':
    sys.exit(main())
