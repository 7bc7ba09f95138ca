"""Limit cycles of autonomous flows: unknown period, with a phase condition.

Numerical contract of :func:`find_limit_cycle`:

* Time is rescaled to ``s = t / T`` so that one period is ``s in [0, 1]``:
  ``dy/ds = T f(y)``, with ``T`` appended to the parameters; the package's
  integrator and tangent equations then give ``phi_T(y)`` and the monodromy
  ``M = d phi_T / dy`` in one run, and ``d phi_T / dT = f(phi_T(y))``
  exactly.
* Unknowns ``(y, T)``; equations ``phi_T(y) - y = 0`` and the phase
  condition ``f(y_k) . (y - y_k) = 0`` (each Newton step is orthogonal to
  the flow at the current iterate, which removes the freedom of the
  cycle's phase). Damped Newton as in :mod:`.shooting` (trust bound
  ``max(1, max|y|)``, halving with the Armijo test on
  ``max|phi_T(y) - y|``), converged when that residual is
  ``<= tol max(1, max|y|)``. A period that turns non-positive ends the
  iteration as ``not-converged``.
* Multipliers: the eigenvalues of ``M``; one is the trivial multiplier 1
  (the flow direction), reported as ``trivial``; ``stable`` means every
  other ``|mu| < 1``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numba
import numpy as np

from ..integrate import Solver
from ..maps import Flow
from ..tangent import system_from_function
from .maps import ShootingMap
from .shooting import armijo_step, residual_of, spectrum


@dataclass
class LimitCycle:
    """A limit cycle: a point ``state`` on it, its ``period``, multipliers (largest first) and the trivial one's index."""

    state: np.ndarray
    period: float
    multipliers: np.ndarray
    eigenvectors: np.ndarray
    trivial: int
    residual: float
    status: str
    iterations: int
    message: str | None = None

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def nontrivial(self) -> np.ndarray:
        return np.delete(self.multipliers, self.trivial) if self.multipliers.size else self.multipliers

    @property
    def stable(self) -> bool:
        m = self.nontrivial
        return self.ok and bool(np.all(np.abs(m) < 1.0))


_SCALED: dict = {}


def _scaled_system(f: Callable, jac: Callable | None, y0: np.ndarray, q: np.ndarray):
    key = (f, jac, y0.size)
    if key in _SCALED:
        return _SCALED[key]
    fc = f if isinstance(f, numba.core.registry.CPUDispatcher) else numba.njit(f)

    def g(t, y, q):
        m = q.shape[0] - 1
        return q[m] * fc(q[m] * t, y, q[:m])

    gj = None
    if jac is not None:
        jc = jac if isinstance(jac, numba.core.registry.CPUDispatcher) else numba.njit(jac)

        def gj(t, y, q):
            m = q.shape[0] - 1
            return q[m] * jc(q[m] * t, y, q[:m])

    system, _ = system_from_function(g, y0, q, jac=gj, period=1.0, name="limit cycle (time / period)")
    _SCALED[key] = system
    return system


def find_limit_cycle(
    f: Callable,
    y0,
    p=(),
    period: float = 1.0,
    *,
    jac: Callable | None = None,
    solver: Solver | None = None,
    tol: float = 1e-8,
    max_iter: int = 40,
) -> LimitCycle:
    """A limit cycle of the autonomous flow ``f(t, y, p)`` (``t`` unused) near ``y0`` with period near ``period``.

    ``f`` and ``jac`` are numpy functions as in :func:`rotorrub.max_lyapunov`
    (compiled here, once per process). Returns a :class:`LimitCycle`; never
    raises for a start that does not converge (``status``
    ``not-converged``). Raises ValueError for unusable input.
    """
    y = np.ascontiguousarray(np.asarray(y0, dtype=float).ravel())
    p = np.atleast_1d(np.asarray(p, dtype=float))
    if y.size == 0 or not np.all(np.isfinite(y)):
        raise ValueError("y0: the initial state must be a non-empty array of finite numbers")
    if not (period > 0 and math.isfinite(period)):
        raise ValueError(f"period: the period guess must be a finite number > 0, got {period!r}")
    T = float(period)
    system = _scaled_system(f, jac, y, np.append(p, T))
    pmap = ShootingMap(flow=Flow(system, period=1.0), n=1, solver=solver, y_full=y)  # one period is s = 1
    size = y.size

    def flow(yv):
        return np.asarray(f(0.0, yv, p), dtype=float)

    def evaluate(yv, Tv):
        return pmap(yv, np.append(p, Tv))

    def trial(z):  # z = (y, T); a period must stay positive
        if z[size] <= 0:
            return None, math.inf
        ev_z = evaluate(z[:size], z[size])
        return ev_z, residual_of(ev_z, z[:size])

    ev = evaluate(y, T)
    status, msg, it = "not-converged", None, 0
    if not ev.ok:
        status, msg = ev.status, ev.message
    else:
        res = residual_of(ev, y)
        for it in range(max_iter + 1):
            if res <= tol * max(1.0, float(np.max(np.abs(y)))):
                status = "ok"
                break
            if it == max_iter:
                msg = f"no convergence in {max_iter} Newton steps (residual {res:.3g})"
                break
            A = np.zeros((size + 1, size + 1))
            A[:size, :size] = ev.monodromy - np.eye(size)
            A[:size, size] = flow(ev.value)
            A[size, :size] = flow(y)
            try:
                d = np.linalg.solve(A, np.concatenate([-(ev.value - y), [0.0]]))
            except np.linalg.LinAlgError:
                msg = "the Newton matrix is singular"
                break
            lam = min(1.0, max(1.0, float(np.max(np.abs(y)))) / max(float(np.max(np.abs(d[:size]))), 1e-300))
            step = armijo_step(trial, np.append(y, T), d, res, lam)
            if step is None:
                msg = f"the damped Newton step stalled at residual {res:.3g}"
                break
            z, ev, res = step
            y, T = z[:size], float(z[size])
    if ev.ok and ev.monodromy is not None:
        mult, vec = spectrum(ev.monodromy)
        trivial = int(np.argmin(np.abs(mult - 1.0)))
    else:
        mult, vec, trivial = np.full(size, np.nan + 0j), np.full((size, size), np.nan + 0j), 0
    return LimitCycle(state=y, period=T, multipliers=mult, eigenvectors=vec, trivial=trivial,
                      residual=residual_of(ev, y) if ev.ok else math.nan, status=status, iterations=it, message=msg)
