"""The Campbell diagram over a speed grid: modes, threshold, critical speeds, as one result."""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..specs.linear import CampbellSpec
from ..params import Params
from ..params.schema import check_params
from ..progress import Progress, Reporter
from .coefficients import NAMES
from ..modal_results import CriticalSpeeds, SpeedGrid
from .modes import BODIES, CriticalSpeed, ModalPoint, Threshold, find_critical_speeds, find_threshold, modal_point

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure


def provenance(params: Params) -> dict:
    """Attributes of every stored linear result: package version and parameters (SI)."""
    from ...version import __version__

    attrs = {"rotorrub_version": __version__, "parameters_json": json.dumps(params.to_dict(), sort_keys=True)}
    for key, value in params.to_dict().items():
        attrs[f"param_{key}"] = value
    return attrs


@dataclass(frozen=True)
class CampbellResult(SpeedGrid, CriticalSpeeds):
    """Linear analysis over ``speeds`` [rad/s]: one :class:`ModalPoint` each, the threshold and the critical speeds
    (``critical_speeds`` [rad/s]: :class:`~rotorrub.rotor.modal_results.CriticalSpeeds`)."""

    params: Params
    points: list[ModalPoint]
    threshold: Threshold | None
    critical: list[CriticalSpeed]

    @property
    def touching(self) -> list[float]:
        """Speeds [rad/s] at which the disk touches the stator at rest (the linear model leaves the rub out there)."""
        return [p.speed for p in self.points if p.equilibrium.touches_stator]

    def to_dict(self) -> dict:
        """The JSON object: ``points``, ``threshold`` (or None), ``critical_speeds`` (SI units)."""
        return {
            "points": [p.to_dict() for p in self.points],
            "threshold": None if self.threshold is None else self.threshold.to_dict(),
            "critical_speeds": self.critical_speeds,
        }

    def to_dataset(self) -> xr.Dataset:
        """xarray Dataset (SI): per speed the equilibrium and coefficients, per (speed, mode) the eigenvalues (NaN-padded)."""
        import xarray as xr

        n = len(self.points)
        nm = max(len(p.modes) for p in self.points)
        re = np.full((n, nm), np.nan)
        im = np.full((n, nm), np.nan)
        ld = np.full((n, nm), np.nan)
        wh = np.zeros((n, nm), dtype=np.int8)
        part = np.full((n, nm, len(BODIES)), np.nan)
        for i, p in enumerate(self.points):
            for j, m in enumerate(p.modes):
                re[i, j], im[i, j] = m.lam.real, m.lam.imag
                ld[i, j] = np.nan if m.log_decrement is None else m.log_decrement
                wh[i, j] = {"forward": 1, "backward": -1}.get(m.whirl, 0)
                for k, b in enumerate(BODIES):
                    part[i, j, k] = m.participation.get(b, 0.0)

        def col(get):
            return np.array([np.nan if (v := get(p)) is None else v for p in self.points], dtype=float)

        data = {
            "eigenvalue_real": (("speed", "mode"), re, {"units": "1/s", "long_name": "real part of the eigenvalue (growth rate)"}),
            "eigenvalue_imag": (("speed", "mode"), im, {"units": "rad/s", "long_name": "damped natural frequency"}),
            "log_decrement": (("speed", "mode"), ld, {"units": "1", "long_name": "-2 pi Re/|Im|"}),
            "whirl": (("speed", "mode"), wh, {"flag_values": [-1, 0, 1], "flag_meanings": "backward none_or_padding forward"}),
            "participation": (("speed", "mode", "body"), part, {"units": "1", "long_name": "share of the mode's displacement"}),
            "stable": (("speed",), np.array([p.stable for p in self.points])),
            "eccentricity": (("speed",), col(lambda p: p.equilibrium.eccentricity), {"units": "1"}),
            "attitude_deg": (("speed",), col(lambda p: p.equilibrium.attitude_deg), {"units": "degree"}),
            "sommerfeld": (("speed",), col(lambda p: p.equilibrium.sommerfeld), {"units": "1"}),
            "min_film_thickness": (("speed",), col(lambda p: p.equilibrium.min_film_thickness), {"units": "m"}),
            "touches_stator": (("speed",), np.array([p.equilibrium.touches_stator for p in self.points])),
        }
        for name, idx in (("disk", 0), ("journal", 1), ("stator", 2)):
            attr = ("disk", "journal", "stator")[idx]
            data[f"{name}_x"] = (("speed",), col(lambda p, a=attr: getattr(p.equilibrium, a)[0]), {"units": "m", "long_name": f"{name} centre at rest"})
            data[f"{name}_y"] = (("speed",), col(lambda p, a=attr: getattr(p.equilibrium, a)[1]), {"units": "m"})
        for name in NAMES:
            unit = "N/m" if name[0] == "k" else "N s/m"
            data[name] = (("speed",), col(lambda p, k=name: None if p.coefficients is None else getattr(p.coefficients, k)), {"units": unit})
        th = self.threshold
        attrs = {
            "title": "rotorrub linear analysis (Campbell diagram)",
            "threshold_speed": math.nan if th is None else th.speed,
            "threshold_whirl_frequency": math.nan if th is None else th.whirl_frequency,
            "critical_speeds": np.array(self.critical_speeds, dtype=float),
            "conventions": "film force on the journal -K d - C d'; model axes, gravity along -y, rotation +x towards +y",
            **provenance(self.params),
        }
        return xr.Dataset(data, coords={"speed": ("speed", self.speeds, {"units": "rad/s"}), "mode": np.arange(nm), "body": list(BODIES)}, attrs=attrs)

    def to_netcdf(self, path: str | os.PathLike) -> None:
        """Write :meth:`to_dataset` to ``path`` atomically (:func:`rotorrub.rotor.datasets.write_netcdf`)."""
        from ..datasets import write_netcdf

        write_netcdf(self.to_dataset(), path)

    def plot(self, path: str | os.PathLike | None = None) -> Figure:
        from ..plots.linear import plot_campbell

        return plot_campbell(self, path)


def campbell(params: Params, speeds, *, progress: Progress = None) -> CampbellResult:
    """Equilibrium, bearing coefficients and modes at each of ``speeds`` [rad/s] (increasing), with the threshold and critical speeds.

    The threshold is refined to 0.01 rad/s and the critical speeds to
    1e-6 rad/s inside the grid (both None/empty where the grid holds no
    crossing). Raises :class:`~rotorrub.rotor.linear.equilibrium.EquilibriumError`
    (naming the speed) where the bearing cannot carry its load,
    ParameterError (a ValueError) for a bad grid (:class:`~rotorrub.rotor.specs.linear.CampbellSpec`).
    """
    params = check_params(params, "campbell")
    return run_campbell(params, CampbellSpec(speeds=speeds), progress=progress)


def run_campbell(params: Params, spec: CampbellSpec, *, progress: Progress = None) -> CampbellResult:
    """Run a validated :class:`~rotorrub.rotor.specs.linear.CampbellSpec` (what :func:`campbell` does after building one);
    ``progress`` by speed (:mod:`rotorrub.rotor.progress`)."""
    params = check_params(params, "run_campbell")
    points = []
    with Reporter(progress, len(spec.speeds), "campbell", "speed") as report:
        for w in spec.speeds:
            points.append(modal_point(params, w))
            report.advance()
    return CampbellResult(params, points, find_threshold(params, points), find_critical_speeds(params, points))
