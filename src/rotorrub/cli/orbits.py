"""Periodic-orbit commands: ``floquet`` (one orbit and its multipliers) and ``continue`` (branches and bifurcations)."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import click

from ..rotor.specs.orbits import BRANCH_MAX_PERIOD, BRANCH_MAX_POINTS, BRANCH_STEP, ORBIT_MAX_ITER, ORBIT_TOL, BranchSpec, CurveSpec, OrbitSpec
from ..rotor.specs import SHOOTING_RTOL, shooting_solver
from ..rotor.params import ParameterError, Params
from .app import EXIT_CODES_HELP, as_option, build_spec, check_budget, check_figure, check_folder, cli, fail, fmt_num, parse_initial_state, load_kernels, one_line_errors, param_options, run_exit_code, yes_option
from .app import EXIT_OK, finish, json_option, model_from_options
from ..rotor.models.model import rotor_model


def _check_rtol(rtol: float):
    try:
        return shooting_solver(rtol)
    except ValueError as exc:
        fail(f"--rtol: {exc} (this command sets atol = rtol / 100)")


def _check_params(spec, params) -> None:
    """The spec's rules that need the model, before the kernels load (one line naming the option)."""
    try:
        spec.check_params(params)
    except ParameterError as exc:
        fail(as_option(exc))


def _start_from_store(path: str, speed: float, names: tuple[str, ...], params):
    """The final state of the sweep point at ``speed`` in a bifurcation store."""
    import numpy as np

    ds = _open_store("--from-store", path)
    if "final_state" not in ds or "speed" not in ds["final_state"].dims:
        fail(f"--from-store: {path!r} is not a speed sweep with final states (rotorrub bifurcation --speeds ... --store)")
    speeds = ds["speed"].values
    i = int(np.argmin(np.abs(speeds - speed)))
    step = float(np.min(np.diff(speeds))) if speeds.size > 1 else 1.0
    if abs(speeds[i] - speed) > 1e-9 * max(1.0, speed) + 1e-6 * step:
        fail(f"--from-store: no point at {speed:g} rad/s in the store; the nearest is {speeds[i]:g} rad/s")
    fs = ds["final_state"].isel(speed=i)
    if "direction" in fs.dims:
        click.echo(f"rotorrub: --from-store: taking the {str(fs['direction'].values[0])!r} sweep's point", err=True)
        fs = fs.isel(direction=0)
    y = np.asarray(fs.values, dtype=float).ravel()
    if y.size != len(names) or not np.all(np.isfinite(y)):
        fail(f"--from-store: the store's point at {speed:g} rad/s has no usable state for this model ({len(names)} states)")
    if ds.attrs.get("parameters_json") and json.loads(ds.attrs["parameters_json"]) != params.to_dict():
        click.echo("rotorrub: --from-store: the store was made with other parameters; its state is only the start", err=True)
    return y


def _check_store(store: str | None, overwrite: bool) -> None:
    """--store before computing (:meth:`rotorrub.files.stores.Store.check`): new, or --overwrite of a store rotorrub wrote."""
    if overwrite and not store:
        fail("--overwrite needs --store (the store to replace)")
    if store:
        from ..files.stores import Store, StoreError

        try:
            Store(Path(store), "branches").check(overwrite=overwrite, resumable=False)
        except StoreError as exc:
            fail(str(exc))


def _start_state(initial, names, params=None):
    """``--initial`` over the model's default start (a machine's [initial] table), or None without it."""
    return parse_initial_state(initial, names, params if not isinstance(params, Params) else None) if initial else None


def _open_store(option: str, path: str):
    """A sweep store's Dataset, verified in full, or one line naming ``option``."""
    from ..sweeps.store import StoreError, open_input_store

    try:
        return open_input_store(path, option)
    except StoreError as exc:
        fail(str(exc))


FLOQUET_EXIT_HELP = EXIT_CODES_HELP.replace("5 ok but not settled (simulate only)", "5 Newton did not converge")


@cli.command(epilog=FLOQUET_EXIT_HELP)
@param_options
@click.option("--speed", type=float, required=True, help="Shaft speed Omega [rad/s].")
@click.option("--n", "n", type=int, default=1, show_default=True, help="Period of the orbit in revolutions.")
@click.option("--initial", "initial", multiple=True, metavar="STATE=VALUE",
              help="Start state entry (others 0), repeatable: --initial x1=0.52 (lengths / h, d/dtau). Default: the end of a transient from rest.")
@click.option("--from-store", "from_store", type=click.Path(), help="Start from the final state of this bifurcation store's point at --speed.")
@click.option("--rtol", type=float, default=SHOOTING_RTOL, show_default=True, help="Relative tolerance of the shooting runs (atol = rtol / 100).")
@click.option("--tol", type=float, default=ORBIT_TOL, show_default=True, help="Newton converges when max|P(y) - y| <= tol max(1, max|y|).")
@click.option("--max-iter", type=int, default=ORBIT_MAX_ITER, show_default=True, help="Most Newton steps.")
@click.option("--out", type=click.Path(dir_okay=False), help="Figure of the multipliers in the complex plane.")
@click.option("--data", type=click.Path(dir_okay=False), help="NetCDF file with the orbit and its multipliers.")
@json_option()
@yes_option
def floquet(preset, params_file, sets, speed, n, initial, from_store, rtol, tol, max_iter, out, data, as_json, yes):
    """A periodic orbit at one speed by shooting, with its Floquet multipliers and stability.

    The summary says how a run that found no orbit ended (``failure_kind``:
    physical for a bearing failure, numerical for the integrator's failures,
    null otherwise; ``converged``), and so does the exit code.
    """
    p = model_from_options(preset, params_file, sets)  # a finite-element machine too
    solver = _check_rtol(rtol)
    spec = build_spec(OrbitSpec, speed=speed, n=n, solver=solver, tol=tol, max_iter=max_iter)
    if initial and from_store:
        fail("give either --initial or --from-store, not both")
    check_figure("--out", out)
    check_folder("--data", data)
    if from_store and not isinstance(p, Params):  # bifurcation stores hold Jeffcott sweeps only, so far
        fail("--from-store: a finite-element machine starts from --initial or a transient from rest (bifurcation "
             "stores of machines are not written yet)")
    y0 = _start_state(initial, rotor_model(p).states, p)
    if from_store:
        y0 = _start_from_store(from_store, spec.speed, rotor_model(p).states, p)
    if y0 is not None:
        spec = dataclasses.replace(spec, y0=tuple(y0))
    from ..rotor.budget import orbit_estimate

    check_budget(orbit_estimate(spec.n, spec.max_iter, rotor_model(p).n_states, y0 is None), "--n/--max-iter", yes)
    with one_line_errors():
        load_kernels()
        from ..rotor.datasets import write_netcdf
        from ..rotor.orbits import run_orbit

        if y0 is None:
            click.echo("rotorrub: no --initial: starting from the end of a transient from rest", err=True)
        try:
            r = run_orbit(p, spec)
        except ParameterError as exc:
            fail(as_option(exc))
        if out:
            r.plot(out)
        if data:
            write_netcdf(_orbit_dataset(r, solver), data)
    s = r.summary()

    def text() -> None:
        click.echo(f"speed {speed:g} rad/s, period-{n} orbit: status {s['status']}" + (f" ({s['message']})" if s.get("message") else ""))
        click.echo(f"  residual {fmt_num(s['residual'])}, max |multiplier| {fmt_num(s['max_abs'])}: {'stable' if s['stable'] else 'not stable'}")
        click.echo("  state " + " ".join(f"{k}={fmt_num(v)}" for k, v in s["state"].items()))
        for label, path in (("figure", out), ("data", data)):
            if path:
                click.echo(f"  {label}: {path}")

    if s["failure_kind"] is not None:
        click.echo(f"rotorrub: {s['failure_kind']} failure: {s.get('message', s['status'])}", err=True)
    elif not s["converged"]:
        click.echo(f"rotorrub: Newton did not converge: {s.get('message', s['status'])}", err=True)
    finish(s, run_exit_code(s["failure_kind"], s["converged"]), text=text)


def _orbit_dataset(r, solver):
    import numpy as np
    import xarray as xr

    from ..rotor.datasets import provenance_attrs

    ds = xr.Dataset(
        {"state": ("state_name", np.asarray(r.state, dtype=float)),
         "multiplier_real": ("multiplier", r.multipliers.real), "multiplier_imag": ("multiplier", r.multipliers.imag)},
        coords={"state_name": list(rotor_model(r.params).states)},
    )
    ds.attrs.update(provenance_attrs(r.params, solver))
    ds.attrs.update({"speed": r.speed, "n": r.n, "status": r.status, "residual": float(r.residual) if math.isfinite(r.residual) else -1.0,
                     "stable": int(r.stable)})
    return ds


@cli.command(name="continue")
@param_options
@click.option("--param", default="speed", show_default=True, help="The continued parameter: speed [rad/s] or a key (ks, c, mu, h, em, ...; SI).")
@click.option("--from", "start", type=float, required=True, help="First value of the parameter.")
@click.option("--to", "to", type=float, required=True, help="Value the branch is followed towards.")
@click.option("--speed", type=float, help="Shaft speed [rad/s] held while continuing another parameter.")
@click.option("--n", "n", type=int, default=1, show_default=True, help="Period of the orbit in revolutions.")
@click.option("--initial", "initial", multiple=True, metavar="STATE=VALUE", help="Start state entry (others 0), repeatable. Default: the end of a transient from rest.")
@click.option("--step", type=float, default=BRANCH_STEP, show_default=True, help="First arclength step (state / h plus share of the range); adapted up to 10x.")
@click.option("--max-points", type=int, default=BRANCH_MAX_POINTS, show_default=True, help="Most points per branch.")
@click.option("--max-period", type=int, default=BRANCH_MAX_PERIOD, show_default=True, help="Follow period doublings up to this period (1: no branch switching; deep cascades in chaotic ranges cost minutes).")
@click.option("--rtol", type=float, default=SHOOTING_RTOL, show_default=True, help="Relative tolerance of the shooting runs (atol = rtol / 100).")
@click.option("--coord", default="x1", show_default=True, help="State drawn in the branch diagram.")
@click.option("--background", type=click.Path(), help="A bifurcation store drawn under the branches (rotorrub bifurcation --store).")
@click.option("--out", type=click.Path(dir_okay=False), help="Branch diagram (stable solid, unstable dashed, bifurcations labelled).")
@click.option("--multipliers-out", type=click.Path(dir_okay=False), help="Figure of every point's multipliers in the complex plane.")
@click.option("--store", type=click.Path(), help="Zarr store of the branches (a new one, or see --overwrite).")
@click.option("--overwrite", is_flag=True, help="Replace an existing --store (only a store rotorrub wrote, holding nothing else).")
@click.option("--data", type=click.Path(dir_okay=False), help="NetCDF file of the branches.")
@click.option("--param2", help="Trace the curve of a bifurcation in (--param, KEY): a numeric key (SI).")
@click.option("--from2", type=float, help="First value of --param2 (default: its value in the parameters).")
@click.option("--to2", type=float, help="Value --param2 goes towards along the curve.")
@click.option("--bifurcation", "bif_index", type=int, default=0, show_default=True,
              help="Index in the branch's `bifurcations` of the point whose curve --param2 traces.")
@click.option("--curve-out", type=click.Path(dir_okay=False), help="Figure of the bifurcation curve in the (--param, --param2) plane.")
@click.option("--map", "map_store", type=click.Path(), help="A two-parameter map store (rotorrub design/bifurcation --param2 --store) drawn under the curve.")
@click.option("--quiet", is_flag=True, help="No progress bar.")
@json_option()
@yes_option
def continue_(preset, params_file, sets, param, start, to, speed, n, initial, step, max_points, max_period, rtol, coord,
              background, out, multipliers_out, store, overwrite, data, param2, from2, to2, bif_index, curve_out, map_store, quiet,
              as_json, yes):
    """Follow a branch of periodic orbits in speed or any parameter: multipliers, folds, period doublings, tori, grazing.

    The run is estimated before it starts (--max-points points on each
    branch of the period-doubling cascade up to --max-period): one over a
    minute is announced, one beyond a day refused (--yes runs it anyway).
    Exit 0 once complete, whatever the branches ended in (each branch's
    status and message record it).
    """
    p = model_from_options(preset, params_file, sets)  # a finite-element machine too (in speed)
    machine = not isinstance(p, Params)
    if machine and (param2 is not None or background or map_store):
        fail("--param2/--background/--map: not for a finite-element machine yet (it is continued in speed alone)")
    if machine and coord == "x1" and coord not in rotor_model(p).states:  # the default: the first rub node's x
        coord = rotor_model(p).states[rotor_model(p).disk.x]
    solver = _check_rtol(rtol)
    spec = build_spec(BranchSpec, param=param, to=to, start=start, speed=speed, n=n, step=step, max_points=max_points,
                      max_period=max_period, switch=max_period > 1, solver=solver)
    _check_params(spec, p)
    if coord not in rotor_model(p).states:
        fail(f"--coord: unknown state {coord!r}; states are {', '.join(rotor_model(p).states)}")
    if not 0 <= bif_index <= BRANCH_MAX_POINTS * 64:  # checked with or without --param2: never silently unused
        fail(f"--bifurcation: an index >= 0 into the branch's bifurcations (there are far fewer than "
             f"{BRANCH_MAX_POINTS * 64}), got {bif_index}")
    curve_spec = None
    if param2 is not None:
        curve_spec = build_spec(CurveSpec, param=param, param2=param2, to2=to2, start2=from2, speed=speed, step=step,
                                max_points=max_points, solver=solver)
        _check_params(curve_spec, p)
    elif to2 is not None or from2 is not None or curve_out or map_store:
        fail("--to2/--from2/--curve-out/--map: need --param2 KEY (the second parameter of the curve)")
    if map_store and not curve_out:
        fail("--map: draws under the curve figure; give --curve-out FILE too")
    for label, path in (("--out", out), ("--multipliers-out", multipliers_out), ("--curve-out", curve_out)):
        check_figure(label, path)
    _check_store(store, overwrite)
    check_folder("--data", data)
    bg = _open_store("--background", background) if background else None
    design_map = None
    if map_store:
        design_map = _open_store("--map", map_store)
        dims = [d for d in design_map["status"].dims if d != "direction"] if "status" in design_map else []
        if sorted(dims) != sorted([param, param2]):
            fail(f"--map: the store is a map over {' x '.join(dims) or 'nothing'}, not {param} x {param2}")
    y0 = _start_state(initial, rotor_model(p).states, p)
    if y0 is not None:
        spec = dataclasses.replace(spec, y0=tuple(y0))
    from ..rotor.budget import branch_estimate

    check_budget(branch_estimate(spec.n, spec.max_points, spec.max_period if spec.switch else spec.n, rotor_model(p).n_states,
                                 curve_spec.max_points if curve_spec is not None else 0),
                 "--max-points/--max-period/--n", yes)
    load_kernels()
    from ..rotor.datasets import write_netcdf
    from ..rotor.orbits import run_branch

    if y0 is None:
        click.echo(f"rotorrub: no --initial: starting from the end of a transient from rest at {param} = {start:g}", err=True)
    with one_line_errors():
        try:
            r = run_branch(p, spec, progress=not quiet)
        except ParameterError as exc:
            fail(as_option(exc))
    with one_line_errors():
        if out:
            r.plot(out, coordinate=coord, background=bg)
        if multipliers_out:
            import numpy as np

            from ..rotor.plots.orbits import plot_multipliers

            allm = np.concatenate([br.multipliers.ravel() for br in r.branches if br.points] or [np.zeros(0, complex)])
            plot_multipliers(allm, multipliers_out, title=f"Floquet multipliers along the branch ({param})")
    if store or data:
        ds = r.to_dataset()
        if store:
            from ..files.stores import Store, StoreError

            try:
                Store(Path(store), "branches").write_dataset(ds, overwrite=overwrite)
            except StoreError as exc:
                fail(str(exc))
        if data:
            with one_line_errors():
                write_netcdf(ds, data)
    s = r.summary()
    if curve_spec is not None:
        bifs = r.bifurcations
        if bif_index >= len(bifs):
            fail(f"--bifurcation: the branch has {len(bifs)} bifurcation(s) (indices 0..{len(bifs) - 1}); nothing to trace at {bif_index}")
        from ..rotor.orbits import run_curve

        try:
            curve = run_curve(p, bifs[bif_index], curve_spec, progress=not quiet)
        except (ParameterError, ValueError) as exc:
            fail(as_option(exc))
        s["curve"] = {"param": param, "param2": param2, "bifurcation": bif_index, **curve.summary()}
        if curve_out:
            from ..rotor.plots.orbits import plot_curve

            ax = None
            if design_map is not None:
                from ..rotor.plots.sweep import plot_map

                ax = plot_map(design_map, by_regime="regime" in design_map).axes[0]
            with one_line_errors():
                plot_curve(curve, curve_out, param=param, param2=param2, ax=ax)

    def text() -> None:
        if "curve" in s:
            c = s["curve"]
            click.echo(f"{c['kind']} curve in ({param}, {param2}): {len(c['points'])} points, status {c['status']}"
                       + (f" ({c['message']})" if c["message"] else ""))
        for br in s["branches"]:
            pts = br["points"]
            rng = f"{pts[0]['value']:.6g} .. {pts[-1]['value']:.6g}" if pts else "no points"
            click.echo(f"period-{br['n']} branch: {len(pts)} points, {param} {rng}, status {br['status']}"
                       + (f" ({br['message']})" if br["message"] else ""))
        for b in s["bifurcations"]:
            extra = f", frequency {b['frequency']:.6g} x forcing" if "frequency" in b else ""
            click.echo(f"  {b['kind']:<17} on period-{b['n']} at {param} = {b['value']:.10g}{extra}")
        for label, path in (("figure", out), ("multipliers", multipliers_out), ("curve figure", curve_out), ("store", store), ("data", data)):
            if path:
                click.echo(f"  {label}: {path}")

    finish(s, EXIT_OK, text=text)


