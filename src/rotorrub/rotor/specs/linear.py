"""Specs of the linear rotordynamics jobs: the Campbell diagram (:class:`CampbellSpec`) and the
unbalance response (:class:`ResponseSpec`), both over a speed grid [rad/s]. Import-cheap."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..params.schema import ParameterError, check_speed
from . import check_speeds


def check_speed_grid(speeds: object) -> tuple[float, ...]:
    """Shaft speeds [rad/s]: at least one, each a speed by :func:`~rotorrub.rotor.params.schema.check_speed`
    (a real number in (0, 1e6], not a flag or a string), strictly increasing."""
    if isinstance(speeds, (str, bytes)):
        raise ParameterError(f"speeds: give shaft speeds in rad/s, got {speeds!r}")
    try:
        items = list(np.atleast_1d(np.asarray(speeds, dtype=object)).ravel()) if np.ndim(speeds) <= 1 else None
    except (TypeError, ValueError):
        items = None
    if items is None:
        raise ParameterError(f"speeds: give one row of shaft speeds in rad/s, got {speeds!r}")
    if not items:
        raise ParameterError("speeds: give at least one speed [rad/s]")
    s = np.array(check_speeds(np.asarray(speeds) if isinstance(speeds, np.ndarray) else items))
    if np.any(np.diff(s) <= 0):
        raise ParameterError("speeds: must increase strictly")
    return tuple(float(v) for v in s)


def check_operating(operating: object) -> tuple[float, float] | None:
    """An operating speed range (A, B) [rad/s] with 0 < A <= B, or None."""
    if operating is None:
        return None
    try:
        lo, hi = operating  # type: ignore[misc]
    except (TypeError, ValueError):
        raise ParameterError(f"operating: expected (A, B), the operating speed range in rad/s, got {operating!r}") from None
    a, b = check_speed(lo, "operating"), check_speed(hi, "operating")
    if not a <= b:
        raise ParameterError(f"operating: need 0 < A <= B rad/s, got {a:g}:{b:g}")
    return a, b


@dataclass(frozen=True, kw_only=True)
class CampbellSpec:
    """Equilibrium, bearing coefficients and modes at each of ``speeds`` [rad/s] (increasing)."""

    speeds: tuple[float, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "speeds", check_speed_grid(self.speeds))


@dataclass(frozen=True, kw_only=True)
class ResponseSpec:
    """The linear synchronous response at each of ``speeds`` [rad/s] (increasing); the peaks' separation
    margins from the ``operating`` range (A, B) [rad/s] (None: no margins)."""

    speeds: tuple[float, ...]
    operating: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "speeds", check_speed_grid(self.speeds))
        object.__setattr__(self, "operating", check_operating(self.operating))
