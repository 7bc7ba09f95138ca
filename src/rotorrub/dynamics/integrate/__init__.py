"""Integration layer: methods (DOPRI5, DOP853, RODAS, RK4), one compiled loop, its output specification, Python entry.

The solver objects (:mod:`.solvers`) and :class:`.settle.Settle` import
without compiling anything; the compiled loop loads with the first use of
:func:`integrate` (or of :mod:`.driver`), so that the command line can check
its options first. The module itself is callable as :func:`integrate`
(``rotorrub.dynamics.integrate(system, y0, solver, transient=, periods=)``),
so the top-level name ``rotorrub.dynamics.integrate`` is both the layer and
its entry. :func:`integrate_in_chunks` is the same run in bounded calls
that Ctrl-C can interrupt (:mod:`.chunks`).

A new integration method goes here: its step and dense output in a module
of its own, its row in the traits tables and its branch of ``attempt`` /
``dense_at`` in :mod:`.steps` (the loop in :mod:`.driver` does not change),
its solver object and method code in :mod:`.solvers` and :mod:`.layout`;
proved against scipy in ``tests/dynamics/test_integrator.py``.
"""

import sys
import types
from importlib import import_module

from .output import Crossing, Output, Plane
from .settle import Settle
from .solvers import RK4, Auto, Dop853, Dopri5, Rodas, Solver, make_solver

_LAZY = {"integrate": ".solve", "Trajectory": ".solve", "integrate_in_chunks": ".chunks"}

__all__ = ["RK4", "Auto", "Crossing", "Dop853", "Dopri5", "Output", "Plane", "Rodas", "Settle", "Solver", "Trajectory", "integrate",
           "integrate_in_chunks", "make_solver"]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'rotorrub.dynamics.integrate' has no attribute {name!r}")


class _CallableLayer(types.ModuleType):
    """The layer's module, callable as its entry :func:`.solve.integrate` (the same signature)."""

    def __call__(self, *args, **kwargs):
        return self.integrate(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableLayer
