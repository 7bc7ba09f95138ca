"""Pseudo-arclength continuation of periodic orbits, with bifurcations located and branches switched.

Numerical contract of :func:`continue_branch`:

* Unknowns ``z = (y, m)``: the orbit's free states and the scaled parameter
  ``m = (lambda - lambda0) / (to - lambda0)`` (0 at the start, 1 at ``to``),
  so that ``step`` is a length in state units plus the share of the
  interval covered.
* **Predictor** ``z + ds t`` along the unit tangent ``t`` (the null vector of
  ``[M - I | dF/dm]``, oriented like the previous one), for a flow plus the
  bending ``0.5 ds^2 dt/ds`` measured over the previous step (not after a
  branch-point crossing, nor where the tangent turned by more than ~11
  degrees); **corrector**: Newton
  on ``F(y, m) = P^n(y, m) - y = 0`` with the arclength condition
  ``t . (z - z_pred) = 0``, at most 8 steps, converged when
  ``max|F| <= tol max(1, max|y|)``. The monodromy ``M`` comes from the
  tangent equations (:mod:`.maps`). For a plain right-hand side (no
  ``jac=``, complex-step tangents) the parameter column ``dF/dm`` comes
  from the same run, one more tangent vector obeying ``w' = J w + (df/dp)
  dp/dm`` (:mod:`.kernels`), exact to the integration's tolerance; a Newton
  step is then one run. Otherwise it is a central difference of two extra
  trajectories (``dm = 1e-5``) at every Newton iterate after the first (a
  forward difference stalls Newton on sensitive period-2n orbits), so a
  Newton step costs one run with tangent vectors and two state-only runs
  (and each point one more state-only run for its tangent, a forward
  difference).
* **Chord corrector** (flows): the march's points are corrected by chord
  steps with the last point's ``[M - I | dF/dm]`` (Broyden-updated along
  each step), each iterate a state-only run (about a third of a run with
  the monodromy and parameter column); the iterate expected to converge (or
  found converged) is evaluated with its monodromy, which then replaces the
  matrix, and is accepted when that run's residual is below ``tol`` too.
  Where it is not (the two runs take their own step sizes, and over a long
  period n their integration errors can differ by more than ``tol``), the
  rest of that corrector is Newton on the runs with the monodromy, which
  converges on the one map. Where the chord fails (near a branch point the
  last point's matrix may not serve) Newton as above is tried at the same
  step. A point then costs
  about four state-only runs and one full run (three or four full runs
  before). Maps, the switches and the locations keep Newton.
* **Adaptive step**: ``ds`` grows by 1.5 after a corrector that took at
  most 2 steps (4 chord steps: a chord step is a third of a Newton step's
  cost, so a longer step that needs one more pays), shrinks by 0.6 after 5
  or more (7 chord steps; a chord that fell back to Newton does not grow
  it), is halved after a failure
  (or a turn of the tangent by more than ~25 degrees); never above
  ``max_step``; below ``min_step`` the branch ends (status
  ``step-too-small``). A physical failure (the rotor's bearing failure) or
  an integrator failure (``max-steps``, ``step-underflow``) that persists
  down to ``min_step`` ends the branch with that status. Whatever ends a
  branch early, its ``status`` names it and its ``message`` says why and at
  which parameter value.
* The branch ends where it leaves the interval between the start and ``to``
  (the last point is put exactly on the boundary by Newton at the fixed
  parameter, carried on to 1e-13 or where its residual stalls), after
  ``max_points`` points, or on a failure.
* **Bifurcations** (test functions on the multipliers ``mu_i`` of each
  point, sign changes between neighbours): ``fold`` ``prod(mu_i - 1)``
  (when the parameter's tangent component also changes sign; otherwise the
  crossing of +1 is a ``branch-point``), ``period-doubling``
  ``prod(mu_i + 1)``, ``neimark-sacker`` ``prod_{i<j}(mu_i mu_j - 1)`` (kept
  only when the critical pair is complex: a real pair with product 1 is a
  neutral saddle, not a bifurcation); plus any user test function. Each is
  located on the arclength between the two points by the Illinois
  (regula falsi) method, every trial point corrected onto the branch with
  the map integrated at rtol 1e-12, atol 1e-14 (or the solver's own, when
  tighter) and Newton to a residual of 1e-13 (or where it stalls below
  ``tol``), until the parameter is bracketed to 1e-12 relative (and the
  arclength to 1e-4 of the step, so that a fold's extreme parameter is not
  confused with its two sides) or the arclength to 1e-12 of the step. What
  limits the located value is the integration of the trial points: the
  test function is as accurate as the monodromy at rtol 1e-12 (measured:
  1e-15 to 3e-12 relative on the Duffing and Ueda folds, doublings and
  branch points against an independent scipy solve of their defining
  systems). A map (``discrete``) has no integration error; its Jacobian
  without ``jac`` is a central difference (relative error ~1e-10).
* **Branch points** (a multiplier through +1 with the parameter monotone:
  a symmetry-breaking pitchfork or a transcritical point). The arclength
  corrector's matrix loses rank there, so the point is located from four
  orbits at fixed parameter offsets +-h, +-2h away from it (h at least 1e-5
  relative; the arms of a pitchfork are then far) as the zero of the cubic
  through their fold tests, centred where the fold test interpolated
  linearly between the two points vanishes (moved to the cubic's nearest
  zero when that lies outside +-2h, h x 4), then once more around that
  estimate at the first offsets; only where that fails is the
  centre located by the Illinois method first (whose trial points' Newton
  converges only linearly there). A point that lands right beside the multiplier
  +1 (its tangent ill-conditioned: the null space of ``[M - I | dF/dm]`` is
  two-dimensional there) is taken a shorter step away, and after a crossing
  the next point is found again at its parameter from the branch point
  along the arriving tangent, so the branch goes straight through. **Met
  on an arm**: where the parameter turns without a multiplier crossing +1
  but with one within 1e-3 of it (the asymmetric orbit of a symmetric
  system reaching its pitchfork, where the continuation would turn onto the
  mirror orbit), a ``branch-point`` is recorded and the branch ends there
  (message ``meets the branch point ... on an arm``); the point is located
  again on the other branch, where it is crossed. **Switching** (with
  ``switch``): the other branch leaves along ``(v, 0)`` (v: the null vector
  of ``M - I``; a pitchfork's arm, where the parameter moves to second
  order) or along the null direction of ``[M - I | dF/dm]`` orthogonal to
  the arriving tangent (Doedel's AUTO notes; Kuznetsov, Elements of Applied
  Bifurcation Theory, ch. 10), whichever lands off the arriving branch;
  both ways are followed, except a pitchfork's two arms (both on the same
  side of the parameter, multipliers leaving at the same rate: mirror
  images), of which one is. A branch point already switched at is not
  switched again from the other branch.
* **Branch switching** at a period doubling: the period-2n orbit is found
  from the located point along the critical eigenvector (the 2n-fold map
  has a pitchfork there; its new branch leaves along ``(v, 0)``), checked
  not to be the period-n orbit, and continued the same way, so a cascade is
  followed up to ``max_period``. A switched branch that comes back onto the
  period-n orbit (a bubble between two doublings: there its 2n-fold map has
  a multiplier +1) ends there with a ``branch-point``, and the doubling at
  the other end is not switched again.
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
from .shooting import newton, residual_of, spectrum

DM = 1e-5  # forward-difference step of the scaled parameter
MAX_CORRECTOR = 8
MAX_CHORD = 12
CHORD = True
CHORD_GROW, CHORD_SHRINK = 4, 7
LOCATE_RTOL = 1e-12  # the parameter bracket of a located bifurcation, relative
LOCATE_SOLVER_RTOL, LOCATE_SOLVER_ATOL = 1e-12, 1e-14  # the integration of a location's trial points (or tighter)
LOCATE_TOL = 1e-13  # the trial points' Newton tolerance (reached, or the residual stalls below the branch's tol)
BP_OFFSET = 1e-5  # the smallest parameter offset (relative) of the orbits a branch point is located from
BESIDE = 1e-2  # a point whose fold test is below this share of the previous point's, next to +1, is too close
BP_NEAR_ONE = 1e-3  # a turn of the parameter without a crossing of +1 is a branch point when a multiplier is this near


@dataclass
class BranchPoint:
    """One point of a branch: parameter ``value``, full ``state``, ``multipliers`` (complex, largest first)."""

    value: float
    state: np.ndarray
    multipliers: np.ndarray
    eigenvectors: np.ndarray
    acc: np.ndarray | None
    residual: float

    @property
    def stable(self) -> bool:
        return bool(np.max(np.abs(self.multipliers)) < 1.0)

    @property
    def max_abs(self) -> float:
        return float(np.max(np.abs(self.multipliers)))


@dataclass
class Bifurcation:
    """A located bifurcation: ``kind``, parameter ``value``, on the period-``n`` branch.

    ``frequency`` (Neimark-Sacker only): the critical pair's angle over
    ``2 pi n``, i.e. the new frequency in multiples of the forcing
    frequency. ``detail``: how it was located or what a user test means.
    ``located``: False when the Illinois iteration could not bracket it to
    the tolerance (``value`` is then the best point found).
    """

    kind: str
    value: float
    n: int
    state: np.ndarray
    multipliers: np.ndarray
    frequency: float | None = None
    detail: str | None = None
    located: bool = True

    def summary(self) -> dict:
        out = {"kind": self.kind, "value": float(self.value), "n": int(self.n),
               "multipliers": [[float(m.real), float(m.imag)] for m in self.multipliers],
               "located": self.located}
        if self.frequency is not None:
            out["frequency"] = float(self.frequency)
        if self.detail:
            out["detail"] = self.detail
        return out


@dataclass
class Branch:
    """A branch of period-``n`` orbits; ``children``: the period-2n branches switched to at its period doublings."""

    n: int
    points: list[BranchPoint] = field(default_factory=list)
    bifurcations: list[Bifurcation] = field(default_factory=list)
    children: list[Branch] = field(default_factory=list)
    status: str = "ok"
    message: str | None = None
    tangent_runs: int = 0
    state_runs: int = 0
    own_tests: dict = field(default_factory=dict, repr=False)  # tests of this branch only (a switched branch's rejoin)

    @property
    def values(self) -> np.ndarray:
        return np.array([pt.value for pt in self.points])

    @property
    def states(self) -> np.ndarray:
        return np.array([pt.state for pt in self.points])

    @property
    def multipliers(self) -> np.ndarray:
        return np.array([pt.multipliers for pt in self.points])

    @property
    def stable(self) -> np.ndarray:
        return np.array([pt.stable for pt in self.points], dtype=bool)

    def all_branches(self) -> list[Branch]:
        """This branch and every branch switched to from it, depth first."""
        out = [self]
        for c in self.children:
            out.extend(c.all_branches())
        return out

    def all_bifurcations(self) -> list[Bifurcation]:
        return [b for br in self.all_branches() for b in br.bifurcations]


def fold_test(mult: np.ndarray) -> float:
    return float(np.prod(mult - 1.0).real)


def flip_test(mult: np.ndarray) -> float:
    return float(np.prod(mult + 1.0).real)


def torus_test(mult: np.ndarray) -> float:
    m = np.asarray(mult)
    i, j = np.triu_indices(m.size, 1)
    return float(np.prod(m[i] * m[j] - 1.0).real) if i.size else 1.0


BUILTIN_TESTS = {"fold": fold_test, "period-doubling": flip_test, "neimark-sacker": torus_test}


class _Continuer:
    """The continuation state shared by a branch and the branches switched to from it."""

    def __init__(self, pmap: ShootingMap, p_of: Callable[[float], np.ndarray], v0: float, to: float, *, step: float,
                 min_step: float, max_step: float, max_points: int, tol: float, tests: dict, switch: bool,
                 max_period_n: int, progress: Callable | None) -> None:
        self.pmap = pmap
        self.p_of = p_of
        self.v0 = float(v0)
        self.span = float(to) - float(v0)
        self.step, self.min_step, self.max_step = step, min_step, max_step
        self.max_points = max_points
        self.tol = tol
        self.tests = tests
        self.switch = switch
        self.max_period_n = max_period_n  # the largest period n switched to
        self.progress = progress
        self.rejoined: list[tuple[int, float]] = []  # (period n, value) where a switched branch came back down
        self.branch_points: list[tuple[int, float, np.ndarray]] = []  # (n, value, state) of those switched at
        self._fine: dict[int, ShootingMap] = {}
        self._crossed: np.ndarray | None = None  # a branch point crossed in the step being detected

    # ---- parameter --------------------------------------------------------
    def value(self, m: float) -> float:
        return self.v0 + m * self.span

    def p(self, m: float) -> np.ndarray | None:
        try:
            return np.asarray(self.p_of(self.value(m)), dtype=float)
        except ValueError:  # the parameter left the model's valid range
            return None

    def evaluate(self, pmap: ShootingMap, y: np.ndarray, m: float, monodromy: bool = True) -> Evaluation:
        p = self.p(m)
        if p is None:
            return Evaluation(np.full(y.size, np.nan), None, None, "invalid-parameter",
                              f"the model refuses the parameter value {self.value(m):.10g}")
        if monodromy and pmap.has_sensitivity:
            d = self.direction(m)
            if d is not None:
                return pmap(y, p, monodromy, direction=d)
        return pmap(y, p, monodromy)

    def direction(self, m: float) -> np.ndarray | None:
        """``dp/dm`` at ``m``: a central difference of ``p_of`` (exact for a parameter that enters linearly,
        as an index does), one-sided where the model refuses one side; None where it refuses both."""
        v = self.value(m)
        h = 1e-6 * max(1.0, abs(v))
        try:
            hi = np.asarray(self.p_of(v + h), dtype=float)
        except ValueError:
            hi, h_hi = None, 0.0
        else:
            h_hi = h
        try:
            lo = np.asarray(self.p_of(v - h), dtype=float)
        except ValueError:
            lo, h_lo = None, 0.0
        else:
            h_lo = h
        if hi is None and lo is None:
            return None
        if hi is None or lo is None:
            centre = self.p(m)
            if centre is None:
                return None
            hi, h_hi = (centre, 0.0) if hi is None else (hi, h_hi)
            lo, h_lo = (centre, 0.0) if lo is None else (lo, h_lo)
        return (hi - lo) / (h_hi + h_lo) * self.span

    def dF_dm(self, pmap: ShootingMap, y: np.ndarray, m: float, at: Evaluation, central: bool = False) -> np.ndarray | None:
        if at.dp is not None:  # integrated with the monodromy (:mod:`.kernels`): exact, and no extra run
            return at.dp
        if central:  # a location's trial point: second order (near a branch point an inexact column stalls Newton)
            hi = self.evaluate(pmap, y, m + DM, monodromy=False)
            lo = self.evaluate(pmap, y, m - DM, monodromy=False)
            if hi.ok and lo.ok:
                return (hi.value - lo.value) / (2.0 * DM)
        h = DM if m + DM <= 1.0 + 1e-12 else -DM  # stay inside the interval where the model may end
        ev = self.evaluate(pmap, y, m + h, monodromy=False)
        if not ev.ok:
            ev = self.evaluate(pmap, y, m - h, monodromy=False)
            h = -h
            if not ev.ok:
                return None
        return (ev.value - at.value) / h

    # ---- corrector and tangent ---------------------------------------------
    def converged(self, ev: Evaluation, y: np.ndarray) -> bool:
        return ev.ok and residual_of(ev, y) <= self.tol * max(1.0, float(np.max(np.abs(y))))

    def correct_chord(self, pmap: ShootingMap, z_pred: np.ndarray, t: np.ndarray, M: np.ndarray, Fm: np.ndarray):
        """The march's corrector: chord steps on (F, t.(z - z_pred)) = 0 from z_pred with the last point's
        ``[M - I | dF/dm]``, Broyden-updated, each iterate a state-only run; the iterate expected to converge
        (or found converged) is evaluated with its monodromy (and parameter column), which then replaces the
        matrix. (z, evaluation, steps) as :meth:`correct`.
        """
        size = z_pred.size - 1
        A = np.zeros((size + 1, size + 1))
        A[:size, :size] = M - np.eye(size)
        A[:size, size] = Fm
        A[size] = t
        z = z_pred.copy()
        last = math.inf
        z_prev = F_prev = None
        ev = None
        full = False  # whether the next evaluation is a run with the monodromy
        confirming = False  # whether that run checks an iterate that converged on a state-only run
        newton_only = False  # the runs with and without the monodromy disagree beyond tol: Newton from here
        steps = 0  # chord steps taken (the step-size control's count)
        for it in range(MAX_CHORD + 2):
            ev = self.evaluate(pmap, z[:size], z[size], monodromy=full)
            if not ev.ok:
                return None, ev, it
            F = ev.value - z[:size]
            res = float(np.max(np.abs(F)))
            bound = self.tol * max(1.0, float(np.max(np.abs(z[:size]))))
            if res <= bound:
                if full:
                    return z, ev, steps
                full = confirming = True  # converged on a state-only run: the same iterate with its monodromy
                continue
            if confirming:
                # The run with the monodromy takes its own step sizes (its error control includes the tangent
                # vectors), so the two maps differ by their integration errors; where that exceeds tol (a
                # long period n, an unstable orbit) alternating between them never settles. Newton's method
                # on the one map (a run with the monodromy at every iterate) does.
                newton_only = True
            confirming = False
            if steps >= MAX_CHORD or res > 2.0 * last:
                return None, ev, steps
            if full:  # the exact matrix at this iterate
                A[:size, :size] = ev.monodromy - np.eye(size)
                if ev.dp is not None:
                    A[:size, size] = ev.dp
            elif z_prev is not None:  # Broyden's update of the F rows along the last step
                dz = z - z_prev
                A[:size] += np.outer(F - F_prev - A[:size] @ dz, dz) / float(dz @ dz)
            # the next residual expected below a tenth of the tolerance (the last rate, at least linear): that
            # iterate is evaluated with its monodromy at once
            full = newton_only or (math.isfinite(last) and res * (res / last) <= 0.1 * bound)
            last, z_prev, F_prev = res, z, F
            try:
                z = z + np.linalg.solve(A, np.concatenate([-F, [-float(t @ (z - z_pred))]]))
            except np.linalg.LinAlgError:
                return None, ev, steps
            steps += 1
        return None, ev, steps

    def correct(self, pmap: ShootingMap, z_pred: np.ndarray, t: np.ndarray, Fm: np.ndarray, tight: bool = False):
        """Newton on (F, t.(z - z_pred)) = 0 from z_pred; (z, evaluation, steps) or (None, failed evaluation, steps).

        ``tight`` (a location's trial point): go on to LOCATE_TOL, and accept a residual that stalls
        below the branch's tolerance (the map's own reproducibility) instead of failing.
        """
        z = z_pred.copy()
        size = z.size - 1
        last = math.inf
        ev = None
        z_last, ev_last = z, None  # the previous iterate (tight: a stalled residual keeps the better of two)
        for it in range(MAX_CORRECTOR + (4 if tight else 0) + 1):
            ev = self.evaluate(pmap, z[:size], z[size])
            if not ev.ok:
                return None, ev, it
            res = residual_of(ev, z[:size])
            scale = max(1.0, float(np.max(np.abs(z[:size]))))
            if tight:
                if res <= LOCATE_TOL * scale:
                    return z, ev, it
                if res <= self.tol * scale and (res > 0.3 * last or it >= MAX_CORRECTOR):
                    return (z, ev, it) if res <= last else (z_last, ev_last, it)
                z_last, ev_last = z, ev
            elif self.converged(ev, z[:size]):
                return z, ev, it
            if it >= MAX_CORRECTOR + (4 if tight else 0) or res > 2.0 * last:
                return None, ev, it
            last = res
            if it > 0 or Fm is None or tight:
                # Newton's own column: at a branch point the derivative taken at the start point vanishes.
                Fm = self.dF_dm(pmap, z[:size], z[size], ev, central=True)
                if Fm is None:
                    return None, ev, it
            A = np.zeros((size + 1, size + 1))
            A[:size, :size] = ev.monodromy - np.eye(size)
            A[:size, size] = Fm
            A[size] = t
            rhs = np.concatenate([-(ev.value - z[:size]), [-float(t @ (z - z_pred))]])
            try:
                z = z + np.linalg.solve(A, rhs)
            except np.linalg.LinAlgError:
                return None, ev, it
        return None, ev, MAX_CORRECTOR

    @staticmethod
    def tangent(M: np.ndarray, Fm: np.ndarray, t_prev: np.ndarray) -> np.ndarray:
        size = M.shape[0]
        A = np.zeros((size + 1, size + 1))
        A[:size, :size] = M - np.eye(size)
        A[:size, size] = Fm
        A[size] = t_prev
        try:
            t = np.linalg.solve(A, np.concatenate([np.zeros(size), [1.0]]))
        except np.linalg.LinAlgError:
            _, _, vt = np.linalg.svd(A[:size])
            t = vt[-1]
        t /= np.linalg.norm(t)
        return t if t @ t_prev >= 0 else -t

    @staticmethod
    def predict(z: np.ndarray, t: np.ndarray, bend: np.ndarray | None, ds: float) -> np.ndarray:
        """The predictor: along the tangent, plus the branch's bending ``0.5 ds^2 dt/ds`` when known.

        The second-order term takes the predictor's error from O(ds^2) to O(ds^3), which saves a Newton
        step (a run with the monodromy) at most points of a smooth branch.
        """
        return z + ds * t if bend is None else z + ds * t + (0.5 * ds * ds) * bend

    @staticmethod
    def bend(z_a: np.ndarray, t_a: np.ndarray, z_b: np.ndarray, t_b: np.ndarray) -> np.ndarray | None:
        """``dt/ds`` over the step from ``z_a`` to ``z_b`` (unit tangents ``t_a``, ``t_b``), or None where
        the tangent turned by more than ~11 degrees (a fold or a branch point near: no extrapolation)."""
        ds = float(np.linalg.norm(z_b - z_a))
        if ds == 0.0 or float(t_a @ t_b) < 0.98:
            return None
        return (t_b - t_a) / ds

    # ---- points -----------------------------------------------------------
    def point(self, pmap: ShootingMap, z: np.ndarray, ev: Evaluation) -> BranchPoint:
        size = z.size - 1
        mult, vec = spectrum(ev.monodromy)
        return BranchPoint(value=self.value(z[size]), state=pmap.full(z[:size]), multipliers=mult, eigenvectors=vec,
                           acc=None if ev.acc is None else np.array(ev.acc), residual=residual_of(ev, z[:size]))

    def test_values(self, pt: BranchPoint, branch: Branch | None = None) -> dict[str, float]:
        tests = {**self.tests, **(branch.own_tests if branch is not None else {})}
        return {name: float(fn(pt.multipliers if name in BUILTIN_TESTS else pt)) for name, fn in tests.items()}

    # ---- one branch ---------------------------------------------------------
    def run(self, pmap: ShootingMap, z: np.ndarray, ev: Evaluation, t_prev: np.ndarray, branch: Branch) -> Branch:
        size = z.size - 1
        Fm = self.dF_dm(pmap, z[:size], z[size], ev)
        if Fm is None:
            branch.status, branch.message = "invalid-parameter", "the parameter derivative could not be formed at the start"
            return branch
        t = self.tangent(ev.monodromy, Fm, t_prev)
        pt = self.point(pmap, z, ev)
        branch.points.append(pt)
        tv = self.test_values(pt, branch)
        ds = self.step
        bend = None  # dt/ds from the last step: the predictor's second-order term (None: a straight predictor)
        while len(branch.points) < self.max_points:
            z_pred = self.predict(z, t, bend, ds)
            if CHORD and not pmap.discrete:
                z_new, ev_new, iters = self.correct_chord(pmap, z_pred, t, ev.monodromy, Fm)
                if z_new is None and ev_new is not None and ev_new.ok:
                    # The chord's matrix is the last point's: near a branch point (where [M - I | dF/dm; t] loses
                    # rank) it may not serve; Newton's, refreshed at each iterate, before a shorter step. The step
                    # is then not lengthened.
                    z_new, ev_new, iters = self.correct(pmap, z_pred, t, Fm)
                    iters = max(iters, CHORD_GROW + 1)
            else:
                z_new, ev_new, iters = self.correct(pmap, z_pred, t, Fm)
            Fm_new = None if z_new is None else self.dF_dm(pmap, z_new[:size], z_new[size], ev_new)
            t_new = None if Fm_new is None else self.tangent(ev_new.monodromy, Fm_new, t)
            if t_new is not None and ds * 0.6 >= self.min_step:
                # Not right beside a multiplier +1: at a branch point the null space of [M - I | dF/dm] is two-
                # dimensional and the tangent computed at a point next to it ill-conditioned (it may point along
                # the other branch). A point there is taken a shorter step away instead.
                mu_new = spectrum(ev_new.monodromy)[0]
                g_old, g_new = fold_test(branch.points[-1].multipliers), fold_test(mu_new)
                if abs(g_new) < BESIDE * abs(g_old) and np.min(np.abs(mu_new - 1.0)) < BP_NEAR_ONE:
                    ds *= 0.6
                    continue
            if t_new is None or t_new @ t < 0.9:
                if ds * 0.5 < self.min_step:
                    at = f"the branch stops at {self.value(z[size]):.10g}"
                    if ev_new is not None and not ev_new.ok:
                        branch.status, branch.message = ev_new.status, f"{ev_new.message}; {at}"
                    else:
                        if z_new is None:
                            why = "the corrector did not converge"
                        elif t_new is None:
                            why = "the parameter derivative could not be formed"
                        else:
                            why = "the tangent turned by more than 25 degrees"
                        branch.status, branch.message = "step-too-small", (
                            f"{why} down to the smallest step ({self.min_step:.3g}); {at}")
                    break
                ds *= 0.5
                continue
            leaving = not (-1e-12 <= z_new[size] <= 1.0 + 1e-12)
            if leaving:
                bound = 1.0 if z_new[size] > 1.0 else 0.0
                w = (bound - z[size]) / (z_new[size] - z[size])
                y_b = z[:size] + w * (z_new[:size] - z[:size])
                p_b = self.p(bound)
                if p_b is None:
                    branch.status, branch.message = "invalid-parameter", (
                        f"the model refuses the end value {self.value(bound):.10g}; "
                        f"the branch stops at {self.value(z[size]):.10g}")
                    break
                y_b, ev_b, st, _, msg = newton(pmap, y_b, p_b, tol=self.tol, max_iter=MAX_CORRECTOR)
                if st != "ok":
                    branch.status, branch.message = st, (
                        f"no orbit at the end value {self.value(bound):.10g} ({msg}); "
                        f"the branch stops at {self.value(z[size]):.10g}")
                    break
                # the end state, where a next run starts from, to the residual the map allows (one run more)
                refined = self.fixed_parameter_orbit(pmap, y_b, bound)
                if refined is not None:
                    y_b, ev_b = refined
                z_new, ev_new = np.concatenate([y_b, [bound]]), ev_b
                t_new = t
            pt_new = self.point(pmap, z_new, ev_new)
            tv_new = self.test_values(pt_new, branch)
            self._crossed = None
            rejoins, ends = self.detect(pmap, branch, z, t, Fm, tv, z_new, t_new, tv_new)
            if self._crossed is not None and not leaving:
                # A branch point crossed: near it the arclength corrector may have landed on the other branch
                # (a pitchfork's arm can be nearly tangent to the branch in the scaled unknowns). The point is
                # found again at its parameter value, which the branch crosses monotonically there, from the
                # branch point along the arriving tangent: the arms are then much farther (as the square root
                # of the parameter's distance) than the branch.
                seat = self.reseat(pmap, self._crossed, t, z_new)
                if seat is not None:
                    z_new, ev_new, Fm_new, t_new = seat
                    pt_new = self.point(pmap, z_new, ev_new)
                    tv_new = self.test_values(pt_new, branch)
            branch.points.append(pt_new)
            if self.progress is not None:
                self.progress(branch.n, pt_new.value)
            if leaving:
                break
            if ends:
                branch.message = ends
                break
            if rejoins:
                branch.message = f"rejoins the period-{pmap.n // 2} branch at {rejoins:.10g} (where that one doubles)"
                break
            # maps: a straight predictor (a corrector step costs no integration there, and the points stay as before)
            bend = None if self._crossed is not None or pmap.discrete else self.bend(z, t, z_new, t_new)
            z, ev, t, Fm, tv = z_new, ev_new, t_new, Fm_new, tv_new
            grow, shrink = (CHORD_GROW, CHORD_SHRINK) if CHORD and not pmap.discrete else (2, 5)
            ds = min(ds * 1.5, self.max_step) if iters <= grow else (ds * 0.6 if iters >= shrink else ds)
            ds = max(ds, self.min_step)
        else:
            branch.message = f"max_points ({self.max_points}) reached at {branch.points[-1].value:.10g}"
        branch.tangent_runs += pmap.tangent_runs
        branch.state_runs += pmap.state_runs
        return branch

    # ---- bifurcations -----------------------------------------------------
    def detect(self, pmap, branch, z_a, t_a, Fm_a, tv_a, z_b, t_b, tv_b) -> tuple[float | None, str | None]:
        """Locate and record the bifurcations between two points.

        Returns (the value where a switched branch rejoins, if it does; why the branch ends here, if it does).
        """
        size = z_a.size - 1
        rejoins, ends = None, None
        for name in {**self.tests, **branch.own_tests}:
            ga, gb = tv_a[name], tv_b[name]
            if not (math.isfinite(ga) and math.isfinite(gb)) or ga * gb >= 0:
                continue
            # A multiplier through +1 with the parameter monotone: a branch point, located from orbits at fixed
            # parameters around it (branch_point_from_afar, offsets 1e-3 of the step), centred where the fold test
            # interpolated between the two points vanishes, then again around that first estimate (the offsets
            # grown from a far centre leave it less accurate). Only where that fails is the centre located on the
            # arclength first (its trial points' Newton converges only linearly there: the corrector loses rank).
            crossing = name == "fold" and t_a[size] * t_b[size] > 0
            near = None
            if crossing:
                w = ga / (ga - gb)
                z_c = z_a + w * (z_b - z_a)
                h = 1e-3 * abs(float(np.linalg.norm(z_b - z_a)) * t_a[size])
                # the first estimate from orbits at the branch's own tolerance (it only centres the second)
                near = self.branch_point_from_afar(pmap, z_c, t_a, h, tight=False)
                if near is not None:  # again from there at the location's tolerance, the offsets back at h
                    z_c = np.concatenate([near.state[pmap.free], [(near.value - self.v0) / self.span]])
                    near = self.branch_point_from_afar(pmap, z_c, t_a, h)
            if near is not None:
                best, located = (None, None, near), True
            else:
                best, located = self.locate(pmap, name, z_a, t_a, Fm_a, ga, z_b, gb, branch)
            if best is None:
                continue
            zs, evs, pt = best
            if zs is None:
                zs = np.concatenate([pt.state[pmap.free], [(pt.value - self.v0) / self.span]])
            if not -1e-12 <= zs[size] <= 1.0 + 1e-12:
                continue  # between a point and its landing on the boundary: outside the interval asked for
            mult = pt.multipliers
            kind, freq, detail = name, None, None
            if name == "fold":
                if t_a[size] * t_b[size] > 0:
                    kind, detail = "branch-point", "a multiplier crosses +1 without a turn of the branch"
                    if near is None:
                        h = 1e-3 * abs(float(np.linalg.norm(z_b - z_a)) * t_a[size])
                        near = self.branch_point_from_afar(pmap, zs, t_a, h)
                    if near is not None:
                        pt = near
                        mult = pt.multipliers
                        zs = np.concatenate([pt.state[pmap.free], [(pt.value - self.v0) / self.span]])
                    self._crossed = zs
            elif name == "rejoin":
                # A switched branch back on the period-n orbit (a bubble between two doublings): going on would
                # retrace its mirror half. Stop, and do not switch again at the doubling there. Near the pitchfork
                # the corrector may land on the period-n orbit itself, so the point is the period-n orbit's
                # doubling, located on that orbit by the secant method.
                kind, detail = "branch-point", f"the period-{pmap.n} branch rejoins the period-{pmap.n // 2} orbit"
                exact = self.half_doubling(pmap.with_n(pmap.n // 2), z_a, z_b)
                if exact is not None:
                    pt = exact
                rejoins = pt.value
                self.rejoined.append((pmap.n // 2, pt.value))
            elif name == "neimark-sacker":
                i, j = np.triu_indices(mult.size, 1)
                k = int(np.argmin(np.abs(mult[i] * mult[j] - 1.0)))
                mu = mult[i[k]]
                if abs(mu.imag) <= 1e-6 * max(1.0, abs(mu)) or abs(mult[i[k]] - np.conj(mult[j[k]])) > 1e-3 * abs(mu):
                    continue  # a real pair with product 1: a neutral saddle, no bifurcation
                freq = abs(math.atan2(mu.imag, mu.real)) / (2.0 * math.pi * pmap.n)
            elif name not in BUILTIN_TESTS:
                detail = getattr({**self.tests, **branch.own_tests}[name], "detail", None)
            bif = Bifurcation(kind=kind, value=pt.value, n=pmap.n, state=pt.state, multipliers=mult, frequency=freq,
                              detail=detail, located=located)
            branch.bifurcations.append(bif)
            if name == "fold" and kind == "branch-point":
                self.switch_at_branch_point(pmap, zs, t_a, bif, branch)
            if name == "period-doubling" and self.switch and 2 * pmap.n <= self.max_period_n:
                if any(m == pmap.n and abs(v - pt.value) <= 1e-5 * max(abs(pt.value), 1e-300) for m, v in self.rejoined):
                    bif.detail = f"its period-{2 * pmap.n} branch is the one followed from the other end"
                    continue
                child = self.switch_branch(pmap, zs, pt)
                if child is not None:
                    branch.children.append(child)
        fold_a, fold_b = tv_a.get("fold", math.nan), tv_b.get("fold", math.nan)
        if rejoins is None and t_a[size] * t_b[size] < 0 and fold_a * fold_b > 0:
            ends = self.branch_point_from_an_arm(pmap, branch, z_a, t_a, Fm_a, z_b, t_b)
        return rejoins, ends

    def reseat(self, pmap: ShootingMap, zs: np.ndarray, t: np.ndarray, z_new: np.ndarray):
        """The branch's point at ``z_new``'s parameter, found from the branch point ``zs`` along ``t``:
        (z, evaluation, dF/dm, tangent), or None when ``z_new`` already is that point (or it fails)."""
        size = zs.size - 1
        if abs(t[size]) < 1e-9:
            return None
        m = z_new[size]
        r = self.fixed_parameter_orbit(pmap, zs[:size] + (m - zs[size]) / t[size] * t[:size], m)
        if r is None:
            return None
        y, ev = r
        if np.max(np.abs(y - z_new[:size])) <= 1e3 * self.tol * max(1.0, float(np.max(np.abs(y)))):
            return None
        z = np.concatenate([y, [m]])
        Fm = self.dF_dm(pmap, y, m, ev)
        if Fm is None:
            return None
        return z, ev, Fm, self.tangent(ev.monodromy, Fm, t)

    def fixed_parameter_orbit(self, pmap: ShootingMap, y: np.ndarray, m: float,
                              tol: float = LOCATE_TOL) -> tuple[np.ndarray, Evaluation] | None:
        """Newton at the fixed scaled parameter ``m`` from ``y`` to ``tol`` (or the best residual below the
        branch's tol)."""
        p = self.p(m)
        if p is None:
            return None
        best, best_res, last = None, math.inf, math.inf
        for _ in range(MAX_CORRECTOR + 4):
            ev = pmap(y, p)
            if not ev.ok:
                break
            res = residual_of(ev, y)
            if res < best_res:
                best, best_res = (y.copy(), ev), res
            scale = max(1.0, float(np.max(np.abs(y))))
            if res <= tol * scale or (res <= self.tol * scale and res > 0.3 * last) or res > 2.0 * last:
                break
            last = res
            try:
                y = y + np.linalg.solve(ev.monodromy - np.eye(y.size), -(ev.value - y))
            except np.linalg.LinAlgError:
                break
        if best is None or best_res > self.tol * max(1.0, float(np.max(np.abs(best[0])))):
            return None
        return best

    def branch_point_from_afar(self, pmap, zs, t_a, h, tight: bool = True) -> BranchPoint | None:
        """A branch point crossed by the branch (the parameter monotone through it), from orbits a little away.

        At the branch point itself the two branches cross and every corrector's matrix loses rank; a pitchfork's
        arm can moreover be nearly tangent to the branch in the scaled unknowns, so that an arclength corrector
        lands on it near the crossing. Here the parameter is fixed instead (the arm is then at a distance of
        the order of the square root of the offset): the fold test is evaluated on the branch's orbits at the
        four parameter offsets +-h, +-2h (``h`` in the scaled parameter, at least BP_OFFSET relative: nearer, the
        orbits themselves lose accuracy as M - I becomes singular) around ``zs``
        (``t_a``: the branch's tangent there; the orbits integrated at the location's tolerance unless not
        ``tight``), and the zero, the state and the multipliers there come from the cubic through
        them (interpolation error of order h^4). None if one of them fails.
        """
        size = zs.size - 1
        fine = self.fine(pmap) if tight else pmap
        tm = t_a[size] if abs(t_a[size]) > 1e-12 else 1e-12
        h = max(h, BP_OFFSET * max(abs(self.value(zs[size])), 1e-300) / max(abs(self.span), 1e-300))
        offsets = np.array([-2.0, -1.0, 1.0, 2.0])
        centre = zs
        for _ in range(4):  # the zero outside +-2h: the cubic's nearest real zero is the next centre, h x 4
            ys, gs = [], []
            for o in offsets:
                m = centre[size] + o * h
                r = self.fixed_parameter_orbit(fine, centre[:size] + (o * h / tm) * t_a[:size], m,
                                               tol=LOCATE_TOL if tight else self.tol)
                if r is None:
                    return None
                ys.append(r[0])
                gs.append(fold_test(spectrum(r[1].monodromy)[0]))
            ys, gs = np.array(ys), np.array(gs)
            real = [r.real for r in np.roots(np.polyfit(offsets, gs, 3)) if abs(r.imag) < 1e-9]
            inside = [x for x in real if -2.0 <= x <= 2.0]
            if len(inside) == 1:
                x = inside[0]
                w = np.array([np.prod([(x - oj) / (oi - oj) for oj in offsets if oj != oi]) for oi in offsets])
                m = centre[size] + x * h
                y = w @ ys
                ev = fine(y, self.p(m))
                return self.point(fine, np.concatenate([y, [m]]), ev) if ev.ok else None
            if not real or inside:
                return None
            x = min(real, key=abs)
            k = int(np.argmin(np.abs(offsets - x)))
            centre = np.concatenate([ys[k] + ((x - offsets[k]) * h / tm) * t_a[:size], [centre[size] + x * h]])
            h *= 4.0
        return None

    def branch_point_from_an_arm(self, pmap, branch, z_a, t_a, Fm_a, z_b, t_b) -> str | None:
        """The parameter turns between two points without a multiplier crossing +1: a branch point met on an arm?

        On an arm of a pitchfork (the asymmetric orbit of a symmetric system) the branch reaches the branch
        point with the parameter at an extreme and a multiplier touching +1 (without crossing it), and goes on
        along the other arm (the mirror orbit). The turn is located as a fold is (the zero of the tangent's
        parameter component); it is a branch point when a multiplier is within BP_NEAR_ONE of +1 there.
        Returns why the branch ends (it is not followed onto the other arm), or None.
        """
        size = z_a.size - 1
        # Near a branch point the corrector is ill-conditioned (the extended Jacobian loses rank there), so
        # this turn is located at the branch's own tolerance only; the branch point itself is located tightly
        # on the other branch (the symmetric orbit), where a multiplier crosses +1.
        best, located = self.locate(pmap, "turn", z_a, t_a, Fm_a, float(t_a[size]), z_b, float(t_b[size]), branch,
                                    g_of=lambda z, ev, pt: self.parameter_slope(pmap, z, ev, t_a), tight=False)
        if best is None:
            return None
        zs, _, pt = best
        if not -1e-12 <= zs[size] <= 1.0 + 1e-12:
            return None
        mult = pt.multipliers
        if np.min(np.abs(mult - 1.0)) > BP_NEAR_ONE:
            return None  # not at +1: nothing this test knows (two folds in one step would change no sign either)
        bif = Bifurcation(kind="branch-point", value=pt.value, n=pmap.n, state=pt.state, multipliers=mult,
                          detail="met on an arm: the parameter turns with a multiplier touching +1 "
                                 "(a pitchfork's other arm, the mirror orbit in a symmetric system, goes on from here)",
                          located=located)
        branch.bifurcations.append(bif)
        self.switch_at_branch_point(pmap, zs, t_a, bif, branch, refine=True)  # located again on the other branch
        return (f"meets the branch point at {bif.value:.10g} on an arm of it; its other arm (the mirror orbit in a "
                f"symmetric system) is not followed")

    def null_directions(self, pmap: ShootingMap, zs: np.ndarray, t_arrive: np.ndarray):
        """At a branch point: (evaluation, dF/dm, the null vector v of M - I, the unit null direction of
        [M - I | dF/dm] orthogonal to ``t_arrive``), or None."""
        size = zs.size - 1
        ev0 = self.evaluate(pmap, zs[:size], zs[size])
        if not ev0.ok:
            return None
        Fm = self.dF_dm(pmap, zs[:size], zs[size], ev0, central=True)
        if Fm is None:
            return None
        M_I = ev0.monodromy - np.eye(size)
        _, _, vt = np.linalg.svd(np.hstack([M_I, Fm[:, None]]))
        N = vt[-2:].T
        c = N.T @ t_arrive
        ortho = N @ np.array([-c[1], c[0]])
        return ev0, Fm, np.linalg.svd(M_I)[2][-1], ortho / np.linalg.norm(ortho)

    def switch_at_branch_point(self, pmap: ShootingMap, zs: np.ndarray, t_arrive: np.ndarray, bif: Bifurcation,
                               branch: Branch, refine: bool = False) -> None:
        """Follow the other branch through a located branch point, both ways (see the module docstring)."""
        size = zs.size - 1
        if not self.switch:
            return
        v = bif.value
        if any(m == pmap.n and abs(w - v) <= 1e-7 * max(abs(v), 1e-300) for m, w in self.branch_points):
            bif.detail = (bif.detail or "") + "; its other branch is the one followed from there"
            return
        self.branch_points.append((pmap.n, v))
        dirs = self.null_directions(pmap, zs, t_arrive)
        if dirs is None:
            return
        ev0, _, v, ortho = dirs
        # The null space of [M - I | dF/dm] is two-dimensional at a branch point, and holds both branches'
        # tangents (Kuznetsov, ch. 10; Doedel's AUTO notes). Tried in turn: (v, 0), v the null vector of M - I
        # (a pitchfork's arm leaves along it exactly: the parameter moves only to second order), and the null
        # direction orthogonal to the arriving tangent (AUTO's choice; the symmetric branch from an arm).
        candidates = [np.concatenate([v, [0.0]]), ortho]
        t1 = t_arrive / np.linalg.norm(t_arrive)
        first = self.point(pmap, zs, ev0)
        started: list[tuple[float, np.ndarray]] = []
        starts: list[tuple[np.ndarray, Evaluation, np.ndarray]] = []
        steps = list(self.step * 0.25 ** np.arange(5))
        for sign in (1.0, -1.0):
            found = None
            for cand in candidates:
                d = sign * cand
                for ds0 in steps:
                    z, ev, _ = self.correct(pmap, zs + ds0 * d, d, None)
                    if z is None or not -1e-12 <= z[size] <= 1.0 + 1e-12:
                        continue
                    # On the arriving branch? Its own point at the same arclength along t1 is then z itself.
                    dz = z - zs
                    z_old, _, _ = self.correct(pmap, zs + (t1 @ dz) * t1, t1, None)
                    if z_old is not None and np.linalg.norm(z - z_old) <= 1e-2 * np.linalg.norm(dz):
                        break  # the corrector went back to the arriving branch: the next candidate
                    found = (z, ev, d)
                    steps.remove(ds0)
                    steps.insert(0, ds0)  # the other side first at the same distance: a mirror image is then exact
                    break
                if found is not None:
                    break
            if found is None:
                continue
            z, ev, d = found
            mult = spectrum(ev.monodromy)[0]
            dv = self.value(z[size]) - bif.value
            rate = (mult - first.multipliers) / dv if dv != 0.0 else mult * math.inf
            if any(dv * w > 0 and np.max(np.abs(rate - r)) <= 0.3 * np.max(np.abs(r)) for w, r in started):
                # A pitchfork: both sides move the parameter the same way, their multipliers leave the branch
                # point's at the same rate: the mirror images of one another (a symmetric system's asymmetric
                # pair). One is followed.
                continue
            started.append((dv, rate))
            starts.append((z, ev, d))
        if refine and starts:
            # The branch point was met on an arm, where it is known to the branch's tolerance only: located
            # again on the other branch, where it is crossed (twice, the second time with offsets 1e-3 of the
            # first, which is the distance to the first point found on it).
            z, ev, d = starts[0]
            Fm = self.dF_dm(pmap, z[:size], z[size], ev, central=True)
            if Fm is not None:
                t = self.tangent(ev.monodromy, Fm, d)
                centre, h = z, abs(z[size] - zs[size]) * 1.5
                for _ in range(2):
                    near = self.branch_point_from_afar(pmap, centre, t, h)
                    if near is None:
                        break
                    centre = np.concatenate([near.state[pmap.free], [(near.value - self.v0) / self.span]])
                    bif.value, bif.state, bif.multipliers, bif.located = near.value, near.state, near.multipliers, True
                    first = near
                    h *= 1e-3
                self.branch_points.append((pmap.n, bif.value))
        for z, ev, d in starts:
            child = Branch(n=pmap.n)
            child.points.append(first)
            branch.children.append(self.run(pmap, z, ev, d, child))

    def half_doubling(self, half: ShootingMap, z_a: np.ndarray, z_b: np.ndarray) -> BranchPoint | None:
        """The period doubling of the period-n orbit near two points of a period-2n branch (secant on mu + 1)."""
        size = z_a.size - 1

        def at(m, y_guess):
            p = self.p(m)
            if p is None:
                return None
            y, ev, st, _, _ = newton(half, y_guess, p, tol=self.tol, max_iter=MAX_CORRECTOR)
            return (y, ev) if st == "ok" else None

        p_a = self.p(z_a[size])
        ev_a = half(z_a[:size], p_a, monodromy=False) if p_a is not None else None
        if ev_a is None or not ev_a.ok:
            return None
        y = 0.5 * (z_a[:size] + ev_a.value)  # between the two halves of the 2n-orbit: near the n-orbit
        m0, m1 = z_a[size], z_b[size] if z_b[size] != z_a[size] else z_a[size] + 1e-6
        r0, r1 = at(m0, y), at(m1, y)
        for _ in range(30):
            if r0 is None or r1 is None:
                return None
            g0, g1 = flip_test(spectrum(r0[1].monodromy)[0]), flip_test(spectrum(r1[1].monodromy)[0])
            if g1 == g0:
                return None
            m2 = m1 - g1 * (m1 - m0) / (g1 - g0)
            if abs(m2 - m1) <= 1e-11 * max(abs(self.value(m2)), 1e-300) / max(abs(self.span), 1e-300):
                r2 = at(m2, r1[0])
                return None if r2 is None else self.point(half, np.concatenate([r2[0], [m2]]), r2[1])
            m0, r0, m1, r1 = m1, r1, m2, at(m2, r1[0])
        return None

    def is_period(self, pmap: ShootingMap, z: np.ndarray) -> bool:
        """Whether the state part of ``z`` is (to 1e3 tol) a fixed point of ``pmap`` at z's parameter."""
        size = z.size - 1
        p = self.p(z[size])
        if p is None:
            return False
        ev = pmap(z[:size], p, monodromy=False)
        return ev.ok and residual_of(ev, z[:size]) <= 1e3 * self.tol * max(1.0, float(np.max(np.abs(z[:size]))))

    def fine(self, pmap: ShootingMap) -> ShootingMap:
        """``pmap`` integrated at the location's tolerance (cached per period n)."""
        key = pmap.n
        if key not in self._fine:
            self._fine[key] = pmap.refined(LOCATE_SOLVER_RTOL, LOCATE_SOLVER_ATOL)
        return self._fine[key]

    def parameter_slope(self, pmap: ShootingMap, z: np.ndarray, ev: Evaluation, t_ref: np.ndarray) -> float:
        """The parameter component of the branch's unit tangent at ``z`` (oriented like ``t_ref``)."""
        size = z.size - 1
        Fm = self.dF_dm(pmap, z[:size], z[size], ev)
        return math.nan if Fm is None else float(self.tangent(ev.monodromy, Fm, t_ref)[size])

    def locate(self, pmap, name, z_a, t_a, Fm_a, ga, z_b, gb, branch, g_of=None, tight=True):
        """Illinois on the arclength between two points; ((z, evaluation, point) closest to the zero, located?).

        Every trial point is corrected onto the branch with the map integrated at the location's
        tolerance (:meth:`fine`) and Newton to LOCATE_TOL; ``g_of(z, ev, pt)`` is the test (default: the
        test function ``name`` of the point). Converged when the parameter is bracketed to LOCATE_RTOL
        relative (and the arclength to 1e-4 of the step, so that a fold's extreme parameter is not confused
        with its two sides), or the arclength to 1e-12 of the step.
        """
        size = z_a.size - 1
        fine = self.fine(pmap) if tight else pmap
        rtol = LOCATE_RTOL if tight else 1e-9
        runs = (fine.tangent_runs, fine.state_runs)
        if g_of is None:
            def g_of(z, ev, pt):
                return self.test_values(pt, branch)[name]
        s_lo, s_hi = 0.0, float(t_a @ (z_b - z_a))
        g_lo, g_hi = ga, gb
        v_lo, v_hi = self.value(z_a[size]), self.value(z_b[size])
        width = abs(s_hi)
        best, best_g = None, math.inf
        side = 0
        located = False
        for _ in range(80):
            s = s_hi - g_hi * (s_hi - s_lo) / (g_hi - g_lo)
            if not (min(s_lo, s_hi) < s < max(s_lo, s_hi)):
                s = 0.5 * (s_lo + s_hi)
            z, ev, _ = self.correct(fine, z_a + s * t_a, t_a, Fm_a, tight=tight)
            if z is None:
                s = 0.5 * (s_lo + s_hi)
                z, ev, _ = self.correct(fine, z_a + s * t_a, t_a, Fm_a, tight=tight)
                if z is None:
                    break
            pt = self.point(fine, z, ev)
            g = g_of(z, ev, pt)
            if not math.isfinite(g):
                break
            if abs(g) < best_g:
                best, best_g = (z, ev, pt), abs(g)
            v = pt.value
            if g == 0.0:
                located = True
                break
            if g * g_hi < 0:
                s_lo, g_lo, v_lo = s_hi, g_hi, v_hi
                s_hi, g_hi, v_hi = s, g, v
                side = 0
            else:
                s_hi, g_hi, v_hi = s, g, v
                if side == 1:
                    g_lo *= 0.5  # Illinois: halve the stale end so that it moves
                side = 1
            dv = abs(v_hi - v_lo)
            ds = abs(s_hi - s_lo)
            scale = max(abs(v), 1e-300)
            if (dv <= rtol * scale and ds <= 1e-4 * width) or ds <= 1e-12 * width:
                located = True
                break
        branch.tangent_runs += fine.tangent_runs - runs[0] if fine is not pmap else 0
        branch.state_runs += fine.state_runs - runs[1] if fine is not pmap else 0
        return best, located

    def switch_branch(self, pmap: ShootingMap, zs: np.ndarray, pt: BranchPoint) -> Branch | None:
        """The period-2n branch born at a located period doubling (see the module docstring)."""
        size = zs.size - 1
        k = int(np.argmin(np.abs(pt.multipliers + 1.0)))
        v = np.real(pt.eigenvectors[:, k])
        v /= np.linalg.norm(v)
        pmap2 = pmap.with_n(2 * pmap.n)
        ev0 = self.evaluate(pmap2, zs[:size], zs[size])
        if not ev0.ok:
            return None
        Fm = self.dF_dm(pmap2, zs[:size], zs[size], ev0)
        if Fm is None:
            return None
        t0 = np.concatenate([v, [0.0]])
        for ds0 in self.step * 0.25 ** np.arange(5):
            z, ev, _ = self.correct(pmap2, zs + ds0 * t0, t0, None)
            if z is None or not 0.0 <= z[size] <= 1.0:
                continue  # the new branch's parameter grows like ds0^2: a shorter first step stays inside
            if self.is_period(pmap, z):
                continue  # the period-n orbit also solves the 2n-fold map: keep only a genuine period-2n orbit
            child = Branch(n=pmap2.n)
            half = pmap

            def rejoin(pt: BranchPoint, _v=v, _half=half) -> float:
                # The two halves of the period-2n orbit differ along v, with opposite signs on the branch's two
                # mirror halves; zero where it is the period-n orbit again.
                y = pt.state[_half.free]
                p = self.p((pt.value - self.v0) / self.span)
                ev = _half(y, p, monodromy=False) if p is not None else None
                return float(_v @ (y - ev.value)) if ev is not None and ev.ok else math.nan

            child.own_tests = {"rejoin": rejoin}
            first = self.point(pmap2, zs, ev0)
            child.points.append(first)
            return self.run(pmap2, z, ev, t0, child)
        return None


def continue_branch(
    system: Flow | ExplicitMap | System | Callable,
    y0: ArrayLike | None = None,
    p: ArrayLike | None = None,
    param: int | Callable[[float], np.ndarray] = 0,
    to: float = 1.0,
    *,
    start: float | None = None,
    period: float | None = None,
    discrete: bool = False,
    n: int = 1,
    jac: Callable | None = None,
    solver: Solver | None = None,
    step: float = 0.02,
    min_step: float | None = None,
    max_step: float | None = None,
    max_points: int = 200,
    tol: float = 1e-8,
    tests: dict[str, Callable] | None = None,
    switch: bool = True,
    max_period: int = 16,
    frozen: Sequence[int] = (),
    progress: Callable[[int, float], None] | None = None,
) -> Branch:
    """The branch of period-``n`` orbits through ``y0`` as ``p[param]`` goes from its value towards ``to``.

    ``system``, ``y0``, ``p``, ``period``, ``discrete``, ``n``,
    ``jac``, ``solver``, ``frozen`` as in :func:`~.shooting.find_orbit`.
    ``param``: the index of the continued entry of ``p``, or a function
    ``value -> p vector`` (for a parameter that enters several entries, as
    the rotor's speed does; then ``start`` gives its first value, and a
    ValueError it raises marks a value the model refuses). ``step``: the
    first arclength step (see the module docstring for the scaling);
    ``min_step`` (default step / 1000), ``max_step`` (default 10 step);
    ``max_points`` per branch. ``tests``: extra test functions
    ``name -> f(BranchPoint) -> float`` whose sign changes are located like
    the built-in ones (a ``detail`` attribute on ``f`` is copied to the
    bifurcation). ``switch``: follow the period-2n branch at each period
    doubling, up to the period n ``max_period``. ``progress(n, value)`` is called
    after each point.

    Returns the :class:`Branch` (its ``children`` hold the switched
    branches); a start that does not converge gives a branch without points,
    its ``status`` and ``message`` saying why. Raises ValueError for
    unusable input.
    """
    for label, v in (("step", step), ("tol", tol)):
        if not (isinstance(v, (int, float)) and v > 0 and math.isfinite(v)):
            raise ValueError(f"{label}: must be a finite number > 0, got {v!r}")
    if isinstance(max_points, bool) or not isinstance(max_points, (int, np.integer)) or max_points < 2:
        raise ValueError(f"max_points: must be an integer >= 2, got {max_points!r}")
    pmap, y0, p0 = make_map(system, y0, p, period=period, discrete=discrete, n=n, jac=jac, solver=solver,
                            frozen=frozen)
    if callable(param):
        if start is None:
            raise ValueError("start: give the parameter's first value when param is a function value -> p")
        p_of, v0 = param, float(start)
    else:
        if isinstance(param, bool) or not isinstance(param, (int, np.integer)) or not 0 <= param < p0.size:
            raise ValueError(f"param: an index into p (0..{p0.size - 1}), got {param!r}")
        i = int(param)
        v0 = float(p0[i]) if start is None else float(start)

        base = p0.copy()

        def p_of(value: float) -> np.ndarray:
            q = base.copy()
            q[i] = value
            return q

    if not math.isfinite(float(to)) or float(to) == v0:
        raise ValueError(f"to: must be a finite value different from the start {v0!r}, got {to!r}")
    all_tests = dict(BUILTIN_TESTS)
    all_tests.update(tests or {})
    c = _Continuer(pmap, p_of, v0, float(to), step=float(step), min_step=float(min_step or step / 1000.0),
                   max_step=float(max_step or 10.0 * step), max_points=int(max_points), tol=float(tol),
                   tests=all_tests, switch=switch, max_period_n=int(max_period), progress=progress)
    branch = Branch(n=pmap.n)
    y = y0[pmap.free]
    p_start = c.p(0.0)
    if p_start is None:
        raise ValueError(f"start: the model refuses the parameter value {v0!r}")
    y, ev, status, _, msg = newton(pmap, y, p_start, tol=tol, max_iter=30)
    if status != "ok":
        branch.status, branch.message = status, f"no orbit found at the start: {msg}"
        return branch
    z = np.concatenate([y, [0.0]])
    t_prev = np.zeros(z.size)
    t_prev[-1] = 1.0
    return c.run(pmap, z, ev, t_prev, branch)
