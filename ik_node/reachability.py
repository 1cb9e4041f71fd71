"""
``~/reachability``: a map of ``python -m ik_core reach`` as a sensor_msgs/PointCloud2 for RViz.

One point per voxel with a reachable sample (the unreached voxels would hide the robot), at
its centre in the map's base frame, with the float32 fields ``x``, ``y``, ``z`` (m),
``reachable`` (fraction of orientations), ``branches`` (mean count) and ``sigma_min``
(:mod:`ik_core.reach`).  Published once, transient local, so a late RViz still gets it.
"""

from __future__ import annotations

from ik_core.reach import ReachMap
import numpy as np
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import PointCloud2, PointField

FIELDS = ('x', 'y', 'z', 'reachable', 'branches', 'sigma_min')
QOS = QoSProfile(
    depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL
)


def map_cloud(m: ReachMap, stamp, frame_id=None):
    """Return the PointCloud2 of the map ``m`` (module doc); ``frame_id`` defaults to its base."""
    keep = m.reachable > 0
    data = np.empty((int(keep.sum()), len(FIELDS)), dtype=np.float32)
    data[:, :3] = m.centers[keep]
    data[:, 3] = m.reachable[keep]
    data[:, 4] = m.branches[keep]
    data[:, 5] = m.sigma_min[keep]
    msg = PointCloud2()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id if frame_id is not None else m.base_link
    msg.height, msg.width = 1, data.shape[0]
    msg.fields = [
        PointField(name=n, offset=4 * k, datatype=PointField.FLOAT32, count=1)
        for k, n in enumerate(FIELDS)
    ]
    msg.is_bigendian = False
    msg.point_step = 4 * len(FIELDS)
    msg.row_step = msg.point_step * msg.width
    msg.is_dense = True  # every point kept is reached: its sigma_min is finite
    msg.data = data.tobytes()
    return msg


def cloud_array(msg):
    """``(N, 6)`` float32 of a PointCloud2 written by :func:`map_cloud` (the fields in order)."""
    return np.frombuffer(bytes(msg.data), dtype='<f4').reshape(msg.width * msg.height, len(FIELDS))
