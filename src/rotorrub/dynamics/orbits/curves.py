"""Two-parameter continuation: the curve of a period-doubling, Neimark-Sacker or user-test point in a plane.

Numerical contract of :func:`continue_curve`:

* On a regular branch the orbit is a function ``y(a, b)`` of the two
  parameters, and the bifurcation is the zero set of the scalar
  ``G(a, b) = g(y(a, b), a, b)`` with a test function that crosses zero
  linearly: ``period-doubling``: ``mu + 1`` for the real multiplier nearest
  -1; ``neimark-sacker``: ``|mu| - 1`` for the complex pair nearest the unit
  circle; a user test: its own value (the rotor's ``grazing``: largest
  |disk - stator| / h minus 1). Each evaluation of ``G`` is a Newton solve
  of the orbit at ``(a, b)`` (:func:`~.shooting.newton`, warm-started from
  the nearest point found).
* The zero curve is traced by pseudo-arclength in the scaled plane
  ``u = (a - a0) / sa``, ``v = (b - b0) / (to2 - b0)`` (``sa`` = ``scale``,
  default ``max(|a0|, 1) * 0.1``): predictor along the tangent (normal to the
  finite-difference gradient of ``G``, step ``1e-4`` in scaled units), corrector
  by the secant method along the gradient direction until
  ``|G| <= tol_g`` (default 1e-8) or the correction is below 1e-10; adaptive
  step (grow 1.5x after a corrector of at most 3 evaluations, halve on
  failure).
* Stops where ``b`` leaves the interval between its start and ``to2`` (the
  last point put on the boundary), after ``max_points``, or when the orbit
  or the corrector fails (its status in the result).
* **Folds**: ``y(a, b)`` is not a function at a fold, so there the branch is
  parametrised by ``s = w . (y - y_c)`` instead (``w``: the null vector of
  ``M - I`` at the last fold point ``y_c``): the bordered Newton solve of
  ``P(y) - y = 0, w . (y - y_c) = s`` for ``(y, a)`` is regular through the
  fold, and the fold is the zero of ``da/ds`` (central difference,
  ``ds = 1e-3 max(1, max|y|)``, exact for the parabola ``a(s)`` near a fold),
  found by the secant method. The second parameter is stepped naturally
  (``step`` times the interval, adaptive), so the curve ends at a cusp (where
  it would turn back in ``b``) with status ``step-too-small``. The
  ``a``-derivative in the bordered system is a forward difference
  (``1e-7`` of ``scale``).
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
from .continuation import Bifurcation
from .maps import ShootingMap, make_map
from .shooting import newton, spectrum

GRAD_STEP = 1e-4


def pd_test(mult: np.ndarray) -> float:
    real = mult[np.abs(mult.imag) <= 1e-9 * np.maximum(1.0, np.abs(mult))]
    if real.size == 0:
        return math.nan
    return float(real[np.argmin(np.abs(real.real + 1.0))].real + 1.0)


def ns_test(mult: np.ndarray) -> float:
    cplx = mult[mult.imag > 1e-9 * np.maximum(1.0, np.abs(mult))]
    if cplx.size == 0:
        return math.nan
    return float(np.abs(cplx[np.argmin(np.abs(np.abs(cplx) - 1.0))]) - 1.0)


@dataclass
class CurvePoint:
    value: float
    value2: float
    state: np.ndarray
    multipliers: np.ndarray
    test: float


@dataclass
class Curve:
    """A bifurcation curve: ``values`` (first parameter) against ``values2`` (second), with each point's orbit."""

    kind: str
    n: int
    points: list[CurvePoint] = field(default_factory=list)
    status: str = "ok"
    message: str | None = None

    @property
    def values(self) -> np.ndarray:
        return np.array([q.value for q in self.points])

    @property
    def values2(self) -> np.ndarray:
        return np.array([q.value2 for q in self.points])

    @property
    def states(self) -> np.ndarray:
        return np.array([q.state for q in self.points])

    def summary(self) -> dict:
        return {"kind": self.kind, "n": self.n, "status": self.status, "message": self.message,
                "points": [{"value": float(q.value), "value2": float(q.value2),
                            "multipliers": [[float(m.real), float(m.imag)] for m in q.multipliers]} for q in self.points]}


class _Tracer:
    def __init__(self, pmap: ShootingMap, p_of2: Callable[[float, float], np.ndarray], a0: float, b0: float, to2: float,
                 sa: float, g: Callable, tol: float, tol_g: float) -> None:
        self.pmap, self.p_of2, self.g = pmap, p_of2, g
        self.a0, self.b0, self.sa, self.sb = a0, b0, sa, to2 - b0
        self.tol, self.tol_g = tol, tol_g
        self.y = None  # the last orbit found: warm start

    def ab(self, z: np.ndarray) -> tuple[float, float]:
        return self.a0 + z[0] * self.sa, self.b0 + z[1] * self.sb

    def G(self, z: np.ndarray, y_start: np.ndarray):
        a, b = self.ab(z)
        try:
            p = np.asarray(self.p_of2(a, b), dtype=float)
        except ValueError:
            return math.nan, None
        y, ev, status, _, _ = newton(self.pmap, y_start.copy(), p, tol=self.tol, max_iter=12)
        if status != "ok":
            return math.nan, None
        mult, _ = spectrum(ev.monodromy)
        return float(self.g(mult, ev, self.pmap.full(y))), (y, mult)

    def grad(self, z: np.ndarray, y: np.ndarray, g0: float) -> np.ndarray | None:
        out = np.empty(2)
        for i in range(2):
            d = np.zeros(2)
            d[i] = GRAD_STEP
            gi, _ = self.G(z + d, y)
            if not math.isfinite(gi):
                gi, _ = self.G(z - d, y)
                if not math.isfinite(gi):
                    return None
                out[i] = (g0 - gi) / GRAD_STEP
            else:
                out[i] = (gi - g0) / GRAD_STEP
        return out

    def correct(self, z: np.ndarray, direction: np.ndarray, y: np.ndarray):
        """Secant along ``direction`` from z for G = 0; (z, G, (y, mult), evaluations) or None."""
        g0, sol0 = self.G(z, y)
        if sol0 is None:
            return None
        s0, s1 = 0.0, -g0 / max(float(direction @ direction), 1e-300)
        evals = 1
        if abs(g0) <= self.tol_g:
            return z, g0, sol0, evals
        g_prev, sol = g0, sol0
        for _ in range(12):
            g1, sol1 = self.G(z + s1 * direction, sol[0])
            evals += 1
            if sol1 is None:
                return None
            if abs(g1) <= self.tol_g or abs(s1 - s0) <= 1e-10:
                return z + s1 * direction, g1, sol1, evals
            if g1 == g_prev:
                return None
            s0, s1, g_prev, sol = s1, s1 - g1 * (s1 - s0) / (g1 - g_prev), g1, sol1
        return None


def continue_curve(
    system: Flow | ExplicitMap | System | Callable,
    y0: ArrayLike | None = None,
    p: ArrayLike | None = None,
    *,
    bifurcation: Bifurcation | None = None,
    kind: str | None = None,
    test: Callable | None = None,
    param: int = 0,
    param2: int = 1,
    p_of2: Callable[[float, float], np.ndarray] | None = None,
    start: float | None = None,
    start2: float | None = None,
    to2: float,
    period: float | None = None,
    discrete: bool = False,
    n: int = 1,
    jac: Callable | None = None,
    solver: Solver | None = None,
    scale: float | None = None,
    step: float = 0.02,
    max_points: int = 100,
    tol: float = 1e-9,
    tol_g: float = 1e-8,
    frozen: Sequence[int] = (),
    progress: Callable[[float, float], None] | None = None,
) -> Curve:
    """Trace the curve of a bifurcation in the plane of two parameters (see the module docstring).

    Start from a located ``bifurcation`` (from a :class:`~.continuation.Branch`:
    its value, state and period; ``kind`` and ``n`` then come from it) or
    from ``y0`` at ``start`` with ``kind``. ``param``/``param2``: indices
    into ``p`` (or ``p_of2(a, b) -> p`` for parameters that enter several
    entries; then ``start`` and ``start2`` are needed). ``kind``:
    ``period-doubling``, ``neimark-sacker``, or any other name with
    ``test(multipliers, evaluation, state) -> float`` (the evaluation
    carries the monitor's accumulators as ``.acc``). The second parameter
    goes from its start towards ``to2``; the first follows the curve.
    ``system``, ``y0``, ``p``, ``period``, ``discrete``, ``n``, ``jac``,
    ``solver``, ``frozen`` as in :func:`~.shooting.find_orbit`.
    Raises ValueError for a fold or unusable input.
    """
    if bifurcation is not None:
        kind = bifurcation.kind
        n = bifurcation.n
        y0 = bifurcation.state
        start = bifurcation.value if start is None else start
    if kind == "branch-point":
        raise ValueError("kind: branch points are not traced; trace a fold, period-doubling, neimark-sacker or grazing point")
    g = {"period-doubling": lambda m, ev, y: pd_test(m), "neimark-sacker": lambda m, ev, y: ns_test(m)}.get(kind) or test
    if g is None and kind != "fold":
        raise ValueError(f"test: give the test function of {kind!r} (test(multipliers, evaluation, state) -> float)")
    pmap, y0, p0 = make_map(system, y0, p, period=period, discrete=discrete, n=n, jac=jac, solver=solver,
                            frozen=frozen)
    if p_of2 is None:
        i, j = int(param), int(param2)
        if not (0 <= i < p0.size and 0 <= j < p0.size and i != j):
            raise ValueError(f"param, param2: two different indices into p (0..{p0.size - 1}), got {param!r}, {param2!r}")

        base = p0.copy()

        def p_of2(a: float, b: float) -> np.ndarray:
            q = base.copy()
            q[i], q[j] = a, b
            return q

        start = float(p0[i]) if start is None else float(start)
        start2 = float(p0[j]) if start2 is None else float(start2)
    elif start is None or start2 is None:
        raise ValueError("start, start2: give both parameters' first values with p_of2")
    if not (math.isfinite(float(to2)) and float(to2) != float(start2)):
        raise ValueError(f"to2: must be a finite value different from the start {start2!r}")
    sa = float(scale) if scale else 0.1 * max(abs(float(start)), 1.0)
    if kind == "fold":
        return _trace_fold(pmap, p_of2, float(start), float(start2), float(to2), sa, y0[pmap.free], step=step,
                           max_points=max_points, tol=tol, progress=progress, n=int(n))
    tr = _Tracer(pmap, p_of2, float(start), float(start2), float(to2), sa, g, tol, tol_g)
    curve = Curve(kind=str(kind), n=int(n))
    y = y0[pmap.free]
    # first point: locate on the line b = start2 along a
    first = tr.correct(np.zeros(2), np.array([1.0, 0.0]), y)
    if first is None:
        curve.status, curve.message = "not-converged", "the bifurcation could not be located at the start"
        return curve
    z, gz, (y, mult), _ = first
    t_prev = np.array([0.0, 1.0])
    ds = step
    landed = False
    while len(curve.points) < max_points:
        a, b = tr.ab(z)
        curve.points.append(CurvePoint(a, b, pmap.full(y), mult, gz))
        if progress is not None:
            progress(a, b)
        if landed:
            break
        gr = tr.grad(z, y, gz)
        if gr is None or not np.all(np.isfinite(gr)) or not gr.any():
            curve.status, curve.message = "not-converged", f"the test function's gradient failed at ({a:.10g}, {b:.10g})"
            break
        t = np.array([-gr[1], gr[0]]) / np.linalg.norm(gr)
        t = t if t @ t_prev >= 0 else -t
        while True:
            zp = z + ds * t
            landed = (zp[1] > 1.0 or zp[1] < 0.0) and t[1] != 0
            if landed:  # end exactly on the boundary of the second parameter
                bound = 1.0 if zp[1] > 1.0 else 0.0
                zp = z + (bound - z[1]) / t[1] * t
                res = tr.correct(zp, np.array([1.0, 0.0]), y)
            else:
                res = tr.correct(zp, gr / float(gr @ gr) * float(np.linalg.norm(gr)), y)
            if res is not None:
                break
            ds *= 0.5
            if ds < step * 1e-4:
                curve.status, curve.message = "step-too-small", f"the corrector failed down to the smallest step at ({a:.10g}, {b:.10g})"
                return curve
        z_new, gz, (y, mult), evals = res
        t_prev = t
        z = z_new
        ds = min(ds * 1.5, 10 * step) if evals <= 3 else ds
    else:
        curve.message = f"max_points ({max_points}) reached"
    return curve


def _null_vector(M: np.ndarray) -> np.ndarray:
    _, _, vt = np.linalg.svd(M - np.eye(M.shape[0]))
    return vt[-1]


def _trace_fold(pmap: ShootingMap, p_of2, a0: float, b0: float, to2: float, sa: float, y0: np.ndarray, *, step: float,
                max_points: int, tol: float, progress, n: int) -> Curve:
    """Fold curve by natural steps in b and the secant method on da/ds (module docstring)."""
    size = y0.size
    curve = Curve(kind="fold", n=n)

    def p_at(a, b):
        try:
            return np.asarray(p_of2(a, b), dtype=float)
        except ValueError:
            return None

    def bordered(yc, w, s, a, b, y_guess):
        """(y, a, monodromy) on the branch at ``w . (y - yc) = s`` for parameter b, or None."""
        y = y_guess.copy()
        da = 1e-7 * sa
        for _ in range(12):
            p = p_at(a, b)
            if p is None:
                return None
            ev = pmap(y, p)
            if not ev.ok:
                return None
            r = ev.value - y
            c = float(w @ (y - yc)) - s
            if np.max(np.abs(r)) <= tol * max(1.0, float(np.max(np.abs(y)))) and abs(c) <= 1e-12 * max(1.0, abs(s)):
                return y, a, ev.monodromy
            p2 = p_at(a + da, b)
            ev2 = pmap(y, p2, monodromy=False) if p2 is not None else None
            if ev2 is None or not ev2.ok:
                return None
            A = np.zeros((size + 1, size + 1))
            A[:size, :size] = ev.monodromy - np.eye(size)
            A[:size, size] = (ev2.value - ev.value) / da
            A[size, :size] = w
            try:
                d = np.linalg.solve(A, -np.concatenate([r, [c]]))
            except np.linalg.LinAlgError:
                return None
            y, a = y + d[:size], a + d[size]
        return None

    def fold_at(b, yc, w, a_guess):
        h = 1e-3 * max(1.0, float(np.max(np.abs(yc))))

        def slope(s):
            lo = bordered(yc, w, s - h, a_guess, b, yc + (s - h) * w)
            hi = bordered(yc, w, s + h, a_guess, b, yc + (s + h) * w)
            if lo is None or hi is None:
                return None
            return (hi[1] - lo[1]) / (2 * h)

        s0, s1 = 0.0, h
        g0, g1 = slope(s0), slope(s1)
        for _ in range(20):
            if g0 is None or g1 is None or g1 == g0:
                return None
            s2 = s1 - g1 * (s1 - s0) / (g1 - g0)
            if abs(s2 - s1) <= 1e-9 * max(1.0, abs(s2)):
                return bordered(yc, w, s2, a_guess, b, yc + s2 * w)
            s0, g0, s1, g1 = s1, g1, s2, slope(s2)
        return None

    first = fold_at(b0, y0, _null_vector(pmap(y0, p_at(a0, b0)).monodromy), a0) if p_at(a0, b0) is not None else None
    if first is None:
        curve.status, curve.message = "not-converged", "the fold could not be located at the start"
        return curve
    y, a, M = first
    b = b0
    span = to2 - b0
    db = step * span
    w = _null_vector(M)
    history = [(a, b)]
    while True:
        curve.points.append(CurvePoint(a, b, pmap.full(y), spectrum(M)[0], 0.0))
        if progress is not None:
            progress(a, b)
        if b == to2 or len(curve.points) >= max_points:
            if b != to2:
                curve.message = f"max_points ({max_points}) reached"
            break
        while True:
            b_new = b + db
            if (b_new - to2) * span > 0:
                b_new = to2
            a_guess = a if len(history) < 2 else a + (a - history[-2][0]) * (b_new - b) / (b - history[-2][1])
            res = fold_at(b_new, y, w, a_guess)
            if res is not None:
                break
            db *= 0.5
            if abs(db) < 1e-6 * abs(span):
                curve.status, curve.message = "step-too-small", (
                    f"the fold was lost near ({a:.10g}, {b:.10g}) (a cusp, or the curve turns back in the second parameter)")
                return curve
        y, a, M = res
        w_new = _null_vector(M)
        w = w_new if w_new @ w >= 0 else -w_new
        b = b_new
        history.append((a, b))
        db = min(db * 1.5, 10 * step * span) if span > 0 else max(db * 1.5, 10 * step * span)
    return curve
