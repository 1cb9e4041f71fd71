"""
What is derived from a chain's structure: computed on first use, kept with the chain.

A :class:`~ik_core.model.chain.Chain`'s numbers never change after it is built (its
arrays are read-only), so whatever depends on them alone — its family, the wrist-centre
subchain, a solver's model and packed kernel constants, the solver choice — is computed
once and kept in ``chain.cache``, a :class:`ChainCache`.  Each kind of entry is one
named field, shared by whatever asks for it (the wrist subchain is the same one for
pieper, cga and paden_kahan), so no two places keep the same thing under two keys.
"""

from __future__ import annotations

from collections import OrderedDict

# the value of a single-entry field that was never computed (None is a value some of them take)
UNSET = object()


class ChainCache:
    """
    The derived data of one chain (module doc); ``chain.cache``.

    Single entries (:meth:`once`): ``family`` (``classify_chain`` at its default
    tolerances), ``wrist_subchain`` (the first three joints with the tool point at the
    wrist centre), ``reversed`` (the chain from tool to base), ``reach_bound`` (m),
    ``short_arm_family`` (a family name or None), ``degenerate_6r`` (why a 6R has no
    finite set of branches, or ``''``).

    Tables (:meth:`get`), each keyed as stated:

    - ``models``: solver name → that solver's model of the chain (pieper's D–H fit, cga's
      points and circles, the dual-quaternion structure, general's arrangement);
    - ``plans``: solver name → its :class:`~ik_core.solvers.registry.KernelPlan`;
    - ``choices``: ``(solver, structure_tolerance)`` → the ``SolverChoice``, or the
      exception that choosing raised (raised again on every later call);
    - ``idealized``: structure tolerance → ``(family, idealized chain or None)``;
    - ``holdable``: ``(solver, structure_tolerance)`` → the joints of a 7R that may be held;
    - ``single_plans``: ``(solver, respect_limits, position_tolerance,
      structure_tolerance)`` → ``solve()``'s compiled plan, or None for the Python path;
    - ``choice_plans``: ``(id of a SolverChoice, options)`` → ``(the choice, its plan)``;
    - ``held``: a hold's ``((index, value), ...)`` → the chain of the free joints, oldest
      first (:func:`ik_core.model.held.held_chain` keeps the last few);
    - ``holds``: ``(fixed_joints items, solver, respect_limits, structure_tolerance)`` → a
      checked hold ``(held, remaining chain)``, oldest first
      (:func:`ik_core.held_joints.hold` keeps the last few);
    - ``end_holds``: ``(joint, solver, respect_limits, structure_tolerance)`` → the checked
      :class:`~ik_core.held_joints.EndHold` of the first or last joint, for every held value;
    - ``middle_holds``: ``(joint, solver, respect_limits, position_tolerance,
      structure_tolerance)`` → the :class:`~ik_core.held_joints.MiddleHold` of a middle joint;
    - ``augmented``: a joint count → the arm with virtual joints up to it
      (:func:`ik_core.model.augmented.augmented_chain`).
    """

    # entries made once, dict tables keyed by their options, and ordered recent-use tables
    _ONCE = ('family', 'wrist_subchain', 'reversed', 'reach_bound', 'short_arm_family',
             'degenerate_6r')
    _TABLES = ('models', 'plans', 'choices', 'idealized', 'holdable', 'single_plans',
               'end_holds', 'middle_holds', 'choice_plans', 'augmented')
    __slots__ = _ONCE + _TABLES + ('held', 'holds')

    def __init__(self):
        for name in self._ONCE:
            setattr(self, name, UNSET)
        for table in self._TABLES:
            setattr(self, table, {})
        self.held = OrderedDict()
        self.holds = OrderedDict()

    def once(self, field, build):
        """Return the single entry ``field``, made by ``build()`` on first use."""
        value = getattr(self, field)
        if value is UNSET:
            value = build()
            setattr(self, field, value)
        return value

    def get(self, table, key, build):
        """Entry ``key`` of the table ``table``, made by ``build()`` on first use."""
        entries = getattr(self, table)
        try:
            return entries[key]
        except KeyError:
            value = entries[key] = build()
            return value

    def get_recent(self, table, key, build, size):
        """Entry ``key`` of the ordered table ``table``, kept among its last ``size`` used."""
        entries = getattr(self, table)
        if key in entries:
            entries.move_to_end(key)
            return entries[key]
        value = entries[key] = build()
        if len(entries) > size:
            entries.popitem(last=False)
        return value
