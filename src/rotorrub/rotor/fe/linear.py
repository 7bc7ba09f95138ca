"""Linear rotordynamics of a finite-element rotor: damped modes, Campbell diagram, stability threshold,
critical speeds, unbalance response with API 684 amplification factors and separation margins, mode shapes,
and the undamped critical speed map.

Units: rad/s, m, N/m, N s/m, 1/s. Eigenvalues ``lambda`` [1/s] of the state
matrix of :func:`rotorrub.rotor.fe.assembly.state_matrix` (dense solver,
``numpy.linalg.eig``), one per conjugate pair (Im > 0) plus each real one.

- **Whirl** of a mode: each node's orbit ``x + i y = X+ e^{i w t} + X- e^{-i w t}``
  turns forward (with the shaft, +x towards +y) where ``|X+| > |X-|`` and
  backward where ``|X+| < |X-|``; the mode is ``forward`` or ``backward``
  when every node that moves (more than 1e-6 of the largest orbit) turns
  that way, else ``mixed`` (ROSS's rule). Where two modes share an
  eigenvalue (an isotropic rotor without gyroscopic coupling) their common
  eigenspace is first rotated to its forward and backward combinations.
- **Log decrement** ``-2 pi Re(lambda)/Im(lambda)`` [-] (None for a real eigenvalue).
- **Stability threshold**: the first speed of the grid where a log
  decrement turns negative (the largest real part crosses 0), refined by
  Brent's method to 0.01 rad/s.
- **Critical speeds**: where a damped natural frequency (k-th smallest)
  meets 1X, refined to 1e-6 rad/s.
- **Unbalance response** ``(K - W^2 M + i W (C + W G)) q = F`` at each speed
  ``W``: per node the major semi-axis ``|X+| + |X-|`` [m] of the orbit and
  the phase lag [deg, 0-360) of its forward part behind the unbalance's
  phase reference (as the Jeffcott rotor's :mod:`rotorrub.rotor.linear.response`).
  At each peak of each node's amplitude, API 684's amplification factor
  ``Nc/(N2 - N1)`` (half-power points) and separation margin from an
  operating range.
- **Undamped critical speed map** (API 684): every bearing replaced by an
  isotropic spring ``k`` (no damping, no cross-coupling), proportional
  damping left out; the synchronous speeds solve ``K(k) v = W^2 (M - i G) v``
  (forward and backward synchronous whirl, exact for the undamped rotor).
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.optimize import brentq

from ..params.schema import ParameterError
from .assembly import COEFFICIENTS, Bearing, FERotor, harmonic_response, reduced, state_matrix
from .elements import ShaftElement as ShaftElementT
from .whirl import mode_whirl, node_whirl

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure

_REAL_TOL = 1e-9
_DEGENERATE_TOL = 1e-7


@dataclass(frozen=True)
class FEMode:
    """One mode: eigenvalue ``lam`` [1/s], ``whirl`` ("forward", "backward", "mixed"; None for a real one),
    ``log_decrement`` [-] (None for a real one), ``shape`` (n_nodes x 2 complex ``(X, Y)`` [m, arbitrary scale])."""

    lam: complex
    whirl: str | None
    log_decrement: float | None
    shape: np.ndarray

    @property
    def frequency(self) -> float:
        """Damped natural frequency Im(lam) [rad/s]."""
        return float(self.lam.imag)

    @property
    def damping_ratio(self) -> float:
        return float(-self.lam.real / abs(self.lam)) if self.lam != 0 else 0.0


def _shapes(V: np.ndarray, T: np.ndarray, n_nodes: int) -> list[np.ndarray]:
    n = T.shape[1]
    q = T @ V[:n]
    return [np.stack([q[0::4, j], q[1::4, j]], axis=1) for j in range(V.shape[1])]


def _rotate(vecs: np.ndarray, T: np.ndarray) -> np.ndarray:
    """The forward and backward combinations of a shared eigenspace (columns of ``vecs``)."""
    from scipy.linalg import LinAlgError, eigh

    n = T.shape[1]
    q = T @ vecs[:n]
    X, Y = q[0::4], q[1::4]
    fwd, bwd = X + 1j * Y, X - 1j * Y
    Hw = fwd.conj().T @ fwd - bwd.conj().T @ bwd
    Gm = X.conj().T @ X + Y.conj().T @ Y
    try:
        _, w = eigh(Hw, Gm)
    except LinAlgError:
        return vecs
    return vecs @ w


def modes(rotor: FERotor, speed: float) -> list[FEMode]:
    """Every mode of ``rotor`` at ``speed`` [rad/s], sorted by frequency (module docs)."""
    A, T = state_matrix(rotor, speed)
    lam, V = np.linalg.eig(A)
    scale = max(float(np.max(np.abs(lam))), 1e-300)
    keep = [int(i) for i in np.flatnonzero(lam.imag >= -_REAL_TOL * np.abs(lam))]  # one of each pair, and the real ones
    keep.sort(key=lambda i: (lam[i].imag, lam[i].real))
    out: list[FEMode] = []
    used: set[int] = set()
    n = T.shape[1]
    Q = T @ V[:n, keep]  # displacements of every node, one column per kept eigenvalue
    column = {i: c for c, i in enumerate(keep)}
    for pos, a in enumerate(keep):
        if a in used:
            continue
        group = [a]
        tol = _DEGENERATE_TOL * scale
        for b in keep[pos + 1:]:  # sorted by imaginary part: a shared eigenvalue lies within tol above
            if lam[b].imag - lam[a].imag > tol:
                break
            if b not in used and abs(lam[b] - lam[a]) <= tol:
                group.append(b)
        used.update(group)
        if len(group) > 1:
            shapes = _shapes(_rotate(V[:, group], T), T, rotor.n_nodes)
        else:
            q = Q[:, column[a]]
            shapes = [np.stack([q[0::4], q[1::4]], axis=1)]
        for j, i in enumerate(group):
            li = complex(lam[i])
            shape = shapes[j]
            if abs(li.imag) <= _REAL_TOL * abs(li):
                out.append(FEMode(complex(li.real, 0.0), None, None, shape))
            else:
                out.append(FEMode(li, mode_whirl(shape), -2.0 * math.pi * li.real / li.imag, shape))
    out.sort(key=lambda m: (m.lam.imag, m.lam.real))
    return out


@dataclass(frozen=True)
class FEModalPoint:
    """The modes at one ``speed`` [rad/s]."""

    speed: float
    modes: list[FEMode]

    @property
    def max_real(self) -> float:
        """Largest real part [1/s] (< 0: stable)."""
        return max(m.lam.real for m in self.modes)

    @property
    def stable(self) -> bool:
        return self.max_real < 0.0

    def to_dict(self) -> dict:
        """The issue's JSON point: ``speed``, ``eigenvalues`` ([re, im] [1/s]), ``whirl``, ``log_decrement``, ``stable``."""
        return {
            "speed": self.speed,
            "eigenvalues": [[m.lam.real, m.lam.imag] for m in self.modes],
            "whirl": [m.whirl for m in self.modes],
            "log_decrement": [m.log_decrement for m in self.modes],
            "stable": self.stable,
        }


def modal_point(rotor: FERotor, speed: float) -> FEModalPoint:
    """:func:`modes` at one ``speed`` [rad/s] as a point of a Campbell diagram."""
    return FEModalPoint(float(speed), modes(rotor, speed))


def max_real_part(rotor: FERotor, speed: float) -> float:
    """Largest real part [1/s] of the eigenvalues at ``speed`` [rad/s] (>= 0: linearly unstable)."""
    A, _ = state_matrix(rotor, speed)
    return float(np.max(np.linalg.eigvals(A).real))


_max_real = max_real_part


def _oscillating(rotor: FERotor, speed: float) -> list[float]:
    A, _ = state_matrix(rotor, speed)
    lam = np.linalg.eigvals(A)
    return sorted(float(v.imag) for v in lam if v.imag > _REAL_TOL * abs(v))


@dataclass(frozen=True)
class FEThreshold:
    """Stability threshold ``speed`` [rad/s], the crossing mode's ``whirl_frequency`` [rad/s], ``frequency_ratio``, ``whirl``."""

    speed: float
    whirl_frequency: float
    frequency_ratio: float
    whirl: str | None

    def to_dict(self) -> dict:
        return {"speed": self.speed, "whirl_frequency": self.whirl_frequency, "frequency_ratio": self.frequency_ratio, "whirl": self.whirl}


@dataclass(frozen=True)
class FECriticalSpeed:
    """A speed [rad/s] where the ``index``-th damped natural frequency meets 1X, with that mode's ``whirl``."""

    speed: float
    whirl: str | None
    index: int

    def to_dict(self) -> dict:
        return {"speed": self.speed, "whirl": self.whirl}


def find_threshold(rotor: FERotor, points: list[FEModalPoint], xtol: float = 0.01) -> FEThreshold | None:
    """The first grid interval where the largest real part turns from < 0 to >= 0, refined to ``xtol`` [rad/s]; None if none."""
    for a, b in zip(points, points[1:], strict=False):
        if a.max_real < 0.0 <= b.max_real:
            s = brentq(lambda w: _max_real(rotor, w), a.speed, b.speed, xtol=xtol, rtol=1e-12)
            m = max(modes(rotor, s), key=lambda m: m.lam.real)
            wf = abs(m.frequency)
            return FEThreshold(float(s), wf, wf / s, m.whirl)
    return None


def find_critical_speeds(rotor: FERotor, points: list[FEModalPoint]) -> list[FECriticalSpeed]:
    """Speeds [rad/s] where the k-th smallest damped natural frequency crosses 1X on the grid, refined by Brent's method."""
    out: list[FECriticalSpeed] = []
    for a, b in zip(points, points[1:], strict=False):
        fa = sorted(m.frequency for m in a.modes if m.whirl is not None)
        fb = sorted(m.frequency for m in b.modes if m.whirl is not None)
        if len(fa) != len(fb):
            continue
        for k in range(len(fa)):
            ga, gb = fa[k] - a.speed, fb[k] - b.speed
            if ga > 0 and gb > 0:
                break  # higher frequencies lie above 1X too
            if ga == 0.0 or ga * gb < 0.0:
                def g(w, k=k):
                    f = _oscillating(rotor, w)
                    return (f[k] if k < len(f) else math.inf) - w
                s = a.speed if ga == 0.0 else brentq(g, a.speed, b.speed, xtol=1e-6, rtol=1e-12)
                osc = sorted((m for m in modes(rotor, s) if m.whirl is not None), key=lambda m: m.frequency)
                m = osc[min(k, len(osc) - 1)]
                out.append(FECriticalSpeed(float(s), m.whirl, k))
    out.sort(key=lambda c: c.speed)
    return out


@dataclass(frozen=True)
class FECampbellResult:
    """Modes over ``speeds`` [rad/s] with the threshold and the critical speeds."""

    rotor: FERotor
    points: list[FEModalPoint]
    threshold: FEThreshold | None
    critical: list[FECriticalSpeed]

    @property
    def speeds(self) -> np.ndarray:
        return np.array([p.speed for p in self.points])

    @property
    def critical_speeds(self) -> list[float]:
        out: list[float] = []
        for c in self.critical:
            if not out or abs(c.speed - out[-1]) > 1e-6 * c.speed:
                out.append(c.speed)
        return out

    @property
    def unstable(self) -> list[float]:
        """Speeds [rad/s] of the grid where the rotor is linearly unstable."""
        return [p.speed for p in self.points if not p.stable]

    def to_dict(self) -> dict:
        """``points`` (:meth:`FEModalPoint.to_dict`), ``threshold`` (or None), ``critical_speeds`` [rad/s]
        and ``critical`` (speed and whirl of each), ``rotor`` (its source, nodes, DOF)."""
        return {
            "rotor": describe(self.rotor),
            "points": [p.to_dict() for p in self.points],
            "threshold": None if self.threshold is None else self.threshold.to_dict(),
            "critical_speeds": self.critical_speeds,
            "critical": [c.to_dict() for c in self.critical],
        }

    def to_dataset(self) -> xr.Dataset:
        """Eigenvalues per (speed, mode), NaN-padded; whirl flags (1 forward, -1 backward, 2 mixed, 0 real/padding)."""
        import xarray as xr

        n, nm = len(self.points), max(len(p.modes) for p in self.points)
        re, im, ld = (np.full((n, nm), np.nan) for _ in range(3))
        wh = np.zeros((n, nm), np.int8)
        for i, p in enumerate(self.points):
            for j, m in enumerate(p.modes):
                re[i, j], im[i, j] = m.lam.real, m.lam.imag
                ld[i, j] = np.nan if m.log_decrement is None else m.log_decrement
                wh[i, j] = {"forward": 1, "backward": -1, "mixed": 2}.get(m.whirl, 0)
        th = self.threshold
        return xr.Dataset(
            {"eigenvalue_real": (("speed", "mode"), re, {"units": "1/s"}),
             "eigenvalue_imag": (("speed", "mode"), im, {"units": "rad/s", "long_name": "damped natural frequency"}),
             "log_decrement": (("speed", "mode"), ld, {"units": "1"}),
             "whirl": (("speed", "mode"), wh, {"flag_values": [-1, 0, 1, 2], "flag_meanings": "backward real_or_padding forward mixed"})},
            coords={"speed": ("speed", self.speeds, {"units": "rad/s"}), "mode": np.arange(nm)},
            attrs={"title": "rotorrub finite-element rotor: Campbell diagram", "threshold_speed": math.nan if th is None else th.speed,
                   "critical_speeds": np.array(self.critical_speeds, float), **_provenance(self.rotor)})

    def to_netcdf(self, path: str | os.PathLike) -> None:
        from ..datasets import write_netcdf

        write_netcdf(self.to_dataset(), path)

    def plot(self, path: str | os.PathLike | None = None) -> Figure:
        from .plots import plot_campbell

        return plot_campbell(self, path)


def _provenance(rotor: FERotor) -> dict:
    from ...version import __version__

    return {"rotorrub_version": __version__, "rotor_source": rotor.source, "n_nodes": rotor.n_nodes}


def describe(rotor: FERotor) -> dict:
    """A short JSON description: source, nodes, node positions [m], mass [kg], kept degrees of freedom."""
    r = rotor.reduction()
    return {"source": rotor.source, "nodes": rotor.n_nodes, "elements": len(rotor.elements), "disks": len(rotor.disks),
            "bearings": len(rotor.bearings), "mass": rotor.mass, "dof": int(len(r.kept)),
            "nodes_pos": [float(v) for v in rotor.nodes_pos]}


def check_speeds(speeds: Iterable[float]) -> np.ndarray:
    """Shaft speeds [rad/s] as a float array: at least one, strictly increasing, each 0 (the rotor at rest) or a speed by
    :func:`~rotorrub.rotor.params.schema.check_speed`; ParameterError naming ``speeds`` otherwise."""
    from ..specs.linear import check_speed_grid

    items = list(np.atleast_1d(np.asarray(speeds, dtype=object)).ravel()) if not isinstance(speeds, (str, bytes)) else None
    for v in items or ():
        if not isinstance(v, (bool, np.bool_)) and isinstance(v, (int, float, np.integer, np.floating)) and v < 0:
            raise ParameterError(f"speeds: {float(v):g} rad/s is negative; give speeds >= 0 rad/s (0: the rotor at rest)")
    if items and not isinstance(items[0], (bool, np.bool_)) and isinstance(items[0], (int, float, np.integer, np.floating)) and items[0] == 0:
        rest = np.array(check_speed_grid(items[1:])) if len(items) > 1 else np.array([])
        return np.concatenate([[0.0], rest])
    return np.array(check_speed_grid(speeds))


_speeds = check_speeds


def campbell(rotor: FERotor, speeds: Iterable[float], *, progress: bool = False) -> FECampbellResult:
    """Modes at each of ``speeds`` [rad/s] (increasing, > 0), with the stability threshold and the critical speeds."""
    s = _speeds(speeds)
    it = s
    if progress:
        from tqdm import tqdm

        it = tqdm(s, desc="campbell", unit="speed", leave=False)
    points = [modal_point(rotor, w) for w in it]
    return FECampbellResult(rotor, points, find_threshold(rotor, points), find_critical_speeds(rotor, points))


# --- unbalance response ---------------------------------------------------------------------------


def semi_axis(X: complex, Y: complex) -> float:
    """Major semi-axis [m] of the orbit ``x = Re(X e^{iWt})``, ``y = Re(Y e^{iWt})``."""
    return float(abs(X + 1j * Y) / 2 + abs(np.conj(X) + 1j * np.conj(Y)) / 2)


def phase_lag(X: complex, Y: complex) -> float | None:
    """Lag [deg, 0-360) of the forward part ``(X + iY)/2`` behind the phase reference; None where it does not move."""
    fwd = (X + 1j * Y) / 2
    if abs(fwd) == 0.0:
        return None
    return float((-math.degrees(np.angle(fwd))) % 360.0)


@dataclass(frozen=True)
class FEResponsePoint:
    """The synchronous response at one ``speed`` [rad/s]: complex ``(X, Y)`` [m] of every node (n_nodes x 2)."""

    speed: float
    xy: np.ndarray

    def amplitude(self, node: int) -> float:
        return semi_axis(*self.xy[node])

    def phase_deg(self, node: int) -> float | None:
        return phase_lag(*self.xy[node])

    def to_dict(self) -> dict:
        """``speed``, ``amplitude`` and ``phase_deg`` keyed by node number as a string."""
        n = len(self.xy)
        return {"speed": self.speed, "amplitude": {str(i): self.amplitude(i) for i in range(n)},
                "phase_deg": {str(i): self.phase_deg(i) for i in range(n)}}


def response_point(rotor: FERotor, speed: float) -> FEResponsePoint:
    q = harmonic_response(rotor, speed, rotor.unbalance_force(speed))
    return FEResponsePoint(float(speed), np.stack([q[0::4], q[1::4]], axis=1))


@dataclass(frozen=True)
class FEResponseResult:
    """The unbalance response over ``speeds`` [rad/s]; ``peaks`` {node: [Peak]} (API 684 AF and separation margin)."""

    rotor: FERotor
    points: list[FEResponsePoint]
    peaks: dict[int, list]
    operating: tuple[float, float] | None

    @property
    def speeds(self) -> np.ndarray:
        return np.array([p.speed for p in self.points])

    def to_dict(self) -> dict:
        return {"rotor": describe(self.rotor),
                "unbalance": [{"node": u.node, "magnitude": u.magnitude, "phase_deg": math.degrees(u.phase)} for u in self.rotor.unbalances],
                "points": [p.to_dict() for p in self.points],
                "peaks": {str(n): [k.to_dict() for k in ks] for n, ks in self.peaks.items()}}

    def to_dataset(self) -> xr.Dataset:
        import xarray as xr

        xy = np.array([p.xy for p in self.points])  # speed, node, 2
        amp = np.array([[p.amplitude(i) for i in range(xy.shape[1])] for p in self.points])
        return xr.Dataset(
            {"amplitude": (("speed", "node"), amp, {"units": "m", "long_name": "major semi-axis of the orbit"}),
             "x_real": (("speed", "node"), xy[..., 0].real, {"units": "m"}), "x_imag": (("speed", "node"), xy[..., 0].imag, {"units": "m"}),
             "y_real": (("speed", "node"), xy[..., 1].real, {"units": "m"}), "y_imag": (("speed", "node"), xy[..., 1].imag, {"units": "m"})},
            coords={"speed": ("speed", self.speeds, {"units": "rad/s"}), "node": np.arange(xy.shape[1])},
            attrs={"title": "rotorrub finite-element rotor: unbalance response", **_provenance(self.rotor)})

    def to_netcdf(self, path: str | os.PathLike) -> None:
        from ..datasets import write_netcdf

        write_netcdf(self.to_dataset(), path)

    def plot(self, path: str | os.PathLike | None = None) -> Figure:
        from .plots import plot_response

        return plot_response(self, path)


def _peaks(rotor: FERotor, points: list[FEResponsePoint], node: int, operating) -> list:
    from ..linear.response import peaks_of

    return peaks_of(np.array([p.speed for p in points]), np.array([p.amplitude(node) for p in points]),
                    lambda w: response_point(rotor, w).amplitude(node), operating)


def unbalance_response(rotor: FERotor, speeds: Iterable[float], *, operating: tuple[float, float] | None = None,
                       nodes: Iterable[int] | None = None, progress: bool = False) -> FEResponseResult:
    """The synchronous response to the rotor's unbalances at ``speeds`` [rad/s], with the peaks of every node
    (or of ``nodes``), their amplification factors and separation margins from ``operating`` (A, B) [rad/s]."""
    from ..specs.linear import check_operating

    s = _speeds(speeds)
    operating = check_operating(operating)
    if not rotor.unbalances:
        raise ParameterError(f"{rotor.source}: unbalance: the rotor has none; add [[unbalance]] tables (node, magnitude, phase) to a machine file")
    it = s
    if progress:
        from tqdm import tqdm

        it = tqdm(s, desc="response", unit="speed", leave=False)
    points = [response_point(rotor, w) for w in it]
    moving = [i for i in range(rotor.n_nodes) if i not in {b.n for b in rotor.bearings if b.rigid}]
    peaks = {i: _peaks(rotor, points, i, operating) for i in (moving if nodes is None else nodes)}
    return FEResponseResult(rotor, points, peaks, operating)


# --- undamped critical speed map --------------------------------------------------------------------


def supports(rotor: FERotor) -> list[Bearing]:
    """The bearings the undamped critical speed map varies: flexible ones with a nonzero direct stiffness (kxx or kyy)
    anywhere in their table (a pure damper, such as a seal without stiffness, is left out of the undamped rotor)."""
    return [b for b in rotor.bearings if not b.rigid and any(v != 0 for k in ("kxx", "kyy") for v in b.coefficients.get(k, ()))]


def undamped_critical_speeds(rotor: FERotor, stiffness: float) -> list[tuple[float, str]]:
    """Synchronous critical speeds [rad/s] of the undamped rotor with every bearing of :func:`supports` an isotropic spring
    ``stiffness`` [N/m] (rigid ones kept, pure dampers left out),
    each with its whirl (module docs), sorted."""
    springs = tuple(b if b.rigid else Bearing(b.n, {"kxx": (stiffness,), "kyy": (stiffness,)}, name=b.name)
                    for b in rotor.bearings if b.rigid or b in supports(rotor))
    und = FERotor(tuple(_undamped(e) for e in rotor.elements), rotor.disks, springs, (), rotor.source)
    M, _, G, K, T = reduced(und, 0.0)
    from scipy.linalg import eig

    w2, V = eig(K, M - 1j * G)
    out = []
    for j, v in enumerate(w2):
        lam = complex(v)
        if np.isfinite(v) and lam.real > 0 and abs(lam.imag) <= 1e-8 * abs(lam):
            q = T @ V[:, j]
            out.append((math.sqrt(lam.real), mode_whirl(np.stack([q[0::4], q[1::4]], axis=1))))
    out.sort()
    return out


def _undamped(e: ShaftElementT) -> ShaftElementT:
    from dataclasses import replace

    return replace(e, alpha=0.0, beta=0.0)


@dataclass(frozen=True)
class UCSMap:
    """Undamped critical speeds [rad/s] (``speeds[i, j]``: the j-th at ``stiffness[i]`` [N/m], NaN-padded), forward only by default."""

    rotor: FERotor
    stiffness: np.ndarray
    speeds: np.ndarray
    bearing_stiffness: list[tuple[np.ndarray, np.ndarray]]

    def to_dict(self) -> dict:
        return {"stiffness": self.stiffness.tolist(),
                "critical_speeds": [[None if not np.isfinite(v) else float(v) for v in row] for row in self.speeds]}

    def plot(self, path: str | os.PathLike | None = None) -> Figure:
        from .plots import plot_ucs

        return plot_ucs(self, path)


def ucs_map(rotor: FERotor, stiffness: Iterable[float] | None = None, *, n_modes: int = 4, speed_range: tuple[float, float] | None = None) -> UCSMap:
    """API 684's undamped critical speed map: the first ``n_modes`` forward synchronous critical speeds against the
    bearing stiffness (``stiffness`` [N/m]), with each bearing's own
    kxx and kyy over ``speed_range`` [rad/s] for the crossing plot. Default stiffnesses: 40 log-spaced from 1/100 of the
    softest bearing's direct stiffness to 100 times the stiffest one's."""
    if not supports(rotor):
        raise ParameterError(f"{rotor.source}: the undamped critical speed map needs flexible bearings (it varies their stiffness)")
    if stiffness is None:
        ks = [abs(v) for b in supports(rotor) for name in ("kxx", "kyy") for v in b.coefficients.get(name, ()) if v]
        lo, hi = (min(ks) / 100, max(ks) * 100) if ks else (1e5, 1e10)
        stiffness = np.logspace(math.log10(lo), math.log10(hi), 40)
    k = np.asarray(stiffness, dtype=float)
    if k.ndim != 1 or not len(k) or np.any(~np.isfinite(k)) or np.any(k <= 0):
        raise ParameterError("stiffness: give bearing stiffnesses > 0 N/m")
    rows = []
    for kk in k:
        fw = [w for w, wh in undamped_critical_speeds(rotor, kk) if wh != "backward"][:n_modes]
        rows.append(fw + [math.nan] * (n_modes - len(fw)))
    brg = []
    if speed_range is not None:
        sp = np.linspace(speed_range[0], speed_range[1], 50)
        for b in supports(rotor):
            vals = [b.at(w) for w in sp]
            brg.append((sp, np.array([[v["kxx"], v["kyy"]] for v in vals])))
    return UCSMap(rotor, k, np.array(rows), brg)


def plot_mode_shapes(rotor: FERotor, speed: float, n_modes: int = 6, path: str | os.PathLike | None = None) -> Figure:
    """Figure of the first ``n_modes`` oscillating modes at ``speed`` [rad/s] (:func:`rotorrub.rotor.fe.plots.plot_mode_shapes`)."""
    from .plots import plot_mode_shapes as draw

    return draw(rotor, [m for m in modes(rotor, speed) if m.whirl is not None][:n_modes], speed, path)


# --- coefficients table (for the CLI and tests) -------------------------------------------------------


def bearing_table(rotor: FERotor, speed: float) -> list[dict]:
    """Each bearing's eight coefficients [N/m, N s/m] at ``speed`` [rad/s]."""
    return [{"node": b.n, "name": b.name, "rigid": b.rigid, **({} if b.rigid else b.at(speed))} for b in rotor.bearings]


__all__ = ["COEFFICIENTS", "FECampbellResult", "FECriticalSpeed", "FEModalPoint", "FEMode", "FEResponsePoint", "FEResponseResult",
           "FEThreshold", "UCSMap", "bearing_table", "campbell", "describe", "max_real_part", "modal_point", "mode_whirl", "modes", "node_whirl",
           "phase_lag", "plot_mode_shapes", "response_point", "semi_axis", "ucs_map", "unbalance_response", "undamped_critical_speeds"]
