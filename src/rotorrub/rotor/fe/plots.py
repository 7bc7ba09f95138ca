"""Figures of the finite-element rotor's linear results: Campbell diagram, unbalance response (Bode), mode shapes,
undamped critical speed map. Written through :func:`rotorrub.files.outputs.save_figure` (atomic, marked)."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

import numpy as np

from ...files.outputs import save_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from .assembly import FERotor

_COLORS = {"forward": "tab:red", "backward": "tab:blue", "mixed": "0.5"}


def _name(rotor) -> str:
    """The rotor's source as a title: a file's name, or the preset."""
    import pathlib

    src = str(rotor.source)
    return pathlib.Path(src).name if "/" in src else src


def _figure(*args, **kwargs):
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt.subplots(*args, **kwargs)


def _done(fig, path):
    if path is not None:
        save_figure(fig, path, dpi=150)
        import matplotlib.pyplot as plt

        plt.close(fig)
    return fig


def plot_campbell(result: Any, path: str | os.PathLike | None = None) -> Figure:
    """``result``: a :class:`~rotorrub.rotor.fe.linear.FECampbellResult`. (a) damped natural frequencies [rad/s] against speed, by whirl, with 1X, the critical speeds and the threshold;
    (b) log decrements."""
    fig, (a, b) = _figure(1, 2, figsize=(12, 5))
    s = result.speeds
    top = 1.5 * s.max()
    for kind, color in _COLORS.items():
        xs, fs, ds = [], [], []
        for p in result.points:
            for m in p.modes:
                if m.whirl == kind and m.frequency <= top:
                    xs.append(p.speed)
                    fs.append(m.frequency)
                    ds.append(m.log_decrement)
        if xs:
            a.scatter(xs, fs, s=4, color=color, label=kind)
            b.scatter(xs, ds, s=4, color=color, label=kind)
    a.plot([0, s.max()], [0, s.max()], "k--", lw=0.8, label="1X")
    for c in result.critical:
        a.plot([c.speed], [c.speed], "ko", ms=5, mfc="none")
    th = result.threshold
    if th is not None:
        a.axvline(th.speed, color="tab:purple", lw=1, label=f"threshold {th.speed:.1f} rad/s")
        b.axvline(th.speed, color="tab:purple", lw=1)
    a.set(xlabel="shaft speed [rad/s]", ylabel="damped natural frequency [rad/s]", ylim=(0, top), title="(a) Campbell diagram")
    a.legend(fontsize=7, loc="upper left")
    b.axhline(0.0, color="k", lw=0.8)
    lds = [m.log_decrement for p in result.points for m in p.modes if m.log_decrement is not None and m.frequency <= top]
    if lds and max(lds) > 5:
        b.set_ylim(min(-0.2, 1.1 * min(lds)), 5)
    b.set(xlabel="shaft speed [rad/s]", ylabel="log decrement [-]", title="(b) log decrement (< 0: unstable)")
    fig.suptitle(f"{_name(result.rotor)}: {result.rotor.n_nodes} nodes, {len(result.rotor.bearings)} bearings")
    fig.tight_layout()
    return _done(fig, path)


def plot_response(result: Any, path: str | os.PathLike | None = None) -> Figure:
    """``result``: a :class:`~rotorrub.rotor.fe.linear.FEResponseResult`. Bode plot: major semi-axis [m] and phase lag [deg] of every node with a disk, bearing or unbalance (all nodes if few)."""
    rotor = result.rotor
    nodes = sorted({d.n for d in rotor.disks} | {b.n for b in rotor.bearings if not b.rigid} | {u.node for u in rotor.unbalances})
    if rotor.n_nodes <= 8:
        nodes = list(range(rotor.n_nodes))
    fig, (a, b) = _figure(2, 1, figsize=(9, 7), sharex=True)
    s = result.speeds
    for i in nodes:
        amp = np.array([p.amplitude(i) for p in result.points])
        ph = np.array([np.nan if (v := p.phase_deg(i)) is None else v for p in result.points])
        line, = a.semilogy(s, np.where(amp > 0, amp, np.nan), label=f"node {i}")
        b.plot(s, ph, color=line.get_color())
        for k in result.peaks.get(i, []):
            a.annotate(f"AF {k.amplification_factor:.1f}" if k.amplification_factor else "AF n/a", (k.speed, k.amplitude), fontsize=7)
    if result.operating:
        a.axvspan(*result.operating, color="0.9", zorder=0, label="operating range")
    a.set(ylabel="major semi-axis [m]", title=f"{_name(rotor)}: unbalance response")
    a.legend(fontsize=7, ncol=2)
    b.set(xlabel="shaft speed [rad/s]", ylabel="phase lag [deg]", ylim=(0, 360))
    fig.tight_layout()
    return _done(fig, path)


def plot_mode_shapes(rotor: FERotor, ms: list, speed: float, path: str | os.PathLike | None = None) -> Figure:
    """Modes ``ms`` (:class:`~rotorrub.rotor.fe.linear.FEMode`) at ``speed`` [rad/s]: the deflected shaft line (major
    semi-axis of each node's orbit, normalised) and each node's orbit drawn across it, forward (red) or backward (blue)."""
    from .whirl import node_whirl

    cols = min(3, max(len(ms), 1))
    rows = max(1, -(-len(ms) // cols))
    fig, axes = _figure(rows, cols, figsize=(5 * cols, 3.2 * rows), squeeze=False)
    z = rotor.nodes_pos
    span = z[-1] - z[0] or 1.0
    theta = np.linspace(0, 2 * np.pi, 60)
    for ax, m in zip(axes.ravel(), ms, strict=False):
        X, Y = m.shape[:, 0], m.shape[:, 1]
        major = np.abs(X + 1j * Y) / 2 + np.abs(np.conj(X) + 1j * np.conj(Y)) / 2
        k = np.argmax(major)
        scale = major[k] or 1.0
        rot = np.exp(-1j * np.angle(X[k] if abs(X[k]) >= abs(Y[k]) else Y[k]))
        ax.plot(z, major / scale, "k-", lw=1)
        for zi, xi, yi, w in zip(z, X * rot / scale, Y * rot / scale, node_whirl(m.shape), strict=True):
            x = np.real(xi * np.exp(1j * theta))
            y = np.real(yi * np.exp(1j * theta))
            ax.plot(zi + 0.04 * span * x, y, color=_COLORS.get(w, "0.6"), lw=0.8)
        for b in rotor.bearings:
            ax.plot([z[b.n]], [-1.15], "k^", ms=6)
        for d in rotor.disks:
            ax.plot([z[d.n]], [0], "s", color="tab:brown", ms=6)
        ax.set(title=f"{m.frequency:.1f} rad/s, {m.whirl}, log dec {m.log_decrement:.3f}", xlabel="axial position [m]", ylim=(-1.3, 1.3))
    for ax in axes.ravel()[len(ms):]:
        ax.set_axis_off()
    fig.suptitle(f"{_name(rotor)}: mode shapes at {speed:g} rad/s (orbits: red forward, blue backward)")
    fig.tight_layout()
    return _done(fig, path)


def plot_ucs(ucs: Any, path: str | os.PathLike | None = None) -> Figure:
    """``ucs``: a :class:`~rotorrub.rotor.fe.linear.UCSMap`. API 684's undamped critical speed map: forward synchronous critical speeds [rad/s] against bearing stiffness [N/m],
    with each bearing's kxx and kyy against speed where given."""
    fig, ax = _figure(figsize=(8, 6))
    for j in range(ucs.speeds.shape[1]):
        ax.loglog(ucs.stiffness, ucs.speeds[:, j], "k-", lw=1.2, label="critical speeds" if j == 0 else None)
    for i, (sp, k) in enumerate(ucs.bearing_stiffness):
        ax.loglog(k[:, 0], sp, "--", label=f"bearing {i} kxx")
        ax.loglog(k[:, 1], sp, ":", label=f"bearing {i} kyy")
    ax.set(xlabel="bearing stiffness [N/m]", ylabel="undamped critical speed [rad/s]", title=f"{_name(ucs.rotor)}: undamped critical speed map")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return _done(fig, path)
