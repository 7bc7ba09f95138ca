"""``rotorrub whirl``: the oil-whirl cycle of the autonomous rotor, followed from its Hopf point.

``--from`` / ``--to`` the speed interval (the linear threshold is found in
it on a 25 rad/s grid, the Hopf point near it, and the cycle is followed
inside it), ``--step``, ``--max-points``, ``--rtol`` as for ``continue``;
the job is :func:`rotorrub.rotor.whirl.run_whirl` on the
:class:`~rotorrub.rotor.specs.whirl.WhirlSpec` the options give, which
checks them before the kernels load (one line, exit 2).
"""

from __future__ import annotations

from dataclasses import replace

import click
import numpy as np

from ..rotor.models.model import rotor_model
from ..rotor.params import ParameterError
from ..rotor.specs import SHOOTING_RTOL, shooting_solver
from ..rotor.specs.whirl import WHIRL_MAX_POINTS, WHIRL_STEP, WhirlSpec
from .app import (EXIT_OK, INVOCATION, as_option, build_spec, check_budget, check_figure, cli, fail, finish,
                  json_option, load_kernels, one_line_errors, param_options, params_from_options, yes_option)

WHIRL_PERIOD_REVOLUTIONS = 4  # the whirl cycle lasts about 1 / 0.27 revolutions: the budget counts it as 4
THRESHOLD_GRID = 25.0  # rad/s between the linear analysis' speeds that bracket the threshold
WHIRL_EXIT_HELP = ("Exit codes: 0 the run completed, whatever the branch's status (it is a result: `status` / "
                   "`message` in the output, e.g. a branch stopped by bearing-failure, or no Hopf point found); "
                   "2 bad input (nothing run), or no threshold in --from .. --to; 130 interrupted (143 terminated). "
                   "With --json the summary is printed whatever the code.")


def threshold_grid(start: float, to: float) -> np.ndarray:
    """The speeds [rad/s] from ``start`` to ``to`` (a spec's, checked), about :data:`THRESHOLD_GRID` apart: the
    linear threshold is looked for on them."""
    return np.linspace(start, to, max(3, int((to - start) / THRESHOLD_GRID) + 1))


@cli.command(epilog=WHIRL_EXIT_HELP)
@param_options
@click.option("--from", "start", type=float, required=True, help="Lowest speed [rad/s] of the interval the threshold is looked for and the cycle followed in.")
@click.option("--to", "to", type=float, required=True, help="Highest speed [rad/s] of that interval (above --from).")
@click.option("--step", type=float, default=WHIRL_STEP, show_default=True, help="First arclength step (state / h plus share of the range); adapted up to 10x.")
@click.option("--max-points", type=int, default=WHIRL_MAX_POINTS, show_default=True, help="Most points of the cycle's branch.")
@click.option("--rtol", type=float, default=SHOOTING_RTOL, show_default=True, help="Relative tolerance of the shooting runs (atol = rtol / 100).")
@click.option("--out", type=click.Path(dir_okay=False), help="Figure: the cycle's amplitude against speed (stable solid, unstable dashed, Hopf point and bifurcations marked).")
@click.option("--quiet", is_flag=True, help="No progress bar.")
@json_option()
@yes_option
def whirl(preset, params_file, sets, start, to, step, max_points, rtol, out, quiet, as_json, yes):
    """Follow the oil-whirl limit cycle born at the linear stability threshold: sub/supercritical, folds, grazing.

    The rotor is made autonomous (em = r0 = 0: no unbalance, no bow), its
    Hopf point located near the linear threshold between --from and --to,
    the first Lyapunov coefficient l1 computed (l1 > 0 subcritical), and the
    cycle followed from the bifurcation with its period as an unknown, with
    Floquet multipliers, folds, period doublings, tori and grazing located.
    """
    p = params_from_options(preset, params_file, sets)
    try:
        solver = shooting_solver(rtol)
    except ValueError as exc:
        fail(f"--rtol: {exc} (this command sets atol = rtol / 100)")
    spec = build_spec(WhirlSpec, start=start, to=to, step=step, max_points=max_points, solver=solver)
    spec = replace(spec, speeds=threshold_grid(spec.start, spec.to))
    try:
        spec.check_params(p)
    except ParameterError as exc:
        fail(as_option(exc))
    check_figure("--out", out)
    from ..rotor.budget import branch_estimate

    check_budget(branch_estimate(WHIRL_PERIOD_REVOLUTIONS, spec.max_points, WHIRL_PERIOD_REVOLUTIONS,
                                 rotor_model(p).n_states), "--max-points", yes)
    INVOCATION.done.update({"from": spec.start, "to": spec.to})
    load_kernels()
    from ..rotor.linear import EquilibriumError
    from ..rotor.whirl import run_whirl

    click.echo("rotorrub: whirl: em = r0 = 0 (no unbalance, no bow: the rotor is autonomous)", err=True)
    lo, hi = spec.start, spec.to
    with one_line_errors():
        try:
            r = run_whirl(p, spec, progress=not quiet)
        except EquilibriumError as exc:
            fail(f"--from/--to: {exc}")
        except ValueError as exc:
            fail(f"--from/--to: {str(exc).removeprefix('rotor_whirl: ').removeprefix('threshold: ')}"
                 f" ({lo:g} .. {hi:g} rad/s)")
    if out:
        with one_line_errors():
            r.plot(out)
    s = r.summary()

    def text() -> None:
        h = s["hopf"]
        click.echo(f"linear threshold {s['threshold']:.6g} rad/s")
        if h is None:
            click.echo(f"no Hopf point found: {s['message']}")
            return
        click.echo(f"Hopf point at {h['value']:.10g} rad/s: whirl at {h['omega']:.4f}X, l1 = {h['l1']:.4g} ({h['kind']})")
        pts = s["points"]
        speeds = [pt["speed"] for pt in pts]
        rng = (f"{speeds[0]:.6g} -> {speeds[-1]:.6g} (over {min(speeds):.6g} .. {max(speeds):.6g})" if pts
               else "no points")
        click.echo(f"whirl cycle branch: {len(pts)} points, speed {rng}, status {s['status']}"
                   + (f" ({s['message']})" if s["message"] else "") + f"; it bends {s['character']}")
        for b in s["bifurcations"]:
            click.echo(f"  {b['kind']:<17} at speed = {b['value']:.10g} (amplitude {b['amplitude']:.4g})")
        if out:
            click.echo(f"  figure: {out}")

    finish(s, EXIT_OK, text=text)
