"""
Test-wide settings.

Every ROS process a test starts must stay on this host and on this run's
own domain: SHM transport, localhost discovery, a ROS_DOMAIN_ID chosen per
run (the Makefile exports one; a bare ``pytest`` picks one here).  Setting
them in ``os.environ`` at import time makes every subprocess inherit them.

``make test`` runs the suite on two pytest-xdist workers: every test that
uses ROS (``test/node``, ``test_ros_available.py``) goes to one of them
(the ``ros`` group), the core tests are shared out over both, and each
worker has a domain of its own (the run's domain plus the worker's number),
so no two ROS tests ever run at once or see each other's nodes.
"""

import os
from pathlib import Path
import random

import pytest

os.environ['FASTDDS_BUILTIN_TRANSPORTS'] = 'SHM'
os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
os.environ.setdefault('ROS_DOMAIN_ID', str(random.randint(1, 101)))
_WORKER = os.environ.get('PYTEST_XDIST_WORKER', '')  # "gw0", "gw1", ... under xdist
if _WORKER.startswith('gw'):
    os.environ['ROS_DOMAIN_ID'] = str(
        (int(os.environ['ROS_DOMAIN_ID']) - 1 + int(_WORKER[2:])) % 101 + 1
    )

REPO = Path(__file__).resolve().parents[1]
URDF_DIR = REPO / 'urdf'


def pytest_collection_modifyitems(config, items):
    """Put every test that uses ROS in the xdist group ``ros`` (one worker runs them in order)."""
    for item in items:
        path = Path(str(item.fspath))
        if (
            'node' in path.relative_to(REPO / 'test').parts[:1]
            or path.name == 'test_ros_available.py'
        ):
            item.add_marker(pytest.mark.xdist_group('ros'))


@pytest.fixture(scope='session')
def repo():
    return REPO


@pytest.fixture(scope='session')
def urdf_dir():
    return URDF_DIR
