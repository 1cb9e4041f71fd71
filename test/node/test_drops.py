"""ik_node.drops: each target lost before the node took it is counted once."""

from ik_node.drops import TargetDrops


def test_a_lost_message_that_leaves_a_gap_is_counted_once():
    drops = TargetDrops()
    drops.taken('~/target', 1, 1)
    drops.lost('~/target', 3)  # the middleware saw 2, 3, 4 lost; the next taken is 5
    drops.taken('~/target', 5, 1)
    v = drops.values()
    assert v['targets_dropped'] == '3' and v['targets_dropped_sequence_gaps'] == '3'
    assert v['targets_dropped_middleware'] == '3'


def test_lost_messages_no_gap_shows_are_added():
    drops = TargetDrops()
    drops.lost('~/target_pose', 2)  # before any message of the topic was taken
    drops.taken('~/target', 1, 2)  # two publishers: no gaps counted on it
    drops.lost('~/target', 4)
    drops.taken('~/target', 9, 2)
    v = drops.values()
    assert v['targets_dropped'] == '6' and v['targets_dropped_sequence_gaps'] == '0'
    assert 'targets_dropped_uncounted' in v
