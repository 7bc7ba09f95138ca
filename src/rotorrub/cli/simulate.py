"""Single-speed commands: ``simulate`` and ``lyapunov``."""

from __future__ import annotations

import click

from ..rotor import specs as specs
from ..rotor.specs import LyapunovSpec, SimulationSpec
from ..rotor.params import ParameterError
from .app import EXIT_CODES_HELP, as_option, build_spec, check_budget, check_figure, check_folder, check_scaling, cli, fail, fmt_num, parse_initial_state, load_kernels, one_line_errors, param_options, run_exit_code, solver_from_options, solver_options, yes_option
from .app import INVOCATION, finish, json_option, model_from_options
from ..rotor.models.model import rotor_model


@cli.command(epilog=EXIT_CODES_HELP)
@param_options
@click.option("--speed", type=float, required=True, help="Shaft speed Omega [rad/s].")
@click.option("--transient", type=int, default=specs.DEFAULT_TRANSIENT, show_default=True, help="Revolutions discarded before sampling.")
@click.option("--periods", type=int, default=specs.DEFAULT_PERIODS, show_default=True, help="Revolutions sampled (one Poincare point each).")
@click.option("--samples-per-period", type=int, default=specs.DEFAULT_SAMPLES_PER_PERIOD, show_default=True, help="Dense samples per revolution.")
@solver_options(rtol=specs.default_solver().rtol, atol=specs.default_solver().atol)
@click.option("--initial", "initial", multiple=True, metavar="STATE=VALUE", help="Initial state entry (default all zero: at rest, centred), repeatable: --initial x1=0.5 --initial dy1=-0.2 (lengths / h, derivatives d/dtau).")
@click.option("--coord", default="x1", show_default=True, help="State plotted in the figure (x1, y1, x2, ...; a machine: x3 for node 3, default its first rub node).")
@click.option("--out", type=click.Path(dir_okay=False), help="Figure file (.png, .pdf, .svg).")
@click.option("--data", type=click.Path(dir_okay=False), help="NetCDF file for the full result.")
@json_option()
@yes_option
def simulate(preset, params_file, sets, speed, transient, periods, samples_per_period, method, rtol, atol, rk4_steps, initial, coord, out, data, as_json, yes):
    """Simulate one shaft speed: figure, NetCDF data, JSON summary.

    The summary says whether the run failed and how (``failure_kind``:
    physical or numerical) and whether the sampled window had ``settled``
    (no drift of the Poincare samples); an unsettled window is also warned
    about on stderr.
    """
    from ..rotor.budget import simulate_estimate

    p = model_from_options(preset, params_file, sets)  # a finite-element machine too
    if samples_per_period < 4:
        fail(f"--samples-per-period: must be >= 4 for the figure and spectrum, got {samples_per_period}")
    check_figure("--out", out)
    check_folder("--data", data)
    names = rotor_model(p).states
    if coord == "x1" and coord not in names:  # the default: a machine's first rub station (its "disk")
        coord = names[rotor_model(p).disk.x]
    if coord not in names:
        fail(f"--coord: unknown state {coord!r}; states are {', '.join(names)}")
    spec = build_spec(SimulationSpec, speed=speed, transient=transient, periods=periods, samples_per_period=samples_per_period,
                      solver=solver_from_options(method, rtol, atol, rk4_steps), y0=parse_initial_state(initial, names, p))
    check_scaling(p, spec.speed)
    estimate = simulate_estimate(transient, periods, samples_per_period, rotor_model(p).n_states)
    check_budget(estimate, "--periods/--transient/--samples-per-period", yes)
    INVOCATION.done.update({"speed": spec.speed})
    with one_line_errors():  # Ctrl-C: one line, exit 130 (the run checks for it between compiled calls)
        load_kernels()
        from ..rotor.simulation import run_simulation

        try:
            result = run_simulation(p, spec)
        except ParameterError as exc:
            fail(as_option(exc))
    if out:
        result.plot(out, coordinate=coord)
    if data:
        result.to_netcdf(data)
    s = result.summary()

    def text() -> None:
        what = f"machine {p.source}" if "machine" in s else f"{p.stator} stator"
        click.echo(f"speed {speed:g} rad/s, {what}: status {s['status']}" + (f" ({s['message']})" if result.message else ""))
        click.echo(f"  distinct Poincare points {result.distinct_poincare_points()}, rub fraction {fmt_num(s['rub_fraction'])}, max |r|/h {fmt_num(s['max_relative_radius'])}")
        click.echo(f"  max contact force {fmt_num(s['max_contact_force'], 'N')}, min film thickness {fmt_num(s['min_film_thickness'], 'm')}")
        for st in s.get("rub_stations", []):
            click.echo(f"  rub station node {st['node']}: max |r|/h {fmt_num(st['max_relative_radius'])}, rub fraction "
                       f"{fmt_num(st['rub_fraction'])}, rub {st['rub']}, whirl {st['whirl']}")
        for label, path in (("figure", out), ("data", data)):
            if path:
                click.echo(f"  {label}: {path}")

    if result.settled is False:
        click.echo(f"rotorrub: warning: the sampled window had not settled (the Poincare samples still drift after "
                   f"{result.transient_used} revolutions); raise --transient", err=True)
    if result.failure_kind is not None and as_json:
        click.echo(f"rotorrub: {result.message}", err=True)
    finish(s, run_exit_code(result.failure_kind, result.settled), text=text)


@cli.command(epilog=EXIT_CODES_HELP)
@param_options
@click.option("--speed", type=float, required=True, help="Shaft speed Omega [rad/s].")
@click.option("--transient", type=int, default=specs.LYAPUNOV_TRANSIENT, show_default=True, help="Revolutions discarded before measuring.")
@click.option("--periods", type=int, default=specs.LYAPUNOV_PERIODS, show_default=True, help="Revolutions measured (renormalised once each).")
@click.option("--estimator", type=click.Choice(["tangent", "benettin"]), default="tangent", show_default=True,
              help="tangent: variational equations with the analytic Jacobian; benettin: two nearby trajectories.")
@click.option("--exponents", "n_exponents", type=int, default=1, show_default=True, help="Number of exponents (QR; tangent only).")
@click.option("--rtol", type=float, default=specs.default_solver("lyapunov").rtol, show_default=True, help="Relative tolerance of the integration.")
@click.option("--out", type=click.Path(dir_okay=False), help="Figure of the running estimate (the paper's Figs 12-13).")
@json_option()
@yes_option
def lyapunov(preset, params_file, sets, speed, transient, periods, estimator, n_exponents, rtol, out, as_json, yes):
    """Maximum Lyapunov exponent at one speed, per revolution and per second.

    Defaults (500 revolutions discarded, 1000 measured) are long enough for
    the paper's cases at 361 and 900 rad/s.
    """
    p = model_from_options(preset, params_file, sets)  # a finite-element machine too
    check_figure("--out", out)
    from ..dynamics.integrate import Auto

    try:
        solver = Auto(rtol=rtol, atol=rtol * 1e-2)
    except ValueError as exc:
        fail(f"--rtol: {exc} (this command sets atol = rtol / 100)")
    spec = build_spec(LyapunovSpec, speed=speed, transient=transient, periods=periods, n_exponents=n_exponents,
                      estimator=estimator, solver=solver)
    try:
        spec.check_states(rotor_model(p).n_states)
    except ParameterError as exc:
        fail(as_option(exc))
    check_scaling(p, spec.speed)
    from ..rotor.budget import lyapunov_estimate

    check_budget(lyapunov_estimate(transient, periods, n_exponents, rotor_model(p).n_states), "--periods/--transient", yes)
    load_kernels()
    from ..rotor.exponents import run_lyapunov

    try:
        r = run_lyapunov(p, spec)
    except (ParameterError, ValueError) as exc:
        fail(as_option(exc))
    if out:
        r.plot(out)
    from ..rotor.simulation import failure_kind

    s = r.summary()
    s["failure_kind"] = failure_kind(r.status, solver)

    def text() -> None:
        click.echo(f"speed {speed:g} rad/s: MLE {fmt_num(s['mle'])} +- {fmt_num(s['uncertainty'])} per revolution "
                   f"({fmt_num(s['mle_per_second'])} per second), status {s['status']}")
        if out:
            click.echo(f"  figure: {out}")

    if s["failure_kind"] is not None:
        click.echo(f"rotorrub: {s['failure_kind']} failure: {s.get('message', s['status'])}", err=True)
    finish(s, run_exit_code(s["failure_kind"]), text=text)
