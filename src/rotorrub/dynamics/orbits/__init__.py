"""Periodic orbits, Floquet multipliers and bifurcation continuation of any forced flow or map.

Generic layer: imports only numpy, :mod:`rotorrub.dynamics.integrate`,
:mod:`rotorrub.dynamics` and :mod:`rotorrub.dynamics.system`.

* :func:`find_orbit`: shooting (damped Newton on the n-fold period map,
  monodromy from the tangent equations), see :mod:`.shooting`.
* :func:`continue_branch`: pseudo-arclength continuation with fold,
  period-doubling and Neimark-Sacker points located and period-doubled
  branches switched to, see :mod:`.continuation`.
* :func:`continue_curve`: the curve of a period-doubling, Neimark-Sacker or
  user-test (grazing) point in a plane of two parameters, see :mod:`.curves`.
* :func:`find_limit_cycle`: limit cycles of autonomous flows (unknown
  period, phase condition), see :mod:`.cycles`.
* :func:`continue_cycle`: their pseudo-arclength continuation (period an
  unknown, Poincare phase condition, folds, period doublings, Neimark-Sacker
  and branch points from the non-trivial multipliers), see :mod:`.cycle_branch`.
* :func:`locate_hopf`, :func:`continue_from_hopf`: a Hopf point of an
  equilibrium, its first Lyapunov coefficient, and the cycle branch born
  there, see :mod:`.hopf`.
"""

from .continuation import Bifurcation, Branch, BranchPoint, continue_branch
from .curves import Curve, continue_curve
from .cycle_branch import CycleBifurcation, CycleBranch, CyclePoint, continue_cycle
from .cycles import LimitCycle, find_limit_cycle
from .hopf import HopfPoint, continue_from_hopf, locate_hopf
from .maps import ShootingMap, make_map
from .shooting import Orbit, find_orbit

__all__ = ["Bifurcation", "Branch", "BranchPoint", "Curve", "CycleBifurcation", "CycleBranch", "CyclePoint", "HopfPoint", "LimitCycle", "Orbit",
           "ShootingMap", "continue_branch", "continue_cycle", "continue_curve", "continue_from_hopf", "find_limit_cycle",
           "find_orbit", "locate_hopf", "make_map"]
