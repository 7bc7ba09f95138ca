"""The result of a run-up or coast-down: samples, order tracking, spectra, summary, NetCDF."""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from ...dynamics.integrate.solvers import Solver, describe as describe_solver
from ..models.rotor import ACC_MAX_ECC, ACC_MAX_RADIUS, ACC_TIME
from ..params import ParameterError, Params
from .profiles import Profile
from .spectra import FullSpectrum, ShortTimeSpectra, full_spectrum, short_time_full_spectra
from .tracking import rub_intervals, track
from ..models.model import rotor_model

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure

TRACKING_JSON_KEYS = (
    "speed", "time", "amplitude_1x", "phase_1x_deg", "amplitude_1x_filtered", "phase_1x_filtered_deg", "forward_1x", "backward_1x",
    "amplitude_2x", "phase_2x_deg", "amplitude_half_x", "phase_half_x_deg",
    "journal_amplitude_1x", "journal_phase_1x_deg", "journal_x", "journal_y", "journal_eccentricity",
    "rub_fraction", "contact_angle_deg",
)  # fmt: skip


@dataclass
class RunupResult:
    """A run through a speed profile.

    ``keyphasor[k]``: the state at shaft angle ``phi = 2 pi (k + 1)`` (one per
    revolution); ``dense[j]``: at ``phi = 2 pi (j + 1) / K`` (``K =
    samples_per_revolution``). Rows are the rotor state of
    :func:`rotorrub.simulate` (lengths / h, velocities d/dphi, which is
    d/dtau at the instantaneous speed) and last the scaled time
    ``s = speed_ref * t``. Only whole revolutions are kept; after a failure
    (``status`` not ``ok``) they end before it, at ``phi_fail``.
    """

    params: Params
    profile: Profile
    solver: Solver
    samples_per_revolution: int
    keyphasor: np.ndarray
    dense: np.ndarray
    acc: np.ndarray
    status: str
    phi_fail: float | None
    counts: dict[str, int]
    start: dict[str, Any]
    speed_ref: float
    state_names: tuple[str, ...] = field(default=())
    node: str | None = None  # a machine's tracked node (None: its first rub station's, the Jeffcott rotor's disk)

    def __post_init__(self) -> None:
        if not self.state_names:
            self.state_names = rotor_model(self.params).states

    # ---- time bases --------------------------------------------------
    @property
    def is_machine(self) -> bool:
        return not isinstance(self.params, Params)

    @property
    def tracked(self):
        """The :class:`~rotorrub.rotor.models.model.Station` whose orders are tracked (the disk, or ``node``)."""
        model = rotor_model(self.params)
        return model.stations[self.node] if self.node is not None else model.disk

    @property
    def journal_clearance(self) -> float:
        """The (first) journal's bearing clearance c [m]; NaN for a machine without films."""
        if not self.is_machine:
            return float(self.params.c)
        js = rotor_model(self.params).journals
        return js[0].clearance * self.params.h if js else math.nan

    @property
    def rub_clearance(self) -> float | None:
        """The first rub station's clearance [m] (the Jeffcott rotor's h); None for a machine without rub."""
        if not self.is_machine:
            return float(self.params.h)
        rubs = rotor_model(self.params).rub_stations
        return rubs[0].clearance * self.params.h if rubs else None

    @property
    def has_journal(self) -> bool:
        return bool(rotor_model(self.params).journals) if self.is_machine else self.params.bearing != "rigid"

    @property
    def what(self) -> str:
        """What ran, in words (figure titles)."""
        if self.is_machine:
            return f"machine {self.params.source}, node {self.tracked.name}"
        return f"{self.params.stator} stator, {self.params.bearing} bearing"

    @property
    def revolutions(self) -> int:
        return self.keyphasor.shape[0]

    @property
    def phi(self) -> np.ndarray:
        """Shaft angle of each dense sample [rad]."""
        return 2 * math.pi * (np.arange(self.dense.shape[0]) + 1) / self.samples_per_revolution

    @property
    def time(self) -> np.ndarray:
        """Time of each dense sample [s]."""
        return self.dense[:, rotor_model(self.params).n_states] / self.speed_ref

    @property
    def speed(self) -> np.ndarray:
        """Shaft speed at each dense sample [rad/s]."""
        return np.asarray(self.profile.speed(self.time), dtype=float)

    @property
    def duration(self) -> float:
        """Simulated time [s] (to the end of the last whole revolution)."""
        return float(self.time[-1]) if self.dense.shape[0] else 0.0

    def coordinate(self, name: str) -> np.ndarray:
        """Dense samples of one rotor state, e.g. ``"x1"`` (lengths / h)."""
        try:
            return self.dense[:, self.state_names.index(name)]
        except ValueError:
            raise ValueError(f"unknown state {name!r}; states are {', '.join(self.state_names)}") from None

    # ---- order tracking ----------------------------------------------
    @cached_property
    def tracking(self) -> dict[str, np.ndarray]:
        """One entry per revolution (see :func:`rotorrub.rotor.runup.tracking.track`): speed, 1X/2X/1/2X, centreline, rub."""
        p = self.params
        model = rotor_model(p)
        if self.is_machine:  # the first journal is the centreline's; a machine without films has none
            c = model.journals[0].clearance * p.h if model.journals else math.nan
            pinned = not model.journals
        else:
            c, pinned = p.c, bool(model.pinned(p.bearing))
        return track(self.dense, self.samples_per_revolution, h=p.h, c=c, model=model, pinned=pinned,
                     speed_ref=self.speed_ref, speed_of_time=self.profile.speed, disk=self.tracked)

    @property
    def rub_intervals(self) -> list[list]:
        """``[[from_speed, to_speed, "forward" | "backward"], ...]`` in the order of the run."""
        tr = self.tracking
        return rub_intervals(tr["speed"], tr["rub_fraction"], tr["whirl"])

    # ---- spectra -----------------------------------------------------
    def uniform_time(self, coordinate: str = "disk", rate: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``(t, z)``: the orbit ``x + i y`` [m] of ``disk`` or ``journal`` resampled uniformly in time.

        ``rate`` [Hz] defaults to half the dense samples per revolution at the
        highest speed; a cubic spline through the dense samples (error of order
        ``(2 pi / K)^4`` of the orbit for the orders kept).
        """
        from scipy.interpolate import CubicSpline

        from ..models.model import BEARING

        if coordinate not in ("disk", "journal"):
            raise KeyError(coordinate)
        i = self.tracked.x if coordinate == "disk" else rotor_model(self.params).stations[BEARING].x
        t = self.time
        z = self.params.h * (self.dense[:, i] + 1j * self.dense[:, i + 2])
        if rate is None:
            rate = 0.5 * self.samples_per_revolution * max(self.profile.start, self.profile.end) / (2 * math.pi)
        tu = np.arange(t[0], t[-1], 1.0 / rate)
        return tu, CubicSpline(t, z)(tu)

    def full_spectrum(self, coordinate: str = "disk") -> FullSpectrum:
        """Full spectrum of the whole run (Hann window)."""
        t, z = self.uniform_time(coordinate)
        return full_spectrum(z, t[1] - t[0])

    def short_time_spectra(self, coordinate: str = "disk", windows: int = 60, min_revolutions: float = 16.0,
                           component: str = "orbit") -> tuple[ShortTimeSpectra, np.ndarray]:
        """Full spectra of about ``windows`` Hann windows, and the mean speed of each [rad/s].

        A window spans ``duration / windows`` or ``min_revolutions`` revolutions at the
        slowest speed, whichever is longer (so the orders stay resolved), and
        consecutive windows overlap as needed to give ``windows`` of them.
        ``component="x"``: of ``x`` alone (a real signal: its spectrum is
        symmetric, each side half the amplitude), for a conventional waterfall.
        """
        t, z = self.uniform_time(coordinate)
        if component == "x":
            z = z.real
        dt = t[1] - t[0]
        slow = 2 * math.pi * min_revolutions / min(self.profile.start, self.profile.end)
        nper = int(min(t.size, max(16, t.size / windows, slow / dt)))
        step = max(1, (t.size - nper) // max(windows - 1, 1))
        sts = short_time_full_spectra(z, dt, nper, step)
        return sts, np.asarray(self.profile.speed(t[0] + sts.time), dtype=float)

    def steady_linear_response(self, num: int = 400) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """``(speed [rad/s], amplitude [m], lag [deg])`` of the steady 1X disk response over the run's range.

        From :func:`rotorrub.rotor.linear.unbalance_response` (the rotor linearised about its equilibrium, rub left
        out; with a pinned bearing it is the Jeffcott rotor's closed form): the major semi-axis of the disk's
        orbit and its phase. None where the linear model does not exist (no static equilibrium of the bearing).
        """
        from ..linear import unbalance_response
        from ..linear.equilibrium import EquilibriumError

        w = np.linspace(min(self.profile.start, self.profile.end), max(self.profile.start, self.profile.end), num)
        if self.is_machine:
            # A machine without films or bows: its rotor's unbalance response at the tracked node (rub left out).
            if self.params.films or self.params.bows:
                return None
            from ..fe.linear import response_point

            node = int(self.tracked.name)
            pts = [response_point(self.params.nonlinear_rotor, float(v)) for v in w]
            lag = [pt.phase_deg(node) for pt in pts]
            return w, np.array([pt.amplitude(node) for pt in pts]), np.array([math.nan if v is None else v for v in lag])
        try:
            points = unbalance_response(self.params, w).to_dict()["points"]
        except (EquilibriumError, ParameterError):
            return None
        amp = np.array([q["disk_amplitude"] for q in points], dtype=float)
        lag = np.array([q["disk_phase_deg"] for q in points], dtype=float)
        return w, amp, lag

    # ---- summaries -----------------------------------------------------
    @property
    def max_relative_radius(self) -> float:
        """Largest |disk - stator| / h over the run (every step, on its interpolant)."""
        return float(self.acc[ACC_MAX_RADIUS]) if self.acc[ACC_TIME] > 0 else math.nan

    @property
    def min_film_thickness(self) -> float:
        """Smallest film thickness c (1 - e_max) [m]; NaN with a pinned bearing."""
        if self.is_machine:
            js = rotor_model(self.params).journals
            if not js or self.acc[ACC_TIME] <= 0:
                return math.nan
            return min(j.clearance * self.params.h * (1.0 - float(self.acc[j.acc])) for j in js)
        if self.params.bearing == "rigid" or self.acc[ACC_TIME] <= 0:
            return math.nan
        return self.params.c * (1.0 - float(self.acc[ACC_MAX_ECC]))

    @property
    def steps_per_revolution(self) -> float:
        return self.counts["accepted"] / max(self.revolutions, 1)

    @property
    def failure_kind(self) -> str | None:
        """``None`` (ok), ``"physical"`` (the rotor failed: bearing) or ``"numerical"``, as for
        :func:`rotorrub.simulate` (:func:`rotorrub.rotor.simulation.failure_kind`)."""
        from ..simulation import failure_kind

        return failure_kind(self.status, self.solver)

    @property
    def failed_at_start(self) -> bool:
        """True when the constant-speed run that gives the starting state failed (no revolution of the profile ran)."""
        return self.status != "ok" and self.start.get("status", "ok") != "ok"

    @property
    def message(self) -> str | None:
        """What failed and where, in words (None when the run is ok)."""
        if self.status == "ok":
            return None
        from ..simulation import failure_message

        if self.failed_at_start:
            where = (f"in the constant-speed run at {self.profile.start:g} rad/s that gives the starting state, "
                     "before the profile (start elsewhere or give an initial state)")
        else:
            rev = self.phi_fail / (2 * math.pi) if self.phi_fail is not None else math.nan
            where = f"in revolution {rev:.1f} of the profile, after {self.revolutions} whole revolutions"
        return failure_message(self.status, self.solver, self.params, where)

    def summary(self, tracking: bool = True) -> dict[str, Any]:
        """Plain JSON (what ``rotorrub runup --json`` prints)."""
        tr = self.tracking
        amp = tr["amplitude_1x"]
        k = int(np.nanargmax(amp)) if amp.size and np.any(np.isfinite(amp)) else None
        out: dict[str, Any] = {
            "profile": self.profile.describe(),
            "duration": _f(self.duration),
            "revolutions": self.revolutions,
            "samples_per_revolution": self.samples_per_revolution,
            "stator": self.params.stator,
            "bearing": self.params.bearing,
            "start": self.start,
        }
        if self.is_machine:
            out["machine"] = self.params.source
            out["node"] = int(self.tracked.name)
        if tracking:
            keys = [key for key in TRACKING_JSON_KEYS if key in tr]
            cols = [tr[key] for key in keys]
            whirl = tr["whirl"]
            out["tracking"] = [
                {**{key: _f(col[i], 7) for key, col in zip(keys, cols, strict=True)}, "whirl": "forward" if whirl[i] > 0 else "backward"}
                for i in range(amp.size)
            ]
        out.update({
            "rub_intervals": self.rub_intervals,
            "max_amplitude": _f(amp[k]) if k is not None else None,
            "speed_at_max": _f(tr["speed"][k]) if k is not None else None,
            "max_relative_radius": _f(self.max_relative_radius),
            "min_film_thickness": _f(self.min_film_thickness),
            "status": self.status,
            "failure_kind": self.failure_kind,
            "solver": describe_solver(self.solver),
            "steps": {**self.counts, "per_revolution": _f(self.steps_per_revolution)},
        })
        if self.status != "ok":
            out["failed_at"] = {"stage": "start" if self.failed_at_start else "profile", "phi": _f(self.phi_fail),
                                "revolution": _f(self.phi_fail / (2 * math.pi)) if self.phi_fail is not None else None}
            out["message"] = self.message
        return out

    # ---- output ----------------------------------------------------------
    def to_dataset(self) -> xr.Dataset:
        """xarray Dataset: per-revolution tracking (dim ``revolution``), keyphasor and dense samples; parameters in attrs."""
        import xarray as xr

        from ..datasets import provenance_attrs

        tr = self.tracking
        names = list(self.state_names) + ["s"]
        rev = np.arange(1, self.revolutions + 1)
        data = {key: (("revolution",), np.asarray(v, dtype=float)) for key, v in tr.items()}
        data["keyphasor"] = (("revolution", "state"), self.keyphasor, {"long_name": "state at phi = 2 pi n"})
        data["dense"] = (("sample", "state"), self.dense, {"long_name": "state uniform in shaft angle"})
        ds = xr.Dataset(
            data_vars=data,
            coords={
                "revolution": rev,
                "state": names,
                "sample_phi": (("sample",), self.phi, {"units": "rad"}),
                "sample_time": (("sample",), self.time, {"units": "s"}),
                "sample_speed": (("sample",), self.speed, {"units": "rad/s"}),
            },
            attrs={
                "title": "rotorrub run-up / coast-down",
                "profile_json": json.dumps(self.profile.describe()),
                "status": self.status,
                "failure_kind": self.failure_kind or "",  # netCDF has no null
                "message": self.message or "",
                "samples_per_revolution": self.samples_per_revolution,
                "speed_ref": self.speed_ref,
                "start_json": json.dumps(self.start),
                "length_scale": "states: lengths / h, velocities d/dphi; s = speed_ref * t; tracking in metres and degrees",
                **provenance_attrs(self.params, self.solver),
            },
        )
        for key in ("amplitude_1x", "amplitude_1x_filtered", "forward_1x", "backward_1x", "amplitude_2x", "amplitude_half_x", "x", "y", "journal_x", "journal_y"):
            if key in ds:
                ds[key].attrs["units"] = "m"
        ds["speed"].attrs["units"] = "rad/s"
        ds["time"].attrs["units"] = "s"
        return ds

    def to_netcdf(self, path: str | os.PathLike) -> None:
        """Write :meth:`to_dataset` to a NetCDF file, atomically (:func:`rotorrub.rotor.datasets.write_netcdf`: a failed
        write leaves the old file, or nothing, and raises :class:`~rotorrub.files.outputs.OutputError`)."""
        from ..datasets import write_netcdf

        write_netcdf(self.to_dataset(), path)

    def plot(self, path: str | os.PathLike | None = None, kind: str = "overview", steady: xr.Dataset | None = None) -> Figure:
        """A figure (``overview``: Bode, waterfall and full spectrum; or ``bode``, ``polar``,
        ``waterfall``, ``full-spectrum``, ``spectrogram``, ``orbit``, ``keyphasor``, ``centreline``);
        ``steady``: a bifurcation store's Dataset drawn under ``keyphasor``."""
        from ..plots.runup import plot_runup

        return plot_runup(self, path=path, kind=kind, steady=steady)


def _f(v, digits: int | None = None) -> float | None:
    if v is None:
        return None
    v = float(v)
    if not math.isfinite(v):
        return None
    return float(f"{v:.{digits}g}") if digits else v
