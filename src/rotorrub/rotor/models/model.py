"""What the rotor layer knows of a model: its states, stations, pinned states, clearances and contact.

A :class:`RotorModel` is the one description of a rotor model's state
vector. Everything above :mod:`rotorrub.rotor.models` (simulation, basins,
orbits, linear analysis, plots, sweeps, the command line) reads the layout
from it, by station and state name, and never writes a state index itself
(``tests/test_architecture.py`` checks that). A new model (a multi-station
finite-element rotor, say) is a new instance: any number of states and
stations, named stations for the bodies the rotor layer asks about
(:data:`DISK`, :data:`BEARING`, :data:`STATOR`), and a builder of its
compiled :class:`~rotorrub.dynamics.system.System`.

The two Jeffcott models of docs/model.md section 1 are :data:`RIGID_STATOR` (8
states) and :data:`STATOR_DYNAMICS` (12 states); :func:`rotor_model` picks
the one a :class:`~rotorrub.rotor.params.Params` asks for.

This module loads no compiled kernel (the command line checks its input
with it before the kernels load); :meth:`RotorModel.system` imports them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np

from ..params.schema import ParameterError, Params

if TYPE_CHECKING:
    from ...dynamics.system import System

# The stations the rotor layer asks a model about, by role.
DISK = "disk"  # the body that rubs its stator; its orbit is what the tools report
BEARING = "journal"  # the body held by the oil film, pinned at the bearing centre with bearing = "rigid"
STATOR = "stator"  # the stator, when it has dynamics; absent: fixed at the origin

RUNUP_TIME = "s"  # the run-up's last state: scaled time speed_ref * t [rad]
POSITION_UNIT = "h"  # lengths are divided by the rub clearance h
VELOCITY_UNIT = "h/rad"  # derivatives are d/dtau, tau = Omega t the shaft angle [rad]


@dataclass(frozen=True)
class Station:
    """One body's centre in the state vector: the indices of ``x``, ``y`` and their derivatives d/dtau."""

    name: str
    x: int
    dx: int
    y: int
    dy: int

    @property
    def indices(self) -> tuple[int, int, int, int]:
        """All four of the station's states, in state order."""
        return tuple(sorted((self.x, self.dx, self.y, self.dy)))  # type: ignore[return-value]

    @property
    def positions(self) -> list[int]:
        """``[x, y]``: the indices of the centre's position (lengths / h), for fancy indexing."""
        return [self.x, self.y]


def _stations(names: tuple[str, ...], bodies: Mapping[str, str]) -> Mapping[str, Station]:
    """Stations from the state names: body ``b`` with suffix ``s`` owns ``x{s}, dx{s}, y{s}, dy{s}``."""
    out = {b: Station(b, names.index(f"x{s}"), names.index(f"dx{s}"), names.index(f"y{s}"), names.index(f"dy{s}"))
           for b, s in bodies.items()}
    return MappingProxyType(out)


@dataclass(frozen=True)
class RotorModel:
    """A rotor model's state layout and the builder of its compiled system.

    ``states``: the state names in order; ``units``: each one's unit
    (:data:`POSITION_UNIT`, :data:`VELOCITY_UNIT`); ``stations``: body name
    -> :class:`Station`, in state order; ``contact_event``: the index of the
    disk-stator contact in the system's switching functions (``g > 0`` in
    contact); ``build``: ``(model, params, speed [rad/s]) -> System``;
    ``bearings``: the stations an oil film holds, pinned with a rigid bearing
    (a multi-station rotor names each of its journals).
    """

    name: str
    states: tuple[str, ...]
    units: tuple[str, ...]
    stations: Mapping[str, Station]
    contact_event: int
    build: Callable[[RotorModel, Params, float], System] = field(repr=False, compare=False)
    bearings: tuple[str, ...] = (BEARING,)

    @property
    def n_states(self) -> int:
        return len(self.states)

    def index(self, name: str) -> int:
        """The index of state ``name``; ValueError naming the states for an unknown one."""
        try:
            return self.states.index(name)
        except ValueError:
            raise ValueError(f"unknown state {name!r}; states are {', '.join(self.states)}") from None

    def station(self, name: str) -> Station | None:
        """The station called ``name``, or None where the model has no such body (e.g. a rigid stator)."""
        return self.stations.get(name)

    @property
    def runup_states(self) -> tuple[str, ...]:
        """The state of the variable-speed model (:mod:`.runup`): these states, then the scaled time
        ``s = speed_ref t`` [rad] at index :attr:`n_states`."""
        return self.states + (RUNUP_TIME,)

    @property
    def disk(self) -> Station:
        return self.stations[DISK]

    @property
    def stator(self) -> Station | None:
        """The stator's station; None for a stator fixed at the origin."""
        return self.stations.get(STATOR)

    # ---- the bearing -----------------------------------------------------------

    def pinned(self, bearing: str) -> tuple[int, ...]:
        """The states held at zero with ``bearing``: all of the journal's with a pinned (``rigid``) bearing.

        A pinned journal sits at the bearing centre; its states are ignored by
        the kernels and their derivatives are zero (docs/model.md section 1).
        """
        if bearing != "rigid":
            return ()
        return tuple(sorted(i for b in self.bearings for i in self.stations[b].indices))

    def free(self, bearing: str) -> list[int]:
        """The states that move with ``bearing`` (all but :meth:`pinned`), in state order."""
        held = set(self.pinned(bearing))
        return [i for i in range(self.n_states) if i not in held]

    def moving_stations(self, bearing: str) -> list[Station]:
        """The stations whose states are free with ``bearing`` (a pinned journal left out), in state order."""
        held = set(self.pinned(bearing))
        return [s for s in self.stations.values() if not held.issuperset(s.indices)]

    def free_stations(self, bearing: str) -> list[Station]:
        """:meth:`moving_stations` with their indices into the free states (``state[free(bearing)]``): the layout
        of a matrix or vector with the pinned states left out."""
        at = {full: k for k, full in enumerate(self.free(bearing))}
        return [Station(s.name, at[s.x], at[s.dx], at[s.y], at[s.dy]) for s in self.moving_stations(bearing)]

    def positions(self, bearing: str) -> list[int]:
        """The position states (x, y of every moving station) with ``bearing``, in station order."""
        return [i for s in self.moving_stations(bearing) for i in s.positions]

    def hold_pinned(self, states: np.ndarray, bearing: str) -> np.ndarray:
        """``states`` (one state, or starts along the last axis) with the pinned states set to zero, in place."""
        pinned = list(self.pinned(bearing))
        if pinned:
            states[..., pinned] = 0.0
        return states

    # ---- clearances -----------------------------------------------------------------

    def clearance(self, params: Params) -> float:
        """The rub clearance h [m] between disk and stator: the unit of every length in the state."""
        return float(params.h)

    def bearing_clearance(self, params: Params) -> float:
        """The bearing's radial clearance c in state units (c / h)."""
        return float(params.c) / float(params.h)

    def journal_eccentricity(self, params: Params, state: Any) -> float:
        """The journal's eccentricity ratio ``|journal| / c`` [-] of one state (positions in units of h)."""
        j = self.stations[BEARING]
        return math.hypot(float(state[j.x]), float(state[j.y])) * params.h / params.c

    def check_journal_start(self, params: Params, state: Any, label: str = "initial state") -> None:
        """Refuse an initial journal at or beyond the bearing-failure eccentricity (ParameterError).

        With the oil film, the journal must start inside the clearance:
        ``hypot(x2, y2) < max_eccentricity * c / h`` (positions in units of h);
        at or beyond it the film law has no meaning and the run would be a
        bearing failure at tau = 0 (or, outside c, grind to max-steps). A
        pinned journal (``bearing = rigid``) is held at the centre anyway.
        """
        if self.pinned(params.bearing):
            return
        ecc = self.journal_eccentricity(params, state)
        if not ecc < params.max_eccentricity:
            j = self.stations[BEARING]
            x, y = self.states[j.x], self.states[j.y]
            limit = params.max_eccentricity * params.c / params.h
            raise ParameterError(
                f"{label}: the journal ({x}, {y}) starts outside the bearing clearance: |journal| = "
                f"{ecc * params.c / params.h:.4g} h, must be < max_eccentricity c/h = {limit:.4g} h; give smaller {x}, {y}"
            )

    def journal_radius(self, starts: np.ndarray) -> np.ndarray:
        """``|(x, y)|`` of the journal [h] for each row of ``starts`` (N, states)."""
        j = self.stations[BEARING]
        return np.hypot(starts[:, j.x], starts[:, j.y])

    # ---- positions -----------------------------------------------------------------------

    def position(self, states: np.ndarray, station: str) -> tuple[np.ndarray, np.ndarray]:
        """``(x, y)`` of ``station`` [h] along the last axis of ``states``; zeros for a station the model lacks
        (a rigid stator at the origin)."""
        s = self.stations.get(station)
        if s is None:
            zero = np.zeros(np.shape(states)[:-1])
            return zero, zero
        return states[..., s.x], states[..., s.y]

    def rub_offset(self, states: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The disk's position relative to the stator, ``(x, y)`` [h] along the last axis of ``states``:
        what the contact law sees (it rubs where the radius exceeds 1)."""
        x, y = self.position(states, DISK)
        s = self.stator
        if s is None:
            return x, y
        return x - states[..., s.x], y - states[..., s.y]

    def default_state(self) -> np.ndarray:
        """The initial state when none is given: everything at rest at its centre (zeros), a new array."""
        return np.zeros(self.n_states)

    # ---- the compiled system ------------------------------------------------------------

    def system(self, params: Params, speed: float) -> System:
        """The compiled :class:`~rotorrub.dynamics.system.System` at shaft speed ``speed`` [rad/s]."""
        return self.build(self, params, speed)


def _jeffcott_system(model: RotorModel, params: Params, speed: float) -> System:
    from .system import jeffcott_system

    return jeffcott_system(params, speed, model.states)


def _jeffcott(name: str, bodies: Mapping[str, str]) -> RotorModel:
    states = tuple(n for s in bodies.values() for n in (f"x{s}", f"dx{s}", f"y{s}", f"dy{s}"))
    units = tuple(VELOCITY_UNIT if n.startswith("d") else POSITION_UNIT for n in states)
    # EVENT_CONTACT of models/rotor.py, written here so that reading the layout loads no kernel.
    return RotorModel(name=name, states=states, units=units, stations=_stations(states, bodies), contact_event=0,
                      build=_jeffcott_system)


# The Jeffcott rotor of docs/model.md sections 1-2: disk (1), journal (2) and, with stator dynamics, stator (s).
RIGID_STATOR = _jeffcott("jeffcott, rigid stator", {DISK: "1", BEARING: "2"})
STATOR_DYNAMICS = _jeffcott("jeffcott, stator dynamics", {DISK: "1", BEARING: "2", STATOR: "s"})


def rotor_model(params: Any) -> RotorModel:
    """The model ``params`` describes: :data:`STATOR_DYNAMICS` for ``stator = "dynamic"``, else :data:`RIGID_STATOR`;
    a machine description (:class:`rotorrub.rotor.fe.machine.Machine`, anything that is not a :class:`Params`) carries
    its own model as ``params.rotor_model``."""
    if not isinstance(params, Params):
        return params.rotor_model
    return STATOR_DYNAMICS if params.stator == "dynamic" else RIGID_STATOR


def check_model_params(params: Any, where: str) -> Any:
    """``params`` itself if it describes a model: a :class:`Params` or a machine (it carries ``rotor_model``);
    else :func:`~rotorrub.rotor.params.schema.check_params`'s TypeError naming the fix."""
    if not isinstance(params, Params) and hasattr(params, "rotor_model"):
        return params
    from ..params.schema import check_params

    return check_params(params, where)


def initial_state(params: Params, y0: Any | None = None) -> np.ndarray:
    """The checked dimensionless initial state of ``params``' model (lengths / h, derivatives d/dtau; order
    :attr:`RotorModel.states`), a new array.

    Default: :meth:`RotorModel.default_state` (everything at rest at its centre; a machine file's ``[initial]``). The pinned states
    (:meth:`RotorModel.pinned`) are held at zero. Raises ParameterError for a
    wrong length, a non-finite value, or an oil-film journal starting at or
    beyond the failure eccentricity (:meth:`RotorModel.check_journal_start`).
    """
    model = rotor_model(params)
    n = model.n_states
    y = model.default_state() if y0 is None else np.array(y0, dtype=float)
    if y.shape != (n,):
        raise ParameterError(f"initial state: expected {n} values for the {model.name}, got {y.size}")
    if not np.all(np.isfinite(y)):
        raise ParameterError("initial state: all values must be finite numbers")
    model.check_journal_start(params, y)
    return model.hold_pinned(y, params.bearing)


def rotor_system(params: Params, speed: float) -> System:
    """The compiled system of ``params``' model at shaft speed ``speed`` [rad/s] (:meth:`RotorModel.system`).

    Time is ``tau = speed * t`` and the sampling period is one shaft
    revolution, ``2 pi``.
    """
    return rotor_model(params).system(params, speed)
