"""Basins of attraction (rotorrub.dynamics.basins, rotorrub.rotor.basins, ``rotorrub basins``). (on the rotor)"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numba as nb
import numpy as np
import pytest
from shared_checks import same_assignment
from commandline import CHECK_BEFORE_COMPILING

from rotorrub.dynamics.basins import (
    FAILED,
    UNRESOLVED,
    MapperSettings,
    assign,
    grid_starts,
)
from rotorrub.dynamics.integrate import Dopri5
from rotorrub.dynamics.system import RHS_SIG, System
from rotorrub.rotor.models.model import rotor_model

SOLVER = Dopri5(rtol=1e-9, atol=1e-11)



@nb.njit(RHS_SIG, cache=True)
def double_well_rhs(t, y, p, out):
    """x'' + delta x' - x + x^3 = 0; p = (delta,)."""
    out[0] = y[1]
    out[1] = -p[0] * y[1] + y[0] - y[0] ** 3



def double_well(delta: float = 0.25) -> System:
    # Autonomous: the "period" is only the sampling interval of the map.
    return System(rhs=double_well_rhs, jac=None, p=np.array([delta]), state_names=("x", "v"), period=2 * math.pi)






def test_parallel_blocks_find_the_same_attractors():
    """Blocks handed to worker processes see only what had been found when handed out: same result."""
    from rotorrub.sweeps.executors import LocalPool

    g = np.linspace(-2.0, 2.0, 6)
    starts, _ = grid_starts(np.zeros(2), [(0, g), (1, g)])
    serial = assign(double_well, SOLVER, starts)
    pool = LocalPool(2)
    try:
        par = assign(double_well, SOLVER, starts, executor=pool, block_size=6)
    finally:
        pool.close()
    assert same_assignment(serial, par)


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rotorrub", *args], capture_output=True, text=True, timeout=300)



def _every_start_counted(out: dict) -> None:
    """The JSON contract of one speed: each category a share with its count and 95 % Wilson interval,
    all shares summing to 1 and all counts to the starts."""
    from rotorrub.dynamics.basins import wilson_interval

    shares = [*out["attractors"], out["unresolved"], out["failed"]]
    assert all({"regime", "period", "fraction"} <= set(a) for a in out["attractors"])
    assert sum(c["fraction"] for c in shares) == pytest.approx(1.0)
    assert sum(c["count"] for c in shares) == out["starts"]
    for c in shares:
        assert c["interval"] == pytest.approx(list(wilson_interval(c["count"], out["starts"])))
        assert c["interval"][0] <= c["fraction"] <= c["interval"][1]
    assert sum(out["failed"]["status"].values()) == sum(out["failed"]["kind"].values()) == out["failed"]["count"]



def test_rotor_coexistence_at_800_as_reported(tmp_path):
    """The issue's observation (each start classified separately): on a 5 x 5 grid of x1, y1 in
    [-1.5, 1.5] h at 800 rad/s (mu = 0.015), 8 starts reach a period-1 full-rub orbit, 17 a chaotic
    partial-rub motion. The CLI contract on top: one JSON object, fractions summing to one."""
    fig, store = tmp_path / "b.png", tmp_path / "b.zarr"
    res = run_cli("basins", "--preset", "paper-rigid", "--set", "mu=0.015", "--speed", "800", "--grid", "x1=-1.5:1.5:5",
                  "--grid", "y1=-1.5:1.5:5", "--workers", "1", "--quiet", "--out", str(fig), "--store", str(store), "--json")
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert {"attractors", "unresolved", "failed", "entropy"} <= set(out)
    by_regime = {(a["regime"], a["period"], a["rub"]): a for a in out["attractors"]}
    assert set(by_regime) == {("period-n", 1, "full"), ("chaotic", None, "partial")}
    assert round(by_regime[("period-n", 1, "full")]["fraction"] * 25) == 8
    assert round(by_regime[("chaotic", None, "partial")]["fraction"] * 25) == 17
    assert by_regime[("chaotic", None, "partial")]["mle"] > 0
    keys = {"id", "regime", "period", "mle", "rub", "whirl", "poincare", "fraction", "uncertainty"}
    assert all(keys <= set(a) for a in out["attractors"])
    _every_start_counted(out)
    assert fig.stat().st_size > 0
    import xarray as xr

    ds = xr.open_zarr(store)
    assert ds["label"].shape == (5, 5) and json.loads(ds.attrs["summary_json"]) == out



@pytest.mark.parametrize("args, needle", [
    (["--grid", "z1=-1:1:5", "--grid", "y1=-1:1:5"], "--grid: unknown state 'z1'"),
    (["--grid", "x1=1:-1:5", "--grid", "y1=-1:1:5"], "LO must be < HI"),
    (["--grid", "x1=-1:1:1", "--grid", "y1=-1:1:5"], "N must be >= 2"),
    (["--samples", "0"], "--samples: must be >= 1"),
    (["--samples", "5", "--box", "x1=2:1"], "--box x1: LO must be < HI"),
    (["--grid", "x2=-0.9:0.9:5", "--grid", "y2=-0.9:0.9:5"], "bearing wall"),
    (["--samples", "5", "--box", "x2=-1.5:1.5"], "bearing wall"),
])
def test_bad_input_is_one_line_exit_2(args, needle):
    res = run_cli("basins", "--preset", "paper-rigid", "--speed", "800", *args)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], res.stderr
    assert "Traceback" not in res.stderr



def test_rotor_fractions_over_speed_resume_recomputes_only_missing_speeds(tmp_path):
    """A run interrupted during its second speed resumes from the stored first one to the result of
    an uninterrupted run; other settings are refused, naming them."""
    from rotorrub.rotor.basins import rotor_fractions
    from rotorrub.rotor.params import ParameterError, load_params

    p = load_params("paper-rigid", {"mu": 0.015})
    kw = dict(box={"x1": (-1.5, 1.5), "y1": (-1.5, 1.5)}, samples=6, seed=4, lyapunov_periods=0)
    whole = rotor_fractions(p, [780.0, 800.0], store=tmp_path / "whole.zarr", **kw)
    assert [r.labels.size for r in whole.results] == [6, 6]
    ids = [{a["id"] for a in r["attractors"]} for r in whole.summary()["results"]]
    assert ids[0] & ids[1]  # the same attractor keeps its id from one speed to the next
    def stop_in_second_speed(done, total):
        assert total == 12  # 6 starts at each of 2 speeds
        if done > 6:
            raise KeyboardInterrupt

    store = tmp_path / "cut.zarr"
    with pytest.raises(KeyboardInterrupt):
        rotor_fractions(p, [780.0, 800.0], store=store, progress=stop_in_second_speed, **kw)
    resumed = []
    again = rotor_fractions(p, [780.0, 800.0], store=store, resume=True, progress=lambda d, n: resumed.append((d, n)), **kw)
    assert resumed[-1] == (12, 12) and min(d for d, _ in resumed) > 6  # only the second speed's starts were followed again
    assert again.summary() == whole.summary()
    with pytest.raises(ParameterError, match="samples"):
        rotor_fractions(p, [780.0, 800.0], store=store, resume=True, **{**kw, "samples": 7})
    # The hook for the continuation's stable orbits: a point on a found orbit is that attractor; a
    # "stable orbit" far from everything found is reported as below the sampling's resolution.
    from rotorrub.rotor.basins import compare_with_branches

    orbit = next(a for a in whole.results[0].attractors if a.period == 1)
    far = np.full(8, 0.0)
    far[0] = 10.0
    rows = compare_with_branches(whole, [
        {"label": "P1", "speeds": [780.0], "points": [orbit.points[0]], "stable": [True]},
        {"label": "ghost", "speeds": [780.0, 800.0], "points": [far, far], "stable": [True, False]},
    ])
    assert [(r["branch"], r["attractor"]) for r in rows] == [("P1", orbit.id), ("ghost", None)]
    assert rows[1]["verdict"].startswith("below resolution")



def test_cli_fractions_over_speed_json_contract(tmp_path):
    fig = tmp_path / "f.png"
    res = run_cli("basins", "--preset", "paper-rigid", "--set", "mu=0.015", "--speeds", "790:800:10", "--samples", "4",
                  "--lyapunov-periods", "0", "--workers", "1", "--quiet", "--out", str(fig), "--json")
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert set(out) == {"speeds", "results"} and out["speeds"] == [790.0, 800.0]
    for speed, r in zip(out["speeds"], out["results"], strict=True):
        assert r["speed"] == speed and r["starts"] == 4 and r["entropy"] is None
        _every_start_counted(r)
    assert fig.stat().st_size > 0



def test_fractions_over_speed_agree_with_the_continued_stable_orbit(capfd):
    """--branches: the period-1 orbit the basins find first, followed by continuation, is one of the attractors found
    at every later speed (the issue's two analyses must agree: every stable orbit is an attractor there, or below the
    sampling's resolution)."""
    from rotorrub.cli.main import main

    code = main(["basins", "--preset", "paper-rigid", "--set", "mu=0.015", "--speeds", "780:800:10", "--samples", "12",
                 "--branches", "--json", "--quiet", "--lyapunov-periods", "0", "--workers", "1"])
    out, _ = capfd.readouterr()
    assert code == 0
    doc = json.loads(out)
    periodic = {r["speed"]: {a["id"] for a in r["attractors"] if a["regime"] == "period-n" and a["period"] == 1}
                for r in doc["results"]}
    assert doc["branches"], "the period-1 attractor of the issue's case must be followed"
    for check in doc["branches"]:
        assert check["verdict"] == "attractor" and check["attractor"] in periodic[check["speed"]]



def test_basins_budget_counts_every_start_and_speed_before_anything_is_allocated():
    """The estimate is made from the options: a 3000 x 3000 grid or 2.4e6 speeds exceed a day of 2 cores,
    a 1e5 x 1e5 grid or a 1e9-revolution transient exceed the memory; a 101 x 101 grid is announced, not refused."""
    from rotorrub.rotor.budget import DAY_S, LONG_S, basins_estimate, refusal

    image = basins_estimate(3000 * 3000, 1, 500, 100, 300, 8, 2)
    assert image.points == 9_000_000 and image.seconds > DAY_S
    assert basins_estimate(100, 2_400_001, 500, 100, 300, 8, 2).seconds > DAY_S
    assert basins_estimate(10**10, 1, 500, 100, 300, 8, 2).memory_bytes > 1e11
    assert basins_estimate(10, 1, 10**9, 100, 300, 8, 2).memory_bytes > 1e11  # each worker holds a start's samples
    small = basins_estimate(101 * 101, 1, 500, 100, 300, 8, 2)
    assert small.seconds > LONG_S and refusal(small, "--grid") is None
    # More cores: shorter, never longer; more starts or revolutions: longer.
    assert basins_estimate(1000, 1, 500, 100, 300, 8, 8).seconds < basins_estimate(1000, 1, 500, 100, 300, 8, 2).seconds
    assert basins_estimate(1000, 1, 1000, 100, 300, 8, 2).revolutions > basins_estimate(1000, 1, 500, 100, 300, 8, 2).revolutions



def test_basins_big_runs_are_refused_in_one_line_unless_yes(capfd, monkeypatch):
    """Refused without --yes (exit 2, one line naming the options), and with --yes let through to the run
    (stopped here by a stand-in that raises, so nothing is computed)."""
    from rotorrub.cli.main import main

    argv = ["basins", "--speed", "800", "--grid", "x1=-2:2:3000", "--grid", "y1=-2:2:3000"]
    assert main(argv) == 2
    err = capfd.readouterr().err
    assert err.count("\n") == 1 and "--grid/--samples/--speeds/--transient/--periods/--lyapunov-periods: this run needs" in err
    import rotorrub.rotor.basins as rb
    from rotorrub.rotor.params import ParameterError

    def stop(*args, **kwargs):
        raise ParameterError("grid: stopped by the test")

    monkeypatch.setattr(rb, "rotor_grid", stop)
    assert main([*argv, "--yes"]) == 2
    err = capfd.readouterr().err
    assert "stopped by the test" in err and "this run needs" not in err



def test_basins_library_refuses_a_dict_and_a_third_grid_axis():
    from rotorrub.rotor.basins import rotor_basins, rotor_fractions, run_basins
    from rotorrub.rotor.params import ParameterError, load_params
    from rotorrub.rotor.specs.basins import BasinsSpec

    p = load_params("paper-rigid")
    with pytest.raises(TypeError, match="rotor_basins: params must be a rotorrub Params, got a dict"):
        rotor_basins(p.to_dict(), 800.0, samples=2, box={"x1": (-1, 1)})
    with pytest.raises(TypeError, match="run_basins: params must be a rotorrub Params"):
        run_basins(p.to_dict(), BasinsSpec(speed=800.0, samples=2, box={"x1": (-1, 1)}))
    with pytest.raises(TypeError, match="rotor_fractions: params must be a rotorrub Params"):
        rotor_fractions(p.to_dict(), [700.0, 800.0], box={"x1": (-1, 1)}, samples=2)
    with pytest.raises(ParameterError, match="grid: a basin image has one or two axes, got 3"):
        BasinsSpec(speed=800.0, grid={"x1": (-1, 1, 3), "y1": (-1, 1, 3), "dx1": (-1, 1, 3)})
    with pytest.raises(ParameterError, match="speed: '800' is not a number"):
        rotor_basins(p, "800", samples=2, box={"x1": (-1, 1)})
    with pytest.raises(ParameterError, match="speeds: 1e\\+300 rad/s is beyond any rotor"):
        rotor_fractions(p, np.array([700.0, 1e300]), box={"x1": (-1, 1)}, samples=2)



def _nothing_settled(params, spec, **_):
    """A speed's result where no start settled: 3 unresolved, 1 bearing failure (no integration run)."""
    from rotorrub.dynamics.basins import Assignment
    from rotorrub.rotor.basins import BasinsResult, rotor_box

    starts = rotor_box(params, {"x1": (-1.5, 1.5)}, 4, 0, None)
    res = Assignment(labels=np.array([UNRESOLVED, UNRESOLVED, FAILED, UNRESOLVED]),
                     status=np.array(["ok", "ok", "bearing-failure", "ok"], dtype=object), periods=np.full(4, 600))
    return BasinsResult(params=params, speed=spec.speed, starts=starts, assignment=res, descriptions=[],
                        settings=MapperSettings(), solver=SOLVER)



def test_a_speed_where_no_start_settled_says_so_in_the_json_the_text_and_the_report(capfd, monkeypatch):
    import rotorrub.rotor.basins as rb
    from rotorrub.cli.main import main
    from rotorrub.reproduce.report import _claim_cell

    monkeypatch.setattr(rb, "run_basins", _nothing_settled)
    args = ["basins", "--preset", "paper-rigid-calibrated", "--speed", "2170", "--samples", "4", "--quiet", "--workers", "1"]
    assert main([*args, "--json"]) == 0
    out = json.loads(capfd.readouterr().out)
    _every_start_counted(out)
    assert out["attractors"] == [] and out["unresolved"]["count"] == 3
    assert out["failed"]["status"] == {"bearing-failure": 1} and out["failed"]["kind"] == {"physical": 1}
    assert main(args) == 0
    text = capfd.readouterr().out
    assert "no start settled on an attractor: 3 unresolved, 1 failed" in text
    assert "failed 0.250 [0.046, 0.699] (1): physical 1" in text
    cats = [{"category": "unresolved", **out["unresolved"]}, {"category": "failed", **out["failed"]}]
    cell = _claim_cell({"chaotic_fraction": 0.0, "uncertainty": 0.0, "chaotic_interval": [0.0, 0.49], "attractors": 0,
                        "categories": cats})
    assert cell == "no start settled: unresolved 0.75 [0.30, 0.95]; failed 0.25 [0.05, 0.70] (physical 1) (0)"
    assert "0.00 +- 0.00" not in cell



def test_report_cells_give_every_category_with_its_interval():
    from rotorrub.reproduce.report import _claim_cell

    def share(cat, count, n=20, **extra):
        from rotorrub.dynamics.basins import wilson_interval

        return {"category": cat, "fraction": count / n, "interval": list(wilson_interval(count, n)), "count": count, **extra}

    cats = [share("period-3", 12), share("quasi-periodic", 6), share("unresolved", 2), share("failed", 0, kind={})]
    cell = _claim_cell({"chaotic_fraction": 0.0, "uncertainty": 0.0, "chaotic_interval": [0.0, 0.16], "attractors": 2,
                        "categories": cats})
    assert cell == ("chaotic 0.00 [0.00, 0.16]; period-3 0.60 [0.39, 0.78]; quasi-periodic 0.30 [0.15, 0.52]; "
                    "unresolved 0.10 [0.03, 0.30] (2)")
    # A findings file of the previous format still renders.
    assert _claim_cell({"chaotic_fraction": 0.5, "uncertainty": 0.1, "attractors": 1}) == "0.50 +- 0.10 (1)"



def test_a_store_written_before_tori_were_flagged_still_opens(tmp_path):
    """A speed group without ``attractor_quasi_periodic`` (the earlier format) reads back, its clouds not tori;
    one with it keeps the flag."""
    import xarray as xr

    from rotorrub.dynamics.basins import Assignment, Attractor
    from rotorrub.rotor.basins import BasinsResult, _read_step, rotor_box
    from rotorrub.rotor.params import load_params

    params = load_params("paper-rigid-calibrated")
    starts = rotor_box(params, {"x1": (-1.5, 1.5)}, 2, 0, None)
    torus = Attractor(np.random.default_rng(0).normal(size=(50, rotor_model(params).n_states)), 0, 0.02, 0.1, 1, True)
    desc = {"id": 1, "regime": "quasi-periodic", "period": None, "mle": 0.0, "rub": "partial", "whirl": "forward",
            "amplitude": 1.0}
    res = Assignment(labels=np.array([1, 1]), status=np.array(["ok", "ok"], dtype=object), periods=np.full(2, 60),
                     attractors=[torus])
    r = BasinsResult(params=params, speed=2170.0, starts=starts, assignment=res, descriptions=[desc],
                     settings=MapperSettings(scale=0.1), solver=SOLVER)
    from rotorrub.files.stores import quiet_zarr

    ds = r.to_dataset()
    with quiet_zarr():
        for index, data in enumerate((ds, ds.drop_vars("attractor_quasi_periodic"))):
            data.to_zarr(tmp_path / "f.zarr", group=f"speed_{index:04d}", mode="w", consolidated=False)
    new, old = (_read_step(str(tmp_path / "f.zarr"), i, params, r.settings, SOLVER, 0, None) for i in (0, 1))
    assert new.attractors[0].quasi_periodic and not old.attractors[0].quasi_periodic
    np.testing.assert_allclose(old.attractors[0].points, torus.points)
    assert old.summary()["attractors"][0]["regime"] == "quasi-periodic"  # the description is stored as it was
    assert xr.open_zarr(tmp_path / "f.zarr", group="speed_0001", consolidated=False)["label"].size == 2


@pytest.mark.parametrize("args", [
    ["basins", "--speed", "800", "--grid", "z1=-1:1:5", "--grid", "y1=-1:1:5"],
    ["basins", "--speed", "800", "--grid", "x2=-0.9:0.9:5", "--grid", "y2=-0.9:0.9:5"],
])
def test_basins_options_are_checked_before_the_kernels_load(args):
    res = subprocess.run([sys.executable, "-c", CHECK_BEFORE_COMPILING, *args], capture_output=True, text=True, timeout=120)
    assert res.stdout.strip() == "2 []", (res.stdout, res.stderr)


