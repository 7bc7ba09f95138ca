"""Linear rotordynamics commands: ``campbell`` and ``response``."""

from __future__ import annotations



import click

from ..rotor.specs.linear import CampbellSpec, ResponseSpec
from ..rotor.params import ParameterError
from .app import build_spec, check_figure, check_folder, cli, fail, fmt_num, load_kernels, one_line_errors, param_options, params_from_options
from .app import EXIT_OK, fe_source, finish, json_option, load_fe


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


def _threshold_lines(r):
    """The stability threshold and the critical speeds of a Campbell result, as text lines."""
    th = r.threshold
    if th is None:
        state = "unstable already at the lowest speed" if not r.points[0].stable else "stable over the whole range"
        yield f"  stability threshold: none in the range ({state})"
    else:
        yield f"  stability threshold {th.speed:.2f} rad/s, whirl {th.whirl_frequency:.2f} rad/s ({th.frequency_ratio:.3f}X, {th.whirl})"
    yield "  critical speeds: " + ((", ".join(f"{c.speed:.2f} ({c.whirl})" for c in r.critical) + " rad/s") if r.critical else "none in the range")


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
_MODES_OUT = click.option("--modes-out", type=click.Path(dir_okay=False),
                          help="Finite-element rotor: figure of the mode shapes (shaft line and each node's orbit) at --modes-at.")
_MODES_AT = click.option("--modes-at", type=float, metavar="SPEED",
                         help="Finite-element rotor: the speed [rad/s] of --modes-out (default: the first of --speeds).")
_N_MODES = click.option("--n-modes", type=int, metavar="N",
                        help="Finite-element rotor: the lowest N oscillating modes per speed (default 12), by a modal reduction checked "
                             "against the dense solve (1e-6 relative); more than the rotor has: every one.")
_FULL = click.option("--full", is_flag=True,
                     help="Finite-element rotor: the dense eigenproblem of the whole rotor at every speed (every mode, or --n-modes of them).")
_UCS_OUT = click.option("--ucs-out", type=click.Path(dir_okay=False),
                        help="Finite-element rotor: figure of the undamped critical speed map (API 684) against bearing stiffness.")


def _check_speed_option(value: float, option: str) -> float:
    from ..rotor.params.schema import check_speed

    try:
        return check_speed(value, option)
    except ParameterError as exc:
        fail(str(exc))


# ---- finite-element rotors -------------------------------------------------------------------------


def _fe_rotor(source, params_file, sets):
    from ..rotor.fe.files import load_rotor

    return load_fe(load_rotor, source, params_file, sets, example="unbalance.0.magnitude=2e-4")


def _fe_speeds(text: str):
    """``--speeds`` for a finite-element rotor: 0 allowed (the rotor at rest), else each a speed by the usual rule."""
    from ..rotor.fe.linear import check_speeds

    values = _speeds(text)
    try:
        return check_speeds(values)
    except ParameterError as exc:
        fail(f"--{exc}")


def _fe_common(source, params_file, sets, speeds, figures, data):
    s = _fe_speeds(speeds)
    for option, path in figures:
        check_figure(option, path)
    check_folder("--data", data)
    return _fe_rotor(source, params_file, sets), s


def _check_n_modes(n_modes: int | None) -> None:
    if n_modes is not None and n_modes < 1:
        fail(f"--n-modes: must be an integer >= 1 (the oscillating modes reported per speed), got {n_modes}")


def _solver_line(r) -> str:
    """How the modes were computed, as a text line."""
    sv = r.solver or {}
    if sv.get("method") == "reduced":
        return (f"  modes: the lowest {sv['n_modes']} per speed by modal reduction ({sv['basis_size']} basis vectors; "
                f"against the dense solve at the ends of the range: {sv['checked_error']:.1e} relative)")
    return "  modes: " + ("every one" if sv.get("n_modes") is None else f"the lowest {sv['n_modes']}") + " per speed, dense solver"


def _reach_note(r, n_modes_given: bool) -> None:
    """Say on stderr when the reported modes stop below the top speed (1X crossings of higher modes are not looked for)."""
    last = [m.frequency for m in r.points[-1].modes if m.whirl is not None]
    top, n = float(r.points[-1].speed), (r.solver or {}).get("n_modes")
    if n is not None and len(last) >= n and max(last) < top:  # fewer than asked: the rotor has no more
        more = "" if n_modes_given else " (the default 12)"
        click.echo(f"rotorrub: the {len(last)} modes reported{more} reach {max(last):.1f} rad/s at {top:g} rad/s: critical speeds "
                   "of higher modes are not looked for; give --n-modes N for more", err=True)


def _fe_campbell(source, params_file, sets, speeds, out, data, as_json, quiet, table, hopf, modes_out, modes_at, ucs_out, n_modes, full):
    if hopf:
        fail("--hopf: a finite-element rotor has no nonlinear Hopf classification yet (the Jeffcott rotor only); drop --hopf")
    _check_n_modes(n_modes)
    rotor, s = _fe_common(source, params_file, sets, speeds, (("--out", out), ("--modes-out", modes_out), ("--ucs-out", ucs_out)), data)
    from ..rotor.fe.linear import supports

    if ucs_out and not supports(rotor):
        fail("--ucs-out: the undamped critical speed map varies the bearings' stiffness; this rotor has no bearing")
    from ..rotor.fe import linear as fel

    with one_line_errors():
        count = None if full and n_modes is None else (fel.DEFAULT_MODES if n_modes is None else n_modes)
        r = fel.campbell(rotor, s, n_modes=count, method="full" if full else "reduced", progress=not quiet)
    _reach_note(r, n_modes is not None)
    if r.unstable:
        click.echo(f"rotorrub: linearly unstable at {len(r.unstable)} of {len(s)} speeds ({min(r.unstable):g}-{max(r.unstable):g} rad/s): "
                   "a log decrement is negative there", err=True)
    with one_line_errors():
        if modes_out:
            fel.plot_mode_shapes(rotor, float(s[0]) if modes_at is None else modes_at, path=modes_out)
        ucs = fel.ucs_map(rotor, speed_range=(float(s[0]), float(s[-1]))) if ucs_out else None
        if ucs is not None:
            ucs.plot(ucs_out)

    def lines():
        d = fel.describe(rotor)
        yield f"{rotor.source}: {d['nodes']} nodes, {d['dof']} degrees of freedom, {d['mass']:.4g} kg; {len(s)} speeds {s[0]:g}-{s[-1]:g} rad/s"
        yield _solver_line(r)
        yield from _threshold_lines(r)
        first = r.points[0]
        osc = [m for m in first.modes if m.whirl is not None][:6]
        yield f"  at {first.speed:g} rad/s: " + ", ".join(f"{m.frequency:.2f} rad/s {m.whirl} (log dec {m.log_decrement:.3g})" for m in osc)
        if ucs is not None:
            yield "  undamped critical speeds at the softest / stiffest bearing: " + " / ".join(
                ", ".join(f"{v:.1f}" for v in row if v == v) for row in (ucs.speeds[0], ucs.speeds[-1])) + " rad/s"
        if table:
            yield from _fe_table(rotor, s)
        for label, path in (("mode shapes", modes_out), ("UCS map", ucs_out)):
            if path:
                yield f"  {label}: {path}"

    extra = {"ucs": ucs.to_dict()} if ucs is not None else {}
    _output(r, out, data, as_json, lines, extra)


def _fe_table(rotor, speeds):
    from ..rotor.fe.assembly import COEFFICIENTS

    yield "  " + " ".join(f"{h:>11}" for h in ("speed", "node", *COEFFICIENTS))
    for w in speeds:
        for b in rotor.bearings:
            if b.rigid:
                continue
            c = b.at(float(w))
            yield "  " + " ".join(f"{format(v, '.5g'):>11}" for v in (w, b.n, *(c[k] for k in COEFFICIENTS)))


def _fe_response(source, params_file, sets, speeds, operating, out, data, as_json, quiet):
    op = _operating(operating)
    if op is not None:
        from ..rotor.specs.linear import check_operating

        try:
            op = check_operating(op)
        except ParameterError as exc:
            fail(f"--{exc}")
    rotor, s = _fe_common(source, params_file, sets, speeds, (("--out", out),), data)
    if not rotor.unbalances:
        fail(f"{rotor.source}: no unbalance to respond to; add [[unbalance]] tables (node, magnitude [kg m], phase [deg]) "
             "to the rotor file or to a machine file that names it (rotor = \"file.toml\")")
    from ..rotor.fe import linear as fel

    with one_line_errors():
        r = fel.unbalance_response(rotor, s, operating=op, progress=not quiet)
        unstable = [float(w) for w in s if fel.growth_rate(rotor, float(w)) >= 0.0]
    if unstable:
        click.echo(f"rotorrub: linearly unstable at {len(unstable)} of {len(s)} speeds ({min(unstable):g}-{max(unstable):g} rad/s): "
                   "the steady unbalance response there is never reached (a free vibration grows)", err=True)

    def lines():
        ub = ", ".join(f"node {u.node}: {u.magnitude:g} kg m at {u.phase * 57.29577951308232:g} deg" for u in rotor.unbalances)
        yield f"{rotor.source}: {len(s)} speeds {s[0]:g}-{s[-1]:g} rad/s; unbalance {ub}"
        shown = sorted({u.node for u in rotor.unbalances} | {d.n for d in rotor.disks})
        for n in shown:
            for k in r.peaks.get(n, []):
                yield (f"  node {n}: peak {k.speed:.2f} rad/s, {k.amplitude:.4g} m, AF {fmt_num(k.amplification_factor)}"
                       + ("" if k.separation_margin is None else f", separation margin {k.separation_margin:.1f} %"))
            if not r.peaks.get(n):
                yield f"  node {n}: no response peak inside the range"

    _output(r, out, data, as_json, lines)


@cli.command()
@param_options
@_SPEEDS
@_OUT
@_DATA
@_JSON
@_QUIET
@click.option("--table", is_flag=True, help="Print the equilibrium and bearing-coefficient table (one row per speed; SI units).")
@click.option("--hopf", is_flag=True, help="Also say whether the bifurcation at the threshold is super- or subcritical (simulates the full model on both sides; a few seconds). Adds the key \"hopf\" to --json.")
@_MODES_OUT
@_MODES_AT
@_UCS_OUT
@_N_MODES
@_FULL
def campbell(preset, params_file, sets, speeds, out, data, as_json, quiet, table, hopf, modes_out, modes_at, ucs_out, n_modes, full):
    """Static equilibrium, film coefficients, eigenvalues (Campbell diagram, whirl, log decrement), stability threshold, critical speeds.

    The rotor linearised about its static equilibrium under gravity (em = r0 = 0,
    rub left out: said when the disk touches the stator at rest). A
    finite-element rotor (`--preset fe-...`, or `--params` with a rotor file,
    a ROSS file or a machine file) gets its lowest damped modes about the
    undeformed shaft (12 per speed by a checked modal reduction: `--n-modes`,
    `--full`), and optionally its mode shapes (`--modes-out`) and undamped
    critical speed map (`--ucs-out`).
    """
    if modes_at is not None:
        _check_speed_option(modes_at, "--modes-at")
    fe = fe_source(preset, params_file)
    if fe is not None:
        return _fe_campbell(fe, params_file, sets, speeds, out, data, as_json, quiet, table, hopf, modes_out, modes_at, ucs_out, n_modes, full)
    for option, value in (("--modes-out", modes_out), ("--modes-at", modes_at), ("--ucs-out", ucs_out), ("--n-modes", n_modes),
                          ("--full", full or None)):
        if value is not None:
            fail(f"{option}: only for a finite-element rotor (--preset fe-..., or --params with a rotor, ROSS or machine file)")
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
        yield f"{p.stator} stator, {p.bearing} bearing, {len(s)} speeds {s[0]:g}-{s[-1]:g} rad/s"
        yield from _threshold_lines(r)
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
    fe = fe_source(preset, params_file)
    if fe is not None:
        return _fe_response(fe, params_file, sets, speeds, operating, out, data, as_json, quiet)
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
