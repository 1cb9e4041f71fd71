"""
Exceptions of ik_core.

* ``ValueError``: a bad input (NaN/inf, wrong shape); :class:`UrdfError`, a ``ValueError``:
  a robot file refused, in one line naming the file and the element at fault.
* :class:`UnsupportedChain`: a solver was asked for a chain whose structure it
  does not handle; the message names the structural reason.
An unreachable target is *not* an exception: it gives zero branches and a reason.
"""


class UnsupportedChain(ValueError):
    """
    The requested solver cannot solve this chain; ``str(e)`` says why.

    Subclasses ``ValueError`` so that callers catching bad-input errors also
    catch it, while callers that care can tell it apart.
    """

    def __init__(self, solver: str, reason: str):
        self.solver = solver
        self.reason = reason
        super().__init__(f"solver '{solver}' cannot solve this chain: {reason}")


class UrdfError(ValueError):
    """A URDF refused by :func:`ik_core.load_urdf`; ``str(e)`` is one line naming the file."""
