"""Results as xarray Datasets, with the parameters and settings that made them."""

from __future__ import annotations

import json
import os
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from ..version import __version__
from ..dynamics.integrate.solvers import describe as describe_solver

if TYPE_CHECKING:
    from ..dynamics.integrate.solvers import Solver
    from .params import Params


def provenance_attrs(params: Params, solver: Solver) -> dict:
    """Attributes every stored result carries: package version, parameters (SI), solver."""
    attrs = {"rotorrub_version": __version__, "parameters_json": json.dumps(params.to_dict(), sort_keys=True)}
    for key, value in params.to_dict().items():
        attrs[f"param_{key}"] = value
    attrs["solver_json"] = json.dumps(describe_solver(solver), sort_keys=True)
    return attrs


def simulation_dataset(result: Any) -> xr.Dataset:
    """Dataset of one :class:`rotorrub.rotor.simulation.SimulationResult` (io does not import the layer that makes it).

    Variables: ``poincare`` (sample, state), ``time_series`` (time, state),
    ``spectrum_x1``/``spectrum_y1`` (order), scalar diagnostics. Coordinates:
    ``tau`` of each sample and dense point, ``time`` in seconds, ``order``
    (frequency / running speed) and ``frequency`` [Hz].
    """
    from .models.model import rotor_model

    states = list(result.state_names)
    disk = rotor_model(result.params).disk  # x1, y1 of the Jeffcott rotor; a machine's first rub node
    x_name, y_name = states[disk.x], states[disk.y]
    sp_x = result.spectrum(x_name)
    sp_y = result.spectrum(y_name)
    ds = xr.Dataset(
        data_vars={
            "poincare": (("sample", "state"), result.poincare, {"long_name": "state at tau = 2 pi n", "units": "1"}),
            "time_series": (("time", "state"), result.time_series, {"long_name": "state on a uniform grid", "units": "1"}),
            "spectrum_x1": (("order",), sp_x.amplitude, {"long_name": f"amplitude spectrum of {x_name} (Hann)", "units": "1"}),
            "spectrum_y1": (("order",), sp_y.amplitude, {"long_name": f"amplitude spectrum of {y_name} (Hann)", "units": "1"}),
            "rub_fraction": ((), result.rub_fraction, {"units": "1"}),
            "max_relative_radius": ((), result.max_relative_radius, {"units": "1", "long_name": "max |disk-stator|/h"}),
            "max_contact_force": ((), result.max_contact_force, {"units": "N"}),
            "min_film_thickness": ((), result.min_film_thickness, {"units": "m"}),
        },
        coords={
            "state": states,
            "sample": np.arange(1, result.periods + 1),
            "sample_tau": (("sample",), result.trajectory.sample_t, {"units": "rad"}),
            "time": (("time",), result.time, {"units": "s"}),
            "tau": (("time",), result.tau, {"units": "rad"}),
            "order": (("order",), sp_x.order, {"long_name": "frequency / running speed", "units": "1"}),
            "frequency": (("order",), sp_x.hz, {"units": "Hz"}),
        },
        attrs={
            "title": "rotorrub single-speed simulation",
            "speed": result.speed,
            "speed_units": "rad/s",
            "transient_periods": result.transient,
            "transient_periods_used": result.transient_used,
            "settled_order": result.settled_order,
            "sampled_periods": result.periods,
            "samples_per_period": result.samples_per_period,
            "status": result.status,
            "message": result.message or "",
            # netCDF has no booleans or null: "true", "false", "undefined" (the run failed in the window)
            "settled": {True: "true", False: "false", None: "undefined"}[result.settled],
            "failure_kind": result.failure_kind or "",
            "length_scale": "lengths divided by the rub clearance h; derivatives d/dtau, tau = speed * t",
            **provenance_attrs(result.params, result.solver),
        },
    )
    return ds


def write_netcdf(ds: xr.Dataset, path: str | os.PathLike) -> None:
    """Write ``ds`` to a NetCDF file atomically (:func:`rotorrub.files.outputs.atomic_path`), with rotorrub's mark.

    A failure while writing (full disk, permissions) raises
    :class:`~rotorrub.files.outputs.OutputError` naming ``path`` and leaves no
    partial file: the old file, if any, stays as it was. A device
    (``/dev/null``, a pipe) gets the file's bytes, written in place: HDF5
    cannot write to a stream, so the file is made in a temporary folder first.
    """
    import shutil
    import tempfile

    from ..files.outputs import OutputError, atomic_path, is_regular_or_absent, software_tag

    ds = ds.copy(deep=False)
    ds.attrs["software"] = software_tag()  # the marker by which a later run knows the file as its own
    with atomic_path(path) as tmp:
        try:
            if is_regular_or_absent(tmp):
                ds.to_netcdf(tmp)
            else:
                with tempfile.TemporaryDirectory() as folder:
                    made = os.path.join(folder, "result.nc")
                    ds.to_netcdf(made)
                    with open(made, "rb") as src, open(tmp, "wb") as dst:
                        shutil.copyfileobj(src, dst)
        except RuntimeError as exc:  # netCDF4 reports HDF5 I/O failures (a full disk) as RuntimeError
            raise OutputError(f"{path}: cannot write ({str(exc).splitlines()[0] if str(exc) else type(exc).__name__})") from None
