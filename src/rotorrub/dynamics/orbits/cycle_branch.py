"""Pseudo-arclength continuation of the limit cycles of an autonomous flow, the period an unknown.

Numerical contract of :func:`continue_cycle`:

* Unknowns ``z = (y, T / T0, m)``: a point ``y`` on the cycle, its period
  ``T`` over the first one ``T0``, and the scaled parameter
  ``m = (lambda - lambda0) / (to - lambda0)``, so that ``step`` is a length
  in state units plus the relative change of the period plus the share of the
  interval covered.
* Equations: ``phi_T(y) - y = 0`` (``n``), the **phase condition**
  ``f(y_pred) . (y - y_pred) = 0`` (Poincare type: the point stays on the
  hyperplane through the predicted point normal to the flow there, which
  removes the freedom of the cycle's phase) and the arclength condition
  ``t . (z - z_pred) = 0``. Newton with the monodromy ``M`` from the tangent
  equations (:mod:`.cycle_map`), ``d phi_T / dT = f(phi_T(y))`` exactly, and
  ``d phi / dm`` by a central difference (``dm = 1e-5``, two state-only
  runs). At most 8 steps; converged when ``max|phi_T(y) - y| <= tol
  max(1, max|y|)``.
* **Tangent**: the null vector of ``[M - I, T0 f(phi_T(y)), dphi/dm;
  f(y), 0, 0]``, oriented like the previous one. Step control as
  :func:`~.continuation.continue_branch` (x1.5 after <= 2 corrector steps,
  x0.6 after >= 5, halved on a failure or a turn of the tangent by more than
  ~25 degrees; the branch ends below ``min_step``, its ``status`` and
  ``message`` saying why and where).
* **Multipliers**: the ``n - 1`` non-trivial Floquet multipliers are the
  eigenvalues of ``Q^T M Q``, ``Q`` an orthonormal basis of ``f(y)``'s
  orthogonal complement (``M`` maps ``f(y)`` to itself on the cycle, so this
  is ``M`` on the quotient by the flow direction: the trivial multiplier 1 is
  removed exactly, not picked by closeness to 1, which would be ambiguous at
  a fold where a second multiplier reaches 1). ``trivial`` on each point:
  ``f(y) . M f(y) / |f(y)|^2`` (1 to the integration's accuracy).
* **Bifurcations** from the non-trivial multipliers, as in
  :func:`~.continuation.continue_branch`: ``fold`` (``prod(mu - 1)`` changes
  sign and the parameter turns; without the turn a ``branch-point``),
  ``period-doubling`` (``prod(mu + 1)``), ``neimark-sacker``
  (``prod_{i<j}(mu_i mu_j - 1)``, a complex pair only). Each is located by
  the Illinois method on the arclength, every trial point corrected with the
  map integrated at rtol 1e-12, atol 1e-14 (or the solver's own when
  tighter) and Newton to 1e-12 (or where it stalls below ``tol``), until the
  parameter is bracketed to 1e-10 relative or the arclength to 1e-12 of the
  step. No branch is switched to (a period-doubled or a bifurcating cycle
  is reported, not followed).
* The branch ends where it leaves the interval between the start and ``to``
  (the last point put on the boundary by the same Newton at the fixed
  parameter), after ``max_points``, when the cycle shrinks onto an
  equilibrium (amplitude below ``1e-6 max(1, max|y|)``: another Hopf point)
  or when the period exceeds ``max_period_ratio T0`` (a homoclinic orbit
  ahead), each said in ``message``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..integrate import Solver
from ..maps import Flow
from .continuation import Bifurcation, Branch, BranchPoint, flip_test, fold_test, torus_test
from .cycle_map import CycleEvaluation, CycleMap

DM = 1e-5  # central-difference step of the scaled parameter
MAX_CORRECTOR = 8
LOCATE_RTOL = 1e-10
LOCATE_SOLVER_RTOL, LOCATE_SOLVER_ATOL = 1e-12, 1e-14
LOCATE_TOL = 1e-12
SHRUNK = 1e-6  # a cycle smaller than this (relative to max(1, max|y|)) has shrunk onto an equilibrium
CYCLE_TESTS = {"fold": fold_test, "period-doubling": flip_test, "neimark-sacker": torus_test}


@dataclass
class CyclePoint(BranchPoint):
    """A point of a cycle branch: ``multipliers`` are the non-trivial ones; ``period``, ``amplitude``, ``trivial``."""

    period: float = math.nan
    amplitude: float = math.nan
    trivial: complex = complex(math.nan)


@dataclass
class CycleBifurcation(Bifurcation):
    """A located bifurcation of a cycle branch, with the cycle's ``period`` and ``amplitude`` there."""

    period: float = math.nan
    amplitude: float = math.nan

    def summary(self) -> dict:
        return {**super().summary(), "period": float(self.period), "amplitude": float(self.amplitude)}


@dataclass
class CycleBranch(Branch):
    """A branch of limit cycles (``n`` = 1); ``periods`` and ``amplitudes`` along it; ``hopf`` where it started from one."""

    hopf: object | None = None
    character: str | None = None  # from a Hopf start: which side the branch leaves to (see hopf.continue_from_hopf)

    @property
    def periods(self) -> np.ndarray:
        return np.array([pt.period for pt in self.points])

    @property
    def amplitudes(self) -> np.ndarray:
        return np.array([pt.amplitude for pt in self.points])


def nontrivial_multipliers(M: np.ndarray, fy: np.ndarray) -> tuple[np.ndarray, np.ndarray, complex]:
    """Non-trivial multipliers (largest first), their eigenvectors (in the full space) and the trivial one."""
    n = M.shape[0]
    u = fy / np.linalg.norm(fy)
    Q = np.linalg.svd(np.eye(n) - np.outer(u, u))[0][:, : n - 1]  # orthonormal basis of u's complement
    w, v = np.linalg.eig(Q.T @ M @ Q)
    order = np.argsort(-np.abs(w), kind="stable")
    return w[order].astype(complex), (Q @ v[:, order]).astype(complex), complex(u @ M @ u)


class _CycleContinuer:
    def __init__(self, cmap: CycleMap, p_of: Callable[[float], np.ndarray], v0: float, span: float, m_range: tuple[float, float],
                 T0: float, *, step: float, min_step: float, max_step: float, max_points: int, tol: float,
                 max_period_ratio: float, progress: Callable | None, user_tests: dict | None = None) -> None:
        self.user_tests = dict(user_tests or {})
        self.cmap, self.p_of, self.v0, self.span, self.m_range, self.T0 = cmap, p_of, v0, span, m_range, T0
        self.step, self.min_step, self.max_step, self.max_points, self.tol = step, min_step, max_step, max_points, tol
        self.max_period_ratio = max_period_ratio
        self.progress = progress
        self.n = cmap.n
        self._fine: CycleMap | None = None

    def value(self, m: float) -> float:
        return self.v0 + m * self.span

    def p(self, m: float) -> np.ndarray | None:
        try:
            return np.asarray(self.p_of(self.value(m)), dtype=float)
        except ValueError:
            return None

    def inside(self, m: float) -> bool:
        return self.m_range[0] - 1e-12 <= m <= self.m_range[1] + 1e-12

    def evaluate(self, cmap: CycleMap, z: np.ndarray, monodromy: bool = True) -> CycleEvaluation:
        n = self.n
        p = self.p(z[n + 1])
        if p is None:
            return CycleEvaluation(np.full(n, np.nan), None, None, None, None, "invalid-parameter",
                                   f"the model refuses the parameter value {self.value(z[n + 1]):.10g}")
        return cmap(z[:n], z[n] * self.T0, p, monodromy)

    def dphi_dm(self, cmap: CycleMap, z: np.ndarray) -> np.ndarray | None:
        n = self.n
        hi, lo = z.copy(), z.copy()
        hi[n + 1] += DM
        lo[n + 1] -= DM
        a, b = self.evaluate(cmap, hi, False), self.evaluate(cmap, lo, False)
        return (a.value - b.value) / (2.0 * DM) if a.ok and b.ok else None

    def jacobian(self, ev: CycleEvaluation, Fm: np.ndarray, fy: np.ndarray) -> np.ndarray:
        n = self.n
        A = np.zeros((n + 1, n + 2))
        A[:n, :n] = ev.monodromy - np.eye(n)
        A[:n, n] = self.T0 * ev.flow_end
        A[:n, n + 1] = Fm
        A[n, :n] = fy
        return A

    def tangent(self, A: np.ndarray, t_prev: np.ndarray) -> np.ndarray:
        B = np.vstack([A, t_prev])
        rhs = np.zeros(B.shape[0])
        rhs[-1] = 1.0
        try:
            t = np.linalg.solve(B, rhs)
        except np.linalg.LinAlgError:
            t = np.linalg.svd(A)[2][-1]
        t /= np.linalg.norm(t)
        return t if t @ t_prev >= 0 else -t

    def residual(self, ev: CycleEvaluation, z: np.ndarray) -> float:
        return float(np.max(np.abs(ev.value - z[: self.n]))) if ev.ok else math.inf

    def correct(self, cmap: CycleMap, z_pred: np.ndarray, t: np.ndarray, tight: bool = False):
        """Newton on (phi_T(y) - y, phase, arclength) from ``z_pred``: (z, evaluation, steps) or (None, evaluation, steps)."""
        n = self.n
        z = z_pred.copy()
        p_pred = self.p(z_pred[n + 1])
        if p_pred is None:
            return None, None, 0
        f_pred = cmap.rhs(z_pred[:n], p_pred)
        last, best = math.inf, None
        limit = MAX_CORRECTOR + (4 if tight else 0)
        for it in range(limit + 1):
            ev = self.evaluate(cmap, z)
            if not ev.ok:
                return None, ev, it
            res = self.residual(ev, z)
            scale = max(1.0, float(np.max(np.abs(z[:n]))))
            if tight:
                if best is None or res < best[2]:
                    best = (z.copy(), ev, res)
                if res <= LOCATE_TOL * scale:
                    return z, ev, it
                if res <= self.tol * scale and (res > 0.3 * last or it >= limit):
                    return best[0], best[1], it
            elif res <= self.tol * scale:
                return z, ev, it
            if it >= limit or res > 2.0 * last:
                return None, ev, it
            last = res
            Fm = self.dphi_dm(cmap, z)
            if Fm is None:
                return None, ev, it
            A = np.vstack([self.jacobian(ev, Fm, f_pred), t])
            g = np.concatenate([ev.value - z[:n], [f_pred @ (z[:n] - z_pred[:n]), t @ (z - z_pred)]])
            try:
                z = z - np.linalg.solve(A, g)
            except np.linalg.LinAlgError:
                return None, ev, it
            if z[n] <= 0:
                return None, ev, it
        return None, ev, limit

    def point(self, z: np.ndarray, ev: CycleEvaluation) -> CyclePoint:
        n = self.n
        fy = self.cmap.rhs(z[:n], self.p(z[n + 1]))
        mult, vec, triv = nontrivial_multipliers(ev.monodromy, fy)
        return CyclePoint(value=self.value(z[n + 1]), state=z[:n].copy(), multipliers=mult, eigenvectors=vec,
                          acc=None if ev.acc is None else np.array(ev.acc), residual=self.residual(ev, z),
                          period=float(z[n] * self.T0), amplitude=ev.amplitude, trivial=triv)

    def tests(self, pt: CyclePoint) -> dict[str, float]:
        out = {name: float(fn(pt.multipliers)) for name, fn in CYCLE_TESTS.items()}
        out.update({name: float(fn(pt)) for name, fn in self.user_tests.items()})
        return out

    def fine(self) -> CycleMap:
        if self._fine is None:
            self._fine = self.cmap.refined(LOCATE_SOLVER_RTOL, LOCATE_SOLVER_ATOL)
        return self._fine

    def state_tangent(self, z: np.ndarray, ev: CycleEvaluation, t_prev: np.ndarray) -> np.ndarray | None:
        Fm = self.dphi_dm(self.cmap, z)
        if Fm is None:
            return None
        return self.tangent(self.jacobian(ev, Fm, self.cmap.rhs(z[: self.n], self.p(z[self.n + 1]))), t_prev)

    # ---- the branch ----------------------------------------------------------
    def run(self, z: np.ndarray, ev: CycleEvaluation, t_prev: np.ndarray, branch: CycleBranch) -> CycleBranch:
        n = self.n
        t = self.state_tangent(z, ev, t_prev)
        if t is None:
            branch.status, branch.message = "invalid-parameter", "the parameter derivative could not be formed at the start"
            return branch
        pt = self.point(z, ev)
        branch.points.append(pt)
        tv = self.tests(pt)
        ds = self.step
        while len(branch.points) < self.max_points:
            z_new, ev_new, iters = self.correct(self.cmap, z + ds * t, t)
            t_new = None if z_new is None else self.state_tangent(z_new, ev_new, t)
            if t_new is None or t_new @ t < 0.9:
                if ds * 0.5 < self.min_step:
                    at = f"the branch stops at {self.value(z[n + 1]):.10g}"
                    if ev_new is not None and not ev_new.ok:
                        branch.status, branch.message = ev_new.status, f"{ev_new.message}; {at}"
                    else:
                        why = ("the corrector did not converge" if z_new is None else
                               "the parameter derivative could not be formed" if t_new is None else
                               "the tangent turned by more than 25 degrees")
                        branch.status, branch.message = "step-too-small", f"{why} down to the smallest step ({self.min_step:.3g}); {at}"
                    break
                ds *= 0.5
                continue
            leaving = not self.inside(z_new[n + 1])
            if leaving:
                bound = self.m_range[1] if z_new[n + 1] > self.m_range[1] else self.m_range[0]
                w = (bound - z[n + 1]) / (z_new[n + 1] - z[n + 1])
                z_b = z + w * (z_new - z)
                e_m = np.zeros(n + 2)
                e_m[n + 1] = 1.0
                z_b[n + 1] = bound
                z_new, ev_new, _ = self.correct(self.cmap, z_b, e_m)
                if z_new is None:
                    branch.status, branch.message = "not-converged", (
                        f"no cycle at the end value {self.value(bound):.10g}; the branch stops at {self.value(z[n + 1]):.10g}")
                    break
                t_new = t
            pt_new = self.point(z_new, ev_new)
            tv_new = self.tests(pt_new)
            self.detect(branch, z, t, tv, z_new, t_new, tv_new)
            branch.points.append(pt_new)
            if self.progress is not None:
                self.progress(1, pt_new.value)
            if leaving:
                break
            scale = max(1.0, float(np.max(np.abs(z_new[:n]))))
            if pt_new.amplitude < SHRUNK * scale:
                branch.message = f"the cycle shrinks onto an equilibrium at {pt_new.value:.10g} (a Hopf point)"
                break
            if pt_new.period > self.max_period_ratio * self.T0:
                branch.message = (f"the period grows past {self.max_period_ratio:g} times the first "
                                  f"({pt_new.period:.6g}) at {pt_new.value:.10g}: a homoclinic orbit ahead")
                break
            z, ev, t, tv = z_new, ev_new, t_new, tv_new
            ds = min(ds * 1.5, self.max_step) if iters <= 2 else (ds * 0.6 if iters >= 5 else ds)
            ds = max(ds, self.min_step)
        else:
            branch.message = f"max_points ({self.max_points}) reached at {branch.points[-1].value:.10g}"
        branch.tangent_runs += self.cmap.tangent_runs
        branch.state_runs += self.cmap.state_runs
        return branch

    # ---- bifurcations --------------------------------------------------------
    def detect(self, branch, z_a, t_a, tv_a, z_b, t_b, tv_b) -> None:
        n = self.n
        for name in tv_a:
            ga, gb = tv_a[name], tv_b[name]
            if not (math.isfinite(ga) and math.isfinite(gb)) or ga * gb >= 0:
                continue
            best, located = self.locate(name, z_a, t_a, ga, z_b, gb)
            if best is None:
                continue
            zs, pt = best
            if not self.inside(zs[n + 1]):
                continue
            mult = pt.multipliers
            kind, freq, detail = name, None, None
            if name == "fold" and t_a[n + 1] * t_b[n + 1] > 0:
                kind, detail = "branch-point", "a non-trivial multiplier crosses +1 without a turn of the branch (not switched)"
            elif name == "neimark-sacker":
                i, j = np.triu_indices(mult.size, 1)
                k = int(np.argmin(np.abs(mult[i] * mult[j] - 1.0)))
                mu = mult[i[k]]
                if abs(mu.imag) <= 1e-6 * max(1.0, abs(mu)) or abs(mult[i[k]] - np.conj(mult[j[k]])) > 1e-3 * abs(mu):
                    continue  # a real pair with product 1: a neutral saddle, no bifurcation
                freq = abs(math.atan2(mu.imag, mu.real)) / (2.0 * math.pi)  # the new frequency over the cycle's own
            elif name == "period-doubling":
                detail = "the period-doubled cycle is not followed"
            elif name not in CYCLE_TESTS:
                detail = getattr(self.user_tests[name], "detail", None)
            branch.bifurcations.append(CycleBifurcation(kind=kind, value=pt.value, n=1, state=pt.state, multipliers=mult,
                                                        frequency=freq, detail=detail, located=located, period=pt.period,
                                                        amplitude=pt.amplitude))

    def locate(self, name, z_a, t_a, ga, z_b, gb):
        """Illinois on the arclength along ``t_a`` from ``z_a``: ((z, point) nearest the zero, located?)."""
        n = self.n
        fine = self.fine()
        s_lo, s_hi = 0.0, float(t_a @ (z_b - z_a))
        g_lo, g_hi = ga, gb
        v_lo, v_hi = self.value(z_a[n + 1]), self.value(z_b[n + 1])
        width = abs(s_hi)
        best, best_g, side, located = None, math.inf, 0, False
        for _ in range(60):
            s = s_hi - g_hi * (s_hi - s_lo) / (g_hi - g_lo)
            if not (min(s_lo, s_hi) < s < max(s_lo, s_hi)):
                s = 0.5 * (s_lo + s_hi)
            z, ev, _ = self.correct(fine, z_a + s * t_a, t_a, tight=True)
            if z is None:
                break
            pt = self.point(z, ev)
            g = self.tests(pt)[name]
            if not math.isfinite(g):
                break
            if abs(g) < best_g:
                best, best_g = (z, pt), abs(g)
            if g == 0.0:
                located = True
                break
            if g * g_hi < 0:
                s_lo, g_lo, v_lo = s_hi, g_hi, v_hi
                side = 0
            elif side == 1:
                g_lo *= 0.5  # Illinois: halve the stale end so that it moves
            else:
                side = 1
            s_hi, g_hi, v_hi = s, g, pt.value
            if (abs(v_hi - v_lo) <= LOCATE_RTOL * max(abs(pt.value), 1e-300) and abs(s_hi - s_lo) <= 1e-4 * width) or \
                    abs(s_hi - s_lo) <= 1e-12 * width:
                located = True
                break
        return best, located


def continue_cycle(
    flow: Flow,
    y0: ArrayLike,
    period: float,
    param: int | Callable[[float], np.ndarray] = 0,
    to: float = 1.0,
    *,
    p: ArrayLike | None = None,
    start: float | None = None,
    solver: Solver | None = None,
    step: float = 0.02,
    min_step: float | None = None,
    max_step: float | None = None,
    max_points: int = 200,
    tol: float = 1e-8,
    max_period_ratio: float = 100.0,
    tests: dict[str, Callable[[CyclePoint], float]] | None = None,
    progress: Callable[[int, float], None] | None = None,
) -> CycleBranch:
    """The branch of limit cycles of the autonomous ``flow`` through ``y0`` (period near ``period``) as ``p[param]`` goes towards ``to``.

    ``flow``: an autonomous :class:`~rotorrub.dynamics.maps.Flow` (a plain
    ``f(t, y, p)`` or a compiled System; ``t`` unused). ``y0``, ``period``:
    a point near the cycle and its period (the first point is corrected at
    the fixed start parameter). ``param``, ``start``, ``to``, ``step``,
    ``min_step``, ``max_step``, ``max_points``, ``tol``, ``tests``
    (``name -> f(CyclePoint) -> float``, located where they change sign, a
    ``detail`` attribute copied), ``progress`` as in
    :func:`~.continuation.continue_branch` (``param`` an index into ``p``,
    default the flow's own, or a function ``value -> p`` with ``start``).
    See the module docstring for the contract. Returns a
    :class:`CycleBranch` (points :class:`CyclePoint`; a start that does not
    converge gives no points, ``status`` and ``message`` saying why).
    Raises ValueError for unusable input.
    """
    cmap = CycleMap(flow, solver)
    y = flow.check_state(y0)
    if not (isinstance(period, (int, float, np.floating)) and period > 0 and math.isfinite(period)):
        raise ValueError(f"period: the period guess must be a finite number > 0, got {period!r}")
    p_of, v0 = parameter_function(flow, param, p, start)
    if not math.isfinite(float(to)) or float(to) == v0:
        raise ValueError(f"to: must be a finite value different from the start {v0!r}, got {to!r}")
    c = continuer(cmap, p_of, v0, float(to) - v0, (0.0, 1.0), float(period), step=step, min_step=min_step,
                  max_step=max_step, max_points=max_points, tol=tol, max_period_ratio=max_period_ratio, progress=progress, tests=tests)
    n = cmap.n
    z0 = np.concatenate([y, [1.0, 0.0]])
    e_m = np.zeros(n + 2)
    e_m[n + 1] = 1.0
    branch = CycleBranch(n=1)
    z, ev = None, None
    for _ in range(3):  # Newton at the fixed start parameter, from the guess and then from the better iterate
        z, ev, _ = c.correct(cmap, z0, e_m)
        if z is not None or ev is None or not ev.ok:
            break
        z0 = np.concatenate([ev.value, z0[n:]])
    if z is None:
        why = ev.message if ev is not None and not ev.ok else "Newton did not converge"
        branch.status, branch.message = ("not-converged" if ev is None or ev.ok else ev.status), f"no cycle found at the start: {why}"
        return branch
    return c.run(z, ev, e_m, branch)


def parameter_function(flow: Flow, param, p, start) -> tuple[Callable[[float], np.ndarray], float]:
    """``(value -> p vector, the start value)`` from ``param`` (an index into ``p`` or a function) and ``start``."""
    p0 = flow.p.copy() if p is None else np.atleast_1d(np.asarray(p, dtype=float)).copy()
    if callable(param):
        if start is None:
            raise ValueError("start: give the parameter's first value when param is a function value -> p")
        return param, float(start)
    if isinstance(param, bool) or not isinstance(param, (int, np.integer)) or not 0 <= param < p0.size:
        raise ValueError(f"param: an index into p (0..{p0.size - 1}), got {param!r}")
    i = int(param)
    v0 = float(p0[i]) if start is None else float(start)

    def p_of(value: float) -> np.ndarray:
        q = p0.copy()
        q[i] = value
        return q

    return p_of, v0


def continuer(cmap: CycleMap, p_of, v0: float, span: float, m_range: tuple[float, float], T0: float, *, step: float,
              min_step: float | None, max_step: float | None, max_points: int, tol: float, max_period_ratio: float,
              progress, tests: dict | None = None) -> _CycleContinuer:
    """The continuation state (inputs checked); shared by :func:`continue_cycle` and the Hopf start."""
    for label, v in (("step", step), ("tol", tol), ("max_period_ratio", max_period_ratio)):
        if not (isinstance(v, (int, float)) and v > 0 and math.isfinite(v)):
            raise ValueError(f"{label}: must be a finite number > 0, got {v!r}")
    if isinstance(max_points, bool) or not isinstance(max_points, (int, np.integer)) or max_points < 2:
        raise ValueError(f"max_points: must be an integer >= 2, got {max_points!r}")
    return _CycleContinuer(cmap, p_of, float(v0), float(span), m_range, float(T0), step=float(step),
                           min_step=float(min_step or step / 1000.0), max_step=float(max_step or 10.0 * step),
                           max_points=int(max_points), tol=float(tol), max_period_ratio=float(max_period_ratio),
                           progress=progress, user_tests=tests)
