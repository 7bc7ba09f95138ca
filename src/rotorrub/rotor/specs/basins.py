"""Specs of the basin jobs: basins at one speed (:class:`BasinsSpec`), fractions over speed (:class:`FractionsSpec`).

Import-cheap (no compiled module). States are :func:`rotorrub.simulate`'s:
lengths / h, derivatives d/dtau. The rules that need the model (a state it
has, starts inside the bearing wall) are checked where the starts are made
(:func:`rotorrub.rotor.basins.rotor_grid` / ``rotor_box``), naming the same fields.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...dynamics.integrate.solvers import Solver
from ...dynamics.numbers import is_subnormal
from ..params.schema import ParameterError, check_speed
from . import check_count, check_lyapunov_periods, check_positive, check_speeds, default_solver

BASIN_TRANSIENT = 500  # revolutions at most before a start must have settled (as the sweeps')
BASIN_PERIODS = 100  # revolutions sampled for a new attractor
BASIN_LYAPUNOV_PERIODS = 300  # revolutions of each non-periodic attractor's exponent (as ``classify``)
BASIN_EPS = 5  # box size [pixels] of the basin entropy (2-D grid)
MAX_EPS = 100_000  # no basin image is wider than this many pixels
FRACTION_THRESHOLD = 0.25  # match distance of attractors from one speed to the next (rotorrub.dynamics.basins.continue_fractions)
FRACTIONS_SEED = 0  # seed of the random starts over speed
BASIN_WIDTH = 0.05  # random starts drawn until every 95 % interval is narrower than this (rotorrub.dynamics.basins.sampling)
BASIN_BATCH = 100  # random starts per batch: the widths are looked at after each
DEFAULT_BOX = {"x1": (-1.5, 1.5), "y1": (-1.5, 1.5)}  # random starts' box when none is given (disk position / h)


# Starts are in units of the rub clearance h, and the stator stands at radius 1: a start a thousand
# clearances out (or moving that fast) is outside any machine.
MAX_START = 1e3
# Seeds are stored as 64-bit integers (a store's attributes, the JSON).
MAX_SEED = 2**63 - 1
MAX_BATCH = 10_000_000  # starts in one batch: as many as a run may have (the budget refuses more long before)


def _span(field_name: str, key: str, lo: Any, hi: Any) -> tuple[float, float]:
    try:
        a, b = float(lo), float(hi)
    except (TypeError, ValueError):
        a = b = math.nan
    if not (math.isfinite(a) and math.isfinite(b)):
        raise ParameterError(f"{field_name} {key}: LO and HI must be finite numbers")
    for v in (a, b):
        if is_subnormal(v):
            raise ParameterError(f"{field_name} {key}: {v!r} is a subnormal number; give 0 or a value of at least "
                                 f"{sys.float_info.min:.3g} (lengths / h, derivatives d/dtau)")
        if abs(v) > MAX_START:
            raise ParameterError(f"{field_name} {key}: {v:g} is beyond any start (at most {MAX_START:g} in units of "
                                 "the rub clearance h: the stator stands at 1)")
    if not a < b:
        raise ParameterError(f"{field_name} {key}: LO must be < HI, got {a:g}:{b:g}")
    return a, b


def check_grid(grid: Mapping[str, tuple[float, float, int]]) -> dict[str, tuple[float, float, int]]:
    """``{state: (lo, hi, n)}``: one or two axes, lo < hi finite, n an integer >= 2 (both ends included)."""
    if not grid:
        raise ParameterError("grid: give at least one KEY=LO:HI:N")
    if len(grid) > 2:
        raise ParameterError(f"grid: a basin image has one or two axes, got {len(grid)} ({', '.join(grid)}); "
                             "give at most two; the other states are fixed by initial (--initial)")
    out = {}
    for key, span in grid.items():
        lo, hi, n = span
        a, b = _span("grid", key, lo, hi)
        if isinstance(n, bool) or not isinstance(n, (int, np.integer, float)) or int(n) != n or n < 2:
            raise ParameterError(f"grid {key}: N must be >= 2 points (LO and HI are both included), got {n!r}")
        out[str(key)] = (a, b, int(n))
    return out


def check_box(box: Mapping[str, tuple[float, float]]) -> dict[str, tuple[float, float]]:
    """``{state: (lo, hi)}``: at least one state, lo < hi finite."""
    if not box:
        raise ParameterError("box: give at least one KEY=LO:HI")
    return {str(key): _span("box", key, *span) for key, span in box.items()}


def check_samples(samples: object) -> int:
    """The number of random starts: an integer >= 1."""
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 1:
        raise ParameterError(f"samples: must be >= 1 start, got {samples!r}")
    return int(samples)


def check_width(width: object) -> float | None:
    """The stated width of the 95 % intervals: None (a fixed number of starts) or a share in (0, 1)."""
    if width is None:
        return None
    w = check_positive("width", width)
    if not w < 1.0:
        raise ParameterError(f"width: must be < 1 (the full width of a 95 % interval of a share), got {width!r}")
    return w


def check_batch(batch: object) -> int:
    """Starts per batch of the drawing: an integer >= 1."""
    return check_count("batch", batch, 1, high=MAX_BATCH, hint=" start(s)")


def check_initial(initial: Mapping[str, float] | None, axes: Mapping[str, Any]) -> dict[str, float]:
    """The states not varied: finite values, none also an axis of the grid or box."""
    out = {}
    for key, value in (initial or {}).items():
        v = float(value)
        if not math.isfinite(v):
            raise ParameterError(f"initial {key}: must be finite")
        out[str(key)] = v
    if set(out) & set(axes):
        raise ParameterError(f"initial: {', '.join(sorted(set(out) & set(axes)))} is also a grid or box axis; give it once")
    return out


def check_seed(seed: object) -> int | None:
    """The random starts' seed: None (fresh entropy) or an integer in 0..2**63-1."""
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer))):
        raise ParameterError(f"seed: an integer or None, got {seed!r}")
    if seed is not None and not 0 <= seed <= MAX_SEED:
        raise ParameterError(f"seed: must be an integer in 0..2**63-1, got {seed!r}")
    return None if seed is None else int(seed)


def _check_run(spec: BasinsSpec | FractionsSpec) -> None:
    """The rules both specs share: run lengths, exponent length, solver default."""
    set_ = object.__setattr__
    set_(spec, "transient", check_count("transient", spec.transient, 0))
    set_(spec, "periods", check_count("periods", spec.periods, 2))
    set_(spec, "lyapunov_periods", check_lyapunov_periods(spec.lyapunov_periods, allow_off=True))
    set_(spec, "seed", check_seed(spec.seed))
    set_(spec, "width", check_width(spec.width))
    set_(spec, "batch", check_batch(spec.batch))
    if spec.solver is None:
        set_(spec, "solver", default_solver())


@dataclass(frozen=True, kw_only=True)
class BasinsSpec:
    """Basins of the attractors at one ``speed`` [rad/s].

    Starts on a ``grid`` (``{state: (lo, hi, n)}``, n points from lo to hi)
    or random starts uniform in a ``box`` (``{state: (lo, hi)}``, drawn with
    ``seed`` in batches of ``batch``) until every fraction's 95 % interval is
    narrower than ``width``, at most ``samples`` starts (``width`` None:
    exactly ``samples``; :mod:`rotorrub.dynamics.basins.sampling`); ``initial`` sets the states not varied (default at
    rest, centred). Every start runs until it settles on an attractor
    (``early_stop``) or for at most ``transient + periods`` revolutions;
    each non-periodic attractor gets an exponent over ``lyapunov_periods``
    revolutions (0: none). On a 2-D grid the basin entropy uses boxes of
    ``eps`` pixels. ``solver`` None = :func:`rotorrub.rotor.specs.default_solver`.
    """

    speed: float
    grid: Mapping[str, tuple[float, float, int]] | None = None
    box: Mapping[str, tuple[float, float]] | None = None
    samples: int = 0
    seed: int | None = None
    initial: Mapping[str, float] | None = None
    transient: int = BASIN_TRANSIENT
    periods: int = BASIN_PERIODS
    early_stop: bool = True
    eps: int = BASIN_EPS
    lyapunov_periods: int = BASIN_LYAPUNOV_PERIODS
    width: float | None = BASIN_WIDTH
    batch: int = BASIN_BATCH
    solver: Solver | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "speed", check_speed(self.speed))
        if self.grid is None and self.box is None:
            raise ParameterError("grid: give a grid (a slice) or samples with a box (random starts)")
        if self.grid is not None and (self.box is not None or self.samples):
            raise ParameterError("grid: give either grid (a slice) or samples with box (random starts), not both")
        if self.grid is not None:
            set_(self, "grid", check_grid(self.grid))
        else:
            set_(self, "box", check_box(self.box or {}))
            set_(self, "samples", check_samples(self.samples))
        set_(self, "initial", check_initial(self.initial, self.grid or self.box or {}))
        set_(self, "eps", check_count("eps", self.eps, 1, high=MAX_EPS, hint=" pixels"))
        set_(self, "early_stop", bool(self.early_stop))
        _check_run(self)


@dataclass(frozen=True, kw_only=True)
class FractionsSpec:
    """Basin fractions at each of ``speeds`` [rad/s], random starts in ``box`` from one stream at every speed.

    Each speed draws the stream's batches (``seed``, ``batch``) until its
    fractions' 95 % intervals are narrower than ``width``, at most
    ``samples`` starts (``width`` None: exactly ``samples``), so every speed
    starts from the same states and may go further than another.

    Attractors are matched from one speed to the next when their Poincare
    sets lie within ``threshold`` (:func:`rotorrub.dynamics.basins.continue_fractions`).
    The other fields as :class:`BasinsSpec`'s (early stop always on).
    """

    speeds: tuple[float, ...]
    box: Mapping[str, tuple[float, float]]
    samples: int
    seed: int | None = FRACTIONS_SEED
    initial: Mapping[str, float] | None = None
    transient: int = BASIN_TRANSIENT
    periods: int = BASIN_PERIODS
    lyapunov_periods: int = BASIN_LYAPUNOV_PERIODS
    threshold: float = FRACTION_THRESHOLD
    width: float | None = BASIN_WIDTH
    batch: int = BASIN_BATCH
    solver: Solver | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        speeds = check_speeds(self.speeds)
        if not speeds:
            raise ParameterError("speeds: no speeds")
        set_(self, "speeds", speeds)
        set_(self, "box", check_box(self.box))
        set_(self, "samples", check_samples(self.samples))
        set_(self, "initial", check_initial(self.initial, self.box))
        set_(self, "threshold", check_positive("threshold", self.threshold))
        _check_run(self)
