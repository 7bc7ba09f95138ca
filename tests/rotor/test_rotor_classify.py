"""Motion classification: period detection, the 0-1 test, the rules, rub type and whirl. (on the rotor)"""

from __future__ import annotations

import json
import re
import subprocess
import sys

import numpy as np
import pytest

from rotorrub.dynamics.integrate import Auto
from rotorrub.rotor.params import load_params
from rotorrub.rotor.simulation import simulate
from rotorrub.sweeps import Serial, sweep
from rotorrub.sweeps.regimes import regime_records, regime_table


def test_jeffcott_whirls_forward_once_per_revolution_without_rub():
    p = load_params("paper-rigid", bearing="rigid", h=0.01)
    r = simulate(p, 500.0, transient=300, periods=20, samples_per_period=32, solver=Auto(rtol=1e-9, atol=1e-12))
    assert r.winding == pytest.approx(1.0, abs=1e-3)
    assert r.whirl == "forward" and r.rub_type == "none"



def test_rub_types_of_the_preset():
    p = load_params("paper-rigid")
    assert simulate(p, 500.0, transient=100, periods=20, samples_per_period=32).rub_type == "full"
    assert simulate(p, 300.0, transient=100, periods=20, samples_per_period=32).rub_type == "partial"



def test_sweep_classifies_and_tabulates():
    p = load_params("paper-rigid")
    ds = sweep(p, "speed", [300.0, 310.0, 880.0], transient=100, periods=40, lyapunov_periods=100, executor=Serial())
    recs = regime_records(ds)
    assert [r["regime"] for r in recs[:2]] == ["period-n", "period-n"] and recs[0]["period"] == 1
    assert recs[0]["mle"] is None  # periodic points need no exponent
    # 880 rad/s lies in the preset's chaotic band (730-990 rad/s, README): a positive exponent, well clear of
    # its uncertainty (0.40 +- 0.05 per revolution here; 0.30 +- 0.03 from 300 + 300 revolutions)
    assert recs[2]["regime"] == "chaotic" and recs[2]["mle"] > 3 * recs[2]["uncertainty"]
    table = regime_table(recs)
    assert table[0].startswith("300.0-310.0 rad/s  period-1  partial rub  forward whirl")



def test_cli_classify_json_and_table():
    cmd = [sys.executable, "-m", "rotorrub", "classify", "--speeds", "300:320:10", "--transient", "60", "--periods", "30",
           "--lyapunov-periods", "40", "--workers", "1", "--quiet"]
    res = subprocess.run(cmd + ["--json"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    doc = json.loads(res.stdout)
    assert doc["command"] == "classify" and doc["axis"] == "speed" and doc["unit"] == "rad/s"
    recs = doc["points"]
    assert len(recs) == 3
    assert set(recs[0]) == {"speed", "regime", "period", "mle", "uncertainty", "zero_one", "rub", "whirl", "status"}
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0
    assert re.match(r"^300\.0-320\.0 rad/s  period-1  \w+ rub  forward whirl$", res.stdout.splitlines()[0])
    bad = subprocess.run(cmd[:4] + ["--speeds", "1:2:1", "--param2", "ks", "--values2", "1:2", "--num2", "2"],
                         capture_output=True, text=True)
    assert bad.returncode == 2 and "one-parameter" in bad.stderr



def test_classify_reuses_a_bifurcation_store_and_matches_a_fresh_classification(tmp_path):
    """classify --store on a bifurcation store keeps its Poincare data and computes only the exponents;
    the records equal those of a classification from scratch (same numbers: the exponent starts from the
    stored final state, which is where the direct run starts it too)."""
    common = ["--speeds", "880:890:5", "--transient", "40", "--periods", "30", "--workers", "1", "--quiet"]
    run = lambda *a: subprocess.run([sys.executable, "-m", "rotorrub", *a], capture_output=True, text=True)  # noqa: E731
    bif = tmp_path / "bif.zarr"
    assert run("bifurcation", *common, "--store", str(bif)).returncode == 0
    adopted = run("classify", *common, "--lyapunov-periods", "40", "--store", str(bif), "--json")
    assert adopted.returncode == 0, adopted.stderr
    fresh = run("classify", *common, "--lyapunov-periods", "40", "--store", str(tmp_path / "new.zarr"), "--json")
    assert json.loads(adopted.stdout) == json.loads(fresh.stdout)
    assert all(r["mle"] is not None for r in json.loads(adopted.stdout)["points"] if r["regime"] != "period-n")
    other = run("classify", *common, "--lyapunov-periods", "50", "--store", str(bif))
    assert other.returncode == 2 and "lyapunov_periods" in other.stderr



def test_chaos_free_sentence_on_a_synthetic_map():
    import xarray as xr

    from rotorrub.dynamics.classify import REGIMES
    from rotorrub.sweeps.regimes import chaos_by_value, chaos_free_sentence

    P, C = REGIMES.index("period-n"), REGIMES.index("chaotic")
    regime = np.array([[P, P, P, C], [P, P, P, P], [P, P, P, P], [C, P, P, P]], dtype="i1").T  # (speed, ks)
    ds = xr.Dataset({"regime": (("speed", "ks"), regime), "status": (("speed", "ks"), np.zeros((4, 4), "i1"))},
                    coords={"speed": ("speed", [100.0, 200, 300, 400], {"units": "rad/s"}),
                            "ks": ("ks", [1e6, 1e7, 1e8, 1e9], {"units": "N/m"})})
    assert [c["chaotic"] for c in chaos_by_value(ds)] == [1, 0, 0, 1]
    assert chaos_free_sentence(ds) == "The range 100-400 rad/s is free of chaos (on this grid) for ks = 1e+07 to 1e+08 N/m."



def test_cli_design_answers_the_designer(tmp_path):
    out = tmp_path / "map.png"
    res = subprocess.run([sys.executable, "-m", "rotorrub", "design", "--preset", "paper-stator", "--speeds", "300:310:10",
                          "--values", "1e7:1e9", "--num", "2", "--log", "--transient", "40", "--periods", "20",
                          "--lyapunov-periods", "30", "--workers", "1", "--quiet", "--json", "--out", str(out)],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    d = json.loads(res.stdout)
    assert [round(c["ks"]) for c in d["by_value"]] == [10_000_000, 1_000_000_000]
    assert d["answer"].startswith("The range 300-310 rad/s is free of chaos") or d["answer"].startswith("No ks")
    assert out.stat().st_size > 10_000

