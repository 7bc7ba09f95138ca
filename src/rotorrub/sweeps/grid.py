"""Sweep axes: which quantity is varied, over which values.

An axis is the shaft ``speed`` [rad/s] or any numeric parameter key of
:class:`~rotorrub.rotor.params.Params` (SI units), or of a finite-element machine any numeric ``--set`` key
(``rub.0.friction``, ``bearing.0.kxx``, ``film.0.mu``...: :data:`~rotorrub.rotor.fe.machine.AXIS_UNITS`), over strictly
increasing values.
The CLI spellings are ``START:STOP:STEP`` (STOP included when it falls on
the grid) and ``START:STOP`` with a number of points, linear or logarithmic.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field

import numpy as np

from ..dynamics.numbers import is_subnormal
from ..rotor.params.schema import FIELDS, MAX_SPEED, NUMERIC_KEYS, ParameterError

MAX_POINTS = 10_000_000


@dataclass(frozen=True)
class Axis:
    """A swept quantity: ``name`` (``"speed"`` or a parameter key) and its values (SI)."""

    name: str
    values: np.ndarray = field(repr=False)
    log: bool = False

    def __post_init__(self) -> None:
        if self.name != "speed" and self.name not in NUMERIC_KEYS and _machine_unit(self.name) is None:
            raise ParameterError(
                f"unknown sweep parameter {self.name!r}; sweep 'speed' or one of {', '.join(NUMERIC_KEYS)} (a finite-element "
                "machine: a numeric --set key of it, e.g. rub.0.friction)"
            )
        v = np.asarray(self.values, dtype=np.float64).ravel()
        if v.size == 0:
            raise ParameterError(f"{self.name}: the sweep has no values")
        if not np.all(np.isfinite(v)):
            raise ParameterError(f"{self.name}: sweep values must be finite numbers")
        if v.size > 1 and not np.all(np.diff(v) > 0):
            raise ParameterError(f"{self.name}: sweep values must be strictly increasing (give START < STOP)")
        if self.name == "speed" and v[0] <= 0:
            raise ParameterError(f"speed: sweep values must be > 0 rad/s, got {v[0]:g}")
        if self.name == "speed" and v[-1] > MAX_SPEED:
            raise ParameterError(f"speed: {v[-1]:g} rad/s is beyond any rotor (at most {MAX_SPEED:g} rad/s)")
        object.__setattr__(self, "values", v)

    @property
    def size(self) -> int:
        return int(self.values.size)

    @property
    def unit(self) -> str:
        if self.name == "speed":
            return "rad/s"
        return FIELDS[self.name].metadata["unit"] if self.name in FIELDS else _machine_unit(self.name)

    def describe(self) -> dict:
        return {"name": self.name, "size": self.size, "first": float(self.values[0]), "last": float(self.values[-1]), "log": self.log, "unit": self.unit}


def _machine_unit(name: str) -> str | None:
    """The unit of a finite-element machine's numeric ``--set`` key (``rub.0.friction``: ``-``), None for any other name
    (imported only then: the Jeffcott rotor's sweeps do not load the machine modules)."""
    if "." not in name and name not in ("gravity", "cutoff"):
        return None
    from ..rotor.fe.machine import axis_unit

    return axis_unit(name)


def _number(text: str, option: str, what: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise ParameterError(f"{option}: {what} {text!r} is not a number") from None
    if not math.isfinite(v):
        raise ParameterError(f"{option}: {what} must be finite, got {text!r}")
    if is_subnormal(v):
        raise ParameterError(f"{option}: {what} {text!r} is a subnormal number; give 0 or a value of at least {sys.float_info.min:.3g}")
    return v


def parse_range(text: str, option: str = "--speeds") -> np.ndarray:
    """``"100:1000:1"`` -> 100, 101, ..., 1000 (STOP included when on the grid)."""
    parts = str(text).split(":")
    if len(parts) != 3:
        raise ParameterError(f"{option}: expected START:STOP:STEP, e.g. {option} 100:1000:1, got {text!r}")
    start, stop, step = (_number(p, option, w) for p, w in zip(parts, ("START", "STOP", "STEP"), strict=True))
    if step <= 0:
        raise ParameterError(f"{option}: STEP must be > 0, got {parts[2]!r}")
    if stop < start:
        raise ParameterError(f"{option}: the range runs backwards ({start:g} > {stop:g}); give START <= STOP")
    count = _count(start, stop, step)
    if count > MAX_POINTS:
        raise ParameterError(f"{option}: {count} points is more than {MAX_POINTS}; use a larger STEP")
    return start + step * np.arange(count)


def _count(start: float, stop: float, step: float) -> int:
    return math.floor((stop - start) / step * (1 + 1e-12) + 1e-9) + 1


def grid_range(start: float, stop: float, step: float) -> np.ndarray:
    """``start, start + step, ...`` up to ``stop``, which is included when it falls on the grid."""
    return start + step * np.arange(_count(start, stop, step))


def parse_span(text: str, num: int | None, log: bool = False, option: str = "--values", num_option: str = "--num") -> np.ndarray:
    """``"1e6:1e10"`` with ``num`` points, evenly spaced (logarithmically with ``log``); or ``START:STOP:STEP``."""
    parts = str(text).split(":")
    if len(parts) == 3:
        if num is not None:
            raise ParameterError(f"{option}: give either START:STOP:STEP or START:STOP with {num_option} N, not both")
        if log:
            raise ParameterError(f"{option}: a STEP cannot be combined with a log scale; give START:STOP and a number of points")
        return parse_range(text, option)
    if len(parts) != 2:
        raise ParameterError(f"{option}: expected START:STOP (with a number of points) or START:STOP:STEP, got {text!r}")
    start, stop = (_number(p, option, w) for p, w in zip(parts, ("START", "STOP"), strict=True))
    if num is None or int(num) < 1:
        raise ParameterError(f"{option}: give the number of points with {num_option} N (N >= 1), got {num!r}")
    if int(num) > MAX_POINTS:
        raise ParameterError(f"{num_option}: {num} points is more than {MAX_POINTS}; ask for fewer")
    if stop < start or (stop == start and num > 1):
        raise ParameterError(f"{option}: the range runs backwards or is empty ({start:g} to {stop:g}); give START < STOP")
    if log:
        if start <= 0:
            raise ParameterError(f"{option}: a log scale needs START > 0, got {start:g}")
        return np.geomspace(start, stop, int(num))
    return np.linspace(start, stop, int(num))
