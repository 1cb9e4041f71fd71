"""
Pictures of branches and paths (PNG files through matplotlib's Agg backend, no display needed).

* :mod:`.branches_figure` — the arm as a stick figure once per IK branch, all
  branches overlaid in one panel and each in its own, the target marked
  (the style of the 3R lecture's branch figures);
* :mod:`.path_figure` — a Cartesian path and its FK-verified path in 3D, and
  the joint trajectories with jumps, near-singular and unreachable steps
  marked (the style of the dual-quaternion paper's Figs. 5–8);
* :mod:`.cga_figure` — the cga solver's meet of the target circle with the carried home circle,
  the torus it sweeps and the crossing points (the 3R lecture's "global solution picture");
* :mod:`.colors` — the branch palette, shared with the node's RViz markers.

matplotlib is imported only inside the figure functions (see
:func:`.backend.pyplot`), so ``import ik_core`` and ``import ik_core.plot``
stay numpy-only.  matplotlib comes with the ``plot`` extra
(``pip install ik_node[plot]``); ``make`` installs it.
"""
