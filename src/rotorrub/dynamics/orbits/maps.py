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
from ..integrate import Solver
from ..integrate.solvers import Auto
from ..maps import ExplicitMap, Flow, StroboscopicMap, dynamical_system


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
    ``blow-up``, ...) with ``message``.
    """

    value: np.ndarray
    monodromy: np.ndarray | None
    acc: np.ndarray | None
    status: str = "ok"
    message: str | None = None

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
        self._period = StroboscopicMap(flow, solver=self.solver) if flow is not None else None

    @property
    def system(self):
        """The compiled system sampled once per forcing period (None for a map)."""
        return None if self._period is None else self._period.system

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
            other._period = StroboscopicMap(self.flow, solver=other.solver, _tangent=self._period._tangent)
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
        other._period = StroboscopicMap(self.flow, solver=solver, _tangent=self._period._tangent)
        other.state_runs = 0
        other.tangent_runs = 0
        return other

    def full(self, y: np.ndarray) -> np.ndarray:
        out = self.y_full.copy()
        out[self.free] = y
        return out

    def __call__(self, y: np.ndarray, p: np.ndarray, monodromy: bool = True) -> Evaluation:
        """P^n at the free states ``y`` and parameters ``p``; with ``monodromy`` also dP/dy."""
        y_all = self.full(np.asarray(y, dtype=float))
        if self.discrete:
            return self._map(y_all, p, monodromy)
        return self._flow(y_all, np.asarray(p, dtype=float), monodromy)

    def _flow(self, y_all: np.ndarray, p: np.ndarray, monodromy: bool) -> Evaluation:
        if monodromy:
            self.tangent_runs += 1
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
