"""The paper's central claim on basins: stator dynamics shrink the chaotic basin (issue 16 item 5).

The reproduction's reading of :mod:`rotorrub.rotor.basins`: every start of a
speed in one category, the chaotic basin fraction per speed with its
Wilson interval, and the side-by-side comparison of models with its verdict.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from ..dynamics.basins import Fraction, wilson_interval
from ..rotor.basins import BasinsResult, category_label, rotor_fractions, share_json
from ..rotor.params import Params
from ..rotor.specs.basins import DEFAULT_BOX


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


def chaotic_basin_fraction(params: Params, speeds: Sequence[float], *, samples: int = 100,
                           box: Mapping[str, tuple[float, float]] | None = None, seed: int = 0,
                           executor: Any | None = None) -> list[dict[str, Any]]:
    """Per speed: the share of random starts (disk position in ``box``, default x1, y1 in
    [-1.5, 1.5] h, at rest otherwise) ending on a chaotic attractor, its standard error and 95 %
    Wilson ``chaotic_interval``, the number of attractors, the ``unresolved`` and ``failed`` shares
    (:func:`share_json` objects) and every category (:func:`categories`). The reproduction
    compares this between a rigid stator and stator dynamics (calibrated and uncalibrated bearing)
    at the speeds where chaos is found."""
    box = box or DEFAULT_BOX
    fr = rotor_fractions(params, speeds, box=box, samples=samples, seed=seed, executor=executor)
    out = []
    for r in fr.results:
        cats = categories(r)
        n = r.labels.size
        count = next((c["count"] for c in cats if c["category"] == "chaotic"), 0)
        f = count / n
        out.append({"speed": r.speed, "chaotic_fraction": f, "uncertainty": math.sqrt(f * (1 - f) / n),
                    "chaotic_interval": list(wilson_interval(count, n)), "starts": int(n),
                    "attractors": len(r.attractors), "unresolved": cats[-2], "failed": cats[-1], "categories": cats})
    return out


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


def central_claim_basins(models: Mapping[str, Params], speeds: Sequence[float], *, samples: int = 100, seed: int = 0,
                         box: Mapping[str, tuple[float, float]] | None = None, executor: Any | None = None) -> dict[str, Any]:
    """The paper's central claim (stator dynamics turn chaos into periodic motion) on basins.

    ``models``: label -> parameters, e.g. ``{"rigid": ..., "stator": ...,
    "stator-calibrated": ...}``. At every speed, each model's chaotic basin
    fraction (:func:`chaotic_basin_fraction`, the same seeded starts) and
    its number of attractors. Returns ``{"speeds", "rows": [{speed, <label>:
    {chaotic_fraction, uncertainty, chaotic_interval, starts, attractors,
    unresolved, failed, categories}}], "lines": side-by-side text (cells of
    :func:`claim_cell`), "multi": {label: speeds with more than one attractor},
    "verdict"}``; the verdict compares the first model with each other one:
    the claim holds on these speeds for a model whose chaotic fraction is
    below the first model's by more than 3 standard errors wherever the
    first has any chaos.
    """
    labels = list(models)
    per = {k: chaotic_basin_fraction(p, speeds, samples=samples, box=box, seed=seed, executor=executor) for k, p in models.items()}
    rows, lines = [], ["speed [rad/s]  " + "  ".join(f"{k:>24}" for k in labels)]
    for i, w in enumerate(speeds):
        row: dict[str, Any] = {"speed": float(w)}
        cells = []
        for k in labels:
            c = per[k][i]
            row[k] = {key: c[key] for key in ("chaotic_fraction", "uncertainty", "chaotic_interval", "starts", "attractors",
                                              "unresolved", "failed", "categories")}
            cells.append(claim_cell(row[k]))
        rows.append(row)
        lines.append(f"{float(w):>13.1f}  " + "  ".join(f"{t:>24}" for t in cells))
    base = labels[0]
    verdicts = []
    for k in labels[1:]:
        chaotic = [r for r in rows if r[base]["chaotic_fraction"] > 0]
        held = [r for r in chaotic if r[base]["chaotic_fraction"] - r[k]["chaotic_fraction"]
                > 3 * math.hypot(r[base]["uncertainty"], r[k]["uncertainty"])]
        verdicts.append(f"{k}: chaotic basin smaller than with {base} at {len(held)} of {len(chaotic)} speeds where {base} has chaos")
    multi = {k: [r["speed"] for r in rows if r[k]["attractors"] > 1] for k in labels}
    return {"speeds": [float(w) for w in speeds], "rows": rows, "lines": lines, "multi": multi, "verdict": "; ".join(verdicts)}
