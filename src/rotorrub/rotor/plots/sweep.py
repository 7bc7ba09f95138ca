"""Sweep figures: bifurcation diagrams (the paper's Figs 4, 5, 14, 15), response
amplitude, and two-parameter maps. Each takes the Dataset of a sweep (lazy
from a store is fine: only the plotted variables are read)."""

from __future__ import annotations

import os

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.figure import Figure
from ...files.outputs import save_figure

_DIRECTION_STYLE = {"up": ("tab:blue", "speed up"), "down": ("tab:red", "speed down")}


def _axes_of(ds: xr.Dataset) -> list[str]:
    return [d for d in ds["status"].dims if d != "direction"]


def _label(ds: xr.Dataset, name: str) -> str:
    unit = ds[name].attrs.get("units", "")
    text = "shaft speed  Omega" if name == "speed" else name
    return f"{text} [{unit}]" if unit and unit != "-" else text


def _title(ds: xr.Dataset) -> str:
    if "machine" in ds.attrs:  # a finite-element machine (rotorrub.sweeps.store.machine_attrs)
        what = f"{ds.attrs['machine']}" + (f", rub node {ds.attrs['rub_node']}" if "rub_node" in ds.attrs else "")
    else:
        what = f"{ds.attrs.get('param_stator', '?')} stator"
    fixed = f" at {ds.attrs['speed']:g} rad/s" if "speed" in ds.attrs else ""
    return f"{what}{fixed}, {ds.attrs.get('continuation', 'fresh')} continuation"


def default_coordinate(ds: xr.Dataset, coordinate: str | None = None) -> str:
    """``coordinate``, or when None the sweep's own: ``x1``, on a finite-element machine's store its first rub
    station's x (attribute ``rub_coordinate``, :func:`rotorrub.sweeps.store.machine_attrs`)."""
    return str(ds.attrs.get("rub_coordinate", "x1")) if coordinate is None else coordinate


def _finish(fig, path):
    if path is not None:
        save_figure(fig, path, dpi=150)
    return fig


REGIME_COLOURS = {"period-n": "k", "quasi-periodic": "tab:green", "chaotic": "tab:red", "unsettled": "tab:orange",
                  "failed": "0.6", "non-periodic": "tab:purple"}


def plot_bifurcation(
    ds: xr.Dataset, coordinate: str | None = None, path: str | os.PathLike | None = None, ax: Axes | None = None,
    by_regime: bool = False,
) -> Figure:
    """Poincare coordinate against the swept quantity, as small dots (dimensionless).

    ``coordinate`` None: ``x1``, on a machine's store its first rub station's x (:func:`default_coordinate`).

    One dot per sampled revolution and grid point; with continuation
    ``both`` the up and down sweeps are overlaid in two colours, so
    coexisting attractors and jumps show; with ``by_regime`` the dots are
    coloured by the classified motion instead. Failed points are marked on
    the axis. Returns the Figure (saved to ``path`` if given).
    """
    axes = _axes_of(ds)
    if len(axes) != 1:
        raise ValueError("a bifurcation diagram needs a one-parameter sweep; this is a map (plot_map; on the command line --kind map)")
    name = axes[0]
    coordinate = default_coordinate(ds, coordinate)
    if coordinate not in [str(s) for s in ds["state"].values]:
        raise ValueError(f"unknown state {coordinate!r}; states are {', '.join(map(str, ds['state'].values))}")
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(10, 5.5), constrained_layout=True)
    x = np.asarray(ds[name].values)
    points = ds["poincare"].sel(state=coordinate)
    directions = [str(d) for d in ds["direction"].values] if "direction" in ds.dims else [None]
    for d in directions:
        y = np.asarray((points.sel(direction=d) if d else points).values)  # (n, samples)
        colour, label = _DIRECTION_STYLE.get(d, ("k", None))
        xx = np.repeat(x, y.shape[1])
        ok = np.isfinite(y.ravel())
        size = marker_area(x.size)
        if by_regime and "regime" in ds:
            from ...dynamics.classify import REGIMES

            codes = np.asarray((ds["regime"].sel(direction=d) if d else ds["regime"]).values)
            per_dot = np.repeat(codes, y.shape[1])
            for code, regime in enumerate(REGIMES):
                m = ok & (per_dot == code)
                if m.any():
                    ax.scatter(xx[m], y.ravel()[m], s=size, c=REGIME_COLOURS[regime], marker=".", linewidths=0,
                               rasterized=True, label=regime)
        else:
            ax.scatter(xx[ok], y.ravel()[ok], s=size, c=colour, marker=".", linewidths=0, rasterized=True, label=label)
        status = np.asarray((ds["status"].sel(direction=d) if d else ds["status"]).values)
        bad = status > 0
        if bad.any():
            ax.plot(x[bad], np.full(bad.sum(), np.nanmin(y) if np.isfinite(y).any() else 0.0), "x", color="tab:orange",
                    ms=3, label=f"failed ({int(bad.sum())})" if d in (None, "up") else None)
    if ds[name].attrs.get("scale") == "log":
        ax.set_xscale("log")
    ax.set(xlabel=_label(ds, name), ylabel=f"{coordinate} / h  at tau = 2 pi n", title=f"Bifurcation diagram: {_title(ds)}")
    ax.set_xlim(*padded_limits(x, ds[name].attrs.get("scale") == "log"))
    if directions != [None] or ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper left", markerscale=max(1.0, 6.0 / np.sqrt(size)), fontsize=8)
    return _finish(fig, path)


def plot_amplitude(ds: xr.Dataset, path: str | os.PathLike | None = None, ax: Axes | None = None) -> Figure:
    """Largest and smallest disk orbit radius |(x1, y1)| / h against the swept quantity (a machine: its first rub
    station's node)."""
    axes = _axes_of(ds)
    if len(axes) != 1:
        raise ValueError("a response-amplitude plot needs a one-parameter sweep")
    name = axes[0]
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(10, 4.5), constrained_layout=True)
    x = np.asarray(ds[name].values)
    directions = [str(d) for d in ds["direction"].values] if "direction" in ds.dims else [None]
    for d in directions:
        sel = (lambda v, d=d: v.sel(direction=d)) if d else (lambda v: v)
        colour, label = _DIRECTION_STYLE.get(d, ("k", ""))
        ax.plot(x, sel(ds["max_amplitude"]).values, "-", color=colour, lw=1, label=f"max {label}".strip())
        ax.plot(x, sel(ds["min_amplitude"]).values, "--", color=colour, lw=1, label=f"min {label}".strip())
    if "machine" in ds.attrs:
        if "rub_clearance" in ds.attrs:  # the first rub station's (a rigid or moving stator: its rest position)
            ax.axhline(float(ds.attrs["rub_clearance"]), color="tab:red", lw=0.8, ls=":",
                       label=f"rub clearance at node {ds.attrs.get('rub_node', '?')}")
    elif ds.attrs.get("param_stator") == "rigid":
        ax.axhline(1.0, color="tab:red", lw=0.8, ls=":", label="rub clearance r = h")
    if ds[name].attrs.get("scale") == "log":
        ax.set_xscale("log")
    ax.set(xlabel=_label(ds, name), ylabel="disk orbit radius / h", title=f"Response amplitude: {_title(ds)}")
    ax.set_xlim(*padded_limits(x, ds[name].attrs.get("scale") == "log"))
    ax.legend(fontsize=8)
    return _finish(fig, path)


def plot_map(
    ds: xr.Dataset, path: str | os.PathLike | None = None, ax: Axes | None = None, direction: str = "up",
    by_regime: bool = False,
) -> Figure:
    """Two-parameter map coloured by the number of distinct Poincare points.

    1 ... 16 are period-n orbits; "many" means more than 16 (quasi-periodic
    or chaotic, or a long period); grey marks failed points. With
    ``by_regime`` it is coloured by the classified motion instead.
    """
    axes = _axes_of(ds)
    if len(axes) != 2:
        raise ValueError("a map needs a two-parameter sweep (param2)")
    a1, a2 = axes
    if by_regime:
        return _regime_map(ds, a1, a2, path, ax, direction)
    n = ds["distinct_points"]
    status = ds["status"]
    if "direction" in ds.dims:
        n, status = n.sel(direction=direction), status.sel(direction=direction)
    grid = np.asarray(n.transpose(a2, a1).values, dtype=float)
    failed = np.asarray(status.transpose(a2, a1).values) > 0
    grid = np.where(grid > 16, 17, grid)
    grid[failed] = 0
    grid[np.asarray(status.transpose(a2, a1).values) < 0] = np.nan
    colours = ["0.6"] + [plt.get_cmap("tab20")(i) for i in range(16)] + ["k"]
    cmap = ListedColormap(colours)
    norm = BoundaryNorm(np.arange(-0.5, 18.5), cmap.N)
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(10, 6), constrained_layout=True)
    mesh = _mesh(ax, ds, a1, a2, grid, cmap=cmap, norm=norm)
    bar = fig.colorbar(mesh, ax=ax, ticks=range(18))
    bar.ax.set_yticklabels(["failed"] + [str(i) for i in range(1, 17)] + ["many"])
    bar.set_label("distinct Poincare points (period n)")
    for name, setter in ((a1, ax.set_xscale), (a2, ax.set_yscale)):
        if ds[name].attrs.get("scale") == "log":
            setter("log")
    ax.set(xlabel=_label(ds, a1), ylabel=_label(ds, a2), title=f"Map: {_title(ds)}")
    return _finish(fig, path)


AXES_WIDTH_PT = 650.0  # about the data width of a 10-inch bifurcation figure, in points
MIN_MARKER_PT = 0.5  # dots no smaller than this diameter [pt]: about a pixel at 150 dpi
MAX_MARKER_PT = 5.0


def marker_area(n_columns: int) -> float:
    """Scatter marker area [pt^2] for a diagram of ``n_columns`` grid points.

    Diameter: a third of a column's width (``AXES_WIDTH_PT / n``), between
    0.5 and 5 pt, so sparse diagrams show visible dots and dense ones keep
    columns apart (11 points: 5 pt; 2000 points: 0.5 pt).
    """
    d = float(np.clip(AXES_WIDTH_PT / max(int(n_columns), 1) / 3.0, MIN_MARKER_PT, MAX_MARKER_PT))
    return d * d


def padded_limits(values: np.ndarray, log: bool) -> tuple[float, float]:
    """Axis limits half a grid step beyond the first and last grid points (the outer cell edges),
    so points on the ends of the grid do not sit on the axes frame; never below 0 for a positive grid on a linear axis."""
    edges = cell_edges(values, log)
    return float(edges[0]), float(edges[-1])


def cell_edges(values: np.ndarray, log: bool) -> np.ndarray:
    """Edges of the cells centred on grid ``values``: midway between neighbours, geometrically on a log axis.

    On a linear axis, a grid of positive values gets a first edge of at least 0.

    (``pcolormesh(shading="nearest")`` puts them midway on a linear scale, which on a log axis
    shifts every row and hides most of the lowest one.)
    """
    v = np.log(np.asarray(values, dtype=float)) if log else np.asarray(values, dtype=float)
    if v.size == 1:
        half = 0.5 * abs(v[0]) if not log and v[0] != 0 else 0.5
        edges = np.array([v[0] - half, v[0] + half])
    else:
        mid = 0.5 * (v[1:] + v[:-1])
        edges = np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])
    if log:
        return np.exp(edges)
    if np.all(np.asarray(values, dtype=float) > 0) and edges[0] < 0:
        # a positive quantity (a speed, a stiffness): the first cell starts at 0, not at a negative value
        edges[0] = 0.0
    return edges


def _mesh(ax, ds, a1, a2, grid, **kw):
    x_edges, y_edges = (cell_edges(ds[a].values, ds[a].attrs.get("scale") == "log") for a in (a1, a2))
    mesh = ax.pcolormesh(x_edges, y_edges, grid, shading="flat", rasterized=True, **kw)
    ax.set_xlim(x_edges[0], x_edges[-1])  # the grid's cells exactly, not matplotlib's autoscaled margin
    ax.set_ylim(y_edges[0], y_edges[-1])
    return mesh


def _regime_map(ds, a1, a2, path, ax, direction):
    from ...dynamics.classify import REGIMES

    regime = ds["regime"].sel(direction=direction) if "direction" in ds.dims else ds["regime"]
    grid = np.asarray(regime.transpose(a2, a1).values, dtype=float)
    grid[grid < 0] = np.nan
    cmap = ListedColormap([REGIME_COLOURS[r] for r in REGIMES])
    norm = BoundaryNorm(np.arange(-0.5, len(REGIMES) + 0.5), cmap.N)
    fig, ax = (ax.figure, ax) if ax is not None else plt.subplots(figsize=(10, 6), constrained_layout=True)
    mesh = _mesh(ax, ds, a1, a2, grid, cmap=cmap, norm=norm)
    bar = fig.colorbar(mesh, ax=ax, ticks=range(len(REGIMES)))
    bar.ax.set_yticklabels(list(REGIMES))
    for name, setter in ((a1, ax.set_xscale), (a2, ax.set_yscale)):
        if ds[name].attrs.get("scale") == "log":
            setter("log")
    ax.set(xlabel=_label(ds, a1), ylabel=_label(ds, a2), title=f"Regimes: {_title(ds)}")
    return _finish(fig, path)


def plot_sweep(
    ds: xr.Dataset, path: str | os.PathLike | None = None, coordinate: str | None = None, by_regime: bool = False
) -> Figure:
    """The natural figure of a sweep: a map for two axes, else the bifurcation diagram."""
    if len(_axes_of(ds)) == 2:
        return plot_map(ds, path, by_regime=by_regime)
    return plot_bifurcation(ds, coordinate, path, by_regime=by_regime)
