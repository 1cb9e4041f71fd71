"""
Targets lost before the node took them, counted per target topic.

Two sources, both reported on ``/diagnostics`` (``targets_dropped``, and per source):

* the middleware's lost-message events (rclpy's ``SubscriptionEventCallbacks(message_lost=...)``):
  Fast DDS reports samples it knows were never delivered (best-effort gaps on the wire);
* gaps in the publication sequence numbers of the message info (``publication_sequence_number``,
  which counts every sample a writer sends): a message that a full keep-last queue replaced
  before the node took it leaves such a gap, and Fast DDS reports no event for it.

Sequence numbers are per publisher, and rclpy's message info names no publisher (no GID).  A
topic keeps one *track* per publisher (:class:`SequenceTracks`): each message continues the track
whose last number is the highest below its own, and the numbers it skips are the gap.  With one
publisher that is that publisher's count, exact.  With several it is an estimate,
``targets_dropped_estimated`` names those topics: exact while the publishers send at one rate
(a full queue drops runs of arrivals, whoever sent them); when their messages arrive unevenly
interleaved, a message continued on another publisher's track can leave a later one with no
track below it, and the count comes out short; a publisher whose first numbers were lost before
its track began is counted short by those.

A message with no track below it starts a track (a new publisher, or one that started again);
with as many tracks as publishers, it takes the place of the track continued longest ago.

A message the middleware reports lost on a topic whose gaps are counted leaves a gap too, so
``targets_dropped`` adds the lost events only of topics with no message taken yet (whose gaps
are not counted): each lost message is counted once.
"""

from __future__ import annotations


class SequenceTracks:
    """The last sequence number of each publisher of one topic, as far as gaps tell them apart."""

    def __init__(self):
        self.last = []  # last sequence number of each track
        self.used = []  # when each track was last continued (messages taken on the topic)
        self.taken = 0

    def take(self, seq, publishers):
        """Note number ``seq`` (``publishers`` on the topic); return the numbers it skips."""
        self.taken += 1
        below = [i for i, last in enumerate(self.last) if last < seq]
        if below:
            i = max(below, key=self.last.__getitem__)
            skipped = seq - self.last[i] - 1
        else:
            skipped = 0
            if len(self.last) < max(publishers, 1):
                self.last.append(seq)
                self.used.append(self.taken)
                return 0
            i = min(range(len(self.used)), key=self.used.__getitem__)
        self.last[i] = seq
        self.used[i] = self.taken
        return skipped


class TargetDrops:
    """The counts of :mod:`ik_node.drops` for every target topic."""

    def __init__(self):
        self.lost_events = 0  # the middleware's count
        self.lost_uncovered = 0  # of those, the ones on a topic whose gaps are not counted
        self.gaps = 0  # sequence numbers skipped, summed over the tracks of every topic
        self._tracks = {}  # topic -> SequenceTracks
        self.estimated = {}  # topic -> most publishers seen on it, where that was several

    def taken(self, topic, seq, publishers):
        """Note a message of ``topic`` with sequence number ``seq`` (``publishers`` on it)."""
        if seq is None:  # no message info (a caller outside the executor)
            return
        if publishers > 1:
            self.estimated[topic] = max(publishers, self.estimated.get(topic, 0))
        self.gaps += self._tracks.setdefault(topic, SequenceTracks()).take(seq, publishers)

    def lost(self, topic, change):
        """Add the middleware's count of messages lost on ``topic`` (``total_count_change``)."""
        self.lost_events += int(change)
        if topic not in self._tracks:  # no gap will show them
            self.lost_uncovered += int(change)

    def values(self):
        """Key/values for /diagnostics."""
        out = {
            'targets_dropped': str(self.lost_uncovered + self.gaps),
            'targets_dropped_middleware': str(self.lost_events),
            'targets_dropped_sequence_gaps': str(self.gaps),
        }
        if self.estimated:
            out['targets_dropped_estimated'] = ', '.join(
                f'{t} ({k} publishers)' for t, k in sorted(self.estimated.items())
            )
        return out
