"""Command line: ``rotorrub simulate | bifurcation | classify | design | plot | lyapunov | presets | show-preset``.

Every usage or parameter error is one line on stderr and exit code 2.
"""

from __future__ import annotations

import json
import math
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import click

from .params import ParameterError, load_params, parse_assignments, preset_names, preset_text


class UserError(click.ClickException):
    exit_code = 2


def _fail(message: str) -> None:
    raise UserError(message)


@contextmanager
def _one_line_errors(interrupted_hint: str = "") -> Iterator[None]:
    """Bad input -> one line and exit 2; Ctrl-C -> one line (with ``interrupted_hint``) and exit 130."""
    try:
        yield
    except ParameterError as exc:
        _fail(str(exc))
    except KeyboardInterrupt:
        click.echo(f"rotorrub: interrupted{interrupted_hint}", err=True)
        raise SystemExit(130) from None


def _kernels():
    """Import the compiled layers, telling the user when the compiler is running.

    numba caches compiled kernels on disk: only the first run compiles
    (tens of seconds); later runs load them in about a second.
    """
    done = threading.Event()

    def note() -> None:
        if not done.wait(2.0):
            click.echo("rotorrub: compiling numerical kernels (first run only; they are cached for later runs) ...", err=True)

    start = time.perf_counter()
    watcher = threading.Thread(target=note, daemon=True)
    watcher.start()
    from .simulation import simulate as run_simulation  # triggers compilation or cache load

    done.set()
    elapsed = time.perf_counter() - start
    if elapsed > 2.0:
        click.echo(f"rotorrub: kernels ready after {elapsed:.0f} s", err=True)
    return run_simulation


def _as_option(exc: Exception, options: dict[str, str]) -> str:
    """An error from a settings object, with its leading field name spelled as the option that sets it."""
    head, sep, rest = str(exc).partition(": ")
    return f"{options[head]}: {rest}" if sep and head in options else str(exc)


SWEEP_OPTIONS = {"continuation": "--continuation", "speed": "--speed", "block": "--block", "periods": "--periods",
                 "transient": "--transient/--max-transient", "lyapunov_periods": "--lyapunov-periods"}
CALIBRATE_OPTIONS = {"c_values": "--c", "mu_values": "--mu", "rigid_step": "--rigid-step",
                     "stator_step": "--stator-step", "top": "--top"}


def _params(preset: str | None, params_file: str | None, sets: tuple[str, ...]):
    if preset and params_file:
        _fail("give either --preset or --params, not both")
    source = params_file or preset or "paper-rigid"
    try:
        return load_params(source, parse_assignments(sets))
    except ParameterError as exc:
        _fail(str(exc))


def _param_options(f):
    f = click.option("--set", "sets", multiple=True, metavar="KEY=VALUE", help="Override a parameter (SI units), repeatable: --set ks=7.5e10")(f)
    f = click.option("--params", "params_file", metavar="FILE.toml", help="A TOML parameter file instead of a preset.")(f)
    f = click.option("--preset", metavar="NAME", help="A packaged preset (see `rotorrub presets`); default paper-rigid.")(f)
    return f


def _solver_options(rtol: float, atol: float):
    def add(f):
        f = click.option("--rk4-steps", type=int, default=400, show_default=True, help="Steps per revolution for --method rk4.")(f)
        f = click.option("--atol", type=float, default=atol, show_default=True, help="Absolute tolerance on the dimensionless state.")(f)
        f = click.option("--rtol", type=float, default=rtol, show_default=True, help="Relative tolerance (adaptive methods).")(f)
        f = click.option("--method", type=click.Choice(["auto", "dopri5", "dop853", "rodas", "rk4"]), default="auto", show_default=True, help="Integration method.")(f)
        return f

    return add


def _solver(method: str, rtol: float, atol: float, rk4_steps: int):
    from .integrate import RK4, make_solver  # the solver objects, not the compiled loop

    try:
        return RK4(steps_per_period=rk4_steps) if method == "rk4" else make_solver(method, rtol=rtol, atol=atol)
    except ValueError as exc:
        _fail(f"--method/--rtol/--atol/--rk4-steps: {exc}")


def _check_run(speed: float, transient: int, periods: int, min_periods: int, why: str = "") -> None:
    """The checks every single-speed command shares."""
    if not (speed > 0 and math.isfinite(speed)):
        _fail(f"--speed: must be a finite number > 0 rad/s, got {speed}")
    if transient < 0:
        _fail(f"--transient: must be >= 0 revolutions, got {transient}")
    if periods < min_periods:
        _fail(f"--periods: must be >= {min_periods} revolution{'s' if min_periods > 1 else ''}{why}, got {periods}")


def _check_folder(label: str, path) -> None:
    if path and not Path(path).resolve().parent.is_dir():
        _fail(f"{label}: folder {str(Path(path).resolve().parent)!r} does not exist")


def _check_figure(label: str, path) -> None:
    """A figure path: its folder exists and matplotlib can write its format (checked before computing)."""
    _check_folder(label, path)
    suffix = Path(path).suffix.lower().lstrip(".") if path else ""
    if suffix:
        from matplotlib.backend_bases import FigureCanvasBase

        formats = FigureCanvasBase.get_supported_filetypes()
        if suffix not in formats:
            _fail(f"{label}: cannot write a .{suffix} figure; use one of {', '.join('.' + f for f in sorted(formats))}")


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="rotorrub")
def cli() -> None:
    """Nonlinear dynamics of a rub-impact rotor-disk-bearing system."""


@cli.command()
@_param_options
@click.option("--speed", type=float, required=True, help="Shaft speed Omega [rad/s].")
@click.option("--transient", type=int, default=200, show_default=True, help="Revolutions discarded before sampling.")
@click.option("--periods", type=int, default=100, show_default=True, help="Revolutions sampled (one Poincare point each).")
@click.option("--samples-per-period", type=int, default=128, show_default=True, help="Dense samples per revolution.")
@_solver_options(rtol=1e-7, atol=1e-9)
@click.option("--initial", "initial", multiple=True, metavar="STATE=VALUE", help="Initial state entry (default all zero: at rest, centred), repeatable: --initial x1=0.5 --initial dy1=-0.2 (lengths / h, derivatives d/dtau).")
@click.option("--coord", default="x1", show_default=True, help="State plotted in the figure (x1, y1, x2, ...).")
@click.option("--out", type=click.Path(dir_okay=False), help="Figure file (.png, .pdf, .svg).")
@click.option("--data", type=click.Path(dir_okay=False), help="NetCDF file for the full result.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object on stdout.")
def simulate(preset, params_file, sets, speed, transient, periods, samples_per_period, method, rtol, atol, rk4_steps, initial, coord, out, data, as_json):
    """Simulate one shaft speed: figure, NetCDF data, JSON summary."""
    p = _params(preset, params_file, sets)
    _check_run(speed, transient, periods, 1)
    if samples_per_period < 4:
        _fail(f"--samples-per-period: must be >= 4, got {samples_per_period}")
    _check_figure("--out", out)
    _check_folder("--data", data)
    if coord not in (names := p.state_names):
        _fail(f"--coord: unknown state {coord!r}; states are {', '.join(names)}")
    solver = _solver(method, rtol, atol, rk4_steps)
    y0 = _initial_state(initial, names)
    run_simulation = _kernels()
    try:
        result = run_simulation(p, speed, transient=transient, periods=periods, samples_per_period=samples_per_period, solver=solver, y0=y0)
    except ParameterError as exc:
        _fail(str(exc))
    if out:
        result.plot(out, coordinate=coord)
    if data:
        result.to_netcdf(data)
    if as_json:
        click.echo(json.dumps(result.summary(), allow_nan=False))
    else:
        s = result.summary()
        click.echo(f"speed {speed:g} rad/s, {p.stator} stator: status {s['status']}" + (f" ({s['message']})" if result.message else ""))
        click.echo(f"  distinct Poincare points {result.distinct_poincare_points()}, rub fraction {_num(s['rub_fraction'])}, max |r|/h {_num(s['max_relative_radius'])}")
        click.echo(f"  max contact force {_num(s['max_contact_force'], 'N')}, min film thickness {_num(s['min_film_thickness'], 'm')}")
        for label, path in (("figure", out), ("data", data)):
            if path:
                click.echo(f"  {label}: {path}")


def _axis(suffix: str, param: str | None, values: str | None, num: int | None, log: bool):
    """The axis of ``--param{suffix}``, ``--values{suffix}``, ``--num{suffix}``, ``--log{suffix}``."""
    from .sweeps.grid import Axis, parse_span

    if param is None:
        return None
    if values is None:
        _fail(f"--param{suffix}: give the values with --values{suffix} START:STOP --num{suffix} N (or START:STOP:STEP)")
    try:
        return Axis(param, parse_span(values, num, log, option=f"--values{suffix}", num_option=f"--num{suffix}"), log=log)
    except ParameterError as exc:
        _fail(str(exc))


def _transient(text: str) -> str | int:
    if text.strip().lower() == "auto":
        return "auto"
    try:
        n = int(text)
    except ValueError:
        _fail(f"--transient: give a number of revolutions or 'auto', got {text!r}")
    if n < 0:
        _fail(f"--transient: must be >= 0 revolutions, got {n}")
    return n


def _sweep_options(f):
    """Options shared by `bifurcation` and `classify`."""
    options = [
        click.option("--speeds", metavar="START:STOP:STEP", help="Sweep the shaft speed [rad/s]; STOP is included when on the grid."),
        click.option("--param", metavar="KEY", help="Sweep this parameter instead (SI units), at a fixed --speed."),
        click.option("--values", metavar="START:STOP", help="Range of --param (with --num; or START:STOP:STEP)."),
        click.option("--num", type=int, help="Number of --values points."),
        click.option("--log", is_flag=True, help="Space --values logarithmically."),
        click.option("--speed", type=float, help="Fixed shaft speed [rad/s] when speed is not swept."),
        click.option("--param2", metavar="KEY", help="Second swept parameter: a two-parameter map."),
        click.option("--values2", metavar="START:STOP", help="Range of --param2 (with --num2)."),
        click.option("--num2", type=int, help="Number of --values2 points."),
        click.option("--log2", is_flag=True, help="Space --values2 logarithmically."),
        click.option("--continuation", type=click.Choice(["fresh", "up", "down", "both"]), default="fresh", show_default=True,
                     help="fresh: every point from rest; up/down: from the previous point's final state (blocks); both: up and down overlaid."),
        click.option("--transient", "transient_text", default="auto", show_default=True, help="Revolutions discarded: a number, or auto (until the Poincare points repeat)."),
        click.option("--max-transient", type=int, default=500, show_default=True, help="Most revolutions discarded by --transient auto."),
        click.option("--settle-tol", type=float, default=1e-6, show_default=True, help="--transient auto: relative tolerance of the repeat test."),
        click.option("--periods", type=int, default=100, show_default=True, help="Revolutions sampled per point (one Poincare point each)."),
        _solver_options(rtol=1e-6, atol=1e-8),
        click.option("--block", type=int, help="Points per task and store chunk (default 8; 32 with continuation)."),
        click.option("--workers", type=int, help="Local worker processes (default: all cores)."),
        click.option("--scheduler", metavar="ADDRESS", help="Run on a Dask distributed scheduler, e.g. tcp://10.0.0.5:8786."),
        click.option("--dask", "dask_mode", type=click.Choice(["local"]), help="Run on a Dask LocalCluster started here (--workers processes)."),
        click.option("--store", type=click.Path(file_okay=False), help="Zarr store written block by block (resumable)."),
        click.option("--resume", is_flag=True, help="Continue an interrupted run of the same command in --store."),
        click.option("--overwrite", is_flag=True, help="Replace an existing --store."),
        click.option("--json", "as_json", is_flag=True, help="Print one JSON summary object on stdout."),
        click.option("--quiet", is_flag=True, help="No progress bar."),
    ]
    for option in reversed(options):
        f = option(f)
    return _param_options(f)


def _run_sweep_cli(preset, params_file, sets, speeds, param, values, num, log, speed, param2, values2, num2, log2,
                   continuation, transient_text, max_transient, settle_tol, periods, method, rtol, atol, rk4_steps, block,
                   workers, scheduler, dask_mode, store, resume, overwrite, quiet, lyapunov_periods=0, coord="x1",
                   amplitude_out=None, out=None, one_axis=False, adopt=False, suffix2="2"):
    """Validate the sweep options, run the sweep, return the SweepRun (exit 2 on bad input).

    ``adopt``: an existing --store (a bifurcation or classify store of the same
    settings) is continued without --resume, keeping its Poincare data.
    ``suffix2``: how the second axis's options are spelled (``design`` has
    ``--param``, ``--values``, ``--num`` for it).
    """
    from .sweeps.grid import Axis, parse_range

    p = _params(preset, params_file, sets)
    if speeds and param:
        _fail("give either --speeds or --param/--values, not both (for a map add --param2)")
    if speeds:
        try:
            axis = Axis("speed", parse_range(speeds, "--speeds"))
        except ParameterError as exc:
            _fail(str(exc))
    elif param:
        axis = _axis("", param, values, num, log)
    else:
        _fail("nothing to sweep: give --speeds START:STOP:STEP or --param KEY --values START:STOP --num N")
    axis2 = _axis(suffix2, param2, values2, num2, log2)
    transient = _transient(transient_text)
    if max_transient < 0:
        _fail(f"--max-transient: must be >= 0 revolutions, got {max_transient}")
    if periods < 1:
        _fail(f"--periods: must be >= 1 revolution, got {periods}")
    if resume and not store:
        _fail("--resume needs --store (the store to continue)")
    if adopt and store and Path(store).exists() and not overwrite:
        resume = True
    if resume and overwrite:
        _fail("give --resume or --overwrite, not both")
    if scheduler and dask_mode:
        _fail("give --scheduler or --dask local, not both")
    if one_axis and axis2 is not None:
        _fail("classify needs a one-parameter sweep (no --param2)")
    if axis2 is not None and amplitude_out:
        _fail("--amplitude: a response-amplitude figure needs a one-parameter sweep")
    if coord not in (names := p.state_names):
        _fail(f"--coord: unknown state {coord!r}; states are {', '.join(names)}")
    _check_figure("--out", out)
    _check_figure("--amplitude", amplitude_out)
    _check_folder("--store", store)
    if workers is not None and workers < 1:
        _fail(f"--workers: must be >= 1, got {workers}")
    from .integrate import Settle

    solver = _solver(method, rtol, atol, rk4_steps)
    try:
        settle = Settle(tol=settle_tol) if transient == "auto" else None
    except ValueError as exc:
        _fail(f"--settle-tol: {exc}")
    _kernels()
    from .sweeps import DaskCluster, LocalPool, Serial, SweepSpec, run_sweep

    try:
        spec = SweepSpec(params=p, axis=axis, axis2=axis2, solver=solver, speed=speed, continuation=continuation,
                         periods=periods, transient=max_transient if transient == "auto" else transient, settle=settle,
                         block=block, lyapunov_periods=lyapunov_periods)
    except ParameterError as exc:
        _fail(_as_option(exc, SWEEP_OPTIONS))
    try:
        if scheduler or dask_mode:
            executor = DaskCluster(scheduler, workers=workers)
        else:
            executor = Serial() if workers == 1 else LocalPool(workers)
    except ParameterError as exc:
        _fail(str(exc))
    where = f"; the finished blocks are in {store!r}: rerun the same command with --resume" if store else ""
    try:
        with _one_line_errors(where):
            run = run_sweep(spec, store, resume=resume, overwrite=overwrite, executor=executor, progress=not quiet,
                            adopt_bifurcation=adopt)
    finally:
        executor.close()
    return run


@cli.command()
@_sweep_options
@click.option("--coord", default="x1", show_default=True, help="Poincare coordinate plotted (x1, y1, ...).")
@click.option("--out", type=click.Path(dir_okay=False), help="Figure: bifurcation diagram, or the map for two parameters.")
@click.option("--amplitude", "amplitude_out", type=click.Path(dir_okay=False), help="Figure of the max/min disk orbit radius.")
def bifurcation(coord, out, amplitude_out, as_json, **options):
    """Bifurcation diagram over speed or any parameter; two parameters make a map."""
    run = _run_sweep_cli(coord=coord, out=out, amplitude_out=amplitude_out, **options)
    store = options["store"]
    from .plots import plot_amplitude, plot_sweep


    if out:
        plot_sweep(run.dataset, out, coordinate=coord)
    if amplitude_out:
        plot_amplitude(run.dataset, amplitude_out)
    summary = run.summary()
    if as_json:
        click.echo(json.dumps(summary, allow_nan=False))
    else:
        grid = " x ".join(f"{g['name']} {g['first']:g}..{g['last']:g} ({g['size']})" for g in summary["grid"])
        counts = ", ".join(f"{k} {v}" for k, v in summary["status_counts"].items())
        click.echo(f"{grid}: {summary['points']} points ({summary['computed_this_run']} computed in {summary['wall_s']:.1f} s): {counts}")
        if summary["settled_early_share"] is not None:
            click.echo(f"  transient settled early at {100 * summary['settled_early_share']:.0f} % of the points")
        for label, path in (("store", store), ("figure", out), ("amplitude", amplitude_out)):
            if path:
                click.echo(f"  {label}: {path}")




@cli.command()
@_sweep_options
@click.option("--lyapunov-periods", type=int, default=300, show_default=True,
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
    if lyapunov_periods < 20:
        _fail(f"--lyapunov-periods: must be >= 20 revolutions, got {lyapunov_periods}")
    run = _run_sweep_cli(lyapunov_periods=lyapunov_periods, out=out, one_axis=True, adopt=True, **options)
    from .sweeps.regimes import regime_records, regime_table

    records = regime_records(run.dataset)
    if out:
        from .plots import plot_bifurcation

        plot_bifurcation(run.dataset, "x1", out, by_regime=True)
    if as_json:
        click.echo(json.dumps(records, allow_nan=False))
        return
    name = run.spec.axis.name
    for line in regime_table(records, name, run.spec.axis.unit):
        click.echo(line)


@cli.command()
@click.argument("store", type=click.Path(file_okay=False))
@click.option("--out", type=click.Path(dir_okay=False), required=True, help="Figure file (.png, .pdf, .svg).")
@click.option("--kind", type=click.Choice(["auto", "bifurcation", "amplitude", "map"]), default="auto", show_default=True)
@click.option("--coord", default="x1", show_default=True, help="Poincare coordinate of a bifurcation diagram.")
@click.option("--by-regime", is_flag=True, help="Colour a bifurcation diagram by the classified regime.")
def plot(store, out, kind, coord, by_regime):
    """Draw a figure from a sweep store (also a partial one)."""
    _check_figure("--out", out)
    if not Path(store).is_dir():
        _fail(f"store {store!r} does not exist")
    from .plots import plot_amplitude, plot_bifurcation, plot_map, plot_sweep
    from .sweeps.store import open_dataset

    try:
        ds = open_dataset(store)
        if "sweep_json" not in ds.attrs:
            raise ValueError("not a rotorrub sweep store")
        draw = {"auto": lambda: plot_sweep(ds, out, coord, by_regime=by_regime),
                "bifurcation": lambda: plot_bifurcation(ds, coord, out, by_regime=by_regime),
                "amplitude": lambda: plot_amplitude(ds, out), "map": lambda: plot_map(ds, out)}[kind]
        draw()
    except (ValueError, KeyError, OSError) as exc:
        _fail(f"{store}: {exc}")
    click.echo(f"figure: {out}")


@cli.command()
@_param_options
@click.option("--speed", type=float, required=True, help="Shaft speed Omega [rad/s].")
@click.option("--transient", type=int, default=500, show_default=True, help="Revolutions discarded before measuring.")
@click.option("--periods", type=int, default=1000, show_default=True, help="Revolutions measured (renormalised once each).")
@click.option("--method", "estimator", type=click.Choice(["tangent", "benettin"]), default="tangent", show_default=True,
              help="tangent: variational equations with the analytic Jacobian; benettin: two nearby trajectories.")
@click.option("--exponents", "n_exponents", type=int, default=1, show_default=True, help="Number of exponents (QR; tangent only).")
@click.option("--rtol", type=float, default=1e-8, show_default=True, help="Relative tolerance of the integration.")
@click.option("--out", type=click.Path(dir_okay=False), help="Figure of the running estimate (the paper's Figs 12-13).")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object on stdout.")
def lyapunov(preset, params_file, sets, speed, transient, periods, estimator, n_exponents, rtol, out, as_json):
    """Maximum Lyapunov exponent at one speed, per revolution and per second.

    Defaults (500 revolutions discarded, 1000 measured) are long enough for
    the paper's cases at 361 and 900 rad/s.
    """
    p = _params(preset, params_file, sets)
    _check_run(speed, transient, periods, 20, " (the uncertainty needs batches)")
    if not 1 <= n_exponents <= p.n_states:
        _fail(f"--exponents: must lie in 1..{p.n_states}, got {n_exponents}")
    if estimator == "benettin" and n_exponents > 1:
        _fail("--exponents: the two-trajectory method gives only the largest; use --method tangent")
    _check_figure("--out", out)
    from .integrate import Auto

    try:
        solver = Auto(rtol=rtol, atol=rtol * 1e-2)
    except ValueError as exc:
        _fail(f"--rtol: {exc} (this command sets atol = rtol / 100)")
    _kernels()
    from .exponents import rotor_lyapunov

    try:
        r = rotor_lyapunov(p, speed, transient=transient, periods=periods, n_exponents=n_exponents, method=estimator, solver=solver)
    except (ParameterError, ValueError) as exc:
        _fail(str(exc))
    if out:
        r.plot(out)
    s = r.summary()
    if as_json:
        click.echo(json.dumps(s, allow_nan=False))
    else:
        click.echo(f"speed {speed:g} rad/s: MLE {_num(s['mle'])} +- {_num(s['uncertainty'])} per revolution "
                   f"({_num(s['mle_per_second'])} per second), status {s['status']}")
        if out:
            click.echo(f"  figure: {out}")


@cli.command()
@_param_options
@click.option("--speeds", metavar="START:STOP:STEP", required=True, help="Speed range [rad/s].")
@click.option("--param", metavar="KEY", default="ks", show_default=True, help="The design parameter (SI units).")
@click.option("--values", metavar="START:STOP", required=True, help="Its range (with --num; or START:STOP:STEP).")
@click.option("--num", type=int, help="Number of --values points.")
@click.option("--log", is_flag=True, help="Space --values logarithmically.")
@click.option("--transient", "transient_text", default="auto", show_default=True, help="Revolutions discarded: a number, or auto.")
@click.option("--max-transient", type=int, default=500, show_default=True, help="Most revolutions discarded by --transient auto.")
@click.option("--periods", type=int, default=100, show_default=True, help="Revolutions sampled per point.")
@click.option("--lyapunov-periods", type=int, default=300, show_default=True, help="Revolutions of the Lyapunov estimate at non-periodic points.")
@_solver_options(rtol=1e-6, atol=1e-8)
@click.option("--workers", type=int, help="Local worker processes (default: all cores).")
@click.option("--scheduler", metavar="ADDRESS", help="Run on a Dask distributed scheduler.")
@click.option("--dask", "dask_mode", type=click.Choice(["local"]), help="Run on a Dask LocalCluster started here.")
@click.option("--store", type=click.Path(file_okay=False), help="Zarr store (resumable; continued when it exists).")
@click.option("--overwrite", is_flag=True, help="Replace an existing --store.")
@click.option("--out", type=click.Path(dir_okay=False), help="Regime map figure.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object: per value, the chaotic count, and the sentence.")
@click.option("--quiet", is_flag=True, help="No progress bar.")
def design(preset, params_file, sets, speeds, param, values, num, log, transient_text, max_transient, periods,
           lyapunov_periods, method, rtol, atol, rk4_steps, workers, scheduler, dask_mode, store, overwrite, out,
           as_json, quiet):
    """Which value of a design parameter (default the stator stiffness ks) keeps a speed range free of chaos?

    Classifies every (speed, value) point of the map and says for which
    values no speed is chaotic.
    """
    if lyapunov_periods < 20:
        _fail(f"--lyapunov-periods: must be >= 20 revolutions, got {lyapunov_periods}")
    _check_figure("--out", out)
    run = _run_sweep_cli(preset, params_file, sets, speeds, None, None, None, False, None, param, values, num, log,
                         "fresh", transient_text, max_transient, 1e-6, periods, method, rtol, atol, rk4_steps, None,
                         workers, scheduler, dask_mode, store, False, overwrite, quiet, lyapunov_periods=lyapunov_periods,
                         adopt=True, suffix2="")
    from .plots import plot_map
    from .sweeps.regimes import chaos_by_value, chaos_free_sentence

    if out:
        plot_map(run.dataset, out, by_regime=True)
    sentence = chaos_free_sentence(run.dataset)
    if as_json:
        click.echo(json.dumps({"by_value": chaos_by_value(run.dataset), "answer": sentence}, allow_nan=False))
    else:
        for c in chaos_by_value(run.dataset):
            click.echo(f"{param} = {c[param]:.4g}: {c['chaotic']} chaotic of {c['points']} speeds"
                       + (f" ({c['unsettled']} unsettled)" if c["unsettled"] else ""))
        click.echo(sentence)


def _floats(text: str, option: str) -> tuple[float, ...]:
    try:
        values = tuple(float(v) for v in text.split(",") if v.strip())
    except ValueError:
        _fail(f"{option} {text!r}: expected comma-separated numbers, e.g. {option} 0.05e-3,0.08e-3")
    if not values:
        _fail(f"{option}: give at least one value")
    return values


@cli.command()
@click.option("--out", type=click.Path(file_okay=False), required=True, help="Folder of calibration.json (resumed when it exists).")
@click.option("--c", "c_text", metavar="LIST", help="Bearing clearances c to search [m], comma-separated (default 0.04-0.13 mm, 9 values).")
@click.option("--mu", "mu_text", metavar="LIST", help="Oil viscosities mu to search [Pa s], comma-separated (default 0.006-0.06, 7 values).")
@click.option("--top", type=int, default=6, show_default=True, help="Candidates of the rub stage carried to the regime stage.")
@click.option("--rigid-step", type=float, default=20.0, show_default=True, help="Speed step of the rigid-stator regime sweep [rad/s].")
@click.option("--stator-step", type=float, default=25.0, show_default=True, help="Speed step of the stator-dynamics regime sweep [rad/s].")
@click.option("--workers", type=int, help="Local worker processes (default: all cores).")
@click.option("--presets-dir", type=click.Path(file_okay=False), help="Write paper-rigid-calibrated.toml and paper-stator-calibrated.toml here.")
@click.option("--json", "as_json", is_flag=True, help="Print the ranked candidates as one JSON object.")
def calibrate(out, c_text, mu_text, top, rigid_step, stator_step, workers, presets_dir, as_json):
    """Search the bearing clearance c and oil viscosity mu that best reproduce the paper.

    Stage 1 scores every (c, mu) by the rub onset (the paper: none up to
    226.5 rad/s, rub from 226.6); stage 2 classifies both models over the
    paper's speed ranges for the best --top and scores the regimes against
    the paper's statements. About 3 minutes with the defaults on 2 cores;
    see rotorrub.reproduce.calibrate for the objective.
    """
    from dataclasses import asdict

    from .reproduce.calibrate import Calibration, CalibrationPlan, preset_text as calibrated_preset

    kw = {}
    if c_text:
        kw["c_values"] = _floats(c_text, "--c")
    if mu_text:
        kw["mu_values"] = _floats(mu_text, "--mu")
    try:
        plan = CalibrationPlan(top=top, rigid_step=rigid_step, stator_step=stator_step, **kw)
    except ParameterError as exc:
        _fail(_as_option(exc, CALIBRATE_OPTIONS))
    from .sweeps import LocalPool

    try:
        pool = LocalPool(workers)
    except ParameterError as exc:
        _fail(_as_option(exc, {"workers": "--workers"}))
    _kernels()
    try:
        with _one_line_errors(f"; the finished candidates are in {str(Path(out) / 'calibration.json')!r}: "
                              "rerun the same command to continue"):
            ranked = Calibration(plan, out, executor=pool, progress=lambda t: click.echo(t, err=True)).run()
    finally:
        pool.close()
    best = ranked[0]
    from .plots import plot_calibration

    plot_calibration(json.loads((Path(out) / "calibration.json").read_text()), Path(out) / "calibration.png")
    if presets_dir:
        folder = Path(presets_dir)
        folder.mkdir(parents=True, exist_ok=True)
        for base in ("paper-rigid", "paper-stator"):
            (folder / f"{base}-calibrated.toml").write_text(calibrated_preset(base, best, "Same bearing for both models."))
    if as_json:
        click.echo(json.dumps({"best": asdict(best), "ranked": [asdict(c) for c in ranked]}, allow_nan=False))
        return
    for c in ranked:
        click.echo(f"c {c.c * 1e3:.3g} mm  mu {c.mu:.3g} Pa s  J {c.objective:.3f}  rub mismatch {c.rub_mismatch:.2f}  "
                   f"A_rigid {c.rigid_agreement:.2f}  A_stator {c.stator_agreement:.2f}")
    click.echo(f"best: c = {best.c:.6g} m, mu = {best.mu:.6g} Pa s (results in {Path(out) / 'calibration.json'})")


@cli.command()
@click.option("--out", type=click.Path(file_okay=False), required=True, help="Report folder (figures, REPORT.md, index.html, data/).")
@click.option("--quick", is_flag=True, help="Coarse grids and short runs (about 3 minutes on 2 cores); see the report.")
@click.option("--workers", type=int, help="Local worker processes (default: all cores).")
@click.option("--rigid-preset", help="Rigid-stator parameters (default paper-rigid-calibrated).")
@click.option("--stator-preset", help="Stator-dynamics parameters (default paper-stator-calibrated).")
@click.option("--quiet", is_flag=True, help="No progress bars.")
def reproduce(out, quick, workers, rigid_preset, stator_preset, quiet):
    """Regenerate every figure of the paper (Figs 4-19) and a report scoring its claims.

    Writes OUT/figNN.png named after the paper's figures, OUT/REPORT.md and
    OUT/index.html (figures embedded) with the side-by-side table of the
    paper's speed ranges against the regimes found, the calibration, the
    numerical robustness checks, the central claim and the design map.
    Sweeps are kept under OUT/data and resumed if the run is repeated.
    """
    from .reproduce.plan import make_plan
    from .reproduce.run import Reproduction

    for label, name in (("--rigid-preset", rigid_preset), ("--stator-preset", stator_preset)):
        if name is not None and name not in preset_names() and not Path(name).is_file():
            _fail(f"{label}: unknown preset {name!r}; available presets: {', '.join(preset_names())}")
    with _one_line_errors(f"; the finished sweeps are in {str(Path(out) / 'data')!r}: rerun the same command to continue"):
        plan = make_plan(quick, rigid_preset, stator_preset)
        _kernels()
        start = time.perf_counter()
        run = Reproduction(plan, out, workers=workers, say=lambda t: click.echo(t, err=True), progress=not quiet)
        run.run()
    click.echo(f"report: {Path(out) / 'REPORT.md'} and {Path(out) / 'index.html'} "
               f"({len(run.findings['figures'])} figures) in {(time.perf_counter() - start) / 60:.1f} min")


def _initial_state(items: tuple[str, ...], names: tuple[str, ...]):
    import numpy as np

    y0 = np.zeros(len(names))
    try:
        values = parse_assignments(items, option="--initial", example="x1=0.5")
    except ParameterError as exc:
        _fail(str(exc))
    for key, raw in values.items():
        if key not in names:
            _fail(f"--initial: unknown state {key!r}; states are {', '.join(names)}")
        try:
            y0[names.index(key)] = float(raw)
        except ValueError:
            _fail(f"--initial {key}: {raw!r} is not a number")
        if not np.isfinite(y0[names.index(key)]):
            _fail(f"--initial {key}: must be finite")
    return y0


def _num(v, unit: str = "") -> str:
    return "n/a" if v is None else f"{v:.4g}" + (f" {unit}" if unit else "")


@cli.command()
def presets() -> None:
    """List the packaged parameter presets."""
    names = preset_names()
    width = max(map(len, names))
    for name in names:
        first = preset_text(name).splitlines()[0].lstrip("# ").strip()
        click.echo(f"{name:{width}s}  {first.split(':', 1)[-1].strip()}")


@cli.command("show-preset")
@click.argument("name")
def show_preset(name: str) -> None:
    """Print a preset's TOML (copy it to start your own file)."""
    try:
        click.echo(preset_text(name), nl=False)
    except ParameterError as exc:
        _fail(str(exc))


def main(argv: list[str] | None = None) -> int:
    """Console entry point: one-line errors, exit code 2 for bad input."""
    try:
        cli.main(args=argv, prog_name="rotorrub", standalone_mode=False)
    except click.exceptions.Abort:
        click.echo("rotorrub: aborted", err=True)
        return 130
    except click.ClickException as exc:
        msg = exc.format_message().replace("\n", " ")
        click.echo(f"rotorrub: error: {msg}", err=True)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
