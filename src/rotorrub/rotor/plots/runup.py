"""Run-up / coast-down figures: Bode, polar, waterfall (cascade), full spectrum, spectrogram, orbit, keyphasor, centreline.

Rub intervals are shaded on every plot that has a speed axis (red: forward
whirl, blue: backward whirl, with the side of the stator touched in the
legend). Several results (a run-up and a coast-down) overlay on the Bode,
polar and centreline plots, so jumps and hysteresis show.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from ...files.outputs import save_figure
from ..models.model import rotor_model

if TYPE_CHECKING:
    from matplotlib.axes import Axes


ORDER_LINES = ((1.0, "1X"), (2.0, "2X"), (0.5, "½X"), (-1.0, "-1X"))
_UM = 1e6
_WHIRL_COLOUR = {"forward": "tab:red", "backward": "tab:blue"}
_MAX_CASCADE_LINES = 40
KINDS = ("overview", "bode", "polar", "waterfall", "full-spectrum", "spectrogram", "orbit", "keyphasor", "centreline")


def _shade_rub(ax: Axes, result: Any, vertical: bool = True, sides: bool = False) -> None:
    """Shade each rub interval; with ``sides``, mark where on the stator the disk touches
    (the mean contact direction over the interval, degrees from +x towards +y)."""
    seen = set()
    tr = result.tracking
    for a, b, whirl in result.rub_intervals:
        if sides:
            sel = (tr["speed"] >= min(a, b)) & (tr["speed"] <= max(a, b)) & (tr["rub_fraction"] > 0)
            ang = np.radians(tr["contact_angle_deg"][sel])
            if ang.size:
                mean = np.degrees(np.angle(np.sum(tr["rub_fraction"][sel] * np.exp(1j * ang))))
                ax.annotate(f"contact {mean:+.0f}°", xy=(0.5 * (a + b), 0.985), xycoords=("data", "axes fraction"),
                            ha="center", va="top", fontsize=7, color=_WHIRL_COLOUR[whirl])
        lo, hi = min(a, b), max(a, b)
        if hi - lo < 1e-9:
            hi = lo + 0.5
            lo = lo - 0.5
        label = None if whirl in seen else f"rub, {whirl} whirl"
        seen.add(whirl)
        span = ax.axvspan if vertical else ax.axhspan
        span(lo, hi, color=_WHIRL_COLOUR[whirl], alpha=0.15, lw=0, label=label)


def _label(result: Any) -> str:
    return f"{'run-up' if result.profile.direction == 'up' else 'coast-down'} {result.profile.start:g}->{result.profile.end:g} rad/s"


def plot_bode(results: Sequence[Any], ax_amp: Axes, ax_phase: Axes) -> None:
    """1X amplitude (major semi-axis) and phase lag against speed; 2X and 1/2X dashed; the journal's 1X dotted."""
    for n, r in enumerate(results):
        tr = r.tracking
        w = tr["speed"]
        line = ax_amp.plot(w, _UM * tr["amplitude_1x_filtered"], lw=1.2, label=f"1X disk (16-rev tracking filter), {_label(r)}")[0]
        col = line.get_color()
        ax_amp.plot(w, _UM * tr["amplitude_1x"], lw=0.4, color=col, alpha=0.35, label="1X disk, each revolution" if n == 0 else None)
        ax_amp.plot(w, _UM * tr["amplitude_2x"], "--", lw=0.7, color=col, label="2X disk" if n == 0 else None)
        ax_amp.plot(w, _UM * tr["amplitude_half_x"], "-.", lw=0.7, color=col, alpha=0.7, label="½X disk" if n == 0 else None)
        if "journal_amplitude_1x" in tr:
            ax_amp.plot(w, _UM * tr["journal_amplitude_1x"], ":", lw=0.9, color=col, label="1X journal" if n == 0 else None)
        ax_phase.plot(w, tr["phase_1x_deg"], ".", ms=1.0, color=col, alpha=0.3)
        ax_phase.plot(w, tr["phase_1x_filtered_deg"], ".", ms=1.5, color=col)
        if n == 0:
            _shade_rub(ax_amp, r, sides=True)
            _shade_rub(ax_phase, r)
    r = results[0]
    steady = r.steady_linear_response()
    if steady is not None:
        w, amp, ph = steady
        ax_amp.plot(w, _UM * amp, "k-", lw=0.6, alpha=0.6, label="steady state (linear, no rub)")
        ax_phase.plot(w, ph, "k-", lw=0.6, alpha=0.6)
    if r.rub_clearance is not None:
        ax_amp.axhline(_UM * r.rub_clearance, color="r", lw=0.6, ls="--", label="rub clearance h")
    ax_amp.set(ylabel="amplitude [µm]", title="(a) Bode: order-tracked amplitude")
    ax_amp.legend(fontsize=7, loc="upper right")
    ax_phase.set(xlabel="shaft speed [rad/s]", ylabel="1X phase lag [deg]", ylim=(0, 360), yticks=range(0, 361, 90), title="(b) Bode: 1X phase")


def plot_polar(results: Sequence[Any], ax: Axes) -> None:
    """The 1X vector of x (amplitude, phase lag) as a polar plot, one point per revolution, coloured by speed."""
    for r in results:
        tr = r.tracking
        sc = ax.scatter(np.radians(tr["phase_1x_deg"]), _UM * tr["amplitude_1x"], c=tr["speed"], s=2, cmap="viridis")
    ax.figure.colorbar(sc, ax=ax, label="shaft speed [rad/s]", shrink=0.7)
    ax.set_title("polar: 1X amplitude [µm] and phase lag")


def _cascade(ax: Axes, result: Any, full: bool) -> None:
    sts, speeds = result.short_time_spectra(component="orbit" if full else "x")
    f = sts.frequency
    amp = sts.amplitude * _UM
    if not full:  # a conventional waterfall: the one-sided spectrum of x = Re z (both sides folded)
        keep = f >= 0
        f, amp = f[keep], 2 * amp[:, keep]
    rows = np.linspace(0, len(speeds) - 1, min(_MAX_CASCADE_LINES, len(speeds))).astype(int)
    span = np.ptp(speeds) if len(speeds) > 1 else 1.0
    scale = 4.0 * span / len(rows) / max(float(np.nanmax(amp[rows])), 1e-30)
    for i in rows:
        ax.plot(f, speeds[i] + scale * amp[i], lw=0.6, color="k")
    wmax = max(result.profile.start, result.profile.end)
    w = np.linspace(min(result.profile.start, result.profile.end), wmax, 50)
    for m, name in ORDER_LINES:
        if m < 0 and not full:
            continue
        ax.plot(m * w / (2 * np.pi), w, lw=0.7, ls="--", alpha=0.7, label=name)
    _shade_rub(ax, result, vertical=False)
    top = 2.5 * wmax / (2 * np.pi)
    ax.set_xlim(-top if full else 0, top)
    ax.set(xlabel="frequency [Hz]" + ("  (negative: backward whirl)" if full else ""), ylabel="shaft speed [rad/s]")
    ax.legend(fontsize=7, loc="upper right")


def plot_waterfall(result: Any, ax: Axes) -> None:
    """Cascade of short-time amplitude spectra of x1 (disk), stacked by speed, with order lines."""
    _cascade(ax, result, full=False)
    ax.set_title("(c) waterfall of x (disk)")


def plot_full_spectrum(result: Any, ax: Axes) -> None:
    """Cascade of short-time full spectra of x1 + i y1: forward whirl right, backward left."""
    _cascade(ax, result, full=True)
    ax.set_title("(d) full-spectrum cascade of x + i y (disk)")


def plot_spectrogram(result: Any, ax: Axes) -> None:
    """Full-spectrum spectrogram (time down, frequency across, dB), order lines over it."""
    sts, speeds = result.short_time_spectra(windows=120)
    amp = np.maximum(sts.amplitude * _UM, 1e-6)
    mesh = ax.pcolormesh(sts.frequency, sts.time, 20 * np.log10(amp), shading="nearest", cmap="magma")
    ax.figure.colorbar(mesh, ax=ax, label="amplitude [dB re 1 µm]")
    for m, name in ORDER_LINES:
        ax.plot(m * speeds / (2 * np.pi), sts.time, lw=0.7, ls="--", label=name)
    top = 2.5 * max(result.profile.start, result.profile.end) / (2 * np.pi)
    ax.set(xlim=(-top, top), xlabel="frequency [Hz] (negative: backward whirl)", ylabel="time [s]", title="full-spectrum spectrogram (disk)")
    for a, b, whirl in result.rub_intervals:
        tr = result.tracking
        sel = (tr["speed"] >= min(a, b)) & (tr["speed"] <= max(a, b))
        if sel.any():
            ax.axhspan(tr["time"][sel].min(), tr["time"][sel].max(), xmin=0.97, xmax=1.0, color=_WHIRL_COLOUR[whirl])
    ax.legend(fontsize=7, loc="upper left")


def plot_keyphasor(results: Sequence[Any], ax: Axes, steady=None, coordinate: str | None = None) -> None:
    """The once-per-revolution samples (phi = 2 pi n) against speed: a run-up's bifurcation diagram.

    ``steady``: a bifurcation store's Dataset (``xr.open_zarr``; a speed sweep) drawn underneath, so a
    quasi-static run-up can be checked against the stable branches and a jump against where they end.
    ``coordinate``: default the tracked node's x (the Jeffcott rotor's x1).
    """
    coordinate = coordinate or results[0].state_names[results[0].tracked.x]
    if steady is not None:
        from .sweep import plot_bifurcation

        plot_bifurcation(steady, coordinate=coordinate, ax=ax)
        ax.set_title("")
        # The steady points on top and large enough to see beside the dense run-up samples.
        for line in ax.get_lines():
            line.set(markersize=6, zorder=3, markeredgecolor="k", markeredgewidth=0.4, label=f"steady, {line.get_label()}")
        for coll in ax.collections:
            coll.set(sizes=[22], zorder=3, edgecolor="k", linewidth=0.4, label=f"steady, {coll.get_label()}")
    for r in results:
        i = r.state_names.index(coordinate)
        w = r.profile.speed(r.keyphasor[:, rotor_model(r.params).n_states] / r.speed_ref)  # the time state
        ax.plot(w, r.keyphasor[:, i], "-", lw=0.8, zorder=2, label=f"keyphasor samples, {_label(r)}")
    _shade_rub(ax, results[0])
    ax.set(xlabel="shaft speed [rad/s]", ylabel=f"{coordinate} / h at phi = 2 pi n",
           title="once-per-revolution samples" + (" over the steady bifurcation diagram" if steady is not None else ""))
    ax.legend(fontsize=7, loc="best", markerscale=6)


def plot_orbit(result: Any, ax: Axes) -> None:
    """The disk relative to the stator over the whole run, coloured by speed, against the clearance circle."""
    d = result.dense
    x, y = rotor_model(result.params).rub_offset(d)
    step = max(1, x.size // 200_000)
    sc = ax.scatter(x[::step], y[::step], c=result.speed[::step], s=0.3, cmap="viridis", rasterized=True)
    th = np.linspace(0, 2 * np.pi, 400)
    ax.plot(np.cos(th), np.sin(th), "r--", lw=1, label="clearance r = h")
    ax.figure.colorbar(sc, ax=ax, label="shaft speed [rad/s]")
    ax.set(xlabel="(x1 - xs) / h", ylabel="(y1 - ys) / h", title="disk orbit over the run", aspect="equal")
    ax.legend(fontsize=7, loc="upper right")


def plot_centreline(results: Sequence[Any], ax_plane: Axes, ax_ecc: Axes) -> None:
    """The journal's mean position per revolution in its clearance (x2/c, y2/c), and its eccentricity against speed."""
    th = np.linspace(0, 2 * np.pi, 400)
    ax_plane.plot(np.cos(th), np.sin(th), "k-", lw=0.8, label="bearing clearance")
    for r in results:
        tr = r.tracking
        c = r.journal_clearance
        sc = ax_plane.scatter(tr["journal_x"] / c, tr["journal_y"] / c, c=tr["speed"], s=3, cmap="viridis")
        ax_ecc.plot(tr["speed"], tr["journal_eccentricity"], lw=1, label=_label(r))
    ax_plane.figure.colorbar(sc, ax=ax_plane, label="shaft speed [rad/s]")
    ax_plane.set(xlabel="x2 / c", ylabel="y2 / c", title="shaft centreline (journal mean position)", aspect="equal")
    _shade_rub(ax_ecc, results[0])
    ax_ecc.set(xlabel="shaft speed [rad/s]", ylabel="eccentricity ratio |mean| / c", ylim=(0, 1), title="journal eccentricity")
    ax_ecc.legend(fontsize=7)


def plot_runup(result: Any | Sequence[Any], path: str | os.PathLike | None = None, kind: str = "overview",
               steady=None) -> Figure:
    """One figure of ``kind``; with several results (run-up and coast-down) the Bode, polar,
    keyphasor and centreline plots overlay them. ``steady``: a bifurcation store's Dataset
    under the ``keyphasor`` plot. Written to ``path`` if given."""
    results = [result] if not isinstance(result, (list, tuple)) else list(result)
    first = results[0]
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {', '.join(KINDS)}; got {kind!r}")
    if first.revolutions == 0:
        fig = _nothing_run(first)
    elif kind == "overview":
        fig, axes = plt.subplots(2, 2, figsize=(14, 9), constrained_layout=True)
        plot_bode(results, axes[0, 0], axes[1, 0])
        plot_waterfall(first, axes[0, 1])
        plot_full_spectrum(first, axes[1, 1])
    elif kind == "bode":
        fig, (a, b) = plt.subplots(2, 1, figsize=(9, 8), sharex=True, constrained_layout=True)
        plot_bode(results, a, b)
    elif kind == "polar":
        fig = plt.figure(figsize=(7, 7), constrained_layout=True)
        plot_polar(results, fig.add_subplot(projection="polar"))
    elif kind == "waterfall":
        fig, ax = plt.subplots(figsize=(9, 8), constrained_layout=True)
        plot_waterfall(first, ax)
    elif kind == "full-spectrum":
        fig, ax = plt.subplots(figsize=(10, 8), constrained_layout=True)
        plot_full_spectrum(first, ax)
    elif kind == "spectrogram":
        fig, ax = plt.subplots(figsize=(10, 8), constrained_layout=True)
        plot_spectrogram(first, ax)
    elif kind == "orbit":
        fig, ax = plt.subplots(figsize=(8, 7), constrained_layout=True)
        plot_orbit(first, ax)
    elif kind == "keyphasor":
        fig, ax = plt.subplots(figsize=(10, 6), constrained_layout=True)
        plot_keyphasor(results, ax, steady=steady)
    elif kind == "centreline":
        if not first.has_journal:
            raise ValueError("centreline: the journal is pinned (bearing = rigid); there is no centreline to draw")
        fig, (a, b) = plt.subplots(1, 2, figsize=(13, 6), constrained_layout=True)
        plot_centreline(results, a, b)
    fig.suptitle(f"{first.what}: {_label(first)}, status {first.status}")
    if path is not None:
        save_figure(fig, path, dpi=130)
    return fig


def _nothing_run(result: Any) -> Figure:
    """The figure of a run that failed before its first revolution (its starting run failed): the reason, in words."""
    import textwrap

    fig, ax = plt.subplots(figsize=(9, 4), constrained_layout=True)
    ax.set_axis_off()
    ax.text(0.5, 0.5, "\n".join(textwrap.wrap(result.message or f"status {result.status}", 80)), ha="center", va="center",
            transform=ax.transAxes, fontsize=10)
    return fig
