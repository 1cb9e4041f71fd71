"""ik_node.drops: each target lost before the node took it is counted once."""

import random

from ik_node.drops import SequenceTracks, TargetDrops


def test_a_lost_message_that_leaves_a_gap_is_counted_once():
    drops = TargetDrops()
    drops.taken('~/target', 1, 1)
    drops.lost('~/target', 3)  # the middleware saw 2, 3, 4 lost; the next taken is 5
    drops.taken('~/target', 5, 1)
    v = drops.values()
    assert v['targets_dropped'] == '3' and v['targets_dropped_sequence_gaps'] == '3'
    assert v['targets_dropped_middleware'] == '3'
    assert 'targets_dropped_estimated' not in v


def test_lost_messages_of_a_topic_with_nothing_taken_yet_are_added():
    drops = TargetDrops()
    drops.lost('~/target_pose', 2)  # before any message of the topic was taken
    drops.taken('~/target', 1, 1)
    drops.taken('~/target', 4, 1)
    v = drops.values()
    assert v['targets_dropped'] == '4' and v['targets_dropped_sequence_gaps'] == '2'


def test_a_publisher_that_starts_again_starts_a_new_count():
    tracks = SequenceTracks()
    assert [tracks.take(s, 1) for s in (1, 2, 5, 1, 2, 4)] == [0, 0, 2, 0, 0, 1]


def _interleave(rng, sent):
    """Return the numbers of several publishers' messages in one arrival order (each in order)."""
    heads = [0] * len(sent)
    out = []
    while any(h < len(s) for h, s in zip(heads, sent)):
        k = rng.choice([k for k, s in enumerate(sent) if heads[k] < len(s)])
        out.append(sent[k][heads[k]])
        heads[k] += 1
    return out


def test_gaps_of_publishers_in_lockstep_are_what_a_full_queue_dropped():
    # several publishers at one rate, a keep-last queue that drops runs of arrivals
    rng = random.Random(20261222)
    for _ in range(300):
        publishers, rounds = rng.randint(2, 5), rng.randint(10, 200)
        arrivals = [s for s in range(1, rounds + 1) for _ in range(publishers)]
        kept = [True] * len(arrivals)
        for _ in range(rng.randint(1, 4)):
            a = rng.randrange(publishers, len(arrivals) - publishers)
            for i in range(a, min(len(arrivals) - publishers, a + rng.randint(1, 50))):
                kept[i] = False
        drops = TargetDrops()
        for seq in (s for s, k in zip(arrivals, kept) if k):
            drops.taken('~/target', seq, publishers)
        v = drops.values()
        assert int(v['targets_dropped']) == kept.count(False)
        assert v['targets_dropped_estimated'] == f'~/target ({publishers} publishers)'


def test_gaps_of_publishers_in_any_order_never_count_more_than_was_lost():
    rng = random.Random(20261222)
    counted = lost = 0
    for _ in range(300):
        publishers = rng.randint(2, 5)
        middles, lasts, missing = [], [], 0
        for _ in range(publishers):
            last = rng.randint(3, 80)
            middles.append([s for s in range(2, last) if rng.random() > 0.4])
            lasts.append(last)
            missing += last - 2 - len(middles[-1])
        # each publisher's first message, the rest in a random order, then each one's last
        order = [1] * publishers + _interleave(rng, middles)
        order += _interleave(rng, [[x] for x in lasts])
        drops = TargetDrops()
        for seq in order:
            drops.taken('~/target', seq, publishers)
        estimate = int(drops.values()['targets_dropped'])
        assert estimate <= missing
        counted, lost = counted + estimate, lost + missing
    assert counted >= 0.95 * lost
