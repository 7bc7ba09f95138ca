"""The linear results as numbers and as a markdown section for the reproduction report.

Nothing here computes anything new: it runs :func:`~rotorrub.rotor.linear.campbell.campbell`
and :func:`~rotorrub.rotor.linear.response.unbalance_response` and says what they
mean for a band of nonlinear behaviour (below or above the stability
threshold, through which critical speed).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path

from ..params import Params
from .campbell import campbell
from .response import unbalance_response


def summary(params: Params, speeds, *, operating: tuple[float, float] | None = None) -> dict:
    """Threshold, critical speeds, response peaks and clearance speed over ``speeds`` [rad/s] (JSON-ready, SI).

    Keys: ``threshold`` ({speed, whirl_frequency, frequency_ratio} or None),
    ``critical_speeds`` [rad/s], ``peaks`` ([{speed, amplification_factor,
    separation_margin}]), ``clearance_speed`` [rad/s] or None,
    ``clearance_at_start`` (the orbit already reaches h at the first speed),
    ``touches_at_rest`` [rad/s] (speeds where the disk touches the stator at
    rest: the linear model leaves the rub out there), ``beyond_bearing_wall``
    [rad/s] (speeds where the journal's linear orbit crosses the bearing
    wall: the linear response means nothing there), ``speeds`` [first, last].
    """
    return summary_of(campbell(params, speeds), unbalance_response(params, speeds, operating=operating))


def summary_of(c, r) -> dict:
    d = c.to_dict()
    return {
        "threshold": d["threshold"],
        "critical_speeds": d["critical_speeds"],
        "peaks": r.to_dict()["peaks"],
        "clearance_speed": r.clearance_speed,
        "clearance_at_start": r.touches_at_start,
        "touches_at_rest": c.touching,
        "beyond_bearing_wall": r.beyond_bearing_wall,
        "speeds": [float(c.speeds[0]), float(c.speeds[-1])],
    }


def describe_band(s: dict, lo: float, hi: float) -> str:
    """One sentence placing the speed band [lo, hi] [rad/s] against a :func:`summary`: threshold side, critical speeds inside, clearance."""
    th = s["threshold"]
    if th is None:
        side = "no linear instability on the analysed range"
    elif hi < th["speed"]:
        side = f"below the stability threshold ({th['speed']:.1f} rad/s): the equilibrium is linearly stable, so the band is forced (unbalance, rub), not oil whip"
    elif lo >= th["speed"]:
        side = f"above the stability threshold ({th['speed']:.1f} rad/s, whirl at {th['frequency_ratio']:.3f}X): oil whirl/whip is possible"
    else:
        side = f"across the stability threshold ({th['speed']:.1f} rad/s)"
    crit = [c for c in s["critical_speeds"] if lo <= c <= hi]
    through = f"; through the critical speed(s) {', '.join(f'{c:.1f}' for c in crit)} rad/s" if crit else "; no critical speed inside"
    cs = s["clearance_speed"]
    rub = ""
    if s.get("clearance_at_start"):
        rub = "; the linear orbit already reaches the clearance at the lowest speed analysed"
    elif cs is not None:
        rub = f"; the linear orbit reaches the clearance from {cs:.1f} rad/s" + (" (inside the band)" if lo <= cs <= hi else "")
    return side + through + rub + "."


def report_section(
    cases: Mapping[str, Params],
    speeds,
    *,
    figures: str | os.PathLike | None = None,
    bands: Mapping[str, Sequence[tuple[float, float, str]]] | None = None,
    operating: tuple[float, float] | None = None,
    hopf: bool = False,
    rub_onsets: Mapping[str, float | None] | None = None,
) -> str:
    """Markdown section "Linear rotordynamics" for ``cases`` (label -> parameters) over ``speeds`` [rad/s].

    With ``figures`` (a folder) writes ``campbell-<label>.png`` and
    ``response-<label>.png`` there and links them (relative names). ``bands``
    (label -> [(lo, hi, what the nonlinear sweep found)]) adds one sentence
    per band saying where it lies against the linear results. ``hopf``
    adds, per case with a threshold, whether the bifurcation there is super-
    or subcritical (:func:`~rotorrub.rotor.linear.hopf.hopf_character`, seconds each).
    ``rub_onsets`` (label -> the nonlinear rub onset [rad/s] that ``classify``
    found) is set beside the linear clearance speed, with the difference.
    """
    lines = ["## Linear rotordynamics", "",
             "The rotor linearised about its static equilibrium under gravity (no unbalance, no bow, rub left out; "
             "film coefficients from the model's analytic Jacobian). Threshold: the lowest speed where a mode's damping "
             "crosses zero (oil whirl/whip onset). Critical speeds: damped natural frequency = running speed. "
             "Clearance speed: where the linear unbalance orbit of the disk first reaches the rub clearance h.", "",
             "| case | threshold [rad/s] | whirl ratio | critical speeds [rad/s] | response peaks [rad/s] (AF) | clearance speed [rad/s] |",
             "|---|---|---|---|---|---|"]
    sums = {}
    for label, params in cases.items():
        c, r = campbell(params, speeds), unbalance_response(params, speeds, operating=operating)
        s = summary_of(c, r)
        sums[label] = (s, c, r)
        th = s["threshold"]
        peaks = ", ".join(f"{k['speed']:.0f} ({'n/a' if k['amplification_factor'] is None else format(k['amplification_factor'], '.2f')})" for k in s["peaks"]) or "none"
        clear = "at or below the range start" if s["clearance_at_start"] else ("not reached" if s["clearance_speed"] is None else f"{s['clearance_speed']:.1f}")
        lines.append(f"| {label} | {'none' if th is None else format(th['speed'], '.1f')} | {'' if th is None else format(th['frequency_ratio'], '.3f')} | "
                     f"{', '.join(f'{c:.1f}' for c in s['critical_speeds']) or 'none'} | {peaks} | {clear} |")
        if rub_onsets and label in rub_onsets:
            nl = rub_onsets[label]
            diff = "" if nl is None or s["clearance_speed"] is None else f" ({nl - s['clearance_speed']:+.1f} rad/s from the linear estimate: what the film's nonlinearity does)"
            lines.append(f"|  | *nonlinear rub onset (classify): {'none' if nl is None else format(nl, '.1f') + ' rad/s'}{diff}* | | | | |")
        if wall := s["beyond_bearing_wall"]:
            lines.append(f"|  | *at {len(wall)} speeds ({min(wall):g}-{max(wall):g} rad/s) the journal's linear orbit crosses the bearing wall: "
                         "the linear response means nothing there* | | | | |")
        if s["touches_at_rest"]:
            lines.append(f"|  | *the disk touches the stator at rest at {len(s['touches_at_rest'])} speeds ({min(s['touches_at_rest']):g}-{max(s['touches_at_rest']):g} rad/s): the linear model leaves the rub out there* | | | | |")
    lines.append("")
    for label, (s, c, r) in sums.items():
        if figures is not None:
            folder = Path(figures)
            folder.mkdir(parents=True, exist_ok=True)
            c.plot(folder / f"campbell-{label}.png")
            r.plot(folder / f"response-{label}.png")
            lines += [f"![Campbell diagram, {label}](campbell-{label}.png)", "", f"![Unbalance response, {label}](response-{label}.png)", ""]
        if hopf and c.threshold is not None and c.params.bearing != "rigid":
            from .hopf import hopf_character

            lines += [f"- {label}: " + hopf_character(c.params, c.threshold.speed).sentence(), ""]
        for lo, hi, what in (bands or {}).get(label, ()):
            lines.append(f"- {label}, {lo:g}-{hi:g} rad/s ({what}): {describe_band(s, lo, hi)}")
        if bands and label in bands:
            lines.append("")
    return "\n".join(lines)
