"""Command line: ``rotorrub simulate | presets | show-preset``.

Every usage or parameter error is one line on stderr and exit code 2.
"""

from __future__ import annotations

import json
import sys
import threading
import time
from pathlib import Path

import click

from .params import ParameterError, load_params, parse_assignments, preset_names, preset_text


class UserError(click.ClickException):
    exit_code = 2


def _fail(message: str) -> None:
    raise UserError(message)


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
    from .integrate import solvers  # triggers compilation or cache load
    from .simulation import simulate as run_simulation

    done.set()
    elapsed = time.perf_counter() - start
    if elapsed > 2.0:
        click.echo(f"rotorrub: kernels ready after {elapsed:.0f} s", err=True)
    return run_simulation, solvers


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
@click.option("--method", type=click.Choice(["auto", "dopri5", "rodas", "rk4"]), default="auto", show_default=True, help="Integration method.")
@click.option("--rtol", type=float, default=1e-7, show_default=True, help="Relative tolerance (adaptive methods).")
@click.option("--atol", type=float, default=1e-9, show_default=True, help="Absolute tolerance on the dimensionless state.")
@click.option("--rk4-steps", type=int, default=400, show_default=True, help="Steps per revolution for --method rk4.")
@click.option("--initial", "initial", multiple=True, metavar="STATE=VALUE", help="Initial state entry (default all zero: at rest, centred), repeatable: --initial x1=0.5 --initial dy1=-0.2 (lengths / h, derivatives d/dtau).")
@click.option("--coord", default="x1", show_default=True, help="State plotted in the figure (x1, y1, x2, ...).")
@click.option("--out", type=click.Path(dir_okay=False), help="Figure file (.png, .pdf, .svg).")
@click.option("--data", type=click.Path(dir_okay=False), help="NetCDF file for the full result.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object on stdout.")
def simulate(preset, params_file, sets, speed, transient, periods, samples_per_period, method, rtol, atol, rk4_steps, initial, coord, out, data, as_json):
    """Simulate one shaft speed: figure, NetCDF data, JSON summary."""
    p = _params(preset, params_file, sets)
    if not speed > 0:
        _fail(f"--speed: must be > 0 rad/s, got {speed}")
    if transient < 0:
        _fail(f"--transient: must be >= 0 revolutions, got {transient}")
    if periods < 1:
        _fail(f"--periods: must be >= 1 revolution, got {periods}")
    if samples_per_period < 4:
        _fail(f"--samples-per-period: must be >= 4, got {samples_per_period}")
    for label, path in (("--out", out), ("--data", data)):
        if path and not Path(path).resolve().parent.is_dir():
            _fail(f"{label}: folder {str(Path(path).resolve().parent)!r} does not exist")
    run_simulation, solvers = _kernels()
    if coord not in (names := _state_names(p)):
        _fail(f"--coord: unknown state {coord!r}; states are {', '.join(names)}")
    try:
        solver = solvers.RK4(steps_per_period=rk4_steps) if method == "rk4" else solvers.make_solver(method, rtol=rtol, atol=atol)
    except ValueError as exc:
        _fail(f"--method/--rtol/--atol/--rk4-steps: {exc}")
    y0 = _initial_state(initial, names)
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
        click.echo(f"  max contact force {_num(s['max_contact_force'])} N, min film thickness {_num(s['min_film_thickness'])} m")
        for label, path in (("figure", out), ("data", data)):
            if path:
                click.echo(f"  {label}: {path}")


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


def _state_names(p):
    from .models.rotor import STATE_NAMES_DYNAMIC, STATE_NAMES_RIGID

    return STATE_NAMES_DYNAMIC if p.stator == "dynamic" else STATE_NAMES_RIGID


def _num(v) -> str:
    return "n/a" if v is None else f"{v:.4g}"


@cli.command()
def presets() -> None:
    """List the packaged parameter presets."""
    for name in preset_names():
        first = preset_text(name).splitlines()[0].lstrip("# ").strip()
        click.echo(f"{name:22s} {first.split(':', 1)[-1].strip()}")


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
