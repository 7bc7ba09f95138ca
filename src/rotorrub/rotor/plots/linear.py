"""Linear rotordynamics figures: Campbell diagram with log decrement and bearing coefficients; Bode and polar unbalance response."""

from __future__ import annotations

import os
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ...files.outputs import save_figure


_WHIRL_STYLE = {"forward": ("tab:red", "^", "forward whirl"), "backward": ("tab:blue", "v", "backward whirl")}
_RPM = 60.0 / (2.0 * np.pi)


def _rpm_axis(ax) -> None:
    sec = ax.secondary_xaxis("top", functions=(lambda w: w * _RPM, lambda n: n / _RPM))
    sec.set_xlabel("rpm")


def plot_campbell(result: Any, path: str | os.PathLike | None = None) -> Figure:
    """(a) Campbell diagram (damped natural frequencies [rad/s] against speed, forward/backward whirl, 1X line,
    critical speeds, threshold), (b) log decrement, (c) bearing stiffness and damping against speed,
    (d) against the Sommerfeld number. Writes ``path`` if given."""
    pts = result.points
    speeds = result.speeds
    fig, axes = plt.subplots(2, 2, figsize=(13, 9), constrained_layout=True)
    (a_c, a_d), (a_k, a_s) = axes
    for whirl, (color, marker, label) in _WHIRL_STYLE.items():
        for body, filled in (("disk", True), ("journal", False), ("stator", None)):
            sel = [(p.speed, m) for p in pts for m in p.modes if m.whirl == whirl and max(m.participation, key=m.participation.get) == body]
            if not sel:
                continue
            xs = [w for w, _ in sel]
            fs = [m.frequency for _, m in sel]
            ld = [m.log_decrement for _, m in sel]
            style = {"s": 9, "marker": marker, "label": f"{label}, mostly {body}"}
            if filled is None:
                style.update(marker="x", c=color)
            elif filled:
                style.update(c=color)
            else:
                style.update(facecolors="none", edgecolors=color)
            a_c.scatter(xs, fs, **style)
            a_d.scatter(xs, ld, **style)
    a_c.plot(speeds, speeds, color="k", lw=0.9, label="1X")
    a_c.plot(speeds, 0.5 * speeds, color="0.5", lw=0.8, ls=":", label="0.5X")
    for i, cs in enumerate(result.critical_speeds):
        a_c.plot([cs], [cs], "ko", mfc="none", ms=9, label="critical speed" if i == 0 else None)
    th = result.threshold
    for ax in (a_c, a_d):
        if th is not None:
            ax.axvline(th.speed, color="tab:purple", ls="--", lw=1.0, label=f"threshold {th.speed:.1f} rad/s" if ax is a_c else None)
    if th is not None:
        a_c.plot([th.speed], [th.whirl_frequency], "*", color="tab:purple", ms=12, label=f"whirl at threshold ({th.frequency_ratio:.3f}X)")
    touching = result.touching
    if touching:
        a_c.axvspan(min(touching), max(touching), color="0.85", zorder=0, label="disk touches stator at rest (rub left out)")
    a_c.set(xlabel="shaft speed [rad/s]", ylabel="damped natural frequency [rad/s]", title="(a) Campbell diagram",
            ylim=(0, max(1.05 * speeds.max(), 1.0)))
    a_c.legend(fontsize=7, loc="upper left", framealpha=0.6)
    _rpm_axis(a_c)
    a_d.axhline(0.0, color="k", lw=0.8)
    a_d.set(xlabel="shaft speed [rad/s]", ylabel="log decrement  -2 pi Re/|Im|", title="(b) log decrement (< 0: unstable)")
    a_d.legend(fontsize=7, framealpha=0.6)
    lds = [m.log_decrement for p in pts for m in p.modes if m.log_decrement is not None]
    if lds and max(lds) > 10:  # a nearly critically damped film mode would squash the interesting range near zero
        a_d.set_ylim(min(-0.5, 1.1 * min(lds)), 10)

    if all(p.coefficients is None for p in pts):
        for ax in (a_k, a_s):
            ax.text(0.5, 0.5, "pinned bearing: no film coefficients", ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()
    else:
        som = np.array([p.equilibrium.sommerfeld or np.nan for p in pts])
        a_k2 = a_k.twinx()
        a_s2 = a_s.twinx()
        for name, ls in (("xx", "-"), ("xy", "--"), ("yx", "-."), ("yy", ":")):
            k = np.array([getattr(p.coefficients, "k" + name) for p in pts])
            c = np.array([getattr(p.coefficients, "c" + name) for p in pts])
            a_k.plot(speeds, k, color="tab:green", ls=ls, label=f"k{name}")
            a_k2.plot(speeds, c, color="tab:orange", ls=ls, label=f"c{name}")
            a_s.plot(som, k, color="tab:green", ls=ls, label=f"k{name}")
            a_s2.plot(som, c, color="tab:orange", ls=ls, label=f"c{name}")
        for ax, ax2, xl, title in ((a_k, a_k2, "shaft speed [rad/s]", "(c) film coefficients against speed"),
                                   (a_s, a_s2, "Sommerfeld number  S = (mu N L D / W)(R/c)^2", "(d) against the Sommerfeld number")):
            ax.set_yscale("symlog", linthresh=1e5)
            ax2.set_yscale("symlog", linthresh=1e2)
            ax.set(xlabel=xl, ylabel="stiffness [N/m] (green)", title=title)
            ax2.set_ylabel("damping [N s/m] (orange)")
            h1, l1 = ax.get_legend_handles_labels()
            h2, l2 = ax2.get_legend_handles_labels()
            ax.legend(h1 + h2, l1 + l2, fontsize=7, ncol=2, loc="best")
        a_s.set_xscale("log")
    p = result.params
    fig.suptitle(f"Linearised rotor ({p.stator} stator, {p.bearing} bearing) about its static equilibrium, rub left out")
    if path is not None:
        save_figure(fig, path, dpi=150)
    return fig


def plot_response(result: Any, path: str | os.PathLike | None = None) -> Figure:
    """Bode plot (major semi-axis [m] and phase lag [deg] of disk and journal against speed, the rub clearance h,
    the peaks with their amplification factors, the operating range) and the polar plot of the disk. Writes ``path`` if given."""
    pts = result.points
    s = result.speeds
    fig = plt.figure(figsize=(13, 8.5), constrained_layout=True)
    gs = fig.add_gridspec(2, 2, width_ratios=(1.6, 1))
    a_amp = fig.add_subplot(gs[0, 0])
    a_ph = fig.add_subplot(gs[1, 0], sharex=a_amp)
    a_pol = fig.add_subplot(gs[:, 1], projection="polar")
    for body, color in (("disk", "tab:blue"), ("journal", "tab:green")):
        amp = np.array([p.semi_axis(body) for p in pts])
        if not np.any(amp > 0):
            continue
        ph = np.array([np.nan if (v := p.phase_deg(body)) is None else v for p in pts])
        a_amp.plot(s, amp * 1e6, color=color, label=f"{body} (major semi-axis)")
        a_ph.plot(s, ph, color=color, label=body)
    h = result.params.h
    a_amp.axhline(h * 1e6, color="tab:red", ls="--", lw=1.0, label="rub clearance h")
    if result.clearance_speed is not None:
        a_amp.axvline(result.clearance_speed, color="tab:red", lw=0.8, ls=":", label=f"orbit reaches h at {result.clearance_speed:.1f} rad/s")
    for k in result.peaks:
        af = "n/a" if k.amplification_factor is None else f"{k.amplification_factor:.2f}"
        a_amp.annotate(f"{k.speed:.0f} rad/s\nAF {af}", (k.speed, k.amplitude * 1e6), textcoords="offset points", xytext=(6, 6), fontsize=8)
        a_amp.plot([k.speed], [k.amplitude * 1e6], "k.")
        if k.half_power is not None:
            a_amp.hlines(k.amplitude / np.sqrt(2) * 1e6, *k.half_power, color="0.4", lw=0.8)
    if result.operating is not None:
        for ax in (a_amp, a_ph):
            ax.axvspan(*result.operating, color="tab:orange", alpha=0.15, label="operating range" if ax is a_amp else None)
    a_amp.set(ylabel="amplitude [um]", title="(a) Bode: amplitude (linear, synchronous)")
    a_amp.legend(fontsize=8)
    _rpm_axis(a_amp)
    a_ph.set(xlabel="shaft speed [rad/s]", ylabel="phase lag behind the unbalance [deg]", title="(b) Bode: phase", ylim=(0, 360))
    a_ph.set_yticks([0, 90, 180, 270, 360])
    a_ph.legend(fontsize=8)
    fwd = np.array([(p.amplitudes["disk"][0] + 1j * p.amplitudes["disk"][1]) / 2 for p in pts])
    a_pol.plot(-np.angle(fwd), np.abs(fwd) * 1e6, color="tab:blue")
    sc = a_pol.scatter(-np.angle(fwd), np.abs(fwd) * 1e6, c=s, s=6, cmap="viridis")
    fig.colorbar(sc, ax=a_pol, label="shaft speed [rad/s]", shrink=0.6, pad=0.1)
    a_pol.set_title("(c) polar: disk forward component [um], angle = lag")
    p = result.params
    fig.suptitle(f"Unbalance response (em = {p.em:g} m, r0 = {p.r0:g} m), {p.stator} stator, {p.bearing} bearing")
    if path is not None:
        save_figure(fig, path, dpi=150)
    return fig
