"""Discrete maps: the one notion the estimators (Lyapunov exponents, periodic orbits) iterate.

A map advances a state ``y`` at time ``t`` by one iteration and, on request,
carries tangent vectors ``V`` (columns) along: ``V -> M V`` with ``M`` the
map's Jacobian at ``y`` (for a flow, the monodromy matrix of one return,
from the tangent equations). Three kinds:

* :class:`PeriodMap`: the stroboscopic (period) map of a periodically forced
  flow, ``y(t) -> y(t + T)``, ``T = system.period``; tangents from the
  variational equations integrated with the state
  (:func:`.tangent.tangent_system`, contact location and the model's failure
  checks kept).
* :class:`ExplicitMap`: ``y_next = g(y, p)`` written in numpy (compiled
  with numba); tangents from ``jac(y, p)`` or directional differences.
* :class:`SectionMap`: the Poincare (first-return) map of an autonomous flow
  through a hyperplane (the plane as the integrator's event, as
  :func:`.section.poincare_section`); tangents by central differences of
  whole returns (the return time varies with the start, so the tangent
  equations alone do not give its Jacobian).

Contract: :meth:`DiscreteMap.iterate` returns a :class:`MapStep` with the
new state and time, ``status`` (``"ok"`` or the failure the integrator or
the model reported, e.g. the rotor's ``"bearing-failure"``, or ``"blow-up"``
for a non-finite map value) and, when tangents were asked for, ``V``
advanced. ``step_time`` is the time one iteration covers (``T``; 1 for a
map; the mean return time is not fixed for a section, whose
``step_time`` is 1: exponents then come per return). A map never raises for
a failed iteration: the caller reads ``status``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike

from .errors import ParameterError
from .integrate import Solver, integrate
from .integrate.solvers import Auto, Dopri5
from .system import System
from .tangent import _check_function, tangent_parameters, tangent_system


@dataclass
class MapStep:
    """One iteration's outcome: state ``y`` at time ``t``, tangents ``V`` (or None), ``status``, ``message``."""

    y: np.ndarray
    t: float
    status: str = "ok"
    message: str | None = None
    V: np.ndarray | None = None
    acc: np.ndarray | None = None  # a flow's monitor accumulators over the iteration (the rotor: its extremes)

    @property
    def ok(self) -> bool:
        return self.status == "ok"


class DiscreteMap(Protocol):
    """What an estimator needs of a map (see the module docstring for the contract)."""

    n_states: int
    step_time: float

    def iterate(self, y: np.ndarray, t: float = 0.0, *, steps: int = 1, V: np.ndarray | None = None) -> MapStep:
        """``steps`` iterations from ``(t, y)``; with ``V`` (n x k) the tangent vectors advanced too."""
        ...


@dataclass
class PeriodMap:
    """Stroboscopic map of a periodically forced flow over ``system.period`` (``steps`` periods per call).

    ``solver`` default ``auto`` at rtol 1e-8, atol 1e-10. The tangent system
    is built once per number of columns of ``V``. ``iterate(..., p=...)``
    evaluates the map at other parameters (continuation) without rebuilding
    anything.
    """

    system: System
    solver: Solver | None = None
    _tangent: dict[int, System] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        self.solver = self.solver or Auto(rtol=1e-8, atol=1e-10)

    @property
    def n_states(self) -> int:
        return self.system.n_states

    @property
    def step_time(self) -> float:
        return self.system.period

    def iterate(self, y: np.ndarray, t: float = 0.0, *, steps: int = 1, V: np.ndarray | None = None,
                p: np.ndarray | None = None) -> MapStep:
        n, T = self.system.n_states, self.system.period
        p = self.system.p if p is None else np.ascontiguousarray(p, dtype=float)
        y = np.asarray(y, dtype=float)
        if V is None:
            tr = integrate(replace(self.system, p=p), y, self.solver, transient=0, periods=steps, t0=t)
            if not tr.ok:
                return MapStep(tr.y_final.copy(), t, tr.status, _stopped(tr), acc=tr.acc.copy())
            return MapStep(tr.y_final.copy(), t + steps * T, acc=tr.acc.copy())
        k = V.shape[1]
        if k not in self._tangent:
            self._tangent[k] = tangent_system(self.system, k)
        # cached tangent kernels read their scratch and state size from the parameters
        pa = tangent_parameters(self.system, p) if self.system.tangent is not None else p
        Y = np.concatenate([y, np.asarray(V, dtype=float).T.ravel()])
        tr = integrate(replace(self._tangent[k], p=np.ascontiguousarray(pa)), Y, self.solver, transient=0,
                       periods=steps, t0=t)
        if not tr.ok:
            return MapStep(tr.y_final[:n].copy(), t, tr.status, _stopped(tr), V, acc=tr.acc.copy())
        return MapStep(tr.y_final[:n].copy(), t + steps * T, V=tr.y_final[n:].reshape(k, n).T.copy(), acc=tr.acc.copy())


def _stopped(tr) -> str:
    at = tr.t_fail if tr.t_fail is not None else tr.t_end
    return f"the integration stopped with {tr.status} at t = {at:.6g}"


@dataclass
class ExplicitMap:
    """``y_next = g(y, p)`` (and optionally ``jac(y, p)``), compiled with numba on construction.

    Raises ParameterError for a function of the wrong shape or non-finite
    values at ``y0``. Without ``jac`` the tangent vectors use directional
    differences with step ``1e-7 max(1, max|y|)`` (relative error ~1e-7).
    """

    g: Callable
    y0: ArrayLike
    p: ArrayLike = ()
    jac: Callable | None = None
    n_states: int = field(init=False)
    step_time: float = field(init=False, default=1.0)

    def __post_init__(self) -> None:
        import numba as nb

        y = np.ascontiguousarray(np.asarray(self.y0, dtype=float).ravel())
        self.p = np.ascontiguousarray(np.atleast_1d(np.asarray(self.p, dtype=float)))
        if y.size == 0 or not np.all(np.isfinite(y)):
            raise ParameterError("y0: the initial state must be a non-empty array of finite numbers")
        self.y0 = y
        self.n_states = y.size
        _check_function(self.g, y, self.p, "g(y, p)", (y.size,), t_arg=False)
        if self.jac is not None:
            _check_function(self.jac, y, self.p, "jac(y, p)", (y.size, y.size), t_arg=False)
        self._g = nb.njit(self.g)
        self._jac = nb.njit(self.jac) if self.jac is not None else None

    def iterate(self, y: np.ndarray, t: float = 0.0, *, steps: int = 1, V: np.ndarray | None = None) -> MapStep:
        g, p = self._g, self.p
        for i in range(steps):
            if V is not None:
                if self._jac is not None:
                    V = np.asarray(self._jac(y, p)) @ V
                else:
                    fy = g(y, p)
                    W = np.empty_like(V)
                    e = 1e-7 * max(1.0, float(np.abs(y).max()))
                    for j in range(V.shape[1]):
                        W[:, j] = (g(y + e * V[:, j], p) - fy) / e
                    V = W
            y = g(y, p)
            if not np.all(np.isfinite(y)):
                return MapStep(y, t + i + 1, "blow-up", f"the map diverged at iteration {int(t) + i + 1}", V)
        return MapStep(y, t + steps, V=V)


@dataclass
class SectionMap:
    """First-return map of an autonomous flow through the plane ``normal . y = offset`` (crossing in ``direction``).

    ``system``: a compiled System (e.g. from
    :func:`.tangent.system_from_function`); the section system (the plane as
    one more event of the integrator, recorded,
    :func:`.section.section_output`) is built once. ``iterate`` integrates
    to the next crossing within ``t_max``; tangents by central differences of
    returns with relative step ``eps`` (the return time varies with the
    start, so the tangent equations alone do not give the map's Jacobian).
    The returned ``t`` counts returns (``step_time`` 1). Default solver:
    DOPRI5 at rtol 1e-10, atol 1e-12 (the crossing is located to the
    integrator's local error).
    """

    system: System
    normal: ArrayLike
    offset: float = 0.0
    direction: int = 1
    solver: Solver | None = None
    t_max: float = 1e5
    eps: float = 1e-6
    step_time: float = field(init=False, default=1.0)

    def __post_init__(self) -> None:
        from .section import section_output

        self.solver = self.solver or Dopri5(rtol=1e-10, atol=1e-12)
        self._flow = replace(self.system, period=float(self.t_max))
        self._output = section_output(self._flow, self.normal, self.offset, self.direction, 1)

    @property
    def n_states(self) -> int:
        return self.system.n_states

    def _return(self, y: np.ndarray) -> tuple[np.ndarray | None, str]:
        tr = integrate(self._flow, np.asarray(y, dtype=float), self.solver, transient=0, periods=1, output=self._output)
        if tr.crossing_y.shape[0] < 1:
            return None, f"no return to the section within t_max = {self.t_max:g} ({tr.status})"
        return tr.crossing_y[0], "ok"

    def iterate(self, y: np.ndarray, t: float = 0.0, *, steps: int = 1, V: np.ndarray | None = None) -> MapStep:
        y = np.asarray(y, dtype=float)
        for i in range(steps):
            if V is not None:
                W = np.empty_like(V)
                h = self.eps * max(1.0, float(np.abs(y).max()))
                for j in range(V.shape[1]):
                    a, why_a = self._return(y + h * V[:, j])
                    b, why_b = self._return(y - h * V[:, j])
                    if a is None or b is None:
                        return MapStep(y, t + i, "no-return", why_a if a is None else why_b, V)
                    W[:, j] = (a - b) / (2 * h)
                V = W
            y_next, why = self._return(y)
            if y_next is None:
                return MapStep(y, t + i, "no-return", why, V)
            y = y_next
        return MapStep(y, t + steps, V=V)


def monodromy(step_map: Any, y: np.ndarray, t: float = 0.0, steps: int = 1) -> MapStep:
    """The map's Jacobian ``M`` over ``steps`` iterations at ``(t, y)``: ``MapStep.V`` is ``M`` (n x n)."""
    n = step_map.n_states
    return step_map.iterate(np.asarray(y, dtype=float), t, steps=steps, V=np.eye(n))
