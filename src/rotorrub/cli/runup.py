"""Run-up and coast-down: ``rotorrub runup``."""

from __future__ import annotations

import dataclasses
import os
import sys
import tempfile
import threading
from pathlib import Path

import click

from ..rotor.specs import DEFAULT_MAX_TRANSIENT, default_solver
from ..rotor.specs.runup import RUNUP_SAMPLES_PER_REV, RunupSpec
from ..rotor.params import ParameterError
from .app import EXIT_CODES_HELP, as_option, build_spec, check_budget, check_figure, check_folder, cli, fail, fmt_num, parse_initial_state, load_kernels, one_line_errors, param_options, run_exit_code, solver_from_options, solver_options, yes_option
from .app import INVOCATION, finish, json_option, model_from_options
from ..rotor.models.model import rotor_model

KINDS = ("overview", "bode", "polar", "waterfall", "full-spectrum", "spectrogram", "orbit", "keyphasor", "centreline")
# This command's overrides of cli.app.OPTION_NAMES: a profile's speed is its start; the RK4 bound is the spec's.
_OPTION = {"speed": "--from", "rk4_steps": "--rk4-steps"}


def build_profile(profile: str, start: float | None, end: float | None, rate: float | None, tau: float | None, coast_down: bool):
    """The profile object the options describe (a one-line error naming the option otherwise)."""
    from ..rotor.runup.profiles import Exponential, Linear, Table

    direction = "down" if coast_down else "up"
    if rate is not None and not rate > 0:  # the sign is the direction's: a coast-down is --coast-down
        fail(f"--rate: the magnitude of the angular acceleration, > 0 rad/s^2, got {rate:g}; for a coast-down add --coast-down")
    try:
        if profile not in ("linear", "exponential"):
            if not Path(profile).is_file():
                fail(f"--profile: {profile!r} is neither linear, exponential nor an existing CSV file (columns time [s], speed [rad/s])")
            for name, v in (("--from", start), ("--to", end), ("--rate", rate), ("--tau", tau)):
                if v is not None:
                    fail(f"{name}: the CSV profile sets the speeds and times itself; drop {name}")
            return Table.from_csv(profile, direction=direction)
        for name, v in (("--from", start), ("--to", end)):
            if v is None:
                fail(f"{name}: required with --profile {profile} (a shaft speed in rad/s)")
        if profile == "linear":
            if tau is not None:
                fail("--tau: belongs to --profile exponential; a linear profile takes --rate")
            if rate is None:
                fail("--rate: required with --profile linear (the angular acceleration in rad/s^2, e.g. --rate 20)")
            return Linear(start, end, rate, direction_asked=direction)
        if rate is not None:
            fail("--rate: belongs to --profile linear; an exponential profile takes --tau")
        if tau is None:
            fail("--tau: required with --profile exponential (the time constant in s, e.g. --tau 10)")
        return Exponential(start, end, tau, direction_asked=direction)
    except ParameterError as exc:
        fail(as_option(exc, _OPTION))


def _open_steady(path: str, kind: str, out: str | None):
    """The bifurcation store of --steady, checked: a speed sweep of rotorrub."""
    if kind != "keyphasor" or not out:
        fail("--steady: draws under the keyphasor plot; add --kind keyphasor --out FILE")
    if not Path(path).is_dir():  # before importing the store layer, which imports the model
        fail(f"--steady: {path!r} is not a Zarr store (a folder written by `rotorrub bifurcation --store`)")
    from ..sweeps.store import StoreError, open_input_store

    try:
        ds = open_input_store(path, "--steady")
    except StoreError as exc:
        fail(str(exc))
    if "poincare" not in ds or "speed" not in ds.dims:
        fail(f"--steady: {path!r} is not a bifurcation store over speed (no 'poincare' over a 'speed' dimension)")
    if any(d not in ("speed", "direction", "sample", "state") for d in ds["poincare"].dims):
        fail(f"--steady: {path!r} is a map over two parameters; give a one-parameter speed sweep")
    return ds


def _check_creatable(label: str, path: str | None) -> None:
    """An output file can be made: the folder checks of every command, then a file created and removed beside it.

    The folder checks ask ``os.access``, which says yes to root for folders no file can be created in
    (``/proc``); only creating one tells, and it must be told before hours of computing, not after.
    A device such as ``/dev/null`` is written in place, so nothing is created for it.
    """
    check_folder(label, path)
    if not path:
        return
    target = Path(path)
    if target.exists() and not target.is_file():
        return
    folder = target.absolute().parent
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{target.name}.probe-", dir=folder)
    except OSError as exc:
        fail(f"{label}: cannot create a file in {str(folder)!r} ({(exc.strerror or type(exc).__name__).lower()}); choose another folder")
    os.close(fd)
    os.unlink(probe)


def _reverse_data(data: str) -> str:
    """Where --both writes the run back: NAME-reverse.nc beside NAME.nc (a device takes both)."""
    path = Path(data)
    if path.exists() and not path.is_file():
        return data
    return str(path.with_name(path.stem + "-reverse" + path.suffix))


def _budget_options(prof, both: bool) -> str:
    """The options that set a run-up's length, as the budget's refusal names them."""
    from ..rotor.runup.profiles import Table

    names = ["--profile"] if isinstance(prof, Table) else ["--from", "--to", "--rate" if prof.kind == "linear" else "--tau"]
    return "/".join([*names, "--samples-per-rev", *(["--both"] if both else [])])


def _check_scaling(params, prof) -> None:
    """The dimensionless equations must exist in floating point over the whole profile (before the kernels load).

    Their coefficients grow as 1/speed^2, so the lowest speed of the run decides; an error about the speed
    names the option that sets it. A machine: only the speed's own rule (as `simulate`).
    """
    from ..rotor.params import Params
    from ..rotor.params.nondim import coefficients
    from ..rotor.params.schema import check_speed
    from ..rotor.runup.profiles import Table

    low = min(prof.start, prof.end)
    option = "--profile" if isinstance(prof, Table) else ("--from" if prof.start <= prof.end else "--to")
    try:
        if isinstance(params, Params):
            coefficients(params, low)
        else:
            check_speed(low)
    except ParameterError as exc:
        fail(as_option(exc, {**_OPTION, "speed": option}))


def _check_node(params, node: str | None) -> str | None:
    """--node: a machine's node with a lateral state (default its first rub station's); refused for the Jeffcott rotor."""
    from ..rotor.params import Params

    if node is None:
        return None
    if isinstance(params, Params):
        fail("--node: belongs to finite-element machines (--preset fe-..., a machine file); the Jeffcott rotor tracks its disk")
    nodes = [k for k in rotor_model(params).stations if k.isdigit()]
    if node.strip() not in nodes:
        fail(f"--node: unknown node {node!r}; the nodes of {params.source} with a lateral state are {', '.join(nodes)}")
    return node.strip()


def _load_runup_kernels():
    """Import the run-up driver (its compiled model), saying so when the compiler runs (first run only)."""
    done = threading.Event()

    def note() -> None:
        if not done.wait(2.0):
            click.echo("rotorrub: compiling the run-up kernels (first run only) ...", err=True)

    threading.Thread(target=note, daemon=True).start()
    from ..rotor.runup.run import run_runup

    done.set()
    return run_runup


@cli.command(epilog=EXIT_CODES_HELP)
@param_options
@click.option("--from", "start", type=float, help="Start speed [rad/s].")
@click.option("--to", "end", type=float, help="End speed [rad/s].")
@click.option("--rate", type=float, help="Angular acceleration [rad/s^2] of --profile linear (its magnitude; a coast-down decelerates).")
@click.option("--tau", type=float, help="Time constant [s] of --profile exponential (the run ends within 0.1 % of --to).")
@click.option("--profile", default="linear", show_default=True, metavar="linear|exponential|FILE.csv",
              help="Speed profile: a linear ramp, an exponential approach, or a CSV table with columns time [s] and speed [rad/s] (monotone cubic through its points).")
@click.option("--coast-down", is_flag=True, help="A coast-down: from --from down to --to.")
@click.option("--samples-per-rev", "samples_per_rev", type=int, default=RUNUP_SAMPLES_PER_REV, show_default=True, help="Dense samples per revolution (even, >= 8).")
@solver_options(rtol=default_solver().rtol, atol=default_solver().atol)
@click.option("--initial", "initial", multiple=True, metavar="STATE=VALUE",
              help="Start from this state (lengths / h, derivatives d/dtau) instead of the settled motion at --from; repeatable.")
@click.option("--node", metavar="N", help="A finite-element machine: the node whose orders are tracked (default its first rub station's node).")
@click.option("--kind", type=click.Choice(KINDS), default="overview", show_default=True, help="Figure of --out (overview: Bode, waterfall, full spectrum).")
@click.option("--out", type=click.Path(dir_okay=False), help="Figure file (.png, .pdf, .svg).")
@click.option("--steady", "steady_store", metavar="STORE.zarr", help="A bifurcation store (a speed sweep) drawn under --kind keyphasor: "
              "does the run follow the steady branches?")
@click.option("--data", type=click.Path(dir_okay=False), help="NetCDF file: tracking per revolution, keyphasor and dense samples.")
@json_option()
@click.option("--both", is_flag=True, help="Then run the profile back (a run-up's coast-down, from where it ended) and overlay the two: "
              "jumps and hysteresis show; --json adds it as 'reverse', --data writes it beside (NAME-reverse.nc).")
@click.option("--quiet", is_flag=True, help="No progress bar.")
@yes_option
def runup(preset, params_file, sets, start, end, rate, tau, profile, coast_down, samples_per_rev, method, rtol, atol, rk4_steps,
          initial, node, kind, out, steady_store, data, as_json, both, quiet, yes):
    """Run-up or coast-down through a speed profile: order tracking (Bode, polar), waterfall, full spectrum.

    Starts on the settled motion at the start speed (a constant-speed
    transient first, as `simulate --transient auto`) unless --initial is given.
    A run that ends in a failure (of the start or on the way) is a result:
    its JSON says so (`status`, `failure_kind`) and the exit code tells
    which kind. A finite-element machine (--preset fe-..., a machine file) runs
    with its linear part at the instantaneous speed; --node picks the node tracked.
    """
    from ..rotor.budget import LONG_S, runup_estimate

    p = model_from_options(preset, params_file, sets)  # a finite-element machine too
    node = _check_node(p, node)
    prof = build_profile(profile, start, end, rate, tau, coast_down)
    solver = solver_from_options(method, rtol, atol, rk4_steps)
    y0 = parse_initial_state(initial, rotor_model(p).states) if initial else None
    spec = build_spec(RunupSpec, _OPTION, profile=prof, initial=None if y0 is None else tuple(y0),
                      samples_per_revolution=samples_per_rev, solver=solver)
    _check_scaling(p, prof)
    check_figure("--out", out)
    _check_creatable("--out", out)
    if kind == "centreline" and p.bearing == "rigid":
        fail("--kind centreline: the journal is pinned (bearing = rigid), so it has no centreline; pick another --kind")
    if kind == "centreline" and not getattr(rotor_model(p), "journals", True):
        fail("--kind centreline: the machine has no oil-film journal, so it has no centreline; pick another --kind")
    steady = _open_steady(steady_store, kind, out) if steady_store else None
    _check_creatable("--data", data)
    back = prof.reverse() if both else None
    if data and back is not None:
        _check_creatable("--data", _reverse_data(data))
    total = prof.revolutions + (back.revolutions if back else 0)
    estimate = runup_estimate(prof.revolutions, spec.samples_per_revolution, rotor_model(p).n_states,
                              settle_revolutions=DEFAULT_MAX_TRANSIENT + 1 if spec.settle else 0,
                              reverse_revolutions=back.revolutions if back else 0)
    check_budget(estimate, _budget_options(prof, both), yes, announce=False)
    simulated = prof.duration + (back.duration if back else 0.0)
    line = (f"rotorrub: integrating {total:,} revolutions ({simulated:.4g} s simulated, {prof.start:g} -> {prof.end:g} rad/s, "
            f"{prof.kind} profile{', and back' if back else ''})")
    if estimate.seconds > LONG_S:
        line += f"; estimated {estimate.describe()} (Ctrl-C stops it)"
    click.echo(line, err=True)

    reverse = None
    INVOCATION.done.update({"profile": prof.kind, "from": prof.start, "to": prof.end, "revolutions": total})
    with one_line_errors():  # Ctrl-C, SIGTERM: one line, 130 / 143 (the run returns to Python between compiled calls)
        load_kernels()
        run_runup = _load_runup_kernels()
        bar = None
        if not quiet:
            from tqdm import tqdm

            bar = tqdm(total=total, unit="rev", file=sys.stderr, dynamic_ncols=True, smoothing=0.05, desc="runup")
        offset = 0

        def progress(done: int, total: int) -> None:  # one bar over the run and its way back
            bar.n = offset + done
            bar.refresh()

        try:
            result = run_runup(p, spec, progress=progress if bar else None, node=node)
            if back is not None and result.status == "ok":
                offset = result.revolutions
                # From where the first run ended (a whole revolution, phase 0, at the profile's end speed).
                back_spec = dataclasses.replace(spec, profile=back, initial=tuple(result.keyphasor[-1, : rotor_model(p).n_states]), settle=False)
                reverse = run_runup(p, back_spec, progress=progress if bar else None, node=node)
        except ParameterError as exc:
            fail(as_option(exc, _OPTION))
        finally:
            if bar is not None:
                bar.close()
        runs = [result] + ([reverse] if reverse is not None else [])
        if out:
            from ..rotor.plots.runup import plot_runup

            plot_runup(runs, out, kind=kind, steady=steady)
        if data:
            result.to_netcdf(data)
            if reverse is not None:
                reverse.to_netcdf(_reverse_data(data))
    s = result.summary(tracking=as_json)
    if reverse is not None:
        s["reverse"] = reverse.summary(tracking=as_json)
    failed = next((r for r in runs if r.failure_kind is not None), None)

    def text() -> None:
        what = f"machine {p.source}, node {s['node']}: " if "machine" in s else ""
        click.echo(f"{what}{prof.kind} {prof.direction} {prof.start:g} -> {prof.end:g} rad/s, {s['duration']:.4g} s, {s['revolutions']} revolutions: status {s['status']}"
                   + (f" ({result.message})" if result.message else ""))
        click.echo(f"  max 1X amplitude {fmt_num(s['max_amplitude'], 'm')} at {fmt_num(s['speed_at_max'], 'rad/s')}; "
                   f"max |r|/h {fmt_num(s['max_relative_radius'])}; {s['steps']['per_revolution']:.0f} steps per revolution")
        for a, b, whirl in s["rub_intervals"][:20]:
            click.echo(f"  rub {a:.1f}-{b:.1f} rad/s, {whirl} whirl")
        if len(s["rub_intervals"]) > 20:
            click.echo(f"  ... {len(s['rub_intervals']) - 20} more rub intervals (--json lists them all)")
        if reverse is not None:
            r = s["reverse"]
            click.echo(f"  back {back.start:g} -> {back.end:g} rad/s: status {r['status']}"
                       + (f" ({reverse.message})" if reverse.message else "")
                       + f", max 1X amplitude {fmt_num(r['max_amplitude'], 'm')} at {fmt_num(r['speed_at_max'], 'rad/s')}, "
                       f"{len(r['rub_intervals'])} rub intervals")
        elif back is not None:
            click.echo("  back: not run (the first run did not finish)")
        for label, path in (("figure", out), ("data", data)):
            if path:
                click.echo(f"  {label}: {path}")

    if failed is not None and as_json:
        click.echo(f"rotorrub: {failed.message}", err=True)
    finish(s, run_exit_code(failed.failure_kind if failed else None), text=text)
