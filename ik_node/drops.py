"""
Targets lost before the node took them, counted per target topic.

Two sources, both reported on ``/diagnostics`` (``targets_dropped``, and per source):

* the middleware's lost-message events (rclpy's ``SubscriptionEventCallbacks(message_lost=...)``):
  Fast DDS reports samples it knows were never delivered (best-effort gaps on the wire);
* gaps in the publication sequence numbers of the message info (``publication_sequence_number``,
  which counts every sample a writer sends): a message that a full keep-last queue replaced
  before the node took it leaves such a gap, and Fast DDS reports no event for it.  Sequence
  numbers are per publisher, and rclpy's message info names no publisher (no GID), so gaps are
  counted only while a topic has exactly one publisher; with several, ``targets_dropped_uncounted``
  says on which topic the count is incomplete.

A publisher that starts again (a sequence number not above the last one) starts a new count.

A message the middleware reports lost on a topic whose gaps are counted leaves a gap too, so
``targets_dropped`` adds the lost events only of topics whose gaps are not counted (several
publishers, or no message taken yet): each lost message is counted once.
"""

from __future__ import annotations


class TargetDrops:
    """The counts of :mod:`ik_node.drops` for every target topic."""

    def __init__(self):
        self.lost_events = 0  # the middleware's count
        self.lost_uncovered = 0  # of those, the ones on a topic whose gaps are not counted
        self.gaps = 0  # sequence numbers skipped by the only publisher of a topic
        self._last = {}  # topic -> last sequence number of its only publisher
        self.uncounted = {}  # topic -> publishers while there were several

    def taken(self, topic, seq, publishers):
        """Note a message of ``topic`` with sequence number ``seq`` (``publishers`` on it)."""
        if seq is None:  # no message info (a caller outside the executor)
            return
        if publishers != 1:
            self._last.pop(topic, None)
            if publishers > 1:
                self.uncounted[topic] = publishers
            return
        last = self._last.get(topic)
        if last is not None and seq > last + 1:
            self.gaps += seq - last - 1
        self._last[topic] = seq

    def lost(self, topic, change):
        """Add the middleware's count of messages lost on ``topic`` (``total_count_change``)."""
        self.lost_events += int(change)
        if topic not in self._last:  # no gap will show them
            self.lost_uncovered += int(change)

    def values(self):
        """Key/values for /diagnostics."""
        out = {
            'targets_dropped': str(self.lost_uncovered + self.gaps),
            'targets_dropped_middleware': str(self.lost_events),
            'targets_dropped_sequence_gaps': str(self.gaps),
        }
        if self.uncounted:
            out['targets_dropped_uncounted'] = ', '.join(
                f'{t} ({k} publishers)' for t, k in sorted(self.uncounted.items())
            )
        return out
