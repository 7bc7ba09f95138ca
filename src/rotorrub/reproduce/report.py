"""The reproduction report: ``REPORT.md`` and a self-contained ``index.html``, from ``findings.json``.

One list of blocks (headings, paragraphs, tables, figures, preformatted
text) is rendered twice, so the two files always say the same. The HTML
embeds the figures (base64), so it reads offline as a single file.
"""

from __future__ import annotations

import base64
import html
import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..rotor.params.schema import FIELDS
from .claims import RUB_ONSET
from ..files.outputs import write_text

SOURCES = {
    "m1": "Table 1", "m2": "Table 1", "c1": "Table 1", "c2": "Table 1", "ks1": "Table 1", "r0": "Table 1",
    "beta": "Table 1", "em": "Table 1", "h": "Table 1", "g": "Table 1", "f": "Table 1",
    "ms": "Table 2", "cs": "Table 2", "ks": "Table 2",
    "k": "ASSUMPTION: Table 1 prints 2.5e4 N/m, which puts the disk mode at 28 rad/s, over-damped, and sags the disk "
         "12.5 mm through a 0.11 mm clearance; the cited literature uses 2.5e7 N/m (docs/model.md section 6)",
    "R": "ASSUMPTION: not in the paper; a value common in the works it cites",
    "L": "ASSUMPTION: not in the paper; a value common in the works it cites",
    "c": "not in the paper",
    "mu": "not in the paper",
    "max_eccentricity": "ours: journal eccentricity counted as bearing failure (a numerical guard)",
    "stator": "the model (rigid stator, paper section 2-1; dynamic, section 2-2)",
    "bearing": "oil-film: the Capone short-bearing model of the paper (docs/model.md section 4)",
}

ASSUMPTIONS = [
    "Shaft stiffness k = 2.5e7 N/m, not the printed 2.5e4 N/m (docs/model.md section 6: the printed value gives another "
    "machine; the uncalibrated comparison is the same as the presets').",
    "Bearing radius R = 25 mm and length L = 12 mm: values common in the cited works; the paper gives none.",
    "Bearing clearance c and viscosity mu: calibrated against the paper's rub onset and regime sequence "
    "(section Calibration), because the paper gives neither.",
    "The bow force k r0 acts on the disk alone, and the stator carries its own weight on its spring (sags ms g/ks), "
    "exactly as the paper's equations print them (docs/model.md section 2).",
    "Initial state: disk, journal (and stator) at rest at their centres; the paper gives none.",
    "Fig. 19 uses ks = 7.5e10 N/m as its caption says; the text's 7.5e6 is the Table 2 value, not a stiff stator.",
    "Figs 14-15 are split at 1000 rad/s like Figs 4-5 (the paper does not say where) and show y1, the disk's "
    "y-direction (the paper: 'in the y-direction').",
    "The paper integrates with 'fourth order Runge-Kutta with variable time step'; we use our adaptive "
    "Dormand-Prince / Rosenbrock switching method (section Numerics), and recheck with fixed-step RK4 "
    "(section Numerical robustness).",
]


@dataclass
class Block:
    kind: str  # "h1", "h2", "h3", "p", "list", "table", "figure", "pre"
    content: Any


def _inline_html(text: str) -> str:
    out = html.escape(text)
    out = re.sub(r"`([^`]+)`", r"<code>\1</code>", out)
    out = re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", out)
    return re.sub(r"\[([^\]]+)\]\(([^)]+)\)", r'<a href="\2">\1</a>', out)


def render_markdown(blocks: list[Block]) -> str:
    lines: list[str] = []
    for b in blocks:
        if b.kind in ("h1", "h2", "h3"):
            lines += ["#" * int(b.kind[1]) + " " + b.content, ""]
        elif b.kind == "p":
            lines += [b.content, ""]
        elif b.kind == "list":
            lines += [f"- {item}" for item in b.content] + [""]
        elif b.kind == "table":
            head, rows = b.content
            lines.append("| " + " | ".join(head) + " |")
            lines.append("|" + "|".join("---" for _ in head) + "|")
            lines += ["| " + " | ".join(str(c).replace("|", "/") for c in row) + " |" for row in rows]
            lines.append("")
        elif b.kind == "figure":
            file, caption = b.content
            lines += [f"![{caption}]({file})", "", f"*{caption}*", ""]
        elif b.kind == "pre":
            lines += ["```", b.content.rstrip("\n"), "```", ""]
    return "\n".join(lines)


def render_html(blocks: list[Block], folder: Path, title: str) -> str:
    parts = [f"<!doctype html><html lang='en'><head><meta charset='utf-8'><title>{html.escape(title)}</title>",
             "<style>body{font-family:system-ui,sans-serif;max-width:70em;margin:2em auto;padding:0 1em;line-height:1.45}"
             "table{border-collapse:collapse;margin:1em 0;font-size:90%}td,th{border:1px solid #ccc;padding:.25em .5em;"
             "text-align:left;vertical-align:top}th{background:#f3f3f3}img{max-width:100%}figure{margin:1.5em 0}"
             "figcaption{font-style:italic}pre{background:#f6f6f6;padding:.6em;overflow-x:auto;font-size:85%}</style>",
             "</head><body>"]
    for b in blocks:
        if b.kind in ("h1", "h2", "h3"):
            parts.append(f"<{b.kind}>{_inline_html(b.content)}</{b.kind}>")
        elif b.kind == "p":
            parts.append(f"<p>{_inline_html(b.content)}</p>")
        elif b.kind == "list":
            parts.append("<ul>" + "".join(f"<li>{_inline_html(i)}</li>" for i in b.content) + "</ul>")
        elif b.kind == "table":
            head, rows = b.content
            parts.append("<table><tr>" + "".join(f"<th>{_inline_html(h)}</th>" for h in head) + "</tr>"
                         + "".join("<tr>" + "".join(f"<td>{_inline_html(str(c))}</td>" for c in row) + "</tr>" for row in rows)
                         + "</table>")
        elif b.kind == "figure":
            file, caption = b.content
            path = folder / file
            src = (f"data:image/png;base64,{base64.b64encode(path.read_bytes()).decode()}" if path.exists() else file)
            parts.append(f"<figure><img src='{src}' alt='{html.escape(caption)}'><figcaption>{_inline_html(caption)}"
                         "</figcaption></figure>")
        elif b.kind == "pre":
            parts.append(f"<pre>{html.escape(b.content)}</pre>")
    parts.append("</body></html>")
    return "\n".join(parts)


def _pct(a: int, n: int) -> str:
    return f"{a}/{n} = {100 * a / n:.0f} %" if n else "-"


def _fmt(v: Any, spec: str = ".4g") -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return format(v, spec)
    return str(v)


def found_text(found: dict[str, int]) -> str:
    """Every regime found over a stated range with its count of speeds, the most frequent first."""
    ranked = sorted(found.items(), key=lambda kv: (-kv[1], kv[0]))
    return ", ".join(f"{k} {v}" for k, v in ranked) or "-"


def _onset(t: dict) -> str:
    if t["rub_onset"] is not None:
        return f"{t['rub_onset']:.1f} rad/s"
    return "below the grid (rubs at 100 rad/s)" if t["rub_at_lowest"] else "none on the grid"


def _design_table(design: dict[str, Any]) -> tuple[list[str], list[list]]:
    return (["ks [N/m]", "sag ms g/ks / h", "chaotic speeds", "unsettled", "of"],
            [[f"{r['ks']:.3g}", f"{r['sag_over_h']:.2f}", r["chaotic"], r["unsettled"], r["points"]] for r in design["rows"]])


def _central_assumed(f: dict[str, Any]) -> str:
    c = f.get("central_assumed")
    if not c:
        return ""
    where = ", ".join(f"{k} {v}" for k, v in c["where_rigid_chaotic_stator_is"].items()) or "-"
    return (f" With the uncalibrated presets (every {f['plan']['assumed_step']:g} rad/s, {c['speeds']} speeds): rigid "
            f"{c['rigid_chaotic']} chaotic, stator dynamics {c['stator_chaotic']}; where the rigid stator is chaotic "
            f"the stator model is: {where}.")


def _calibration_source(folder: Path) -> str:
    """The sentence that points to the search's candidates: a link only when the report folder holds them.

    ``reproduce`` does not run the search (it uses the calibrated presets),
    so ``calibration/calibration.json`` exists only where one was put there.
    """
    if (folder / "calibration" / "calibration.json").exists():
        return "Every candidate and its scores: [calibration/calibration.json](calibration/calibration.json)."
    return ("This run did not repeat the search (it uses the calibrated presets); "
            "`rotorrub calibrate --out calibration/` redoes it and writes every candidate and its scores.")


def _linear_blocks(lin: dict[str, Any]) -> list[Block]:
    """The linear rotordynamics section: each bearing's threshold, critical speeds and clearance speed, and our bands placed against them."""
    B = Block

    def crit(s):
        return ", ".join(f"{c:.0f}" for c in s["critical_speeds"]) or "none"

    def clear(s):
        if s.get("clearance_at_start"):
            return "at or below 100 rad/s"
        return "not reached" if s["clearance_speed"] is None else f"{s['clearance_speed']:.1f}"

    rows = []
    for case in lin["cases"]:
        s, th = case["summary"], case["summary"]["threshold"]
        rows.append([case["label"], "none" if th is None else f"{th['speed']:.1f}",
                     "" if th is None else f"{th['frequency_ratio']:.3f}X", crit(s), clear(s), _fmt(case["rub_onset"], ".1f")])
    blocks = [B("h2", "Linear rotordynamics: threshold, critical speeds, unbalance response"),
              B("p", "The rotor linearised about its static equilibrium under gravity (no unbalance, no bow; rub left "
                     "out: film coefficients from the model's analytic Jacobian), every "
                     f"{lin['speed_step']:g} rad/s over 100-2500 rad/s (`rotorrub campbell`, `rotorrub response`). "
                     "Threshold: the lowest speed where a mode's damping crosses zero (oil whirl/whip onset). "
                     "Critical speeds: a damped natural frequency equals the running speed. Clearance speed: where the "
                     "linear unbalance orbit of the disk first reaches the rub clearance h, beside the rub onset the "
                     "nonlinear sweep finds."),
              B("table", (["case", "threshold [rad/s]", "whirl ratio", "critical speeds [rad/s]",
                           "linear clearance speed [rad/s]", "nonlinear rub onset [rad/s]"], rows))]
    named = [f"{case['label']}, {b['from']:g}-{b['to']:g} rad/s ({b['regime']}): {b['linear']}"
             for case in lin["cases"] for b in case["bands"]]
    if named:
        blocks += [B("p", "What the linear results make of the chaotic and quasi-periodic bands our sweeps found:"),
                   B("list", named)]
    for case in lin["cases"]:
        blocks += [B("figure", (f"campbell-{case['slug']}.png", f"Campbell diagram, log decrement and bearing coefficients: {case['label']}")),
                   B("figure", (f"response-{case['slug']}.png", f"Unbalance response (Bode, polar): {case['label']}"))]
    return blocks


MODEL_LABELS = {"rigid": "rigid stator (calibrated)", "stator": "stator dynamics (calibrated)",
                "assumed-rigid": "rigid stator (uncalibrated)", "assumed-stator": "stator dynamics (uncalibrated)"}


def _branch_blocks(br: dict[str, Any]) -> list[Block]:
    """Periodic orbits: every bifurcation of the period-1 branch beside the paper's nearest stated transition."""
    B = Block
    lo, hi = br["range"]
    blocks = [B("h2", "Periodic orbits: the period-1 branch and its bifurcations"),
              B("p", f"The period-1 orbit followed in speed over {lo:g}-{hi:g} rad/s by pseudo-arclength continuation "
                     "with its Floquet multipliers (`rotorrub continue`), "
                     + ("period-doubled branches followed too; " if br["switch"] else "no branch switching (quick run); ")
                     + "each bifurcation located to 1e-6 relative in speed. Beside each: the nearest transition speed "
                       "the paper states (a bound of one of its ranges, docs/model.md section 7). A stable orbit "
                       "'coexists' at a sweep speed when none of the Poincare points found from rest lies on it.")]
    for name, m in br["models"].items():
        rows = [[b["kind"], f"{b['value']:.2f}", b["n"], _fmt(b.get("paper_transition"), ".1f"), b.get("detail") or ""]
                for b in m["bifurcations"]]
        co = m.get("coexisting") or []
        co_speeds = ", ".join(f"{c['speed']:g}" for c in co[:12]) + (" ..." if len(co) > 12 else "")
        blocks += [B("h3", MODEL_LABELS.get(name, name)),
                   B("table", (["bifurcation", "speed [rad/s]", "period n", "paper's nearest transition [rad/s]", "detail"],
                               rows or [["none found", "", "", "", ""]])),
                   B("p", (f"A stable orbit coexists with the motion from rest at {len(co)} sweep speeds"
                           + (f" ({co_speeds} rad/s)." if co else ".")) + f" Branch computed in {m.get('wall_s', 0):g} s."),
                   B("figure", (f"branches-{name}.png", f"Period-1 branch (stable solid, unstable dashed, bifurcations "
                                                        f"marked) over the bifurcation diagram: {MODEL_LABELS.get(name, name)}"))]
    return blocks


def _claim_cell(cell: dict[str, Any]) -> str:
    """A model's cell; a findings file written before the categories were recorded keeps its old cell."""
    if "categories" not in cell:
        return f"{cell['chaotic_fraction']:.2f} +- {cell['uncertainty']:.2f} ({cell['attractors']})"
    from .basins_claim import claim_cell

    return f"{claim_cell(cell)} ({cell['attractors']})"


def _starts_cell(cell: dict[str, Any]) -> str:
    """How many starts a model's cell drew, and whether its intervals reached the stated width."""
    drawn = cell.get("sampling")
    if not drawn or drawn.get("width") is None:
        return f"{cell['starts']} starts"
    reached = "width reached" if drawn["width_reached"] else f"width not reached (widest {drawn['widest']:.2f})"
    return f"{cell['starts']} starts, {reached}"


def _difference(t: dict[str, Any]) -> str:
    if t.get("difference") is None:
        return "-"
    lo, hi = t["interval"]
    return f"{t['difference']:+.2f} [{lo:+.2f}, {hi:+.2f}], p = {t['p_holm']:.2g}"


def _basin_blocks(bas: dict[str, Any]) -> list[Block]:
    """The central claim on basins: the fractions of both models, their difference with a test, the verdict."""
    B = Block
    blocks = [B("h2", "The central claim on basins of attraction"),
              B("p", "At each speed where `classify` from rest finds chaos in either model (every 10 rad/s), or where "
                     "a stable orbit coexists with it, random starts (disk position x1, y1 in [-1.5, 1.5] h, at rest "
                     "otherwise; each model its own seeded stream, so the two samples are independent) are sorted "
                     "into attractors (`rotorrub basins`). Starts are drawn in batches until every category's 95 % "
                     "Wilson interval is narrower than the stated width, up to a cap; each cell says how many were "
                     "drawn and whether the width was reached. A cell gives the model's chaotic fraction and then "
                     "every other category its starts fell in (period n, quasi-periodic, unresolved, failed with its "
                     "kind), each with its 95 % Wilson interval [low, high], and the number of attractors in "
                     "parentheses; a speed where no start settled on an attractor says so: it is not a speed "
                     "without chaos. The differences are stator dynamics minus rigid stator, with their 95 % "
                     "Newcombe interval and the p value of the two-sided Fisher exact test (exact at the small and "
                     "zero counts found here, and conservative), Holm-adjusted over the speeds of the bearing; "
                     "only differences significant at the family-wise level 0.05 count. Where the model with less "
                     "chaos is, from rest, at a periodic orbit inside its own chaotic band (a run of non-chaotic "
                     "labels at most 100 rad/s wide between chaotic ones), the speed is a periodic window of that "
                     "model, not chaos removed or added. Non-periodic: starts on any attractor that is not a "
                     "periodic orbit (chaotic or quasi-periodic).")]
    for label, res in bas.items():
        blocks.append(B("h3", f"{label} bearing"))
        if not res.get("speeds"):
            blocks.append(B("p", res["verdict"]))
            continue
        models = [k for k in res["rows"][0] if k != "speed"]
        comp = next(iter(res.get("comparisons", {}).values()), None)
        if comp is None:  # a findings file written before the test: its rows and verdict as they were
            rows = [[f"{r['speed']:g}"] + [_claim_cell(r[k]) for k in models] for r in res["rows"]]
            blocks += [B("table", (["speed [rad/s]"] + [f"{k}: fractions by category (attractors)" for k in models], rows)),
                       B("p", f"**Verdict:** {res['verdict']}")]
            continue
        drawn = res["sampling"]
        blocks.append(B("p", f"Starts per speed and model: batches of {drawn['batch']} until every 95 % interval is "
                             f"narrower than {drawn['width']:g}, at most {drawn['cap']} (seed {drawn['seed']})."
                        if drawn["width"] is not None else
                        f"Starts per speed and model: exactly {drawn['cap']} (seed {drawn['seed']})."))
        head = (["speed [rad/s]", "from rest"] + [f"{k}: fractions by category (attractors); starts" for k in models]
                + ["chaotic: difference [95 %], Holm p", "non-periodic: difference [95 %], Holm p", "outcome"])
        rows = []
        for r, c in zip(res["rows"], comp["speeds"], strict=True):
            rest = " / ".join(str(c["rest"].get(k) or "-") for k in models)
            rows.append([f"{r['speed']:g}", rest] + [f"{_claim_cell(r[k])}; {_starts_cell(r[k])}" for k in models]
                        + [_difference(c["chaotic"]), _difference(c["non_periodic"]), c["outcome"]])
        multi = "; ".join(f"{k}: {len(v)} speeds" for k, v in res.get("multi", {}).items())
        blocks += [B("table", (head, rows)),
                   B("p", f"**Status of the claim ({label} bearing):** {comp['sentence']}"),
                   B("p", f"More than one attractor: {multi or 'none'}. Computed in {res.get('wall_s', 0):g} s.")]
        if res.get("figure"):
            blocks.append(B("figure", (res["figure"], f"Chaotic (solid) and non-periodic (dashed) basin fractions over "
                                                      f"speed with their 95 % Wilson bands, both models, over the "
                                                      f"classify-from-rest labels ({label} bearing); marks: - chaos "
                                                      "removed, + chaos added, w periodic window (significant)")))
        sl = res.get("slices") or {}
        if sl.get("file"):
            blocks.append(B("figure", (sl["file"], f"Basin slices, disk x1-y1 ({sl['points']} x {sl['points']} starts, "
                                                   "at rest otherwise), rigid stator (left) beside stator dynamics "
                                                   f"(right), at {', '.join(f'{w:g}' for w in sl['speeds'])} rad/s, the "
                                                   f"speeds where the chaotic fractions differ most ({label} bearing)")))
    return blocks


def build_blocks(f: dict[str, Any], folder: Path) -> list[Block]:
    plan, scores = f["plan"], f["scores"]
    figs = {e["number"]: e for e in f["figures"]}
    rig, sta = scores["rigid"], scores["stator"]
    central, design = f["central"], f["design"]
    robust = f["robustness"]
    B = Block
    blocks = [B("h1", "Reproducing Tofighi-Niaki et al.: rub-impact rotor with and without stator dynamics")]
    blocks.append(B("p", f"Generated by `rotorrub reproduce{' --quick' if plan['quick'] else ''}` (rotorrub "
                         f"{f['version']}) in {f['wall_s'] / 60:.1f} minutes (the sweeps took {sum(f['timings'].values()) / 60:.1f} minutes "
                         f"of computing, over all runs that built them). Presets: `{plan['rigid_preset']}` "
                         f"(rigid stator) and `{plan['stator_preset']}` (stator dynamics). Every number below was "
                         f"computed by this run; `findings.json` holds them all, `data/` the sweeps (Zarr)."))
    if plan["quick"]:
        blocks.append(B("p", "**This is the quick run**: speeds every "
                             f"{plan['speed_step']:g} rad/s, transients of at most {plan['max_transient']} "
                             f"revolutions, {plan['periods']} sampled, Lyapunov exponents over "
                             f"{plan['lyapunov_periods']} revolutions. Narrow ranges are scored by few speeds or "
                             "none; the full run (`rotorrub reproduce`) is the one to quote."))
    def reproduced(t: dict) -> str:
        ok = [f"{r['range']} {r['paper']}" for r in t["rows"] if r["scored"] and r["agree"] >= 0.5 * r["scored"]]
        return f"{len(ok)} of {sum(1 for r in t['rows'] if r['scored'])} scored ranges ({', '.join(ok) or 'none'})"

    summary = [
        f"Stated ranges reproduced (at least half of their speeds agree): rigid stator {reproduced(rig)}; "
        f"stator dynamics {reproduced(sta)}.",
        f"Rigid stator: the regimes we find agree with the paper's statements at {_pct(rig['agree'], rig['scored'])} "
        "of the scored speeds.",
        f"Stator dynamics: {_pct(sta['agree'], sta['scored'])} agree; the paper says no chaos anywhere, we find "
        f"{len(sta['chaotic_speeds'])} chaotic speed(s) of {sum(sta['counts'].values())}.",
        f"Rub onset (rigid stator): the paper says none up to {RUB_ONSET[0]} rad/s and rub from {RUB_ONSET[1]}; "
        f"we find {_onset(rig)}.",
    ]
    for n in (12, 13):
        r = figs[n].get("result", {})
        summary.append(f"MLE at {'361' if n == 12 else '900'} rad/s (Fig. {n}; the paper: positive, chaotic): "
                       f"{_fmt(r.get('mle'))} +- {_fmt(r.get('uncertainty'), '.2g')} per revolution.")
    f19 = f["fig19"]
    summary.append(f"Fig. 19 (stiff stator, ks = 7.5e10 N/m) against Fig. 4: the same regime at "
                   f"{_pct(f19['same_label'], f19['speeds'])} of the common speeds, the same kind (periodic / "
                   f"quasi-periodic / chaotic) at {_pct(f19['same_category'], f19['speeds'])}"
                   + (f"; where both are period-1, x1 differs by at most {f19['period1_max_x1_difference']:.2g} h."
                      if f19["period1_max_x1_difference"] is not None else "."))
    summary.append(f"The central claim (stator dynamics turn chaos into periodic motion), on the same "
                   f"{central['speeds']} speeds from 150 rad/s: chaotic at {central['rigid_chaotic']} speeds with a "
                   f"rigid stator, at {central['stator_chaotic']} with stator dynamics"
                   + (f" (uncalibrated presets: {f['central_assumed']['rigid_chaotic']} against "
                      f"{f['central_assumed']['stator_chaotic']} of {f['central_assumed']['speeds']})"
                      if "central_assumed" in f else "") + ".")
    for label, res in (f.get("basins") or {}).items():
        comp = next(iter(res.get("comparisons", {}).values()), None)
        if comp is not None:
            summary.append(f"The central claim on basins ({label} bearing, section below): {comp['sentence']}")
    summary.append(f"Design answer (stator model, speed x ks map): {design['answer']}"
                   + (f" For the uncalibrated bearing: {f['design_assumed']['answer']}" if "design_assumed" in f else ""))
    verdicts = [p["verdict"] for p in robust["points"]]
    summary.append(f"Numerical robustness: of {len(verdicts)} rechecked speeds, {verdicts.count('survives')} keep "
                   "their chaotic or quasi-periodic label under both tolerances and both RK4 step sizes, "
                   f"{sum(v.startswith('numerical artifact') for v in verdicts)} lose it under refinement "
                   f"(numerical artifacts), {sum(v == 'method-dependent' for v in verdicts)} depend on the method, "
                   f"and {sum(v.endswith('under every method') and not v.startswith(('chaotic', 'quasi')) for v in verdicts)} "
                   "are periodic (or unsettled) under every method.")
    blocks += [B("h2", "Summary"), B("list", summary)]

    blocks += [B("h2", "Side by side: the paper's speed ranges and what we find"),
               B("p", "Scoring rules: only grid speeds inside a stated range are scored (gaps such as 811-836.6 "
                      "rad/s are not); the paper's \"periodic\" without n matches any period-n; "
                      "\"quasi-periodic/chaotic\" matches either; a period-n statement needs the same n; our "
                      "\"unsettled\" (not decided) and \"failed\" count as disagreement; where two stated ranges "
                      "overlap at a boundary, the later statement holds. Ranges are as docs/model.md section 7 lists "
                      "them (the paper's \"642.8 to 609.2\" read as 609.2-642.8).")]
    for name, title in (("rigid", "Rigid stator (Figs 4-5)"), ("stator", "Stator dynamics (Figs 14-15)")):
        t = scores[name]
        assumed = scores.get(f"assumed-{name}")
        head = ["paper range [rad/s]", "paper says", "speeds scored", "agree", "what we find (speeds)"]
        if assumed:
            head.append("uncalibrated presets agree")
        rows = []
        for i, r in enumerate(t["rows"]):
            row = [r["range"], r["paper"], r["scored"], _pct(r["agree"], r["scored"]), found_text(r["found"])]
            if assumed:
                a = assumed["rows"][i]
                row.append(_pct(a["agree"], a["scored"]))
            rows.append(row)
        total = ["all", "", t["scored"], _pct(t["agree"], t["scored"]), ""]
        if assumed:
            total.append(_pct(assumed["agree"], assumed["scored"]))
        rows.append(total)
        blocks += [B("h3", title), B("table", (head, rows))]
        files = []
        for key in (name, f"assumed-{name}"):
            if key in scores:
                write_text(folder / f"regimes-{key}.txt", "\n".join(scores[key]["ours"]) + "\n")
                files.append(f"[regimes-{key}.txt](regimes-{key}.txt) ({len(scores[key]['ours'])} ranges)")
        blocks.append(B("p", "Our regime ranges, speed by speed, with rub type and whirl: " + "; uncalibrated presets: ".join(files) + "."))

    blocks += [B("h2", "Calibration of the bearing"),
               B("p", f"The paper gives no bearing clearance c or oil viscosity mu. With the values assumed in "
                      f"`paper-rigid` (c = 0.11 mm, mu = 0.018 Pa s) the disk rubs {_onset(scores['assumed-rigid']) if 'assumed-rigid' in scores else 'already at 100 rad/s'}"
                      f", whereas the paper reports no rub below 226.6 rad/s. `rotorrub calibrate` searched "
                      "c in 0.04-0.13 mm and mu in 0.006-0.06 Pa s (clearance ratios c/R of 0.0016-0.0052 and "
                      "viscosities of light turbine oils at running temperature): first the rub onset over "
                      "100-400 rad/s for every pair, then the regime agreement of both models for the best six, "
                      "minimising J = rub_mismatch + (1 - A_rigid) + (1 - A_stator). The presets used here: "
                      f"c = {f['params']['rigid']['c'] * 1e3:.3g} mm, mu = {f['params']['rigid']['mu']:.3g} Pa s. "
                      + _calibration_source(folder))]
    cal = folder / "calibration" / "calibration.json"
    if cal.exists():
        doc = json.loads(cal.read_text())
        ranked = sorted((c for c in doc["candidates"] if c.get("objective") is not None), key=lambda c: c["objective"])
        blocks.append(B("table", (["c [mm]", "mu [Pa s]", "rub mismatch", "rub onset [rad/s]", "A rigid", "A stator", "J"],
                                  [[f"{c['c'] * 1e3:.3g}", f"{c['mu']:.3g}", f"{c['rub_mismatch']:.2f}",
                                    _fmt(c["rub_onset"], ".1f"), f"{c['rigid_agreement']:.2f}",
                                    f"{c['stator_agreement']:.2f}", f"{c['objective']:.3f}"] for c in ranked])))
        if ranked:
            blocks.append(B("p", f"No searched pair reproduces the paper's regime sequence: the highest agreement of "
                                 f"any candidate is {max(c['rigid_agreement'] for c in ranked):.0%} (rigid stator) and "
                                 f"{max(c['stator_agreement'] for c in ranked):.0%} (stator dynamics) on the calibration "
                                 "grid, and the pairs that do not rub before 226.6 rad/s (small c) keep the disk "
                                 "period-1 through the speeds where the paper reports chaos. What the calibration does "
                                 "reproduce is the rub onset."))
        if (folder / "calibration" / "calibration.png").exists():
            blocks.append(B("figure", ("calibration/calibration.png", "Rub-stage score over the searched (c, mu) grid")))

    blocks += [B("h2", "Figures"), B("p", "Named after the paper's figures. Bifurcation diagrams show one dot per "
                                          "sampled revolution, coloured by the classified regime (black: period-n, "
                                          "green: quasi-periodic, red: chaotic, orange: unsettled); the single-speed "
                                          "figures add the disk's orbit relative to the stator with the clearance "
                                          "circle, and the diagnostics.")]
    for e in f["figures"]:
        label = f"Fig. {e['number']}: {e['caption']}" if e["number"] else e["caption"]
        r = e.get("result")
        if r and "mle" in r:
            label += f". MLE {_fmt(r['mle'])} +- {_fmt(r['uncertainty'], '.2g')} per revolution ({_fmt(r['mle_per_second'])} per second)"
        elif r:
            label += (f". {r['distinct_poincare_points']} distinct Poincare points, rub fraction "
                      f"{_fmt(r['rub_fraction'], '.3f')}, peak contact force {_fmt(r['max_contact_force'], '.3g')} N, "
                      f"minimum film {_fmt(r['min_film_thickness'], '.3g')} m")
        blocks.append(B("figure", (e["file"], label)))

    blocks += [B("h2", "Numerical robustness"),
               B("p", "Each chaotic or quasi-periodic range, stated by the paper or found by us, is rechecked at "
                      f"{plan['robust_per_range']} speed(s) (at most {plan['robust_max']} per model; for the "
                      "uncalibrated presets, their chaotic ranges): classified again "
                      f"with {', '.join(robust['configs'])}. A label that changes to periodic under both refinements "
                      "(the tighter tolerance and the finer RK4) is a numerical artifact, not physics."),
               B("table", (["model", "speed [rad/s]", "range", *robust["configs"], "verdict"],
                           [[p["model"], f"{p['speed']:g}", p["range"], *p["labels"], p["verdict"]] for p in robust["points"]]))]

    blocks += [B("h2", "The central claim, and the designer's question"),
               B("p", f"On the same {central['speeds']} grid speeds (150-2500 rad/s): rigid stator "
                      f"{central['rigid_chaotic']} chaotic and {central['rigid_non_periodic']} chaotic or "
                      f"quasi-periodic; stator dynamics {central['stator_chaotic']} chaotic and "
                      f"{central['stator_non_periodic']} chaotic or quasi-periodic. Where the rigid-stator model is "
                      f"chaotic, the stator model is: {', '.join(f'{k} {v}' for k, v in central['where_rigid_chaotic_stator_is'].items()) or '-'}."
                      + _central_assumed(f)),
               B("p", f"**{design['answer']}** The map keeps every other parameter of `{plan['stator_preset']}`. "
                      "The stator hangs on its spring under its own weight (docs/model.md section 2), so at low ks it "
                      "sags towards the rotor: the column sag/h says how far."),
               B("table", _design_table(design))]
    if "design_assumed" in f:
        blocks += [B("p", f"The same map for the uncalibrated `paper-stator` (c = 0.11 mm, mu = 0.018 Pa s), which "
                          f"has chaos to remove: **{f['design_assumed']['answer']}**"),
                   B("table", _design_table(f["design_assumed"]))]
    blocks.append(B("p", "For your own machine: `rotorrub design --params machine.toml --speeds 100:2500:25 "
                         "--param ks --values 1e6:1e10 --num 17 --log --out map.png`."))

    if "linear" in f:
        blocks += _linear_blocks(f["linear"])
    if "branches" in f:
        blocks += _branch_blocks(f["branches"])
    if "basins" in f:
        blocks += _basin_blocks(f["basins"])
    elif f.get("plan", {}).get("quick") and not f.get("plan", {}).get("basin_samples"):
        blocks += [B("h2", "The central claim on basins of attraction"),
                   B("p", "Left out of the quick run (it needs hundreds of trajectories per speed): the full "
                          "`rotorrub reproduce` sorts random starts into attractors at every speed where chaos or a "
                          "coexisting orbit was found, for both models; `rotorrub basins` does it for any speed.")]
    blocks += [B("h2", "Parameters"), B("p", "Every value used, SI units; where a value is ours and not the paper's, "
                                             "the reason.")]
    rows = []
    for key, value in f["params"]["rigid"].items():
        unit = FIELDS[key].metadata["unit"] if key in FIELDS else ""
        src = SOURCES.get(key, "")
        if key in ("c", "mu") and "calibrated" in plan["rigid_preset"]:
            src = "CALIBRATED (section Calibration): " + src
        rows.append([key, _fmt(value), _fmt(f["params"]["stator"].get(key)), unit, src])
    blocks += [B("table", (["key", "rigid model", "stator model", "unit", "source"], rows)),
               B("h3", "Assumptions"), B("list", ASSUMPTIONS)]

    blocks += [B("h2", "Numerics"),
               B("list", [f"Sweeps: every point from rest (fresh continuation); transient auto: revolutions "
                          f"are discarded until the Poincare samples repeat a period-n orbit to 1e-6 of the orbit size, at most "
                          f"{plan['max_transient']}; then {plan['periods']} sampled. Method `auto` (Dormand-Prince 5(4) "
                          "switching to a Rosenbrock method with the analytic Jacobian where the film is stiff), "
                          "rtol 1e-6, atol 1e-8, contact surface r = h located so no step straddles it.",
                          f"Classification (rotorrub.dynamics.classify): period-n from the Poincare samples; otherwise "
                          f"the largest Lyapunov exponent over {plan['lyapunov_periods']} more revolutions: chaotic "
                          "when above 3 standard errors, quasi-periodic when zero within them and the section points "
                          "lie on a curve, else unsettled.",
                          f"Single-speed figures: {plan['response_transient']} revolutions discarded, "
                          f"{plan['response_periods']} shown, rtol 1e-7. Lyapunov figures: {plan['mle_transient']} "
                          f"discarded, {plan['mle_periods']} measured, rtol 1e-8.",
                          "Computing time of each sweep [s] (summed over the runs that built it): " + ", ".join(f"{k} {v:g}" for k, v in f["timings"].items()) + "."])]
    return blocks


def write_report(folder: str | Path, findings: dict[str, Any]) -> tuple[Path, Path]:
    """Write ``REPORT.md`` and ``index.html`` into ``folder`` (where the figures are)."""
    folder = Path(folder)
    blocks = build_blocks(findings, folder)
    md, page = folder / "REPORT.md", folder / "index.html"
    write_text(md, render_markdown(blocks))
    write_text(page, render_html(blocks, folder, "rotorrub reproduction report"))
    return md, page
