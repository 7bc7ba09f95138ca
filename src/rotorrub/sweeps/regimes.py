"""Regimes of a one-parameter sweep as records and as the paper's range table."""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from ..analysis.classify import REGIMES
from .store import STATUS_LABELS

RUB_NAMES = {0: "none", 1: "partial", 2: "full"}
WHIRL_NAMES = {-1: "backward", 0: None, 1: "forward"}


def _num(v) -> float | None:
    v = float(v)
    return v if math.isfinite(v) else None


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
            "mle": _num(cols["mle"][i]),
            "uncertainty": _num(cols["uncertainty"][i]),
            "zero_one": _num(cols["zero_one"][i]),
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
            span = f"{a:.1f}-{b:.1f}" if i - 1 > start else f"{a:.1f}"
            lines.append(f"{span} {unit}  {_label(records[start])}")
            start = i
    return lines
