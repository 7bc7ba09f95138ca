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
from .integrate import Solver
from .integrate.solvers import Dopri5
from .maps import Flow, dynamical_system, section_output
from .system import System

__all__ = ["poincare_section", "section_output"]


def poincare_section(
    system: Flow | System | Callable,
    y0: ArrayLike | None = None,
    p: ArrayLike | None = None,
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
    """States where the flow crosses ``normal . y = offset``; shape (points, states).

    ``system``: a :class:`~.maps.Flow` (``y0`` and ``p`` default to its
    own) or its keyword form (:func:`~.maps.dynamical_system`): a function
    ``f(t, y, p)`` (compiled here; optional ``jac``) or a compiled System
    (its events and monitor kept). ``t_transient`` time units are
    integrated first; then crossings are recorded until ``n_points`` or
    ``t_max`` time units (fewer rows if the flow stops crossing). Default
    solver: DOPRI5 at rtol 1e-10, atol 1e-12. Raises ParameterError for a
    bad plane, ``n_points < 1``, a non-positive ``t_max``, a negative
    ``t_transient`` or a transient that fails.
    """
    if isinstance(n_points, bool) or int(n_points) < 1:
        raise ParameterError(f"n_points: must be >= 1, got {n_points!r}")
    if not (t_max > 0 and math.isfinite(t_max)) or not (t_transient >= 0 and math.isfinite(t_transient)):
        raise ParameterError("t_max: must be a positive number, and t_transient a number >= 0")
    solver = solver or Dopri5(rtol=1e-10, atol=1e-12)
    flow = dynamical_system(system, y0, p, jac=jac)
    if not isinstance(flow, Flow):
        raise ParameterError(f"system: a section is taken of a flow, not of a {type(flow).__name__}")
    y = flow.start()
    output = section_output(flow.system, normal, offset, direction, int(n_points))
    if t_transient > 0:
        pre = flow.integrate(float(t_transient), y0=y, solver=solver)
        if not pre.ok:
            raise ParameterError(f"t_transient: the transient failed ({pre.status} at t = {pre.t_fail:.6g})")
        y = pre.y_final
    return flow.integrate(float(t_transient) + float(t_max), y0=y, t0=float(t_transient), solver=solver,
                          output=output).crossing_y
