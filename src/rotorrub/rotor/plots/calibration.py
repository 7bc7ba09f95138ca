"""The calibration search as a figure: rub-stage score over the (c, mu) grid, the regime stage marked."""

from __future__ import annotations

import os

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from ...files.outputs import save_figure


def plot_calibration(doc: dict, path: str | os.PathLike | None = None) -> Figure:
    """``doc`` is a ``calibration.json`` document. Colour: rub mismatch; numbers: J of the regime stage."""
    cs, mus = doc["c_values"], doc["mu_values"]
    grid = np.full((len(mus), len(cs)), np.nan)
    fig, ax = plt.subplots(figsize=(8, 5.5), constrained_layout=True)
    for cand in doc["candidates"]:
        i, j = _index(mus, cand["mu"]), _index(cs, cand["c"])
        if i is None or j is None:
            continue
        grid[i, j] = cand["rub_mismatch"]
        if cand.get("objective") is not None:
            ax.text(j, i, f"J {cand['objective']:.2f}", ha="center", va="center", fontsize=8, color="k")
    mesh = ax.imshow(grid, origin="lower", cmap="viridis_r", vmin=0, vmax=max(0.6, np.nanmax(grid) if np.isfinite(grid).any() else 1),
                     aspect="auto")
    fig.colorbar(mesh, ax=ax, label="rub mismatch over 100-400 rad/s (share of speeds)")
    ax.set_xticks(range(len(cs)), [f"{c * 1e3:.3g}" for c in cs])
    ax.set_yticks(range(len(mus)), [f"{m:.3g}" for m in mus])
    best = doc.get("best")
    if best:
        ax.plot(_index(cs, best["c"]), _index(mus, best["mu"]), "s", mfc="none", mec="r", ms=22, mew=2)
    ax.set(xlabel="bearing clearance c [mm]", ylabel="oil viscosity mu [Pa s]",
           title="Calibration: rub-onset score (colour), objective J (numbers), best J (red)")
    if path is not None:
        save_figure(fig, path, dpi=130)
    return fig


def _index(values, v):
    for k, x in enumerate(values):
        if abs(x - v) <= 1e-9 * abs(v):
            return k
    return None
