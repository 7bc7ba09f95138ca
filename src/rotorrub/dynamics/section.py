"""Poincare sections by hyperplane crossing, for autonomous flows (Lorenz, Rossler, ...).

Forced systems use the stroboscopic map (samples at t = t0 + n T, which the
integrator lands on exactly); autonomous ones need a surface. Here the
surface is the hyperplane ``normal . y = offset``, crossed in ``direction``
(+1: ``normal . y`` increasing, -1: decreasing, 0: both). The plane is one
more event of the integrator's event list (:mod:`rotorrub.dynamics.integrate.output`),
after the system's own, so every step that crosses it is retaken to end on
the crossing (zero located on the step's interpolant to 1e-13 of the step,
then integrated to by the method itself): the recorded states lie on the
plane to the integrator's local error, not to an interpolation error, and
the system keeps its own events (the rotor's contact) and its monitor's
failure checks.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from .errors import ParameterError
from .integrate import Solver, integrate
from .integrate.output import Crossing, Output, Plane
from .integrate.solvers import Dopri5
from .system import System
from .tangent import system_from_function


def section_output(system: System, normal: ArrayLike, offset: float, direction: int, n_points: int,
                   samples_per_period: int = 0) -> Output:
    """The output that records ``n_points`` crossings of the plane by ``system``'s flow and then ends the run (status ``done``).

    The crossings are those of event ``system.n_events`` (the first after
    the system's own) in the trajectory. Raises ParameterError for a normal
    of the wrong size, not finite or zero, a direction not in (-1, 0, 1), or
    ``n_points < 1``.
    """
    n = system.n_states
    normal = np.asarray(normal, dtype=float).ravel()
    if normal.shape != (n,) or not np.all(np.isfinite(normal)) or not np.any(normal):
        raise ParameterError(f"normal: expected {n} finite numbers, not all zero")
    if direction not in (-1, 0, 1):
        raise ParameterError(f"direction: must be -1, 0 or +1, got {direction!r}")
    if isinstance(n_points, bool) or int(n_points) < 1:
        raise ParameterError(f"n_points: must be >= 1, got {n_points!r}")
    try:
        plane = Plane(tuple(normal), float(offset))
    except ValueError as err:
        raise ParameterError(str(err)) from None
    return Output(samples_per_period=samples_per_period,
                  crossings=(Crossing(plane, direction=int(direction), max_points=int(n_points), stop=True),))


def poincare_section(
    f: Callable,
    y0: ArrayLike,
    p: ArrayLike = (),
    *,
    normal: ArrayLike,
    offset: float = 0.0,
    direction: int = 1,
    n_points: int = 200,
    t_transient: float = 0.0,
    t_max: float = 1e5,
    jac: Callable | None = None,
    solver: Solver | None = None,
) -> np.ndarray:
    """States where the flow of ``f(t, y, p)`` crosses ``normal . y = offset``; shape (points, states).

    ``t_transient`` time units are integrated first; then crossings are
    recorded until ``n_points`` or ``t_max`` time units (fewer rows if the
    flow stops crossing). Default solver: DOPRI5 at rtol 1e-10, atol 1e-12.
    """
    if isinstance(n_points, bool) or int(n_points) < 1:
        raise ParameterError(f"n_points: must be >= 1, got {n_points!r}")
    if not (t_max > 0 and math.isfinite(t_max)) or not (t_transient >= 0 and math.isfinite(t_transient)):
        raise ParameterError("t_max: must be a positive number, and t_transient a number >= 0")
    solver = solver or Dopri5(rtol=1e-10, atol=1e-12)
    system, y = system_from_function(f, y0, p, jac=jac, period=float(t_max))
    output = section_output(system, normal, offset, direction, int(n_points))
    if t_transient > 0:
        pre = integrate(System(rhs=system.rhs, jac=system.jac, p=system.p, state_names=system.state_names,
                               period=float(t_transient)), y, solver, transient=0, periods=1)
        if not pre.ok:
            raise ParameterError(f"t_transient: the transient failed ({pre.status} at t = {pre.t_fail:.6g})")
        y = pre.y_final
    tr = integrate(system, y, solver, transient=0, periods=1, t0=float(t_transient), output=output)
    return tr.crossing_y
