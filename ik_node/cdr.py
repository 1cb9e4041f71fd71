"""
The node's two large messages as bytes ↔ numpy, without a Python object per pose or point.

A ``nav_msgs/Path`` of 20000 poses takes 0.55 s to become Python objects in
rclpy, and a JointTrajectory of 20000 points 0.2 s to be built and
serialized; the conversion code holds the interpreter all the while, so a
point target waited behind it however the callbacks were scheduled.  Here
the ``~/path`` subscription takes the serialized message (``raw=True``),
:func:`read_path` turns it into arrays (a few ms), and
:func:`write_joint_trajectory` serializes the trajectory from arrays, to be
published as bytes.

The format is plain CDR (XCDR1, OMG DDS-XTypes 7.4.1), what rmw_fastrtps
sends: a 4-byte encapsulation header (``00 01``: little endian, ``00 00``:
big endian), then each field aligned to its own size, counted from the end
of that header; a string is a uint32 length (with its terminating NUL) and
the bytes; a sequence a uint32 count and the elements.  Any other
encapsulation (XCDR2) is handed back to rclpy's own deserializer, and bytes
that do not parse are a :class:`MalformedMessage`.
"""

from __future__ import annotations

from dataclasses import dataclass
import struct

import numpy as np

ENCAPSULATIONS = {b'\x00\x01': '<', b'\x00\x00': '>'}  # plain CDR, little / big endian
POSE_MIN_BYTES = 72  # the smallest PoseStamped: stamp, empty frame_id, aligned to 8, 7 doubles


class MalformedMessage(ValueError):
    """Serialized bytes that are not the message they were sent as."""


class OtherEncoding(Exception):
    """Not plain CDR: the caller deserializes the message with rclpy instead."""


@dataclass
class PathArrays:
    """A nav_msgs/Path as arrays: ``M`` poses."""

    stamp: tuple  # (sec, nanosec) of the Path's header
    frame_id: str  # the Path's header frame
    stamps_sec: np.ndarray  # (M,) int64
    stamps_nanosec: np.ndarray  # (M,) int64
    frames: list  # M frame ids ('' where a pose names none)
    positions: np.ndarray  # (M, 3)
    quaternions: np.ndarray  # (M, 4) x, y, z, w as sent


class _Reader:
    """Sequential CDR reads from ``body`` (the bytes after the encapsulation header)."""

    def __init__(self, body, endian):
        self.body, self.e, self.pos = body, endian, 0

    def align(self, n):
        self.pos += -self.pos % n

    def take(self, fmt, size):
        self.align(size)
        end = self.pos + struct.calcsize(self.e + fmt)
        if end > len(self.body):
            raise MalformedMessage(
                f'the message ends at byte {len(self.body)}, inside a field at {self.pos}'
            )
        out = struct.unpack_from(self.e + fmt, self.body, self.pos)
        self.pos = end
        return out

    def string(self):
        (length,) = self.take('I', 4)
        end = self.pos + length
        if length == 0 or end > len(self.body) or self.body[end - 1] != 0:
            raise MalformedMessage(
                f'a string of length {length} at byte {self.pos} does not fit or end'
            )
        text = bytes(self.body[self.pos:end - 1]).decode('utf-8', 'replace')
        self.pos = end
        return text


def _pose_dtype(endian, frame_len):
    """
    Return a PoseStamped that starts 8-aligned.

    Its frame_id ``frame_len`` bytes (with the NUL).
    """
    doubles = 12 + frame_len + (-(12 + frame_len) % 8)
    return np.dtype(
        {
            'names': ['sec', 'nanosec', 'len', 'frame', 'p', 'q'],
            'formats': [
                endian + 'i4',
                endian + 'u4',
                endian + 'u4',
                ('u1', frame_len),
                (endian + 'f8', 3),
                (endian + 'f8', 4),
            ],
            'offsets': [0, 4, 8, 12, doubles, doubles + 24],
            'itemsize': doubles + 56,
        }
    )


def path_length(raw):
    """
    How many poses a serialized Path holds, read from its header alone (nothing is decoded).

    Raises :class:`OtherEncoding` for encodings other than plain CDR.
    """
    endian = _endian(raw)
    r = _Reader(memoryview(raw)[4:], endian)
    r.take('iI', 4)
    r.string()
    return r.take('I', 4)[0]


def path_header(raw):
    """
    ``((sec, nanosec), frame_id)`` of a serialized Path's header, or ``((0, 0), '')``.

    For a status about a path refused before it is read: bytes that are no plain-CDR header
    give the zero stamp and no frame.
    """
    try:
        r = _Reader(memoryview(raw)[4:], _endian(raw))
        stamp = r.take('iI', 4)
        return (int(stamp[0]), int(stamp[1])), r.string()
    except (MalformedMessage, OtherEncoding, UnicodeDecodeError):
        return (0, 0), ''


def _endian(raw):
    if len(raw) < 4:
        raise MalformedMessage(f'{len(raw)} bytes: not even an encapsulation header')
    endian = ENCAPSULATIONS.get(bytes(raw[:2]))
    if endian is None:
        raise OtherEncoding(bytes(raw[:2]).hex())
    return endian


def read_path(raw):
    """
    Return a serialized nav_msgs/Path as :class:`PathArrays`.

    Poses after the first start 8-aligned; when they all carry frame ids of
    one length (usually all empty) they are one numpy view, else they are
    read one by one.
    """
    endian = _endian(raw)
    body = memoryview(raw)[4:]
    r = _Reader(body, endian)
    stamp = r.take('iI', 4)
    frame_id = r.string()
    (M,) = r.take('I', 4)
    if M * POSE_MIN_BYTES > len(body) - r.pos:
        raise MalformedMessage(
            f'{M} poses cannot fit in the {len(body) - r.pos} bytes that follow'
        )
    sec, nsec = np.zeros(M, dtype=np.int64), np.zeros(M, dtype=np.int64)
    frames, pq = [''] * M, np.zeros((M, 7))
    i = 0
    if M:
        _read_pose(r, 0, sec, nsec, frames, pq)
        i = 1
    if M > 1:
        (frame_len,) = (
            struct.unpack_from(endian + 'I', body, r.pos + 8) if r.pos + 12 <= len(body) else (0,)
        )
        # a frame id longer than the bytes left is malformed: read one by one, which says so
        # (numpy cannot even describe a record of more than 2³¹ bytes)
        fits = 0 < frame_len <= len(body) - r.pos
        dt = _pose_dtype(endian, frame_len) if fits else None
        if dt is not None and r.pos + (M - 1) * dt.itemsize <= len(body):
            rec = np.frombuffer(body, dtype=dt, count=M - 1, offset=r.pos)
            if np.all(rec['len'] == frame_len) and not np.any(rec['frame'][:, -1]):
                sec[1:], nsec[1:] = rec['sec'], rec['nanosec']
                pq[1:, :3], pq[1:, 3:] = rec['p'], rec['q']
                if frame_len > 1:
                    text = (
                        np.ascontiguousarray(rec['frame'][:, :-1])
                        .view(f'S{frame_len - 1}')
                        .ravel()
                    )
                    names = {v: v.decode('utf-8', 'replace') for v in np.unique(text).tolist()}
                    frames[1:] = [names[v] for v in text.tolist()]
                i = M
    for j in range(i, M):  # frame ids of different lengths: one pose at a time
        _read_pose(r, j, sec, nsec, frames, pq)
    return PathArrays(stamp, frame_id, sec, nsec, frames, pq[:, :3], pq[:, 3:])


def _read_pose(r, j, sec, nsec, frames, pq):
    sec[j], nsec[j] = r.take('iI', 4)
    frames[j] = r.string()
    pq[j] = r.take('7d', 8)


def path_arrays(msg):
    """:class:`PathArrays` of a nav_msgs/Path object (from another encoding, or a test)."""
    poses = msg.poses
    M = len(poses)
    pq = np.array(
        [
            [
                p.pose.position.x,
                p.pose.position.y,
                p.pose.position.z,
                p.pose.orientation.x,
                p.pose.orientation.y,
                p.pose.orientation.z,
                p.pose.orientation.w,
            ]
            for p in poses
        ],
        dtype=float,
    ).reshape(M, 7)
    return PathArrays(
        (msg.header.stamp.sec, msg.header.stamp.nanosec),
        msg.header.frame_id,
        np.array([p.header.stamp.sec for p in poses], dtype=np.int64),
        np.array([p.header.stamp.nanosec for p in poses], dtype=np.int64),
        [p.header.frame_id for p in poses],
        pq[:, :3],
        pq[:, 3:],
    )


class _Writer:
    """Little-endian plain CDR, appended to a bytearray (after the encapsulation header)."""

    def __init__(self):
        self.out = bytearray(b'\x00\x01\x00\x00')

    def align(self, n):
        self.out += bytes(-(len(self.out) - 4) % n)

    def put(self, fmt, size, *values):
        self.align(size)
        self.out += struct.pack('<' + fmt, *values)

    def string(self, text):
        data = text.encode('utf-8') + b'\x00'
        self.put('I', 4, len(data))
        self.out += data

    def doubles(self, values):
        self.put('I', 4, len(values))
        if len(values):
            self.align(8)
            self.out += np.ascontiguousarray(values, dtype='<f8').tobytes()


def write_joint_trajectory(stamp, frame_id, names, q, velocities, times):
    """
    Return a serialized trajectory_msgs/JointTrajectory, one point per row of ``q`` (M, n), n >= 1.

    ``velocities`` (M, n) rad/s, ``times`` (M,) s from the start (as
    ``time_from_start``, nanoseconds rounded); accelerations and efforts empty.
    """
    q = np.asarray(q, dtype=float)
    M, n = q.shape
    sec = np.floor(np.asarray(times, dtype=float)).astype(np.int64)
    nsec = np.rint((np.asarray(times, dtype=float) - sec) * 1e9).astype(np.int64)
    carry = nsec >= 1_000_000_000
    sec, nsec = sec + carry, np.where(carry, nsec - 1_000_000_000, nsec)
    w = _Writer()
    w.put('iI', 4, int(stamp[0]), int(stamp[1]))
    w.string(frame_id)
    w.put('I', 4, len(names))
    for name in names:
        w.string(name)
    w.put('I', 4, M)
    for i in range(min(M, 1)):
        _write_point(w, q[i], velocities[i], sec[i], nsec[i])
    if M > 1:
        # a point ends 8-aligned wherever it starts (its fields after the doubles add up to 16
        # bytes), so every point after the first has this one layout
        assert (len(w.out) - 4) % 8 == 0
        dt = np.dtype(
            {
                'names': ['np', 'p', 'nv', 'v', 'na', 'ne', 'sec', 'nsec'],
                'formats': ['<u4', ('<f8', n), '<u4', ('<f8', n), '<u4', '<u4', '<i4', '<u4'],
                'offsets': [
                    0,
                    8,
                    8 + 8 * n,
                    16 + 8 * n,
                    16 + 16 * n,
                    20 + 16 * n,
                    24 + 16 * n,
                    28 + 16 * n,
                ],
                'itemsize': 32 + 16 * n,
            }
        )
        rec = np.zeros(M - 1, dtype=dt)
        rec['np'] = rec['nv'] = n
        rec['p'], rec['v'] = q[1:], velocities[1:]
        rec['sec'], rec['nsec'] = sec[1:], nsec[1:]
        w.out += rec.tobytes()
    return bytes(w.out)


def write_joint_positions(stamp, frame_id, names, q):
    """
    Return a serialized trajectory_msgs/JointTrajectory of positions only: one point per row.

    ``q`` (k, n) rad, k >= 0; every point's velocities, accelerations, efforts are empty and
    its ``time_from_start`` zero (an answer's branches, not a motion).
    """
    w = _Writer()
    w.put('iI', 4, int(stamp[0]), int(stamp[1]))
    w.string(frame_id)
    w.put('I', 4, len(names))
    for name in names:
        w.string(name)
    w.put('I', 4, len(q))
    for row in q:
        _write_point(w, row, (), 0, 0)
    return bytes(w.out)


def _write_point(w, q, v, sec, nsec):
    w.doubles(q)
    w.doubles(v)
    w.doubles(())  # accelerations
    w.doubles(())  # effort
    w.put('iI', 4, int(sec), int(nsec))
