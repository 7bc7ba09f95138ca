"""Basin figures: the basin image of one speed (coloured by attractor) and the stacked basin
fractions over speed. Colours follow the regime colours of the sweep figures where the
attractor's regime has one, shaded per attractor; unresolved starts are orange, failed grey."""

from __future__ import annotations

import os
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap, to_rgb
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from ...files.outputs import save_figure

from .sweep import REGIME_COLOURS
from ..models.model import rotor_model

_CYCLE = ["tab:blue", "tab:green", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan", "navy", "teal", "maroon"]
UNRESOLVED_COLOUR = "tab:orange"
FAILED_COLOUR = "0.6"


def attractor_label(d: dict[str, Any]) -> str:
    """``#2 period-1, full rub, forward`` from a description of :func:`rotorrub.rotor.basins.describe`."""
    regime = d.get("regime") or "?"
    if regime == "period-n" and d.get("period"):
        regime = f"period-{d['period']}"
    parts = [f"#{d['id']} {regime}"]
    if d.get("rub"):
        parts.append(f"{d['rub']} rub" if d["rub"] != "none" else "no rub")
    if d.get("whirl"):
        parts.append(str(d["whirl"]))
    return ", ".join(parts)


_REDS = ["tab:red", "darkred", "salmon", "crimson", "lightcoral"]


def attractor_colour(d: dict[str, Any]) -> str:
    """Chaotic attractors in reds (as in the regime figures; coexisting ones told apart by shade, by id),
    the others from a qualitative cycle by id."""
    if d.get("regime") == "chaotic":
        return _REDS[(int(d["id"]) - 1) % len(_REDS)]
    return _CYCLE[(int(d["id"]) - 1) % len(_CYCLE)]


def _rotor_text(params: Any) -> str:
    """What the title names: the Jeffcott rotor's stator, or a finite-element machine by its source."""
    if hasattr(params, "rotor_model"):  # a finite-element machine
        return f"machine {params.source}"
    return f"{params.stator} stator"


def plot_basins(result: Any, path: str | os.PathLike | None = None) -> Figure:
    """Basin image of a 2-D grid (or a scatter of random / 1-D starts) with each attractor's
    Poincare points overlaid; legend with regime, rub, whirl and fraction."""
    descs = {d["id"]: d for d in result.descriptions}
    fr = result.fractions()
    codes = [-2, -1, *[a.id for a in result.attractors]]
    colours = [FAILED_COLOUR, UNRESOLVED_COLOUR, *[attractor_colour(descs[a.id]) for a in result.attractors]]
    lut = {c: i for i, c in enumerate(codes)}
    fig, ax = plt.subplots(figsize=(7.5, 6.2), constrained_layout=True)
    cmap = ListedColormap([to_rgb(c) for c in colours])
    norm = BoundaryNorm(np.arange(len(codes) + 1) - 0.5, len(codes))
    names = list(rotor_model(result.params).states)
    img = result.image
    if img is not None and img.ndim == 2:
        ix, iy = result.grid_names
        x, y = result.grid_axes
        idx = np.vectorize(lut.get)(img)
        ax.pcolormesh(x, y, idx.T, cmap=cmap, norm=norm, shading="nearest", rasterized=True)
        xlab, ylab = ix, iy
        kx, ky = names.index(ix), names.index(iy)
    else:
        disk = rotor_model(result.params).disk
        kx, ky = (names.index(result.grid_names[0]), None) if result.grid_names else (disk.x, disk.y)
        xs = result.starts[:, kx]
        ys = result.starts[:, ky] if ky is not None else np.zeros_like(xs)
        ax.scatter(xs, ys, c=np.vectorize(lut.get)(result.labels), cmap=cmap, norm=norm, s=12, linewidths=0)
        xlab, ylab = names[kx], (names[ky] if ky is not None else "")
    limits = ax.get_xlim(), ax.get_ylim()
    for k, a in enumerate(result.attractors):
        if ky is not None:
            # The attractors' own Poincare points in the same plane (outside the starts' range: not shown).
            ax.plot(a.points[:, kx], a.points[:, ky], "o", ms=3, mfc="w", mec="k", mew=0.6,
                    label="Poincare points of the attractors" if k == 0 else None)
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    handles = [h for h in ax.get_legend_handles_labels()[0]]
    handles += [Patch(color=attractor_colour(descs[a.id]), label=f"{attractor_label(descs[a.id])}: {fr[a.id].fraction:.3f}")
               for a in result.attractors]
    for code, colour, label in ((-1, UNRESOLVED_COLOUR, "unresolved"), (-2, FAILED_COLOUR, "failed")):
        if fr[code].count:
            handles.append(Patch(color=colour, label=f"{label}: {fr[code].fraction:.3f}"))
    ax.legend(handles=handles, fontsize=8, loc="upper right", framealpha=0.85)
    title = f"Basins at {result.speed:g} rad/s, {_rotor_text(result.params)}"
    if result.entropy is not None:
        title += f"\nS_b = {result.entropy.basin:.3f}, S_bb = {result.entropy.boundary:.3f} (boxes of {result.entropy.eps} px)"
    ax.set(xlabel=f"{xlab} / h (start)", ylabel=f"{ylab} / h (start)" if ylab else "", title=title)
    ax.set_aspect("auto")
    if path is not None:
        save_figure(fig, path, dpi=150)
    return fig


def plot_fractions(result: Any, path: str | os.PathLike | None = None, branches: Any = None) -> Figure:
    """Stacked basin fractions over speed, one band per matched attractor id, with each band's
    standard error as a bar at its upper edge.

    ``branches`` is the hook for the stable branches of the continuation
    (``rotorrub.dynamics.orbits``, not yet available), in the format of
    :func:`rotorrub.rotor.basins.compare_with_branches`: mappings with
    ``label``, ``speeds`` and ``stable``; the stable points are drawn as a
    row of marks above the stack, one row per branch, so each stable orbit
    can be checked against an attractor band at the same speeds.
    """
    ids, F = result.table()
    speeds = np.asarray(result.speeds, dtype=float)
    descs: dict[int, dict] = {}
    for r in result.results:
        for d in r.descriptions:
            descs.setdefault(d["id"], d)
    fig, ax = plt.subplots(figsize=(10, 5), constrained_layout=True)
    colours = [attractor_colour(descs[i]) for i in ids] + [UNRESOLVED_COLOUR, FAILED_COLOUR]
    labels = [attractor_label(descs[i]) for i in ids] + ["unresolved", "failed"]
    keep = [k for k in range(F.shape[1]) if F[:, k].any()]
    if speeds.size > 1:
        ax.stackplot(speeds, F[:, keep].T, colors=[colours[k] for k in keep], labels=[labels[k] for k in keep],
                     step=None, alpha=0.9)
    else:
        bottom = 0.0
        for k in keep:
            ax.bar(speeds, F[:, k], bottom=bottom, color=colours[k], label=labels[k], width=1.0)
            bottom += F[0, k]
    # Each band's standard error drawn at its upper edge (binomial, the starts being random); each speed
    # has its own number of starts where they were drawn to a width.
    n = np.array([r.labels.size for r in result.results], dtype=float)
    edge = np.cumsum(F[:, keep], axis=1)
    for col, k in enumerate(keep):
        if col < len(keep) - 1:
            se = np.sqrt(F[:, k] * (1 - F[:, k]) / n)
            ax.errorbar(speeds, edge[:, col], yerr=se, fmt="none", ecolor="k", elinewidth=0.6, capsize=1.5, alpha=0.6)
    top = 1.0
    if branches is not None:
        for j, br in enumerate(branches):
            bs = np.asarray(br["speeds"], dtype=float)[np.asarray(br["stable"], dtype=bool)]
            if bs.size:
                level = 1.03 + 0.03 * j
                ax.plot(bs, np.full(bs.size, level), "|", ms=6, color="k")
                ax.text(bs.max(), level, f" {br.get('label', '')} (stable)", va="center", fontsize=7)
                top = level + 0.03
    ax.set(xlabel="shaft speed  Omega [rad/s]", ylabel="basin fraction", ylim=(0, top),
           title=f"Basin fractions over speed, {_rotor_text(result.params)} ({_starts_text(n)} starts per speed)")
    if speeds.size > 1:
        ax.set_xlim(speeds[0], speeds[-1])
    ax.legend(fontsize=7, loc="lower left", framealpha=0.85)
    if path is not None:
        save_figure(fig, path, dpi=150)
    return fig


def _starts_text(n: np.ndarray) -> str:
    lo, hi = int(n.min()), int(n.max())
    return f"{lo}" if lo == hi else f"{lo}-{hi}"


MODEL_COLOURS = ("tab:blue", "tab:red", "tab:green", "tab:purple")


def _slice_panel(ax: Any, result: Any) -> None:
    """One basin image (a 2-D grid result) coloured by attractor, legend with each category's fraction."""
    descs = {d["id"]: d for d in result.descriptions}
    fr = result.fractions()
    codes = [-2, -1, *[a.id for a in result.attractors]]
    colours = [FAILED_COLOUR, UNRESOLVED_COLOUR, *[attractor_colour(descs[a.id]) for a in result.attractors]]
    lut = {c: i for i, c in enumerate(codes)}
    cmap = ListedColormap([to_rgb(c) for c in colours])
    norm = BoundaryNorm(np.arange(len(codes) + 1) - 0.5, len(codes))
    x, y = result.grid_axes
    ax.pcolormesh(x, y, np.vectorize(lut.get)(result.image).T, cmap=cmap, norm=norm, shading="nearest", rasterized=True)
    handles = [Patch(color=attractor_colour(descs[a.id]), label=f"{attractor_label(descs[a.id])}: {fr[a.id].fraction:.2f}")
               for a in result.attractors]
    for code, colour, label in ((-1, UNRESOLVED_COLOUR, "unresolved"), (-2, FAILED_COLOUR, "failed")):
        if fr[code].count:
            handles.append(Patch(color=colour, label=f"{label}: {fr[code].fraction:.2f}"))
    ax.legend(handles=handles, fontsize=6, loc="upper right", framealpha=0.8)
    ix, iy = result.grid_names
    ax.set(xlabel=f"{ix} / h (start)", ylabel=f"{iy} / h (start)")


def plot_basin_pairs(results: dict[str, list[Any]], title: str = "", path: str | os.PathLike | None = None) -> Figure:
    """Basin slices side by side: one column per model (``{label: [BasinsResult on a 2-D grid, one per
    speed]}``, the same speeds in each), one row per speed."""
    labels = list(results)
    rows = len(results[labels[0]])
    fig, axes = plt.subplots(rows, len(labels), figsize=(5.2 * len(labels), 4.4 * rows), squeeze=False,
                             constrained_layout=True)
    for j, label in enumerate(labels):
        for i, r in enumerate(results[label]):
            _slice_panel(axes[i, j], r)
            axes[i, j].set_title(f"{label}, {r.speed:g} rad/s", fontsize=9)
    if title:
        fig.suptitle(title)
    if path is not None:
        save_figure(fig, path, dpi=150)
    return fig


def plot_fraction_comparison(claim: dict[str, Any], title: str = "", path: str | os.PathLike | None = None) -> Figure:
    """Two (or more) models' chaotic fractions (solid) and non-periodic fractions (dashed) over speed, each
    with its 95 % Wilson band, from :func:`rotorrub.reproduce.basins_claim.central_claim_basins`'s result
    (``rows``; ``comparisons`` marks each speed's outcome above the curves: ``-`` chaos removed, ``+``
    chaos added, ``w`` a periodic window of one model); below, each model's classify-from-rest labels
    (``labels``: records with speed and regime) coloured by regime."""
    rows = claim["rows"]
    models = [k for k in rows[0] if k != "speed"]
    speeds = np.array([r["speed"] for r in rows])
    fig, (ax, strip) = plt.subplots(2, 1, figsize=(10, 6.2), sharex=True, constrained_layout=True,
                                    gridspec_kw={"height_ratios": [4, 1]})
    for j, m in enumerate(models):
        colour = MODEL_COLOURS[j % len(MODEL_COLOURS)]
        f = np.array([r[m]["chaotic_fraction"] for r in rows])
        lo, hi = (np.array([r[m]["chaotic_interval"][k] for r in rows], dtype=float) for k in (0, 1))
        ax.fill_between(speeds, lo, hi, color=colour, alpha=0.2, lw=0)
        ax.plot(speeds, f, "o-", color=colour, ms=4, label=f"{m}: chaotic")
        npf = np.array([r[m]["non_periodic"]["fraction"] for r in rows], dtype=float)
        nlo, nhi = (np.array([r[m]["non_periodic"]["interval"][k] for r in rows], dtype=float) for k in (0, 1))
        ax.fill_between(speeds, nlo, nhi, color=colour, alpha=0.08, lw=0, hatch="//")
        ax.plot(speeds, npf, "s--", color=colour, ms=3, lw=0.9, label=f"{m}: non-periodic")
    marks = {"chaos removed": "-", "chaos added": "+"}
    for comp in (claim.get("comparisons") or {}).values():
        for r in comp["speeds"]:
            mark = marks.get(r["outcome"], "w" if r["outcome"].startswith("periodic window") else "")
            if mark:
                ax.text(r["speed"], 1.04, mark, ha="center", va="bottom", fontsize=10, fontweight="bold")
    ax.set(ylabel="share of the starts", ylim=(-0.02, 1.12), title=title or "Basin fractions over speed")
    ax.legend(fontsize=7, loc="center left", framealpha=0.85)
    ax.text(0.99, 0.99, "- chaos removed, + chaos added, w periodic window (significant, Holm)", transform=ax.transAxes,
            ha="right", va="top", fontsize=7)
    labels = claim.get("labels") or {}
    margin = max(float(np.ptp(speeds)) * 0.05, 10.0)
    seen: set[str] = set()
    for j, m in enumerate(models):
        recs = [r for r in labels.get(m, []) if speeds.min() - margin <= r["speed"] <= speeds.max() + margin]
        for regime in sorted({str(r["regime"]) for r in recs}):
            xs = [r["speed"] for r in recs if str(r["regime"]) == regime]
            strip.scatter(xs, np.full(len(xs), j), s=14, marker="|", color=REGIME_COLOURS.get(regime, "0.5"),
                          label=None if regime in seen else regime)
            seen.add(regime)
    strip.set(yticks=range(len(models)), yticklabels=models, ylim=(-0.6, len(models) - 0.4),
              xlabel="shaft speed  Omega [rad/s]")
    strip.set_title("classify from rest", fontsize=8)
    handles, names = strip.get_legend_handles_labels()
    if handles:
        strip.legend(handles, names, fontsize=6, loc="upper left", ncol=6, bbox_to_anchor=(0, -0.45), frameon=False)
    if path is not None:
        save_figure(fig, path, dpi=150)
    return fig
