"""Linear rotordynamics of a finite-element rotor: damped modes, Campbell diagram, stability threshold,
critical speeds, unbalance response with API 684 amplification factors and separation margins, mode shapes,
and the undamped critical speed map.

Units: rad/s, m, N/m, N s/m, 1/s. Eigenvalues ``lambda`` [1/s] of the state
matrix of :func:`rotorrub.rotor.fe.assembly.state_matrix`, one per conjugate
pair (Im > 0) plus each real one, by one of two solvers:

- **Dense** (:class:`DenseModes`, ``method="full"``; :func:`modes`):
  ``numpy.linalg.eig`` of the whole 2n x 2n state matrix, every mode or the
  ``n_modes`` lowest.
- **Modal reduction** (:class:`ReducedModes`, the default of :func:`campbell`):
  the lowest ``n_modes`` oscillating modes (default 12, :data:`DEFAULT_MODES`;
  and every real eigenvalue no larger in modulus than the highest of them)
  of the rotor projected onto a fixed Rayleigh-Ritz basis
  (:mod:`rotorrub.rotor.ritz`): the ``2 n_modes`` lowest undamped,
  non-gyroscopic modes of the rotor on its bearings at the grid's middle
  speed, the static deflections under unit loads at every flexible
  bearing's x and y, and the gyroscopic and damping augmentation vectors
  of those modes (52 vectors for 12 modes of a 50-element rotor on two
  bearings, a 104 x 104 eigenproblem instead of 408 x 408). Checked at the
  grid's first and last speeds against the dense solve: where a reported
  eigenvalue is off by more than :data:`REDUCED_TOL` = 1e-6 relative, the
  basis modes double (up to the whole space, then exact). Measured at every
  speed 0-2000 rad/s: 7.6e-8 (50 elements, constant bearings, 12 modes;
  3.4e-7 with 6), 3.1e-7 (one bearing tabulated against speed), 4e-7
  (seal_midspan, 4 modes), 3e-12 or better on the shipped presets and the
  other ROSS rotors (their 28 DOF fit the basis whole); log decrements
  within 2.2e-6 absolute (about 2 pi times the relative eigenvalue error;
  tested to 1e-5), whirl and critical speeds the same
  (tests/rotor/test_fe_campbell.py). The threshold and the
  critical speeds are those of the reported modes.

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
- **Undamped critical speed map** (API 684): every bearing with stiffness
  replaced by an isotropic spring ``k`` (no damping, no cross-coupling;
  pure dampers left out, rigid bearings kept; a rotor on rigid bearings
  only: those are the springs), proportional damping left out; the synchronous speeds solve ``K(k) v = W^2 (M - i G) v``
  (forward and backward synchronous whirl, exact for the undamped rotor).
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..modal_results import (CriticalSpeeds, ModeValues, SpeedGrid, Stability, degenerate_groups, growth, is_real,
                             log_decrement, one_x_crossings, oscillating_frequencies, select, shared_rotation,
                             threshold_crossing)
from ..params.schema import ParameterError
from .assembly import COEFFICIENTS, Bearing, FERotor, harmonic_response, reduced, state_matrix
from .elements import ShaftElement as ShaftElementT
from .whirl import mode_whirl, node_whirl

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure



@dataclass(frozen=True)
class FEMode(ModeValues):
    """One mode: eigenvalue ``lam`` [1/s], ``whirl`` ("forward", "backward", "mixed"; None for a real one),
    ``log_decrement`` [-] (None for a real one), ``shape`` (n_nodes x 2 complex ``(X, Y)`` [m, arbitrary scale])."""

    lam: complex
    whirl: str | None
    log_decrement: float | None
    shape: np.ndarray


def _node_shape(q: np.ndarray) -> np.ndarray:
    """``(X, Y)`` of every node (n_nodes x 2) from one displacement column over every degree of freedom."""
    return np.stack([q[0::4], q[1::4]], axis=1)


def _mode(lam: complex, shape: np.ndarray) -> FEMode:
    if is_real(lam):
        return FEMode(complex(lam.real, 0.0), None, None, shape)
    return FEMode(lam, mode_whirl(shape), log_decrement(lam), shape)


def modes_of(lam: np.ndarray, Q: np.ndarray) -> list[FEMode]:
    """Modes from reported eigenvalues ``lam`` [1/s] (sorted by Im) and their displacement columns ``Q`` (n_dof x k),
    sorted by frequency; a shared eigenspace is first rotated to its forward and backward combinations (module docs)."""
    out: list[FEMode] = []
    for group in degenerate_groups(lam):
        q = Q[:, group]
        if len(group) > 1:
            q = q @ shared_rotation(q[0::4], q[1::4])
        out.extend(_mode(complex(lam[i]), _node_shape(q[:, j])) for j, i in enumerate(group))
    out.sort(key=lambda m: (m.lam.imag, m.lam.real))
    return out


# --- eigensolvers: the dense one and the modal reduction ---------------------------------------------------------

DEFAULT_MODES = 12  # oscillating modes a Campbell diagram reports by default (ROSS's run_campbell: 6 frequencies)
REDUCED_TOL = 1e-6  # the reduced eigenvalues' largest relative error against the dense solve, checked (module docs)


class DenseModes:
    """Every eigenvalue of the full state matrix (:func:`~rotorrub.rotor.fe.assembly.state_matrix`, ``numpy.linalg.eig``),
    reporting the ``n_modes`` lowest (:func:`~rotorrub.rotor.modal_results.select`; every mode where None). Cost: one dense 2n x 2n eigenproblem a speed."""

    method = "full"

    def __init__(self, rotor: FERotor, n_modes: int | None = None):
        self.rotor, self.n_modes = rotor, n_modes

    def eigenvalues(self, speed: float) -> np.ndarray:
        """The reported eigenvalues [1/s] at ``speed`` [rad/s], sorted by (Im, Re); no eigenvectors."""
        lam = np.linalg.eigvals(state_matrix(self.rotor, speed)[0])
        return lam[select(lam, self.n_modes)]

    def modes(self, speed: float) -> list[FEMode]:
        """The reported modes at ``speed`` [rad/s], with their shapes and whirl."""
        A, T = state_matrix(self.rotor, speed)
        lam, V = np.linalg.eig(A)
        idx = select(lam, self.n_modes)
        return modes_of(lam[idx], T @ V[:T.shape[1], idx])

    def describe(self) -> dict:
        return {"method": self.method, "n_modes": self.n_modes}


class ReducedModes:
    """The lowest ``n_modes`` modes by a Rayleigh-Ritz reduction (:mod:`rotorrub.rotor.ritz`).

    Basis, fixed over the speeds: the ``basis_modes`` lowest undamped,
    non-gyroscopic modes of the rotor on its bearings at ``reference_speed``
    [rad/s] (their stiffness symmetrised), the static deflections under unit
    loads at every flexible bearing's x and y (so tabulated bearings at other
    speeds stay inside it) and the gyroscopic and damping augmentation vectors
    of the modes. Per speed only the bearings' coefficients are projected
    anew (``2 x m`` rows each); the shaft's projected matrices are computed
    once. The projected problem ``r'' + D r' + K r = 0`` (unit modal mass) is
    solved densely: a 2m x 2m eigenproblem with m the basis size.
    """

    method = "reduced"

    def __init__(self, rotor: FERotor, n_modes: int, basis_modes: int, reference_speed: float):
        from ..ritz import ritz_basis

        self.rotor, self.n_modes, self.basis_modes = rotor, n_modes, basis_modes
        M, C, G, K, T = reduced(rotor, reference_speed)
        kept = {int(g): i for i, g in enumerate(rotor.reduction().kept)}
        self._bearings = [(b, [kept.get(4 * b.n), kept.get(4 * b.n + 1)]) for b in rotor.bearings if not b.rigid]
        loads = np.zeros((M.shape[0], 0))
        rows = [i for _, ij in self._bearings for i in ij if i is not None]
        if rows:
            loads = np.zeros((M.shape[0], len(rows)))
            loads[rows, np.arange(len(rows))] = 1.0
        P = ritz_basis(M, K, basis_modes, loads, [G, C])
        self.P, self.size = P, P.shape[1]
        # Bearings on massless (condensed) degrees of freedom change the condensation itself: project the whole rotor per speed.
        self._local = all(i is not None for _, ij in self._bearings for i in ij)
        if self._local:  # the speed-independent part, projected once: the shaft and disks on the rigid supports alone
            shaft = rotor.with_bearings(tuple(b for b in rotor.bearings if b.rigid))
            _, Cs, Gs, Ks, Ts = reduced(shaft, 0.0)
            self._Kr, self._Cr, self._Gr, self._TP = P.T @ Ks @ P, P.T @ Cs @ P, P.T @ Gs @ P, Ts @ P

    def _projected(self, speed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(K_r, D_r, T P)`` at ``speed`` [rad/s]: projected stiffness, damping plus ``speed`` G, and the map to every DOF."""
        if not self._local:
            M, C, G, K, T = reduced(self.rotor, speed)
            return self.P.T @ K @ self.P, self.P.T @ (C + speed * G) @ self.P, T @ self.P
        Kr, Dr = self._Kr.copy(), self._Cr + speed * self._Gr
        for b, ij in self._bearings:
            Kb, Cb = b.matrices(speed)
            Pb = self.P[ij]
            Kr += Pb.T @ Kb @ Pb
            Dr += Pb.T @ Cb @ Pb
        return Kr, Dr, self._TP

    def _state(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        from ..ritz import modal_state_matrix

        Kr, Dr, TP = self._projected(speed)
        return modal_state_matrix(Kr, Dr), TP

    def eigenvalues(self, speed: float) -> np.ndarray:
        """The reported eigenvalues [1/s] at ``speed`` [rad/s], sorted by (Im, Re); no eigenvectors."""
        lam = np.linalg.eigvals(self._state(speed)[0])
        return lam[select(lam, self.n_modes)]

    def modes(self, speed: float) -> list[FEMode]:
        """The reported modes at ``speed`` [rad/s]: eigenvectors of the small problem, mapped back to every node."""
        A, TP = self._state(speed)
        lam, V = np.linalg.eig(A)
        idx = select(lam, self.n_modes)
        return modes_of(lam[idx], TP @ V[:self.size, idx])

    def describe(self) -> dict:
        return {"method": self.method, "n_modes": self.n_modes, "basis_modes": self.basis_modes, "basis_size": self.size,
                "checked_error": getattr(self, "checked_error", None)}


def eigenvalue_mismatch(a: np.ndarray, b: np.ndarray) -> float:
    """Largest ``|a_i - b_i| / |b_i|`` of two reported sets (sorted alike); inf where their sizes differ."""
    if len(a) != len(b):
        return math.inf
    if not len(b):
        return 0.0
    floor = 1e-9 * float(np.max(np.abs(b)))  # a zero eigenvalue (a free rotor at rest) is compared absolutely
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), floor)))


def modal_solver(rotor: FERotor, speeds: np.ndarray, n_modes: int | None = DEFAULT_MODES, method: str = "reduced",
                 tol: float = REDUCED_TOL) -> DenseModes | ReducedModes:
    """The eigensolver of a Campbell diagram over ``speeds`` [rad/s].

    ``method="full"`` or ``n_modes=None``: :class:`DenseModes`. ``"reduced"``:
    :class:`ReducedModes` with ``2 n_modes`` basis modes at the grid's middle
    speed, checked at the grid's first and last speeds against the dense
    solve: where a reported eigenvalue differs by more than ``tol``
    (relative), the basis modes double, up to the whole space (exact).
    """
    if method not in ("reduced", "full"):
        raise ParameterError(f"method: {method!r}; give 'reduced' (the lowest n_modes by modal reduction) or 'full' (dense)")
    if n_modes is not None and (isinstance(n_modes, bool) or not isinstance(n_modes, (int, np.integer)) or n_modes < 1):
        raise ParameterError(f"n_modes: must be an integer >= 1 (the modes reported), got {n_modes!r}")
    if method == "full" or n_modes is None:
        return DenseModes(rotor, n_modes)
    dense = DenseModes(rotor, n_modes)
    checks = sorted({float(speeds[0]), float(speeds[-1])})
    ref = {w: dense.eigenvalues(w) for w in checks}
    n_kept, k = len(rotor.reduction().kept), 2 * int(n_modes)
    while True:
        solver = ReducedModes(rotor, int(n_modes), k, float(speeds[len(speeds) // 2]))
        solver.checked_error = max(eigenvalue_mismatch(solver.eigenvalues(w), ref[w]) for w in checks)
        if solver.checked_error <= tol or k >= n_kept:
            return solver
        k *= 2


def modes(rotor: FERotor, speed: float, n_modes: int | None = None) -> list[FEMode]:
    """The modes of ``rotor`` at ``speed`` [rad/s] by the dense solver, sorted by frequency (module docs): every mode, or the
    ``n_modes`` lowest oscillating ones (and the real ones below them)."""
    return DenseModes(rotor, n_modes).modes(speed)


@dataclass(frozen=True)
class FEModalPoint(Stability):
    """The modes at one ``speed`` [rad/s]; ``max_real`` [1/s] and ``stable`` over them (:class:`~rotorrub.rotor.modal_results.Stability`)."""

    speed: float
    modes: list[FEMode]

    def to_dict(self) -> dict:
        """The JSON point: ``speed``, ``eigenvalues`` ([re, im] [1/s]), ``whirl``, ``log_decrement``, ``stable``."""
        return {
            "speed": self.speed,
            "eigenvalues": [[m.lam.real, m.lam.imag] for m in self.modes],
            "whirl": [m.whirl for m in self.modes],
            "log_decrement": [m.log_decrement for m in self.modes],
            "stable": self.stable,
        }


def modal_point(rotor: FERotor, speed: float, solver: DenseModes | ReducedModes | None = None) -> FEModalPoint:
    """The modes at one ``speed`` [rad/s] (``solver``'s; every mode by the dense solver where None) as a point of a Campbell diagram."""
    return FEModalPoint(float(speed), (solver or DenseModes(rotor)).modes(speed))


def max_real_part(rotor: FERotor, speed: float) -> float:
    """Largest real part [1/s] of every eigenvalue at ``speed`` [rad/s], dense solver."""
    A, _ = state_matrix(rotor, speed)
    return float(np.max(np.linalg.eigvals(A).real))


def growth_rate(rotor: FERotor, speed: float) -> float:
    """:func:`~rotorrub.rotor.modal_results.growth` [1/s] of every eigenvalue at ``speed`` [rad/s] (>= 0: linearly
    unstable beyond rounding), dense solver."""
    return growth(np.linalg.eigvals(state_matrix(rotor, speed)[0]))


def _frequencies(solver, speed: float) -> list[float]:
    """The reported damped natural frequencies [rad/s] at ``speed``, ascending (eigenvalues only)."""
    return oscillating_frequencies(solver.eigenvalues(speed))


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


def find_threshold(solver, points: list[FEModalPoint], xtol: float = 0.01) -> FEThreshold | None:
    """The first grid interval where the reported modes turn from stable to growing (their
    :func:`~rotorrub.rotor.modal_results.growth` from < 0 to >= 0: a real part beyond rounding), refined to ``xtol``
    [rad/s] by Brent's method on ``solver``'s eigenvalues (:func:`~rotorrub.rotor.modal_results.threshold_crossing`);
    None if none."""
    found = threshold_crossing(points, lambda w: growth(solver.eigenvalues(w)), solver.modes, xtol)
    if found is None:
        return None
    s, m = found
    wf = abs(m.frequency)
    return FEThreshold(s, wf, wf / s, m.whirl)


def find_critical_speeds(solver, points: list[FEModalPoint]) -> list[FECriticalSpeed]:
    """Speeds [rad/s] where the k-th smallest reported damped natural frequency crosses 1X on the grid, refined by Brent's
    method to 1e-6 rad/s on ``solver``'s eigenvalues (:func:`~rotorrub.rotor.modal_results.one_x_crossings`: a jump of
    the k-th frequency is no crossing)."""
    return [FECriticalSpeed(s, m.whirl, k) for s, m, k in one_x_crossings(points, lambda w: _frequencies(solver, w), solver.modes)]


@dataclass(frozen=True)
class FECampbellResult(SpeedGrid, CriticalSpeeds):
    """Modes over ``speeds`` [rad/s] with the threshold and the critical speeds (``critical_speeds`` [rad/s]:
    :class:`~rotorrub.rotor.modal_results.CriticalSpeeds`); ``solver`` says how they were computed
    (:meth:`DenseModes.describe` / :meth:`ReducedModes.describe`)."""

    rotor: FERotor
    points: list[FEModalPoint]
    threshold: FEThreshold | None
    critical: list[FECriticalSpeed]
    solver: dict | None = None

    @property
    def unstable(self) -> list[float]:
        """Speeds [rad/s] of the grid where the rotor is linearly unstable."""
        return [p.speed for p in self.points if not p.stable]

    def to_dict(self) -> dict:
        """``points`` (:meth:`FEModalPoint.to_dict`), ``threshold`` (or None), ``critical_speeds`` [rad/s]
        and ``critical`` (speed and whirl of each), ``rotor`` (its source, nodes, DOF), ``solver`` (method, modes reported, basis)."""
        return {
            "rotor": describe(self.rotor),
            "points": [p.to_dict() for p in self.points],
            "threshold": None if self.threshold is None else self.threshold.to_dict(),
            "critical_speeds": self.critical_speeds,
            "critical": [c.to_dict() for c in self.critical],
            "solver": self.solver,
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


def campbell(rotor: FERotor, speeds: Iterable[float], *, n_modes: int | None = DEFAULT_MODES, method: str = "reduced",
             progress: bool = False) -> FECampbellResult:
    """The lowest ``n_modes`` oscillating modes (and the real ones below them) at each of ``speeds`` [rad/s] (increasing,
    >= 0), with the stability threshold and the critical speeds of those modes.

    ``method="reduced"`` (default): the modal reduction of :func:`modal_solver`
    (every reported eigenvalue within ``REDUCED_TOL`` = 1e-6 relative of the
    dense solve at the grid's ends, where it is checked; measured on the
    shipped presets, the ROSS rotors and a 50-element rotor at every speed:
    below 1e-7, module docs). ``method="full"``: the dense
    eigenproblem of the whole state matrix at every speed; with
    ``n_modes=None`` every mode (the dense solver always).
    """
    s = _speeds(speeds)
    solver = modal_solver(rotor, s, n_modes, method)
    it = s
    if progress:
        from tqdm import tqdm

        it = tqdm(s, desc="campbell", unit="speed", leave=False)
    points = [modal_point(rotor, w, solver) for w in it]
    return FECampbellResult(rotor, points, find_threshold(solver, points), find_critical_speeds(solver, points), solver.describe())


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
class FEResponseResult(SpeedGrid):
    """The unbalance response over ``speeds`` [rad/s]; ``peaks`` {node: [Peak]} (API 684 AF and separation margin)."""

    rotor: FERotor
    points: list[FEResponsePoint]
    peaks: dict[int, list]
    operating: tuple[float, float] | None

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
    anywhere in their table (a pure damper, such as a seal without stiffness, is left out of the undamped rotor); on a
    rotor with none, its rigid bearings (the map then shows how the pinned rotor's critical speeds are approached)."""
    flexible = [b for b in rotor.bearings if not b.rigid and any(v != 0 for k in ("kxx", "kyy") for v in b.coefficients.get(k, ()))]
    return flexible or [b for b in rotor.bearings if b.rigid]


def undamped_critical_speeds(rotor: FERotor, stiffness: float) -> list[tuple[float, str]]:
    """Synchronous critical speeds [rad/s] of the undamped rotor with every bearing of :func:`supports` an isotropic spring
    ``stiffness`` [N/m] (rigid ones kept, pure dampers left out),
    each with its whirl (module docs), sorted."""
    varied = supports(rotor)
    springs = tuple(Bearing(b.n, {"kxx": (stiffness,), "kyy": (stiffness,)}, name=b.name) if b in varied else b
                    for b in rotor.bearings if b.rigid or b in varied)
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
        raise ParameterError(f"{rotor.source}: the undamped critical speed map needs bearings (it varies their stiffness); this rotor has none")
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
        for b in (b for b in supports(rotor) if not b.rigid):  # a rigid bearing has no stiffness to draw
            vals = [b.at(w) for w in sp]
            brg.append((sp, np.array([[v["kxx"], v["kyy"]] for v in vals])))
    return UCSMap(rotor, k, np.array(rows), brg)


def plot_mode_shapes(rotor: FERotor, speed: float, n_modes: int = 6, path: str | os.PathLike | None = None) -> Figure:
    """Figure of the first ``n_modes`` oscillating modes at ``speed`` [rad/s] (:func:`rotorrub.rotor.fe.plots.plot_mode_shapes`)."""
    from .plots import plot_mode_shapes as draw

    return draw(rotor, [m for m in modes(rotor, speed, n_modes) if m.whirl is not None][:n_modes], speed, path)


# --- coefficients table (for the CLI and tests) -------------------------------------------------------


def bearing_table(rotor: FERotor, speed: float) -> list[dict]:
    """Each bearing's eight coefficients [N/m, N s/m] at ``speed`` [rad/s]."""
    return [{"node": b.n, "name": b.name, "rigid": b.rigid, **({} if b.rigid else b.at(speed))} for b in rotor.bearings]


__all__ = ["COEFFICIENTS", "DEFAULT_MODES", "REDUCED_TOL", "DenseModes", "FECampbellResult", "FECriticalSpeed", "FEModalPoint", "FEMode", "FEResponsePoint", "FEResponseResult",
           "FEThreshold", "ReducedModes", "UCSMap", "bearing_table", "campbell", "describe", "growth_rate", "max_real_part", "modal_point", "modal_solver", "mode_whirl", "modes", "modes_of",
           "node_whirl", "phase_lag", "plot_mode_shapes", "response_point", "semi_axis", "ucs_map", "unbalance_response", "undamped_critical_speeds"]
