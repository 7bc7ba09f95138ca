"""The command line: JSON contract, files written, one-line errors with exit code 2."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest
import xarray as xr
from commandline import CHECK_BEFORE_COMPILING, own_lines

import rotorrub


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rotorrub", *args], capture_output=True, text=True, timeout=300)


def test_simulate_json_contract_and_files(tmp_path):
    fig, nc = tmp_path / "fig.png", tmp_path / "run.nc"
    res = run_cli("simulate", "--preset", "paper-rigid", "--speed", "255", "--transient", "30", "--periods", "4",
                  "--out", str(fig), "--data", str(nc), "--json")
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)  # exactly one JSON object (json.loads rejects trailing text)
    assert out["speed"] == 255.0 and out["stator"] == "rigid" and out["status"] == "ok"
    assert out["states"] == ["x1", "dx1", "y1", "dy1", "x2", "dx2", "y2", "dy2"]
    assert len(out["poincare"]) == 4 and all(len(v) == 8 for v in out["poincare"])
    for key in ("rub_fraction", "max_relative_radius", "max_contact_force", "min_film_thickness"):
        assert isinstance(out[key], float) and math.isfinite(out[key])
    assert 0.0 <= out["rub_fraction"] <= 1.0
    # Contact force is the rub law at the deepest penetration (docs/model.md section 3).
    p = rotorrub.load_params("paper-rigid")
    expected_force = p.ks1 * p.h * (out["max_relative_radius"] - 1) * math.hypot(1.0, p.f)
    assert out["max_contact_force"] == pytest.approx(expected_force, rel=1e-12)
    # The API gives the same Poincare points as the CLI (same defaults, same machine): equal to the
    # last bits once the kernels are cached; when this CLI run is the one that compiled them, its code
    # may round differently (README, Numerics: measured 2.6e-10 here), hence 1e-8, far below rtol.
    r = rotorrub.simulate(p, 255.0, transient=30, periods=4)
    np.testing.assert_allclose(np.array(out["poincare"]), r.poincare, rtol=0, atol=1e-8)
    assert fig.stat().st_size > 10_000 and fig.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    ds = xr.open_dataset(nc)
    assert ds["poincare"].shape == (4, 8) and list(ds["state"].values) == out["states"]
    assert json.loads(ds.attrs["parameters_json"])["m1"] == 32.0 and ds.attrs["rotorrub_version"] == rotorrub.__version__
    ds.close()


def test_dynamic_stator_states_and_bearing_failure_is_reported():
    res = run_cli("simulate", "--preset", "paper-stator", "--speed", "100", "--set", "mu=1e-8", "--transient", "5",
                  "--periods", "2", "--json")
    assert res.returncode == 3, res.stderr  # a physical failure at rtol 1e-7 (see test_honesty)
    out = json.loads(res.stdout)
    assert out["states"][-4:] == ["xs", "dxs", "ys", "dys"] and out["stator"] == "dynamic"
    # An oil film a billionth of the preset's cannot carry the journal: it falls onto the bearing wall.
    assert out["status"] == "bearing-failure"
    assert out["failed_at"] > 0 and "eccentricity" in out["message"]
    assert len(out["poincare"]) < 2


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--speed", "0"], "--speed: must be a finite number > 0 rad/s"),
        (["--speed", "-5"], "--speed: must be a finite number > 0 rad/s"),
        (["--speed", "abc"], "Invalid value for '--speed'"),
        # The field is named in full with its meaning and unit, not just a letter somewhere in the line.
        (["--speed", "300", "--set", "m1=-1"], "--set m1: must be > 0 (disk mass [kg]), got -1.0"),
        (["--speed", "300", "--set", "h=0"], "--set h: must be > 0 (radial rub clearance between disk and stator [m]), got 0.0"),
        (["--speed", "300", "--set", "c=0"], "--set c: must be > 0 (journal bearing radial clearance [m]), got 0.0"),
        (["--speed", "300", "--set", "c2=-3"], "--set c2: must be >= 0 (journal viscous damping [N s/m]), got -3.0"),
        (["--speed", "300", "--set", "f=-0.2"], "--set f: must be >= 0 (Coulomb friction coefficient disk-stator [-]), got -0.2"),
        (["--speed", "300", "--set", "k=soft"], "--set k: 'soft' is not a number; give an SI float"),
        (["--speed", "300", "--set", "foo=1"], "unknown parameter 'foo'; known keys: m1, m2"),
        (["--speed", "300", "--set", "ks"], "--set 'ks': expected KEY=VALUE"),
        (["--speed", "300", "--preset", "nope"], "--preset: unknown preset 'nope'; available presets: paper-rigid"),
        (["--speed", "300", "--params", "/no/such/file.toml"], "parameter file '/no/such/file.toml' not found"),
        (["--speed", "300", "--periods", "0"], "--periods: must be an integer >= 1"),
        (["--speed", "300", "--coord", "zz"], "--coord: unknown state 'zz'"),
        (["--speed", "inf"], "--speed: must be a finite number > 0 rad/s"),
        (["--speed", "300", "--out", "fig.xyz"], "cannot write a .xyz figure"),
        (["--speed", "300", "--params", "/"], "is a folder"),
    ],
)
def test_bad_input_is_one_line_exit_2(args, needle):
    res = run_cli("simulate", *args)
    assert res.returncode == 2, (res.returncode, res.stderr)
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in res.stderr, res.stderr
    assert res.stdout == ""




@pytest.mark.parametrize(
    "args",
    [
        ["simulate", "--speed", "300", "--rtol", "-1"],
        ["simulate", "--speed", "300", "--rk4-steps", "0", "--method", "rk4"],
        ["simulate", "--speed", "300", "--coord", "zz"],
        ["simulate", "--speed", "300", "--initial", "zz=1"],
        ["simulate", "--speed", "300", "--initial", "x2=5"],
        ["simulate", "--speed", "300", "--set", "ks=1"],
        ["simulate", "--speed", "300", "--out", "figure"],
        ["reproduce", "--out", "rep", "--rigid-preset", "paper-stator"],
        ["bifurcation", "--speeds", "300:310:5", "--atol", "0", "--out", "x.png"],
        ["lyapunov", "--speed", "361", "--rtol", "0"],
    ],
)
def test_options_are_checked_before_the_kernels_load(args):
    """A bad option fails at once, not after the compiler ran (tens of seconds on a fresh install).

    Checked by what the run imported: none of the modules whose import compiles or loads kernels.
    """
    res = subprocess.run([sys.executable, "-c", CHECK_BEFORE_COMPILING, *args], capture_output=True, text=True,
                         timeout=120)
    assert res.stdout.strip() == "2 []", (res.stdout, res.stderr)
    assert len(own_lines(res.stderr)) == 1 and "Traceback" not in res.stderr, res.stderr


def test_malformed_toml_is_one_line(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("m1 = = 3\n")
    res = run_cli("simulate", "--params", str(bad), "--speed", "300")
    assert res.returncode == 2 and "malformed TOML" in res.stderr and len(own_lines(res.stderr)) == 1


def test_parameter_file_that_is_not_utf8_is_one_line(tmp_path):
    bad = tmp_path / "latin1.toml"
    bad.write_bytes("# viscosity in \u00b5Pa s\nm1 = 32.0\n".encode("latin-1"))
    res = run_cli("simulate", "--params", str(bad), "--speed", "300")
    assert res.returncode == 2 and "not UTF-8" in res.stderr and len(own_lines(res.stderr)) == 1


@pytest.mark.parametrize(
    "args, needle",
    [
        (["calibrate", "--out", "cal", "--workers", "0"], "--workers"),
        (["calibrate", "--out", "cal", "--top", "0"], "--top"),
        (["design", "--speeds", "700:800:100", "--values", "1e6:1e10"], "--num N"),
        (["lyapunov", "--speed", "361", "--rtol", "-1"], "--rtol"),
        (["lyapunov", "--speed", "361", "--out", "x.xyz"], "cannot write"),
    ],
)
def test_other_commands_bad_input_is_one_line_exit_2(args, needle, tmp_path):
    res = subprocess.run([sys.executable, "-m", "rotorrub", *args], capture_output=True, text=True, timeout=300,
                         cwd=tmp_path)
    assert res.returncode == 2, (res.returncode, res.stderr)
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and "Traceback" not in res.stderr, res.stderr


def test_presets_and_show_preset():
    res = run_cli("presets")
    assert res.returncode == 0 and "paper-rigid" in res.stdout and "paper-stator" in res.stdout
    res = run_cli("show-preset", "paper-stator")
    assert res.returncode == 0 and 'stator = "dynamic"' in res.stdout
    res = run_cli("show-preset", "nope")
    assert res.returncode == 2 and "unknown preset" in res.stderr


def test_bifurcation_resume_on_a_classified_store_says_what_to_do(tmp_path, capfd):
    """`classify` extends a store with exponents; `bifurcation --resume` there is refused in one clear line,
    naming the command that continues it, and that command does continue it (same records). In-process."""
    from rotorrub.cli.main import main

    store = str(tmp_path / "cls.zarr")
    common = ["--speeds", "300:310:10", "--transient", "20", "--periods", "20", "--workers", "1", "--quiet", "--store", store]
    assert main(["classify", *common, "--lyapunov-periods", "20", "--json"]) == 0
    first = json.loads(capfd.readouterr().out)
    assert main(["bifurcation", *common, "--resume"]) == 2
    out, err = capfd.readouterr()
    lines = err.strip().splitlines()
    assert out == "" and len(lines) == 1, err
    assert "was extended by classify" in lines[0] and "rotorrub classify" in lines[0], err
    assert "this run 0" not in lines[0]
    assert main(["classify", *common, "--lyapunov-periods", "20", "--json"]) == 0
    assert json.loads(capfd.readouterr().out) == first


def _local_links(markdown: str) -> list[str]:
    import re

    return [t for t in re.findall(r"\]\(([^)\s]+)\)", markdown) if "://" not in t and not t.startswith("#")]


def test_report_links_only_files_it_has(tmp_path):
    """A report folder without calibration/ (what `reproduce --quick` writes): every relative link of
    REPORT.md resolves. Re-rendered from the committed full run's findings; with the calibration folder
    beside it, the link to its calibration.json is there."""
    import shutil
    from pathlib import Path

    from rotorrub.reproduce.report import write_report

    source = Path(__file__).resolve().parents[2] / "docs" / "reproduction"
    folder = tmp_path / "report"
    shutil.copytree(source, folder, ignore=shutil.ignore_patterns("calibration", "REPORT.md", "index.html"))
    findings = json.loads((folder / "findings.json").read_text())
    md, _ = write_report(folder, findings)
    links = _local_links(md.read_text())
    assert links and all((folder / t).exists() for t in links), [t for t in links if not (folder / t).exists()]
    assert "calibration/calibration.json" not in links
    shutil.copytree(source / "calibration", folder / "calibration")
    md, _ = write_report(folder, findings)
    links = _local_links(md.read_text())
    assert "calibration/calibration.json" in links and all((folder / t).exists() for t in links)
