"""The basins verdict: per speed, two models' fractions compared by a test, and only significant differences counted.

The test. Per speed, the chaotic fraction of model A (``c_A`` of ``n_A``
random starts) against model B's (``c_B`` of ``n_B``), and the same for the
non-periodic fraction (starts on any attractor that is not a periodic
orbit), by the two-sided **Fisher exact test** of the 2 x 2 table
(:func:`scipy.stats.fisher_exact`). Why Fisher's and not the pooled z test:
the counts that matter are often 0 or close to it (a model with no chaos at
a speed), where the z test's normal approximation fails; Fisher's test
conditions on the margins and is exact at any count, and it is conservative
(its size never exceeds the level), the safe direction for a verdict that
counts significant differences. The two samples are independent (each model
draws from its own seeded stream of starts), as the test assumes. The
difference ``f_B - f_A`` is given with its 95 % **Newcombe** hybrid score
interval (Newcombe, Stat. Med. 17:873, 1998, method 10: from the two Wilson
intervals; scipy has no interval of a difference of proportions), which
stays inside [-1, 1] and does not collapse where a share is 0.

The correction. The speeds are many looks at one question, so the p values
of one quantity (chaotic, or non-periodic) over the speeds of one pair of
models are adjusted by **Holm's** step-down method (Holm, Scand. J. Stat.
6:65, 1979; not in scipy, which offers only false-discovery-rate control):
the family-wise error rate stays at most :data:`LEVEL` (0.05) whatever the
dependence between speeds, and it rejects at least what Bonferroni does.

The outcome of a speed, from the chaotic fractions' adjusted test:

* **chaos removed**: B's chaotic fraction is significantly smaller than A's,
  and B is not in a periodic window there;
* **chaos added**: B's is significantly larger, and A is not in a periodic window;
* **periodic window of one model**: the difference is significant, but the
  model with less chaos is, by its classify-from-rest labels, at a periodic
  orbit inside its own chaotic band (:func:`periodic_window`): the other
  model's chaos is not removed or added there, the band is shifted or
  broken by a window;
* **no significant difference** otherwise.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from scipy.stats import fisher_exact

from ..dynamics.basins import wilson_interval

LEVEL = 0.05  # family-wise error rate of each family of tests (one quantity over the speeds of one pair)
WINDOW_MAX = 100.0  # rad/s: the widest run of non-chaotic from-rest labels still read as a window inside a band
TEST = "two-sided Fisher exact test"

REMOVED, ADDED, WINDOW, SAME = "chaos removed", "chaos added", "periodic window", "no significant difference"


def newcombe_interval(count_a: int, n_a: int, count_b: int, n_b: int) -> tuple[float, float]:
    """95 % interval of ``count_b / n_b - count_a / n_a`` by Newcombe's hybrid score method (from the two
    Wilson intervals, :func:`rotorrub.dynamics.basins.wilson_interval`); NaNs where a sample is empty."""
    if n_a <= 0 or n_b <= 0:
        return math.nan, math.nan
    fa, fb = count_a / n_a, count_b / n_b
    la, ua = wilson_interval(count_a, n_a)
    lb, ub = wilson_interval(count_b, n_b)
    d = fb - fa
    return d - math.hypot(fb - lb, ua - fa), d + math.hypot(ub - fb, fa - la)


def difference_test(count_a: int, n_a: int, count_b: int, n_b: int) -> dict[str, Any]:
    """``f_B - f_A`` with its Newcombe interval and the two-sided Fisher exact p value (NaN for an empty sample)."""
    if n_a <= 0 or n_b <= 0:
        return {"difference": None, "interval": [None, None], "p": None}
    p = float(fisher_exact([[count_a, n_a - count_a], [count_b, n_b - count_b]], alternative="two-sided").pvalue)
    lo, hi = newcombe_interval(count_a, n_a, count_b, n_b)
    return {"difference": count_b / n_b - count_a / n_a, "interval": [lo, hi], "p": p}


def holm(p_values: Sequence[float | None]) -> list[float | None]:
    """Holm's step-down adjusted p values (None stays None and is not counted in the family)."""
    ranked = sorted((p, i) for i, p in enumerate(p_values) if p is not None and math.isfinite(p))
    m = len(ranked)
    out: list[float | None] = [None] * len(p_values)
    running = 0.0
    for j, (p, i) in enumerate(ranked):
        # Monotone: an adjusted p value is never below the one of a smaller raw p value.
        running = max(running, min(1.0, (m - j) * p))
        out[i] = running
    return out


def _label(record: Mapping[str, Any]) -> str:
    regime = record.get("regime")
    return f"period-{record['period']}" if regime == "period-n" and record.get("period") else str(regime)


def rest_label(records: Sequence[Mapping[str, Any]], speed: float) -> str | None:
    """The classify-from-rest label (``period-4``, ``chaotic``, ...) at the record nearest ``speed``."""
    if not records:
        return None
    return _label(min(records, key=lambda r: abs(r["speed"] - speed)))


def periodic_window(records: Sequence[Mapping[str, Any]], speed: float,
                    window_max: float = WINDOW_MAX) -> dict[str, Any] | None:
    """The periodic window of a chaotic band that ``speed`` lies in, by classify-from-rest labels, or None.

    ``records``: one per sweep speed (``speed``, ``regime``, ``period``). A window: the label at the record
    nearest ``speed`` is a periodic orbit, the run of non-chaotic labels around it (periodic,
    quasi-periodic or unsettled speckle) is bounded by chaotic labels on both sides, and it spans at
    most ``window_max`` rad/s. Returns ``{"from", "to", "label"}`` (the run's first and last speed).
    """
    recs = sorted(records, key=lambda r: r["speed"])
    if not recs:
        return None
    i = min(range(len(recs)), key=lambda j: abs(recs[j]["speed"] - speed))
    if recs[i]["regime"] != "period-n":
        return None
    lo = hi = i
    while lo > 0 and recs[lo - 1]["regime"] != "chaotic":
        lo -= 1
    while hi < len(recs) - 1 and recs[hi + 1]["regime"] != "chaotic":
        hi += 1
    bounded = lo > 0 and hi < len(recs) - 1
    if not bounded or recs[hi]["speed"] - recs[lo]["speed"] > window_max:
        return None
    return {"from": float(recs[lo]["speed"]), "to": float(recs[hi]["speed"]), "label": _label(recs[i])}


def compare_models(rows: Sequence[Mapping[str, Any]], base: str, other: str, *,
                   labels: Mapping[str, Sequence[Mapping[str, Any]]] | None = None,
                   level: float = LEVEL) -> dict[str, Any]:
    """Model ``other`` (B) against ``base`` (A) over the rows of :func:`.basins_claim.central_claim_basins`.

    Each row holds, per model label, ``chaotic_count``, ``non_periodic`` (``count``) and ``starts``.
    ``labels``: per model label, its classify-from-rest records (for :func:`periodic_window`; without
    them no window can be told and none is). Returns ``{"base", "other", "test", "correction", "level",
    "speeds": [{speed, chaotic, non_periodic (each difference, interval, p, p_holm, significant),
    rest (the from-rest labels), window, outcome}], "chaos_removed", "chaos_added", "window" ({model:
    speeds}), "no_difference", "status", "sentence"}``: the status is ``holds`` (chaos removed
    wherever A has chaos outside B's periodic windows, never added), ``holds only in part`` (removed
    somewhere, but added elsewhere or not significantly different where A has chaos), ``contradicted`` (only added) or ``not
    shown`` (neither), and the sentence names the speeds.
    """
    labels = labels or {}
    tests = {"chaotic": [], "non_periodic": []}
    for r in rows:
        a, b = r[base], r[other]
        tests["chaotic"].append(difference_test(a["chaotic_count"], a["starts"], b["chaotic_count"], b["starts"]))
        tests["non_periodic"].append(difference_test(a["non_periodic"]["count"], a["starts"],
                                                     b["non_periodic"]["count"], b["starts"]))
    for family in tests.values():
        for t, adjusted in zip(family, holm([t["p"] for t in family]), strict=True):
            t["p_holm"] = adjusted
            t["significant"] = adjusted is not None and adjusted < level
    out_rows = []
    found: dict[str, list[float]] = {REMOVED: [], ADDED: [], SAME: []}
    windows: dict[str, list[float]] = {base: [], other: []}
    for k, r in enumerate(rows):
        w = float(r["speed"])
        chaotic, non_periodic = tests["chaotic"][k], tests["non_periodic"][k]
        rest = {m: rest_label(labels.get(m, ()), w) for m in (base, other)}
        window = None
        if chaotic["significant"]:
            # The model with less chaos: is it at a periodic window of its own chaotic band?
            less, kind = (other, REMOVED) if chaotic["difference"] < 0 else (base, ADDED)
            window = periodic_window(labels.get(less, ()), w)
            if window is not None:
                window = {"model": less, **window}
                windows[less].append(w)
                outcome = f"{WINDOW} ({less})"
            else:
                outcome = kind
                found[kind].append(w)
        else:
            outcome = SAME
            found[SAME].append(w)
        out_rows.append({"speed": w, "chaotic": chaotic, "non_periodic": non_periodic, "rest": rest,
                         "window": window, "outcome": outcome})
    # Where A has chaos, leaving out B's periodic windows (there B's band is broken, not its chaos removed).
    chaotic_base = [r["speed"] for r in rows if r[base]["chaotic_count"] > 0 and r["speed"] not in windows[other]]
    removed, added = found[REMOVED], found[ADDED]
    if removed and not added and set(chaotic_base) <= set(removed):
        status = "holds"
    elif removed:
        status = "holds only in part"
    elif added:
        status = "contradicted"
    else:
        status = "not shown"
    into_periodic = [r["speed"] for r in out_rows if r["outcome"] == REMOVED
                     and r["non_periodic"]["significant"] and r["non_periodic"]["difference"] < 0]

    def named(speeds: list[float]) -> str:
        return f"{len(speeds)}" + (f" ({', '.join(f'{s:g}' for s in speeds)} rad/s)" if speeds else "")

    n = len(rows)
    verb = {"holds": "holds", "holds only in part": "holds only in part", "contradicted": "is contradicted",
            "not shown": "is not shown"}[status]
    speeds_word = "speed" if n == 1 else "speeds"
    where = "this speed" if n == 1 else f"these {n} speeds"
    sentence = (f"{other} against {base}: the claim {verb} on {where}; chaos removed at {named(removed)}"
                + (f", of which {len(into_periodic)} also lose non-periodic motion" if removed else "")
                + f"; chaos added at {named(added)}; a periodic window of one model at "
                + (", ".join(f"{named(v)} of the {m}" for m, v in windows.items() if v) or "0")
                + f"; no significant difference at {len(found[SAME])} ({TEST} of the chaotic fractions, "
                  f"Holm-adjusted over the {n} {speeds_word}, family-wise level {level:g}).")
    return {"base": base, "other": other, "test": TEST, "correction": f"Holm over {n} speeds", "level": level,
            "speeds": out_rows, "chaos_removed": removed, "chaos_added": added, "into_periodic": into_periodic,
            "window": windows, "no_difference": found[SAME], "chaotic_base": chaotic_base, "status": status,
            "sentence": sentence}
