"""Integration layer: methods (DOPRI5, DOP853, RODAS, RK4), one compiled loop, its output specification, Python entry.

The solver objects (:mod:`.solvers`) and :class:`.settle.Settle` import
without compiling anything; the compiled loop loads with the first use of
:func:`integrate` (or of :mod:`.driver`), so that the command line can check
its options first.
"""

from importlib import import_module

from .output import Crossing, Output, Plane
from .settle import Settle
from .solvers import RK4, Auto, Dop853, Dopri5, Rodas, Solver, make_solver

_LAZY = {"integrate": ".solve", "Trajectory": ".solve"}

__all__ = ["RK4", "Auto", "Crossing", "Dop853", "Dopri5", "Output", "Plane", "Rodas", "Settle", "Solver", "Trajectory", "integrate", "make_solver"]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'rotorrub.dynamics.integrate' has no attribute {name!r}")
