"""The reproduction: scoring against the paper's statements, calibration, the report.

References: the scoring rules of rotorrub.reproduce.claims applied by hand to hand-made
regime sequences; the rub onset of a response whose r/h is known in closed
form; docs/model.md section 6 (with c = 0.11 mm the disk already rubs at
100 rad/s, with c = 0.05 mm not before 400 rad/s).
"""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
from commandline import own_lines

from rotorrub.reproduce.calibrate import Calibration, CalibrationPlan, preset_text
from rotorrub.reproduce.claims import (
    RIGID_CLAIMS,
    STATOR_CLAIMS,
    Claim,
    governing_claim,
    rub_mismatch,
    rub_onset,
    score,
)
from rotorrub.reproduce.plan import FIGURES, make_plan
from rotorrub.reproduce.run import Reproduction, robustness_verdict
from rotorrub.rotor.params import load_params


def test_claim_labels_match_by_the_rules():
    assert Claim(0, 1, "periodic").accepts("period-n", 7)
    assert not Claim(0, 1, "periodic").accepts("quasi-periodic", 0)
    assert Claim(0, 1, "period-3").accepts("period-n", 3)
    assert not Claim(0, 1, "period-3").accepts("period-n", 6)
    both = Claim(0, 1, "quasi-periodic/chaotic")
    assert both.accepts("chaotic", 0) and both.accepts("quasi-periodic", 0)
    assert not both.accepts("unsettled", 0) and not both.accepts("period-n", 1)
    assert not Claim(0, 1, "chaotic").accepts("quasi-periodic", 0)


def test_later_statement_holds_where_ranges_overlap_and_gaps_are_not_scored():
    at = lambda claims, s: None if (i := governing_claim(claims, s)) is None else claims[i].label  # noqa: E731
    assert at(RIGID_CLAIMS, 1000.0) == "periodic"  # "period-2 930-1000" then "periodic 1000-1917"
    assert at(RIGID_CLAIMS, 325.0) == "chaotic"  # "period-3 320.1-325" then "chaos 325-334"
    assert at(RIGID_CLAIMS, 1917.0) == "chaotic"
    assert at(STATOR_CLAIMS, 467.0) == "period-3"
    assert at(RIGID_CLAIMS, 820.0) is None  # the gap 811-836.6
    assert at(RIGID_CLAIMS, 334.5) is None  # between "325-334" and "335-345"
    assert at(STATOR_CLAIMS, 120.0) is None  # the stator statements start at 150
    # the rigid statements cover 100-2500 rad/s except between stated ends
    ends = [(a.hi, b.lo) for a, b in zip(RIGID_CLAIMS, RIGID_CLAIMS[1:], strict=False)]
    for s in np.round(np.arange(100.0, 2500.01, 0.1), 1):
        in_gap = any(hi < s < lo for hi, lo in ends)
        assert (governing_claim(RIGID_CLAIMS, s) is None) == in_gap, s


def test_score_counts_by_hand():
    speeds = [100, 230, 330, 340, 820, 1000, 1500, 2000]
    regimes = ["period-n", "period-n", "chaotic", "chaotic", "chaotic", "period-n", "quasi-periodic", "unsettled"]
    period_ns = [1, 1, 0, 0, 0, 2, 0, 0]
    rows, agree, scored = score(RIGID_CLAIMS, speeds, regimes, period_ns)
    # 100: period-1 yes; 230: period-2 stated, period-1 found, no; 330: chaos yes; 340: quasi-periodic stated, no;
    # 820: gap, not scored; 1000: periodic yes; 1500: periodic stated, no; 2000: chaos stated, unsettled, no.
    assert (agree, scored) == (3, 7)
    by_span = {r.claim.span: r for r in rows}
    assert by_span["226.6-253.3"].found == {"period-1": 1}
    assert by_span["1000-1917"].scored == 2 and by_span["1000-1917"].agree == 1


def test_rub_onset_interpolates_r_over_h_and_mismatch_counts_contradictions():
    speeds = np.arange(100.0, 401.0, 10.0)
    radius = 0.5 + (speeds - 100.0) / 250.0  # crosses 1 at 225 rad/s exactly
    assert rub_onset(speeds, radius) == pytest.approx(225.0)
    assert rub_onset(speeds, radius + 0.6) is None  # rubbing already at 100 rad/s
    assert rub_onset(speeds, radius * 0.1) is None  # never rubbing
    # rub from 225 on a 10 rad/s grid: 230 is the first expected rub speed, so nothing contradicts
    assert rub_mismatch(speeds, radius > 1) == 0.0
    assert rub_mismatch(speeds, np.ones_like(speeds, bool)) == pytest.approx(13 / 31)  # 100..220 contradict


TINY = dict(speed_step=600.0, stiff_step=450.0, assumed_step=1200.0, max_transient=40, periods=24,
            lyapunov_periods=30, response_transient=30, response_periods=20, mle_transient=10, mle_periods=30,
            design_speed_step=1200.0, design_ks=(1e7, 1e9), robust_per_range=1, robust_max=2,
            robust_rtol=(1e-6, 1e-7), robust_rk4=(600, 1200), basin_samples=0)


@pytest.fixture(scope="module")
def tiny_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    plan = replace(make_plan(True, "paper-rigid", "paper-stator"), **TINY)
    findings = Reproduction(plan, out, workers=2).run()
    return out, findings


def test_report_has_every_figure_and_both_tables(tiny_report):
    out, findings = tiny_report
    for f in FIGURES:
        png = out / f"fig{f.number:02d}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", png
    md = (out / "REPORT.md").read_text()
    for claim in (*RIGID_CLAIMS, *STATOR_CLAIMS):
        assert f"| {claim.span} | {claim.label} |" in md
    assert "Scoring rules" in md and "later statement holds" in md
    page = (out / "index.html").read_text()
    # the paper's figures, a Campbell diagram and an unbalance response per linear case, a branch diagram per model
    assert page.count("data:image/png;base64,") == (len(findings["figures"]) + 2 * len(findings["linear"]["cases"])
                                                    + len(findings["branches"]["models"]))
    assert "src='fig" not in page  # every figure embedded: the page reads offline
    assert json.loads((out / "findings.json").read_text()) == findings


def test_report_scores_recount_from_the_stored_sweeps(tiny_report):
    """The table's totals, recounted here from the Zarr store by the rules, without the scoring code."""
    import xarray as xr

    from rotorrub.dynamics.classify import REGIMES

    out, findings = tiny_report
    ds = xr.open_zarr(out / "data" / "quick-rigid.zarr", consolidated=False)
    agree = scored = 0
    for s, code, n in zip(ds.speed.values, ds.regime.values, ds.period.values, strict=True):
        stated = [c for c in RIGID_CLAIMS if c.lo <= s <= c.hi]
        if not stated:
            continue
        label, regime = stated[-1].label, REGIMES[int(code)]
        ok = {"periodic": regime == "period-n", "chaotic": regime == "chaotic",
              "quasi-periodic": regime == "quasi-periodic",
              "quasi-periodic/chaotic": regime in ("chaotic", "quasi-periodic")}.get(label)
        if ok is None:
            ok = regime == "period-n" and f"period-{int(n)}" == label
        agree += ok
        scored += 1
    assert (findings["scores"]["rigid"]["agree"], findings["scores"]["rigid"]["scored"]) == (agree, scored)
    assert scored == 5  # 100, 700, 1300, 1900, 2500 rad/s all lie in stated ranges


def test_robustness_rows_carry_four_labels_and_a_verdict(tiny_report):
    _, findings = tiny_report
    rob = findings["robustness"]
    assert len(rob["configs"]) == 4 and rob["points"]
    for p in rob["points"]:
        assert len(p["labels"]) == 4
        # the stored verdict is the rule (tested case by case below) applied to the stored labels
        assert p["verdict"] == robustness_verdict(p["labels"])


def test_calibration_separates_clearances_and_resumes(tmp_path, monkeypatch):
    plan = CalibrationPlan(c_values=(0.07e-3, 0.11e-3), mu_values=(0.018,), rub_step=100.0, rub_transient=60, top=1,
                           rigid_step=800.0, stator_step=800.0, max_transient=40, periods=24, lyapunov_periods=30)
    ranked = Calibration(plan, tmp_path).run()
    doc = json.loads((tmp_path / "calibration.json").read_text())
    by_c = {round(c["c"] * 1e6): c for c in doc["candidates"]}
    assert by_c[110]["rub_at_lowest"] is True  # docs/model.md section 6: the assumed bearing rubs at 100 rad/s
    # with c = 0.07 mm the onset lies between 200 and 300 rad/s: no contradiction on this 100 rad/s grid
    assert by_c[70]["rub_at_lowest"] is False and by_c[70]["rub_mismatch"] == 0.0
    assert 200.0 < by_c[70]["rub_onset"] < 300.0
    assert len(ranked) == 1 and ranked[0].c == pytest.approx(0.07e-3)  # carried to the regime stage
    assert 0.0 <= ranked[0].rigid_agreement <= 1.0 and ranked[0].objective is not None

    def no_recompute(*args, **kw):
        raise AssertionError("a finished candidate was computed again")

    monkeypatch.setattr(Calibration, "rub_stage", no_recompute)
    monkeypatch.setattr(Calibration, "regime_stage", no_recompute)
    again = Calibration(plan, tmp_path).run()
    assert again[0].objective == ranked[0].objective
    toml = tmp_path / "cal.toml"
    toml.write_text(preset_text("paper-rigid", ranked[0], "test"))
    p = load_params(str(toml))
    assert (p.c, p.mu, p.stator) == (pytest.approx(0.07e-3), pytest.approx(0.018), "rigid")


def test_calibration_refuses_other_settings(tmp_path):
    (tmp_path / "calibration.json").write_text(json.dumps({"settings": {"rub_step": 1.0}, "candidates": []}))
    from rotorrub.rotor.params import ParameterError

    with pytest.raises(ParameterError, match="other settings"):
        Calibration(CalibrationPlan(), tmp_path)


@pytest.mark.parametrize("args, message", [
    (["reproduce", "--out", "{tmp}/r", "--rigid-preset", "nope"], "--rigid-preset: unknown preset 'nope'"),
    (["calibrate", "--out", "{tmp}/c", "--c", "1,a"], "--c '1,a': expected comma-separated numbers"),
    (["calibrate", "--out", "{tmp}/c", "--mu", "-0.01"], "--mu: must be a finite number > 0"),
])
def test_cli_bad_input_is_one_line_exit_2(tmp_path, args, message):
    args = [a.replace("{tmp}", str(tmp_path)) for a in args]
    r = subprocess.run([sys.executable, "-m", "rotorrub", *args], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert message in r.stderr and len(own_lines(r.stderr)) == 1


def test_robustness_verdicts():
    assert robustness_verdict(["chaotic"] * 4) == "survives"
    assert robustness_verdict(["period-2"] * 4) == "periodic under every method"
    assert robustness_verdict(["period-2", "period-2", "period-4", "period-2"]) == "periodic under every method"
    # chaotic at the coarse settings, periodic under both refinements: an artifact of the numerics
    assert robustness_verdict(["chaotic", "period-6", "chaotic", "period-6"]).startswith("numerical artifact")
    assert robustness_verdict(["chaotic", "chaotic", "period-1", "chaotic"]) == "method-dependent"


def test_report_places_the_bands_against_the_linear_threshold(tiny_report):
    """The linear section: one row per bearing case, each band named against the same case's threshold."""
    out, findings = tiny_report
    lin = findings["linear"]
    assert [c["label"] for c in lin["cases"]] == ["paper-rigid (rigid stator)", "paper-stator (stator dynamics)"]
    md = (out / "REPORT.md").read_text()
    assert "## Linear rotordynamics" in md
    for case in lin["cases"]:
        th = case["summary"]["threshold"]
        for band in case["bands"]:
            if th is not None and band["to"] < th["speed"]:
                assert band["linear"].startswith("below the stability threshold")
            elif th is not None and band["from"] >= th["speed"]:
                assert band["linear"].startswith("above the stability threshold")
        assert (out / f"campbell-{case['slug']}.png").read_bytes()[:4] == b"\x89PNG"


def test_report_lists_the_branch_bifurcations_beside_the_papers_transitions(tiny_report):
    """Every bifurcation of the followed branch lies in the followed range and names the paper's nearest bound."""
    out, findings = tiny_report
    br = findings["branches"]
    lo, hi = br["range"]
    md = (out / "REPORT.md").read_text()
    assert "## Periodic orbits: the period-1 branch and its bifurcations" in md
    for name, m in br["models"].items():
        assert (out / f"branches-{name}.png").read_bytes()[:4] == b"\x89PNG"
        for b in m["bifurcations"]:
            assert lo <= b["value"] <= hi and f"{b['value']:.2f}" in md
            bounds = [c.lo for c in (RIGID_CLAIMS if "rigid" in name else STATOR_CLAIMS) if c.lo not in (100.0, 150.0)]
            assert b["paper_transition"] == min(bounds, key=lambda x: abs(x - b["value"]))
    assert "basins" not in findings  # the quick plan leaves the basins out (the report says so)


def test_the_table_names_every_regime_found_in_a_range():
    """A stated range where five regimes were found lists all five (a period-3 speed was once dropped)."""
    from rotorrub.reproduce.report import found_text

    found = {"quasi-periodic": 40, "period-1": 30, "chaotic": 2, "unsettled": 2, "period-3": 1}
    text = found_text(found)
    assert text == "quasi-periodic 40, period-1 30, chaotic 2, unsettled 2, period-3 1"
    assert sum(int(part.rsplit(" ", 1)[1]) for part in text.split(", ")) == sum(found.values())
