"""The running Lyapunov estimate over time (the paper's Figs 12-13)."""

from __future__ import annotations

import os
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from ...files.outputs import save_figure



def _rotor_text(params: Any) -> str:
    """The Jeffcott rotor's stator, or a finite-element machine by its source."""
    return f"machine {params.source}" if hasattr(params, "rotor_model") else f"{params.stator} stator"


def plot_lyapunov(result: Any, path: str | os.PathLike | None = None, ax: Axes | None = None) -> Figure:
    """Running estimate of the largest exponent per revolution against revolutions measured.

    ``result`` is a :class:`rotorrub.rotor.exponents.LyapunovResult`. The band is the
    final value +- its batch-means uncertainty.
    """
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(8, 4.5), constrained_layout=True)
    running = result.running
    revs = np.arange(1, running.size + 1)
    ax.plot(revs, running, lw=1.0, color="k")
    ax.axhline(0.0, color="0.5", lw=0.8)
    if np.isfinite(result.mle):
        ax.axhspan(result.mle - result.uncertainty, result.mle + result.uncertainty, color="tab:blue", alpha=0.2,
                   label=f"MLE = {result.mle:.4g} +- {result.uncertainty:.2g} per revolution")
        ax.legend(loc="best", fontsize=9)
    ax.set(xlabel="revolutions measured", ylabel="largest Lyapunov exponent [1/revolution]",
           title=f"Maximum Lyapunov exponent, {_rotor_text(result.params)} at {result.speed:g} rad/s")
    if path is not None:
        save_figure(fig, path, dpi=150)
    return fig
