"""The sweep's Zarr store: created whole, filled block by block, resumable.

Layout (an xarray Dataset, ``xr.open_zarr(path)``): dimensions ``<axis>``
(e.g. ``speed``), then ``<axis2>`` for a map and ``direction`` for
continuation ``both``, then ``sample`` (the sampled revolutions) and
``state``. Variable ``poincare`` has all of them; the per-point variables
of :data:`.worker.POINT_VARIABLES` the first ones. One chunk is one block
of the plan, so each finished block is one independent write. ``status``
is written last and is -1 where a point has not been computed: a store
interrupted at any moment (even by kill -9) shows exactly which blocks are
complete, and resuming recomputes only the others. The attribute
``sweep_json`` holds :meth:`.plan.SweepSpec.fingerprint`; a resume with
other settings is refused, naming them.

Safety (see :mod:`rotorrub.files.outputs`): a run holds a lock on the store
(:class:`~rotorrub.files.outputs.FolderLock`, taken by :func:`.run.run_sweep`);
``--overwrite`` replaces only a folder that :func:`ownership` recognises
as a sweep store; metadata are consolidated (``xr.open_zarr`` reads one
file, without a warning); and a resume first :func:`verify`-s the blocks
marked done, recomputing any whose data are missing or unreadable.
"""

from __future__ import annotations

import asyncio
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
import zarr
from zarr.core.sync import sync

from ..rotor.datasets import provenance_attrs
from ..rotor.models.rotor import STATUS_CODES
from ..files.stores import MARK, DamagedStoreError, Store, StoreError, array_damage, consolidate, metadata_damage, quiet_zarr, read_checked
from .plan import SweepSpec, differences
from ..dynamics.classify import REGIMES
from .worker import POINT_VARIABLES, BlockResult
from ..rotor.models.model import rotor_model

NOT_COMPUTED = -1
STATUS_LABELS = {NOT_COMPUTED: "not-computed", **{code: name for name, code in STATUS_CODES.items()}}

_ATTRS: dict[str, dict[str, Any]] = {
    "poincare": {"long_name": "state at tau = 2 pi n (Poincare map)", "units": "1"},
    "rub_fraction": {"long_name": "fraction of the sampled time in disk-stator contact", "units": "1"},
    "max_relative_radius": {"long_name": "max |disk - stator| / h", "units": "1"},
    "max_contact_force": {"long_name": "peak rub force", "units": "N"},
    "min_film_thickness": {"long_name": "minimum oil-film thickness", "units": "m"},
    "min_amplitude": {"long_name": "min disk orbit radius |(x1, y1)| / h", "units": "1"},
    "max_amplitude": {"long_name": "max disk orbit radius |(x1, y1)| / h", "units": "1"},
    "distinct_points": {"long_name": "distinct Poincare points in (x1, y1), within 1e-3 of the orbit radius", "units": "1"},
    "transient_used": {"long_name": "revolutions discarded before sampling", "units": "1"},
    "settled_order": {"long_name": "period n the transient settled on (0: ran its full length)", "units": "1"},
    "steps": {"long_name": "accepted integration steps", "units": "1"},
    "period": {"long_name": "period n of the Poincare samples (0: none up to 16)", "units": "1"},
    "regime": {
        "long_name": "motion (rotorrub.dynamics.classify)",
        "flag_values": [-1, *range(len(REGIMES))],
        "flag_meanings": " ".join(["not-computed", *REGIMES]),
    },
    "mle": {"long_name": "largest Lyapunov exponent per revolution (non-periodic points)", "units": "1/revolution"},
    "uncertainty": {"long_name": "batch-means standard error of mle", "units": "1/revolution"},
    "zero_one": {"long_name": "0-1 test for chaos K of x1 at tau = 2 pi n", "units": "1"},
    "rub": {"long_name": "rub type", "flag_values": [-1, 0, 1, 2], "flag_meanings": "not-computed none partial full"},
    "whirl": {"long_name": "whirl direction of the disk about the stator centre",
              "flag_values": [-2, -1, 0, 1], "flag_meanings": "not-computed backward undefined forward"},
    "final_state": {"long_name": "state at the end of the point's run", "units": "1"},
    "status": {
        "long_name": "integration status",
        "flag_values": list(STATUS_LABELS),
        "flag_meanings": " ".join(STATUS_LABELS.values()),
    },
}


@dataclass(frozen=True)
class Layout:
    """How a store's points fall into blocks, read from the store itself (no settings needed).

    Has the members of :class:`.plan.SweepSpec` that :func:`verify` and
    :func:`mark_pending` use, so ``rotorrub check`` can verify a store
    without rebuilding its sweep.
    """

    size: int
    block: int
    n2: int
    n_dirs: int

    @property
    def axis2(self) -> int | None:
        return self.n2 if self.n2 > 1 or self._two else None

    _two: bool = False

    @property
    def has_direction_dim(self) -> bool:
        return self.n_dirs > 1

    def block_range(self, b: int) -> tuple[int, int]:
        return b * self.block, min((b + 1) * self.block, self.size)

    def keys(self) -> list[tuple[int, int, int]]:
        n_blocks = -(-self.size // self.block)
        return [(b, j, d) for d in range(self.n_dirs) for j in range(self.n2) for b in range(n_blocks)]


def layout_of(group: zarr.Group) -> Layout:
    """The block layout of a sweep store (from its ``status`` array and ``block`` attribute)."""
    status = group["status"]
    names = list(status.metadata.dimension_names or ())
    shape = status.shape
    direction = bool(names) and names[-1] == "direction"
    n_axes = len(shape) - (1 if direction else 0)
    block = int(group.attrs.get("block", status.chunks[0]))
    return Layout(size=shape[0], block=block, n2=shape[1] if n_axes > 1 else 1,
                  n_dirs=shape[-1] if direction else 1, _two=n_axes > 1)


def dims(spec: SweepSpec) -> tuple[str, ...]:
    """Dimensions of the per-point variables."""
    out = tuple(ax.name for ax in spec.axes)
    return out + (("direction",) if spec.has_direction_dim else ())


def _chunks(spec: SweepSpec) -> tuple[int, ...]:
    return (spec.block,) + (1,) * (len(dims(spec)) - 1)


def _template(spec: SweepSpec, state_names: tuple[str, ...]) -> xr.Dataset:
    """The store's small variables, coordinates and attributes (``poincare`` is added by :func:`_add_poincare`)."""
    point_dims = dims(spec)
    shape = tuple(ax.size for ax in spec.axes) + ((2,) if spec.has_direction_dim else ())
    data_vars = {
        "final_state": ((*point_dims, "state"), np.full((*shape, len(state_names)), np.nan), _ATTRS["final_state"]),
    }
    for name, (dtype, fill) in POINT_VARIABLES.items():
        data_vars[name] = (point_dims, np.full(shape, fill, dtype=dtype), _ATTRS[name])
    coords: dict[str, Any] = {
        ax.name: ((ax.name,), ax.values, {"units": ax.unit, "scale": "log" if ax.log else "linear"}) for ax in spec.axes
    }
    coords["sample"] = (("sample",), np.arange(1, spec.periods + 1), {"long_name": "sampled revolution"})
    coords["state"] = (("state",), np.array(state_names, dtype=object), {"long_name": "lengths / h, derivatives d/dtau"})
    if spec.has_direction_dim:
        coords["direction"] = (("direction",), np.array(["up", "down"], dtype=object))
    attrs = {
        "title": "rotorrub sweep",
        "sweep_json": spec.fingerprint_json(),
        "swept": " x ".join(ax.name for ax in spec.axes),
        "continuation": spec.continuation,
        "block": int(spec.block),
        "lead": int(spec.lead),
        "length_scale": "lengths divided by the rub clearance h; derivatives d/dtau, tau = speed * t",
        **provenance_attrs(spec.params, spec.solver),
    }
    if spec.speed is not None:
        attrs["speed"] = float(spec.speed)
        attrs["speed_units"] = "rad/s"
    attrs.update(machine_attrs(spec.params))
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def machine_attrs(params: Any) -> dict[str, Any]:
    """A finite-element machine's record in a store (nothing for the Jeffcott rotor): ``machine`` (its source),
    ``machine_json`` (:meth:`~rotorrub.rotor.fe.machine.Machine.describe`, also inside ``sweep_json``, which a
    resume compares), and the rub station the figures follow: the first one (``rub_node``, its x state
    ``rub_coordinate``, its clearance in units of h ``rub_clearance``; the state unit h is the machine's smallest
    rub clearance)."""
    from ..rotor.params import Params

    if isinstance(params, Params):
        return {}
    model = rotor_model(params)
    out: dict[str, Any] = {"machine": params.source, "machine_json": json.dumps(params.describe(), sort_keys=True),
                           "length_scale": f"lengths divided by h = {model.h:.6g} m (the machine's smallest rub "
                                           "clearance); derivatives d/dtau, tau = speed * t",
                           "h": float(model.h), "rub_coordinate": model.states[model.disk.x]}
    if model.rub_stations:
        out["rub_node"] = int(model.rub_stations[0].node)
        out["rub_clearance"] = float(model.rub_stations[0].clearance)
    return out


def _add_poincare(group: zarr.Group, spec: SweepSpec, state_names: tuple[str, ...]) -> None:
    """Create the (large) ``poincare`` array empty, in the encoding xarray gave its float sibling ``final_state``.

    Through zarr directly because xarray can only declare an array without
    writing it from a dask array, and importing dask and building its graph
    would cost the parent seconds of CPU at the start of every sweep,
    while the workers waited.
    """
    sibling = group["final_state"]
    group.create_array(
        "poincare",
        shape=(*sibling.shape[:-1], spec.periods, len(state_names)),
        chunks=(*_chunks(spec), spec.periods, len(state_names)),
        dtype=sibling.dtype,
        fill_value=sibling.fill_value,
        serializer=sibling.serializer,
        compressors=sibling.compressors,
        filters=sibling.filters,
        dimension_names=(*dims(spec), "sample", "state"),
        attributes={**_ATTRS["poincare"], **{k: v for k, v in sibling.attrs.items() if k == "_FillValue"}},
    )


def create(store: Any, spec: SweepSpec, state_names: tuple[str, ...], *, overwrite: bool = False) -> zarr.Group:
    """Write the empty store (metadata, coordinates, 'not computed' markers), consolidated.

    A directory store is created by :meth:`rotorrub.files.stores.Store.create`:
    written aside and renamed into place, so a store that exists is always
    complete (zarr reads unwritten integer chunks as 0, which for
    ``status`` would mean "ok"); ``overwrite`` replaces only a store
    rotorrub wrote. The caller holds the store's lock.
    """
    encoding = {name: {"chunks": _chunks(spec)} for name in POINT_VARIABLES}
    encoding["final_state"] = {"chunks": (*_chunks(spec), len(state_names))}
    template = _template(spec, state_names)

    def write(target: Any) -> None:
        with quiet_zarr():
            template.to_zarr(target, mode="w", consolidated=False, encoding=encoding)
            _add_poincare(zarr.open_group(target, mode="r+", use_consolidated=False), spec, state_names)

    if not isinstance(store, (str, Path)):
        write(store)
        return zarr.open_group(store, mode="r+")
    Store(Path(store), "sweep").create(write, overwrite=overwrite)
    return zarr.open_group(str(store), mode="r+")


def open_for_resume(store: Any, spec: SweepSpec, *, adopt_bifurcation: bool = False) -> zarr.Group:
    """Open an existing store for more writes, refusing one made with other settings.

    With ``adopt_bifurcation``, a store made without Lyapunov exponents
    (``lyapunov_periods = 0``, a ``bifurcation`` store) but otherwise with
    the same settings is taken over for classification: its record says so
    from now on, and :func:`unclassified` lists the points still to decide.
    Raises :class:`StoreError` (one line) for a missing, half-created,
    foreign or damaged store.
    """
    if isinstance(store, (str, Path)):
        path = Path(store)
        if not path.exists():
            Store(path, "sweep").check_resumable()  # says why: missing, or its creation was interrupted
        damaged = metadata_damage(path)
        if damaged:
            raise DamagedStoreError(f"--resume: store {str(store)!r}: the metadata of {', '.join(damaged[:4])} are damaged; "
                                    "start it again with --overwrite")
        store = str(store)
    group, stored = open_store(store)
    wanted = spec.fingerprint()
    if adopt_bifurcation and stored.get("lyapunov_periods", 0) == 0 and wanted["lyapunov_periods"] > 0:
        stored = {**stored, "lyapunov_periods": wanted["lyapunov_periods"]}
        if not differences(stored, wanted):
            group.attrs["sweep_json"] = spec.fingerprint_json()
            if isinstance(store, str):
                consolidate(store)
    if stored.get("lyapunov_periods", 0) > 0 and wanted["lyapunov_periods"] == 0:
        raise StoreError(
            f"store {store!r} was extended by classify (Lyapunov exponents over {stored['lyapunov_periods']} "
            "revolutions at its non-periodic points); continue it with `rotorrub classify` and the same options, "
            "or give bifurcation a new --store"
        )
    rotors = [_rotor_named(f.get("parameters")) for f in (stored, wanted)]
    if rotors[0] != rotors[1]:
        raise StoreError(f"store {store!r} was made with another rotor: {rotors[0]}, this run {rotors[1]}; give a new "
                         "--store (or --overwrite to replace it)")
    diff = differences(stored, wanted)
    if diff:
        more = f" (and {len(diff) - 3} more)" if len(diff) > 3 else ""
        raise StoreError(f"store {store!r} was made with other settings: {'; '.join(diff[:3])}{more}")
    return group


def _rotor_named(parameters: Any) -> str:
    """What a fingerprint's parameters describe: a finite-element machine by its source, else the Jeffcott rotor."""
    if isinstance(parameters, dict) and "machine" in parameters:
        return f"finite-element machine {parameters['machine']!r}"
    return "the Jeffcott rotor"


REQUIRED = ("poincare", "final_state", *POINT_VARIABLES)


def open_store(store: Any, mode: str = "r+") -> tuple[zarr.Group, dict]:
    """The store's group and its recorded settings (:meth:`.plan.SweepSpec.fingerprint`).

    Raises :class:`StoreError` (one line) when it is not a sweep store, or
    its metadata are damaged (unreadable JSON, a missing attribute or array).
    """
    try:
        group = zarr.open_group(store, mode=mode)
    except (FileNotFoundError, zarr.errors.GroupNotFoundError, zarr.errors.NodeTypeValidationError) as exc:
        raise StoreError(f"store {str(store)!r} is not a rotorrub sweep store ({type(exc).__name__})") from None
    except (ValueError, KeyError, TypeError, OSError) as exc:
        raise DamagedStoreError(f"store {str(store)!r}: its metadata are damaged ({type(exc).__name__}: {str(exc)[:80]})") from None
    try:
        text = group.attrs["sweep_json"]
    except KeyError:
        raise StoreError(f"store {str(store)!r} is not a rotorrub sweep store (no sweep_json attribute)") from None
    try:
        stored = json.loads(text)
        if not isinstance(stored, dict) or "axes" not in stored:
            raise ValueError("not a sweep record")
    except (TypeError, ValueError) as exc:
        raise DamagedStoreError(f"store {str(store)!r}: its sweep_json attribute is damaged ({exc}); "
                         "the store cannot be resumed, start it again with --overwrite") from None
    missing = []
    for name in REQUIRED:
        try:
            group[name]
        except (KeyError, ValueError, TypeError, OSError):
            missing.append(name)
    if missing:
        raise DamagedStoreError(f"store {str(store)!r} is incomplete or damaged: arrays {', '.join(missing[:4])} missing or "
                         "unreadable; start it again with --overwrite")
    return group, stored


def pending(group: zarr.Group, spec: SweepSpec) -> list[tuple[int, int, int]]:
    """Keys of the blocks with any point not yet computed."""
    status = np.asarray(group["status"][...])
    todo = []
    for key in spec.keys():
        if np.any(status[_select(spec, key)] == NOT_COMPUTED):
            todo.append(key)
    return todo


# Values that no computed point can have: a chunk deleted from the store reads as its fill value
# (NaN for floats; 0 for the integers, where 0 steps is impossible for an ok point).
_FINITE_WHEN_OK = ("poincare", "final_state", "rub_fraction", "max_relative_radius", "min_amplitude", "max_amplitude")


@dataclass
class Integrity:
    """What :func:`verify` found: blocks by state, and why each damaged one is damaged (every variable named)."""

    blocks: int
    done: list[tuple[int, int, int]] = field(default_factory=list)
    pending: list[tuple[int, int, int]] = field(default_factory=list)
    damaged: dict[tuple[int, int, int], str] = field(default_factory=dict)
    coordinates: dict[str, str] = field(default_factory=dict)  # damaged arrays outside the blocks, and why

    @property
    def intact(self) -> bool:
        """Every block marked done has all its data, readable (pending blocks are allowed), and so do the coordinates."""
        return not self.damaged and not self.coordinates

    @property
    def damaged_variables(self) -> list[str]:
        """The variables with a damaged block or chunk, sorted."""
        return sorted({part.split(":")[0] for why in self.damaged.values() for part in why.split("; ")} | set(self.coordinates))

    def summary(self) -> dict:
        """Plain-JSON counts and every damaged block with its reasons."""
        return {"blocks": self.blocks, "done": len(self.done), "pending": len(self.pending),
                "damaged": len(self.damaged), "intact": self.intact, "complete": self.intact and not self.pending,
                "damaged_variables": self.damaged_variables,
                "damaged_blocks": [{"block": list(k), "reason": why} for k, why in self.damaged.items()],
                "damaged_coordinates": dict(self.coordinates)}


def _chunk(spec: SweepSpec | Layout, key: tuple[int, int, int], array: zarr.Array) -> tuple[int, ...]:
    """The chunk of ``array`` that holds block ``key`` (one block is one chunk of every array)."""
    b, j, d = key
    coords: tuple = (b,) + ((j,) if spec.axis2 is not None else ()) + ((d,) if spec.has_direction_dim else ())
    return coords + (0,) * (array.ndim - len(coords))


def verify(group: zarr.Group, spec: SweepSpec | Layout) -> Integrity:
    """Check every block of every variable: pending (a point not computed), done, or damaged.

    Damaged: a chunk of the block, in any variable, that does not decode
    (garbage, truncated, empty file) or whose file is missing (a missing
    chunk reads as the fill value: NaN, or 0 for the integers, which for
    ``status`` would mean "ok"); or, at points whose ``status`` is ok, data
    that a computed point always has but reads as missing: NaN in the
    Poincare samples, final state or per-point diagnostics, or 0 steps.
    Missing chunk files count only in stores that write every chunk (those
    carrying :data:`rotorrub.files.stores.MARK`; older ones are checked for the
    rest). Cost: one listing and one read of each array.
    """
    keys = spec.keys()
    report = Integrity(blocks=len(keys))
    must_exist = MARK in group.attrs
    reasons: dict[tuple[int, int, int], list[str]] = {}
    status_array = group["status"]
    status, bad = read_checked(status_array, [_chunk(spec, k, status_array) for k in keys], must_exist=must_exist)
    for key in keys:
        why = bad.get(_chunk(spec, key, status_array))
        if why is not None:
            reasons.setdefault(key, []).append(f"status: {why}")
        elif np.any(status[_select(spec, key)] == NOT_COMPUTED):
            report.pending.append(key)
        else:
            report.done.append(key)
    # A block whose status chunk is lost is checked like a done one, so every damaged variable is named.
    done = [*report.done, *reasons]
    for name in REQUIRED:
        if name == "status":
            continue
        array = group[name]
        values, bad = read_checked(array, [_chunk(spec, k, array) for k in done], must_exist=must_exist)
        for key in done:
            why = bad.get(_chunk(spec, key, array))
            if why is not None:
                reasons.setdefault(key, []).append(f"{name}: {why}")
                continue
            sel = _select(spec, key)
            ok = status[sel] == 0
            if key not in report.done or not ok.any():
                continue
            if name == "steps" and np.any(values[sel][ok] <= 0):
                reasons.setdefault(key, []).append("steps: missing data at computed points")
            elif name in _FINITE_WHEN_OK and not np.all(np.isfinite(values[sel][ok])):
                reasons.setdefault(key, []).append(f"{name}: missing (NaN) data at computed points")
    for name, array in group.arrays():
        if name not in REQUIRED:  # the coordinates, written whole at creation
            _, bad = read_checked(array, must_exist=must_exist)
            if bad:
                report.coordinates[name] = next(iter(bad.values()))
    for key in keys:
        if key in reasons:
            if key in report.done:
                report.done.remove(key)
            report.damaged[key] = "; ".join(reasons[key])
    return report


def _writable(group: zarr.Group, name: str) -> zarr.Array:
    """The array, writing every chunk even when it equals the fill value: a missing chunk is then damage.

    zarr skips chunks equal to the fill value by default, and a deleted
    integer chunk reads back as that value (0: "ok" for ``status``), so
    without every chunk on disk a lost one could not be told from data.
    """
    return group[name].with_config({"write_empty_chunks": True})


def mark_pending(group: zarr.Group, spec: SweepSpec | Layout, keys: list[tuple[int, int, int]]) -> None:
    """Make damaged blocks pending again: their chunks are deleted, then ``status`` set to not computed.

    Deleting first matters: writing a block that covers only part of a chunk
    (the last block) makes zarr read the old chunk, which may not decode.
    """
    store = group.store
    status = _writable(group, "status")
    for key in keys:
        for name in REQUIRED:
            array = group[name]
            sync(store.delete(f"{array.path}/{array.metadata.encode_chunk_key(_chunk(spec, key, array))}"))
        status[_select(spec, key)] = NOT_COMPUTED


def rewrite_coordinates(group: zarr.Group, spec: SweepSpec, names: list[str]) -> None:
    """Write the coordinate arrays ``names`` again from the sweep's settings (they are the spec's, not computed)."""
    template = _template(spec, rotor_model(spec.params).states)
    with quiet_zarr():
        for name in names:
            _writable(group, name)[...] = np.asarray(template[name].values)


def unclassified(group: zarr.Group, spec: SweepSpec) -> dict[tuple[int, int, int], list[int]]:
    """Per block, the first-axis indices of computed points whose regime still needs an exponent."""
    status = np.asarray(group["status"][...])
    regime = np.asarray(group["regime"][...])
    out = {}
    for key in spec.keys():
        sel = _select(spec, key)
        todo = np.nonzero((status[sel] == 0) & (regime[sel] == REGIMES.index("non-periodic")))[0]
        if todo.size:
            out[key] = [spec.block_range(key[0])[0] + int(i) for i in todo]
    return out


def read_points(
    group: zarr.Group, spec: SweepSpec, key: tuple[int, int, int], indices: list[int]
) -> tuple[np.ndarray, np.ndarray]:
    """Poincare samples and final states of some points of one block (stored order)."""
    sel = _select(spec, key)
    i0 = spec.block_range(key[0])[0]
    rows = [i - i0 for i in indices]
    poincare = np.asarray(group["poincare"][sel])[rows]
    final = np.asarray(group["final_state"][sel])[rows]
    return poincare, final


def write_classification(group: zarr.Group, spec: SweepSpec, key: tuple[int, int, int], indices: list[int],
                         values: dict[str, np.ndarray]) -> None:
    """Store the exponent and regime of some points of one block (``regime`` last)."""
    sel = _select(spec, key)
    i0 = spec.block_range(key[0])[0]
    rows = [i - i0 for i in indices]
    for name in ("mle", "uncertainty", "zero_one", "period", "regime"):
        array = _writable(group, name)
        current = np.asarray(array[sel])
        current[rows] = values[name]
        array[sel] = current


def _select(spec: SweepSpec | Layout, key: tuple[int, int, int]) -> tuple:
    b, j, d = key
    i0, i1 = spec.block_range(b)
    sel: tuple = (slice(i0, i1),)
    if spec.axis2 is not None:
        sel += (j,)
    if spec.has_direction_dim:
        sel += (d,)
    return sel


class BlockWriter:
    """Stores finished blocks; ``status`` goes last so a torn write reads as not computed.

    Opens the arrays once (looking one up reads its metadata from disk: half
    the cost of a block's write, measured) and writes the arrays of a block
    concurrently (one event-loop round trip instead of one per array).
    """

    def __init__(self, group: zarr.Group, spec: SweepSpec) -> None:
        self.spec = spec
        names = ["poincare", "final_state", *(name for name in POINT_VARIABLES if name != "status")]
        self._arrays = {name: _writable(group, name).async_array for name in names}
        self._status = _writable(group, "status")

    def write(self, result: BlockResult) -> None:
        i0, _ = self.spec.block_range(result.key[0])
        order = np.argsort(np.asarray(result.indices) - i0)
        sel = _select(self.spec, result.key)
        data = {"poincare": result.poincare[order], "final_state": result.final_state[order]}
        data.update({name: result.values[name][order] for name in POINT_VARIABLES if name != "status"})
        sync(_write_all([(self._arrays[name], value) for name, value in data.items()], sel))
        self._status[sel] = result.values["status"][order]


async def _write_all(pairs: list, sel: tuple) -> None:
    await asyncio.gather(*(array.setitem(sel, value) for array, value in pairs))


def open_dataset(store: Any) -> xr.Dataset:
    """The store as a lazily loaded xarray Dataset (consolidated metadata when the store has them).

    Raises :class:`StoreError` (one line) when the store's metadata cannot be read.
    """
    target = str(store) if isinstance(store, Path) else store
    consolidated = False
    if isinstance(target, str):
        try:
            consolidated = "consolidated_metadata" in json.loads((Path(target) / "zarr.json").read_text())
        except (OSError, ValueError, TypeError):
            consolidated = False
    try:
        return xr.open_zarr(target, consolidated=consolidated)
    except (ValueError, KeyError, TypeError, OSError, zarr.errors.BaseZarrError) as exc:
        raise StoreError(f"store {str(store)!r}: cannot read it ({type(exc).__name__}: {str(exc)[:80]})") from None


def open_input_store(path: str | Path, label: str) -> xr.Dataset:
    """A sweep store given as an input (``--from-store``, ``--background``, ``--map``, ``--steady``,
    ``plot``), verified in full before use; its lazily loaded Dataset.

    Every node's ``zarr.json`` must parse, every chunk of every array must
    decode, and every block marked done must have all its chunk files and
    data (:func:`verify`); pending blocks are allowed (a partial sweep is
    drawn as far as it got). Raises :class:`StoreError`: one line naming
    ``label`` and the store, saying how to repair it.
    """
    where = repr(str(path))
    target = Path(path)
    if not target.is_dir():
        raise StoreError(f"{label}: {where} is not a store (a folder written by `rotorrub bifurcation --store`)")
    try:
        broken = metadata_damage(target)
        if broken:
            raise DamagedStoreError(f"the metadata (zarr.json) of {', '.join(broken[:4])} are damaged")
        group, _ = open_store(str(target), mode="r")
        report = verify(group, layout_of(group))
        unreadable = array_damage(group, must_exist=False)  # chunks of pending blocks must decode too
        ds = open_dataset(target)
    except StoreError as exc:
        text = str(exc)
        raise StoreError(f"{label}: {text if text.startswith('store ') else f'store {where}: {text}'}") from None
    if not report.intact or unreadable:
        names = sorted(set(report.damaged_variables) | set(unreadable))
        raise StoreError(f"{label}: store {where} is damaged ({len(report.damaged)} block(s); variables "
                         f"{', '.join(names)}); `rotorrub check {path}` lists them, rerunning its sweep with --resume repairs them")
    return ds


def status_counts(group_or_ds: Any) -> dict[str, int]:
    """Number of points per status label."""
    status = np.asarray(group_or_ds["status"][...])
    codes, counts = np.unique(status, return_counts=True)
    return {STATUS_LABELS.get(int(c), f"code-{int(c)}"): int(n) for c, n in zip(codes, counts, strict=True)}
