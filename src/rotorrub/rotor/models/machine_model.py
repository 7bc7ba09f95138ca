"""The rotor-model interface of a finite-element machine: states named by node, rub stations, journals.

A :class:`MachineModel` is a :class:`~.model.RotorModel` whose layout comes
from a machine (:mod:`rotorrub.rotor.fe.machine` builds it; this
module loads no kernel and knows nothing of finite elements). Stations are
named by node number (``"3"``: states ``x3, dx3, y3, dy3``), a dynamic
stator at rub node 3 by ``"s3"`` (``xs3, dxs3, ys3, dys3``); the roles the
jobs ask about are aliases: :data:`~.model.DISK` the first rub station's
node, :data:`~.model.BEARING` the first journal, :data:`~.model.STATOR` the
first rub station's stator when it has dynamics. Nothing is pinned: a
machine's rigid supports are removed from its coordinates.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..params.schema import ParameterError
from .model import RotorModel


@dataclass(frozen=True)
class RubStation:
    """A rub station as the jobs see it: its ``node``, the node's station name, its stator's (None: rigid),
    ``clearance`` in state units (clearance / h), stator offset ``(ox, oy)`` in state units, the index of its
    accumulators (max relative radius, contact time)."""

    node: int
    station: str
    stator: str | None
    clearance: float
    offset: tuple[float, float]
    acc: int


@dataclass(frozen=True)
class Journal:
    """An oil-film journal: its ``node``, station name, bearing ``clearance`` in state units (c / h),
    ``max_eccentricity``, the index of its accumulator (max eccentricity ratio)."""

    node: int
    station: str
    clearance: float
    max_eccentricity: float
    acc: int


@dataclass(frozen=True)
class MachineModel(RotorModel):
    """A machine's layout (module docs). ``h`` [m]: the length unit of the states; ``rub_stations`` and
    ``journals`` in the machine's order; ``merge_accumulators(total, part)``: how two stretches' monitor
    accumulators combine; ``initial_values``: the machine file's initial state as ``(index, value)`` pairs."""

    h: float = 1.0
    rub_stations: tuple[RubStation, ...] = ()
    journals: tuple[Journal, ...] = ()
    merge_accumulators: Callable | None = None
    initial_values: tuple[tuple[int, float], ...] = ()

    def pinned(self, bearing: str) -> tuple[int, ...]:
        return ()

    def default_state(self) -> np.ndarray:
        y = np.zeros(self.n_states)
        for i, v in self.initial_values:
            y[i] = v
        return y

    def clearance(self, params: Any) -> float:
        return float(self.h)

    def bearing_clearance(self, params: Any) -> float:
        return self.journals[0].clearance if self.journals else math.nan

    def _journal_ecc(self, j: Journal, state: Any) -> float:
        s = self.stations[j.station]
        return math.hypot(float(state[s.x]), float(state[s.y])) / j.clearance

    def journal_eccentricity(self, params: Any, state: Any) -> float:
        """The largest eccentricity ratio ``|journal| / c`` of the journals in one state (NaN without a film)."""
        return max((self._journal_ecc(j, state) for j in self.journals), default=math.nan)

    def check_journal_start(self, params: Any, state: Any, label: str = "initial state") -> None:
        for j in self.journals:
            ecc = self._journal_ecc(j, state)
            if not ecc < j.max_eccentricity:
                s = self.stations[j.station]
                x, y = self.states[s.x], self.states[s.y]
                raise ParameterError(
                    f"{label}: the journal at node {j.node} ({x}, {y}) starts outside its film: |journal| = "
                    f"{ecc * j.clearance:.4g} h, must be < max_eccentricity c/h = {j.max_eccentricity * j.clearance:.4g} h; "
                    f"give smaller {x}, {y}")

    def journal_radius(self, starts: np.ndarray) -> np.ndarray:
        s = self.stations[self.journals[0].station]
        return np.hypot(starts[:, s.x], starts[:, s.y])

    def relative(self, states: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Rub station ``k``'s node relative to its stator centre (stator + offset), ``(x, y)`` [h], last axis states."""
        r = self.rub_stations[k]
        x, y = self.position(states, r.station)
        x, y = x - r.offset[0], y - r.offset[1]
        if r.stator is not None:
            s = self.stations[r.stator]
            x, y = x - states[..., s.x], y - states[..., s.y]
        return x, y

    def rub_offset(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The first rub station relative to its stator centre [h] (the Jeffcott rotor's disk - stator)."""
        if not self.rub_stations:
            return super().rub_offset(states)
        return self.relative(states, 0)
