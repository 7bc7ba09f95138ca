"""Sweeps: bifurcation diagrams and parameter maps, parallel and resumable.

``grid`` says over which values, ``plan`` what is computed (axes,
continuation, blocks), ``worker`` computes a block, ``executors`` say where
(here, a process pool, Dask), ``store`` writes the Zarr store block by
block, ``run`` ties them together. Only ``grid`` loads without the compiled
kernels; the rest load on first use.
"""

from importlib import import_module

from .grid import Axis, grid_range, parse_range, parse_span

_LAZY = {
    "CONTINUATIONS": "plan",
    "SweepSpec": "plan",
    "DaskCluster": "executors",
    "LocalPool": "executors",
    "Serial": "executors",
    "default_workers": "executors",
    "STATUS_LABELS": "store",
    "StoreError": "store",
    "open_dataset": "store",
    "SweepResult": "run",
    "run_sweep": "run",
    "sweep": "run",
}

__all__ = ["Axis", "grid_range", "parse_range", "parse_span", *_LAZY]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(import_module(f"{__name__}.{_LAZY[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
