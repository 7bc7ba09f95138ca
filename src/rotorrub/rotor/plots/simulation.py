"""The single-speed figure: the paper's Figs 6-11 panels, the disk orbit, diagnostics."""

from __future__ import annotations

import os
import textwrap
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from ...files.outputs import save_figure
from ..models.model import rotor_model


_TIME_SERIES_PERIODS = 20
MESSAGE_WIDTH = 48  # characters of 9 pt monospace that fit the text panel of the 14-inch figure


def plot_simulation(result: Any, path: str | os.PathLike | None = None, coordinate: str = "x1") -> Figure:
    """Time series, phase plane, spectrum, Poincare map (the paper's Figs 6-11), disk orbit, diagnostics.

    ``result`` is a :class:`rotorrub.rotor.simulation.SimulationResult` (plots take
    results, they do not import the layers that make them). Returns the
    matplotlib Figure; writes it to ``path`` (PNG, PDF, SVG by suffix) if given.
    """
    i = result._index(coordinate)
    d_name = "d" + coordinate if ("d" + coordinate) in result.state_names else result.state_names[i + 1]
    j = result._index(d_name)
    dyn = result.params.stator == "dynamic"
    fig, axes = plt.subplots(2, 3, figsize=(14, 8.2), constrained_layout=True)
    (a_ts, a_ph, a_sp), (a_pm, a_orb, a_txt) = axes

    ts = result.time_series
    revs = result.tau / (2 * np.pi)
    ok = np.isfinite(ts[:, i])
    keep = ok & (revs >= revs[ok].max() - _TIME_SERIES_PERIODS) if ok.any() else ok
    a_ts.plot(revs[keep], ts[keep, i], lw=0.8)
    a_ts.set(xlabel="revolutions  tau / 2 pi", ylabel=f"{coordinate} / h", title="(a) time series")

    a_ph.plot(ts[ok, i], ts[ok, j], lw=0.5)
    a_ph.set(xlabel=f"{coordinate} / h", ylabel=f"d{coordinate}/dtau", title="(b) phase plane")

    if ok.all() and ts.shape[0] >= 8:
        sp = result.spectrum(coordinate)
        a_sp.plot(sp.order, sp.amplitude, lw=0.8)
        a_sp.set_xlim(0, min(5.0, sp.order.max()))
        sec = a_sp.secondary_xaxis("top", functions=(lambda o: o * result.speed / (2 * np.pi), lambda f: f * 2 * np.pi / result.speed))
        sec.set_xlabel("frequency [Hz]")
    a_sp.set(xlabel="frequency / running speed", ylabel=f"amplitude of {coordinate} / h", title="(c) amplitude spectrum")

    pm = result.poincare
    a_pm.plot(pm[:, i], pm[:, j], ".", ms=3, color="k")
    a_pm.set(xlabel=f"{coordinate} / h", ylabel=f"d{coordinate}/dtau", title="(d) Poincare map (tau = 2 pi n)")
    if ok.any():  # same window as the phase plane, as in the paper, so a fixed point reads as one dot
        a_pm.set_xlim(a_ph.get_xlim())
        a_pm.set_ylim(a_ph.get_ylim())

    model = rotor_model(result.params)
    dx, dy = model.rub_offset(ts[ok])
    th = np.linspace(0, 2 * np.pi, 400)
    a_orb.plot(np.cos(th), np.sin(th), "r--", lw=1, label="clearance r = h")
    a_orb.plot(dx, dy, lw=0.6, label="disk relative to stator" if dyn else "disk")
    a_orb.plot(*model.rub_offset(pm), ".", ms=3, color="k")
    a_orb.set_aspect("equal", adjustable="datalim")
    a_orb.set(xlabel="(x1 - xs) / h" if dyn else "x1 / h", ylabel="(y1 - ys) / h" if dyn else "y1 / h", title="(e) disk orbit")
    a_orb.legend(loc="upper right", fontsize=8)

    a_txt.axis("off")
    s = result.summary()
    lines = [
        f"speed            {result.speed:g} rad/s ({result.speed / (2 * np.pi):.2f} Hz)",
        f"stator / bearing {result.params.stator} / {result.params.bearing}",
        f"transient        {result.transient_used} rev" + (f" (settled, period {result.settled_order})" if result.settled_order else "") + f", sampled {result.periods} rev",
        f"status           {result.status}" + (f" ({result.failure_kind})" if result.failure_kind else ""),
        f"settled          {'n/a' if result.settled is None else ('yes' if result.settled else 'NO: transient still decaying')}",
        f"distinct Poincare points  {result.distinct_poincare_points()}",
        f"rub fraction     {_fmt(s['rub_fraction'])}",
        f"max |r|/h        {_fmt(s['max_relative_radius'])}",
        f"max contact force {_fmt(s['max_contact_force'])} N",
        f"min film thickness {_fmt(s['min_film_thickness'])} m",
        f"solver           {s['solver']['method']} rtol={s['solver'].get('rtol', '-')}",
    ]
    if result.message:
        # wrapped to the panel's width: an unwrapped line widened the panel and squeezed the other five
        lines.extend(textwrap.wrap(result.message, MESSAGE_WIDTH))
    text = a_txt.text(0.0, 1.0, "\n".join(lines), va="top", family="monospace", fontsize=9, clip_on=True)
    text.set_in_layout(False)  # the layout is fixed by the panels, whatever the text says
    fig.suptitle(f"rotorrub: {result.params.stator} stator at {result.speed:g} rad/s")
    if path is not None:
        save_figure(fig, path, dpi=120)
    return fig


def _fmt(v) -> str:
    return "n/a" if v is None else f"{v:.4g}"
