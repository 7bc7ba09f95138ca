"""What the paper states, as data, and how our regimes are scored against it.

The stated speed ranges are docs/model.md section 7 (paper section 3), in the
order the paper states them, with its slips corrected ("642.8 to 609.2"
is 609.2-642.8). Scoring rules (also printed in the report):

- only grid speeds inside a stated range are scored; gaps between ranges
  (such as 811-836.6 rad/s) are not;
- ``periodic`` without n matches any period-n; ``quasi-periodic/chaotic``
  matches either; ``period-n`` needs the same n; everything else (our
  ``unsettled``, ``failed``) disagrees;
- where two stated ranges overlap (a shared boundary such as 1000 or
  467 rad/s), the later statement holds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Claim:
    """One stated range: ``lo``-``hi`` rad/s (inclusive) show ``label``."""

    lo: float
    hi: float
    label: str  # "period-3", "periodic", "chaotic", "quasi-periodic", "quasi-periodic/chaotic"

    def accepts(self, regime: str | None, period_n: int | None) -> bool:
        """Does our (regime, period n) agree with this statement?"""
        if self.label == "periodic":
            return regime == "period-n"
        if self.label.startswith("period-"):
            return regime == "period-n" and period_n == int(self.label.split("-")[1])
        return regime in self.label.split("/")

    @property
    def span(self) -> str:
        return f"{self.lo:g}-{self.hi:g}"


RIGID_CLAIMS: tuple[Claim, ...] = (
    Claim(100.0, 226.5, "period-1"),
    Claim(226.6, 253.3, "period-2"),
    Claim(253.4, 279.0, "period-1"),
    Claim(280.0, 313.3, "period-3"),
    Claim(313.4, 320.0, "period-1"),
    Claim(320.1, 325.0, "period-3"),
    Claim(325.0, 334.0, "chaotic"),
    Claim(335.0, 345.0, "quasi-periodic"),
    Claim(345.0, 455.0, "chaotic"),
    Claim(456.0, 475.0, "period-4"),
    Claim(476.0, 609.0, "chaotic"),
    Claim(609.2, 642.8, "period-2"),
    Claim(643.0, 730.0, "chaotic"),
    Claim(731.0, 770.6, "period-2"),
    Claim(770.7, 811.0, "periodic"),
    Claim(836.6, 909.0, "quasi-periodic/chaotic"),
    Claim(910.0, 929.0, "period-4"),
    Claim(930.0, 1000.0, "period-2"),
    Claim(1000.0, 1917.0, "periodic"),
    Claim(1917.0, 2110.0, "chaotic"),
    Claim(2110.0, 2500.0, "periodic"),
)
"""Rigid stator, Figs 4-5 (x1 against Omega)."""

STATOR_CLAIMS: tuple[Claim, ...] = (
    Claim(150.0, 330.0, "period-1"),
    Claim(331.0, 467.0, "period-2"),
    Claim(467.0, 1099.0, "period-3"),
    Claim(1100.0, 1449.0, "quasi-periodic"),
    Claim(1450.0, 1480.0, "period-5"),
    Claim(1481.0, 2500.0, "period-3"),
)
"""Stator dynamics, Figs 14-15 (y-direction); the paper adds: no chaos anywhere."""

CLAIMS = {"rigid": RIGID_CLAIMS, "dynamic": STATOR_CLAIMS}

RUB_ONSET = (226.5, 226.6)
"""Rigid stator: no rub up to 226.5 rad/s, rub from 226.6 rad/s."""


def governing_claim(claims: tuple[Claim, ...], speed: float) -> int | None:
    """Index of the statement that holds at ``speed`` (the later one where two overlap), or None in a gap."""
    hit = None
    for i, c in enumerate(claims):
        if c.lo <= speed <= c.hi:
            hit = i
    return hit


@dataclass
class ClaimScore:
    """Agreement over one stated range: ``agree`` of ``scored`` grid speeds, and what we found there."""

    claim: Claim
    scored: int
    agree: int
    found: dict[str, int]  # our label -> number of speeds

    @property
    def fraction(self) -> float | None:
        return self.agree / self.scored if self.scored else None


def our_label(regime: str | None, period_n: int | None) -> str:
    if regime == "period-n":
        return f"period-{period_n}"
    return regime or "not computed"


def score(claims: tuple[Claim, ...], speeds, regimes, period_ns) -> tuple[list[ClaimScore], int, int]:
    """Score per stated range, and the totals (agreeing, scored) over all of them (``period_ns``: the period n per speed)."""
    rows = [ClaimScore(c, 0, 0, {}) for c in claims]
    for s, regime, period_n in zip(np.asarray(speeds, dtype=float), regimes, period_ns, strict=True):
        i = governing_claim(claims, float(s))
        if i is None:
            continue
        row = rows[i]
        row.scored += 1
        row.agree += claims[i].accepts(regime, period_n)
        label = our_label(regime, period_n)
        row.found[label] = row.found.get(label, 0) + 1
    return rows, sum(r.agree for r in rows), sum(r.scored for r in rows)


def rub_mismatch(speeds, rubbing, lo: float = 100.0, hi: float = 400.0) -> float:
    """Share of grid speeds in [lo, hi] whose rub (True/False) contradicts "rub from 226.6 rad/s"."""
    s = np.asarray(speeds, dtype=float)
    r = np.asarray(rubbing, dtype=bool)
    inside = (s >= lo) & (s <= hi)
    if not inside.any():
        raise ValueError(f"no grid speed in {lo:g}-{hi:g} rad/s")
    expected = s[inside] >= RUB_ONSET[1]
    return float(np.mean(r[inside] != expected))


def rub_onset(speeds, max_relative_radius) -> float | None:
    """Lowest speed above which the disk rubs at every grid speed, interpolated on r/h = 1.

    None when the disk rubs at the lowest speed already (the onset lies below
    the grid) or never rubs; rub that stops again at a higher speed does not
    move the onset.
    """
    s = np.asarray(speeds, dtype=float)
    g = np.asarray(max_relative_radius, dtype=float) - 1.0
    if not np.isfinite(g).any():
        return None
    rubbing = g >= 0
    if rubbing[0] or not rubbing.any():
        return None
    i = int(np.argmax(rubbing))
    a, b = g[i - 1], g[i]
    if not (np.isfinite(a) and np.isfinite(b)) or b == a:
        return float(s[i])
    return float(s[i - 1] + (s[i] - s[i - 1]) * (-a) / (b - a))
