"""Linear synchronous unbalance response: Bode and polar data, API 684 amplification factors, separation margins, clearance speed.

The disk carries the model's synchronous forcing (docs/model.md section 2):
unbalance ``m1 em Omega^2`` and bow ``k r0`` at angle ``-beta``, both turning
with the shaft, i.e. the complex force amplitudes (``f(t) = Re(F e^{i Omega t})``)

    Fx = m1 em Omega^2 + k r0 e^{-i beta},    Fy = -i Fx          [N]

(``--set r0=0`` for unbalance alone). The steady linear response about the
static equilibrium is ``U = (i Omega I - A)^-1 B F`` with the state matrix
``A`` of :func:`rotorrub.rotor.linear.modes.state_matrix` (the model's Jacobian in SI).

Each body's orbit ``x + i y = X+ e^{i Omega t} + X- e^{-i Omega t}`` with
``X+ = (X + i Y)/2``, ``X- = (conj X + i conj Y)/2`` is an ellipse of major
semi-axis ``|X+| + |X-|`` [m] (the amplitude reported). The phase is the lag
[deg, 0-360] of the forward part behind the unbalance (the heavy spot at
angle Omega t): 0 well below a critical speed, 90 at it, 180 well above
for a rotor with unbalance alone.

API 684 amplification factor (half-power method): at a peak of the disk
amplitude at speed Nc, AF = Nc / (N2 - N1) with N1 < Nc < N2 the speeds where
the amplitude is the peak's over sqrt(2) (None where it does not fall that
far on both sides: a critically damped peak). Separation margin [%] from an
operating range [A, B]: 100 (A - Nc)/A for a peak below it, 100 (Nc - B)/B
above it, and inside it the smaller of the two, negative.
"""

from __future__ import annotations

from collections.abc import Callable

import math
import os
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from ..specs.linear import ResponseSpec
from ..params import Params
from ..params.schema import check_params
from ..progress import Progress, Reporter
from .campbell import provenance
from .equilibrium import Equilibrium, equilibrium
from .modes import bodies, state_matrix
from ..modal_results import SpeedGrid
from ..models.model import DISK

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure

_THETA = np.linspace(0.0, 2.0 * np.pi, 2048, endpoint=False)


@dataclass(frozen=True)
class ResponsePoint:
    """Response at one speed [rad/s]: complex amplitudes ``(X, Y)`` [m] of each body and the equilibrium."""

    speed: float
    equilibrium: Equilibrium
    amplitudes: dict[str, tuple[complex, complex]]

    def semi_axis(self, body: str) -> float:
        """Major semi-axis [m] of the body's orbit (0 for a body that does not move)."""
        X, Y = self.amplitudes.get(body, (0j, 0j))
        return float(abs(X + 1j * Y) / 2 + abs(np.conj(X) + 1j * np.conj(Y)) / 2)

    def phase_deg(self, body: str) -> float | None:
        """Lag [deg, 0-360) of the body's forward whirl behind the unbalance; None where it does not move."""
        X, Y = self.amplitudes.get(body, (0j, 0j))
        fwd = (X + 1j * Y) / 2
        if abs(fwd) == 0.0:
            return None
        return float((-math.degrees(np.angle(fwd))) % 360.0)

    def max_relative_radius(self) -> float:
        """Largest |disk - stator| / h [-] over the orbit (static position plus the linear orbit)."""
        p = self.equilibrium.params
        eq = self.equilibrium
        Xd, Yd = self.amplitudes["disk"]
        Xs, Ys = self.amplitudes.get("stator", (0j, 0j))
        e = np.exp(1j * _THETA)
        x = eq.disk[0] - eq.stator[0] + np.real((Xd - Xs) * e)
        y = eq.disk[1] - eq.stator[1] + np.real((Yd - Ys) * e)
        return float(np.sqrt(np.max(x * x + y * y)) / p.h)

    def max_journal_eccentricity(self) -> float | None:
        """Largest |journal| / c [-] over the orbit (static position plus the linear orbit); None for a pinned bearing.

        At 1 or more the linear orbit would cross the bearing wall: the
        linearisation has no meaning there (the film stiffens long before).
        """
        p = self.equilibrium.params
        if "journal" not in self.amplitudes:
            return None
        X, Y = self.amplitudes["journal"]
        e = np.exp(1j * _THETA)
        x = self.equilibrium.journal[0] + np.real(X * e)
        y = self.equilibrium.journal[1] + np.real(Y * e)
        return float(np.sqrt(np.max(x * x + y * y)) / p.c)

    def to_dict(self) -> dict:
        return {
            "speed": self.speed,
            "disk_amplitude": float(self.semi_axis("disk")),
            "disk_phase_deg": self.phase_deg("disk"),
            "journal_amplitude": float(self.semi_axis("journal")),
            "journal_phase_deg": self.phase_deg("journal"),
        }


def response_point(params: Params, speed: float) -> ResponsePoint:
    """Linear unbalance (and bow) response at ``speed`` [rad/s] (module docs)."""
    eq = equilibrium(params, speed)
    A = state_matrix(eq)
    W = float(speed)
    p = params
    F = p.m1 * p.em * W * W + p.k * p.r0 * np.exp(-1j * p.beta)
    moving = bodies(p)
    disk = next(s for s in moving if s.name == DISK)
    b = np.zeros(A.shape[0], complex)
    b[disk.dx] = F / p.m1
    b[disk.dy] = -1j * F / p.m1
    U = np.linalg.solve(1j * W * np.eye(A.shape[0]) - A, b)
    amps = {s.name: (complex(U[s.x]), complex(U[s.y])) for s in moving}
    return ResponsePoint(W, eq, amps)


@dataclass(frozen=True)
class Peak:
    """A response peak: ``speed`` Nc [rad/s], disk ``amplitude`` [m], half-power speeds [rad/s], ``amplification_factor``, ``separation_margin`` [%]."""

    speed: float
    amplitude: float
    half_power: tuple[float, float] | None
    amplification_factor: float | None
    separation_margin: float | None

    def required_margin(self, operating: tuple[float, float]) -> float | None:
        """The separation margin [%] API 617 requires of this peak from ``operating`` (A, B) [rad/s].

        None for a critically damped peak (AF < 2.5 or no half-power points:
        no margin required); 17 (1 - 1/(AF - 1.5)) below the range,
        10 + 17 (1 - 1/(AF - 1.5)) above it; inside the range a peak with
        AF >= 2.5 can meet no margin (the result is still that of the nearer side).
        """
        af = self.amplification_factor
        if af is None or af < 2.5:
            return None
        base = 17.0 * (1.0 - 1.0 / (af - 1.5))
        a, b = operating
        below = self.speed < a or (a <= self.speed <= b and self.speed - a < b - self.speed)
        return base if below else 10.0 + base

    def to_dict(self) -> dict:
        return {"speed": self.speed, "amplification_factor": self.amplification_factor, "separation_margin": self.separation_margin}


def separation_margin(nc: float, operating: tuple[float, float] | None) -> float | None:
    """API 684 separation margin [%] of a peak at ``nc`` [rad/s] from ``operating`` = (A, B) [rad/s] (module docs); None without a range."""
    if operating is None:
        return None
    a, b = operating
    if nc < a:
        return 100.0 * (a - nc) / a
    if nc > b:
        return 100.0 * (nc - b) / b
    return -100.0 * min((nc - a) / a, (b - nc) / b)


def _half_power_side(amp, nc: float, target: float, grid: np.ndarray, direction: int, extend: bool) -> float | None:
    """The speed nearest ``nc`` on one side where ``amp`` falls to ``target``.

    Searched on ``grid`` (the part of the grid between the peak and the
    neighbouring valley, so that a half-power point is never taken from
    beyond another peak) and, with ``extend`` (the peak is the outermost one
    on that side), beyond the grid: down to 0.01 Nc or up to 10 Nc.
    """
    cand = list(grid[::-1]) if direction < 0 else list(grid)
    if extend:
        step = (grid[-1] - grid[0]) / max(len(grid) - 1, 1) if len(grid) > 1 else 0.05 * nc
        last = cand[-1] if cand else nc
        for j in range(1, 400):
            s = last + direction * step * j
            if s <= 0.01 * nc or s >= 10 * nc:
                break
            cand.append(s)
    prev = nc
    for s in cand:
        try:
            v = amp(s)
        except ValueError:  # no equilibrium there (bearing overloaded): the side ends
            return None
        if v < target:
            return brentq(lambda w: amp(w) - target, min(prev, s), max(prev, s), xtol=1e-9 * nc, rtol=1e-12)
        prev = s
    return None


def find_peaks(params: Params, points: list[ResponsePoint], operating: tuple[float, float] | None = None) -> list[Peak]:
    """Interior maxima of the disk amplitude on the grid, each refined to 1e-6 relative, with AF and separation margin.

    A half-power point is looked for only between the peak and the valley
    next to it (AF None where the amplitude does not fall that far there).
    """
    return peaks_of(np.array([p.speed for p in points]), np.array([p.semi_axis("disk") for p in points]),
                    lambda w: response_point(params, w).semi_axis("disk"), operating)


def peaks_of(speeds: np.ndarray, amplitudes: np.ndarray, amplitude_at: Callable[[float], float],
             operating: tuple[float, float] | None = None) -> list[Peak]:
    """The peaks of a response curve: ``amplitudes`` [m] on the grid ``speeds`` [rad/s], ``amplitude_at(w)`` off it.

    Each interior maximum of the grid is refined to 1e-6 relative by a bounded
    scalar search, its half-power points by Brent's method between the peak and
    the valley next to it; the amplification factor (API 684) is None where the
    amplitude does not fall to 1/sqrt(2) of the peak there.
    """
    s, a, amp = speeds, amplitudes, amplitude_at
    n = len(s)
    maxima = [i for i in range(1, n - 1) if a[i] > a[i - 1] and a[i] >= a[i + 1]]
    out = []
    for j, i in enumerate(maxima):
        r = minimize_scalar(lambda w: -amp(w), bounds=(s[i - 1], s[i + 1]), method="bounded", options={"xatol": 1e-6 * s[i]})
        nc, peak = float(r.x), float(-r.fun)
        target = peak / math.sqrt(2.0)
        lo_i = int(np.argmin(a[maxima[j - 1]:i + 1])) + maxima[j - 1] if j > 0 else 0
        hi_i = int(np.argmin(a[i:maxima[j + 1] + 1])) + i if j + 1 < len(maxima) else n - 1
        left = s[lo_i:i + 1][s[lo_i:i + 1] < nc]
        right = s[i:hi_i + 1][s[i:hi_i + 1] > nc]
        lo = _half_power_side(amp, nc, target, left, -1, extend=j == 0)
        hi = _half_power_side(amp, nc, target, right, +1, extend=j + 1 == len(maxima))
        hp = (lo, hi) if lo is not None and hi is not None else None
        af = nc / (hi - lo) if hp is not None else None
        out.append(Peak(nc, peak, hp, af, separation_margin(nc, operating)))
    return out


def clearance_speed(params: Params, points: list[ResponsePoint]) -> float | None:
    """Lowest speed [rad/s] where the disk's linear orbit reaches the rub clearance (max |disk - stator| = h), refined by Brent's method.

    None where it never does on the grid, or already does at its first point (then at or below the range).
    """
    r = [p.max_relative_radius() - 1.0 for p in points]
    if not r or r[0] >= 0.0:
        return None
    for a, b, ra, rb in zip(points, points[1:], r, r[1:], strict=False):
        if ra < 0.0 <= rb:
            return float(brentq(lambda w: response_point(params, w).max_relative_radius() - 1.0, a.speed, b.speed, xtol=1e-6 * b.speed, rtol=1e-12))
    return None


@dataclass(frozen=True)
class ResponseResult(SpeedGrid):
    """The unbalance response over a speed grid (``speeds`` [rad/s]), its peaks and the clearance speed."""

    params: Params
    points: list[ResponsePoint]
    peaks: list[Peak]
    clearance_speed: float | None
    operating: tuple[float, float] | None

    @property
    def beyond_bearing_wall(self) -> list[float]:
        """Speeds [rad/s] where the journal's linear orbit crosses the bearing wall (the linear response is meaningless there)."""
        return [p.speed for p in self.points if (e := p.max_journal_eccentricity()) is not None and e >= 1.0]

    @property
    def touches_at_start(self) -> bool:
        """The disk's orbit already reaches the clearance at the first speed (the clearance speed is then at or below it)."""
        return bool(self.points) and self.points[0].max_relative_radius() >= 1.0

    def to_dict(self) -> dict:
        """The JSON object: ``points``, ``peaks``, ``clearance_speed`` (SI: rad/s, m, deg)."""
        return {"points": [p.to_dict() for p in self.points], "peaks": [k.to_dict() for k in self.peaks], "clearance_speed": self.clearance_speed}

    def to_dataset(self) -> xr.Dataset:
        """xarray Dataset (SI): amplitudes, phases, complex amplitudes (real/imag parts), max |disk - stator|/h; peaks in attributes."""
        import xarray as xr

        pts = self.points
        data = {}
        for body in ("disk", "journal", "stator"):
            if body != "disk" and body not in pts[0].amplitudes:
                continue
            data[f"{body}_amplitude"] = (("speed",), np.array([p.semi_axis(body) for p in pts]), {"units": "m", "long_name": f"major semi-axis of the {body} orbit"})
            data[f"{body}_phase_deg"] = (("speed",), np.array([np.nan if (v := p.phase_deg(body)) is None else v for p in pts]), {"units": "degree", "long_name": "lag behind the unbalance"})
            for k, axis in enumerate("xy"):
                z = np.array([p.amplitudes[body][k] for p in pts])
                data[f"{body}_{axis}_real"] = (("speed",), z.real, {"units": "m"})
                data[f"{body}_{axis}_imag"] = (("speed",), z.imag, {"units": "m"})
        data["max_relative_radius"] = (("speed",), np.array([p.max_relative_radius() for p in pts]), {"units": "1", "long_name": "max |disk - stator|/h over the orbit"})
        data["max_journal_eccentricity"] = (("speed",), np.array([np.nan if (e := p.max_journal_eccentricity()) is None else e for p in pts]),
                                            {"units": "1", "long_name": "max |journal|/c over the linear orbit (>= 1: beyond the bearing wall)"})
        attrs = {
            "title": "rotorrub linear unbalance response",
            "clearance_speed": math.nan if self.clearance_speed is None else self.clearance_speed,
            "peak_speeds": np.array([k.speed for k in self.peaks], dtype=float),
            "peak_amplification_factors": np.array([math.nan if k.amplification_factor is None else k.amplification_factor for k in self.peaks], dtype=float),
            "peak_separation_margins": np.array([math.nan if k.separation_margin is None else k.separation_margin for k in self.peaks], dtype=float),
            "operating_range": np.array(self.operating if self.operating else [math.nan, math.nan], dtype=float),
            "conventions": "orbit x + i y = X+ e^{i W t} + X- e^{-i W t}; amplitude |X+| + |X-|; phase = lag of X+ behind the unbalance",
            **provenance(self.params),
        }
        return xr.Dataset(data, coords={"speed": ("speed", self.speeds, {"units": "rad/s"})}, attrs=attrs)

    def to_netcdf(self, path: str | os.PathLike) -> None:
        """Write :meth:`to_dataset` to ``path`` atomically (:func:`rotorrub.rotor.datasets.write_netcdf`)."""
        from ..datasets import write_netcdf

        write_netcdf(self.to_dataset(), path)

    def plot(self, path: str | os.PathLike | None = None) -> Figure:
        from ..plots.linear import plot_response

        return plot_response(self, path)


def unbalance_response(params: Params, speeds, *, operating: tuple[float, float] | None = None, progress: Progress = None) -> ResponseResult:
    """Linear synchronous response over ``speeds`` [rad/s] (increasing) with its peaks (AF, separation margin from ``operating`` [rad/s]) and clearance speed.

    Raises :class:`~rotorrub.rotor.linear.equilibrium.EquilibriumError` (naming
    the speed) where the bearing cannot carry its load, ParameterError (a
    ValueError) for a bad grid or operating range (:class:`~rotorrub.rotor.specs.linear.ResponseSpec`).
    """
    params = check_params(params, "unbalance_response")
    return run_response(params, ResponseSpec(speeds=speeds, operating=operating), progress=progress)


def run_response(params: Params, spec: ResponseSpec, *, progress: Progress = None) -> ResponseResult:
    """Run a validated :class:`~rotorrub.rotor.specs.linear.ResponseSpec` (what :func:`unbalance_response` does after building one);
    ``progress`` by speed (:mod:`rotorrub.rotor.progress`)."""
    params = check_params(params, "run_response")
    points = []
    with Reporter(progress, len(spec.speeds), "response", "speed") as report:
        for w in spec.speeds:
            points.append(response_point(params, w))
            report.advance()
    return ResponseResult(params, points, find_peaks(params, points, spec.operating), clearance_speed(params, points), spec.operating)
