"""Linear rotordynamics commands: ``campbell`` and ``response``."""

from __future__ import annotations


import click

from ..rotor.specs.linear import CampbellSpec, ResponseSpec
from ..rotor.params import ParameterError
from .app import build_spec, check_figure, check_folder, cli, fail, fmt_num, load_kernels, one_line_errors, param_options, params_from_options
from .app import EXIT_OK, finish, json_option


def _speeds(text: str):
    """The speed grid of ``--speeds START:STOP:STEP`` (its rules are the spec's)."""
    from ..sweeps.grid import parse_range

    try:
        return parse_range(text, "--speeds")
    except ParameterError as exc:
        fail(str(exc))


def _operating(text: str | None):
    """``--operating A:B`` as two numbers (its rule, 0 < A <= B, is the spec's)."""
    if text is None:
        return None
    parts = text.split(":")
    if len(parts) != 2:
        fail(f"--operating: expected A:B (the operating speed range in rad/s), e.g. --operating 1000:1500, got {text!r}")
    try:
        a, b = (float(v) for v in parts)
    except ValueError:
        fail(f"--operating: {text!r} is not two numbers A:B in rad/s")
    return a, b


def _common(preset, params_file, sets, out, data):
    p = params_from_options(preset, params_file, sets)
    check_figure("--out", out)
    check_folder("--data", data)
    return p


def _run(fn, *args, **kwargs):
    """Compute, turning a missing equilibrium into one line naming the speed (and the lowest feasible one)."""
    load_kernels()
    from ..rotor.linear import EquilibriumError

    with one_line_errors():
        try:
            return fn(*args, **kwargs)
        except EquilibriumError as exc:
            fail(f"--speeds: {exc}")
        except ValueError as exc:
            fail(str(exc))


def _output(result, out, data, as_json, text_lines, extra=None):
    with one_line_errors():  # both paths were checked before computing; a disk that fills now is still one line
        if out:
            result.plot(out)
        if data:
            result.to_netcdf(data)

    def text() -> None:
        for line in text_lines():
            click.echo(line)
        for label, path in (("figure", out), ("data", data)):
            if path:
                click.echo(f"  {label}: {path}")

    finish({**result.to_dict(), **(extra or {})}, EXIT_OK, text=text)


def _coefficient_table(r):
    """Rows of speed [rad/s], e/c, attitude [deg], Sommerfeld, the eight coefficients [N/m, N s/m], largest real part [1/s]."""
    from ..rotor.linear.coefficients import NAMES

    yield "  " + " ".join(f"{h:>11}" for h in ("speed", "e/c", "attitude", "Sommerfeld", *NAMES, "max Re"))
    for pt in r.points:
        eq, co = pt.equilibrium, pt.coefficients
        vals = [pt.speed, eq.eccentricity, eq.attitude_deg, eq.sommerfeld, *(None if co is None else getattr(co, n) for n in NAMES), pt.max_real]
        yield "  " + " ".join(f"{'n/a' if v is None else format(v, '.5g'):>11}" for v in vals)


_SPEEDS = click.option("--speeds", metavar="START:STOP:STEP", required=True, help="Shaft speeds [rad/s]; STOP included when on the grid.")
_OUT = click.option("--out", type=click.Path(dir_okay=False), help="Figure file (.png, .pdf, .svg).")
_DATA = click.option("--data", type=click.Path(dir_okay=False), help="NetCDF file with every number (SI units, parameters in the attributes).")
_JSON = json_option("Print one JSON object on stdout (SI units).")
_QUIET = click.option("--quiet", is_flag=True, help="No progress bar.")


@cli.command()
@param_options
@_SPEEDS
@_OUT
@_DATA
@_JSON
@_QUIET
@click.option("--table", is_flag=True, help="Print the equilibrium and bearing-coefficient table (one row per speed; SI units).")
@click.option("--hopf", is_flag=True, help="Also say whether the bifurcation at the threshold is super- or subcritical (simulates the full model on both sides; a few seconds). Adds the key \"hopf\" to --json.")
def campbell(preset, params_file, sets, speeds, out, data, as_json, quiet, table, hopf):
    """Static equilibrium, film coefficients, eigenvalues (Campbell diagram, whirl, log decrement), stability threshold, critical speeds.

    The rotor linearised about its static equilibrium under gravity (em = r0 = 0,
    rub left out: said when the disk touches the stator at rest).
    """
    p = _common(preset, params_file, sets, out, data)
    spec = build_spec(CampbellSpec, speeds=_speeds(speeds))
    s = spec.speeds
    if hopf and p.bearing == "rigid":
        fail("--hopf: a pinned bearing (bearing=rigid) has no oil-film instability; drop --hopf")
    from ..rotor.linear.campbell import run_campbell

    r = _run(run_campbell, p, spec, progress=not quiet)
    character = None
    if hopf and r.threshold is not None:
        from ..rotor.linear.hopf import hopf_character

        character = _run(hopf_character, p, r.threshold.speed)
    elif hopf:
        click.echo("rotorrub: --hopf: no threshold in the range, nothing to classify", err=True)
    if r.touching:
        click.echo(f"rotorrub: the disk touches the stator at rest at {len(r.touching)} of {len(s)} speeds "
                   f"({min(r.touching):g}-{max(r.touching):g} rad/s); the linear model leaves the rub out there", err=True)

    def lines():
        th = r.threshold
        yield f"{p.stator} stator, {p.bearing} bearing, {len(s)} speeds {s[0]:g}-{s[-1]:g} rad/s"
        if th is None:
            state = "unstable already at the lowest speed" if not r.points[0].stable else "stable over the whole range"
            yield f"  stability threshold: none in the range ({state})"
        else:
            yield f"  stability threshold {th.speed:.2f} rad/s, whirl {th.whirl_frequency:.2f} rad/s ({th.frequency_ratio:.3f}X, {th.whirl})"
        yield "  critical speeds: " + ((", ".join(f"{c.speed:.2f} ({c.whirl})" for c in r.critical) + " rad/s") if r.critical else "none in the range")
        first = r.points[0]
        eq = first.equilibrium
        yield f"  at {first.speed:g} rad/s: eccentricity {fmt_num(eq.eccentricity)}, attitude {fmt_num(eq.attitude_deg, 'deg')}, Sommerfeld {fmt_num(eq.sommerfeld)}"
        if character is not None:
            yield "  " + character.sentence()
        if table:
            yield from _coefficient_table(r)

    extra = {"hopf": None if character is None else character.to_dict()} if hopf else {}
    _output(r, out, data, as_json, lines, extra)


@cli.command()
@param_options
@_SPEEDS
@click.option("--operating", metavar="A:B", help="Operating speed range [rad/s] for the API 684 separation margins.")
@_OUT
@_DATA
@_JSON
@_QUIET
def response(preset, params_file, sets, speeds, operating, out, data, as_json, quiet):
    """Linear synchronous unbalance (and bow) response: Bode and polar plots, amplification factors, separation margins, clearance speed.

    `--set r0=0` for the unbalance alone. Amplitudes are major semi-axes of
    the orbits [m]; phase is the lag behind the unbalance [deg].
    """
    p = _common(preset, params_file, sets, out, data)
    spec = build_spec(ResponseSpec, speeds=_speeds(speeds), operating=_operating(operating))
    s, op = spec.speeds, spec.operating
    from ..rotor.linear.response import run_response

    r = _run(run_response, p, spec, progress=not quiet)
    if wall := r.beyond_bearing_wall:
        click.echo(f"rotorrub: at {len(wall)} of {len(s)} speeds ({min(wall):g}-{max(wall):g} rad/s) the journal's linear orbit crosses "
                   "the bearing wall (|journal| >= c): the linear response means nothing there", err=True)
    if r.touches_at_start:
        click.echo(f"rotorrub: the disk's linear orbit already reaches the clearance h at {s[0]:g} rad/s "
                   "(clearance_speed is null: it lies at or below the range)", err=True)

    def lines():
        yield f"{p.stator} stator, {p.bearing} bearing, em {p.em:g} m, r0 {p.r0:g} m, {len(s)} speeds {s[0]:g}-{s[-1]:g} rad/s"
        for k in r.peaks:
            need = None if op is None else k.required_margin(op)
            yield (f"  peak {k.speed:.2f} rad/s: disk {k.amplitude:.4g} m, AF {fmt_num(k.amplification_factor)}"
                   + ("" if k.separation_margin is None else f", separation margin {k.separation_margin:.1f} %")
                   + ("" if op is None else (" (critically damped: no margin required)" if need is None
                                             else f" (API 617 requires {need:.1f} %: {'met' if k.separation_margin >= need else 'NOT met'})")))
        if not r.peaks:
            yield "  no response peak inside the range"
        yield f"  clearance speed: {fmt_num(r.clearance_speed, 'rad/s')}"

    _output(r, out, data, as_json, lines)
