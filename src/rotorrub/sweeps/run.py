"""Running a sweep: plan -> executor -> store, with progress and resume."""

from __future__ import annotations

import signal
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Literal

import numpy as np
import xarray as xr

from ..dynamics.integrate.settle import Settle
from ..dynamics.integrate.solvers import Solver
from ..files.stores import Store
from ..rotor.params import ParameterError, Params
from ..rotor.progress import Progress, Reporter
from ..rotor.specs import default_solver
from . import store as st
from .executors import Executor, LocalPool, Serial
from .grid import Axis
from .plan import DEFAULT_LEAD, DEFAULT_MAX_TRANSIENT, DEFAULT_PERIODS, SweepSpec
from .worker import ClassifyTask, run_block, run_classify
from ..rotor.models.model import rotor_model


@dataclass
class SweepResult:
    """What :func:`run_sweep` did: the Dataset, and counts for a summary."""

    dataset: xr.Dataset
    spec: SweepSpec
    store: Any
    computed_points: int
    wall_s: float
    status_counts: dict[str, int] = field(default_factory=dict)
    repaired_points: int = 0

    def summary(self) -> dict:
        """Plain-JSON summary (what ``rotorrub bifurcation --json`` prints)."""
        ds = self.dataset
        ok = np.asarray(ds["status"].values) == 0
        settled = np.asarray(ds["settled_order"].values) > 0
        return {
            "store": None if not isinstance(self.store, (str, Path)) else str(self.store),
            "grid": [ax.describe() for ax in self.spec.axes],
            "speed": self.spec.speed,
            "continuation": self.spec.continuation,
            "points": self.spec.n_points,
            "computed_this_run": self.computed_points,
            "recomputed_damaged": self.repaired_points,
            "status_counts": self.status_counts,
            "settled_early_share": float(settled[ok].mean()) if ok.any() and self.spec.settle is not None else None,
            "wall_s": round(self.wall_s, 3),
        }


def run_sweep(
    spec: SweepSpec,
    store: Any = None,
    *,
    resume: bool = False,
    overwrite: bool = False,
    executor: Executor | None = None,
    progress: Progress = None,
    adopt_bifurcation: bool = False,
    say: Callable[[str], None] | None = None,
) -> SweepResult:
    """Compute every block of ``spec`` not yet in ``store`` and return the Dataset.

    ``store`` is a path to a Zarr directory, or ``None`` for an in-memory
    store (the Dataset is then loaded). Each finished block is written at
    once; an interruption (KeyboardInterrupt, kill) loses only the blocks
    in flight, and ``resume=True`` computes only the missing ones.
    With ``adopt_bifurcation`` (and ``resume``), a classifying sweep takes
    over a bifurcation store of the same settings: its Poincare samples
    are kept, and only the exponents of the non-periodic points are
    computed, from where their runs ended.

    A store on disk is locked for the run: a second writer gets
    :class:`~.store.StoreError` "store ... in use by process N" (a lock
    left by a killed process is taken over). On resume every block marked
    done is verified (:func:`.store.verify`: chunks decode, computed points
    have their data) and the damaged ones are recomputed, with a line to
    ``say`` (e.g. a print to stderr). On an interruption or failure the
    executor's workers are stopped at once (``abort``), not waited for.
    ``progress`` by point (:mod:`rotorrub.rotor.progress`; a classification
    of adopted points counts again from 0, over those points).
    """
    if store is None and resume:
        raise ParameterError("--resume needs a --store to resume from")
    lock = None
    if store is not None:
        parent = Path(store).absolute().parent
        if not parent.is_dir():
            raise st.StoreError(f"store {str(store)!r}: folder {str(parent)!r} does not exist")
        target = Store(Path(store), "sweep")
        lock = target.lock()
        target.remove_leftovers()
    try:
        return _run_locked(spec, store, resume, overwrite, executor, progress, adopt_bifurcation, say)
    finally:
        if lock is not None:
            lock.release()


def _run_locked(spec: SweepSpec, store: Any, resume: bool, overwrite: bool, executor: Executor | None,
                progress: Progress, adopt_bifurcation: bool, say: Callable[[str], None] | None) -> SweepResult:
    import zarr

    names = rotor_model(spec.params).states
    own_executor = executor is None
    if own_executor and not resume:
        executor = LocalPool() if len(spec.keys()) > 1 else Serial()
    if executor is not None and not resume:
        executor.warm_up()  # the workers start while the store is written
    repaired = 0
    try:
        if store is None:
            store_obj: Any = zarr.storage.MemoryStore()
            group = st.create(store_obj, spec, names)
        else:
            store_obj = Path(store)
            if resume:
                group = st.open_for_resume(store_obj, spec, adopt_bifurcation=adopt_bifurcation)
                check = st.verify(group, spec)
                if check.coordinates:
                    if say is not None:
                        say(f"rotorrub: coordinates {', '.join(check.coordinates)} of {str(store)!r} are damaged; "
                            "writing them again from the settings")
                    st.rewrite_coordinates(group, spec, list(check.coordinates))
                if check.damaged:
                    repaired = sum(_block_points(spec, key) for key in check.damaged)
                    first = next(iter(check.damaged.values()))
                    if say is not None:
                        say(f"rotorrub: {len(check.damaged)} block(s) marked done in {str(store)!r} are damaged "
                            f"({first}); recomputing their {repaired} points")
                    st.mark_pending(group, spec, list(check.damaged))
            else:
                group = st.create(store_obj, spec, names, overwrite=overwrite)
    except BaseException:
        if own_executor and executor is not None:
            executor.close()
        raise
    todo = st.pending(group, spec)
    done_points = spec.n_points - sum(_block_points(spec, key) for key in todo)
    if executor is None:
        executor = LocalPool() if len(todo) > 1 else Serial()
    start = time.perf_counter()
    computed = 0
    bar = Reporter(progress, spec.n_points, "sweep", "pt", initial=done_points)
    writer = st.BlockWriter(group, spec)
    try:
        tasks = (spec.task(key) for key in todo)
        for result in executor.imap_unordered(run_block, tasks):
            with _deferred_interrupt():
                writer.write(result)
            n = len(result.indices)
            computed += n
            failed = int(np.sum(result.values["status"] > 0))
            bar.advance(n, f"{failed} failed in last block" if failed else None)
        if spec.lyapunov_periods > 0:
            computed += _classify_stored(group, spec, executor, bar)
    except BaseException:
        # Interrupted or failed: the blocks in flight are lost anyway, so the workers are stopped
        # now rather than waited for (a block can take minutes).
        abort = getattr(executor, "abort", None)
        if abort is not None:
            abort()
        raise
    finally:
        bar.close()
        if own_executor:
            executor.close()
    wall = time.perf_counter() - start
    ds = st.open_dataset(store_obj)
    if store is None:
        ds = ds.load()
    return SweepResult(dataset=ds, spec=spec, store=store if store is not None else store_obj, computed_points=computed,
                       wall_s=wall, status_counts=st.status_counts(group), repaired_points=repaired)


def _classify_stored(group, spec: SweepSpec, executor: Executor, bar: Reporter) -> int:
    """Exponents for stored points left 'non-periodic' (an adopted bifurcation store)."""
    todo = st.unclassified(group, spec)
    if not todo:
        return 0
    bar.restart(sum(len(v) for v in todo.values()), "classify")

    def tasks():
        for key, indices in todo.items():
            poincare, final = st.read_points(group, spec, key, indices)
            yield ClassifyTask(key=key, indices=tuple(indices), points=tuple(spec.point(i, key[1]) for i in indices),
                               poincare=poincare, final_state=final, lyapunov_periods=spec.lyapunov_periods,
                               solver=spec.solver)

    n = 0
    for task, values in executor.imap_unordered(run_classify, tasks()):
        with _deferred_interrupt():
            st.write_classification(group, spec, task.key, list(task.indices), values)
        n += len(task.indices)
        bar.advance(len(task.indices))
    return n


@contextmanager
def _deferred_interrupt() -> Iterator[None]:
    """Hold a Ctrl-C until the block being written is complete (then raise it).

    The store stays consistent either way (``status`` goes last), but an
    interrupt inside zarr's event loop leaves its tasks pending and Python
    prints a page of warnings at exit instead of our one line.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received: list[int] = []
    deferred = [signal.SIGINT] + ([signal.SIGTERM] if signal.getsignal(signal.SIGTERM) not in (signal.SIG_DFL, signal.SIG_IGN, None) else [])
    previous = {sig: signal.signal(sig, lambda signum, frame: received.append(signum)) for sig in deferred}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        if received:
            handler = previous[received[0]]
            if callable(handler):
                handler(received[0], None)  # e.g. the CLI's SIGTERM handler, which raises
            raise KeyboardInterrupt


def _block_points(spec: SweepSpec, key: tuple[int, int, int]) -> int:
    i0, i1 = spec.block_range(key[0])
    return i1 - i0


def sweep(
    params: Params,
    name: str = "speed",
    values: Any = None,
    *,
    speed: float | None = None,
    param2: str | None = None,
    values2: Any = None,
    log: bool = False,
    log2: bool = False,
    continuation: Literal["fresh", "up", "down", "both"] = "fresh",
    transient: int | Literal["auto"] = "auto",
    max_transient: int = DEFAULT_MAX_TRANSIENT,
    settle: Settle | None = None,
    periods: int = DEFAULT_PERIODS,
    solver: Solver | None = None,
    block: int | None = None,
    lead: int = DEFAULT_LEAD,
    y0: Any = None,
    store: str | Path | None = None,
    resume: bool = False,
    overwrite: bool = False,
    executor: Executor | None = None,
    progress: Progress = None,
    lyapunov_periods: int = 0,
) -> xr.Dataset:
    """Sweep ``name`` (``"speed"`` [rad/s] or a parameter key, SI; of a finite-element machine a numeric ``--set``
    key, e.g. ``"rub.0.friction"``) over ``values``.

    >>> ds = rotorrub.sweep(p, "speed", np.arange(100, 1001, 1.0), store="bif.zarr")
    >>> ds.poincare.sel(state="x1")            # (speed, sample)

    With ``param2``/``values2`` it is a two-parameter map (dims ``(name,
    param2, sample, state)``). ``speed`` is the fixed shaft speed when
    neither axis is speed. ``transient="auto"`` discards revolutions until the
    Poincare samples repeat (:class:`~rotorrub.dynamics.integrate.Settle`; ``settle``
    overrides its tolerance), at most ``max_transient``; an integer is a
    fixed count. ``periods`` revolutions are then sampled. Continuation:
    ``fresh`` starts every point from ``y0`` (default: at rest, centred);
    ``up``/``down`` follow the branch in blocks (see
    :mod:`rotorrub.sweeps.plan` for the seams); ``both`` does both, along a
    ``direction`` dimension. ``executor`` defaults to a process pool over
    all cores (:class:`~rotorrub.sweeps.LocalPool`), or to this process
    when only one block is left to compute; also
    :class:`~rotorrub.sweeps.Serial`, :class:`~rotorrub.sweeps.DaskCluster`.
    ``y0`` is the dimensionless initial state (lengths / h, d/dtau).

    ``lyapunov_periods >= 20`` (0: off) also classifies each point: the largest
    Lyapunov exponent over that many revolutions where the Poincare samples
    are not periodic, then ``regime`` (:mod:`rotorrub.dynamics.classify`);
    period, rub type, whirl and the 0-1 test are always recorded.

    Returns the Dataset (lazily read from ``store`` when one is given).
    Failed points have NaN Poincare samples and their ``status`` code; they
    do not stop the sweep. Raises :class:`~rotorrub.rotor.params.ParameterError`
    for unusable input.
    """
    if values is None:
        raise ParameterError(f"{name}: give the values to sweep")
    if (param2 is None) != (values2 is None):
        raise ParameterError("param2 and values2 go together")
    if isinstance(transient, str):
        if transient != "auto":
            raise ParameterError(f"transient: give a number of revolutions or 'auto', got {transient!r}")
        transient, settle = max_transient, settle or Settle()
    spec = SweepSpec(
        params=params,
        axis=Axis(name, np.asarray(values, dtype=float), log=log),
        axis2=None if param2 is None else Axis(param2, np.asarray(values2, dtype=float), log=log2),
        solver=solver or default_solver("sweep"),
        speed=speed,  # SweepSpec checks it (check_speed: a bool is not a speed)
        continuation=continuation,
        periods=periods,
        transient=transient,
        settle=settle,
        block=block,
        lead=lead,
        y0=None if y0 is None else tuple(np.asarray(y0, dtype=float)),
        lyapunov_periods=lyapunov_periods,
    )
    return run_sweep(spec, store, resume=resume, overwrite=overwrite, executor=executor, progress=progress).dataset
