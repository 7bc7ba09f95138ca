"""The basins verdict (rotorrub.reproduce.verdict, basins_claim): the test, the correction, the windows, the outcome.

References: Newcombe (Stat. Med. 17:873, 1998), table II, example (a): 56/70
against 48/80, difference 0.2000 with the method-10 interval [0.0524, 0.3339];
Holm's adjusted p values worked by hand; scipy's Fisher exact test; and a
small rotor case (the uncalibrated presets at 930 rad/s: rigid stator
chaotic, stator dynamics in the period-4 window of its chaotic band, issue
27) run with two seeds.
"""

from __future__ import annotations

import pytest
from scipy.stats import fisher_exact

from rotorrub.dynamics.basins import wilson_interval
from rotorrub.reproduce.verdict import compare_models, difference_test, holm, newcombe_interval, periodic_window


def test_newcombe_interval_of_the_papers_example():
    lo, hi = newcombe_interval(48, 80, 56, 70)
    assert (round(lo, 4), round(hi, 4)) == (0.0524, 0.3339)
    # It stays inside [-1, 1] and is not a point where both shares are 0.
    lo, hi = newcombe_interval(0, 20, 0, 20)
    assert -1.0 <= lo < 0.0 < hi <= 1.0


def test_difference_test_is_scipys_fisher_exact():
    t = difference_test(12, 40, 2, 40)
    assert t["p"] == pytest.approx(fisher_exact([[12, 28], [2, 38]]).pvalue)
    assert t["difference"] == pytest.approx(2 / 40 - 12 / 40)
    assert difference_test(1, 0, 1, 5)["p"] is None


def test_holm_by_hand():
    assert holm([0.01, 0.04, 0.03]) == pytest.approx([0.03, 0.06, 0.06])
    assert holm([0.5, None, 0.01]) == [pytest.approx(0.5), None, pytest.approx(0.02)]
    assert holm([0.6, 0.7]) == pytest.approx([1.0, 1.0])  # capped at 1, monotone


def _records(pattern: str, start: float = 900.0, step: float = 10.0) -> list[dict]:
    """c: chaotic, p: period-4, q: quasi-periodic, u: unsettled."""
    names = {"c": ("chaotic", None), "p": ("period-n", 4), "q": ("quasi-periodic", None), "u": ("unsettled", None)}
    return [{"speed": start + step * i, "regime": names[ch][0], "period": names[ch][1]} for i, ch in enumerate(pattern)]


def test_a_periodic_window_is_a_short_periodic_run_between_chaotic_labels():
    recs = _records("ccpupcc")  # 920-940: periodic with an unsettled speck at 930, chaotic either side
    assert periodic_window(recs, 921.0) == {"from": 920.0, "to": 940.0, "label": "period-4"}
    assert periodic_window(recs, 940.0) == periodic_window(recs, 920.0)
    assert periodic_window(recs, 930.0) is None  # the label there is not periodic
    assert periodic_window(recs, 900.0) is None
    assert periodic_window(_records("pppcc"), 900.0) is None  # no chaos below: the band's edge, not a window
    long = _records("c" + "p" * 12 + "c")  # 110 rad/s of periodic motion: a band of its own
    assert periodic_window(long, 950.0) is None and periodic_window(long, 950.0, window_max=200.0) is not None


def _cell(chaotic: int, non_periodic: int, n: int = 40) -> dict:
    lo, hi = wilson_interval(non_periodic, n)
    return {"chaotic_count": chaotic, "starts": n, "non_periodic": {"count": non_periodic, "fraction": non_periodic / n,
                                                                    "interval": [lo, hi]}}


def test_the_verdict_counts_only_significant_differences_each_kind_apart_and_names_the_speeds():
    base, other = "rigid stator", "stator dynamics"
    rows = [
        {"speed": 900.0, base: _cell(30, 30), other: _cell(0, 0)},  # chaos removed, into periodic motion
        {"speed": 930.0, base: _cell(30, 30), other: _cell(0, 0)},  # other's periodic window: not removed
        {"speed": 970.0, base: _cell(0, 0), other: _cell(25, 25)},  # chaos added
        {"speed": 990.0, base: _cell(5, 5), other: _cell(3, 3)},  # not significant
    ]
    labels = {base: _records("ccccccccccc"), other: _records("ppcpccccccc")}  # other: window 930 only
    labels[other][0]["regime"] = "period-n"  # 900: periodic from rest, but no chaos below it: not a window
    labels[other][0]["period"] = 1
    comp = compare_models(rows, base, other, labels=labels)
    outcomes = [r["outcome"] for r in comp["speeds"]]
    assert outcomes == ["chaos removed", f"periodic window ({other})", "chaos added", "no significant difference"]
    assert comp["chaos_removed"] == [900.0] and comp["chaos_added"] == [970.0] and comp["window"][other] == [930.0]
    assert comp["into_periodic"] == [900.0] and comp["status"] == "holds only in part"
    assert comp["speeds"][1]["window"] == {"model": other, "from": 930.0, "to": 930.0, "label": "period-4"}
    s = comp["sentence"]
    for text in ("holds only in part on these 4 speeds", "chaos removed at 1 (900 rad/s)", "chaos added at 1 (970 rad/s)",
                 "periodic window of one model at 1 (930 rad/s) of the stator dynamics", "no significant difference at 1",
                 "Fisher exact test", "Holm-adjusted over the 4 speeds", "family-wise level 0.05"):
        assert text in s, (text, s)
    # Holm: the raw p value of 990 is large anyway; of the others each is adjusted up, never down.
    for r in comp["speeds"]:
        assert r["chaotic"]["p_holm"] >= r["chaotic"]["p"]
    # Without labels no window can be told: 930 is then chaos removed, and the claim still holds only in part.
    plain = compare_models(rows, base, other)
    assert plain["chaos_removed"] == [900.0, 930.0] and plain["window"] == {base: [], other: []}
    # Only removed, wherever the rigid stator has chaos: holds; only added: contradicted; neither: not shown.
    assert compare_models(rows[:1], base, other)["status"] == "holds"
    assert compare_models(rows[:2], base, other, labels=labels)["status"] == "holds"  # a window is not a failure
    assert compare_models(rows[2:3], base, other)["status"] == "contradicted"
    assert compare_models(rows[3:], base, other)["status"] == "not shown"
    assert "is not shown" in compare_models(rows[3:], base, other)["sentence"]


def test_another_seed_gives_the_same_verdict_and_fractions_within_their_intervals():
    """A small rotor case (uncalibrated presets at 300 and 930 rad/s, short runs, at most 24 starts per model): the seed
    changes the starts, not the verdict; each fraction of one run lies in the other run's 95 % interval."""
    from rotorrub.reproduce.basins_claim import central_claim_basins
    from rotorrub.rotor.params import load_params

    models = {"rigid stator": load_params("paper-rigid"), "stator dynamics": load_params("paper-stator")}
    labels = {"rigid stator": _records("cccccccc"), "stator dynamics": _records("cccpppcc")}  # window 930-950
    speeds = [300.0, 930.0]  # both period-1 from rest at 300 rad/s
    runs = [central_claim_basins(models, speeds, samples=24, batch=12, seed=seed, labels=labels, transient=150,
                                 periods=50, lyapunov_periods=100) for seed in (0, 1)]
    a, b = runs
    assert a["verdict"] == b["verdict"] and a["status"] == b["status"]
    assert [r["outcome"] for r in a["comparisons"]["stator dynamics"]["speeds"]] == \
           [r["outcome"] for r in b["comparisons"]["stator dynamics"]["speeds"]]
    assert a["comparisons"]["stator dynamics"]["window"]["stator dynamics"] == [930.0]
    for ra, rb in zip(a["rows"], b["rows"], strict=True):
        for m in models:
            x, y = ra[m], rb[m]
            assert y["chaotic_interval"][0] <= x["chaotic_fraction"] <= y["chaotic_interval"][1]
            assert x["chaotic_interval"][0] <= y["chaotic_fraction"] <= x["chaotic_interval"][1]
            lo, hi = y["non_periodic"]["interval"]
            assert lo <= x["non_periodic"]["fraction"] <= hi
            # Every start in a category, the categories summing to all of them (none hidden).
            assert sum(c["count"] for c in x["categories"]) == x["starts"]
            assert x["sampling"]["width"] == 0.05 and x["sampling"]["cap"] == 24
    # The starts differ between the seeds and between the models (independent streams).
    from rotorrub.reproduce.basins_claim import model_seed

    assert len({model_seed(s, i) for s in (0, 1) for i in (0, 1)}) == 4
    # The report's section: the status in one sentence, every row with its starts and whether the width was reached.
    from rotorrub.reproduce.report import _basin_blocks, render_markdown

    md = render_markdown(_basin_blocks({"uncalibrated": a}))
    comp = a["comparisons"]["stator dynamics"]
    assert f"**Status of the claim (uncalibrated bearing):** {comp['sentence']}" in md
    assert md.count("24 starts, width not reached") == 2 * len(speeds)
    assert "periodic window (stator dynamics)" in md and "chaotic 1.00" in md
