"""Coexisting attractors of the rotor: basins, fractions over speed, basin stability.

The generic machinery is :mod:`rotorrub.dynamics.basins`; this module feeds it the
rotor at a shaft speed (the stroboscopic map of one revolution, states in
the units of :func:`rotorrub.simulate`: lengths / h, derivatives d/dtau) and
describes each attractor found the way ``classify --json`` describes a
point: regime, period, largest Lyapunov exponent (per revolution), rub
type, whirl direction, plus its amplitude (largest |(x1, y1)| / h).

A finite-element machine (:class:`~rotorrub.rotor.fe.machine.Machine`) is taken
wherever ``params`` is: its states are named by node (``x1, dx1, y1, dy1`` of
node 1, ...), the states not varied start at its default initial state, and a
start with an oil-film journal outside its film is refused.

>>> import rotorrub
>>> from rotorrub.rotor.basins import rotor_basins
>>> p = rotorrub.load_params("paper-rigid", {"mu": 0.015})
>>> b = rotor_basins(p, 800.0, grid={"x1": (-1.5, 1.5, 5), "y1": (-1.5, 1.5, 5)})  # doctest: +SKIP
>>> b.summary()["attractors"][0]["regime"]  # doctest: +SKIP
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..dynamics.basins import (
    FAILED,
    UNRESOLVED,
    Assignment,
    Attractor,
    Entropy,
    Fraction,
    MapperSettings,
    Sampling,
    assign,
    assign_in_batches,
    attractor_counts,
    basin_entropy,
    basin_fractions,
    batch_starts,
    continue_fractions,
    grid_starts,
    perturbed_starts,
    stability,
    status_counts,
    stream_starts,
)
from ..dynamics.integrate import Solver
from .specs import default_solver
from .specs.basins import (
    BASIN_BATCH,
    BASIN_WIDTH,
    BASIN_EPS,
    BASIN_LYAPUNOV_PERIODS,
    BASIN_PERIODS,
    BASIN_TRANSIENT,
    FRACTION_THRESHOLD,
    FRACTIONS_SEED,
    BasinsSpec,
    FractionsSpec,
    check_box,
    check_grid,
    check_initial,
    check_samples,
)
from ..dynamics.numbers import finite_or_none
from .params import ParameterError, Params
from .classification import classify_run
from .progress import Progress, Reporter
from .models.machine_model import MachineModel
from .models.model import check_model_params, rotor_model

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure

    from ..dynamics.system import System

DESCRIBE_PERIODS = 100
DESCRIBE_SAMPLES_PER_PERIOD = 16  # dense samples per revolution: enough for the whirl angle (as the sweeps')
SCALE = 0.1  # size floor [h] of an attractor: 2 % of it (0.002 h) is the smallest match radius
REPRESENTATIVE_POINTS = 8


@dataclass(frozen=True)
class RotorMap:
    """Picklable factory of the rotor's :class:`~rotorrub.dynamics.system.System` at ``speed`` [rad/s]
    (compiled functions do not travel to worker processes; this does)."""

    params: Params
    speed: float

    def __call__(self) -> System:
        from .models import rotor_system

        return rotor_system(self.params, self.speed)

    def __reduce__(self):
        # A finite-element machine travels without its cache (its model and matrices, built again where it lands:
        # the model holds read-only mappings, which do not pickle).
        params = self.params
        if hasattr(params, "rotor_model") and getattr(params, "_cache", None):
            import dataclasses

            params = dataclasses.replace(params, _cache={})
        return (RotorMap, (params, self.speed))


# ---- ensembles of starts --------------------------------------------------------


def _index(params: Params, name: str, field_name: str) -> int:
    names = rotor_model(params).states
    if name not in names:
        raise ParameterError(f"{field_name}: unknown state {name!r}; states are {', '.join(names)}")
    return names.index(name)


def check_starts(params: Params, starts: np.ndarray, field_name: str = "grid") -> None:
    """Refuse starts outside the physical region: the journal at or beyond the bearing wall,
    ``|(x2, y2)| >= c / h`` (oil-film bearing; a pinned journal is held at zero anyway); on a finite-element
    machine, any oil-film journal at or beyond its film's failure eccentricity (``max_eccentricity c / h``)."""
    model = rotor_model(params)
    if isinstance(model, MachineModel):
        if model.journals and len(starts):
            ecc = np.max([np.hypot(starts[:, model.stations[j.station].x], starts[:, model.stations[j.station].y])
                          / (j.clearance * j.max_eccentricity) for j in model.journals], axis=0)
            model.check_journal_start(params, starts[int(np.argmax(ecc))], label=field_name)
        return
    if model.pinned(params.bearing) or starts.shape[1] < model.n_states:
        return
    wall = params.c / params.h
    r = model.journal_radius(starts)
    if np.any(r >= wall):
        raise ParameterError(
            f"{field_name}: starts put the journal at |(x2, y2)| = {float(r.max()):.4g} h, at or beyond the bearing wall "
            f"c/h = {wall:.4g}; keep the journal coordinates inside |(x2, y2)| < {wall:.4g}"
        )


def base_state(params: Params, initial: Mapping[str, float] | None = None) -> np.ndarray:
    """The state of the coordinates not varied: the model's default initial state (at rest, centred; a machine
    file's ``[initial]``), or as set in ``initial``."""
    y = rotor_model(params).default_state()
    for name, value in (initial or {}).items():
        y[_index(params, name, "initial")] = float(value)
    return rotor_model(params).hold_pinned(y, params.bearing)


def rotor_grid(params: Params, grid: Mapping[str, tuple[float, float, int]],
               initial: Mapping[str, float] | None = None) -> tuple[np.ndarray, tuple[str, ...], list[np.ndarray]]:
    """Starts on a grid: ``{state: (lo, hi, n)}``, n points from lo to hi, both included.

    Returns ``(starts, names, axes)``; starts in C order of ``names``.
    Raises ParameterError for an unknown state, lo >= hi, n < 2, a state
    given twice, or starts beyond the bearing wall (naming the field:
    ``grid``, ``initial``).
    """
    grid = check_grid(grid)
    initial = check_initial(initial, grid)
    axes, names, values = [], [], []
    for name, (lo, hi, n) in grid.items():
        v = np.linspace(lo, hi, n)
        axes.append((_index(params, name, "grid"), v))
        names.append(name)
        values.append(v)
    base = base_state(params, initial)
    check_starts(params, base[None, :], "initial")  # a journal set outside its film by --initial, named so
    starts, _ = grid_starts(base, axes)
    rotor_model(params).hold_pinned(starts, params.bearing)
    check_starts(params, starts, "grid")
    return starts, tuple(names), values


@dataclass(frozen=True)
class StartStream:
    """Batch ``k`` of the random starts in a box: ``StartStream(...)(k)``, ``batch`` states uniform in the
    ``spans`` ((state index, lo, hi), ...), the others from ``base``, pinned states held; a function of
    ``seed`` and ``k`` only (:func:`rotorrub.dynamics.basins.batch_starts`)."""

    params: Params
    base: np.ndarray
    spans: tuple[tuple[int, float, float], ...]
    batch: int
    seed: int

    def __call__(self, k: int) -> np.ndarray:
        starts = batch_starts(self.base, self.spans, self.batch, self.seed, k)
        return rotor_model(self.params).hold_pinned(starts, self.params.bearing)


def start_stream(params: Params, box: Mapping[str, tuple[float, float]], seed: int | None,
                 initial: Mapping[str, float] | None = None, batch: int = BASIN_BATCH) -> StartStream:
    """The stream of random starts uniform in ``{state: (lo, hi)}`` (the others from ``initial`` / at rest).

    ``seed`` None draws fresh entropy once (the stream is then fixed for the run). Raises ParameterError
    for an unknown or repeated state or a box reaching the bearing wall (naming ``box`` / ``initial``).
    """
    box = check_box(box)
    initial = check_initial(initial, box)
    spans = tuple((_index(params, name, "box"), lo, hi) for name, (lo, hi) in box.items())
    base = base_state(params, initial)
    check_starts(params, base[None, :], "initial")
    # The box's far corner decides whether any start can cross the wall (a random draw might miss it).
    corner = base.copy()
    for i, lo, hi in spans:
        corner[i] = max(abs(lo), abs(hi))
    check_starts(params, corner[None, :], "box")
    entropy = int(np.random.SeedSequence().entropy) if seed is None else int(seed)
    return StartStream(params, base, spans, int(batch), entropy)


def rotor_box(params: Params, box: Mapping[str, tuple[float, float]], samples: int, seed: int | None,
              initial: Mapping[str, float] | None = None, batch: int = BASIN_BATCH) -> np.ndarray:
    """The first ``samples`` starts of :func:`start_stream` (what a run of exactly ``samples`` starts draws)."""
    samples = check_samples(samples)
    stream = start_stream(params, box, seed, initial, batch)
    return stream_starts(stream, Sampling(samples, None, int(batch)), samples)


# ---- describing an attractor -----------------------------------------------------


def describe(params: Params, speed: float, attractor: Attractor, *, solver: Solver | None = None,
             lyapunov_periods: int = BASIN_LYAPUNOV_PERIODS) -> dict[str, Any]:
    """``classify --json``'s values for one attractor, from one of its stored Poincare points.

    ``DESCRIBE_PERIODS`` revolutions from the point give rub type, whirl and
    amplitude; a non-periodic attractor also gets the largest Lyapunov
    exponent over ``lyapunov_periods`` revolutions (per revolution), and
    the regime follows :func:`rotorrub.dynamics.classify.classify_motion`.
    """
    from .simulation import simulate

    solver = solver or default_solver()
    y0 = attractor.points[-1]
    r = simulate(params, speed, transient=0, periods=DESCRIBE_PERIODS, samples_per_period=DESCRIBE_SAMPLES_PER_PERIOD,
                 solver=solver, y0=y0)
    out: dict[str, Any] = {"id": attractor.id, "regime": "failed", "period": None, "mle": None, "uncertainty": None,
                           "zero_one": None, "rub": None, "whirl": None, "amplitude": None, "status": r.status}
    if r.status != "ok":
        return out
    m = classify_run(params, speed, r.poincare, r.trajectory.y_final, solver=solver, lyapunov_periods=lyapunov_periods)
    out.update({
        "regime": m.regime,
        "period": m.period_n if m.regime == "period-n" else None,
        "mle": finite_or_none(m.mle),
        "uncertainty": finite_or_none(m.uncertainty),
        "zero_one": finite_or_none(m.zero_one),
        "rub": r.rub_type,
        "whirl": r.whirl,
        "amplitude": finite_or_none(r.amplitude_range[1]),
    })
    return out


def share_json(f: Fraction) -> dict[str, Any]:
    """One category's share in the JSON: ``fraction``, ``uncertainty`` (binomial standard error),
    ``interval`` (95 % Wilson, [low, high]) and ``count`` of starts."""
    return {"fraction": finite_or_none(f.fraction), "uncertainty": finite_or_none(f.uncertainty),
            "interval": [finite_or_none(f.low), finite_or_none(f.high)], "count": int(f.count)}


def category_label(regime: str | None, period: int | None) -> str:
    """An attractor's category in words: ``period-3``, ``quasi-periodic``, ``chaotic``, ..."""
    return f"period-{period}" if regime == "period-n" and period else str(regime)


def is_periodic(regime: str | None) -> bool:
    """Whether an attractor's regime is a periodic orbit (``period-n``); every other settled one is non-periodic."""
    return regime == "period-n"


class Described:
    """Each attractor of one speed described once (:func:`describe`), and the shares the drawing counts.

    Keyed by the attractor object, whose id may change when it is matched over speed; the object is
    held, so its key stays its own.
    """

    def __init__(self, params: Params, speed: float, solver: Solver, lyapunov_periods: int) -> None:
        self.params, self.speed, self.solver, self.lyapunov_periods = params, float(speed), solver, lyapunov_periods
        self._cache: dict[int, tuple[Attractor, dict[str, Any]]] = {}

    def __call__(self, attractor: Attractor) -> dict[str, Any]:
        """Its description, with its current id."""
        key = id(attractor)
        if key not in self._cache:
            self._cache[key] = (attractor, describe(self.params, self.speed, attractor, solver=self.solver,
                                                    lyapunov_periods=self.lyapunov_periods))
        return {**self._cache[key][1], "id": attractor.id}

    def counts(self, labels: np.ndarray, attractors: Sequence[Attractor]) -> list[int]:
        """The shares whose intervals the drawing narrows: each attractor's, unresolved, failed
        (:func:`rotorrub.dynamics.basins.attractor_counts`), then each category's (:func:`category_counts`),
        the non-periodic attractors' together among them. Only attractors some start reached are described."""
        labels = np.asarray(labels).ravel()
        reached = [a for a in attractors if np.any(labels == a.id)]
        groups = category_counts(labels, reached, [self(a) for a in reached])
        return attractor_counts(labels, attractors) + list(groups.values())


def category_counts(labels: np.ndarray, attractors: Sequence[Attractor],
                    descriptions: Sequence[Mapping[str, Any]]) -> dict[str, int]:
    """Starts per category of attractor (:func:`category_label`: ``period-3``, ``chaotic``, ...) and
    ``non-periodic``: those on any attractor that is not a periodic orbit (chaotic, quasi-periodic or an
    undecided cloud). Unresolved and failed starts are in none of them."""
    labels = np.asarray(labels).ravel()
    out: dict[str, int] = {}
    non_periodic = 0
    for a, d in zip(attractors, descriptions, strict=True):
        c = int(np.sum(labels == a.id))
        key = category_label(d["regime"], d["period"])
        out[key] = out.get(key, 0) + c
        if not is_periodic(d["regime"]) and d["regime"] != "failed":
            non_periodic += c
    out["non-periodic"] = non_periodic
    return out


# ---- one speed -----------------------------------------------------------------------


@dataclass
class BasinsResult:
    """Attractors of the rotor at one speed and the starts that reach each.

    ``starts`` (N, states) in simulate's units; ``assignment.labels`` the
    attractor id per start (or -1 unresolved, -2 failed); on a grid,
    ``grid_names`` / ``grid_axes`` give the slice and ``image`` the labels
    in its shape (first name along rows). ``descriptions`` per attractor
    (:func:`describe`). ``entropy`` on a 2-D grid (:func:`rotorrub.dynamics.basins.basin_entropy`).
    """

    params: Params
    speed: float
    starts: np.ndarray
    assignment: Assignment
    descriptions: list[dict[str, Any]]
    settings: MapperSettings
    solver: Solver
    grid_names: tuple[str, ...] = ()
    grid_axes: list[np.ndarray] = field(default_factory=list)
    entropy: Entropy | None = None
    seed: int | None = None
    box: dict[str, tuple[float, float]] | None = None

    @property
    def labels(self) -> np.ndarray:
        return self.assignment.labels

    @property
    def sampled(self) -> Any:
        """How the random starts were drawn (:class:`rotorrub.dynamics.basins.Sampled`: starts, batches,
        the widest interval, whether the width was reached); None on a grid."""
        return self.assignment.sampled

    @property
    def image(self) -> np.ndarray | None:
        """Labels on the grid, shape of the grid axes (None for random starts)."""
        if not self.grid_axes:
            return None
        return self.labels.reshape(tuple(v.size for v in self.grid_axes))

    @property
    def attractors(self) -> list[Attractor]:
        return self.assignment.attractors

    def fractions(self) -> dict:
        """Per attractor id, and for -1 (unresolved) and -2 (failed): share of the starts with its
        binomial standard error (:func:`rotorrub.dynamics.basins.basin_fractions`); they sum to 1."""
        return basin_fractions(self.labels, self.assignment.ids)

    def summary(self) -> dict[str, Any]:
        """The JSON of ``rotorrub basins --json`` at one speed.

        Every start is in one category: an attractor (each with its
        ``regime``, ``period`` and ``fraction``), ``unresolved`` or
        ``failed``; these two are objects like an attractor's share
        (:func:`share_json`), ``failed`` with the integrator ``status`` and
        the ``kind`` (:func:`rotorrub.rotor.simulation.failure_kind`) counted.
        All the fractions sum to 1. ``sampling`` (random starts; None on a
        grid): ``starts``, ``batches``, ``cap``, ``width`` (None: a fixed
        number), ``widest`` (the widest 95 % interval of the shares counted:
        each attractor, each category, unresolved, failed) and
        ``width_reached`` (None when fixed).
        """
        from .simulation import failure_kind

        fr = self.fractions()
        failed = share_json(fr[FAILED])
        failed["status"] = status_counts(self.labels, self.assignment.status)
        kinds: dict[str, int] = {}
        for st, c in failed["status"].items():
            kind = failure_kind(st, self.solver) or "none"
            kinds[kind] = kinds.get(kind, 0) + c
        failed["kind"] = kinds
        atts = []
        for att, d in zip(self.attractors, self.descriptions, strict=True):
            f = fr[att.id]
            atts.append({
                "id": att.id,
                "regime": d["regime"],
                "period": d["period"],
                "mle": d["mle"],
                "rub": d["rub"],
                "whirl": d["whirl"],
                "amplitude": d["amplitude"],
                "poincare": [[finite_or_none(v) for v in row] for row in att.representative(REPRESENTATIVE_POINTS)],
                **share_json(f),
            })
        ent = None
        if self.entropy is not None:
            e = self.entropy
            ent = {"basin": e.basin, "boundary": e.boundary, "eps": e.eps, "fractal_boundary": e.fractal_boundary}
        return {
            "speed": self.speed,
            "states": list(rotor_model(self.params).states),
            "starts": int(self.labels.size),
            "attractors": atts,
            "unresolved": share_json(fr[UNRESOLVED]),
            "failed": failed,
            "entropy": ent,
            "sampling": None if self.sampled is None else self.sampled.summary(),
        }

    def to_dataset(self) -> xr.Dataset:
        """Labels (on the grid, or per sample), starts, revolutions used, attractor points; settings in attrs."""
        import xarray as xr

        from .datasets import provenance_attrs
        from ..dynamics.system import STATUS_CODES, STATUS_NAMES

        names = list(rotor_model(self.params).states)
        if self.grid_axes:
            dims = tuple(self.grid_names)
            shape = tuple(v.size for v in self.grid_axes)
            coords: dict[str, Any] = {n: ((n,), v, {"units": "1 (h or h/rad)"}) for n, v in zip(dims, self.grid_axes, strict=True)}
        else:
            dims, shape = ("start",), (self.labels.size,)
            coords = {"start": np.arange(self.labels.size)}
        kmax = max((a.points.shape[0] for a in self.attractors), default=1)
        pts = np.full((len(self.attractors), kmax, len(names)), np.nan)
        for i, a in enumerate(self.attractors):
            pts[i, : a.points.shape[0]] = a.points
        fails = np.array([STATUS_CODES.get(str(v), -1) for v in self.assignment.status], dtype="i1")
        ds = xr.Dataset(
            {
                "label": (dims, self.labels.reshape(shape), {"long_name": "attractor id (-1 unresolved, -2 failed)"}),
                "revolutions": (dims, self.assignment.periods.reshape(shape), {"long_name": "revolutions integrated"}),
                "status": (dims, fails.reshape(shape), {"long_name": "integrator status",
                                                         "flag_values": [-1, *STATUS_NAMES],
                                                         "flag_meanings": " ".join(["not-computed", *STATUS_NAMES.values()])}),
                "start_state": ((*dims, "state"), self.starts.reshape(*shape, len(names)), {"units": "1"}),
                "attractor_points": (("attractor", "point", "state"), pts, {"long_name": "stored Poincare points (NaN padded)"}),
                "attractor_period": (("attractor",), np.array([a.period for a in self.attractors], dtype="i4"),
                                     {"long_name": "period n of the orbit (0: a cloud)"}),
                "attractor_quasi_periodic": (("attractor",), np.array([a.quasi_periodic for a in self.attractors], dtype="i1"),
                                             {"long_name": "1: a cloud on a closed invariant curve (a torus)"}),
            },
            coords={**coords, "state": names, "attractor": [a.id for a in self.attractors]},
            attrs={
                "title": "rotorrub basins of attraction",
                "speed": self.speed,
                "speed_units": "rad/s",
                "summary_json": json.dumps(self.summary()),
                "descriptions_json": json.dumps(self.descriptions),
                "mapper_json": json.dumps(self.settings.__dict__),
                "sampling_json": json.dumps(None if self.sampled is None else self.sampled.summary()),
                "seed": -1 if self.seed is None else int(self.seed),
                **provenance_attrs(self.params, self.solver),
            },
        )
        return ds

    def to_zarr(self, path: str | os.PathLike, *, overwrite: bool = False) -> None:
        """Write :meth:`to_dataset` to a new Zarr store (:meth:`rotorrub.files.stores.Store.write_dataset`:
        locked, atomic; ``overwrite`` replaces only a store rotorrub wrote, else :class:`~rotorrub.files.stores.StoreError`)."""
        from ..files.stores import Store

        Store(Path(path), "basins").write_dataset(self.to_dataset(), overwrite=overwrite)

    def plot(self, path: str | os.PathLike | None = None) -> Figure:
        """Basin image coloured by attractor (2-D grid), or the starts' scatter; saved to ``path`` if given."""
        from .plots.basins import plot_basins

        return plot_basins(self, path)


def _settings(transient: int, periods: int, early_stop: bool) -> MapperSettings:
    try:
        return MapperSettings(transient=int(transient), periods=int(periods), early_stop=bool(early_stop), scale=SCALE)
    except ValueError as exc:
        raise ParameterError(str(exc)) from None


def rotor_basins(
    params: Params,
    speed: float,
    *,
    grid: Mapping[str, tuple[float, float, int]] | None = None,
    box: Mapping[str, tuple[float, float]] | None = None,
    samples: int = 0,
    seed: int | None = None,
    initial: Mapping[str, float] | None = None,
    transient: int = BASIN_TRANSIENT,
    periods: int = BASIN_PERIODS,
    early_stop: bool = True,
    eps: int = BASIN_EPS,
    solver: Solver | None = None,
    lyapunov_periods: int = BASIN_LYAPUNOV_PERIODS,
    width: float | None = BASIN_WIDTH,
    batch: int = BASIN_BATCH,
    executor: Any | None = None,
    progress: Progress = None,
    known: list[Attractor] | None = None,
) -> BasinsResult:
    """Basins of the rotor at ``speed`` [rad/s]: on a ``grid`` ({state: (lo, hi, n)}) or
    random starts in a ``box`` ({state: (lo, hi)}, ``seed``), drawn in batches of ``batch`` until every
    fraction's 95 % interval (each attractor, each category, unresolved, failed) is narrower than
    ``width``, at most ``samples`` (``width`` None: exactly ``samples``; :mod:`rotorrub.dynamics.basins.sampling`).

    Every start is followed until it settles on an attractor (early stop,
    :mod:`rotorrub.dynamics.basins.mapper`) or for at most ``transient + periods``
    revolutions. Each attractor is then described (:func:`describe`). On a
    2-D grid the basin entropy over boxes of ``eps`` pixels is computed.
    Raises ParameterError for bad input (unknown state, LO >= HI, N < 2,
    no samples, starts beyond the bearing wall: the rules of
    :class:`~rotorrub.rotor.specs.basins.BasinsSpec`).
    """
    params = check_model_params(params, "rotor_basins")
    spec = BasinsSpec(speed=speed, grid=grid, box=box, samples=samples, seed=seed, initial=initial, transient=transient,
                      periods=periods, early_stop=early_stop, eps=eps, lyapunov_periods=lyapunov_periods, width=width,
                      batch=batch, solver=solver)
    return run_basins(params, spec, executor=executor, progress=progress, known=known)


def run_basins(params: Params, spec: BasinsSpec, *, executor: Any | None = None, progress: Progress = None,
               known: list[Attractor] | None = None) -> BasinsResult:
    """Run a validated :class:`~rotorrub.rotor.specs.basins.BasinsSpec` (what :func:`rotor_basins` does after building one).

    ``executor``: where the blocks of starts run (None: here); ``progress`` by
    start, after each block (:mod:`rotorrub.rotor.progress`); ``known``
    attractors prime the early stop.
    """
    params = check_model_params(params, "run_basins")
    settings = _settings(spec.transient, spec.periods, spec.early_stop)
    names: tuple[str, ...] = ()
    axes: list[np.ndarray] = []
    described = Described(params, spec.speed, spec.solver, spec.lyapunov_periods)
    if spec.grid is not None:
        starts, names, axes = rotor_grid(params, spec.grid, spec.initial)
        with Reporter(progress, len(starts), "basins", "start") as report:
            res = assign(RotorMap(params, spec.speed), spec.solver, starts, settings, known=known, executor=executor,
                         progress=report.advance)
    else:
        stream = start_stream(params, spec.box or {}, spec.seed, spec.initial, spec.batch)
        with Reporter(progress, spec.samples, "basins", "start") as report:
            res = assign_in_batches(RotorMap(params, spec.speed), spec.solver, stream,
                                    Sampling(spec.samples, spec.width, spec.batch), settings, known=known,
                                    executor=executor, progress=report.advance, counts=described.counts)
        starts = res.starts
    return _finish(params, spec.speed, starts, res, settings, spec.solver, names, axes, spec.eps, spec.seed, spec.box,
                   described)


def _finish(params, speed, starts, res, settings, solver, names, axes, eps, seed, box, described: Described) -> BasinsResult:
    descriptions = [described(a) for a in res.attractors]
    entropy = None
    if len(axes) == 2 and min(v.size for v in axes) >= eps:
        entropy = basin_entropy(res.labels.reshape(axes[0].size, axes[1].size), eps)
    return BasinsResult(params=params, speed=speed, starts=starts, assignment=res, descriptions=descriptions,
                       settings=settings, solver=solver, grid_names=names, grid_axes=axes, entropy=entropy,
                       seed=seed, box=dict(box) if box else None)


# ---- basin stability -------------------------------------------------------------------


def basin_stability(result: BasinsResult, attractor_id: int, size: float, samples: int, seed: int | None = 0,
                    coords: Sequence[str] | None = None, executor: Any | None = None) -> dict[str, Any]:
    """Share of disturbances of ``size`` (uniform in [-size, size] on the states ``coords``, default the
    disk's four; lengths / h and d/dtau) about the stroboscopic points of attractor ``attractor_id``
    that return to it.

    The designer's robustness figure: 1 means every such kick dies out on
    the same orbit. Disturbances are followed like any start, the known
    attractors of ``result`` priming the early stop. Returns
    ``{"attractor", "size", "samples", "stability", "uncertainty", "elsewhere": {id: share}}``.
    """
    target = next((a for a in result.attractors if a.id == attractor_id), None)
    if target is None:
        raise ParameterError(f"stability: no attractor {attractor_id}; ids are {', '.join(str(a.id) for a in result.attractors)}")
    if not (size > 0 and math.isfinite(size)):
        raise ParameterError(f"stability_size: must be > 0 (lengths / h), got {size!r}")
    # Default: kick the disk (its four states), the body a disturbance reaches first.
    idx = list(rotor_model(result.params).disk.indices) if coords is None else [_index(result.params, c, "coords") for c in coords]
    starts = rotor_model(result.params).hold_pinned(perturbed_starts(target, size, samples, seed, idx), result.params.bearing)
    known = [Attractor(a.points.copy(), a.period, a.tol, a.scale, a.id) for a in result.attractors]
    res = assign(RotorMap(result.params, result.speed), result.solver, starts, result.settings, known=known, executor=executor)
    st = stability(res.labels, attractor_id)
    fr = basin_fractions(res.labels, res.ids)
    return {"attractor": attractor_id, "size": float(size), "samples": int(samples), "stability": st.fraction,
            "uncertainty": st.uncertainty,
            "elsewhere": {str(k): v.fraction for k, v in fr.items() if k != attractor_id and v.count}}


# ---- across speed -------------------------------------------------------------------------


@dataclass
class FractionsResult:
    """Basin fractions over shaft speed; attractor ids matched from one speed to the next."""

    params: Params
    speeds: np.ndarray
    results: list[BasinsResult]
    branches: Any = None  # hook: stable branches of rotorrub.dynamics.orbits (see compare_with_branches), drawn by plot()

    def summary(self) -> dict[str, Any]:
        """The JSON of ``rotorrub basins --speeds ... --json``."""
        return {"speeds": [float(s) for s in self.speeds], "results": [r.summary() for r in self.results]}

    def table(self) -> tuple[list[int], np.ndarray]:
        """``(ids, F)``: F[i, k] the fraction of attractor ids[k] at speeds[i] (0 where absent),
        then columns for unresolved and failed."""
        ids = sorted({a.id for r in self.results for a in r.attractors})
        F = np.zeros((len(self.results), len(ids) + 2))
        for i, r in enumerate(self.results):
            fr = r.fractions()
            for k, a in enumerate(ids):
                F[i, k] = fr[a].fraction if a in fr else 0.0
            F[i, -2] = fr[UNRESOLVED].fraction
            F[i, -1] = fr[FAILED].fraction
        return ids, F

    def plot(self, path: str | os.PathLike | None = None) -> Figure:
        from .plots.basins import plot_fractions

        return plot_fractions(self, path, branches=self.branches)


def rotor_fractions(
    params: Params,
    speeds: Sequence[float],
    *,
    box: Mapping[str, tuple[float, float]],
    samples: int,
    seed: int | None = FRACTIONS_SEED,
    initial: Mapping[str, float] | None = None,
    transient: int = BASIN_TRANSIENT,
    periods: int = BASIN_PERIODS,
    solver: Solver | None = None,
    lyapunov_periods: int = BASIN_LYAPUNOV_PERIODS,
    threshold: float = FRACTION_THRESHOLD,
    width: float | None = BASIN_WIDTH,
    batch: int = BASIN_BATCH,
    executor: Any | None = None,
    progress: Progress = None,
    store: str | os.PathLike | None = None,
    resume: bool = False,
    overwrite: bool = False,
) -> FractionsResult:
    """Basin fractions at each of ``speeds`` [rad/s], random starts from one stream at every speed.

    Each speed draws batches of ``batch`` starts (the same states at every speed, batch ``k`` a function
    of ``seed`` and ``k``) until every fraction's 95 % interval is narrower than ``width``, at most
    ``samples`` (``width`` None: exactly ``samples``), so one speed may have more starts than another.

    Attractors are seeded from the previous speed's and matched to them by
    the distance of their Poincare sets (:func:`rotorrub.dynamics.basins.continue_fractions`),
    so one id follows one attractor over speed. With ``store`` (a Zarr
    path) each speed is written as soon as it is done (group
    ``speed_NNNN``); ``resume`` reads the speeds stored there (same
    settings, else ParameterError naming them; every chunk of every stored
    speed verified, the first damaged speed and those after it computed
    again) and computes the rest, continuing from the last stored speed's
    attractors; ``overwrite`` replaces a store rotorrub wrote. The store is
    locked while the run writes it. The rules are
    :class:`~rotorrub.rotor.specs.basins.FractionsSpec`'s.
    """
    params = check_model_params(params, "rotor_fractions")
    spec = FractionsSpec(speeds=tuple(np.ravel(speeds)), box=box, samples=samples, seed=seed, initial=initial,
                         transient=transient, periods=periods, lyapunov_periods=lyapunov_periods, threshold=threshold,
                         width=width, batch=batch, solver=solver)
    return run_fractions(params, spec, executor=executor, progress=progress, store=store, resume=resume,
                         overwrite=overwrite)


def run_fractions(params: Params, spec: FractionsSpec, *, executor: Any | None = None,
                  progress: Progress = None, store: str | os.PathLike | None = None,
                  resume: bool = False, overwrite: bool = False,
                  say: Callable[[str], None] | None = None) -> FractionsResult:
    """Run a validated :class:`~rotorrub.rotor.specs.basins.FractionsSpec` (what :func:`rotor_fractions` does after building one).

    ``progress`` by start, the starts of every speed counted (:mod:`rotorrub.rotor.progress`); ``say``:
    where a resume reports the stored speeds it found damaged (e.g. a print to stderr).
    """
    params = check_model_params(params, "run_fractions")
    if store is None:
        return _run_fractions(params, spec, executor, progress, None, resume, overwrite, say)
    from ..files.stores import Store

    with Store(Path(store), "fractions").locked():
        return _run_fractions(params, spec, executor, progress, store, resume, overwrite, say)


def _run_fractions(params: Params, spec: FractionsSpec, executor, progress, store, resume: bool, overwrite: bool,
                   say) -> FractionsResult:
    speeds = np.array(spec.speeds)
    box, samples, seed, initial, solver = spec.box, spec.samples, spec.seed, spec.initial, spec.solver
    settings = _settings(spec.transient, spec.periods, True)
    stream = start_stream(params, box, seed, initial, spec.batch)
    sampling = Sampling(samples, spec.width, spec.batch)
    fingerprint = {"speeds": [float(v) for v in speeds], "box": {k: list(v) for k, v in box.items()},
                   "samples": int(samples), "width": spec.width, "batch": int(spec.batch), "seed": seed, "initial": dict(initial or {}), "mapper": settings.__dict__,
                   "lyapunov_periods": int(spec.lyapunov_periods), "threshold": float(spec.threshold),
                   "parameters": params.to_dict(), "solver": _describe_solver(solver)}
    results: list[BasinsResult] = []
    if store is not None:
        results = _open_fractions(store, fingerprint, resume, overwrite, say, params, settings, solver, seed, box)
    done = len(results)
    described: dict[float, Described] = {}

    def counts(value: float):
        described[float(value)] = Described(params, float(value), solver, spec.lyapunov_periods)
        return described[float(value)].counts

    def finish(step) -> None:
        r = _finish(params, step.value, step.assignment.starts, step.assignment, settings, solver, (), [], BASIN_EPS,
                    seed, box, described.pop(float(step.value)))
        results.append(r)
        report.update(samples * len(results))  # a speed that reached its width early counts as done
        if store is not None:
            _write_step(store, len(results) - 1, r)

    previous = [Attractor(a.points.copy(), a.period, a.tol, a.scale, a.id) for a in results[-1].attractors] if results else None
    next_id = 1 + max((a.id for r in results for a in r.attractors), default=0)
    with Reporter(progress, samples * len(speeds), "basins", "start", initial=samples * done) as report:
        continue_fractions(None, speeds[done:], solver, stream, settings, sampling=sampling, counts=counts,
                           executor=executor, progress=report.advance,
                           system_factory=lambda v: RotorMap(params, float(v)), threshold=spec.threshold,
                           previous=previous, next_id=next_id, on_step=finish)
    return FractionsResult(params=params, speeds=speeds, results=results)


def _describe_solver(solver: Solver) -> dict:
    from ..dynamics.integrate.solvers import describe as describe_solver

    return describe_solver(solver)


def _step_group(index: int) -> str:
    return f"speed_{index:04d}"


def _open_fractions(store, fingerprint: dict, resume: bool, overwrite: bool, say, params, settings, solver, seed,
                    box) -> list[BasinsResult]:
    """Create the store (:class:`rotorrub.files.stores.Store`, one group per speed) or read its finished, verified speeds."""
    from .datasets import provenance_attrs
    from ..files.stores import Store

    target = Store(Path(store), "fractions")
    path = os.fspath(store)
    if not resume:
        target.create_growing({"title": "rotorrub basin fractions over speed",
                               "fractions_json": json.dumps(fingerprint, sort_keys=True),
                               **provenance_attrs(params, solver)}, overwrite=overwrite)
        return []
    root = target.open_to_resume("fractions_json", fingerprint)

    def damaged(i: int, finished: int, why: dict[str, str]) -> None:
        if say is not None:
            say(f"rotorrub: speed {i + 1} of {path!r} is damaged ({'; '.join(f'{k}: {v}' for k, v in why.items())}); "
                f"computing it and the {finished - i - 1} after it again")

    # Each speed continues from the one before, so a damaged speed is computed again with every speed after it.
    finished = target.finished_groups(root, _step_group, damaged)
    return [_read_step(path, i, params, settings, solver, seed, box) for i in range(finished)]


def _write_step(store, index: int, r: BasinsResult) -> None:
    from ..files.stores import Store

    Store(Path(store), "fractions").append_group(_step_group(index), index, r.to_dataset())


def _read_step(path: str, index: int, params, settings, solver, seed, box) -> BasinsResult:
    """One stored speed: its starts, labels, attractors and descriptions as written, and how its starts were drawn."""
    import xarray as xr

    from ..dynamics.basins import Sampled
    from ..dynamics.system import STATUS_NAMES

    ds = xr.open_zarr(path, group=_step_group(index), consolidated=False).load()
    atts = []
    # Stores written before tori were recognised have no flag: their clouds read as not quasi-periodic.
    torus = ds["attractor_quasi_periodic"].values if "attractor_quasi_periodic" in ds else np.zeros(ds.sizes["attractor"])
    for k, aid in enumerate(ds["attractor"].values):
        pts = ds["attractor_points"].values[k]
        pts = pts[np.all(np.isfinite(pts), axis=1)]
        atts.append(Attractor(pts, int(ds["attractor_period"].values[k]), settings.tol, settings.scale, int(aid),
                              bool(torus[k])))
    status = np.array([STATUS_NAMES.get(int(c), "not-computed") for c in ds["status"].values.ravel()], dtype=object)
    starts = ds["start_state"].values.reshape(-1, ds.sizes["state"])
    # A store written before the starts were drawn to a width has no record of it: a fixed number.
    drawn = json.loads(ds.attrs.get("sampling_json", "null"))
    sampled = None if drawn is None else Sampled(drawn["starts"], drawn["batches"], drawn["width"],
                                                 math.nan if drawn["widest"] is None else drawn["widest"],
                                                 drawn["width_reached"], drawn["cap"])
    res = Assignment(labels=ds["label"].values.ravel().astype(np.int64), status=status,
                     periods=ds["revolutions"].values.ravel().astype(np.int64), attractors=atts, starts=starts,
                     sampled=sampled)
    return BasinsResult(params=params, speed=float(ds.attrs["speed"]), starts=starts, assignment=res,
                       descriptions=json.loads(ds.attrs["descriptions_json"]), settings=settings, solver=solver,
                       seed=seed, box=dict(box) if box else None)


# ---- against the continuation of periodic orbits (rotorrub.dynamics.orbits, once available) ---------------


def compare_with_branches(result: FractionsResult, branches: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Check every stable orbit of a continuation against the attractors found at its speed.

    ``branches``: one mapping per branch with ``label`` (str), ``speeds``
    (n,) [rad/s], ``points`` (n, states) a Poincare point of the orbit at
    each speed (simulate's units, at tau = 2 pi k) and ``stable`` (n,) bool.
    For each stable point at a speed of ``result`` (within 1e-9 rad/s):
    ``{"branch", "speed", "attractor": id or None, "verdict"}``; the verdict
    is ``"attractor"`` when the point lies on one of the attractors found
    there (:meth:`rotorrub.dynamics.basins.Attractor.contains_all`), else
    ``"below resolution"``: the orbit's basin drew none of the N starts, so
    its fraction is below about 1/N (the sampling's resolution, stated).
    """
    out = []
    speeds = np.asarray(result.speeds, dtype=float)
    for br in branches:
        for w, pt, ok in zip(np.asarray(br["speeds"], dtype=float), np.atleast_2d(br["points"]), np.asarray(br["stable"]), strict=True):
            if not ok:
                continue
            hit = np.flatnonzero(np.abs(speeds - w) <= 1e-9)
            if hit.size == 0:
                continue
            r = result.results[int(hit[0])]
            found = next((a.id for a in r.attractors if a.contains_all(pt[None, :])), None)
            n = r.labels.size
            out.append({"branch": br.get("label", ""), "speed": float(w), "attractor": found,
                        "verdict": "attractor" if found is not None else f"below resolution (fraction < ~1/{n})"})
    return out
