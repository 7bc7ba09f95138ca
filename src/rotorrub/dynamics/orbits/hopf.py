"""Hopf points of equilibria, their first Lyapunov coefficient, and the cycle branch born there.

Numerical contract:

* **Equilibria** (:func:`equilibrium`): Newton on ``f(y, p) = 0`` with the
  system's Jacobian (its ``jac``, else central differences), converged when
  ``max|f| <= tol max(1, max|y|)`` (``tol`` default 1e-12).
* **Hopf points** (:func:`locate_hopf`): the equilibrium is followed by
  natural continuation in the parameter (each Newton started from the last
  equilibrium); the test is the real part of the critical pair (of the
  eigenvalues with ``|Im| > 1e-9 max(1, |lambda|)``, the one with the largest
  real part). A sign change between two values of the scan (or, without
  ``to``, near ``start``: a secant from ``start``) is located by the
  Illinois method to ``1e-12`` relative in the parameter.
* **First Lyapunov coefficient** (:func:`first_lyapunov_coefficient`):
  Kuznetsov's invariant formula (Elements of Applied Bifurcation Theory,
  3rd ed., eq. 3.20), ``l1 = Re[<p, C(q,q,qbar)> - 2 <p, B(q, A^-1 B(q,qbar))>
  + <p, B(qbar, (2 i omega - A)^-1 B(q,q))>] / (2 omega)`` with ``A q = i omega
  q``, ``A^T p = -i omega p``, ``<q, q> = <p, q> = 1``. The multilinear forms
  ``B`` and ``C`` are second and third central differences of ``f`` along
  real directions, combined by polarisation; the step starts at
  ``1e-3 max(1, max|y|)`` and is divided by 4 until two successive values
  agree to 1e-4 relative (at most 10 steps; nan when none do, ``kind``
  ``degenerate``), so a nonlinearity on a small length scale (the rotor's
  film, 0.005 of a large rub clearance) is resolved. ``l1 < 0``: supercritical (a stable cycle on the
  side where the equilibrium is unstable), ``l1 > 0``: subcritical (an
  unstable cycle beside the stable equilibrium). In this normalisation the
  Cartesian normal form ``z' = (mu + i omega) z + a z |z|^2`` gives
  ``l1 = 2 a / omega``.
* **The start of the cycle branch** (:func:`continue_from_hopf`): at radius
  ``r`` the cycle is ``x0(lambda) + 2 r Re(q e^{i omega t}) + O(r^2)`` at
  ``lambda = lambda_H + delta``, ``delta = -omega l1 r^2 / (d Re mu / d lambda)``
  (the normal form ``w' = (mu(lambda) + c1 |w|^2) w``, ``Re c1 = omega l1``),
  with period ``2 pi / omega``. That predictor is corrected with the phase
  condition and the arclength condition along ``Re q`` (so the corrector
  fixes the size and finds the parameter), then continued by
  :mod:`.cycle_branch`. The branch's ``character`` is read from where it
  goes: its first cycle on the side where the equilibrium is unstable is
  ``supercritical``, on the stable side ``subcritical`` (independent of
  ``l1``, so the two are a check on each other).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..integrate import Solver
from ..maps import Flow
from .cycle_branch import CycleBranch, continuer, parameter_function
from .cycle_map import CycleMap

LOCATE_RTOL = 1e-12
FD_STEP = 1e-3  # the first step of the second and third differences of the Lyapunov coefficient (relative)
FD_TRIES = 10  # steps tried, each a quarter of the last
FD_AGREE = 1e-4  # two successive steps' l1 agree to this (relative): converged


@dataclass
class HopfPoint:
    """A Hopf point: parameter ``value``, equilibrium ``state``, frequency ``omega`` (the flow's time), ...

    ``q``: the critical eigenvector (``A q = i omega q``, ``|q| = 1``, its
    phase chosen so that ``Re q . Im q = 0`` and ``|Re q| >= |Im q|``);
    ``p_adjoint`` with ``<p, q> = 1``; ``crossing``: ``d Re mu / d value``
    of the critical pair (the equilibrium is stable on the side where
    ``crossing * (lambda - value) < 0``); ``l1``: the first Lyapunov
    coefficient; ``located``: the parameter bracketed to 1e-12 relative.
    """

    value: float
    state: np.ndarray
    omega: float
    q: np.ndarray
    p_adjoint: np.ndarray
    crossing: float
    l1: float
    eigenvalues: np.ndarray
    located: bool = True

    @property
    def period(self) -> float:
        return 2.0 * math.pi / self.omega

    @property
    def kind(self) -> str:
        """``supercritical`` (l1 < 0), ``subcritical`` (l1 > 0), or ``degenerate`` (l1 zero to its accuracy)."""
        if not math.isfinite(self.l1) or abs(self.l1) <= 1e-7 * max(1.0, 1.0 / self.omega):
            return "degenerate"
        return "supercritical" if self.l1 < 0 else "subcritical"

    def summary(self) -> dict:
        return {"value": float(self.value), "omega": float(self.omega), "period": float(self.period),
                "l1": float(self.l1), "crossing": float(self.crossing), "kind": self.kind, "located": self.located}


def equilibrium(cmap: CycleMap, y: np.ndarray, p: np.ndarray, *, tol: float = 1e-12, max_iter: int = 30) -> np.ndarray | None:
    """The equilibrium near ``y`` at parameters ``p`` (Newton), or None."""
    y = np.array(y, dtype=float)
    for _ in range(max_iter):
        f = cmap.rhs(y, p)
        if not np.all(np.isfinite(f)):
            return None
        if np.max(np.abs(f)) <= tol * max(1.0, float(np.max(np.abs(y)))):
            return y
        try:
            y = y - np.linalg.solve(cmap.jacobian(y, p), f)
        except np.linalg.LinAlgError:
            return None
    f = cmap.rhs(y, p)
    return y if np.max(np.abs(f)) <= 1e3 * tol * max(1.0, float(np.max(np.abs(y)))) else None


def critical_pair(J: np.ndarray) -> complex:
    """The eigenvalue with positive imaginary part and the largest real part (nan when none is complex)."""
    w = np.linalg.eigvals(J)
    c = [x for x in w if x.imag > 1e-9 * max(1.0, abs(x))]
    return max(c, key=lambda x: x.real) if c else complex(math.nan, math.nan)


def _multilinear(cmap: CycleMap, x0: np.ndarray, p: np.ndarray, h: float):
    """B(u, v) and C(u, u, v) of f at x0 for complex u, v, by central differences along real directions."""
    f0 = cmap.rhs(x0, p)

    def d2(u):
        return (cmap.rhs(x0 + h * u, p) - 2.0 * f0 + cmap.rhs(x0 - h * u, p)) / (h * h)

    def d3(u):
        return (cmap.rhs(x0 + 2 * h * u, p) - 2.0 * cmap.rhs(x0 + h * u, p) + 2.0 * cmap.rhs(x0 - h * u, p)
                - cmap.rhs(x0 - 2 * h * u, p)) / (2.0 * h ** 3)

    def b_real(u, v):
        # Unit directions (multilinearity puts the norms back): the step is then h along each, whatever |u|, |v|.
        nu, nv = float(np.linalg.norm(u)), float(np.linalg.norm(v))
        if nu == 0.0 or nv == 0.0:
            return np.zeros_like(f0)
        u, v = u / nu, v / nv
        return nu * nv * (d2(u + v) - d2(u - v)) / 4.0

    def B(u, v):
        a1, b1, a2, b2 = u.real, u.imag, v.real, v.imag
        return b_real(a1, a2) - b_real(b1, b2) + 1j * (b_real(a1, b2) + b_real(b1, a2))

    def c3(u):  # C(u, u, u) along the unit direction
        nu = float(np.linalg.norm(u))
        return nu ** 3 * d3(u / nu) if nu > 0.0 else np.zeros_like(f0)

    def c_uuv(u, v):  # C(u, u, v) for real u, v, by polarisation
        nu, nv = float(np.linalg.norm(u)), float(np.linalg.norm(v))
        if nu == 0.0 or nv == 0.0:
            return np.zeros_like(f0)
        u, v = u / nu, v / nv
        return nu * nu * nv * (c3(u + v) - c3(u - v) - 2.0 * c3(v)) / 6.0

    def C_qqqbar(q):
        a, b = q.real, q.imag
        return c3(a) + c_uuv(b, a) + 1j * (c_uuv(a, b) + c3(b))

    return B, C_qqqbar


def first_lyapunov_coefficient(cmap: CycleMap, x0: np.ndarray, p: np.ndarray, omega: float, q: np.ndarray,
                               p_adj: np.ndarray) -> float:
    """Kuznetsov's invariant formula for l1 at the Hopf point (module docstring); ``<q, q> = <p_adj, q> = 1``."""
    A = cmap.jacobian(x0, p)
    n = x0.size
    qb = np.conj(q)

    def at(h: float) -> float:
        B, C = _multilinear(cmap, x0, p, h)
        with np.errstate(all="ignore"):
            r = np.linalg.solve(A, B(q, qb).real.astype(complex))
            s = np.linalg.solve(2j * omega * np.eye(n) - A, B(q, q))
            value = np.vdot(p_adj, C(q)) - 2.0 * np.vdot(p_adj, B(q, r)) + np.vdot(p_adj, B(qb, s))
        return float(value.real / (2.0 * omega))

    # The step must be small against the length over which f is nonlinear (the rotor's bearing clearance in
    # units of a large rub clearance is 0.005): from FD_STEP max(1, max|x0|) down by 4 until two steps agree
    # to FD_AGREE (truncation error falls 16x per step, so agreement means converged), the later one returned.
    h = FD_STEP * max(1.0, float(np.max(np.abs(x0))))
    last = math.nan
    for _ in range(FD_TRIES):
        value = at(h)
        if math.isfinite(value) and math.isfinite(last) and abs(value - last) <= FD_AGREE * max(abs(value), 1e-300):
            return value
        last = value
        h *= 0.25
    return math.nan


def _eigenvectors(A: np.ndarray, omega: float) -> tuple[np.ndarray, np.ndarray]:
    w, v = np.linalg.eig(A)
    q = v[:, int(np.argmin(np.abs(w - 1j * omega)))].astype(complex)
    q /= np.linalg.norm(q)
    # The phase that makes Re q and Im q orthogonal, with the larger real part: Re q is then the start's
    # direction of largest extent (the corrector's arclength row).
    theta = 0.5 * math.atan2(-2.0 * float(q.real @ q.imag), float(q.real @ q.real - q.imag @ q.imag))
    q = q * np.exp(1j * theta)
    if np.linalg.norm(q.real) < np.linalg.norm(q.imag):
        q = q * 1j
    wt, vt = np.linalg.eig(A.T)
    pa = vt[:, int(np.argmin(np.abs(wt + 1j * omega)))].astype(complex)
    pa = pa / np.conj(np.vdot(pa, q))
    return q, pa


def locate_hopf(
    flow: Flow,
    y0: ArrayLike,
    param: int | Callable[[float], np.ndarray] = 0,
    to: float | None = None,
    *,
    p: ArrayLike | None = None,
    start: float | None = None,
    steps: int = 20,
    tol: float = 1e-12,
) -> HopfPoint | None:
    """The Hopf point of the equilibrium near ``y0`` as the parameter goes from ``start`` to ``to`` (module docstring).

    ``flow``: an autonomous :class:`~rotorrub.dynamics.maps.Flow`; ``param``
    and ``start`` as in :func:`~.cycle_branch.continue_cycle`. With ``to``,
    the interval is scanned in ``steps`` equal steps and the first crossing
    located; without it, ``start`` is taken as a Hopf point known roughly
    (to about 1e-3 relative: a located one, such as a linear analysis's
    stability threshold) and refined. Returns None when no equilibrium or no
    crossing is found.
    """
    cmap = CycleMap(flow)
    p_of, v0 = parameter_function(flow, param, p, start)
    y = equilibrium(cmap, flow.check_state(y0), p_of(v0), tol=tol)
    if y is None:
        return None

    def test(v, y_guess):
        q = p_of(v)
        ye = equilibrium(cmap, y_guess, q, tol=tol)
        if ye is None:
            return math.nan, y_guess
        return critical_pair(cmap.jacobian(ye, q)).real, ye

    g0, y = test(v0, y)
    if to is None:
        values = [v0, v0 * (1 + 1e-4) if v0 != 0 else 1e-4]
        g1, y1 = test(values[1], y)
        if not (math.isfinite(g0) and math.isfinite(g1)) or g1 == g0:
            return None
        lo, glo, ylo = v0, g0, y
        hi, ghi, yhi = values[1], g1, y1
        for _ in range(60):  # secant to a bracket
            if glo * ghi < 0:
                break
            v = hi - ghi * (hi - lo) / (ghi - glo)
            gv, yv = test(v, yhi)
            if not math.isfinite(gv):
                return None
            lo, glo, ylo, hi, ghi, yhi = hi, ghi, yhi, v, gv, yv
            if gv == 0.0:
                break
        else:
            return None
    else:
        grid = np.linspace(v0, float(to), int(steps) + 1)
        lo, glo, ylo = v0, g0, y
        for v in grid[1:]:
            gv, yv = test(float(v), ylo)
            if not math.isfinite(gv):
                return None
            if glo * gv <= 0:
                hi, ghi, yhi = float(v), gv, yv
                break
            lo, glo, ylo = float(v), gv, yv
        else:
            return None
    # Illinois on the bracket [lo, hi]
    located, side = False, 0
    for _ in range(100):
        if ghi == 0.0:
            located = True
            break
        v = hi - ghi * (hi - lo) / (ghi - glo)
        gv, yv = test(v, yhi)
        if not math.isfinite(gv):
            break
        if gv * ghi < 0:
            lo, glo, ylo = hi, ghi, yhi
            side = 0
        elif side == 1:
            glo *= 0.5
        else:
            side = 1
        hi, ghi, yhi = v, gv, yv
        if abs(hi - lo) <= LOCATE_RTOL * max(abs(hi), 1e-300) or gv == 0.0:
            located = True
            break
    return hopf_point(cmap, p_of, hi, yhi, located=located)


def hopf_point(cmap: CycleMap, p_of: Callable[[float], np.ndarray], value: float, y: np.ndarray, *,
               located: bool = True) -> HopfPoint:
    """The Hopf point's eigenvectors, crossing speed and l1 at the located ``value`` (equilibrium near ``y``)."""
    q_par = p_of(value)
    x0 = equilibrium(cmap, y, q_par)
    x0 = y if x0 is None else x0
    A = cmap.jacobian(x0, q_par)
    mu = critical_pair(A)
    omega = float(mu.imag)
    q, pa = _eigenvectors(A, omega)
    dv = 1e-6 * max(1.0, abs(value))
    re = []
    for v in (value + dv, value - dv):
        xe = equilibrium(cmap, x0, p_of(v))
        re.append(critical_pair(cmap.jacobian(x0 if xe is None else xe, p_of(v))).real)
    crossing = (re[0] - re[1]) / (2.0 * dv)
    l1 = first_lyapunov_coefficient(cmap, x0, q_par, omega, q, pa)
    return HopfPoint(value=float(value), state=x0, omega=omega, q=q, p_adjoint=pa, crossing=float(crossing), l1=l1,
                     eigenvalues=np.linalg.eigvals(A), located=located)


def continue_from_hopf(
    flow: Flow,
    hopf: HopfPoint,
    param: int | Callable[[float], np.ndarray] = 0,
    bounds: tuple[float, float] | None = None,
    *,
    p: ArrayLike | None = None,
    radius: float | None = None,
    solver: Solver | None = None,
    step: float = 0.02,
    min_step: float | None = None,
    max_step: float | None = None,
    max_points: int = 200,
    tol: float = 1e-8,
    max_period_ratio: float = 100.0,
    tests: dict[str, Callable] | None = None,
    progress: Callable[[int, float], None] | None = None,
) -> CycleBranch:
    """The branch of limit cycles born at ``hopf`` (from :func:`locate_hopf`), followed inside ``bounds``.

    ``param`` (and ``p``) as given to :func:`locate_hopf`; ``bounds``
    ``(lo, hi)``: the parameter interval the branch is followed in (it must
    contain ``hopf.value``; the side is the bifurcation's, not chosen).
    ``radius``: the start's ``r`` (module docstring; default
    ``1e-3 max(1, max|x0|)``). The other keywords as
    :func:`~.cycle_branch.continue_cycle`, whose contract the branch follows;
    ``step`` is in the same scaled unknowns, the parameter scaled by
    ``hi - lo``. Returns a :class:`~.cycle_branch.CycleBranch` with ``hopf``
    set and ``character`` (``supercritical`` / ``subcritical`` from the side
    the first cycle lies on; None without points).
    """
    cmap = CycleMap(flow, solver)
    p_of, _ = parameter_function(flow, param, p, hopf.value)
    if bounds is None or len(bounds) != 2:
        raise ValueError("bounds: give the parameter interval (lo, hi) the cycle branch is followed in")
    lo, hi = sorted(float(b) for b in bounds)
    vH = float(hopf.value)
    if not (lo < vH < hi):
        raise ValueError(f"bounds: the interval ({lo!r}, {hi!r}) must contain the Hopf point {vH!r}")
    span = hi - lo
    T0 = hopf.period
    c = continuer(cmap, p_of, vH, span, ((lo - vH) / span, (hi - vH) / span), T0, step=step, min_step=min_step,
                  max_step=max_step, max_points=max_points, tol=tol, max_period_ratio=max_period_ratio,
                  progress=progress, tests=tests)
    x0 = hopf.state
    r = float(radius) if radius is not None else 1e-3 * max(1.0, float(np.max(np.abs(x0))))
    # How the equilibrium moves with the parameter (its predictor): -A^-1 df/dlambda.
    dv = 1e-6 * max(1.0, abs(vH))
    dfdv = (cmap.rhs(x0, p_of(vH + dv)) - cmap.rhs(x0, p_of(vH - dv))) / (2.0 * dv)
    dx0 = -np.linalg.solve(cmap.jacobian(x0, p_of(vH)), dfdv)
    direction = np.concatenate([hopf.q.real / np.linalg.norm(hopf.q.real), [0.0, 0.0]])
    branch = CycleBranch(n=1, hopf=hopf)
    known = hopf.kind != "degenerate" and hopf.crossing != 0.0
    z, ev = None, None
    for _ in range(6):
        delta = -hopf.omega * hopf.l1 * r * r / hopf.crossing if known else 0.0
        delta = min(max(delta, lo - vH), hi - vH)
        z_pred = np.concatenate([x0 + delta * dx0 + 2.0 * r * hopf.q.real, [1.0, delta / span]])
        z, ev, _ = c.correct(cmap, z_pred, direction)
        if z is not None and ev.amplitude > 0.1 * r:  # not collapsed back onto the equilibrium
            break
        z = None
        r *= 0.5
    if z is None:
        branch.status = "not-converged" if ev is None or ev.ok else ev.status
        branch.message = f"no cycle found near the Hopf point at {vH:.10g} (radius down to {r:.3g})"
        return branch
    branch = c.run(z, ev, direction, branch)
    if branch.points:
        side = (branch.points[0].value - vH) * hopf.crossing
        branch.character = "supercritical" if side > 0 else "subcritical"
    return branch
