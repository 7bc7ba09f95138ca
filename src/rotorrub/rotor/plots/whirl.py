"""The whirl cycle's branch: its amplitude against speed, with the Hopf point and the bifurcations."""

from __future__ import annotations

import os
from typing import Any

import matplotlib.pyplot as plt
from matplotlib.figure import Figure

from ...files.outputs import save_figure
from .orbits import KIND_STYLE, _runs


def plot_whirl(result: Any, path: str | os.PathLike | None = None) -> Figure:
    """Amplitude (largest distance from the cycle's mean, / h) of the whirl cycles against speed [rad/s].

    Stable solid, unstable dashed; the equilibrium at amplitude 0 (stable
    below the threshold, unstable above), the Hopf point on it (H) and
    each bifurcation marked and labelled as in the branch diagrams (F fold,
    G grazing, ...). Returns the Figure (saved to ``path`` if given).
    """
    fig, ax = plt.subplots(figsize=(9, 5), constrained_layout=True)
    br, hopf = result.branch, result.hopf
    if br is not None and br.points:
        vals, amps, stab = br.values, br.amplitudes, br.stable
        for a, e, st in _runs(stab):
            ax.plot(vals[a:e], amps[a:e], "-" if st else "--", color="k", lw=1.6 if st else 1.1,
                    label=f"whirl cycle, {'stable' if st else 'unstable'}")
        seen = set()
        for i, bif in enumerate(br.bifurcations):
            marker, colour, label = KIND_STYLE.get(bif.kind, ("x", "k", bif.kind))
            v, y = float(bif.value), float(bif.amplitude)
            ax.plot([v], [y], marker, color=colour, ms=7, mfc="none" if bif.kind.startswith("grazing") else colour,
                    label=bif.kind if bif.kind not in seen else None)
            seen.add(bif.kind)
            ax.annotate(f"{label} {v:.5g}", (v, y), textcoords="offset points", xytext=(4, 6 if i % 2 == 0 else -12),
                        fontsize=7, color=colour)  # neighbours (a grazing beside its fold) above and below
    if hopf is not None:
        # The equilibrium (amplitude 0): stable below the linear threshold, unstable above it.
        lo, hi = ax.get_xlim() if br is not None and br.points else (0.9 * hopf.value, 1.1 * hopf.value)
        ax.plot([lo, hopf.value], [0.0, 0.0], "-", color="tab:blue", lw=1.6, label="equilibrium, stable")
        ax.plot([hopf.value, hi], [0.0, 0.0], "--", color="tab:blue", lw=1.1, label="equilibrium, unstable")
        ax.set_xlim(lo, hi)
        ax.plot([hopf.value], [0.0], "*", color="tab:red", ms=10, label=f"Hopf ({hopf.kind})")
        ax.annotate(f"H {hopf.value:.5g}", (hopf.value, 0.0), textcoords="offset points", xytext=(4, 6), fontsize=7,
                    color="tab:red")
    handles, labels = ax.get_legend_handles_labels()
    uniq = dict(zip(labels, handles, strict=False))
    ax.legend(uniq.values(), uniq.keys(), fontsize=8, loc="best")
    ax.set(xlabel="speed [rad/s]", ylabel="cycle amplitude / h",
           title="Oil-whirl cycles of the autonomous rotor (em = r0 = 0): stable solid, unstable dashed")
    if path is not None:
        save_figure(fig, path, dpi=150)
    return fig
