"""Assigning initial states to attractors of a stroboscopic map (any system).

The method is that of Attractors.jl's ``AttractorsViaRecurrences``, on the
Poincare points themselves instead of a cell grid. Each start is integrated
in chunks of ``chunk`` sampling periods (the :class:`~rotorrub.dynamics.system.System`'s
``period``: the forcing period, or a chosen interval for an autonomous
system); after every chunk its stroboscopic samples are tested, in order:

1. **failure**: the integrator stopped (bearing failure, blow-up, step
   underflow, ...): the start is ``FAILED``, with the status kept.
2. **known attractor** (the early stop): the latest ``hits`` samples all lie
   on one attractor found before (:func:`.attractors.find_on`): the start
   belongs to it.
3. **new periodic orbit** (also early): the latest samples repeat with some
   period ``n <= max_order`` within ``settle_tol * S`` (the settle rule,
   :func:`rotorrub.dynamics.classify.poincare_period` with ``latest=True``, here with the size floor ``scale``), so
   the start has reached a period-n orbit; if that orbit is not a known one,
   it is a new attractor of ``n`` points.
4. **maximum reached**: after ``transient + periods`` samples the last
   ``periods`` are the start's Poincare set. If they repeat with a period
   ``n <= max_order`` within ``period_tol * S`` (the loose test of
   :func:`rotorrub.dynamics.classify.poincare_period`, size floored at ``scale``), it is a period-n
   orbit; otherwise a cloud. A periodic set or a cloud is assigned to the
   known attractor it matches (:func:`.attractors.same_attractor`, a cloud
   merging into it). A cloud matching none becomes a new attractor only if
   it is *stationary*: at least ``STATIONARY_COVERAGE`` of the second half
   of the samples lie on the cloud of the first half, or it is a curve
   that does not drift (below). One still drifting (a slow spiral, a long
   chaotic transient leaving) is ``UNRESOLVED``. A new cloud is sampled on
   to ``cloud_periods`` points (once per attractor; a curve to at least
   :data:`~rotorrub.dynamics.classify.ZERO_ONE_MIN_SAMPLES`, 400), so that
   later starts find a dense set to land on.

   **Quasi-periodic** (a torus, its section a closed invariant curve): a
   new cloud whose points, all of them after sampling on (one start's
   contiguous samples: the 0-1 test needs a time series, not a merged
   cloud), have the correlation dimension of a curve
   (:func:`~rotorrub.dynamics.classify.section_dimension` below
   :data:`~rotorrub.dynamics.classify.CURVE_DIMENSION`, 1.5, over the
   states that move by more than ``period_tol`` of its size), are regular
   by the 0-1 test (:func:`~rotorrub.dynamics.classify.zero_one_test` on the
   state of largest spread, ``K`` below :data:`ZERO_ONE_REGULAR`; a strange
   attractor of dimension below 1.5, such as Henon's, has ``K`` near 1) and
   do not drift (:func:`~rotorrub.dynamics.classify.window_settled`: halves
   with the same centre and extent). Those are ``classify``'s tests, run on
   the section points alone (the mapper computes no exponent). Such a cloud
   is stationary even where the coverage test fails: near a resonance
   ``p/q`` the points advance along the curve in ``q`` slow arcs, and the
   second half of 100 samples continues the arcs of the first instead of
   falling on them. The attractor is flagged ``quasi_periodic``; it is
   matched, merged and stopped early on as any cloud.

With ``early_stop=False`` only steps 1 and 4 run: every start goes to the
maximum, the reference the early stop is tested against.

What it does not promise (as for any recurrence method): a start whose
transient shadows an attractor for ``hits`` samples and then leaves it is
assigned to that attractor; two attractors closer than their radii are not
told apart. Both shrink with a smaller ``tol`` and more ``hits``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..classify import (
    CURVE_DIMENSION,
    ZERO_ONE_MIN_SAMPLES,
    poincare_period,
    section_dimension,
    window_settled,
    zero_one_test,
)
from ..integrate import Solver
from .attractors import Attractor, add_attractor, find_on, same_attractor

if TYPE_CHECKING:
    from ..maps import Flow, StroboscopicMap
    from ..system import System  # typing only: the system module compiles its defaults on import

UNRESOLVED = -1  # label of a start that never settled on an attractor
FAILED = -2  # label of a start whose integration failed (status kept separately)
STATIONARY_COVERAGE = 0.8
ZERO_ONE_REGULAR = 0.5  # 0-1 test K below this: regular (K tends to 0 on a torus, to 1 in chaos)


@dataclass(frozen=True)
class MapperSettings:
    """How starts are followed and compared (module docstring); counts in sampling periods.

    ``max_order`` is the largest period n looked for (a count of sampling
    periods; the field keeps this spelling: basin stores record the settings).

    ``cloud_periods`` is the number of samples kept of a new cloud (the
    last ``periods`` of the start's run, then sampled on).

    ``tol`` is the match radius relative to the attractor size; ``scale``
    the size floor in the state's units (the typical magnitude of the
    state: an attractor at the origin has no size of its own).
    """

    transient: int = 500
    periods: int = 100
    cloud_periods: int = 300
    chunk: int = 10
    hits: int = 20
    tol: float = 0.02
    scale: float = 1.0
    settle_tol: float = 1e-6
    period_tol: float = 1e-3
    max_order: int = 16
    early_stop: bool = True

    def __post_init__(self) -> None:
        for name, low in (("transient", 0), ("periods", 2), ("cloud_periods", 0), ("chunk", 1), ("hits", 1), ("max_order", 1)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
                raise ValueError(f"{name}: must be an integer >= {low}, got {value!r}")
        for name in ("tol", "settle_tol", "period_tol"):
            value = getattr(self, name)
            if not (0.0 < value < 1.0):
                raise ValueError(f"{name}: must lie in (0, 1), got {value!r}")
        if not (self.scale > 0.0 and math.isfinite(self.scale)):
            raise ValueError(f"scale: must be a finite number > 0, got {self.scale!r}")


@dataclass
class Outcome:
    """What following one start gave: ``label`` an index into the attractor list, or
    :data:`UNRESOLVED` / :data:`FAILED`; ``status`` the integrator's; ``periods`` integrated."""

    label: int
    status: str
    periods: int
    final: np.ndarray


def follow(system: System, solver: Solver, y0: np.ndarray, known: list[Attractor], settings: MapperSettings) -> Outcome:
    """Follow one start until it is assigned (module docstring); may append to or grow ``known``."""
    from ..integrate import integrate  # the compiled loop loads here, so this package imports light

    s = settings
    total = s.transient + s.periods
    period = system.period  # the sampling period T, in the system's time
    buf = np.empty((total, system.n_states))
    y = np.ascontiguousarray(y0, dtype=float)
    k = 0
    while k < total:
        n = min(s.chunk, total - k)
        # t0 = k * period keeps the forcing phase of a non-autonomous system.
        tr = integrate(system, y, solver, transient=0, periods=n, t0=k * period)
        if not tr.ok:
            return Outcome(FAILED, tr.status, k + n, tr.y_final.copy())
        buf[k:k + n] = tr.samples
        y = tr.y_final
        k += n
        if not s.early_stop or k >= total:
            continue
        if k >= s.hits:
            i = find_on(known, buf[k - s.hits:k])
            if i >= 0:
                return Outcome(i, "ok", k, y.copy())
        period_n = poincare_period(buf[:k], s.settle_tol, s.max_order, floor=s.scale, latest=True)
        if period_n:
            new = Attractor(buf[k - period_n:k].copy(), period_n, s.tol, s.scale)
            return Outcome(add_attractor(known, new), "ok", k, y.copy())
    pts = buf[s.transient:]
    period_n = poincare_period(pts, s.period_tol, s.max_order, floor=s.scale)
    if period_n:
        new = Attractor(pts[-period_n:].copy(), period_n, s.tol, s.scale)
        return Outcome(add_attractor(known, new), "ok", k, y.copy())
    cloud = Attractor(pts.copy(), 0, s.tol, s.scale)
    for i, att in enumerate(known):
        if same_attractor(att, cloud):
            att.absorb(cloud.points)
            return Outcome(i, "ok", k, y.copy())
    # Only a new cloud must prove it is stationary; one on a known attractor just was matched.
    half = pts.shape[0] // 2
    first = Attractor(pts[:half].copy(), 0, s.tol, s.scale)
    stationary = first.coverage(pts[half:]) >= STATIONARY_COVERAGE
    curve = _on_curve(pts, s)
    if not (stationary or curve):
        return Outcome(UNRESOLVED, "ok", k, y.copy())
    # A curve is sampled long enough for the 0-1 test, which tells it from a thin strange attractor.
    extra = max(s.cloud_periods, ZERO_ONE_MIN_SAMPLES if curve else 0) - s.periods
    if extra > 0:
        # A new cloud is sampled longer (once per attractor): the denser its points, the sooner
        # later starts are recognised on it and the surer two samples of it merge.
        tr = integrate(system, y, solver, transient=0, periods=extra, t0=k * period)
        k += extra
        if tr.ok:
            pts = np.concatenate([pts, tr.samples])
            y = tr.y_final
        elif not stationary:
            return Outcome(UNRESOLVED, "ok", k, y.copy())
    torus = curve and _quasi_periodic(pts, s)
    if not (stationary or torus):
        return Outcome(UNRESOLVED, "ok", k, y.copy())
    cloud = Attractor(pts.copy(), 0, s.tol, s.scale, quasi_periodic=torus)
    return Outcome(add_attractor(known, cloud), "ok", k, y.copy())


def _on_curve(pts: np.ndarray, s: MapperSettings) -> bool:
    """Whether section points have the correlation dimension of a curve (NaN, too few points: no)."""
    # A state constant on the attractor (within period_tol of its size) is left out: scaled by its
    # spread, as section_dimension scales every state, its round-off would fill a dimension.
    size = max(float(np.abs(pts).max()), s.scale)
    moving = np.ptp(pts, axis=0) > s.period_tol * size
    dim = section_dimension(pts[:, moving])
    return bool(math.isfinite(dim) and dim < CURVE_DIMENSION)


def _quasi_periodic(pts: np.ndarray, s: MapperSettings) -> bool:
    """Whether section points lie on a closed invariant curve: a curve, regular by the 0-1 test, not drifting."""
    if not (_on_curve(pts, s) and window_settled(pts)):
        return False
    # The state of largest spread carries the motion (another may be constant on the attractor).
    k = zero_one_test(pts[:, int(np.argmax(np.ptp(pts, axis=0)))])
    return bool(math.isfinite(k) and k < ZERO_ONE_REGULAR)


# ---- blocks of starts (the unit of parallel work) ---------------------------------


@dataclass(frozen=True)
class BlockTask:
    """Starts to follow in one process.

    ``make_system`` is a picklable callable returning the compiled
    :class:`~rotorrub.dynamics.system.System` (compiled functions do not travel
    between processes; their cache does). ``known`` is the caller's
    attractor list when the block was handed out.
    """

    index: int
    make_system: Callable[[], System]
    solver: Solver
    settings: MapperSettings
    starts: np.ndarray
    known: tuple[Attractor, ...]


@dataclass
class BlockResult:
    """Per start: ``labels`` into ``known + found`` (or UNRESOLVED / FAILED), ``status``,
    ``periods`` integrated; ``found`` the attractors this block added (or grew)."""

    index: int
    labels: np.ndarray
    status: list[str]
    periods: np.ndarray
    attractors: list[Attractor]
    n_known: int


def run_block(task: BlockTask) -> BlockResult:
    """Follow the task's starts in order, each one seeing what the earlier ones found."""
    system = task.make_system()
    known = [Attractor(a.points.copy(), a.period, a.tol, a.scale, a.id, a.quasi_periodic) for a in task.known]
    n = task.starts.shape[0]
    labels = np.empty(n, dtype=np.int64)
    periods = np.empty(n, dtype=np.int64)
    status: list[str] = []
    for i in range(n):
        out = follow(system, task.solver, task.starts[i], known, task.settings)
        labels[i] = out.label
        periods[i] = out.periods
        status.append(out.status)
    return BlockResult(task.index, labels, status, periods, known, len(task.known))


@dataclass
class Assignment:
    """Where each start went.

    ``labels[i]``: the id (1, 2, ...) of the attractor start ``i`` reached,
    :data:`UNRESOLVED` or :data:`FAILED`; ``status[i]`` the integrator's
    status; ``periods[i]`` the sampling periods integrated for it.
    ``attractors`` by id order. Filled in by
    :func:`.sampling.assign_in_batches` (None otherwise): ``starts`` the
    states drawn, ``sampled`` how many and whether the width was reached
    (a :class:`.sampling.Sampled`).
    """

    labels: np.ndarray
    status: np.ndarray
    periods: np.ndarray
    attractors: list[Attractor] = field(default_factory=list)
    seed_labels: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    starts: np.ndarray | None = None
    sampled: Any = None

    @property
    def ids(self) -> list[int]:
        return [a.id for a in self.attractors]


class _SerialExec:
    workers = 1

    def imap_unordered(self, fn: Callable[[Any], Any], tasks: Any) -> Iterator[Any]:
        for t in tasks:
            yield fn(t)


@dataclass(frozen=True)
class SampledFlow:
    """Picklable zero-argument factory of a flow's compiled system sampled every ``interval``
    (a :class:`~rotorrub.dynamics.maps.Flow` of a module-level function travels to worker processes
    as the function and compiles again there)."""

    flow: Flow
    interval: float

    def __call__(self) -> System:
        return self.flow.sampled(self.interval)


def sampled_system(system: Flow | StroboscopicMap | Callable[[], System]) -> Callable[[], System]:
    """The mapper's picklable factory of the sampled System: a forced Flow over its period, a
    StroboscopicMap over its interval, or a factory (such as the rotor's) as it is."""
    from ..maps import Flow, StroboscopicMap

    if isinstance(system, StroboscopicMap):
        return SampledFlow(system.flow, system.interval)
    if isinstance(system, Flow):
        if system.period is None:
            from ..errors import ParameterError

            raise ParameterError("system: an autonomous flow has no period; give flow.stroboscopic(interval) to sample it")
        return SampledFlow(system, system.period)
    if not callable(system):
        raise TypeError("system: give a Flow, a StroboscopicMap or a zero-argument factory of a compiled System")
    return system


def assign(
    system: Flow | StroboscopicMap | Callable[[], System],
    solver: Solver | None,
    starts: np.ndarray,
    settings: MapperSettings | None = None,
    *,
    known: list[Attractor] | None = None,
    seeds: np.ndarray | None = None,
    executor: Any | None = None,
    block_size: int | None = None,
    progress: Callable[[int], None] | None = None,
) -> Assignment:
    """Assign every row of ``starts`` (N, states) to an attractor of the stroboscopic map.

    ``system``: a forced :class:`~rotorrub.dynamics.maps.Flow` (sampled
    once per period), a :class:`~rotorrub.dynamics.maps.StroboscopicMap`
    (over its interval: an autonomous flow's), or a picklable zero-argument
    factory of the compiled System (its ``period`` the sampling interval).
    ``solver``: the integration settings (None: the map's own, else
    ``auto`` at rtol 1e-8, atol 1e-10).
    ``known`` attractors (e.g. from the previous parameter value) and
    ``seeds`` (starts followed first and not counted, e.g. points of the
    previous value's attractors) prime the early stop. ``executor`` is any
    object with ``imap_unordered(fn, tasks)`` and ``workers`` (the sweeps'
    ``Serial``, ``LocalPool``, ``DaskCluster``); default: this process.
    Blocks are handed out lazily, each with the attractors found so far,
    so later blocks stop early on attractors found by earlier ones; the
    attractors a block finds are merged into the list here
    (:func:`.attractors.add_attractor`), and its labels renumbered.
    ``progress(n)`` is called with the number of starts finished.
    The labels do not depend on the executor when ``early_stop`` is off;
    with it on they may differ only where the early stop could (module
    docstring), and the set of attractors found does not.
    """
    from ..maps import default_flow_solver

    settings = settings or MapperSettings()
    solver = solver or getattr(system, "solver", None) or default_flow_solver()
    make_system = sampled_system(system)
    starts = np.ascontiguousarray(np.atleast_2d(np.asarray(starts, dtype=float)))
    executor = executor or _SerialExec()
    found: list[Attractor] = [] if known is None else list(known)
    for i, a in enumerate(found):
        a.id = a.id or i + 1
    seed_out: list[int] = []
    if seeds is not None and len(seeds):
        seed_system = make_system()
        for y in np.atleast_2d(seeds):
            out = follow(seed_system, solver, y, found, settings)
            seed_out.append(found[out.label].id if out.label >= 0 else out.label)
    n = starts.shape[0]
    workers = max(1, int(getattr(executor, "workers", 1)))
    if block_size is None:
        block_size = max(1, min(64, math.ceil(n / (4 * workers))))
    labels = np.full(n, UNRESOLVED, dtype=np.int64)
    periods = np.zeros(n, dtype=np.int64)
    status = np.array(["not-computed"] * n, dtype=object)

    def tasks() -> Iterator[BlockTask]:
        for b, lo in enumerate(range(0, n, block_size)):
            # Read when handed out: each block sees what the finished ones found.
            yield BlockTask(b, make_system, solver, settings, starts[lo:lo + block_size], tuple(found))

    for res in executor.imap_unordered(run_block, tasks()):
        remap = np.empty(len(res.attractors), dtype=np.int64)
        for j, att in enumerate(res.attractors):
            if j < res.n_known:
                # The block may have grown a known cloud: merge its points back.
                target = next(k for k, a in enumerate(found) if a.id == att.id)
                if att.points.shape[0] != found[target].points.shape[0]:
                    found[target].absorb(att.points)
                remap[j] = found[target].id
            else:
                att.id = 0
                remap[j] = found[add_attractor(found, att)].id
        lo = res.index * block_size
        lab = res.labels
        # a block whose starts all failed or never settled found no attractor: its labels stay the categories
        labels[lo:lo + lab.size] = np.where(lab >= 0, remap[np.clip(lab, 0, None)], lab) if remap.size else lab
        periods[lo:lo + lab.size] = res.periods
        status[lo:lo + lab.size] = res.status
        if progress is not None:
            progress(int(lab.size))
    return Assignment(labels=labels, status=status, periods=periods, attractors=sorted(found, key=lambda a: a.id),
                      seed_labels=np.array(seed_out, dtype=np.int64))
