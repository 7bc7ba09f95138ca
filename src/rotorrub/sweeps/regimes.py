"""Regimes of a one-parameter sweep as records and as the paper's range table."""

from __future__ import annotations

import numpy as np
import xarray as xr

from ..dynamics.classify import REGIMES
from ..dynamics.numbers import finite_or_none
from .store import STATUS_LABELS

RUB_NAMES = {0: "none", 1: "partial", 2: "full"}
WHIRL_NAMES = {-1: "backward", 0: None, 1: "forward"}


def regime_records(ds: xr.Dataset, direction: str | None = None) -> list[dict]:
    """One dict per point: speed (or the swept key), regime, period, mle, uncertainty, zero_one, rub, whirl, status."""
    axes = [d for d in ds["status"].dims if d != "direction"]
    if len(axes) != 1:
        raise ValueError("regime records need a one-parameter sweep")
    name = axes[0]
    sub = ds.sel(direction=direction or "up") if "direction" in ds.dims else ds
    cols = {v: np.asarray(sub[v].values) for v in ("regime", "period", "mle", "uncertainty", "zero_one", "rub", "whirl", "status")}
    out = []
    for i, x in enumerate(np.asarray(sub[name].values)):
        code = int(cols["regime"][i])
        regime = REGIMES[code] if 0 <= code < len(REGIMES) else None
        out.append({
            name: float(x),
            "regime": regime,
            "period": int(cols["period"][i]) if regime == "period-n" else None,
            "mle": finite_or_none(cols["mle"][i]),
            "uncertainty": finite_or_none(cols["uncertainty"][i]),
            "zero_one": finite_or_none(cols["zero_one"][i]),
            "rub": RUB_NAMES.get(int(cols["rub"][i])),
            "whirl": WHIRL_NAMES.get(int(cols["whirl"][i])),
            "status": STATUS_LABELS.get(int(cols["status"][i]), "unknown"),
        })
    return out


def _label(rec: dict) -> str:
    regime = rec["regime"] or rec["status"]
    if regime == "period-n":
        regime = f"period-{rec['period']}"
    parts = [regime]
    if rec["rub"] is not None:
        parts.append(f"{rec['rub']} rub" if rec["rub"] != "none" else "no rub")
    if rec["whirl"] is not None:
        parts.append(f"{rec['whirl']} whirl")
    return "  ".join(parts)


def regime_table(records: list[dict], name: str = "speed", unit: str = "rad/s") -> list[str]:
    """Consecutive points with the same label merged: ``280.0-313.3 rad/s  period-3  partial rub  forward whirl``."""
    lines = []
    start = 0
    for i in range(1, len(records) + 1):
        if i == len(records) or _label(records[i]) != _label(records[start]):
            a, b = records[start][name], records[i - 1][name]
            fmt = ".1f" if name == "speed" else ".4g"  # a friction 0.05 or a stiffness 7.5e6 read as given
            span = f"{a:{fmt}}-{b:{fmt}}" if i - 1 > start else f"{a:{fmt}}"
            lines.append(f"{span}{'' if unit in ('', '-') else ' ' + unit}  {_label(records[start])}")
            start = i
    return lines


def chaos_by_value(ds: xr.Dataset) -> list[dict]:
    """For a (speed x key) map: per value of the key, the counts of chaotic, unsettled and failed speeds."""
    axes = [d for d in ds["status"].dims if d != "direction"]
    if len(axes) != 2:
        raise ValueError("needs a two-parameter map")
    first, key = axes
    regime = np.asarray(ds["regime"].transpose(key, first).values)
    out = []
    for j, value in enumerate(np.asarray(ds[key].values)):
        row = regime[j]
        out.append({
            key: float(value),
            "chaotic": int((row == REGIMES.index("chaotic")).sum()),
            "unsettled": int((row == REGIMES.index("unsettled")).sum()),
            "failed": int((row == REGIMES.index("failed")).sum()),
            "points": int(row.size),
        })
    return out


def chaos_free_sentence(ds: xr.Dataset) -> str:
    """One sentence: for which values of the key the whole speed range is free of chaos."""
    axes = [d for d in ds["status"].dims if d != "direction"]
    first, key = axes
    counts = chaos_by_value(ds)
    lo, hi = float(ds[first].values[0]), float(ds[first].values[-1])
    unit = ds[key].attrs.get("units", "")
    free = [c for c in counts if c["chaotic"] == 0]
    span = f"{lo:g}-{hi:g} {ds[first].attrs.get('units', '')}".strip()
    if not free:
        return f"No {key} in the map keeps {span} free of chaos."
    runs, cur = [], [free[0]]
    index = {c[key]: i for i, c in enumerate(counts)}
    for c in free[1:]:
        if index[c[key]] == index[cur[-1][key]] + 1:
            cur.append(c)
        else:
            runs.append(cur)
            cur = [c]
    runs.append(cur)
    parts = [f"{r[0][key]:.3g}" if len(r) == 1 else f"{r[0][key]:.3g} to {r[-1][key]:.3g}" for r in runs]
    doubt = sum(c["unsettled"] + c["failed"] for c in free)
    caveat = f" ({doubt} points there are unsettled or failed, so not decided)" if doubt else ""
    return f"The range {span} is free of chaos (on this grid) for {key} = {', '.join(parts)} {unit}{caveat}."
