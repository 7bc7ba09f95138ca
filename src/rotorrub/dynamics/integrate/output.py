"""What an integration keeps: the output specification of :func:`.solve.integrate`.

The stroboscopic (Poincare) samples at ``t0 + k * period`` are always kept;
an :class:`Output` adds, over the recorded window (after the transient):

* ``samples_per_period`` dense samples per period, uniform in time;
* ``crossings``: the states at the zeros of events, each a
  :class:`Crossing` of one of the system's own switching functions (by
  index: the rotor's ``0`` is the disk-stator contact) or of a
  :class:`Plane` ``normal . y = offset`` that the integrator adds after the
  system's events. Any number of them: every event is located (the step is
  retaken to end on its zero) whether it is recorded or not, so adding a
  section never removes the system's own events or its monitor's checks.
  The zero is found on the step's cubic Hermite interpolant and the step
  retaken until it ends on the zero to within ``1e-9 * period`` in time
  (:mod:`.driver`), so a crossing lies on its surface to the integrator's
  accuracy, not the interpolant's, and recording an event of the system
  does not change the trajectory;
* ``extremes``: the smallest and largest value of every state component,
  at the step ends and at the interior extremes of each step's cubic
  Hermite interpolant (error O(h^4) of the step, not the coarseness of the
  step ends).

Everything here is plain data, importable without compiling anything.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

# Columns of the event table the compiled loop reads (one row per event:
# the system's events first, then the planes, in the order given).
E_DIRECTION = 0  # crossings recorded: +1 increasing g, -1 decreasing, 0 both
E_MAX_POINTS = 1  # crossings recorded at most (0: located, not recorded)
E_STOP = 2  # 1: the run ends (status "done") once E_MAX_POINTS are recorded
N_EVENT_COLUMNS = 3


@dataclass(frozen=True)
class Plane:
    """The hyperplane ``normal . y = offset`` as an event (a Poincare section), ``g = normal . y - offset``."""

    normal: tuple[float, ...]
    offset: float = 0.0

    def __post_init__(self) -> None:
        normal = tuple(float(v) for v in np.asarray(self.normal, dtype=float).ravel())
        if not normal or not all(math.isfinite(v) for v in normal) or not any(normal):
            raise ValueError("normal: expected finite numbers, not all zero")
        if not math.isfinite(float(self.offset)):
            raise ValueError(f"offset: must be finite, got {self.offset!r}")
        object.__setattr__(self, "normal", normal)
        object.__setattr__(self, "offset", float(self.offset))


@dataclass(frozen=True)
class Crossing:
    """Record the states where ``event`` crosses zero in ``direction``.

    ``event``: the index of one of the system's switching functions, or a
    :class:`Plane`. ``direction``: +1 records crossings with ``g``
    increasing, -1 decreasing, 0 both. At most ``max_points`` are kept;
    with ``stop`` the run ends (status ``"done"``) once they are, at the end
    of the step that holds the last (at the crossing itself, or within a
    step after it, where the zero lay at that step's start). A zero at
    the run's first instant is not a crossing (a map started on its section
    returns to it, it does not start there).
    """

    event: int | Plane
    direction: int = 0
    max_points: int = 10_000
    stop: bool = False

    def __post_init__(self) -> None:
        if self.direction not in (-1, 0, 1) or isinstance(self.direction, bool):
            raise ValueError(f"direction: must be -1, 0 or +1, got {self.direction!r}")
        if isinstance(self.max_points, bool) or not isinstance(self.max_points, (int, np.integer)) or self.max_points < 1:
            raise ValueError(f"max_points: must be an integer >= 1, got {self.max_points!r}")
        if not isinstance(self.event, Plane) and (
            isinstance(self.event, bool) or not isinstance(self.event, (int, np.integer)) or self.event < 0
        ):
            raise ValueError(f"event: the index of one of the system's events or a Plane, got {self.event!r}")


@dataclass(frozen=True)
class Output:
    """The output specification: dense samples, event crossings, extremes (module docstring)."""

    samples_per_period: int = 0
    crossings: tuple[Crossing, ...] = field(default_factory=tuple)
    extremes: bool = False

    def __post_init__(self) -> None:
        k = self.samples_per_period
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 0:
            raise ValueError(f"samples_per_period: must be an integer >= 0, got {k!r}")
        object.__setattr__(self, "samples_per_period", int(k))
        object.__setattr__(self, "crossings", tuple(self.crossings))
        for c in self.crossings:
            if not isinstance(c, Crossing):
                raise ValueError(f"crossings: expected Crossing objects, got {c!r}")

    def event_tables(self, n_states: int, n_events: int) -> tuple[np.ndarray, np.ndarray]:
        """``(planes, table)`` for the compiled loop: the planes' rows ``(normal, offset)``, and one row per event (``E_*``).

        Raises ValueError for an index beyond the system's events, a plane of
        the wrong size, or one event recorded twice.
        """
        planes = [c.event for c in self.crossings if isinstance(c.event, Plane)]
        plane_rows = np.zeros((len(planes), n_states + 1))
        for i, plane in enumerate(planes):
            if len(plane.normal) != n_states:
                raise ValueError(f"normal: expected {n_states} numbers (one per state), got {len(plane.normal)}")
            plane_rows[i, :n_states] = plane.normal
            plane_rows[i, n_states] = plane.offset
        table = np.zeros((n_events + len(planes), N_EVENT_COLUMNS))
        seen: set[int] = set()
        next_plane = n_events
        for c in self.crossings:
            if isinstance(c.event, Plane):
                row = next_plane
                next_plane += 1
            else:
                row = int(c.event)
                if row >= n_events:
                    raise ValueError(f"event: the system has {n_events} event(s) (indices 0..{n_events - 1}), got {row}")
                if row in seen:
                    raise ValueError(f"event: crossings of event {row} are recorded twice; give one Crossing per event")
            seen.add(row)
            table[row] = (c.direction, c.max_points, 1.0 if c.stop else 0.0)
        return plane_rows, table

    @property
    def max_crossings(self) -> int:
        return sum(int(c.max_points) for c in self.crossings)


def crossing_rows(records: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Split the loop's crossing buffer (rows ``event, t, y...``) into ``(event, t, y)`` of the ``count`` recorded."""
    rows = records[:count]
    return rows[:, 0].astype(np.int64), rows[:, 1].copy(), rows[:, 2:].copy()

