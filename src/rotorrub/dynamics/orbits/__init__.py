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
"""

from .continuation import Bifurcation, Branch, BranchPoint, continue_branch
from .curves import Curve, continue_curve
from .cycles import LimitCycle, find_limit_cycle
from .maps import ShootingMap, make_map
from .shooting import Orbit, find_orbit

__all__ = ["Bifurcation", "Branch", "BranchPoint", "Curve", "LimitCycle", "Orbit", "ShootingMap", "continue_branch", "continue_curve", "find_limit_cycle", "find_orbit", "make_map"]
