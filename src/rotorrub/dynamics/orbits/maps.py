"""The n-fold period map of a forced flow or a discrete map, with its Jacobian (the monodromy matrix).

A :class:`ShootingMap` evaluates ``P(y, p)`` (the state after ``n`` forcing
periods of a flow, or after ``n`` iterations of a map) and, on request,
``M = dP/dy``:

* **Flows**: the state is integrated together with one tangent vector per
  state (:func:`rotorrub.dynamics.tangent.tangent_system`, started at the
  identity) by the package's compiled integrator, so ``M`` comes from the
  variational equations of the same trajectory (no finite differences of
  whole trajectories). Steps end on the system's event surface (the rotor's
  contact r = h) as in every other run; a right-hand side that is continuous
  across it needs no saltation matrix, so ``M`` is exact up to the
  integration tolerance. The monitor's accumulators over the ``n`` periods
  come back with it (for the rotor: the orbit's largest |disk - stator| / h).
* **Maps**: ``g(y, p)`` is evaluated in Python (a handful of calls per
  Newton step, so nothing is compiled); the Jacobian is the product of
  ``jac(y, p)`` along the iterates, or of central differences of ``g``
  (step ``1e-6 max(1, |y|)``, relative error ~1e-10) without ``jac``.

States listed in ``frozen`` are held at their values and left out of ``M``
(a coordinate whose derivative is identically zero, such as the rotor's
pinned journal, would otherwise give a spurious multiplier 1).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ParameterError
from ..integrate import Solver, integrate
from ..integrate.solvers import Auto
from ..maps import ExplicitMap, Flow, StroboscopicMap, dynamical_system
from ..system import System
from ..tangent import tangent_system
from .kernels import direct, parameters, sensitivity_system


MAX_STEPS_PER_PERIOD = 20_000  # trial steps per forcing period before a shooting run gives up


def default_solver() -> Solver:
    """Integration settings of the shooting runs: ``auto`` at rtol 1e-9, atol 1e-11.

    Tighter than a plain simulation because Newton's method converges only
    as far as the map is reproducible, and the multipliers come from the
    same run.
    """
    return Auto(rtol=1e-9, atol=1e-11)


@dataclass
class Evaluation:
    """One evaluation of the period map at ``(y, p)``.

    ``value``: P(y) on the free states; ``monodromy``: dP/dy on the free
    states (None when not asked for or failed); ``acc``: the monitor's
    accumulators over the ``n`` periods (flows; None for maps); ``status``:
    ``"ok"`` or the integrator's / map's failure (``bearing-failure``,
    ``blow-up``, ...) with ``message``; ``dp``: the parameter column
    ``dP/dp . d`` from the same run (:mod:`.kernels`), or None.
    """

    value: np.ndarray
    monodromy: np.ndarray | None
    acc: np.ndarray | None
    status: str = "ok"
    message: str | None = None
    dp: np.ndarray | None = None  # dP/dp . d on the free states, when asked for with a direction d and available

    @property
    def ok(self) -> bool:
        return self.status == "ok"


class ShootingMap:
    """``y -> P^n(y, p)`` of a forced :class:`~rotorrub.dynamics.maps.Flow` (over its period) or a Python map ``g``.

    Build it with :func:`make_map`. ``full(y_free)`` expands free states to
    the full state vector; ``trajectories`` counts the trajectory-equivalents
    spent (a run with tangent vectors counts as one, see ``tangent_runs``).
    """

    def __init__(self, *, flow: Flow | None = None, g: Callable | None = None, jac: Callable | None = None,
                 n: int = 1, solver: Solver | None = None, frozen: Sequence[int] = (), y_full: np.ndarray) -> None:
        if n < 1:
            raise ValueError(f"n: the period multiple must be an integer >= 1, got {n!r}")
        self.flow = flow
        self.g = g
        self.jac = jac
        self.n = int(n)
        self.solver = solver or default_solver()
        if hasattr(self.solver, "max_steps") and dataclasses.is_dataclass(self.solver):
            # A Newton trial far from any orbit can be very stiff; a capped run fails fast
            # (status max-steps, which the damped Newton treats as a failed trial) instead.
            self.solver = replace(self.solver, max_steps=min(int(self.solver.max_steps), MAX_STEPS_PER_PERIOD * self.n))
        self.y_full = np.array(y_full, dtype=float)
        size = self.y_full.size
        frozen = sorted({int(i) for i in frozen})
        if any(not 0 <= i < size for i in frozen):
            raise ValueError(f"frozen: state indices must lie in 0..{size - 1}, got {frozen}")
        self.free = np.array([i for i in range(size) if i not in frozen], dtype=int)
        self.state_runs = 0
        self.tangent_runs = 0
        # The iteration itself is the generic stroboscopic map's (rotorrub.dynamics.maps); its tangent
        # system is compiled once per map (closures of user systems cost a compilation each) and shared by with_n.
        self._period = _stroboscopic(flow, self.solver, {}) if flow is not None else None
        self._sensitivity: System | None | bool = False  # built on first use (False: not yet tried)

    @property
    def system(self):
        """The compiled system sampled once per forcing period (None for a map)."""
        return None if self._period is None else self.flow.sampled(self._period.interval)

    @property
    def discrete(self) -> bool:
        return self.flow is None

    @property
    def size(self) -> int:
        return int(self.free.size)

    def with_n(self, n: int) -> ShootingMap:
        """The same map iterated ``n`` times (shares the compiled tangent system)."""
        other = object.__new__(ShootingMap)
        other.__dict__.update(self.__dict__)
        other.n = int(n)
        if hasattr(self.solver, "max_steps") and dataclasses.is_dataclass(self.solver):
            other.solver = replace(self.solver, max_steps=MAX_STEPS_PER_PERIOD * other.n)
        if self._period is not None:
            other._period = _stroboscopic(self.flow, other.solver, self._period._tangent)
        other.state_runs = 0
        other.tangent_runs = 0
        return other

    def refined(self, rtol: float, atol: float) -> ShootingMap:
        """The same map integrated at ``rtol``/``atol`` or tighter (the solver's own when tighter; a map: itself).

        Used to locate bifurcations: the located value is as accurate as the
        period map and its monodromy, so the trial points of a location are
        integrated tighter than the branch.
        """
        if self._period is None or not dataclasses.is_dataclass(self.solver):
            return self
        fields = {f.name for f in dataclasses.fields(self.solver)}
        if not {"rtol", "atol"} <= fields:
            return self
        solver = replace(self.solver, rtol=min(float(self.solver.rtol), rtol), atol=min(float(self.solver.atol), atol))
        if solver == self.solver:
            return self
        other = object.__new__(ShootingMap)
        other.__dict__.update(self.__dict__)
        other.solver = solver
        other._period = _stroboscopic(self.flow, solver, self._period._tangent)
        other.state_runs = 0
        other.tangent_runs = 0
        return other

    def full(self, y: np.ndarray) -> np.ndarray:
        out = self.y_full.copy()
        out[self.free] = y
        return out

    @property
    def has_sensitivity(self) -> bool:
        """Whether a direction ``d`` given to a call gets its exact parameter column ``dP/dp . d`` (:mod:`.kernels`)."""
        return self._sensitivity_system() is not None

    def _sensitivity_system(self) -> System | None:
        if self._sensitivity is False:
            flow = self.flow
            plain = flow is not None and not isinstance(flow.f, System) and flow.jac is None
            self._sensitivity = sensitivity_system(flow.f, self.system) if plain else None
        return self._sensitivity

    def __call__(self, y: np.ndarray, p: np.ndarray, monodromy: bool = True,
                 direction: np.ndarray | None = None) -> Evaluation:
        """P^n at the free states ``y`` and parameters ``p``; with ``monodromy`` also dP/dy.

        With ``monodromy`` and a parameter ``direction`` d, also ``dP/dp . d``
        (``Evaluation.dp``) from the same run where :attr:`has_sensitivity`.
        """
        y_all = self.full(np.asarray(y, dtype=float))
        if self.discrete:
            return self._map(y_all, p, monodromy)
        p = np.asarray(p, dtype=float)
        if monodromy and direction is not None and self._sensitivity_system() is not None:
            return self._flow_sensitivity(y_all, p, np.asarray(direction, dtype=float))
        return self._flow(y_all, p, monodromy)

    def _flow_sensitivity(self, y_all: np.ndarray, p: np.ndarray, d: np.ndarray) -> Evaluation:
        """One run for P^n, its monodromy and its parameter column (the kernels of :mod:`.kernels`)."""
        self.tangent_runs += 1
        system = self._sensitivity
        n = y_all.size
        Y = np.concatenate([y_all, np.eye(n).ravel(), np.zeros(n)])
        tr = integrate(replace(system, p=parameters(p, d, n)), Y, self.solver,
                       transient=0, periods=self.n)
        if not tr.ok:
            at = tr.t_fail if tr.t_fail is not None else tr.t_end
            return Evaluation(tr.y_final[:n][self.free], None, None, tr.status,
                              f"the integration stopped with {tr.status} at t = {at:.6g}")
        cols = tr.y_final[n:].reshape(n + 1, n)  # row j: column j of [M | dP/dp d]
        M = cols[:n].T[np.ix_(self.free, self.free)].copy()
        return Evaluation(tr.y_final[:n][self.free].copy(), M, tr.acc.copy(), dp=cols[n][self.free].copy())

    def _flow(self, y_all: np.ndarray, p: np.ndarray, monodromy: bool) -> Evaluation:
        if monodromy:
            self.tangent_runs += 1
            k = y_all.size
            if k not in self._period._tangent:  # built from the plain system (its kernels are cached per rhs)
                self._period._tangent[k] = direct(tangent_system(self.system, k))
            step = self._period.iterate(y_all, steps=self.n, V=np.eye(y_all.size), p=p)  # column j: the image of e_j
        else:
            self.state_runs += 1
            step = self._period.iterate(y_all, steps=self.n, p=p)
        if not step.ok:
            return Evaluation(step.y[self.free], None, step.acc, step.status, step.message)
        M = step.V[np.ix_(self.free, self.free)].copy() if monodromy else None
        return Evaluation(step.y[self.free].copy(), M, step.acc)

    def _map(self, y_all: np.ndarray, p: np.ndarray, monodromy: bool) -> Evaluation:
        size = y_all.size
        M = np.eye(size)
        y = y_all
        self.state_runs += 1
        with np.errstate(all="ignore"):
            for _ in range(self.n):
                if monodromy:
                    M = self._map_jac(y, p) @ M
                y = np.asarray(self.g(y, p), dtype=float).ravel()
                if y.shape != (size,) or not np.all(np.isfinite(y)):
                    return Evaluation(np.full(self.size, np.nan), None, None, "blow-up",
                                      "the map's iterate left the finite numbers")
        if monodromy and not np.all(np.isfinite(M)):
            return Evaluation(y[self.free], None, None, "blow-up", "the map's Jacobian is not finite")
        return Evaluation(y[self.free].copy(), M[np.ix_(self.free, self.free)].copy() if monodromy else None, None)

    def _map_jac(self, y: np.ndarray, p: np.ndarray) -> np.ndarray:
        if self.jac is not None:
            return np.asarray(self.jac(y, p), dtype=float).reshape(y.size, y.size)
        J = np.empty((y.size, y.size))
        for j in range(y.size):
            e = 1e-6 * max(1.0, abs(y[j]))
            d = np.zeros(y.size)
            d[j] = e
            J[:, j] = (np.asarray(self.g(y + d, p), dtype=float) - np.asarray(self.g(y - d, p), dtype=float)) / (2 * e)
        return J


def _stroboscopic(flow: Flow, solver: Solver, tangent: dict) -> StroboscopicMap:
    """The flow's period map for the shooting runs: its compiled functions handed over by address (:func:`.kernels.direct`)."""
    smap = StroboscopicMap(flow, solver=solver, _tangent=tangent)
    smap.system = direct(smap.system)
    return smap


def make_map(system, y0: ArrayLike | None, p: ArrayLike | None, *, period: float | None = None, discrete: bool = False,
             n: int = 1, jac: Callable | None = None, solver: Solver | None = None,
             frozen: Sequence[int] = ()) -> tuple[ShootingMap, np.ndarray, np.ndarray]:
    """The n-fold period map of a forced flow or a map, given as :func:`~rotorrub.dynamics.maps.dynamical_system` takes it.

    ``system``: a forced :class:`~rotorrub.dynamics.maps.Flow`, an
    :class:`~rotorrub.dynamics.maps.ExplicitMap`, a compiled System, a flow
    ``f(t, y, p)`` with ``period=T`` or a map ``g(y, p)`` with
    ``discrete=True``. ``y0`` and ``p`` default to the object's own. Returns
    ``(map, y0, p)`` as float arrays. A Python flow is compiled once per
    process (:func:`~rotorrub.dynamics.tangent.system_from_function` keeps
    it per function), with exact tangents by default. Raises
    ParameterError (a ValueError) for unusable input.
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ParameterError(f"n: the period multiple must be an integer >= 1, got {n!r}")
    obj = dynamical_system(system, y0, p, period=period, discrete=discrete, jac=jac)
    if isinstance(obj, ExplicitMap):
        # Evaluated in Python (a handful of calls per Newton step): nothing to compile.
        return ShootingMap(g=obj.g, jac=obj.jac, n=n, frozen=frozen, y_full=obj.y0), obj.y0.copy(), obj.p.copy()
    if not isinstance(obj, Flow):
        raise ParameterError(f"system: periodic orbits are found on a forced Flow or a map, not a {type(obj).__name__}")
    if obj.period is None:
        raise ParameterError("period: a forced flow needs its forcing period T > 0 (period=T), or discrete=True for a map; "
                             "an autonomous flow's cycles: find_limit_cycle")
    y = obj.start()
    return ShootingMap(flow=obj, n=n, solver=solver, frozen=frozen, y_full=y), y, obj.p.copy()
