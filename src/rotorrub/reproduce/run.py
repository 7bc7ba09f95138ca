"""``rotorrub reproduce``: every figure of the paper, the scores against its claims, and the report.

Everything computed is kept: sweeps as Zarr stores under ``OUT/data``
(resumed when a run is repeated or interrupted), the numbers the report
quotes in ``OUT/findings.json``, figures as ``OUT/figNN.png``. The report
(:mod:`.report`) is rendered from ``findings.json`` alone.
"""

from __future__ import annotations

import json
import math
import time
from collections import Counter
from itertools import groupby
from pathlib import Path
from typing import Any, Callable

import numpy as np

from ..version import __version__
from ..files.outputs import check_replaceable, own_folder, remove_tree, save_figure, write_text
from ..rotor.params import load_params
from ..rotor.progress import Progress
from ..sweeps.grid import grid_range
from .claims import CLAIMS, RIGID_CLAIMS, STATOR_CLAIMS, our_label, rub_onset, score
from .plan import FIGURES, STIFF_KS, ReproducePlan, SpeedFigure, SweepFigure

FINDINGS = "findings.json"
NON_PERIODIC = ("chaotic", "quasi-periodic")
REPORT_DPI = 110  # committed with the report (docs/reproduction): readable, and a few MB in all


def _category(regime: str | None) -> str:
    return "periodic" if regime == "period-n" else (regime or "not computed")


class Reproduction:
    """One run into ``out``; :meth:`run` computes what is missing, then writes the report."""

    def __init__(self, plan: ReproducePlan, out: str | Path, workers: int | None = None,
                 say: Callable[[str], None] | None = None, progress: Progress = None) -> None:
        self.plan = plan
        self.out = Path(out)
        self.data = self.out / "data"
        own_folder(self.out, "--out", "report", signature=FINDINGS)
        self.data.mkdir(parents=True, exist_ok=True)
        self.say = say or (lambda text: None)
        self.progress = progress
        self.workers = workers
        self.pool = None
        self.findings: dict[str, Any] = {}
        self.sweeps: dict[str, Any] = {}
        self.rigid = load_params(plan.rigid_preset)
        self.stator = load_params(plan.stator_preset)
        # Sweeps resumed from an earlier run add their time to what that run recorded.
        self.earlier: dict[str, float] = {}
        previous = self.out / FINDINGS
        if previous.exists():
            doc = json.loads(previous.read_text())
            if doc.get("plan", {}).get("quick") == plan.quick:
                self.earlier = doc.get("timings", {})

    # --- computing ---------------------------------------------------------------------------------

    def _sweep(self, name: str, params, values, *, solver=None, param2=None, values2=None, log2=False):
        from ..sweeps import StoreError, sweep
        from ..files.stores import ownership as store_ownership

        path = self.data / f"{self.plan.name}-{name}.zarr"
        kw = dict(transient="auto", max_transient=self.plan.max_transient, periods=self.plan.periods,
                  lyapunov_periods=self.plan.lyapunov_periods, solver=solver, param2=param2, values2=values2,
                  log2=log2, executor=self.pool, progress=self.progress, store=path)
        t = time.perf_counter()
        before = self.earlier.get(name, 0.0) if path.exists() else 0.0
        try:
            ds = sweep(params, "speed", values, resume=path.exists(), **kw)
        except StoreError:  # settings changed since that store was made: start it again
            self.say(f"  {path.name} was made with other settings; recomputing it")
            check_replaceable(path, "--out", store_ownership)  # only a sweep store is ever deleted
            remove_tree(path)
            before, t = 0.0, time.perf_counter()
            ds = sweep(params, "speed", values, **kw)
        self.findings.setdefault("timings", {})[name] = round(before + time.perf_counter() - t, 1)
        self.sweeps[name] = ds
        return ds

    def run(self) -> dict[str, Any]:
        from ..sweeps import LocalPool

        start = time.perf_counter()
        p = self.plan
        self.findings.update(version=__version__, plan={k: v for k, v in p.__dict__.items()},
                             params={"rigid": self.rigid.to_dict(), "stator": self.stator.to_dict()})
        self.pool = LocalPool(self.workers)
        try:
            self.say(f"bifurcation sweeps ({p.name}: every {p.speed_step:g} rad/s, 100-2500 rad/s, both models)")
            self._sweep("rigid", self.rigid, grid_range(100, 2500, p.speed_step))
            self._sweep("stator", self.stator, grid_range(100, 2500, p.speed_step))
            self.say(f"Fig. 19: stiff stator ks = {STIFF_KS:.2g} N/m, every {p.stiff_step:g} rad/s")
            self._sweep("stiff", self.stator.replace(ks=STIFF_KS), grid_range(100, 1000, p.stiff_step))
            if p.assumed_step > 0:
                self.say(f"the uncalibrated presets, every {p.assumed_step:g} rad/s")
                self._sweep("assumed-rigid", load_params("paper-rigid"), grid_range(100, 2500, p.assumed_step))
                self._sweep("assumed-stator", load_params("paper-stator"), grid_range(100, 2500, p.assumed_step))
            self.say(f"design map: speed x ks, {len(p.design_ks)} stiffnesses")
            self._sweep("design", self.stator, grid_range(100, 2500, p.design_speed_step), param2="ks",
                        values2=np.asarray(p.design_ks), log2=True)
            if p.assumed_step > 0:  # the uncalibrated machine has chaos to remove: the same map for it
                self._sweep("design-assumed", load_params("paper-stator"), grid_range(100, 2500, p.design_speed_step),
                            param2="ks", values2=np.asarray(p.design_ks), log2=True)
            self._score()
            self.say("numerical robustness of the chaotic and quasi-periodic ranges")
            self._robustness()
        finally:
            self.pool.close()
        self.say("figures")
        self._figures()
        self._central_claim()
        self.say("linear rotordynamics: equilibrium, Campbell diagram, threshold, unbalance response")
        self._linear()
        lo, hi = self.plan.branch_range
        self.say(f"periodic orbits: the period-1 branch over {lo:g}-{hi:g} rad/s by continuation, with its bifurcations")
        self._branches()
        if self.plan.basin_samples > 0:
            self.say(f"basins: random starts until every 95 % interval is narrower than {self.plan.basin_width:g}, at most "
                     f"{self.plan.basin_samples} per speed and model, where chaos or coexistence was found")
            self._basins()
        self.findings["wall_s"] = round(time.perf_counter() - start, 1)
        self.findings = _json_clean(self.findings)
        write_text(self.out / FINDINGS, json.dumps(self.findings, indent=1, allow_nan=False))
        from .report import write_report

        write_report(self.out, self.findings)
        return self.findings

    # --- scoring -----------------------------------------------------------------------------------

    def _records(self, name: str) -> list[dict]:
        from ..sweeps.regimes import regime_records

        return regime_records(self.sweeps[name])

    def _score(self) -> None:
        from ..sweeps.regimes import regime_table

        tables: dict[str, Any] = {}
        pairs = [("rigid", "rigid", RIGID_CLAIMS), ("stator", "dynamic", STATOR_CLAIMS)]
        if self.plan.assumed_step > 0:
            pairs += [("assumed-rigid", "rigid", RIGID_CLAIMS), ("assumed-stator", "dynamic", STATOR_CLAIMS)]
        for name, _, claims in pairs:
            rec = self._records(name)
            rows, agree, scored = score(claims, [r["speed"] for r in rec], [r["regime"] for r in rec],
                                        [r["period"] for r in rec])
            tables[name] = {
                "rows": [{"range": r.claim.span, "paper": r.claim.label, "scored": r.scored, "agree": r.agree,
                          "found": dict(sorted(r.found.items(), key=lambda kv: -kv[1]))} for r in rows],
                "agree": agree, "scored": scored,
                "ours": regime_table(rec),
                "counts": dict(Counter(our_label(r["regime"], r["period"]) for r in rec).most_common()),
            }
            ds = self.sweeps[name]
            radius = np.where(np.asarray(ds["status"].values) == 0, np.asarray(ds["max_relative_radius"].values), np.nan)
            speeds = np.asarray(ds["speed"].values)
            tables[name]["rub_onset"] = rub_onset(speeds, radius)
            tables[name]["rub_at_lowest"] = bool(radius[0] > 1.0)
        stator_rec = self._records("stator")
        tables["stator"]["chaotic_speeds"] = [r["speed"] for r in stator_rec if r["regime"] == "chaotic"]
        self.findings["scores"] = tables
        stiff, rigid = self._records("stiff"), {r["speed"]: r for r in self._records("rigid")}
        same = [(r, rigid[r["speed"]]) for r in stiff if r["speed"] in rigid]
        common = [a["speed"] for a, _ in same]
        x_stiff = np.asarray(self.sweeps["stiff"]["poincare"].sel(state="x1", speed=common).values)
        x_rigid = np.asarray(self.sweeps["rigid"]["poincare"].sel(state="x1", speed=common).values)
        periodic_1 = [i for i, (a, b) in enumerate(same) if a["regime"] == b["regime"] == "period-n" and a["period"] == b["period"] == 1]
        diff = float(np.nanmax(np.abs(x_stiff[periodic_1] - x_rigid[periodic_1]))) if periodic_1 else None
        self.findings["fig19"] = {
            "speeds": len(same),
            "same_label": sum(our_label(a["regime"], a["period"]) == our_label(b["regime"], b["period"]) for a, b in same),
            "same_category": sum(_category(a["regime"]) == _category(b["regime"]) for a, b in same),
            "period1_speeds": len(periodic_1),
            "period1_max_x1_difference": diff,
        }
        from ..sweeps.regimes import chaos_by_value, chaos_free_sentence

        for key, name in (("design", "design"), ("design_assumed", "design-assumed")):
            if name not in self.sweeps:
                continue
            design = self.sweeps[name]
            rows = chaos_by_value(design)
            for row in rows:
                row["sag_over_h"] = self.stator.ms * self.stator.g / row["ks"] / self.stator.h
            self.findings[key] = {"rows": rows, "answer": chaos_free_sentence(design)}

    # --- robustness ----------------------------------------------------------------------------------

    def _ranges(self, name: str, with_paper: bool) -> list[tuple[float, float, str]]:
        """Chaotic/QP ranges (lo, hi, who): stated by the paper, and runs of one such regime in our sweep ``name``."""
        out = []
        if with_paper:
            claims = CLAIMS["rigid" if "rigid" in name else "dynamic"]
            out += [(c.lo, c.hi, f"paper: {c.label}") for c in claims
                    if any(lbl in NON_PERIODIC for lbl in c.label.split("/"))]
        for regime, group in groupby(self._records(name), key=lambda r: r["regime"]):
            if regime in NON_PERIODIC:
                run = list(group)
                out.append((run[0]["speed"], run[-1]["speed"], f"ours: {regime}"))
        return out

    def _robust_speeds(self, name: str, with_paper: bool, chaotic_only: bool) -> list[tuple[float, str]]:
        """Speeds inside each range: the paper's first, then our chaotic runs, then our others, longest first."""
        ranges = self._ranges(name, with_paper)
        order = {"paper": 0, "ours: chaotic": 1, "ours: quasi-periodic": 2}
        ranges = [r for r in ranges if not (chaotic_only and r[2] == "ours: quasi-periodic")]
        ranges.sort(key=lambda r: (order[r[2].split(":")[0] if r[2].startswith("paper") else r[2]], r[0] - r[1], r[0]))
        picked: dict[float, str] = {}
        k = self.plan.robust_per_range
        for lo, hi, who in ranges:
            for j in range(k):
                s = float(round(lo + (hi - lo) * (j + 1) / (k + 1)))
                if len(picked) < self.plan.robust_max and s not in picked:
                    picked[s] = f"{who} {lo:g}-{hi:g}"
        return sorted(picked.items())

    def _robustness(self) -> None:
        from ..dynamics.integrate.solvers import RK4, Auto

        p = self.plan
        configs = [(f"auto rtol {p.robust_rtol[0]:.0e}", Auto(rtol=p.robust_rtol[0], atol=p.robust_rtol[0] * 1e-2)),
                   (f"auto rtol {p.robust_rtol[1]:.0e}", Auto(rtol=p.robust_rtol[1], atol=p.robust_rtol[1] * 1e-2)),
                   (f"RK4 {p.robust_rk4[0]}/rev", RK4(steps_per_period=p.robust_rk4[0])),
                   (f"RK4 {p.robust_rk4[1]}/rev", RK4(steps_per_period=p.robust_rk4[1]))]
        out: dict[str, Any] = {"configs": [c[0] for c in configs], "points": []}
        models = [("rigid", self.rigid, True, False), ("stator", self.stator, True, False)]
        if p.assumed_step > 0:  # the uncalibrated presets: their chaos only
            models += [("assumed-rigid", load_params("paper-rigid"), False, True),
                       ("assumed-stator", load_params("paper-stator"), False, True)]
        for model, params, with_paper, chaotic_only in models:
            chosen = self._robust_speeds(model, with_paper, chaotic_only)
            if not chosen:
                continue
            speeds = np.asarray([s for s, _ in chosen])
            labels = {}
            for i, (cname, solver) in enumerate(configs):
                self._sweep(f"robust-{model}-{i}", params, speeds, solver=solver)
                labels[cname] = [our_label(r["regime"], r["period"]) for r in self._records(f"robust-{model}-{i}")]
            for k, (s, why) in enumerate(chosen):
                row = {"model": model, "speed": s, "range": why, "labels": [labels[c][k] for c, _ in configs]}
                row["verdict"] = robustness_verdict(row["labels"])
                out["points"].append(row)
        self.findings["robustness"] = out

    # --- figures -------------------------------------------------------------------------------------

    def _figures(self) -> None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from ..rotor.exponents import rotor_lyapunov
        from ..rotor.plots import plot_bifurcation, plot_map
        from ..rotor.simulation import simulate

        p = self.plan
        figs: list[dict] = []
        params = {"rigid": self.rigid, "stator": self.stator}
        for f in FIGURES:
            path = self.out / f"fig{f.number:02d}.png"
            entry: dict[str, Any] = {"number": f.number, "file": path.name, "caption": f.caption}
            if isinstance(f, SweepFigure):
                ds = self.sweeps[f.model].sel(speed=slice(f.lo, f.hi))
                fig = plot_bifurcation(ds, f.coord, None, by_regime=True)
                fig.axes[0].set_title(f"Fig. {f.number}: {fig.axes[0].get_title()}, {f.lo:g}-{f.hi:g} rad/s")
                save_figure(fig, path, dpi=REPORT_DPI)
                plt.close(fig)
            elif isinstance(f, SpeedFigure) and f.kind == "response":
                r = simulate(params[f.model], f.speed, transient=p.response_transient, periods=p.response_periods)
                fig = r.plot(None, f.coord)
                fig.suptitle(f"Fig. {f.number}: {f.caption}")
                save_figure(fig, path, dpi=REPORT_DPI)
                plt.close(fig)
                s = r.summary()
                entry["result"] = {k: s.get(k) for k in ("status", "rub_fraction", "max_relative_radius",
                                                          "max_contact_force", "min_film_thickness")}
                entry["result"]["distinct_poincare_points"] = r.distinct_poincare_points(1e-3)
            else:
                ly = rotor_lyapunov(params[f.model], f.speed, transient=p.mle_transient, periods=p.mle_periods)
                fig = ly.plot(None)
                fig.axes[0].set_title(f"Fig. {f.number}: {fig.axes[0].get_title()}")
                save_figure(fig, path, dpi=REPORT_DPI)
                plt.close(fig)
                entry["result"] = {"mle": ly.mle, "uncertainty": ly.uncertainty, "mle_per_second": ly.mle_per_second,
                                   "status": ly.status}
            figs.append(entry)
        for name, which in (("design", f"`{p.stator_preset}`"), ("design-assumed", "the uncalibrated `paper-stator`")):
            if name not in self.sweeps:
                continue
            extra = self.out / f"{name.replace('design', 'design-map')}.png"
            fig = plot_map(self.sweeps[name], None, by_regime=True)
            save_figure(fig, extra, dpi=REPORT_DPI)
            plt.close(fig)
            figs.append({"number": None, "file": extra.name,
                         "caption": f"Design map: regime over shaft speed and stator stiffness ks, {which}"})
        self.findings["figures"] = _json_clean(figs)

    # --- the central claim ---------------------------------------------------------------------------

    def _central_claim(self) -> None:
        pairs = [("central", "rigid", "stator")]
        if self.plan.assumed_step > 0:
            pairs.append(("central_assumed", "assumed-rigid", "assumed-stator"))
        for key, rigid_name, stator_name in pairs:
            rigid = {r["speed"]: r for r in self._records(rigid_name)}
            both = [(rigid[r["speed"]], r) for r in self._records(stator_name) if r["speed"] in rigid and r["speed"] >= 150]
            chaotic_rigid = [(a, b) for a, b in both if a["regime"] == "chaotic"]
            self.findings[key] = {
                "speeds": len(both),
                "rigid_chaotic": len(chaotic_rigid),
                "stator_chaotic": sum(b["regime"] == "chaotic" for _, b in both),
                "rigid_non_periodic": sum(a["regime"] in NON_PERIODIC for a, _ in both),
                "stator_non_periodic": sum(b["regime"] in NON_PERIODIC for _, b in both),
                "where_rigid_chaotic_stator_is": dict(Counter(_category(b["regime"]) for _, b in chaotic_rigid).most_common()),
            }


    # --- linear rotordynamics ----------------------------------------------------------------------

    def _linear(self) -> None:
        """Threshold, critical speeds and unbalance response of each bearing, and what they say of our bands.

        Cases: the run's two presets (by default the calibrated bearing with
        both stator models), and the uncalibrated bearing (rigid stator)
        where its sweep was run. Each
        chaotic or quasi-periodic range our sweep found is placed against the
        threshold and the critical speeds (:func:`rotorrub.rotor.linear.report.describe_band`);
        the linear clearance speed is set beside the nonlinear rub onset.
        """
        from ..rotor.linear import campbell, unbalance_response
        from ..rotor.linear.report import describe_band, summary_of
        from .claims import rub_onset

        speeds = grid_range(100, 2500, self.plan.linear_step)
        cases = [(f"{self.plan.rigid_preset} (rigid stator)", self.rigid, "rigid"),
                 (f"{self.plan.stator_preset} (stator dynamics)", self.stator, "stator")]
        if self.plan.assumed_step > 0 and self.plan.rigid_preset != "paper-rigid":
            cases.append(("paper-rigid (rigid stator, uncalibrated bearing)", load_params("paper-rigid"), "assumed-rigid"))
        out = []
        for label, params, sweep_name in cases:
            c, r = campbell(params, speeds), unbalance_response(params, speeds)
            s = summary_of(c, r)
            slug = sweep_name.replace("assumed-", "uncalibrated-")
            c.plot(self.out / f"campbell-{slug}.png")
            r.plot(self.out / f"response-{slug}.png")
            ds = self.sweeps[sweep_name]
            radius = np.where(np.asarray(ds["status"].values) == 0, np.asarray(ds["max_relative_radius"].values), np.nan)
            onset = rub_onset(ds["speed"].values, radius)
            bands = [(lo, hi, who.removeprefix("ours: ")) for lo, hi, who in self._ranges(sweep_name, with_paper=False)]
            out.append({"label": label, "slug": slug, "summary": s, "rub_onset": onset,
                        "bands": [{"from": lo, "to": hi, "regime": what, "linear": describe_band(s, lo, hi)}
                                  for lo, hi, what in bands]})
        self.findings["linear"] = {"speed_step": self.plan.linear_step, "cases": out}


    # --- periodic orbits and basins ------------------------------------------------------------------

    def _branch_cases(self) -> list[tuple[str, Any]]:
        cases = [("rigid", self.rigid), ("stator", self.stator)]
        if self.plan.assumed_step > 0:
            cases += [("assumed-rigid", load_params("paper-rigid")), ("assumed-stator", load_params("paper-stator"))]
        return cases

    def _branches(self) -> None:
        """The period-1 orbit followed in speed (pseudo-arclength, Floquet multipliers) for each model.

        Every bifurcation is listed with its speed beside the nearest
        transition speed the paper states (docs/model.md section 7: the bounds of
        its ranges), and the speeds where a stable orbit coexists with what
        the sweep from rest found are marked (:func:`rotorrub.rotor.orbits.branch_findings`).
        """
        from ..rotor.orbits import branch_findings, rotor_branch

        lo, hi = self.plan.branch_range
        out = {}
        for name, params in self._branch_cases():
            t = time.perf_counter()
            branch = rotor_branch(params, "speed", start=lo, to=hi, switch=self.plan.branch_switch)
            found = branch_findings(branch, self.sweeps[name])
            bounds = sorted({c.lo for c in CLAIMS["rigid" if "rigid" in name else "dynamic"]} - {100.0, 150.0})
            for b in found["bifurcations"]:
                near = min(bounds, key=lambda x: abs(x - b["value"])) if bounds else None
                b["paper_transition"] = near
            branch.plot(self.out / f"branches-{name}.png", background=self.sweeps[name])
            found["wall_s"] = round(time.perf_counter() - t, 1)
            out[name] = found
        self.findings["branches"] = {"range": [lo, hi], "switch": self.plan.branch_switch, "models": out}

    def _basin_speeds(self, rigid_name: str, stator_name: str) -> list[float]:
        """Speeds (on the basin grid) where classify from rest finds chaos in either model, or a stable orbit coexists."""
        step = self.plan.basin_step
        picked = set()
        for name in (rigid_name, stator_name):
            picked |= {round(r["speed"] / step) * step for r in self._records(name) if r["regime"] == "chaotic"}
            co = self.findings.get("branches", {}).get("models", {}).get(name, {}).get("coexisting") or []
            picked |= {round(c["speed"] / step) * step for c in co}
        speeds = sorted(s for s in picked if 100.0 <= s <= 2500.0)
        if len(speeds) > self.plan.basin_max_speeds:  # evenly thinned, ends kept
            idx = np.linspace(0, len(speeds) - 1, self.plan.basin_max_speeds).round().astype(int)
            speeds = [speeds[i] for i in sorted(set(idx))]
        return speeds

    def _basins(self) -> None:
        """The central claim on basins: rigid stator against stator dynamics, speed by speed, with a test.

        Per bearing: the fractions drawn to the plan's width (at most ``basin_samples`` starts per speed
        and model), the verdict of :func:`rotorrub.reproduce.verdict.compare_models` with the sweeps'
        classify-from-rest labels, the fractions over speed in one figure, and basin slices (disk
        x1-y1, at rest otherwise) at the ``basin_slices`` speeds where the chaotic fractions differ most.
        """
        from .basins_claim import central_claim_basins
        from ..sweeps import LocalPool

        p = self.plan
        pairs = [("calibrated", "rigid", "stator", self.rigid, self.stator)]
        if p.assumed_step > 0:
            pairs.append(("uncalibrated", "assumed-rigid", "assumed-stator", load_params("paper-rigid"),
                          load_params("paper-stator")))
        out = {}
        pool = LocalPool(self.workers)
        try:
            for label, rn, sn, rp, sp in pairs:
                speeds = self._basin_speeds(rn, sn)
                if not speeds:
                    out[label] = {"speeds": [], "verdict": "no speed with chaos or a coexisting orbit: nothing to compare"}
                    continue
                t = time.perf_counter()
                models = {"rigid stator": rp, "stator dynamics": sp}
                labels = {"rigid stator": self._records(rn), "stator dynamics": self._records(sn)}
                res = central_claim_basins(models, speeds, samples=p.basin_samples, width=p.basin_width,
                                           batch=p.basin_batch, seed=0, labels=labels, transient=p.basin_transient,
                                           periods=p.basin_periods, lyapunov_periods=p.basin_lyapunov_periods,
                                           executor=pool)
                res["labels"] = {m: [{k: r[k] for k in ("speed", "regime", "period")} for r in recs]
                                 for m, recs in labels.items()}
                res["figure"] = self._basin_fractions_figure(label, res)
                res["slices"] = self._basin_slices(label, models, res, pool)
                res["wall_s"] = round(time.perf_counter() - t, 1)
                out[label] = res
        finally:
            pool.close()
        self.findings["basins"] = out

    def _basin_fractions_figure(self, label: str, res: dict[str, Any]) -> str:
        """Both models' chaotic and non-periodic fractions over speed with their 95 % bands, over the labels."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from ..rotor.plots.basins import plot_fraction_comparison

        name = f"basins-fractions-{label}.png"
        fig = plot_fraction_comparison(res, f"Basin fractions, rigid stator against stator dynamics ({label} bearing)")
        save_figure(fig, self.out / name, dpi=REPORT_DPI)
        plt.close(fig)
        return name

    def _basin_slices(self, label: str, models: dict[str, Any], res: dict[str, Any], pool) -> dict[str, Any]:
        """Basin slices (disk x1-y1 over the claim's box, at rest otherwise) of both models, side by side, at
        the speeds where their chaotic fractions differ most (by the size of the difference)."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from ..rotor.basins import rotor_basins
        from ..rotor.plots.basins import plot_basin_pairs
        from ..rotor.specs.basins import DEFAULT_BOX

        p = self.plan
        comp = next(iter(res["comparisons"].values()))
        ranked = sorted(comp["speeds"], key=lambda r: -abs(r["chaotic"]["difference"] or 0.0))
        chosen = sorted(r["speed"] for r in ranked[: p.basin_slices])
        if not chosen:
            return {"speeds": [], "file": None}
        n = p.basin_slice_points
        grid = {k: (lo, hi, n) for k, (lo, hi) in DEFAULT_BOX.items()}
        results = {m: [rotor_basins(params, w, grid=grid, transient=p.basin_transient, periods=p.basin_periods,
                                    lyapunov_periods=p.basin_lyapunov_periods, executor=pool) for w in chosen]
                   for m, params in models.items()}
        name = f"basins-slices-{label}.png"
        fig = plot_basin_pairs(results, f"Basin slices, disk x1-y1 at rest otherwise ({label} bearing)")
        save_figure(fig, self.out / name, dpi=REPORT_DPI)
        plt.close(fig)
        def brief(r) -> dict[str, Any]:
            s = r.summary()
            return {"speed": r.speed, "unresolved": s["unresolved"]["fraction"], "failed": s["failed"]["fraction"],
                    "attractors": [{k: a[k] for k in ("id", "regime", "period", "fraction")} for a in s["attractors"]]}

        fractions = {m: [brief(r) for r in rs] for m, rs in results.items()}
        return {"speeds": chosen, "points": n, "file": name, "fractions": fractions}


def robustness_verdict(labels: list[str]) -> str:
    """Verdict on one speed's labels under (coarse tol, fine tol, coarse RK4, fine RK4).

    "survives": the same chaotic or quasi-periodic label under all four;
    "numerical artifact": chaotic or quasi-periodic with a coarse setting,
    periodic under both refinements; "<kind> under every method" when all
    agree on another kind; "method-dependent" otherwise.
    """
    kinds = ["periodic" if lbl.startswith("period-") else lbl for lbl in labels]
    if len(set(kinds)) == 1:
        return "survives" if kinds[0] in NON_PERIODIC else f"{kinds[0]} under every method"
    if (kinds[0] in NON_PERIODIC or kinds[2] in NON_PERIODIC) and kinds[1] == kinds[3] == "periodic":
        return "numerical artifact (vanishes under refinement)"
    return "method-dependent"


def _json_clean(obj):
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _json_clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_clean(v) for v in obj]
    if isinstance(obj, np.generic):
        return _json_clean(obj.item())
    return obj
