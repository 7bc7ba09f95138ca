"""Lyapunov exponents of any system: tangent equations (with QR) and Benettin's two trajectories.

Works on every flow (:class:`~.maps.Flow`: a Python function compiled here,
or a compiled :class:`~rotorrub.dynamics.system.System` such as the rotor;
autonomous ones need no period: their time-``interval`` map is iterated) and
on every map of :mod:`.maps`. The numerical contract:

* **Flows, tangent method** (default). After ``t_transient`` time units the
  state is integrated together with ``k`` tangent vectors
  (:func:`.tangent.tangent_system`) by the package's integrator, and every
  ``interval`` time units the vectors are re-orthonormalised (Gram-Schmidt,
  i.e. QR; for ``k = 1`` a plain renormalisation). The log of the growth
  of vector ``j`` over interval ``m``, divided by ``interval``, is the local
  rate ``r_mj``; the exponents are the means of ``r_mj`` over all ``M``
  intervals, so ``M * interval`` is the measuring time (``t_total``).
* **Flows, Benettin**: a second trajectory starts ``d0`` away along a fixed
  direction and is pulled back to distance ``d0`` every interval; the local
  rate is ``log(d / d0) / interval``. Only the largest exponent.
* **Maps** ``y_next = g(y, p)``: the same with one iteration per interval;
  the tangent map is ``jac(y, p)`` or a directional difference.
* **Uncertainty**: the local rates are correlated over a few intervals, so
  the standard error is taken by batch means: the ``M`` rates of the largest
  exponent are cut into 10 consecutive batches, and ``uncertainty`` is the
  standard deviation of the 10 batch means divided by ``sqrt(10)``, in the
  units of the exponent. ``running`` holds the running mean after each
  interval (the curve of the paper's Figs 12-13).

Units: per unit of the system's time (for the rotor, per unit tau; use
:func:`rotor_lyapunov` for per revolution and per second).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .errors import ParameterError
from .integrate import Solver
from .maps import DiscreteMap, ExplicitMap, Flow, StroboscopicMap, dynamical_system
from .numbers import finite_or_none
from .system import System

N_BATCHES = 10


@dataclass
class LyapunovResult:
    """Exponent estimate with its uncertainty and history (units: per unit time of the system)."""

    mle: float
    uncertainty: float
    exponents: np.ndarray  # (k,) largest first (tangent method); (1,) for Benettin
    running: np.ndarray  # running mean of the largest exponent after each interval
    times: np.ndarray  # measuring time at each interval end
    interval: float
    estimator: str  # "tangent" or "benettin"
    status: str = "ok"
    message: str | None = None
    samples: np.ndarray | None = None  # state at each interval end (the stroboscopic samples), flows only

    def summary(self) -> dict:
        return {
            "mle": finite_or_none(self.mle),
            "uncertainty": finite_or_none(self.uncertainty),
            "exponents": [finite_or_none(v) for v in self.exponents],
            "measuring_time": finite_or_none(self.times[-1]) if self.times.size else 0.0,
            "interval": self.interval,
            "estimator": self.estimator,
            "status": self.status,
        }


def batch_standard_error(rates: np.ndarray, batches: int = N_BATCHES) -> float:
    """Standard error of the mean of correlated ``rates`` by batch means."""
    rates = np.asarray(rates, dtype=float)
    if rates.size < 2 * batches:
        return math.nan
    usable = rates[: rates.size - rates.size % batches].reshape(batches, -1).mean(axis=1)
    return float(usable.std(ddof=1) / math.sqrt(batches))


def _finish(rates: np.ndarray, interval: float, estimator: str, status: str = "ok", message: str | None = None) -> LyapunovResult:
    """``rates``: (M, k) local rates."""
    rates = np.atleast_2d(rates)
    m = rates.shape[0]
    if m == 0:
        nan = np.full(max(rates.shape[1], 1), math.nan)
        return LyapunovResult(math.nan, math.nan, nan, np.array([]), np.array([]), interval, estimator, status, message)
    exps = rates.mean(axis=0)
    running = np.cumsum(rates[:, 0]) / np.arange(1, m + 1)
    return LyapunovResult(
        mle=float(exps[0]),
        uncertainty=batch_standard_error(rates[:, 0]),
        exponents=exps,
        running=running,
        times=interval * np.arange(1, m + 1),
        interval=interval,
        estimator=estimator,
        status=status,
        message=message,
    )


def _intervals(t_total: float, interval: float) -> int:
    m = int(round(t_total / interval))
    if m < 1:
        raise ParameterError(f"t_total: {t_total!r} is shorter than one renormalisation interval ({interval!r})")
    return m


def map_lyapunov(
    step_map: DiscreteMap,
    y0: np.ndarray,
    *,
    intervals: int,
    transient_intervals: int = 0,
    k: int = 1,
    estimator: str = "tangent",
    t0: float = 0.0,
    d0: float = 1e-8,
    seed: int = 1,
) -> LyapunovResult:
    """Exponents of any :class:`~.maps.DiscreteMap`, renormalising after every iteration.

    ``transient_intervals`` iterations first (state only); then
    ``intervals`` iterations are measured: with ``estimator="tangent"`` ``k``
    tangent vectors advance with the state and are re-orthonormalised (QR)
    after each; with ``"benettin"`` a second state ``d0`` away is pulled
    back to ``d0`` after each. Rates are per unit of ``step_map.step_time``.
    A failed iteration (the map's ``status``, e.g. the rotor's bearing
    failure) ends the run with the intervals done so far and that status.
    """
    n = step_map.n_states
    y = np.array(y0, dtype=float)
    T = step_map.step_time
    t = float(t0)
    if transient_intervals > 0:
        step = step_map.iterate(y, t, steps=transient_intervals)
        if not step.ok:
            return _finish(np.empty((0, k)), T, estimator, step.status, f"failed in the transient: {step.message}")
        y, t = step.y, step.t
    rng = np.random.default_rng(seed)
    if estimator == "tangent":
        if not 1 <= k <= n:
            raise ParameterError(f"k: the number of exponents must lie in 1..{n}, got {k}")
        q, _ = np.linalg.qr(rng.standard_normal((n, k)))
        if isinstance(step_map, StroboscopicMap):
            return _stroboscopic_tangent(step_map, y, t, q, intervals)
        rates = np.empty((intervals, k))
        samples = np.full((intervals, n), np.nan)
        for m in range(intervals):
            step = step_map.iterate(y, t, V=q)
            if not step.ok:
                return _finish(rates[:m], T, estimator, step.status, step.message)
            y, t = step.y, step.t
            samples[m] = y
            q, r = np.linalg.qr(step.V)
            diag = np.diag(r)
            q = q * np.sign(diag)  # keep the orientation: only the growth matters
            rates[m] = np.log(np.abs(diag)) / T
        order = np.argsort(-rates.mean(axis=0))
        out = _finish(rates[:, order], T, estimator)
        out.samples = samples
        return out
    if estimator == "benettin":
        direction = rng.standard_normal(n)
        direction /= np.linalg.norm(direction)
        z = y + d0 * direction
        rates = np.empty((intervals, 1))
        for m in range(intervals):
            a = step_map.iterate(y, t)
            b = step_map.iterate(z, t)
            if not (a.ok and b.ok):
                bad = a if not a.ok else b
                return _finish(rates[:m], T, estimator, bad.status, bad.message)
            y, t = a.y, a.t
            diff = b.y - y
            dist = float(np.linalg.norm(diff))
            if not math.isfinite(dist):
                return _finish(rates[:m], T, estimator, "blow-up", f"the two states diverged at iteration {m}")
            if not dist > 0.0:
                diff, dist = direction * d0, d0
            rates[m, 0] = math.log(dist / d0) / T
            z = y + diff * (d0 / dist)
        return _finish(rates, T, estimator)
    raise ParameterError(f"estimator: must be 'tangent' or 'benettin', got {estimator!r}")


def _stroboscopic_tangent(step_map: StroboscopicMap, y: np.ndarray, t: float, q: np.ndarray,
                          intervals: int) -> LyapunovResult:
    """The tangent method on a flow's map with the renormalisation in compiled code (:meth:`~.maps.StroboscopicMap.renormalised`).

    Same estimate as the per-interval loop of :func:`map_lyapunov`: the
    rates are ``log |R_jj| / interval`` of the QR of the vectors sampled at
    each interval's end (each interval starts from orthonormal vectors).
    """
    n, k, T = step_map.n_states, q.shape[1], step_map.step_time
    run = step_map.renormalised(y, t, q, intervals)
    rates = growth_rates(run.samples[:, n:], n, k) / T
    if not run.ok:
        return _finish(rates, T, "tangent", run.status, run.message)
    order = np.argsort(-rates.mean(axis=0))
    out = _finish(rates[:, order], T, "tangent")
    out.samples = run.samples[:, :n].copy()
    return out


def growth_rates(vectors: np.ndarray, n: int, k: int) -> np.ndarray:
    """``log |R_jj|`` of each row's ``k`` vectors of size ``n`` (rows of ``vectors``: ``v_1, ..., v_k``), shape (rows, k).

    The growth of each direction over an interval that started from
    orthonormal vectors: for ``k = 1`` the log of the norm.
    """
    if vectors.shape[0] == 0:
        return np.empty((0, k))
    if k == 1:
        return np.log(np.linalg.norm(vectors, axis=1))[:, None]
    stacked = vectors.reshape(-1, k, n).transpose(0, 2, 1)  # (rows, n, k): the vectors as columns
    r = np.linalg.qr(stacked, mode="r")
    return np.log(np.abs(np.diagonal(r, axis1=1, axis2=2)))


def lyapunov_system(
    system: System,
    y0: np.ndarray,
    *,
    intervals: int,
    transient_intervals: int = 0,
    k: int = 1,
    estimator: str = "tangent",
    solver: Solver | None = None,
    d0: float = 1e-8,
    seed: int = 1,
) -> LyapunovResult:
    """Exponents of a compiled system, renormalising every ``system.period``: :func:`map_lyapunov` of its :class:`~.maps.StroboscopicMap`.

    ``transient_intervals`` periods are integrated first (state only);
    then ``intervals`` periods are measured. A failure (e.g. the rotor's
    bearing failure) ends the run with the intervals done so far and the
    status in the result. Solver default: ``auto`` at rtol 1e-8, atol 1e-10.
    """
    return map_lyapunov(Flow(system).stroboscopic(system.period, solver), y0, intervals=intervals, transient_intervals=transient_intervals,
                        k=k, estimator=estimator, d0=d0, seed=seed)


def max_lyapunov(
    system: Flow | DiscreteMap | System | Callable,
    y0: ArrayLike | None = None,
    p: ArrayLike | None = None,
    t_total: float = 1000.0,
    *,
    t_transient: float = 0.0,
    jac: Callable | None = None,
    interval: float = 1.0,
    discrete: bool = False,
    n_exponents: int = 1,
    estimator: str = "tangent",
    solver: Solver | None = None,
    d0: float = 1e-8,
    seed: int = 1,
) -> LyapunovResult:
    """Largest Lyapunov exponent (``.mle``, per unit time of the system) of any flow or map.

    >>> def lorenz(t, y, p):
    ...     return np.array([p[0] * (y[1] - y[0]), y[0] * (p[1] - y[2]) - y[1], y[0] * y[1] - p[2] * y[2]])
    >>> max_lyapunov(lorenz, [1.0, 1.0, 1.0], [10.0, 28.0, 8 / 3], 2000.0, t_transient=50.0).mle  # ~0.91

    ``system``: a :class:`~.maps.Flow` (autonomous or forced; ``y0`` and
    ``p`` default to its own), a map (:class:`~.maps.StroboscopicMap`,
    :class:`~.maps.SectionMap`, :class:`~.maps.ExplicitMap`), or their
    keyword form (:func:`~.maps.dynamical_system`): ``f(t, y, p) -> dy/dt``
    (numba-compilable Python using numpy arrays; it is compiled here, once
    per process for each function), or with ``discrete=True`` a map
    ``f(y, p) -> y_next``; a compiled System.
    ``jac(t, y, p)`` (maps: ``jac(y, p)``) returns the Jacobian; without it
    a flow's tangent vectors are exact by the complex step, or central
    differences where ``f`` is not analytic in ``y``
    (:mod:`.tangent`), and a map's use directional differences.
    ``t_transient`` (the time discarded first) and ``t_total`` (the
    measuring time after it) are in the time units of the system (maps: in
    units of the map's ``step_time``: iterations, returns, or the
    stroboscopic interval's time). A flow's vectors are renormalised every
    ``interval`` time units (its time-``interval`` map; no period is
    needed); a map's after every iteration (``interval`` is not used).
    ``d0`` is the initial separation of the two trajectories of
    ``benettin``, in the units of ``y``; ``seed`` seeds the random initial
    tangent directions. ``n_exponents > 1`` gives the leading spectrum
    (``.exponents``, QR). ``estimator="benettin"`` uses two nearby
    trajectories instead. Integration: ``solver`` (default ``auto`` at rtol
    1e-8, atol 1e-10; a map given as an object keeps its own). See the
    module docstring for the uncertainty.
    Raises ParameterError for a function of the wrong shape, a non-finite
    start, a non-finite or non-positive ``t_total`` or ``interval``, a
    negative ``t_transient``, ``t_total`` shorter than one ``interval``, or a
    bad ``n_exponents`` or ``estimator``.
    """
    for label, v in (("t_total", t_total), ("t_transient", t_transient), ("interval", interval)):
        if not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ParameterError(f"{label}: must be a finite number, got {v!r}")
    if t_total <= 0 or interval <= 0 or t_transient < 0:
        raise ParameterError("t_total and interval must be > 0 and t_transient >= 0")
    obj = dynamical_system(system, y0, p, discrete=discrete, jac=jac)
    if isinstance(obj, ExplicitMap):
        return _map_lyapunov(obj, int(round(t_total)), int(round(t_transient)), n_exponents, estimator, d0, seed)
    if isinstance(obj, Flow):
        step_map, start = obj.stroboscopic(interval, solver), obj.start()
    else:
        step_map, start = obj, obj.flow.start(y0)
    step = step_map.step_time
    return map_lyapunov(step_map, start, intervals=_intervals(t_total, step), transient_intervals=int(round(t_transient / step)),
                        k=_exponent_count(n_exponents, step_map.n_states), estimator=estimator, d0=d0, seed=seed)


def _exponent_count(k: int, n: int) -> int:
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 1 <= k <= n:
        raise ParameterError(f"n_exponents: must lie in 1..{n}, got {k!r}")
    return int(k)


def _map_lyapunov(step_map: ExplicitMap, n_iter: int, transient_intervals: int, k: int, estimator: str, d0: float,
                  seed: int) -> LyapunovResult:
    if n_iter < 1:
        raise ParameterError("t_total: give at least one iteration")
    return map_lyapunov(step_map, step_map.y0, intervals=n_iter, transient_intervals=transient_intervals,
                        k=_exponent_count(k, step_map.n_states), estimator=estimator, d0=d0, seed=seed)
