"""``rotorrub basins``: coexisting attractors, their basins at one speed, their fractions over speed."""

from __future__ import annotations

import math
import os
from pathlib import Path

import click

from ..rotor.specs import check_count, check_positive, default_solver
from ..rotor.specs.basins import BASIN_BATCH, BASIN_WIDTH, MAX_EPS, MAX_START, BASIN_EPS, BASIN_LYAPUNOV_PERIODS, BASIN_PERIODS, BASIN_TRANSIENT, DEFAULT_BOX, FRACTIONS_SEED, BasinsSpec, FractionsSpec
from ..rotor.params import ParameterError
from .app import announce_long, as_option, build_spec, check_budget, check_figure, cli, fail, fmt_num, parse_initial_state, load_kernels, one_line_errors, param_options, model_from_options, solver_from_options, solver_options, yes_option
from .app import EXIT_OK, check_workers_option, finish, json_option
from ..rotor.models.model import rotor_model


MAX_ATTRACTOR_ID = 1_000_000  # ids count the attractors a run found: far fewer than this
MAX_STARTS = 10_000_000  # disturbances of a basin-stability estimate (its budget is the starts')


def _number(text: str, option: str, what: str) -> float:
    try:
        v = float(text)
    except ValueError:
        fail(f"{option}: {what} {text!r} is not a number")
    if not math.isfinite(v):
        fail(f"{option}: {what} must be finite, got {text!r}")
    return v


def _parse_spans(items: tuple[str, ...], option: str, with_n: bool) -> dict[str, tuple]:
    """``KEY=LO:HI[:N]`` per item -> ``{KEY: (lo, hi[, n])}``: one-line errors naming ``option`` and the key.

    Only the text is read here; the spans' rules (known state, LO < HI, N >= 2) are the spec's.
    """
    form, example = ("KEY=LO:HI:N", "x1=-2:2:101") if with_n else ("KEY=LO:HI", "x1=-2:2")
    out: dict[str, tuple] = {}
    for item in items:
        key, sep, rest = item.partition("=")
        parts = rest.split(":")
        if not sep or len(parts) != (3 if with_n else 2):
            fail(f"{option}: expected {form}, e.g. {option} {example}, got {item!r}")
        key = key.strip()
        if key in out:
            fail(f"{option}: {key} given twice")
        span: tuple = (_number(parts[0], f"{option} {key}", "LO"), _number(parts[1], f"{option} {key}", "HI"))
        if with_n:
            try:
                span = (*span, int(parts[2]))
            except ValueError:
                fail(f"{option} {key}: N must be an integer >= 2, got {parts[2]!r}")
        out[key] = span
    return out


def parse_grid(items: tuple[str, ...]) -> dict[str, tuple[float, float, int]]:
    """``("x1=-2:2:101", ...)`` -> ``{"x1": (-2.0, 2.0, 101)}``; one-line errors naming --grid."""
    return _parse_spans(items, "--grid", with_n=True)


def parse_box(items: tuple[str, ...]) -> dict[str, tuple[float, float]]:
    """``("x1=-2:2", ...)`` -> ``{"x1": (-2.0, 2.0)}``; one-line errors naming --box."""
    return _parse_spans(items, "--box", with_n=False)


def _stable_branch(p, res) -> list[dict]:
    """The period-1 orbit the basins found first, followed by continuation over the rest of the speed range,
    as its stable orbits at each speed of ``res`` (the fractions' hook; [] when no period-1 attractor was found)."""
    from ..rotor.orbits import rotor_branch, stable_orbits_at

    speeds = [float(w) for w in res.speeds]
    start = next(((w, a.points[0]) for w, r in zip(speeds, res.results, strict=True) for a in r.attractors if a.period == 1), None)
    if start is None:
        return []
    branch = rotor_branch(p, "speed", start=start[0], to=speeds[-1], y0=start[1], switch=False)
    found = stable_orbits_at(branch, [w for w in speeds if w >= start[0]])
    if not found:
        return []
    return [{"label": "period-1 (continuation)", "speeds": [o["speed"] for o in found],
             "points": [o["state"] for o in found], "stable": [True] * len(found)}]


def _check_basins_budget(spec, n_speeds: int, n_states: int, workers: int | None, distributed: bool, yes: bool):
    """Estimate the run from its options alone (nothing allocated yet: a 1e5 x 1e5 grid is refused, not built);
    returns the estimate, announced once the starts have passed their checks."""
    from ..rotor.budget import basins_estimate

    starts = math.prod(n for _, _, n in spec.grid.values()) if getattr(spec, "grid", None) else spec.samples
    cores = workers or os.cpu_count() or 1
    estimate = basins_estimate(starts, n_speeds, spec.transient, spec.periods, spec.lyapunov_periods, n_states, cores)
    counts = "--grid/--samples/--speeds/--transient/--periods" + ("/--lyapunov-periods" if spec.lyapunov_periods else "")
    check_budget(estimate, counts, yes, time_limited=not distributed, announce=False)
    return estimate


@cli.command()
@param_options
@click.option("--speed", type=float, help="Shaft speed Omega [rad/s] (one speed: basins on --grid or --box).")
@click.option("--speeds", metavar="START:STOP:STEP", help="Speed range [rad/s]: basin fractions over speed (random starts in --box).")
@click.option("--grid", "grid", multiple=True, metavar="KEY=LO:HI:N", help="Grid axis over a state: N points from LO to HI, both included (lengths / h, derivatives d/dtau); give two for a basin image.")
@click.option("--box", "box", multiple=True, metavar="KEY=LO:HI", help="Random starts uniform over LO..HI in this state, repeatable (default with --samples: x1, y1 in -1.5:1.5; a machine: its first rub node's x, y).")
@click.option("--samples", type=int, help="Random starts in --box (per speed): the most drawn, or exactly this many with --fixed.")
@click.option("--width", type=float, help=f"Draw starts until every fraction's 95 % interval is narrower than this (full width, a share; default {BASIN_WIDTH:g}); --samples is the cap.")
@click.option("--fixed", is_flag=True, help="Draw exactly --samples starts, whatever the intervals' widths.")
@click.option("--batch", type=int, help=f"Starts per batch; the widths are looked at after each (default {BASIN_BATCH}).")
@click.option("--seed", type=int, default=FRACTIONS_SEED, show_default=True, help="Seed of the random starts.")
@click.option("--initial", "initial", multiple=True, metavar="STATE=VALUE", help="Value of a state not on the grid / in the box (default at rest, centred; a machine file's [initial]).")
@click.option("--transient", type=int, default=BASIN_TRANSIENT, show_default=True, help="Revolutions at most before a start must have settled.")
@click.option("--periods", type=int, default=BASIN_PERIODS, show_default=True, help="Revolutions sampled for a new attractor.")
@click.option("--no-early-stop", is_flag=True, help="Run every start to the maximum (the reference the early stop is checked against).")
@click.option("--eps", type=int, default=BASIN_EPS, show_default=True, help="Box size in pixels of the basin entropy (2-D grid).")
@click.option("--lyapunov-periods", type=int, default=BASIN_LYAPUNOV_PERIODS, show_default=True, help="Revolutions for the exponent of each non-periodic attractor (0: none).")
@click.option("--stability", "stability_id", type=int, help="Basin stability of this attractor id (one speed).")
@click.option("--stability-size", type=float, default=0.1, show_default=True, help="Size of the disturbances (disk positions / h and velocities).")
@click.option("--stability-samples", type=int, default=100, show_default=True, help="Number of disturbances.")
@solver_options(rtol=default_solver().rtol, atol=default_solver().atol)
@click.option("--workers", type=int, help="Worker processes (default: all cores; 1 runs here).")
@click.option("--scheduler", metavar="ADDRESS", help="Run the blocks of starts on a Dask distributed scheduler, e.g. tcp://10.0.0.5:8786.")
@click.option("--dask", "dask_mode", type=click.Choice(["local"]), help="Run on a Dask LocalCluster started here (--workers processes).")
@click.option("--out", type=click.Path(dir_okay=False), help="Figure: basin image (one speed) or stacked fractions (--speeds).")
@click.option("--store", type=click.Path(), help="Zarr store of the result (over --speeds: written speed by speed, resumable).")
@click.option("--resume", is_flag=True, help="Continue the --speeds store given (verified; computes only the speeds not stored or damaged).")
@click.option("--overwrite", is_flag=True, help="Replace an existing --store (only a store rotorrub wrote, holding nothing else).")
@json_option()
@click.option("--quiet", is_flag=True, help="No progress bar.")
@click.option("--branches", "with_branches", is_flag=True,
              help="--speeds: also follow the period-1 orbit by continuation over the range, draw its stable part on the "
                   "fractions and check each of its stable orbits against the attractors found there.")
@yes_option
def basins(preset, params_file, sets, speed, speeds, grid, box, samples, width, fixed, batch, seed, initial, transient, periods, no_early_stop, eps,
           lyapunov_periods, stability_id, stability_size, stability_samples, method, rtol, atol, rk4_steps, workers,
           scheduler, dask_mode, out,
           store, resume, overwrite, as_json, quiet, with_branches,
           yes):
    """Coexisting attractors: basins at one speed, or basin fractions over a speed range.

    One speed: `--speed W --grid x1=-2:2:101 --grid y1=-2:2:101` (basin
    image, entropy) or `--speed W --samples 500 --box x1=-2:2 --box y1=-2:2`
    (fractions with their 95 % Wilson intervals). A range: `--speeds
    700:1000:10 --samples 500 [--box ...]`, attractors matched from speed to
    speed. Random starts are drawn in batches (--batch) until every
    fraction's interval is narrower than --width, at most --samples of them
    (--fixed: exactly --samples); the summary's `sampling` says how many were
    drawn and whether the width was reached.
    Every start stops as soon as it has settled on an attractor already
    found (at most --transient + --periods revolutions). The run is
    estimated from these before it starts: one over a minute is announced,
    one beyond the machine's memory or a day of its cores refused (--yes
    runs it anyway). Exit 0 once complete, whatever single starts did (the
    summary's `failed` and `unresolved` record them).
    """
    p = model_from_options(preset, params_file, sets)  # a finite-element machine too: its states named by node
    names = rotor_model(p).states
    if (speed is None) == (speeds is None):
        fail("give either --speed W (one speed) or --speeds START:STOP:STEP (a range)")
    speed_list = None
    if speeds is not None:
        from ..sweeps.grid import parse_range

        try:
            speed_list = parse_range(speeds, "--speeds")
        except ParameterError as exc:
            fail(str(exc))
        if grid:
            fail("--grid: a basin image is for one --speed; over --speeds use --samples N with --box")
        if stability_id is not None:
            fail("--stability: needs one --speed")
    elif with_branches:
        fail("--branches: follows the period-1 orbit over a speed range; give --speeds START:STOP:STEP, not --speed")
    if grid:
        for given, option in ((width is not None, "--width"), (fixed, "--fixed"), (batch is not None, "--batch")):
            if given:
                fail(f"{option}: a --grid draws no random starts, so it would be ignored; use --samples N with --box")
    if fixed and width is not None:
        fail("--width: --fixed draws exactly --samples starts whatever the widths; give one of --width, --fixed")
    grid_spec = parse_grid(grid) if grid else None
    box_spec = parse_box(box) if box else None
    if not grid_spec:
        if samples is None:
            fail("--samples: give the number of random starts (or --grid KEY=LO:HI:N for a basin image)")
        if not box_spec:  # the disk's position: a machine's first rub station (its node's x, y)
            disk = rotor_model(p).disk
            box_spec = dict(zip((names[disk.x], names[disk.y]), DEFAULT_BOX.values(), strict=True))
    try:  # checked with or without --stability: a bad value is never silently unused
        if stability_id is not None:
            check_count("stability", stability_id, 0, high=MAX_ATTRACTOR_ID, hint=" (an attractor id of the result)")
        check_count("stability_samples", stability_samples, 1, high=MAX_STARTS)
        check_positive("stability_size", stability_size, at_most=MAX_START, unit="(disk positions / h and velocities)")
    except ParameterError as exc:
        fail(as_option(exc, {"stability_samples": "--stability-samples", "stability_size": "--stability-size",
                             "stability": "--stability"}))
    check_workers_option(workers)
    if scheduler and dask_mode:
        fail("give --scheduler or --dask local, not both")
    check_figure("--out", out)
    if resume and (speed_list is None or not store):
        fail("--resume: continues a --store of a --speeds run; give both")
    if overwrite and not store:
        fail("--overwrite needs --store (the store to replace)")
    if store:
        from ..files.stores import Store, StoreError

        try:
            Store(Path(store), "basins" if speed_list is None else "fractions").check(
                resume=resume, overwrite=overwrite, resumable=speed_list is not None)
        except StoreError as exc:
            fail(str(exc))
    solver = solver_from_options(method, rtol, atol, rk4_steps)
    drawn_width = None if fixed else (BASIN_WIDTH if width is None else width)
    drawn_batch = BASIN_BATCH if batch is None else batch
    y0 = parse_initial_state(initial, names)
    init = {k.partition("=")[0].strip(): float(y0[names.index(k.partition("=")[0].strip())]) for k in initial}
    if speed_list is None:
        spec = build_spec(BasinsSpec, speed=speed, grid=grid_spec, box=box_spec,
                          samples=0 if samples is None else samples, seed=seed, initial=init, transient=transient,
                          periods=periods, early_stop=not no_early_stop, eps=eps, lyapunov_periods=lyapunov_periods,
                          width=drawn_width, batch=drawn_batch, solver=solver)
    else:
        spec = build_spec(FractionsSpec, speeds=speed_list, box=box_spec, samples=samples, seed=seed, initial=init,
                          transient=transient, periods=periods, lyapunov_periods=lyapunov_periods, width=drawn_width,
                          batch=drawn_batch, solver=solver)
        try:  # --eps has no use over a speed range, but a bad one is refused as at one speed
            check_count("eps", eps, 1, high=MAX_EPS, hint=" pixels")
        except ParameterError as exc:
            fail(as_option(exc))
    n_speeds = 1 if speed_list is None else len(speed_list)
    estimate = _check_basins_budget(spec, n_speeds, len(names), workers, bool(scheduler or dask_mode), yes)
    from ..rotor.basins import rotor_grid, start_stream

    try:  # the starts (known states, inside the bearing wall) before the kernels load
        if speed_list is None and spec.grid:
            rotor_grid(p, spec.grid, spec.initial)
        else:
            start_stream(p, spec.box, spec.seed, spec.initial, spec.batch)
    except ParameterError as exc:
        fail(as_option(exc))
    announce_long(estimate)
    load_kernels()
    from ..rotor.basins import run_basins, run_fractions
    from ..sweeps.executors import DaskCluster, LocalPool, Serial

    with one_line_errors():
        if scheduler or dask_mode:
            executor = DaskCluster(scheduler, workers=workers)
        else:
            executor = Serial() if workers == 1 else LocalPool(workers)
    try:
        with one_line_errors(" (nothing stored)"):
            try:
                if speed_list is None:
                    res = run_basins(p, spec, executor=executor, progress=not quiet)
                else:
                    res = run_fractions(p, spec, executor=executor, progress=not quiet, store=store, resume=resume,
                                        overwrite=overwrite, say=lambda text: click.echo(text, err=True))
                summary = res.summary()
                if with_branches and speed_list is not None:
                    res.branches = _stable_branch(p, res)
                    from ..rotor.basins import compare_with_branches

                    summary["branches"] = compare_with_branches(res, res.branches)
                if stability_id is not None:
                    from ..rotor.basins import basin_stability

                    summary["stability"] = basin_stability(res, stability_id, stability_size, stability_samples, seed,
                                                           executor=executor)
            except ParameterError as exc:
                fail(as_option(exc))
    finally:
        executor.close()
    if out:
        with one_line_errors():
            res.plot(out)
    if store and speed_list is None:
        with one_line_errors():
            res.to_zarr(store, overwrite=overwrite)

    def share(c: dict) -> str:
        lo, hi = c["interval"]
        return f"{c['fraction']:.3f} [{lo:.3f}, {hi:.3f}] ({c['count']})"

    def text() -> None:
        from ..rotor.basins import category_label

        for s in summary.get("results", [summary]):
            drawn = s.get("sampling")
            how = ""
            if drawn and drawn["width"] is not None:
                how = (f", the widest interval {drawn['widest']:.3f}: width {drawn['width']:g} "
                       + ("reached" if drawn["width_reached"] else f"not reached within the cap of {drawn['cap']}"))
            click.echo(f"speed {s['speed']:g} rad/s: {len(s['attractors'])} attractor(s) from {s['starts']} starts{how} "
                       "(fraction [95 % Wilson interval] (starts))")
            for a in s["attractors"]:
                click.echo(f"  #{a['id']} {category_label(a['regime'], a['period'])}, {a['rub']} rub, whirl {a['whirl']}, "
                           f"amplitude {fmt_num(a['amplitude'])}, mle {fmt_num(a['mle'])}: fraction {share(a)}")
            un, fa = s["unresolved"], s["failed"]
            kinds = ", ".join(f"{k} {n}" for k, n in fa["kind"].items())
            click.echo(f"  unresolved {share(un)}, failed {share(fa)}" + (f": {kinds}" if kinds else ""))
            if not s["attractors"]:
                # Spelled out: a speed with no attractor is not one without chaos.
                click.echo(f"  no start settled on an attractor: {un['count']} unresolved, {fa['count']} failed")
            if s.get("entropy"):
                e = s["entropy"]
                click.echo(f"  basin entropy S_b = {e['basin']:.3f}, boundary S_bb = {e['boundary']:.3f} (eps {e['eps']} px)"
                           + ("  > ln 2: fractal boundary" if e["fractal_boundary"] else ""))
        if "stability" in summary:
            st = summary["stability"]
            click.echo(f"  basin stability of #{st['attractor']} to kicks of {st['size']:g}: {st['stability']:.3f} +- {st['uncertainty']:.3f}")
        for label, path in (("figure", out), ("store", store)):
            if path:
                click.echo(f"  {label}: {path}")

    finish(summary, EXIT_OK, text=text)


