"""
The ranges of the node's numeric parameters, checked at start-up and on ``set_parameters``.

Each range is what makes sense physically, with a margin: a tolerance
below 1e-12 m is under a double's resolution for a metre-sized arm and one
above 1 cm is no longer IK; a joint-state stream is not sent faster than
1 kHz (a controller's rate) nor slower than one message in 10 s; and so on.
A value outside its range, NaN or infinite is refused with the range in
the reason: at start-up (the node exits 1) and by the node's
set-parameters callback, which checks every name here, ``markers.*``
included.  The ranges are kept here, not in the descriptors'
``floating_point_range``, so that every refusal is logged with the node's
own words; ``ros2 param describe`` shows each range in
``additional_constraints``.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

from ik_core.turn_copies import COPIES_BUFFER_ROWS


@dataclass(frozen=True)
class Range:
    """``low <= value <= high`` (and finite); when ``zero`` says what 0 means, also exactly 0."""

    low: float
    high: float
    unit: str
    zero: str = ''

    def text(self):
        """Return the range as the refusals and the descriptors state it."""

        def number(v):
            return str(v) if isinstance(v, int) else f'{v:g}'

        span = f'from {number(self.low)} to {number(self.high)} {self.unit}'
        return f'0 ({self.zero}) or {span}' if self.zero else span


RANGES = {
    'position_tolerance': Range(1e-12, 1e-2, 'm (rad for orientations)'),
    'structure_tolerance': Range(0.0, 0.1, '(relative to the robot size, and rad)'),
    'trajectory.steps': Range(1, 10_000, 'steps per segment'),
    'trajectory.rate_hz': Range(0.1, 1000.0, 'Hz'),
    'trajectory.jump_threshold': Range(1e-6, 2.0 * math.pi, 'rad'),
    'trajectory.max_poses': Range(1, 1_000_000, 'poses'),
    'qos.depth': Range(1, 100_000, 'messages'),
    'markers.max_rate_hz': Range(0.1, 1000.0, 'Hz', zero='every target'),
    'max_branches': Range(1, COPIES_BUFFER_ROWS, 'branches per target'),
}


def range_reason(name, value):
    """None if ``value`` is in ``name``'s range (or it has none), else why, with the range."""
    r = RANGES.get(name)
    if r is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return f'{name} must be a number {r.text()}, got {value!r}'
    if (r.zero and value == 0) or (math.isfinite(value) and r.low <= value <= r.high):
        return None
    return f'{name} must be {r.text()}, got {value!r}'


def constraints(name):
    """Return the ``additional_constraints`` text of a parameter with a range."""
    return RANGES[name].text()
