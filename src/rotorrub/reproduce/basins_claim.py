"""The paper's central claim on basins: stator dynamics shrink the chaotic basin.

The reproduction's reading of :mod:`rotorrub.rotor.basins`: every start of a
speed in one category, the chaotic basin fraction per speed with its
Wilson interval, and the side-by-side comparison of models with its verdict.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..dynamics.basins import Fraction, wilson_interval
from ..rotor.basins import BasinsResult, category_counts, category_label, rotor_fractions, share_json
from ..rotor.params import Params
from ..rotor.specs.basins import BASIN_BATCH, BASIN_WIDTH, BASIN_LYAPUNOV_PERIODS, BASIN_PERIODS, BASIN_TRANSIENT, DEFAULT_BOX
from .verdict import LEVEL, compare_models

BASIN_CAP = 400  # the most random starts per speed and model of the central claim


def categories(result: BasinsResult) -> list[dict[str, Any]]:
    """Every start of one speed in one category: the attractors grouped by category (``period-n``,
    ``quasi-periodic``, ``chaotic``, ...; :func:`category_label`), then ``unresolved`` and ``failed``
    (with the failure ``kind`` counted), each with :func:`share_json`'s fraction and interval.
    The fractions sum to 1."""
    s = result.summary()
    n = s["starts"]
    counts: dict[str, int] = {}
    for a in s["attractors"]:
        key = category_label(a["regime"], a["period"])
        counts[key] = counts.get(key, 0) + a["count"]
    out = []
    for key, c in counts.items():
        f = c / n
        low, high = wilson_interval(c, n)
        out.append({"category": key, **share_json(Fraction(f, math.sqrt(f * (1 - f) / n), c, low, high))})
    out.append({"category": "unresolved", **s["unresolved"]})
    out.append({"category": "failed", **s["failed"]})
    return out


def model_seed(seed: int, index: int) -> int:
    """The seed of model ``index``'s starts: its own stream, so the two models' samples are independent (as
    the two-proportion test assumes) and each still a function of ``seed`` alone."""
    return int(np.random.SeedSequence([int(seed), int(index)]).generate_state(1, np.uint64)[0] >> np.uint64(1))


def chaotic_basin_fraction(params: Params, speeds: Sequence[float], *, samples: int = BASIN_CAP,
                           width: float | None = BASIN_WIDTH, batch: int = BASIN_BATCH,
                           box: Mapping[str, tuple[float, float]] | None = None, seed: int = 0,
                           transient: int = BASIN_TRANSIENT, periods: int = BASIN_PERIODS,
                           lyapunov_periods: int = BASIN_LYAPUNOV_PERIODS,
                           executor: Any | None = None) -> list[dict[str, Any]]:
    """Per speed: the share of random starts (disk position in ``box``, default x1, y1 in [-1.5, 1.5] h, at
    rest otherwise) ending on a chaotic attractor, its standard error and 95 % Wilson ``chaotic_interval``,
    the same for the ``non_periodic`` starts (on any attractor that is not a periodic orbit), the
    number of ``starts`` drawn and how (``sampling``: batches of ``batch`` until every category's
    interval is narrower than ``width``, at most ``samples``; :func:`rotorrub.rotor.basins.rotor_fractions`),
    the number of attractors, the ``unresolved`` and ``failed`` shares (:func:`share_json` objects) and
    every category (:func:`categories`)."""
    box = box or DEFAULT_BOX
    fr = rotor_fractions(params, speeds, box=box, samples=samples, width=width, batch=batch, seed=seed,
                         transient=transient, periods=periods, lyapunov_periods=lyapunov_periods, executor=executor)
    out = []
    for r in fr.results:
        cats = categories(r)
        n = r.labels.size
        count = next((c["count"] for c in cats if c["category"] == "chaotic"), 0)
        groups = category_counts(r.labels, r.attractors, r.descriptions)
        f = count / n
        out.append({"speed": r.speed, "chaotic_fraction": f, "uncertainty": math.sqrt(f * (1 - f) / n),
                    "chaotic_interval": list(wilson_interval(count, n)), "chaotic_count": int(count),
                    "non_periodic": _share(groups["non-periodic"], n), "starts": int(n),
                    "sampling": r.summary()["sampling"], "attractors": len(r.attractors), "unresolved": cats[-2],
                    "failed": cats[-1], "categories": cats})
    return out


def _share(count: int, n: int) -> dict[str, Any]:
    f = count / n if n else math.nan
    low, high = wilson_interval(count, n)
    return share_json(Fraction(f, math.sqrt(f * (1 - f) / n) if n else math.nan, int(count), low, high))


def claim_cell(cell: Mapping[str, Any]) -> str:
    """One model's cell of the basins table: the chaotic fraction and every other category present,
    each with its 95 % Wilson interval; a speed where no start settled says so instead of 0.00."""
    def part(c: Mapping[str, Any]) -> str:
        lo, hi = c["interval"]
        return f"{c['category']} {c['fraction']:.2f} [{lo:.2f}, {hi:.2f}]"

    cats = cell["categories"]
    settled = [c for c in cats if c["category"] not in ("unresolved", "failed") and c["count"]]
    rest = [c for c in cats if c["category"] in ("unresolved", "failed") and c["count"]]
    if not settled:
        return "no start settled: " + "; ".join(part(c) + _kinds(c) for c in rest)
    # The chaotic share leads every cell, also at 0 (with its interval): it is what the claim is about.
    settled.sort(key=lambda c: c["category"] != "chaotic")
    lo, hi = cell["chaotic_interval"]
    chaotic = [] if settled[0]["category"] == "chaotic" else [f"chaotic 0.00 [{lo:.2f}, {hi:.2f}]"]
    return "; ".join(chaotic + [part(c) + _kinds(c) for c in settled + rest])


def _kinds(c: Mapping[str, Any]) -> str:
    kinds = c.get("kind") or {}
    return " (" + ", ".join(f"{k} {n}" for k, n in kinds.items()) + ")" if kinds else ""


def central_claim_basins(models: Mapping[str, Params], speeds: Sequence[float], *, samples: int = BASIN_CAP,
                         width: float | None = BASIN_WIDTH, batch: int = BASIN_BATCH, seed: int = 0,
                         box: Mapping[str, tuple[float, float]] | None = None,
                         labels: Mapping[str, Sequence[Mapping[str, Any]]] | None = None,
                         transient: int = BASIN_TRANSIENT, periods: int = BASIN_PERIODS,
                         lyapunov_periods: int = BASIN_LYAPUNOV_PERIODS, level: float = LEVEL,
                         executor: Any | None = None) -> dict[str, Any]:
    """The paper's central claim (stator dynamics turn chaos into periodic motion) on basins.

    ``models``: label -> parameters, the rigid stator first, e.g. ``{"rigid stator": ..., "stator
    dynamics": ...}``. At every speed, each model's fractions (:func:`chaotic_basin_fraction`; model ``i``
    draws from its own stream, :func:`model_seed`, so the two samples are independent), then the
    comparison of the first model with each other one (:func:`rotorrub.reproduce.verdict.compare_models`:
    Fisher's exact test per speed, Holm over the speeds, the classify-from-rest ``labels`` of each model
    (records with ``speed``, ``regime``, ``period``, e.g. a sweep's) telling a periodic window from chaos
    removed). Returns ``{"speeds", "rows": [{speed, <label>: {chaotic_fraction, uncertainty,
    chaotic_interval, chaotic_count, non_periodic, starts, sampling, attractors, unresolved, failed,
    categories}}], "lines": side-by-side text (cells of :func:`claim_cell`), "multi": {label: speeds with
    more than one attractor}, "sampling": {cap, width, batch, seed}, "comparisons": {label: the
    comparison}, "verdict": its sentences, "status": the first comparison's status}``.
    """
    names = list(models)
    per = {k: chaotic_basin_fraction(p, speeds, samples=samples, width=width, batch=batch, box=box,
                                     seed=model_seed(seed, i), transient=transient, periods=periods,
                                     lyapunov_periods=lyapunov_periods, executor=executor)
           for i, (k, p) in enumerate(models.items())}
    rows, lines = [], ["speed [rad/s]  " + "  ".join(f"{k:>24}" for k in names)]
    for i, w in enumerate(speeds):
        row: dict[str, Any] = {"speed": float(w)}
        cells = []
        for k in names:
            row[k] = dict(per[k][i])
            row[k].pop("speed")
            cells.append(claim_cell(row[k]))
        rows.append(row)
        lines.append(f"{float(w):>13.1f}  " + "  ".join(f"{t:>24}" for t in cells))
    base = names[0]
    comparisons = {k: compare_models(rows, base, k, labels=labels, level=level) for k in names[1:]}
    multi = {k: [r["speed"] for r in rows if r[k]["attractors"] > 1] for k in names}
    first = comparisons[names[1]] if len(names) > 1 else None
    return {"speeds": [float(w) for w in speeds], "rows": rows, "lines": lines, "multi": multi,
            "sampling": {"cap": int(samples), "width": width, "batch": int(batch), "seed": int(seed)},
            "comparisons": comparisons, "verdict": " ".join(c["sentence"] for c in comparisons.values()),
            "status": None if first is None else first["status"]}
