"""Periodic orbits by shooting: Newton's method on the n-fold period map, Floquet multipliers.

Numerical contract of :func:`find_orbit`:

* Unknown: the state ``y`` at ``t = 0`` (mod the forcing period) of a
  period-``n`` orbit, i.e. a zero of ``F(y) = P^n(y) - y``.
* Newton step ``(M - I) dy = -F(y)`` with the monodromy ``M = dP^n/dy``
  from the tangent equations of the same run (:mod:`.maps`). **Damped**:
  the step is first shortened to at most ``max(1, max|y|)`` (a trust
  bound in the state's own units), then halved (at most 8 times) until ``|F|`` drops by the Armijo
  factor ``1 - 1e-4 lambda``; a trial that fails physically (the rotor's
  bearing failure, a blow-up) is halved the same way.
* **Converged** when ``residual = max|F(y)| <= tol * max(1, max|y|)``
  (``tol`` default 1e-8, dimensionless like ``y``). Else the status is
  ``not-converged`` (with the residual reached), or the model's failure at
  the start point (``bearing-failure``, ``blow-up``, ...).
* **Multipliers**: the eigenvalues of ``M`` at the converged state, largest
  modulus first, with their eigenvectors (columns); the orbit is stable
  when every ``|mu| < 1``. Their accuracy is that of the tangent run
  (``rtol`` of the solver, default 1e-9). At a grazing point (the orbit
  touching a kink of the right-hand side, such as the rotor's contact
  r = h) the force stays continuous, so ``M`` stays continuous through it,
  but its derivative with the parameter does not: multipliers turn a corner
  there instead of crossing smoothly.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from ..integrate import Solver
from ..maps import ExplicitMap, Flow
from ..system import System
from .maps import Evaluation, ShootingMap, make_map

ARMIJO = 1e-4
MAX_HALVINGS = 8


@dataclass
class Orbit:
    """A period-n orbit (or the last Newton iterate when ``status != "ok"``).

    ``state``: the full state at t = 0 (mod n periods); ``multipliers``:
    complex Floquet multipliers of the free states, largest modulus first;
    ``eigenvectors``: their columns (free states); ``residual``:
    ``max|P^n(y) - y|``; ``acc``: the system monitor's accumulators over the
    orbit (flows); ``iterations`` Newton steps; ``trajectories`` runs
    spent (state-only and with tangent vectors: see ``tangent_runs``).
    """

    state: np.ndarray
    multipliers: np.ndarray
    eigenvectors: np.ndarray
    residual: float
    status: str
    n: int
    p: np.ndarray
    iterations: int = 0
    message: str | None = None
    acc: np.ndarray | None = None
    monodromy: np.ndarray | None = None
    tangent_runs: int = 0
    state_runs: int = 0
    free: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def stable(self) -> bool:
        """Every multiplier strictly inside the unit circle (False if not converged)."""
        return self.ok and self.multipliers.size > 0 and bool(np.max(np.abs(self.multipliers)) < 1.0)

    @property
    def max_abs(self) -> float:
        return float(np.max(np.abs(self.multipliers))) if self.multipliers.size else math.nan


def spectrum(M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues (largest modulus first) and eigenvectors of the monodromy ``M``."""
    w, v = np.linalg.eig(M)
    order = np.argsort(-np.abs(w), kind="stable")
    return w[order].astype(complex), v[:, order].astype(complex)


def residual_of(ev: Evaluation, y: np.ndarray) -> float:
    return float(np.max(np.abs(ev.value - y))) if ev.ok else math.inf


def _trial(ev: Evaluation, y: np.ndarray) -> tuple[Evaluation, float]:
    return ev, residual_of(ev, y)


def armijo_step(trial: Callable[[np.ndarray], tuple[Evaluation | None, float]], x: np.ndarray, dx: np.ndarray,
                res: float, lam: float) -> tuple[np.ndarray, Evaluation, float] | None:
    """Damped Newton step: halve ``lam`` until ``trial(x + lam dx) -> (evaluation, residual)`` cuts ``res`` by
    Armijo's rule (factor ``1 - ARMIJO lam``); ``(x_new, evaluation, residual)``, or None after MAX_HALVINGS."""
    for _ in range(MAX_HALVINGS + 1):
        x_try = x + lam * dx
        ev_try, res_try = trial(x_try)
        if res_try <= (1.0 - ARMIJO * lam) * res:
            return x_try, ev_try, res_try
        lam *= 0.5
    return None


def newton(pmap: ShootingMap, y: np.ndarray, p: np.ndarray, *, tol: float, max_iter: int,
           first: Evaluation | None = None, max_step: float = 1.0) -> tuple[np.ndarray, Evaluation, str, int, str | None]:
    """Damped Newton on ``P^n(y) - y`` at fixed ``p`` (free states). Returns (y, evaluation at y, status, iterations, message)."""
    ev = first or pmap(y, p)
    if not ev.ok:
        return y, ev, ev.status, 0, ev.message
    res = residual_of(ev, y)
    for it in range(max_iter + 1):
        if res <= tol * max(1.0, float(np.max(np.abs(y)))):
            return y, ev, "ok", it, None
        if it == max_iter:
            break
        try:
            dy = np.linalg.solve(ev.monodromy - np.eye(y.size), -(ev.value - y))
        except np.linalg.LinAlgError:
            return y, ev, "not-converged", it, "the Newton matrix M - I is singular (a multiplier at +1: a fold or a neutral direction)"
        # Trust bound: a step longer than the state's own scale leaves Newton's region anyway,
        # and a trial far out (deep in the rotor's contact) is stiff and slow to integrate.
        lam = min(1.0, max_step * max(1.0, float(np.max(np.abs(y)))) / max(float(np.max(np.abs(dy))), 1e-300))
        step = armijo_step(lambda yv: _trial(pmap(yv, p), yv), y, dy, res, lam)
        if step is None:
            return y, ev, "not-converged", it, f"the damped Newton step stalled at residual {res:.3g}"
        y, ev, res = step
    return y, ev, "not-converged", max_iter, f"no convergence in {max_iter} Newton steps (residual {res:.3g})"


def orbit_from(pmap: ShootingMap, y: np.ndarray, p: np.ndarray, ev: Evaluation, status: str, iterations: int,
               message: str | None) -> Orbit:
    """Package a Newton result (free states ``y``) as an :class:`Orbit`."""
    if ev.monodromy is not None and np.all(np.isfinite(ev.monodromy)):
        mult, vec = spectrum(ev.monodromy)
    else:
        mult, vec = np.full(y.size, np.nan + 0j), np.full((y.size, y.size), np.nan + 0j)
    return Orbit(state=pmap.full(y), multipliers=mult, eigenvectors=vec, residual=residual_of(ev, y) if ev.ok else math.nan,
                 status=status, n=pmap.n, p=np.array(p, dtype=float), iterations=iterations, message=message,
                 acc=None if ev.acc is None else np.array(ev.acc), monodromy=ev.monodromy,
                 tangent_runs=pmap.tangent_runs, state_runs=pmap.state_runs, free=pmap.free.copy())


def find_orbit(
    system: Flow | ExplicitMap | System | Callable,
    y0: ArrayLike | None = None,
    p: ArrayLike | None = None,
    *,
    period: float | None = None,
    discrete: bool = False,
    n: int = 1,
    jac: Callable | None = None,
    solver: Solver | None = None,
    tol: float = 1e-8,
    max_iter: int = 30,
    frozen: Sequence[int] = (),
) -> Orbit:
    """A period-``n`` orbit near ``y0`` and its Floquet multipliers (see the module docstring).

    ``system``: a forced :class:`~rotorrub.dynamics.maps.Flow` or an
    :class:`~rotorrub.dynamics.maps.ExplicitMap` (``y0`` and ``p`` default
    to its own), or their keyword form (:func:`~rotorrub.dynamics.maps.dynamical_system`):
    a compiled :class:`~rotorrub.dynamics.system.System`
    (its own period; ``p`` defaults to its parameters), a forced flow
    ``f(t, y, p) -> dy/dt`` in numpy with its forcing period ``period=T``
    (compiled here, once per process; optional ``jac(t, y, p)``: without it
    the monodromy matrix is exact by the complex step, or from central
    differences where ``f`` is not analytic in ``y``, see
    :mod:`rotorrub.dynamics.tangent`), or with
    ``discrete=True`` a map ``g(y, p) -> y_next`` (optional ``jac(y, p)``).
    ``n``: the orbit closes after n periods (iterations). ``solver``: the
    integration settings (default ``auto``, rtol 1e-9, atol 1e-11).
    ``frozen``: state indices held fixed (a coordinate that never moves).

    >>> import numpy as np
    >>> logistic = lambda y, p: np.array([p[0] * y[0] * (1 - y[0])])
    >>> o = find_orbit(logistic, [0.5], [2.8], discrete=True)
    >>> round(o.state[0], 6), round(o.multipliers[0].real, 6)   # 1 - 1/r, 2 - r
    (0.642857, -0.8)

    Never raises for a start far from any orbit: ``status`` is
    ``not-converged`` with the ``residual`` reached. Raises ValueError for
    unusable input (shapes, a missing ``period``, ``n < 1``, ``tol <= 0``).
    """
    if not (tol > 0 and math.isfinite(tol)):
        raise ValueError(f"tol: must be a finite number > 0, got {tol!r}")
    if isinstance(max_iter, bool) or not isinstance(max_iter, (int, np.integer)) or max_iter < 1:
        raise ValueError(f"max_iter: must be an integer >= 1, got {max_iter!r}")
    pmap, y0, p = make_map(system, y0, p, period=period, discrete=discrete, n=n, jac=jac, solver=solver,
                           frozen=frozen)
    y = y0[pmap.free]
    y, ev, status, it, msg = newton(pmap, y, p, tol=tol, max_iter=max_iter)
    return orbit_from(pmap, y, p, ev, status, it, msg)
