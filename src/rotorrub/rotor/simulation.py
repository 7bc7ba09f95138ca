"""Single-speed simulation of the rotor: the study behind the paper's Figs 6-11.

>>> import rotorrub
>>> p = rotorrub.load_params("paper-rigid")
>>> r = rotorrub.simulate(p, speed=361.0, transient=500, periods=100)
>>> r.poincare.shape, r.status
((100, 8), 'ok')
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from ..dynamics.classify import window_settled
from ..dynamics.poincare import distinct_points
from ..dynamics.spectrum import Spectrum, amplitude_spectrum
from ..dynamics.integrate import Settle, Solver, Trajectory
from ..dynamics.integrate.chunks import CHUNK_RHS
from ..dynamics.integrate.chunks import integrate_in_chunks as integrate_interruptibly
from ..dynamics.integrate.solvers import describe as describe_solver
from .specs import (  # noqa: F401  (check_speed, default_solver: public names of this module too)
    DEFAULT_MAX_TRANSIENT,
    DEFAULT_PERIODS,
    DEFAULT_SAMPLES_PER_PERIOD,
    DEFAULT_TRANSIENT,
    SimulationSpec,
    check_speed,
    default_solver,
)
from .models.rotor import (
    ACC_CONTACT_TIME,
    ACC_MAX_AMPLITUDE,
    ACC_MAX_ECC,
    ACC_MAX_RADIUS,
    ACC_MIN_AMPLITUDE,
    ACC_TIME,
    merge_accumulators,
)
from ..dynamics.numbers import finite_or_none
from .params import Params
from .models.machine_model import MachineModel
from .models.model import check_model_params, initial_state, rotor_model, rotor_system

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure

FULL_RUB_FRACTION = 0.999  # contact this share of the time or more is a full (annular) rub
# A bearing failure is trusted as physical only from a solver with error control at
# rtol <= LOOSE_RTOL: looser steps (or RK4's uncontrolled ones) can carry the
# journal out of the bearing by their own error (rtol 1 did, at a speed where
# tight runs are periodic), so it is reported as possibly numerical.
LOOSE_RTOL = 1e-5


def failure_kind(status: str, solver: Solver) -> str | None:
    """``None`` for ``ok``; ``"physical"`` for a bearing failure at a trusted tolerance;
    ``"numerical"`` for blow-up, step-underflow, max-steps, any unknown status,
    and a bearing failure from RK4 or an adaptive method at rtol > :data:`LOOSE_RTOL`
    (possibly an artefact of the steps: rerun at a tighter tolerance to tell)."""
    if status == "ok":
        return None
    if status == "bearing-failure":
        rtol = getattr(solver, "rtol", None)
        return "physical" if rtol is not None and rtol <= LOOSE_RTOL else "numerical"
    return "numerical"


@dataclass
class SimulationResult:
    """A trajectory at one shaft speed with its diagnostics.

    Lengths are divided by the rub clearance ``h`` and derivatives are taken
    with respect to ``tau = speed * t`` unless a name says otherwise.
    """

    params: Params
    speed: float
    transient: int
    periods: int
    samples_per_period: int
    solver: Solver
    trajectory: Trajectory
    state_names: tuple[str, ...]
    settle: Settle | None = None

    @property
    def transient_used(self) -> int:
        """Revolutions actually discarded (fewer than ``transient`` when the transient settled)."""
        return self.trajectory.transient

    @property
    def settled_order(self) -> int:
        """Period n the transient settled on (0: it ran its full length, or no settling asked)."""
        return self.trajectory.settled_order

    # ---- raw results -------------------------------------------------
    @property
    def status(self) -> str:
        """``ok``, ``bearing-failure``, ``blow-up``, ``step-underflow`` or ``max-steps``."""
        return self.trajectory.status

    @property
    def failure_kind(self) -> str | None:
        """``None`` (ok), ``"physical"`` (the rotor failed: bearing) or ``"numerical"`` (see :func:`failure_kind`)."""
        return failure_kind(self.status, self.solver)

    @property
    def settled(self) -> bool | None:
        """Whether the sampled window shows the attractor rather than a decaying transient
        (:func:`~rotorrub.dynamics.classify.window_settled` on the Poincare samples);
        None where undefined (the run failed inside the window)."""
        return window_settled(self.poincare) if self.status == "ok" else None

    @property
    def poincare(self) -> np.ndarray:
        """Stroboscopic samples, shape (periods, states), at tau = 2 pi (transient_used + i), i = 1..periods."""
        return self.trajectory.samples

    @property
    def tau(self) -> np.ndarray:
        """Times of :attr:`time_series` in tau (rad of shaft rotation)."""
        return self.trajectory.dense_t

    @property
    def time(self) -> np.ndarray:
        """Times of :attr:`time_series` in seconds."""
        return self.trajectory.dense_t / self.speed

    @property
    def time_series(self) -> np.ndarray:
        """States on a uniform grid over the sampled window, shape (periods * samples_per_period, states)."""
        return self.trajectory.dense

    def coordinate(self, name: str) -> np.ndarray:
        """Time series of one state, e.g. ``"x1"``."""
        return self.time_series[:, self._index(name)]

    def _index(self, name: str) -> int:
        try:
            return self.state_names.index(name)
        except ValueError:
            raise ValueError(f"unknown state {name!r}; states are {', '.join(self.state_names)}") from None

    # ---- diagnostics ---------------------------------------------------
    @property
    def rub_fraction(self) -> float:
        """Fraction of the sampled time with the disk in contact with the stator."""
        acc = self.trajectory.acc
        return float(acc[ACC_CONTACT_TIME] / acc[ACC_TIME]) if acc[ACC_TIME] > 0 else math.nan

    @property
    def max_relative_radius(self) -> float:
        """Largest |disk - stator| / h over the sampled time (every step, on its interpolant)."""
        return float(self.trajectory.acc[ACC_MAX_RADIUS]) if self.trajectory.acc[ACC_TIME] > 0 else math.nan

    @property
    def amplitude_range(self) -> tuple[float, float]:
        """Smallest and largest disk orbit radius |(x1, y1)| / h over the sampled time (every step, on its interpolant)."""
        acc = self.trajectory.acc
        if acc[ACC_TIME] <= 0:
            return (math.nan, math.nan)
        return (float(acc[ACC_MIN_AMPLITUDE]), float(acc[ACC_MAX_AMPLITUDE]))

    @property
    def max_contact_force(self) -> float:
        """Largest rub force magnitude [N]: ks1 h (r/h - 1) sqrt(1 + f^2) at the deepest contact (a machine: over its
        rub stations, each with its own clearance, stiffness and friction)."""
        p = self.params
        if isinstance(rotor_model(p), MachineModel):
            forces = [st["max_contact_force"] for st in self.rub_stations()]
            return max((f for f in forces if f is not None), default=math.nan)
        r = self.max_relative_radius
        return p.ks1 * p.h * max(r - 1.0, 0.0) * math.sqrt(1.0 + p.f * p.f) if math.isfinite(r) else math.nan

    @property
    def min_film_thickness(self) -> float:
        """Smallest oil-film thickness c (1 - e_max) [m]; NaN with a pinned bearing (a machine: over its journals)."""
        model = rotor_model(self.params)
        if isinstance(model, MachineModel):
            acc = self.trajectory.acc
            if not model.journals or acc[ACC_TIME] <= 0:
                return math.nan
            return min(f.c * (1.0 - float(acc[j.acc])) for f, j in zip(self.params.films, model.journals, strict=True))
        if rotor_model(self.params).pinned(self.params.bearing) or self.trajectory.acc[ACC_TIME] <= 0:
            return math.nan
        return self.params.c * (1.0 - float(self.trajectory.acc[ACC_MAX_ECC]))

    @property
    def rub_type(self) -> str | None:
        """``none`` (no contact), ``full`` (in contact >= 99.9 % of the time: annular rub), or ``partial``."""
        return _rub_type(self.rub_fraction)

    @property
    def whirl(self) -> str | None:
        """Whirl direction of the disk about the stator centre: ``forward`` (with the shaft's
        rotation, +x towards +y), ``backward``, or None where undefined (the orbit does not
        wind round the centre: fewer than 0.1 turns per revolution on average, or no time series)."""
        w = self.winding
        if not math.isfinite(w) or abs(w) < 0.1:
            return None
        return "forward" if w > 0 else "backward"

    @property
    def winding(self) -> float:
        """Mean turns of the disk about the stator centre per shaft revolution (signed; from the time series)."""
        ts = self.time_series
        model = rotor_model(self.params)
        if ts.shape[0] < 4 or not np.all(np.isfinite(ts[:, model.disk.positions])):
            return math.nan
        return self._winding(*model.rub_offset(ts))

    def _winding(self, dx: np.ndarray, dy: np.ndarray) -> float:
        ts = self.time_series
        angle = np.unwrap(np.arctan2(dy, dx))
        return float((angle[-1] - angle[0]) / (2 * math.pi) / ((ts.shape[0] - 1) / self.samples_per_period))

    @property
    def message(self) -> str | None:
        """Human-readable reason when the run did not finish normally."""
        t = self.trajectory
        if t.ok:
            return None
        when = f"at tau = {t.t_fail:.6g} (t = {t.t_fail / self.speed:.6g} s, period {t.t_fail / (2 * math.pi):.1f})"
        return failure_message(t.status, self.solver, self.params, when)

    # ---- analysis ------------------------------------------------------
    def spectrum(self, coordinate: str = "x1") -> Spectrum:
        """Amplitude spectrum of one coordinate (frequency as multiples of running speed and Hz)."""
        return amplitude_spectrum(self.coordinate(coordinate), self.samples_per_period, self.speed)

    def distinct_poincare_points(self, rtol: float = 1e-4) -> int:
        """Number of distinct Poincare points in the (x1, y1) plane, within ``rtol`` times the orbit size."""
        disk = rotor_model(self.params).disk
        pts = self.poincare[:, disk.positions]
        if not np.any(np.isfinite(pts)):
            return 0
        # Orbit size: the disk's x excursion where a time series exists, else the points' own reach.
        excursion = float(np.nanmax(np.ptp(self.time_series[:, disk.x]))) if self.time_series.size else 0.0
        scale = max(excursion, float(np.nanmax(np.abs(pts))), 1e-12)
        return distinct_points(pts, rtol * scale)

    def rub_stations(self) -> list[dict[str, Any]]:
        """Per rub station of a machine (empty for the Jeffcott rotor): ``node``, ``max_relative_radius`` (largest
        |node - stator| / its clearance over the kept window), ``rub_fraction``, ``rub`` (none, partial, full),
        ``whirl`` (forward, backward, None) about its stator, ``max_contact_force`` [N]."""
        model = rotor_model(self.params)
        if not isinstance(model, MachineModel):
            return []
        acc = self.trajectory.acc
        ts = self.time_series
        out = []
        for k, (st, rub) in enumerate(zip(model.rub_stations, self.params.rubs, strict=True)):
            recorded = acc[ACC_TIME] > 0
            radius = float(acc[st.acc]) if recorded else math.nan
            frac = float(acc[st.acc + 1] / acc[ACC_TIME]) if recorded else math.nan
            w = math.nan
            if ts.shape[0] >= 4 and np.all(np.isfinite(ts)):
                w = self._winding(*(v / st.clearance for v in model.relative(ts, k)))
            force = rub.stiffness * rub.clearance * max(radius - 1.0, 0.0) * math.sqrt(1.0 + rub.friction**2)
            out.append({
                "node": st.node,
                "max_relative_radius": finite_or_none(radius),
                "rub_fraction": finite_or_none(frac),
                "rub": _rub_type(frac),
                "whirl": None if not math.isfinite(w) or abs(w) < 0.1 else ("forward" if w > 0 else "backward"),
                "max_contact_force": finite_or_none(force if math.isfinite(radius) else math.nan),
            })
        return out

    def summary(self) -> dict[str, Any]:
        """Plain-JSON summary (what ``rotorrub simulate --json`` prints; a machine adds ``machine`` and ``rub_stations``)."""
        out: dict[str, Any] = {
            "speed": self.speed,
            "stator": self.params.stator,
            "bearing": self.params.bearing,
            "states": list(self.state_names),
            "transient": self.transient,
            "transient_used": self.transient_used,
            "settled_order": self.settled_order,
            "periods": self.periods,
            "poincare": [[finite_or_none(v) for v in row] for row in self.poincare if np.all(np.isfinite(row))],
            "rub_fraction": finite_or_none(self.rub_fraction),
            "max_relative_radius": finite_or_none(self.max_relative_radius),
            "min_amplitude": finite_or_none(self.amplitude_range[0]),
            "max_amplitude": finite_or_none(self.amplitude_range[1]),
            "max_contact_force": finite_or_none(self.max_contact_force),
            "min_film_thickness": finite_or_none(self.min_film_thickness),
            "rub": self.rub_type,
            "whirl": self.whirl,
            "status": self.status,
            "failure_kind": self.failure_kind,
            "settled": self.settled,
            "solver": describe_solver(self.solver),
            "steps": {
                "accepted": self.trajectory.n_accepted,
                "rejected": self.trajectory.n_rejected,
                "events_located": self.trajectory.n_events,
            },
        }
        if isinstance(rotor_model(self.params), MachineModel):
            out["machine"] = self.params.source
            out["reduction"] = self.params.reduction
            out["rub_stations"] = self.rub_stations()
        if self.status != "ok":
            out["failed_at"] = finite_or_none(self.trajectory.t_fail)
            out["message"] = self.message
        return out

    # ---- output ----------------------------------------------------------
    def to_dataset(self) -> xr.Dataset:
        """xarray Dataset: Poincare samples, time series, spectrum, diagnostics; parameters in attrs."""
        from .datasets import simulation_dataset

        return simulation_dataset(self)

    def to_netcdf(self, path: str | os.PathLike) -> None:
        """Write :meth:`to_dataset` to a NetCDF file (atomically: a failed write leaves no partial file)."""
        from .datasets import write_netcdf

        write_netcdf(self.to_dataset(), path)

    def plot(self, path: str | os.PathLike | None = None, coordinate: str = "x1") -> Figure:
        """The paper's four diagnostic panels plus the disk orbit; saved to ``path`` if given."""
        from .plots import plot_simulation

        return plot_simulation(self, path=path, coordinate=coordinate)


def _rub_type(frac: float) -> str | None:
    if not math.isfinite(frac):
        return None
    if frac == 0.0:
        return "none"
    return "full" if frac >= FULL_RUB_FRACTION else "partial"


def failure_message(status: str, solver: Solver, params: Params, where: str) -> str:
    """What failed, where (``where``: "at tau = ..."), and of which kind (:func:`failure_kind`), in words.

    The one wording of a failed run, for a simulation and a run-up alike.
    """
    what = {
        "bearing-failure": f"journal eccentricity reached {params.max_eccentricity} of the bearing clearance {where}",
        "blow-up": f"the state left all bounds (a component non-finite or beyond {solver.blowup:g}, "
        f"lengths in h, velocities in h per radian) {where}",
        "step-underflow": f"the step size fell below its minimum {where}",
        "max-steps": f"the step budget of one compiled call was exhausted {where}",
    }.get(status, f"stopped with status {status} {where}")
    kind = failure_kind(status, solver)
    if kind == "physical":
        return f"physical failure ({status}): {what}"
    if status == "bearing-failure":
        return (f"possibly numerical failure ({status}): {what}; reached at a loose tolerance "
                f"({_tolerance(solver)} > {LOOSE_RTOL:g}), rerun with a tighter --rtol to tell")
    return f"numerical failure ({status}; the integrator, not the rotor): {what}"


def _tolerance(solver: Solver) -> str:
    rtol = getattr(solver, "rtol", None)
    return "RK4 without error control" if rtol is None else f"rtol {rtol:g}"


def simulate(
    params: Params,
    speed: float,
    *,
    transient: int | Literal["auto"] = DEFAULT_TRANSIENT,
    periods: int = DEFAULT_PERIODS,
    samples_per_period: int = DEFAULT_SAMPLES_PER_PERIOD,
    solver: Solver | None = None,
    y0: np.ndarray | None = None,
    settle: Settle | None = None,
    max_transient: int = DEFAULT_MAX_TRANSIENT,
) -> SimulationResult:
    """Integrate the rotor at ``speed`` [rad/s] and keep the sampled window.

    ``transient`` revolutions are discarded, then ``periods`` revolutions are
    recorded: one Poincare sample per revolution (at tau = 2 pi n exactly)
    and ``samples_per_period`` dense samples per revolution (0 for none).
    ``transient="auto"`` discards until the Poincare samples repeat (the
    :class:`~rotorrub.dynamics.integrate.Settle` criterion, ``settle`` or its
    defaults), at most ``max_transient`` (500) revolutions; with an integer ``transient`` and a
    ``settle``, the integer is the maximum. A failed run does not raise: it
    is in ``result.status``, with ``result.failure_kind`` saying whether the
    rotor (``physical``: bearing failure) or the numerics (``numerical``)
    failed, and ``result.settled`` whether the sampled window had settled.
    Raises :class:`~rotorrub.rotor.params.ParameterError` for unusable input;
    Ctrl-C (KeyboardInterrupt) acts at the end of the compiled call under way,
    a short one (:func:`integrate_in_chunks`).

    ``y0`` is the dimensionless initial state (:func:`~rotorrub.rotor.models.model.initial_state`;
    default all zero). ``solver`` defaults to :func:`default_solver`:
    ``auto`` (DOP853 switching to RODAS where the film is stiff) at rtol
    1e-7, atol 1e-9 on the dimensionless state.

    ``params`` must be a :class:`~rotorrub.rotor.params.Params` (a plain dict raises
    TypeError pointing to :func:`~rotorrub.rotor.params.load_params`); ``speed=True``
    is refused (a flag is not a speed).
    """
    spec = SimulationSpec(speed=speed, transient=transient, periods=periods, samples_per_period=samples_per_period,
                          solver=solver, y0=None if y0 is None else tuple(np.ravel(y0)), settle=settle,
                          max_transient=max_transient)
    return run_simulation(params, spec)


def run_simulation(params: Params, spec: SimulationSpec) -> SimulationResult:
    """Run a validated :class:`~rotorrub.rotor.specs.SimulationSpec` (what :func:`simulate` does after building one)."""
    check_model_params(params, "simulate")
    speed, transient, periods, samples_per_period = spec.speed, spec.transient, spec.periods, spec.samples_per_period
    solver, settle, y0 = spec.solver, spec.settle, spec.y0
    system = rotor_system(params, speed)
    traj = integrate_in_chunks(
        system,
        initial_state(params, y0),
        solver,
        transient=int(transient),
        periods=int(periods),
        samples_per_period=int(samples_per_period),
        settle=settle,
        merge=getattr(rotor_model(params), "merge_accumulators", None),  # a machine's accumulators (models/fe_kernels.py)
    )
    return SimulationResult(
        params=params,
        speed=speed,
        transient=int(transient),
        periods=int(periods),
        samples_per_period=int(samples_per_period),
        solver=solver,
        trajectory=traj,
        state_names=system.state_names,
        settle=settle,
    )


# ---- interruptible integration ---------------------------------------------------


def integrate_in_chunks(
    system, y0: np.ndarray, solver: Solver, *, transient: int, periods: int, samples_per_period: int,
    settle: Settle | None = None, merge=None,
) -> Trajectory:
    """:func:`rotorrub.dynamics.integrate.integrate_in_chunks` of the rotor, in calls Ctrl-C can interrupt between.

    ``transient`` and ``periods`` are counts of revolutions; calls of about
    :data:`CHUNK_RHS` right-hand-side evaluations; the monitor's
    accumulators folded by :func:`~rotorrub.rotor.models.rotor.merge_accumulators` (or ``merge``: a machine's).
    Results agree with a single call to the tolerance (measured: 1e-8 at
    100 rad/s, 1e-12 at 361 rad/s, rtol 1e-7), not bit for bit.
    """
    merge = merge or merge_accumulators
    return integrate_interruptibly(system, y0, solver, transient=transient, periods=periods,
                                   samples_per_period=samples_per_period, settle=settle,
                                   merge_accumulators=merge, chunk_rhs=CHUNK_RHS)
