"""Calibrating what the paper leaves out: bearing clearance ``c`` and oil viscosity ``mu``.

The paper prints no bearing data, and with the values assumed in the
presets the disk already rubs at 100 rad/s, where the paper reports no rub
below 226.6 rad/s (docs/model.md section 6). The search, in two stages:

1. **Rub onset** on a grid of (c, mu): a fresh speed sweep over
   100-400 rad/s (``rub_step`` apart). Its score ``rub_mismatch`` is the
   share of those speeds where rub (max |disk - stator| > h) contradicts
   "no rub up to 226.5 rad/s, rub from 226.6 rad/s".
2. **Regime sequence** for the ``top`` candidates of stage 1 (lowest
   ``rub_mismatch``, ties by the onset nearer 226.6): classified sweeps of
   both models over the paper's ranges, scored against docs/model.md section 7
   by the rules of :mod:`.claims`. The objective (lower is better) is

   ``J = rub_mismatch + (1 - A_rigid) + (1 - A_stator)``

   with ``A`` the share of scored speeds that agree. The best ``J`` wins.

``mu`` and ``c`` are the two unknowns (the paper gives no bearing data); ``R`` and ``L``
stay at the preset values: the film force scales with ``mu R L^3 / c^2``
at a given dimensionless journal position, so ``mu`` stands in for them
there (though not for the clearance ``c``, which also scales the
journal's position).

Every evaluated candidate is appended to ``calibration.json`` as soon as
it is done, so an interrupted search continues where it stopped.
"""

from __future__ import annotations

import json
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..rotor.params import ParameterError, load_params
from ..sweeps.grid import grid_range
from ..files.outputs import own_folder, write_text
from .claims import RIGID_CLAIMS, STATOR_CLAIMS, rub_mismatch, rub_onset, score

RESULT_FILE = "calibration.json"


# The largest candidate values that describe a journal bearing at all: a clearance of the journal's
# own radius (R = 25 mm in the paper's presets) leaves no film, and a viscosity of 10 Pa s is a
# bitumen, not a lubricating oil (ISO VG 1500 gear oil is about 1.5 Pa s at 40 C).
CANDIDATE_BOUND = {"c_values": 25e-3, "mu_values": 10.0}


@dataclass(frozen=True)
class CalibrationPlan:
    """The search: grids (SI units) and the numerical settings of each stage."""

    c_values: tuple[float, ...] = (0.04e-3, 0.05e-3, 0.06e-3, 0.07e-3, 0.08e-3, 0.09e-3, 0.10e-3, 0.11e-3, 0.13e-3)  # m
    mu_values: tuple[float, ...] = (0.006, 0.009, 0.013, 0.018, 0.027, 0.04, 0.06)  # Pa s
    rub_step: float = 10.0  # rad/s, stage 1 speed spacing over 100-400 rad/s
    rub_transient: int = 200  # most revolutions discarded (auto) in stage 1
    top: int = 6  # candidates carried to stage 2
    rigid_step: float = 20.0  # rad/s, stage 2 grid of the rigid model, 100-2500 rad/s
    stator_step: float = 25.0  # rad/s, stage 2 grid of the stator model, 150-2500 rad/s
    max_transient: int = 300
    periods: int = 60
    lyapunov_periods: int = 150
    rigid_preset: str = "paper-rigid"
    stator_preset: str = "paper-stator"

    def __post_init__(self) -> None:
        from ..rotor.specs import check_count, check_positive

        for name, unit in (("c_values", "m"), ("mu_values", "Pa s")):
            v = getattr(self, name)
            if not v:
                raise ParameterError(f"{name}: need at least one value [{unit}]")
            for x in v:
                check_positive(name, x, at_most=CANDIDATE_BOUND[name], unit=unit)
        for name, span in (("rub_step", 300.0), ("rigid_step", 2400.0), ("stator_step", 2350.0)):
            check_positive(name, getattr(self, name), at_most=span, unit="rad/s (the width of its speed range)")
        check_count("top", self.top, 1, high=len(self.c_values) * len(self.mu_values),
                    hint=" (at most the number of candidates, len(--c) x len(--mu))")

    def settings(self) -> dict[str, Any]:
        """Everything but the grids: results made with other settings are not mixed."""
        d = asdict(self)
        d.pop("c_values")
        d.pop("mu_values")
        return d


@dataclass
class Candidate:
    c: float  # m
    mu: float  # Pa s
    rub_mismatch: float | None = None
    rub_onset: float | None = None  # rad/s; None: rubs already at 100 rad/s, or never up to 400
    rub_at_lowest: bool | None = None
    rigid_agreement: float | None = None
    stator_agreement: float | None = None
    rigid_chaotic_share: float | None = None
    stator_chaotic_share: float | None = None
    objective: float | None = None
    seconds: dict[str, float] = field(default_factory=dict)

    @property
    def key(self) -> str:
        return f"c={self.c:.6g},mu={self.mu:.6g}"


def _regimes(ds) -> tuple[list, list]:
    """Regime and period n of each point of a classified store."""
    from ..sweeps.regimes import regime_records

    rec = regime_records(ds)
    return [r["regime"] for r in rec], [r["period"] for r in rec]


class Calibration:
    """A resumable search; ``run()`` does what is missing and returns the ranked candidates."""

    def __init__(self, plan: CalibrationPlan, out: str | Path, executor=None, say: Callable[[str], None] | None = None) -> None:
        self.plan = plan
        self.out = Path(out)
        own_folder(self.out, "--out", "calibration", signature=RESULT_FILE)
        self.executor = executor
        self.say = say or (lambda text: None)
        self.done: dict[str, Candidate] = {}
        path = self.out / RESULT_FILE
        if path.exists():
            doc = json.loads(path.read_text())
            if doc.get("settings") != plan.settings():
                raise ParameterError(f"{path}: made with other settings; use another --out or remove it")
            self.done = {c.key: c for c in (Candidate(**d) for d in doc["candidates"])}

    def _save(self, best: Candidate | None = None) -> None:
        doc = {"settings": self.plan.settings(), "c_values": list(self.plan.c_values),
               "mu_values": list(self.plan.mu_values), "objective": "J = rub_mismatch + (1 - A_rigid) + (1 - A_stator)",
               "candidates": [asdict(c) for c in self.done.values()],
               "best": None if best is None else asdict(best)}
        write_text(self.out / RESULT_FILE, json.dumps(doc, indent=1, allow_nan=False))

    def _sweep(self, preset: str, cand: Candidate, speeds, **kw):
        from ..sweeps import sweep

        p = load_params(preset, c=cand.c, mu=cand.mu)
        return sweep(p, "speed", speeds, executor=self.executor, **kw)

    def rub_stage(self, cand: Candidate) -> None:
        t = time.perf_counter()
        speeds = grid_range(100.0, 400.0, self.plan.rub_step)
        ds = self._sweep(self.plan.rigid_preset, cand, speeds, transient="auto", max_transient=self.plan.rub_transient,
                         periods=30)
        radius = np.asarray(ds["max_relative_radius"].values)
        ok = np.asarray(ds["status"].values) == 0
        rubbing = np.where(ok, radius > 1.0, True)  # a failed bearing counts as "not the paper's machine"
        cand.rub_mismatch = rub_mismatch(speeds, rubbing)
        cand.rub_onset = rub_onset(speeds, np.where(ok, radius, np.nan))
        cand.rub_at_lowest = bool(rubbing[0])
        cand.seconds["rub"] = round(time.perf_counter() - t, 1)

    def regime_stage(self, cand: Candidate) -> None:
        t = time.perf_counter()
        common = dict(transient="auto", max_transient=self.plan.max_transient, periods=self.plan.periods,
                      lyapunov_periods=self.plan.lyapunov_periods)
        for model, preset, lo, step, claims in (("rigid", self.plan.rigid_preset, 100.0, self.plan.rigid_step, RIGID_CLAIMS),
                                                ("stator", self.plan.stator_preset, 150.0, self.plan.stator_step, STATOR_CLAIMS)):
            speeds = grid_range(lo, 2500.0, step)
            regimes, period_ns = _regimes(self._sweep(preset, cand, speeds, **common))
            _, agree, scored = score(claims, speeds, regimes, period_ns)
            setattr(cand, f"{model}_agreement", agree / scored)
            setattr(cand, f"{model}_chaotic_share", float(np.mean([r == "chaotic" for r in regimes])))
        cand.objective = cand.rub_mismatch + (1 - cand.rigid_agreement) + (1 - cand.stator_agreement)
        cand.seconds["regimes"] = round(time.perf_counter() - t, 1)

    def run(self) -> list[Candidate]:
        grid = [Candidate(c, mu) for c in self.plan.c_values for mu in self.plan.mu_values]
        for i, cand in enumerate(grid):
            if cand.key in self.done:
                continue
            self.rub_stage(cand)
            self.done[cand.key] = cand
            self._save()
            self.say(f"rub stage {i + 1}/{len(grid)}: c {cand.c * 1e3:.3g} mm, mu {cand.mu:.3g} Pa s: "
                     f"mismatch {cand.rub_mismatch:.2f}, onset {_onset_text(cand)}")
        ranked = sorted((self.done[c.key] for c in grid), key=_rub_rank)
        for i, cand in enumerate(ranked[: self.plan.top]):
            if cand.objective is None:
                self.regime_stage(cand)
                self._save()
            self.say(f"regime stage {i + 1}/{self.plan.top}: c {cand.c * 1e3:.3g} mm, mu {cand.mu:.3g} Pa s: "
                     f"A_rigid {cand.rigid_agreement:.2f}, A_stator {cand.stator_agreement:.2f}, J {cand.objective:.3f}")
        finished = sorted((c for c in ranked if c.objective is not None), key=lambda c: c.objective)
        self._save(finished[0])
        return finished


def _rub_rank(c: Candidate) -> tuple[float, float]:
    onset = c.rub_onset if c.rub_onset is not None else (100.0 if c.rub_at_lowest else 400.0)
    return (c.rub_mismatch, abs(onset - 226.55))


def _onset_text(c: Candidate) -> str:
    if c.rub_onset is not None:
        return f"{c.rub_onset:.1f} rad/s"
    return "below 100 rad/s" if c.rub_at_lowest else "above 400 rad/s"


def preset_text(base: str, best: Candidate, note: str) -> str:
    """TOML of a calibrated preset: ``base`` with the calibrated c and mu."""
    return f"""# {base}-calibrated: {base} with c and mu calibrated against the paper's claims (rotorrub calibrate).
# The bearing clearance c and oil viscosity mu, which the paper does not give, are
# those found by `rotorrub calibrate` (rotorrub.reproduce.calibrate; every candidate
# in docs/reproduction/calibration/calibration.json). {note}
# Every value is an SI float; the unit stands in the comment beside it.
extends = "{base}"

[bearing]
# CALIBRATED (not printed in the paper): the best of the searched grid by
# J = rub_mismatch + (1 - A_rigid) + (1 - A_stator) = {best.objective:.3f}
# (rub mismatch {best.rub_mismatch:.2f}, rub onset {_onset_text(best)},
# regime agreement rigid {best.rigid_agreement:.2f}, stator {best.stator_agreement:.2f}).
c = {best.c!r}           # m       bearing radial clearance
mu = {best.mu!r}          # Pa s    oil dynamic viscosity
"""
