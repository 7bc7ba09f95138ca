"""Sweep commands: ``bifurcation``, ``classify``, ``design`` and ``plot`` (figures from a store)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from pathlib import Path

import click

from ..rotor.specs import CLASSIFY_LYAPUNOV_PERIODS, DEFAULT_MAX_TRANSIENT, DEFAULT_PERIODS, check_lyapunov_periods, default_solver
from ..rotor.params import ParameterError, Params
from .app import SWEEP_EXIT_HELP, announce_long, as_option, check_budget, check_figure, cli, fail, load_kernels, one_line_errors, param_options, solver_from_options, solver_options
from .app import EXIT_OK, INVOCATION, check_workers_option, emit_json, fe_source, finish, json_option, model_from_options
from ..rotor.models.model import rotor_model


FOLLOW = ("none", "up", "down", "both")  # --follow; the sweep spec's continuation calls "none" "fresh"
SWEEP_OPTIONS = {"continuation": "--follow", "speed": "--speed", "block": "--block", "periods": "--periods",
                 "transient": "--transient/--max-transient", "lyapunov_periods": "--lyapunov-periods"}


def _axis(suffix: str, param: str | None, values: str | None, num: int | None, log: bool):
    """The axis of ``--param{suffix}``, ``--values{suffix}``, ``--num{suffix}``, ``--log{suffix}``."""
    from ..sweeps.grid import Axis, parse_span

    if param is None:
        given = [f"--{o}{suffix}" for o, v in (("values", values), ("num", num), ("log", log)) if v not in (None, False)]
        if given:
            fail(f"{'/'.join(given)}: given without --param{suffix}, so it would be ignored; "
                 f"add --param{suffix} KEY (or drop {'/'.join(given)})")
        return None
    if values is None:
        fail(f"--param{suffix}: give the values with --values{suffix} START:STOP --num{suffix} N (or START:STOP:STEP)")
    try:
        return Axis(param, parse_span(values, num, log, option=f"--values{suffix}", num_option=f"--num{suffix}"), log=log)
    except ParameterError as exc:
        fail(str(exc))


def _transient(text: str) -> str | int:
    if text.strip().lower() == "auto":
        return "auto"
    try:
        n = int(text)
    except ValueError:
        fail(f"--transient: give a number of revolutions or 'auto', got {text!r}")
    if n < 0:
        fail(f"--transient: must be >= 0 revolutions, got {n}")
    return n


def _sweep_options(f):
    """Options shared by `bifurcation` and `classify`."""
    options = [
        click.option("--speeds", metavar="START:STOP:STEP", help="Sweep the shaft speed [rad/s]; STOP is included when on the grid."),
        click.option("--param", metavar="KEY", help="Sweep this parameter instead (SI units), at a fixed --speed (a machine: a --set key, e.g. rub.0.friction)."),
        click.option("--values", metavar="START:STOP", help="Range of --param (with --num; or START:STOP:STEP)."),
        click.option("--num", type=int, help="Number of --values points."),
        click.option("--log", is_flag=True, help="Space --values logarithmically."),
        click.option("--speed", type=float, help="Fixed shaft speed [rad/s] when speed is not swept."),
        click.option("--param2", metavar="KEY", help="Second swept parameter: a two-parameter map."),
        click.option("--values2", metavar="START:STOP", help="Range of --param2 (with --num2)."),
        click.option("--num2", type=int, help="Number of --values2 points."),
        click.option("--log2", is_flag=True, help="Space --values2 logarithmically."),
        click.option("--follow", type=click.Choice(FOLLOW), default="none", show_default=True,
                     help="none: every point from rest; up/down: from the previous point's final state (blocks); both: up and down overlaid."),
        click.option("--transient", "transient_text", default="auto", show_default=True, help="Revolutions discarded: a number, or auto (until the Poincare points repeat)."),
        click.option("--max-transient", type=int, default=DEFAULT_MAX_TRANSIENT, show_default=True, help="Most revolutions discarded by --transient auto."),
        click.option("--settle-tol", type=float, default=1e-6, show_default=True, help="--transient auto: relative tolerance of the repeat test."),
        click.option("--periods", type=int, default=DEFAULT_PERIODS, show_default=True, help="Revolutions sampled per point (one Poincare point each)."),
        solver_options(rtol=default_solver("sweep").rtol, atol=default_solver("sweep").atol),
        click.option("--block", type=int, help="Points per task and store chunk (default 8; 32 with continuation)."),
        click.option("--workers", type=int, help="Local worker processes (default: all cores)."),
        click.option("--scheduler", metavar="ADDRESS", help="Run on a Dask distributed scheduler, e.g. tcp://10.0.0.5:8786."),
        click.option("--dask", "dask_mode", type=click.Choice(["local"]), help="Run on a Dask LocalCluster started here (--workers processes)."),
        click.option("--store", type=click.Path(file_okay=False), help="Zarr store written block by block (resumable)."),
        click.option("--resume", is_flag=True, help="Continue an interrupted run of the same command in --store."),
        click.option("--overwrite", is_flag=True, help="Replace an existing --store (only a rotorrub sweep store holding nothing else)."),
        json_option("Print one JSON summary object on stdout."),
        click.option("--quiet", is_flag=True, help="No progress bar."),
        click.option("--yes", is_flag=True, help="Start even when the estimate exceeds this machine's memory or a day of its cores."),
    ]
    for option in reversed(options):
        f = option(f)
    return param_options(f)


@dataclass(frozen=True)
class SweepOptions:
    """What a sweep command's options say, as click parsed them (the field names are click's parameter names).

    ``axis2_suffix`` is how the second axis's options are spelled in
    messages (``"2"``: ``--param2``; ``design`` calls them ``--param`` ...:
    ``""``). ``continue_existing``: an existing ``--store`` of the same
    settings (a bifurcation store for classify) is continued without
    ``--resume``, keeping its Poincare data (classify, design).
    """

    preset: str | None = None
    params_file: str | None = None
    sets: tuple[str, ...] = ()
    speeds: str | None = None
    param: str | None = None
    values: str | None = None
    num: int | None = None
    log: bool = False
    speed: float | None = None
    param2: str | None = None
    values2: str | None = None
    num2: int | None = None
    log2: bool = False
    follow: str = "none"
    transient_text: str = "auto"
    max_transient: int = DEFAULT_MAX_TRANSIENT
    settle_tol: float = 1e-6
    periods: int = DEFAULT_PERIODS
    method: str = "auto"
    rtol: float = 1e-6
    atol: float = 1e-8
    rk4_steps: int = 400
    block: int | None = None
    workers: int | None = None
    scheduler: str | None = None
    dask_mode: str | None = None
    store: str | None = None
    resume: bool = False
    overwrite: bool = False
    quiet: bool = False
    yes: bool = False
    lyapunov_periods: int = 0
    coord: str | None = None  # None: x1, on a machine its first rub station's x
    axis2_suffix: str = "2"
    continue_existing: bool = False

    @classmethod
    def from_click(cls, options: dict, **more) -> SweepOptions:
        known = {f.name for f in fields(cls)}
        return cls(**{k: v for k, v in {**options, **more}.items() if k in known})

    @property
    def continuation(self) -> str:
        """--follow as the sweep spec spells it (``none`` is ``fresh``)."""
        return "fresh" if self.follow == "none" else self.follow


def _axes(o: SweepOptions):
    """The swept axes (one, or two for a map) from --speeds or --param/--values/--num/--log and the second axis's options."""
    from ..sweeps.grid import Axis, parse_range

    if o.speeds and o.param:
        fail("give either --speeds or --param/--values, not both (for a map add --param2)")
    if o.speeds:
        _axis("", None, o.values, o.num, o.log)  # refuses --values/--num/--log without --param
        try:
            axis = Axis("speed", parse_range(o.speeds, "--speeds"))
        except ParameterError as exc:
            fail(str(exc))
    elif o.param:
        axis = _axis("", o.param, o.values, o.num, o.log)
    else:
        fail("nothing to sweep: give --speeds START:STOP:STEP or --param KEY --values START:STOP --num N")
    return axis, _axis(o.axis2_suffix, o.param2, o.values2, o.num2, o.log2)


def _check_machine_keys(machine, o: SweepOptions) -> None:
    """A machine's --param/--param2 must be a numeric --set key of a machine (whether this one has the entry, and
    each value, is for :meth:`~rotorrub.rotor.fe.machine.Machine.replace` to say, as for --set)."""
    from ..rotor.fe.machine import MACHINE_SET_HELP, axis_unit

    for suffix, key in (("", o.param), (o.axis2_suffix, o.param2)):
        if key is not None and key != "speed" and axis_unit(key) is None:
            fail(f"--param{suffix}: {key!r} is not a numeric value of a finite-element machine; sweep one of its numeric --set "
                 f"keys: {MACHINE_SET_HELP}, or the rotor's disk.I.m|Id|Ip, bearing.I.kxx..cyy, unbalance.I.magnitude|phase, "
                 "element.I.alpha|beta")


def _check_run_options(o: SweepOptions, p) -> bool:
    """The checks of the run options (counts, store, executor); returns whether an existing store is resumed."""
    if o.max_transient < 0:
        fail(f"--max-transient: must be >= 0 revolutions, got {o.max_transient}")
    if o.periods < 1:
        fail(f"--periods: must be >= 1 revolution, got {o.periods}")
    if o.resume and not o.store:
        fail("--resume needs --store (the store to continue)")
    resume = o.resume or bool(o.continue_existing and o.store and Path(o.store).exists() and not o.overwrite)
    if resume and o.overwrite:
        fail("give --resume or --overwrite, not both")
    if o.scheduler and o.dask_mode:
        fail("give --scheduler or --dask local, not both")
    names = rotor_model(p).states
    if o.coord is not None and o.coord not in names:
        fail(f"--coord: unknown state {o.coord!r}; states are {', '.join(names)}")
    _check_store(o.store, resume, o.overwrite, o.continue_existing)
    check_workers_option(o.workers)
    return resume


def _sweep_spec(o: SweepOptions):
    """Validate every sweep option and build the SweepSpec, before any kernel loads (exit 2 on bad input).

    Returns (spec, resume, estimate): whether an existing store is continued,
    and the size estimate announced before a long run.
    """
    p = model_from_options(o.preset, o.params_file, o.sets)  # a finite-element machine too
    if o.speeds and o.param:
        fail("give either --speeds or --param/--values, not both (for a map add --param2)")
    if not isinstance(p, Params):
        _check_machine_keys(p, o)
    else:
        from ..rotor.params.schema import NUMERIC_KEYS

        for suffix, key in (("", o.param), (o.axis2_suffix, o.param2)):
            if key is not None and key != "speed" and key not in NUMERIC_KEYS and "." in key:
                fail(f"--param{suffix}: {key!r} is a key of a finite-element machine (--preset fe-..., a machine file); "
                     f"the Jeffcott rotor's are {', '.join(NUMERIC_KEYS)}")
    estimate = _check_size(p, o, "--speeds" if o.speeds else "--values", f"--values{o.axis2_suffix}")
    axis, axis2 = _axes(o)
    transient = _transient(o.transient_text)
    resume = _check_run_options(o, p)
    from ..dynamics.integrate import Settle
    from ..sweeps.plan import SweepSpec  # import-cheap: the spec validates before the kernels load

    for ax in (axis, axis2):  # the ends of a parameter's range obey its rules (a machine's: as --set checks them)
        if ax is not None and ax.name != "speed":
            suffix = o.axis2_suffix if ax is axis2 else ""
            for value in (ax.values[0], ax.values[-1]):
                try:
                    p.replace(**{ax.name: float(value)})
                except ParameterError as exc:
                    # A value's error quotes it ("got ..."); one without is about the key (an entry the machine lacks).
                    if isinstance(p, Params):
                        fail(f"--values{suffix} {exc}")
                    msg = str(exc) if str(exc).startswith(ax.name) else f"{ax.name} = {float(value):g}: {exc}"
                    fail(f"--values{suffix} {msg}" if ", got " in msg else f"--param{suffix}: {msg}")
    solver = solver_from_options(o.method, o.rtol, o.atol, o.rk4_steps)
    try:
        settle = Settle(tol=o.settle_tol) if transient == "auto" else None
    except ValueError as exc:
        fail(f"--settle-tol: {exc}")
    try:
        spec = SweepSpec(params=p, axis=axis, axis2=axis2, solver=solver, speed=o.speed, continuation=o.continuation,
                         periods=o.periods, transient=o.max_transient if transient == "auto" else transient,
                         settle=settle, block=o.block, lyapunov_periods=o.lyapunov_periods)
    except ParameterError as exc:
        msg = as_option(exc, SWEEP_OPTIONS)
        if not isinstance(p, Params) and msg.startswith(f"{axis.name} = "):  # a grid point's machine (its states)
            msg = f"--values {msg}"
        fail(msg)
    return spec, resume, estimate


def _run_sweep(o: SweepOptions):
    """Validate (:func:`_sweep_spec`), load the kernels, run the sweep on the chosen executor; return the SweepResult."""
    spec, resume, estimate = _sweep_spec(o)
    if not resume:
        announce_long(estimate)
    load_kernels()
    from ..sweeps import DaskCluster, LocalPool, Serial, run_sweep

    try:
        if o.scheduler or o.dask_mode:
            executor = DaskCluster(o.scheduler, workers=o.workers)
        else:
            executor = Serial() if o.workers == 1 else LocalPool(o.workers)
    except ParameterError as exc:
        fail(str(exc))
    where = f"; the finished blocks are in {o.store!r}: rerun the same command with --resume" if o.store else ""
    INVOCATION.done.update({"store": o.store, "points": spec.n_points,
                            "finished_points": (lambda: _finished_points(o.store)) if o.store else 0})
    try:
        with one_line_errors(where):
            run = run_sweep(spec, o.store, resume=resume, overwrite=o.overwrite, executor=executor, progress=not o.quiet,
                            adopt_bifurcation=o.continue_existing, say=lambda text: click.echo(text, err=True))
    finally:
        executor.close()
    return run


def _finished_points(store: str) -> int:
    """Points of ``store`` whose block is marked done (what an interrupted sweep kept)."""
    from ..sweeps.store import open_dataset, status_counts

    counts = status_counts(open_dataset(store))
    return int(sum(v for k, v in counts.items() if k != "not-computed"))


def _span_size(text: str | None, num: int | None) -> int | None:
    """Points of a START:STOP:STEP or START:STOP (with ``num``) range, counted without building it
    (None when the text does not parse: the range's own parser then says why)."""
    if text is None:
        return None
    parts = str(text).split(":")
    try:
        values = [float(v) for v in parts]
    except ValueError:
        return None
    if len(values) == 3:
        start, stop, step = values
        if not (step > 0 and stop >= start and all(map(math.isfinite, values))):
            return None
        return math.floor((stop - start) / step) + 1
    return int(num) if len(values) == 2 and num is not None and num >= 1 else None


def _check_size(p, o: SweepOptions, option: str, option2: str):
    """Estimate the sweep from its options before building any grid: refuse a huge one (unless
    --yes). Returns the estimate (None when the ranges do not parse), announced once all checks passed."""
    from ..rotor.budget import SWEEP_POINT_ARRAYS, sweep_estimate
    from ..rotor.specs import check_count
    from ..sweeps.executors import default_workers
    from ..sweeps.grid import MAX_POINTS

    check_workers_option(o.workers)  # the estimate trusts these two
    if o.block is not None:
        try:
            check_count("block", o.block, 1, high=MAX_POINTS)
        except ParameterError as exc:
            fail(as_option(exc))
    values = o.values if o.param else None
    values2 = o.values2 if o.param2 else None
    n1 = _span_size(o.speeds if o.speeds else values, None if o.speeds else o.num)
    if n1 is None:
        return None
    n2 = _span_size(values2, o.num2) if values2 is not None else 1
    if n2 is None:
        return None
    points = n1 * n2 * (2 if o.continuation == "both" else 1)
    try:
        transient = o.max_transient if o.transient_text.strip().lower() == "auto" else int(o.transient_text)
    except ValueError:
        return None
    revs = max(transient, 0) + max(o.periods, 0) + max(o.lyapunov_periods, 0)
    cores = o.workers if o.workers else default_workers()
    estimate = sweep_estimate(points, revs, max(o.periods, 0), rotor_model(p).n_states, SWEEP_POINT_ARRAYS, o.block or 32, cores)
    names = option + ("/--num" if values is not None and o.num else "")
    names += (f" x {option2}" + ("/--num2" if o.num2 else "")) if values2 is not None else ""
    counts = "/--periods/--max-transient" + ("/--lyapunov-periods" if o.lyapunov_periods else "")
    check_budget(estimate, f"{names}{counts}", o.yes, time_limited=not o.scheduler, announce=False)
    if o.store and not o.yes and not Path(o.store).exists():
        from ..rotor.budget import disk_refusal

        why = disk_refusal(points, max(o.periods, 0), rotor_model(p).n_states, Path(o.store).absolute().parent, f"{names}/--periods")
        if why:
            fail(why)
    return estimate


def _check_store(store: str | None, resume: bool, overwrite: bool, adopt: bool) -> None:
    """--store before any computing (:meth:`rotorrub.files.stores.Store.check`): a new one can be written, an
    existing one is resumed or, with --overwrite, is a rotorrub store; in use by another run: refused."""
    if not store:
        if overwrite:
            fail("--overwrite needs --store (the store to replace)")
        return
    from ..files.stores import Store, StoreError

    try:
        Store(Path(store), "sweep").check(resume=resume, overwrite=overwrite)
    except StoreError as exc:
        fail(str(exc))


@cli.command(epilog=SWEEP_EXIT_HELP)
@_sweep_options
@click.option("--coord", help="Poincare coordinate plotted (x1, y1, ...; a machine: x3 for node 3).  [default: x1; a machine: its first rub node's x]")
@click.option("--out", type=click.Path(dir_okay=False), help="Figure: bifurcation diagram, or the map for two parameters.")
@click.option("--amplitude", "amplitude_out", type=click.Path(dir_okay=False), help="Figure of the max/min disk orbit radius.")
def bifurcation(coord, out, amplitude_out, as_json, **options):
    """Bifurcation diagram over speed or any parameter; two parameters make a map.

    A finite-element machine (``--preset fe-...``, ``--params machine.toml``) is swept in speed or in any numeric
    ``--set`` key of it (``--param rub.0.friction``, ``bearing.0.kxx``, ``film.0.mu``...), each point's machine made
    as ``--set`` makes it; the figures follow its first rub station (the Poincare x of that node, its orbit radius),
    and the store records the machine (attribute ``machine_json``), so ``--resume`` refuses a store made by another one.
    """
    o = SweepOptions.from_click(options, coord=coord)
    if o.param2 is not None and amplitude_out:
        fail("--amplitude: a response-amplitude figure needs a one-parameter sweep")
    check_figure("--out", out)
    check_figure("--amplitude", amplitude_out)
    run = _run_sweep(o)
    store = o.store
    from ..rotor.plots import plot_amplitude, plot_sweep

    if out:
        plot_sweep(run.dataset, out, coordinate=coord)  # None: x1, a machine's first rub station's x
    if amplitude_out:
        plot_amplitude(run.dataset, amplitude_out)
    summary = run.summary()

    def text() -> None:
        grid = " x ".join(f"{g['name']} {g['first']:g}..{g['last']:g} ({g['size']})" for g in summary["grid"])
        counts = ", ".join(f"{k} {v}" for k, v in summary["status_counts"].items())
        click.echo(f"{grid}: {summary['points']} points ({summary['computed_this_run']} computed in {summary['wall_s']:.1f} s): {counts}")
        if summary["settled_early_share"] is not None:
            click.echo(f"  transient settled early at {100 * summary['settled_early_share']:.0f} % of the points")
        for label, path in (("store", store), ("figure", out), ("amplitude", amplitude_out)):
            if path:
                click.echo(f"  {label}: {path}")

    finish(summary, EXIT_OK, text=text)


@cli.command(epilog=SWEEP_EXIT_HELP)
@_sweep_options
@click.option("--lyapunov-periods", type=int, default=CLASSIFY_LYAPUNOV_PERIODS, show_default=True,
              help="Revolutions of the Lyapunov estimate at each non-periodic point.")
@click.option("--out", type=click.Path(dir_okay=False), help="Bifurcation figure coloured by regime.")
def classify(lyapunov_periods, out, as_json, **options):
    """Classify the motion over a speed range: period-n, quasi-periodic, chaotic, unsettled.

    Prints the regime ranges in the paper's way, with the rub type and the
    whirl direction; with --json a list of per-point records. An existing
    --store of `bifurcation` with the same grid and settings is reused: its
    Poincare samples stay, and only the non-periodic points get a Lyapunov
    exponent (started where their runs ended). Interrupted, it continues.
    """
    try:
        check_lyapunov_periods(lyapunov_periods)
    except ParameterError as exc:
        fail(as_option(exc))
    o = SweepOptions.from_click(options, lyapunov_periods=lyapunov_periods, continue_existing=True)
    if o.param2 is not None:
        fail("classify needs a one-parameter sweep (no --param2)")
    check_figure("--out", out)
    run = _run_sweep(o)
    from ..sweeps.regimes import regime_records, regime_table

    records = regime_records(run.dataset)
    if out:
        from ..rotor.plots import plot_bifurcation

        plot_bifurcation(run.dataset, None, out, by_regime=True)  # x1, a machine's first rub station's x
    if as_json:
        emit_json({"command": "classify", "axis": run.spec.axis.name, "unit": run.spec.axis.unit, "points": records})
        return
    name = run.spec.axis.name
    for line in regime_table(records, name, run.spec.axis.unit):
        click.echo(line)


@cli.command()
@click.argument("store", type=click.Path(file_okay=False))
@click.option("--out", type=click.Path(dir_okay=False), required=True, help="Figure file (.png, .pdf, .svg).")
@click.option("--kind", type=click.Choice(["auto", "bifurcation", "amplitude", "map"]), default="auto", show_default=True)
@click.option("--coord", help="Poincare coordinate of a bifurcation diagram.  [default: x1; a machine's store: its first rub node's x]")
@click.option("--by-regime", is_flag=True, help="Colour a bifurcation diagram by the classified regime.")
def plot(store, out, kind, coord, by_regime):
    """Draw a figure from a sweep store (also a partial one)."""
    check_figure("--out", out)
    if not Path(store).is_dir():
        fail(f"store {store!r} does not exist")
    from ..rotor.plots import plot_amplitude, plot_bifurcation, plot_map, plot_sweep
    from ..sweeps.store import StoreError, open_input_store

    try:
        ds = open_input_store(store, store)
    except StoreError as exc:
        fail(str(exc))
    try:
        draw = {"auto": lambda: plot_sweep(ds, out, coord, by_regime=by_regime),
                "bifurcation": lambda: plot_bifurcation(ds, coord, out, by_regime=by_regime),
                "amplitude": lambda: plot_amplitude(ds, out), "map": lambda: plot_map(ds, out)}[kind]
        draw()
    except (ValueError, KeyError, OSError) as exc:
        fail(f"{store}: {str(exc).splitlines()[0] if str(exc) else type(exc).__name__}")
    except Exception as exc:  # noqa: BLE001 - a chunk that does not decode raises the codec's own error types
        fail(f"{store}: cannot read its data ({type(exc).__name__}); `rotorrub check {store}` tells which blocks are damaged")
    click.echo(f"figure: {out}")


def _machine_design_default(preset, params_file, sets) -> str:
    """``rub.0.stator.stiffness``, the machine's counterpart of the Jeffcott rotor's ks; refused in one line when its first
    rub has no stator with dynamics (or it has no rub), naming the fix."""
    machine = model_from_options(preset, params_file, sets)
    if not machine.rubs or machine.rubs[0].stator is None:
        what, fix = (("has no rub station", "add a [[rub]] with a stator table [rub.stator] (mass, stiffness, damping) to "
                      "the machine file") if not machine.rubs else
                     ("has a rigid stator at its first rub station", "give that [[rub]] a stator table [rub.stator] (mass, "
                      "stiffness, damping) in the machine file, or name the parameter, e.g. --param rub.0.stiffness"))
        fail(f"--param: {machine.source} {what}, so the default design parameter rub.0.stator.stiffness has nothing to "
             f"vary; {fix}")
    return "rub.0.stator.stiffness"


@cli.command(epilog=SWEEP_EXIT_HELP)
@param_options
@click.option("--speeds", metavar="START:STOP:STEP", required=True, help="Speed range [rad/s].")
@click.option("--param", metavar="KEY", help="The design parameter (SI units).  [default: ks; a machine: rub.0.stator.stiffness]")
@click.option("--values", metavar="START:STOP", required=True, help="Its range (with --num; or START:STOP:STEP).")
@click.option("--num", type=int, help="Number of --values points.")
@click.option("--log", is_flag=True, help="Space --values logarithmically.")
@click.option("--transient", "transient_text", default="auto", show_default=True, help="Revolutions discarded: a number, or auto.")
@click.option("--max-transient", type=int, default=DEFAULT_MAX_TRANSIENT, show_default=True, help="Most revolutions discarded by --transient auto.")
@click.option("--periods", type=int, default=DEFAULT_PERIODS, show_default=True, help="Revolutions sampled per point.")
@click.option("--lyapunov-periods", type=int, default=CLASSIFY_LYAPUNOV_PERIODS, show_default=True, help="Revolutions of the Lyapunov estimate at non-periodic points.")
@solver_options(rtol=default_solver("sweep").rtol, atol=default_solver("sweep").atol)
@click.option("--workers", type=int, help="Local worker processes (default: all cores).")
@click.option("--scheduler", metavar="ADDRESS", help="Run on a Dask distributed scheduler.")
@click.option("--dask", "dask_mode", type=click.Choice(["local"]), help="Run on a Dask LocalCluster started here.")
@click.option("--store", type=click.Path(file_okay=False), help="Zarr store (resumable; continued when it exists).")
@click.option("--overwrite", is_flag=True, help="Replace an existing --store (only a rotorrub sweep store holding nothing else).")
@click.option("--out", type=click.Path(dir_okay=False), help="Regime map figure.")
@json_option("Print one JSON object: per value, the chaotic count, and the sentence.")
@click.option("--quiet", is_flag=True, help="No progress bar.")
@click.option("--yes", is_flag=True, help="Start even when the estimate exceeds this machine's memory or a day of its cores.")
def design(preset, params_file, sets, speeds, param, values, num, log, transient_text, max_transient, periods,
           lyapunov_periods, method, rtol, atol, rk4_steps, workers, scheduler, dask_mode, store, overwrite, out,
           as_json, quiet, yes):
    """Which value of a design parameter (default the stator stiffness ks) keeps a speed range free of chaos?

    Classifies every (speed, value) point of the map and says for which
    values no speed is chaotic. On a finite-element machine the parameter is
    any numeric --set key of it, by default its first rub's stator stiffness
    ``rub.0.stator.stiffness`` (a stator with dynamics: a stator table in the
    machine file).
    """
    if param is None:
        param = "ks" if fe_source(preset, params_file) is None else _machine_design_default(preset, params_file, sets)
    try:
        check_lyapunov_periods(lyapunov_periods)
    except ParameterError as exc:
        fail(as_option(exc))
    check_figure("--out", out)
    # The design parameter is the map's second axis, spelled --param/--values/--num/--log here.
    o = SweepOptions(preset=preset, params_file=params_file, sets=sets, speeds=speeds, param2=param, values2=values,
                     num2=num, log2=log, transient_text=transient_text, max_transient=max_transient, periods=periods,
                     method=method, rtol=rtol, atol=atol, rk4_steps=rk4_steps, workers=workers, scheduler=scheduler,
                     dask_mode=dask_mode, store=store, overwrite=overwrite, quiet=quiet, yes=yes,
                     lyapunov_periods=lyapunov_periods, axis2_suffix="", continue_existing=True)
    run = _run_sweep(o)
    from ..rotor.plots import plot_map
    from ..sweeps.regimes import chaos_by_value, chaos_free_sentence

    if out:
        plot_map(run.dataset, out, by_regime=True)
    sentence = chaos_free_sentence(run.dataset)

    def text() -> None:
        for c in chaos_by_value(run.dataset):
            click.echo(f"{param} = {c[param]:.4g}: {c['chaotic']} chaotic of {c['points']} speeds"
                       + (f" ({c['unsettled']} unsettled)" if c["unsettled"] else ""))
        click.echo(sentence)

    finish({"by_value": chaos_by_value(run.dataset), "answer": sentence}, EXIT_OK, text=text)
