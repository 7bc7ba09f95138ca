"""The paper's reproduction: ``calibrate`` and ``reproduce``."""

from __future__ import annotations

import json
import time
from pathlib import Path

import click

from ..files.outputs import write_text
from ..rotor.params import ParameterError
from .app import as_option, cli, fail, load_kernels, one_line_errors
from .app import check_workers_option, emit_json, json_option


CALIBRATE_OPTIONS = {"c_values": "--c", "mu_values": "--mu", "rigid_step": "--rigid-step",
                     "stator_step": "--stator-step", "top": "--top"}


def _own(folder: str, kind: str | None, signature: str | None, label: str = "--out") -> None:
    """An output folder before any computing: new, empty, or one rotorrub made for ``kind`` (None:
    any writable folder, the files written there are named by the command)."""
    from ..files.outputs import OutputError, check_writable, own_folder

    try:
        if kind is None:
            if Path(folder).exists() and not Path(folder).is_dir():
                fail(f"{label}: {folder!r} is a file; give a folder")
            if Path(folder).is_dir():
                check_writable(Path(folder) / "probe", label)
        else:
            own_folder(folder, label, kind, signature=signature)
    except OutputError as exc:
        fail(str(exc))


def _floats(text: str, option: str) -> tuple[float, ...]:
    try:
        values = tuple(float(v) for v in text.split(",") if v.strip())
    except ValueError:
        fail(f"{option} {text!r}: expected comma-separated numbers, e.g. {option} 0.05e-3,0.08e-3")
    if not values:
        fail(f"{option}: give at least one value")
    return values


@cli.command()
@click.option("--out", type=click.Path(file_okay=False), required=True, help="Folder of calibration.json (resumed when it exists; a new, empty or rotorrub-made folder).")
@click.option("--c", "c_text", metavar="LIST", help="Bearing clearances c to search [m], comma-separated (default 0.04-0.13 mm, 9 values).")
@click.option("--mu", "mu_text", metavar="LIST", help="Oil viscosities mu to search [Pa s], comma-separated (default 0.006-0.06, 7 values).")
@click.option("--top", type=int, help="Candidates of the rub stage carried to the regime stage (default 6, or all of a smaller grid).")
@click.option("--rigid-step", type=float, default=20.0, show_default=True, help="Speed step of the rigid-stator regime sweep [rad/s].")
@click.option("--stator-step", type=float, default=25.0, show_default=True, help="Speed step of the stator-dynamics regime sweep [rad/s].")
@click.option("--workers", type=int, help="Local worker processes (default: all cores).")
@click.option("--presets-dir", type=click.Path(file_okay=False), help="Write paper-rigid-calibrated.toml and paper-stator-calibrated.toml here.")
@json_option("Print the ranked candidates as one JSON object.")
def calibrate(out, c_text, mu_text, top, rigid_step, stator_step, workers, presets_dir, as_json):
    """Search the bearing clearance c and oil viscosity mu that best reproduce the paper.

    Stage 1 scores every (c, mu) by the rub onset (the paper: none up to
    226.5 rad/s, rub from 226.6); stage 2 classifies both models over the
    paper's speed ranges for the best --top and scores the regimes against
    the paper's statements. About 3 minutes with the defaults on 2 cores;
    see rotorrub.reproduce.calibrate for the objective.
    """
    check_workers_option(workers)
    from dataclasses import asdict

    from ..reproduce.calibrate import Calibration, CalibrationPlan, preset_text as calibrated_preset

    kw = {}
    if c_text is not None:
        kw["c_values"] = _floats(c_text, "--c")
    if mu_text is not None:
        kw["mu_values"] = _floats(mu_text, "--mu")
    if top is None:  # the default carries six, or every candidate of a smaller grid
        top = min(CalibrationPlan.top, len(kw.get("c_values", CalibrationPlan.c_values)) * len(kw.get("mu_values", CalibrationPlan.mu_values)))
    try:
        plan = CalibrationPlan(top=top, rigid_step=rigid_step, stator_step=stator_step, **kw)
    except ParameterError as exc:
        fail(as_option(exc, CALIBRATE_OPTIONS))
    from ..sweeps import LocalPool

    try:
        pool = LocalPool(workers)
    except ParameterError as exc:
        fail(as_option(exc, {"workers": "--workers"}))
    _own(out, "calibration", "calibration.json")
    if presets_dir:
        _own(presets_dir, None, None, label="--presets-dir")
        from ..files.outputs import OutputError, check_writable

        for base in ("paper-rigid", "paper-stator"):  # a file of the user's under a preset's name stays theirs
            if not Path(presets_dir).is_dir():
                break
            try:
                check_writable(Path(presets_dir) / f"{base}-calibrated.toml", "--presets-dir")
            except OutputError as exc:
                fail(str(exc))
    load_kernels()
    try:
        with one_line_errors(f"; the finished candidates are in {str(Path(out) / 'calibration.json')!r}: "
                              "rerun the same command to continue"):
            ranked = Calibration(plan, out, executor=pool, say=lambda t: click.echo(t, err=True)).run()
    finally:
        pool.close()
    best = ranked[0]
    from ..rotor.plots import plot_calibration

    plot_calibration(json.loads((Path(out) / "calibration.json").read_text()), Path(out) / "calibration.png")
    if presets_dir:
        folder = Path(presets_dir)
        folder.mkdir(parents=True, exist_ok=True)
        for base in ("paper-rigid", "paper-stator"):
            write_text(folder / f"{base}-calibrated.toml", calibrated_preset(base, best, "Same bearing for both models."))
    if as_json:
        emit_json({"best": asdict(best), "ranked": [asdict(c) for c in ranked]})
        return
    for c in ranked:
        click.echo(f"c {c.c * 1e3:.3g} mm  mu {c.mu:.3g} Pa s  J {c.objective:.3f}  rub mismatch {c.rub_mismatch:.2f}  "
                   f"A_rigid {c.rigid_agreement:.2f}  A_stator {c.stator_agreement:.2f}")
    click.echo(f"best: c = {best.c:.6g} m, mu = {best.mu:.6g} Pa s (results in {Path(out) / 'calibration.json'})")


@cli.command()
@click.option("--out", type=click.Path(file_okay=False), required=True, help="Report folder (figures, REPORT.md, index.html, data/): new, empty, or one rotorrub made.")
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
    check_workers_option(workers)
    from ..reproduce.plan import make_plan

    try:
        plan = make_plan(quick, rigid_preset, stator_preset)  # each preset checked against its role
    except ParameterError as exc:
        fail(as_option(exc, {"rigid_preset": "--rigid-preset", "stator_preset": "--stator-preset"}))
    _own(out, "report", "findings.json")
    with one_line_errors(f"; the finished sweeps are in {str(Path(out) / 'data')!r}: rerun the same command to continue"):
        load_kernels()
        from ..reproduce.run import Reproduction

        start = time.perf_counter()
        run = Reproduction(plan, out, workers=workers, say=lambda t: click.echo(t, err=True), progress=not quiet)
        run.run()
    click.echo(f"report: {Path(out) / 'REPORT.md'} and {Path(out) / 'index.html'} "
               f"({len(run.findings['figures'])} figures) in {(time.perf_counter() - start) / 60:.1f} min")
