"""The node's ``rejected: <reason>`` keys: an ik_core Reason by its code, other words by words."""

from ik_core import Reason, ReasonCode
from ik_node.node import rejection_reason


def test_the_node_counts_a_reason_by_its_code_and_its_own_words_by_their_words():
    assert rejection_reason(Reason(ReasonCode.OUTSIDE_LIMITS, 'anything')) == (
        'outside joint limits'
    )
    assert rejection_reason(Reason(ReasonCode.DEGENERATE, 'unreachable?')) == 'degenerate'
    assert rejection_reason("frame_id 'x' is not a link") == 'unknown frame'
    assert rejection_reason('something else') == 'other'
