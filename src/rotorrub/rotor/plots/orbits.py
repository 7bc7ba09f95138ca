"""Figures of periodic orbits: branch diagrams (over a brute-force diagram) and Floquet multipliers."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ...files.outputs import save_figure
from ..models.model import rotor_model

if TYPE_CHECKING:
    import xarray as xr

KIND_STYLE = {
    "fold": ("o", "tab:red", "F"),
    "branch-point": ("D", "tab:brown", "BP"),
    "period-doubling": ("s", "tab:blue", "PD"),
    "neimark-sacker": ("^", "tab:green", "NS"),
    "grazing": ("v", "tab:orange", "G"),
    "grazing-full-rub": ("v", "tab:purple", "GF"),
}
BRANCH_COLOURS = ("k", "tab:blue", "tab:green", "tab:purple", "tab:olive")


def _runs(mask: np.ndarray):
    """(start, stop) index pairs of the runs of equal values in ``mask``, overlapping by one point so lines join."""
    start = 0
    for i in range(1, mask.size + 1):
        if i == mask.size or mask[i] != mask[start]:
            yield start, min(i + 1, mask.size), bool(mask[start])
            start = i


def plot_branches(result: Any, path: str | os.PathLike | None = None, *, coordinate: str = "x1",
                  background: xr.Dataset | None = None, ax: Axes | None = None) -> Figure:
    """Branch diagram: the orbit's ``coordinate`` at tau = 2 pi k (every one of its n points) against the parameter.

    Stable parts solid, unstable dashed; each bifurcation marked and labelled
    (F fold, BP branch point, PD period doubling, NS Neimark-Sacker, G
    grazing, GF full-rub grazing). ``background``: a bifurcation store's
    Dataset (``rotorrub bifurcation --store``) drawn underneath in grey dots.
    Returns the Figure (saved to ``path`` if given).
    """
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(9, 5), constrained_layout=True)
    names = list(rotor_model(result.params).states)
    if coordinate not in names:
        raise ValueError(f"coordinate: unknown state {coordinate!r}; states are {', '.join(names)}")
    j = names.index(coordinate)
    if background is not None:
        from .sweep import plot_bifurcation

        plot_bifurcation(background, coordinate, ax=ax)
        for coll in ax.collections:
            coll.set_color("0.7")
    for b, br in enumerate(result.branches):
        if not br.points:
            continue
        colour = BRANCH_COLOURS[b % len(BRANCH_COLOURS)] if br.n > 1 else "k"
        vals, stab = br.values, br.stable
        # The n points of a period-n orbit: the first one is the state, the others its images,
        # which the branch does not store; draw the stored one (the period-2n parts are distinct lines).
        ys = br.states[:, j]
        for a, e, st in _runs(stab):
            ax.plot(vals[a:e], ys[a:e], "-" if st else "--", color=colour, lw=1.6 if st else 1.1,
                    label=f"period-{br.n} {'stable' if st else 'unstable'}")
    seen = set()
    for bif in result.bifurcations:
        marker, colour, label = KIND_STYLE.get(bif.kind, ("x", "k", bif.kind))
        y = bif.state[j]
        ax.plot([bif.value], [y], marker, color=colour, ms=7, mfc="none" if bif.kind.startswith("grazing") else colour,
                label=bif.kind if bif.kind not in seen else None)
        seen.add(bif.kind)
        ax.annotate(f"{label}{bif.n if bif.n > 1 else ''} {bif.value:.5g}", (bif.value, y), textcoords="offset points",
                    xytext=(4, 6), fontsize=7, color=colour)
    handles, labels = ax.get_legend_handles_labels()
    uniq = dict(zip(labels, handles, strict=False))
    ax.legend(uniq.values(), uniq.keys(), fontsize=8, loc="best")
    unit = " [rad/s]" if result.param == "speed" else ""
    ax.set(xlabel=f"{result.param}{unit}", ylabel=f"{coordinate} / h at tau = 2 pi k",
           title=f"Periodic orbits of the {result.params.stator}-stator rotor: stable solid, unstable dashed")
    if path is not None:
        save_figure(fig, path, dpi=150)
    return fig


def plot_multipliers(multipliers, path: str | os.PathLike | None = None, *, title: str = "Floquet multipliers",
                     ax: Axes | None = None) -> Figure:
    """The multipliers in the complex plane with the unit circle (inside: stable)."""
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(5.5, 5.5), constrained_layout=True)
    m = np.asarray(multipliers, dtype=complex).ravel()
    th = np.linspace(0, 2 * np.pi, 361)
    ax.plot(np.cos(th), np.sin(th), color="0.5", lw=1.0, label="unit circle")
    inside = np.abs(m) < 1.0
    ax.plot(m.real[inside], m.imag[inside], "o", color="tab:blue", label="inside (stable)")
    ax.plot(m.real[~inside], m.imag[~inside], "x", color="tab:red", ms=8, label="outside (unstable)")
    r = max(1.2, float(np.max(np.abs(m[np.isfinite(m)]), initial=0.0)) * 1.1)
    ax.set(xlim=(-r, r), ylim=(-r, r), aspect="equal", xlabel="Re mu", ylabel="Im mu", title=title)
    ax.axhline(0, color="0.85", lw=0.6)
    ax.axvline(0, color="0.85", lw=0.6)
    ax.legend(fontsize=8, loc="upper right")
    if path is not None:
        save_figure(fig, path, dpi=150)
    return fig


def plot_curve(curve, path: str | os.PathLike | None = None, *, param: str = "speed", param2: str = "",
               ax: Axes | None = None) -> Figure:
    """A bifurcation curve (:class:`rotorrub.dynamics.orbits.curves.Curve`) in the plane of its two parameters."""
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(7, 5), constrained_layout=True)
    marker, colour, label = KIND_STYLE.get(curve.kind, ("x", "k", curve.kind))
    ax.plot(curve.values, curve.values2, "-", color=colour, lw=1.6, label=f"{curve.kind} (period {curve.n})")
    if curve.points:
        ax.plot(curve.values[:1], curve.values2[:1], marker, color=colour, label="start (located on the branch)")
    ax.set(xlabel=param + (" [rad/s]" if param == "speed" else ""), ylabel=param2,
           title=f"{curve.kind} curve: the exact boundary in ({param}, {param2})")
    ax.legend(fontsize=8)
    if path is not None:
        save_figure(fig, path, dpi=150)
    return fig
