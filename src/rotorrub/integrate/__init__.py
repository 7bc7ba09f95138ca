"""Integration layer: methods (DOPRI5, DOP853, RODAS, RK4), one compiled loop, Python entry."""

from .settle import Settle
from .solve import Trajectory, integrate
from .solvers import RK4, Auto, Dop853, Dopri5, Rodas, Solver, make_solver

__all__ = ["RK4", "Auto", "Dop853", "Dopri5", "Rodas", "Settle", "Solver", "Trajectory", "integrate", "make_solver"]
