"""
The colour of branch k, the same in the PNG pictures and in the node's RViz markers.

Plain RGB triples in [0, 1] (matplotlib's ``tab10`` without its red, which
marks targets and unreachable steps); no matplotlib import.
"""

from __future__ import annotations

BRANCH_COLORS = (
    (0.122, 0.467, 0.706),  # blue
    (1.000, 0.498, 0.055),  # orange
    (0.173, 0.627, 0.173),  # green
    (0.580, 0.404, 0.741),  # purple
    (0.549, 0.337, 0.294),  # brown
    (0.890, 0.467, 0.761),  # pink
    (0.737, 0.741, 0.133),  # olive
    (0.090, 0.745, 0.812),  # cyan
)
TARGET_COLOR = (0.839, 0.153, 0.157)  # red: the target point, unreachable steps
GHOST_COLOR = (0.6, 0.6, 0.6)  # the other branches, faint


def branch_color(k):
    """RGB of branch ``k`` (0-based); the palette repeats after eight branches."""
    return BRANCH_COLORS[k % len(BRANCH_COLORS)]
