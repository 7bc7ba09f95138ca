"""Flows and their maps: the one notion every estimator consumes.

A dynamical system is given once, as one of four objects, and every
estimator (:func:`~.orbits.find_orbit`, :func:`~.orbits.continue_branch`,
:func:`~.orbits.continue_curve`, :func:`~.lyapunov.max_lyapunov`,
:func:`~.section.poincare_section`, the basin mapper
:func:`~.basins.assign`) takes it:

* :class:`Flow`: ``dy/dt = f(t, y, p)``, from a plain Python function in
  numpy (compiled here with numba, exact tangents by the complex step:
  :func:`.tangent.system_from_function`) or a compiled
  :class:`~.system.System`. Autonomous (``period=None``: it has no period)
  or forced with period ``T``. :meth:`Flow.integrate` integrates it from
  ``t0`` to any ``t1``; :meth:`Flow.stroboscopic` and :meth:`Flow.section`
  give its maps.
* :class:`StroboscopicMap`: ``y(t) -> y(t + tau)``, ``tau`` the forcing
  period of a forced flow, or any interval (an autonomous flow's time-tau
  map); tangents from the variational equations integrated with the state
  (:func:`.tangent.tangent_system`, the system's events and the model's
  failure checks kept).
* :class:`SectionMap`: the Poincare (first-return) map of an autonomous flow
  through a hyperplane (the plane as the integrator's event, as
  :func:`.section.poincare_section`); tangents by central differences of
  whole returns (the return time varies with the start, so the tangent
  equations alone do not give its Jacobian).
* :class:`ExplicitMap`: ``y_next = g(y, p)`` written in numpy (compiled
  with numba); tangents from ``jac(y, p)`` or directional differences.

:func:`dynamical_system` is the one constructor behind the estimators'
keyword forms (``f, y0, p, period=, discrete=, jac=``).

Contract of the maps: :meth:`DiscreteMap.iterate` returns a
:class:`MapStep` with the new state and time, ``status`` (``"ok"`` or the
failure the integrator or the model reported, e.g. the rotor's
``"bearing-failure"``, or ``"blow-up"`` for a non-finite map value) and,
when tangents were asked for, ``V`` advanced (``V -> M V``, ``M`` the map's
Jacobian at ``y``: for a flow, the monodromy matrix of one iteration).
``step_time`` is the time one iteration covers (``tau``; 1 for an explicit
map; 1 for a section, whose return time is not fixed: exponents then come
per return). A map never raises for a failed iteration: the caller reads
``status``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike

from .errors import ParameterError
from .integrate import Solver, integrate
from .integrate.chunks import CHUNK_RHS, chunk_periods
from .integrate.output import Crossing, Output, Plane
from .integrate.solve import Trajectory
from .integrate.solvers import Auto, Dopri5
from .system import System
from .tangent import _check_function, system_from_function, tangent_parameters, tangent_system


def default_flow_solver() -> Solver:
    """Integration settings of a flow's runs and its stroboscopic map: ``auto`` at rtol 1e-8, atol 1e-10."""
    return Auto(rtol=1e-8, atol=1e-10)


def _positive_time(label: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) or not (
            math.isfinite(float(value)) and float(value) > 0):
        raise ParameterError(f"{label}: must be a finite number > 0, got {value!r}")
    return float(value)


class Flow:
    """The flow of ``dy/dt = f(t, y, p)``: autonomous (``period=None``) or forced with period ``period``.

    ``f``: a Python function ``f(t, y, p) -> dy/dt`` in numpy (compiled here
    with numba, once per process for each function: a second Flow of it
    compiles nothing; optional ``jac(t, y, p) -> J``, without it the
    Jacobian and tangents are exact by the complex step where ``f`` allows,
    else central differences, see :mod:`.tangent`), or a compiled
    :class:`~.system.System` (its ``jac``; ``p`` defaults to its
    parameters; its ``period`` field is only the compiled loop's sampling
    interval, so a Flow of it is forced only when ``period`` is given, as
    the keyword forms do: :func:`dynamical_system`). ``y0``: the initial state
    (required with a function: its size fixes the system; a System's
    starts may be given to each estimator instead).

    Raises ParameterError for a function of the wrong shape, a non-finite
    start, a period that is not a finite number > 0, or a ``jac`` given
    with a System. A Flow of a Python function pickles (to worker
    processes) as its function, parameters and start, and compiles again
    where it is unpickled; the function must then be importable (module
    level).
    """

    def __init__(self, f: Callable | System, y0: ArrayLike | None = None, p: ArrayLike | None = None, *,
                 period: float | None = None, jac: Callable | None = None, name: str = "user system") -> None:
        self.f, self.jac, self.name = f, jac, name
        if isinstance(f, System):
            if jac is not None:
                raise ParameterError("jac: a compiled System carries its own Jacobian; leave jac out")
            self.period = None if period is None else _positive_time("period", period)
            self.p = f.p if p is None else np.ascontiguousarray(np.atleast_1d(np.asarray(p, dtype=float)))
            self.system = f if p is None else replace(f, p=self.p)
            self.y0 = None if y0 is None else self.check_state(y0)
            return
        if not callable(f):
            raise ParameterError("f: give a function f(t, y, p), a compiled System, or (discrete=True) a map g(y, p)")
        if y0 is None:
            raise ParameterError("y0: a flow of a Python function needs its initial state (its size fixes the system)")
        self.period = None if period is None else _positive_time("period", period)
        # The compiled system's own period is only the compiled loop's sampling interval: every run sets it.
        self.system, self.y0 = system_from_function(f, y0, () if p is None else p, jac=jac,
                                                    period=1.0 if self.period is None else self.period, name=name)
        self.p = self.system.p

    def __repr__(self) -> str:
        kind = "autonomous" if self.period is None else f"period={self.period!r}"
        return f"Flow({self.name!r}, {self.n_states} states, {kind})"

    def __getstate__(self) -> dict:
        if isinstance(self.f, System):
            return dict(self.__dict__)
        return {"f": self.f, "y0": self.y0, "p": self.p, "period": self.period, "jac": self.jac, "name": self.name}

    def __setstate__(self, state: dict) -> None:
        if "system" in state:
            self.__dict__.update(state)
        else:
            self.__init__(state["f"], state["y0"], state["p"], period=state["period"], jac=state["jac"],
                          name=state["name"])

    @property
    def n_states(self) -> int:
        return self.system.n_states

    @property
    def autonomous(self) -> bool:
        return self.period is None

    def check_state(self, y: ArrayLike) -> np.ndarray:
        """``y`` as a C-contiguous float vector of this flow's size; ParameterError otherwise."""
        y = np.ascontiguousarray(np.asarray(y, dtype=float).ravel())
        if y.size != self.n_states:
            raise ParameterError(f"y0: {self.system.name} has {self.n_states} states, got {y.size}")
        if not np.all(np.isfinite(y)):
            raise ParameterError("y0: the initial state must be a non-empty array of finite numbers")
        return y

    def start(self, y0: ArrayLike | None = None) -> np.ndarray:
        """``y0`` checked, or the flow's own initial state; ParameterError when neither is given."""
        if y0 is not None:
            return self.check_state(y0)
        if self.y0 is None:
            raise ParameterError("y0: give the initial state (this flow has none of its own)")
        return self.y0.copy()

    def with_start(self, y0: ArrayLike | None = None, p: ArrayLike | None = None) -> Flow:
        """The same flow from another initial state and/or at other parameters (nothing is compiled again)."""
        other = object.__new__(Flow)
        other.__dict__.update(self.__dict__)
        if p is not None:
            other.p = np.ascontiguousarray(np.atleast_1d(np.asarray(p, dtype=float)))
            if other.p.size != self.p.size:
                raise ParameterError(f"p: {self.system.name} has {self.p.size} parameters, got {other.p.size}")
            other.system = replace(self.system, p=other.p)
        if y0 is not None:
            other.y0 = self.check_state(y0)
        return other

    def sampled(self, interval: float) -> System:
        """The compiled system sampled every ``interval`` time units (the compiled loop's period)."""
        return replace(self.system, period=float(interval))

    def integrate(self, t1: float, *, y0: ArrayLike | None = None, t0: float = 0.0, samples: int = 1,
                  solver: Solver | None = None, output: Output | None = None) -> Trajectory:
        """Integrate from ``(t0, y0)`` to ``t1`` (any time after ``t0``, not only whole periods).

        ``samples`` equally spaced states are kept (``Trajectory.samples``,
        at ``t0 + (t1 - t0) k / samples``, ``k = 1 ... samples``; the steps
        land on them exactly); ``output`` adds dense samples (per sampling
        interval), crossings and extremes (:class:`~.integrate.Output`).
        Default solver: ``auto`` at rtol 1e-8, atol 1e-10. Never raises for
        a numerical failure (the trajectory's ``status`` says it); raises
        ParameterError for ``t1 <= t0``, non-finite times or ``samples < 1``.
        """
        if not (math.isfinite(float(t0)) and math.isfinite(float(t1)) and float(t1) > float(t0)):
            raise ParameterError(f"t1: must be a finite time after t0 = {t0!r}, got {t1!r}")
        if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 1:
            raise ParameterError(f"samples: must be an integer >= 1, got {samples!r}")
        interval = (float(t1) - float(t0)) / int(samples)
        return integrate(self.sampled(interval), self.start(y0), solver or default_flow_solver(), transient=0,
                         periods=int(samples), t0=float(t0), output=output)

    def stroboscopic(self, interval: float | None = None, solver: Solver | None = None) -> StroboscopicMap:
        """The map ``y(t) -> y(t + interval)``; ``interval`` defaults to the forcing period (an autonomous flow has none: give it)."""
        return StroboscopicMap(self, interval=interval, solver=solver)

    def section(self, normal: ArrayLike, offset: float = 0.0, direction: int = 1, *, solver: Solver | None = None,
                t_max: float = 1e5, eps: float = 1e-6) -> SectionMap:
        """The first-return map through ``normal . y = offset`` (:class:`SectionMap`)."""
        return SectionMap(self, normal, offset, direction, solver=solver, t_max=t_max, eps=eps)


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
class StroboscopicMap:
    """``y(t) -> y(t + interval)`` of a :class:`Flow` (``steps`` intervals per call).

    ``interval`` defaults to the flow's forcing period; an autonomous flow
    has none, so there it must be given (the map is then the flow's
    time-``interval`` map). ``solver`` default ``auto`` at rtol 1e-8, atol
    1e-10. The tangent system is built once per number of columns of
    ``V``. ``iterate(..., p=...)`` evaluates the map at other parameters
    (continuation) without rebuilding anything. Raises ParameterError for
    an autonomous flow without ``interval`` or an interval that is not a
    finite number > 0.
    """

    flow: Flow
    interval: float | None = None
    solver: Solver | None = None
    _tangent: dict[int, System] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        if self.interval is None:
            if self.flow.period is None:
                raise ParameterError("interval: an autonomous flow has no period; give the map's time interval")
            self.interval = self.flow.period
        self.interval = _positive_time("interval", self.interval)
        self.solver = self.solver or default_flow_solver()
        self.system = self.flow.sampled(self.interval)

    @property
    def n_states(self) -> int:
        return self.system.n_states

    @property
    def step_time(self) -> float:
        return self.interval

    def iterate(self, y: np.ndarray, t: float = 0.0, *, steps: int = 1, V: np.ndarray | None = None,
                p: np.ndarray | None = None) -> MapStep:
        n, T = self.system.n_states, self.interval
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

    def renormalised(self, y: np.ndarray, t: float, V: np.ndarray, intervals: int, *,
                     chunk_rhs: int = CHUNK_RHS) -> TangentRun:
        """``intervals`` iterations with the tangent vectors ``V`` (n x k) re-orthonormalised after each, in compiled code.

        What :meth:`iterate` with ``V`` does once per interval, for many
        intervals per compiled call (the integrator's ``orthonormalise``):
        the vectors at each interval's end are kept *before* their QR
        (``TangentRun.samples``), then replaced by its ``Q`` (R's diagonal
        positive) and integrated on without restarting the step sequence.
        The calls are sized by counted evaluations (``chunk_rhs``, as
        :func:`~.integrate.chunks.integrate_in_chunks`), so Ctrl-C acts
        between them and a run gives the same result every time.
        """
        n, T = self.system.n_states, self.interval
        k = V.shape[1]
        if k not in self._tangent:
            self._tangent[k] = tangent_system(self.system, k)
        p = self.system.p
        pa = tangent_parameters(self.system, p) if self.system.tangent is not None else p
        system = replace(self._tangent[k], p=np.ascontiguousarray(pa))
        Y = np.concatenate([np.asarray(y, dtype=float), np.asarray(V, dtype=float).T.ravel()])
        samples = np.full((intervals, n * (k + 1)), np.nan)
        done, rhs = 0, 0
        while done < intervals:
            m = chunk_periods(done, rhs, intervals - done, chunk_rhs)
            tr = integrate(system, Y, self.solver, transient=0, periods=m, t0=t + done * T, orthonormalise=k)
            reached = m if tr.ok else int(np.all(np.isfinite(tr.samples), axis=1).cumprod().sum())
            samples[done:done + reached] = tr.samples[:reached]
            if not tr.ok:
                return TangentRun(samples[:done + reached], tr.status, _stopped(tr))
            done += m
            rhs += tr.n_rhs
            Y = tr.y_final
        return TangentRun(samples)


@dataclass
class TangentRun:
    """What :meth:`StroboscopicMap.renormalised` did: ``samples`` (one row per interval reached: the state, then
    the ``k`` vectors before their renormalisation), ``status`` and ``message`` (as :class:`MapStep`)."""

    samples: np.ndarray
    status: str = "ok"
    message: str | None = None

    @property
    def ok(self) -> bool:
        return self.status == "ok"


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

    def with_start(self, y0: ArrayLike | None = None, p: ArrayLike | None = None) -> ExplicitMap:
        """The same map from another initial state and/or at other parameters."""
        return ExplicitMap(self.g, self.y0 if y0 is None else y0, self.p if p is None else p, jac=self.jac)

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


@dataclass
class SectionMap:
    """First-return map of an autonomous :class:`Flow` through the plane ``normal . y = offset`` (crossing in ``direction``).

    The plane is one more event of the integrator, recorded
    (:func:`section_output`). ``iterate`` integrates to the next crossing
    within ``t_max`` time units; tangents by central differences of returns
    with relative step ``eps`` (the return time varies with the start, so
    the tangent equations alone do not give the map's Jacobian). The
    returned ``t`` counts returns (``step_time`` 1). Default solver: DOPRI5
    at rtol 1e-10, atol 1e-12 (the crossing is located to the integrator's
    local error). Raises ParameterError for a forced flow (its section is
    its stroboscopic map) and for a bad plane.
    """

    flow: Flow
    normal: ArrayLike
    offset: float = 0.0
    direction: int = 1
    solver: Solver | None = None
    t_max: float = 1e5
    eps: float = 1e-6
    step_time: float = field(init=False, default=1.0)

    def __post_init__(self) -> None:
        if not self.flow.autonomous:
            raise ParameterError("flow: a forced flow's section is its stroboscopic map (flow.stroboscopic())")
        self.t_max = _positive_time("t_max", self.t_max)
        self.solver = self.solver or Dopri5(rtol=1e-10, atol=1e-12)
        self._output = section_output(self.flow.system, self.normal, self.offset, self.direction, 1)

    @property
    def n_states(self) -> int:
        return self.flow.n_states

    def _return(self, y: np.ndarray) -> tuple[np.ndarray | None, str]:
        tr = self.flow.integrate(self.t_max, y0=y, solver=self.solver, output=self._output)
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


DynamicalSystem = Flow | StroboscopicMap | SectionMap | ExplicitMap


def dynamical_system(system: Any, y0: ArrayLike | None = None, p: ArrayLike | None = None, *,
                     period: float | None = None, discrete: bool = False, jac: Callable | None = None) -> DynamicalSystem:
    """The one constructor behind every estimator's keyword form: a :class:`Flow` or a map.

    ``system``: a :class:`Flow` or a map (returned as is, or from the start
    ``y0`` and at the parameters ``p`` when given), a compiled
    :class:`~.system.System` (a Flow forced over the system's own period,
    with its parameters unless ``p`` is given), a function ``f(t, y, p)`` (a Flow, autonomous
    unless ``period`` names its forcing period; optional
    ``jac(t, y, p)``), or with ``discrete=True`` a map ``g(y, p)`` (an
    :class:`ExplicitMap`; optional ``jac(y, p)``). Raises ParameterError
    for a combination that does not fit (a period or ``jac`` given with an
    object that carries its own, ``discrete`` with a flow, a period with a
    map) and for unusable input (shapes, a non-finite start).
    """
    if isinstance(system, (Flow, StroboscopicMap, SectionMap, ExplicitMap)):
        if period is not None or jac is not None:
            raise ParameterError(f"period, jac: a {type(system).__name__} carries its own; leave them out")
        if discrete and not isinstance(system, ExplicitMap):
            raise ParameterError(f"discrete: a {type(system).__name__} is given as it is; leave discrete out")
        if y0 is None and p is None:
            return system
        if isinstance(system, (Flow, ExplicitMap)):
            return system.with_start(y0, p)
        if p is not None:
            raise ParameterError(f"p: a {type(system).__name__}'s parameters are its flow's; give the Flow at p")
        return system
    if isinstance(system, System):
        if discrete:
            raise ParameterError("discrete: a compiled System is a flow; give a Python map g(y, p) for discrete=True")
        if period is not None and not math.isclose(float(period), system.period):
            raise ParameterError(f"period: the System's own period is {system.period!r}; leave period out")
        return Flow(system, y0, p, period=system.period)
    if not callable(system):
        raise ParameterError("system: give a Flow, a map, a compiled System, a function f(t, y, p) or a map g(y, p)")
    if y0 is None:
        raise ParameterError("y0: give the initial state")
    if discrete:
        if period is not None:
            raise ParameterError("period: a map has no forcing period; give either period=T (flow) or discrete=True")
        return ExplicitMap(system, y0, () if p is None else p, jac=jac)
    return Flow(system, y0, p, period=period, jac=jac)
