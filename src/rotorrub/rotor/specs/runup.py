"""The spec of a run-up or coast-down (:class:`RunupSpec`). Import-cheap.

The speed profile itself (:mod:`rotorrub.rotor.runup.profiles`: ``Linear``,
``Exponential``, ``Table``, ``Constant``) validates its own fields on
construction (``from``, ``to``, ``rate``, ``tau``, ``profile``) and compiles
nothing either; this spec holds it with the rest of the run's settings.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ...dynamics.integrate.solvers import Solver
from ..params.schema import ParameterError
from . import check_state, default_solver

RUNUP_SAMPLES_PER_REV = 32  # dense samples per revolution, uniform in shaft angle
MIN_SAMPLES_PER_REV = 8
# The most trial steps one compiled call of a run-up may take (this bounds the time Ctrl-C waits):
# about 1600 times the 250 steps per revolution a run-up takes, so one revolution needing more is a
# numerical failure (max-steps), not a run to wait for.
MAX_STEPS_PER_CALL = 400_000


@dataclass(frozen=True, kw_only=True)
class RunupSpec:
    """The rotor through ``profile`` (a :class:`rotorrub.runup.Profile`).

    ``initial``: the dimensionless rotor state (lengths / h, d/dtau) the run
    starts from; None = the settled motion at the profile's start speed.
    ``settle``: settle first at the start speed (None = when no ``initial``
    is given; True with ``initial`` settles from it). ``samples_per_revolution``:
    dense samples per revolution, even and >= 8. ``solver`` None =
    :func:`rotorrub.rotor.specs.default_solver`.
    """

    profile: Any
    initial: tuple[float, ...] | None = None
    settle: bool | None = None
    samples_per_revolution: int = RUNUP_SAMPLES_PER_REV
    solver: Solver | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        if not all(callable(getattr(self.profile, name, None)) for name in ("block", "speed", "angle", "reverse")):
            raise ParameterError(f"profile: a speed profile (rotorrub.runup.Linear, Exponential, Table or Constant), "
                                 f"got {type(self.profile).__name__}")
        k = self.samples_per_revolution
        if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < MIN_SAMPLES_PER_REV or k % 2:
            raise ParameterError(f"samples_per_revolution: must be an even integer >= {MIN_SAMPLES_PER_REV} "
                                 f"(the mid-revolution sample), got {k!r}")
        set_(self, "samples_per_revolution", int(k))
        rk4 = getattr(self.solver, "steps_per_period", None)  # RK4 takes exactly this many steps per revolution
        if rk4 is not None and rk4 > MAX_STEPS_PER_CALL:
            raise ParameterError(f"rk4_steps: at most {MAX_STEPS_PER_CALL} steps per revolution (one revolution is one "
                                 f"uninterruptible call), got {rk4}; use an adaptive method for tight tolerances")
        set_(self, "initial", check_state(self.initial))
        set_(self, "settle", self.initial is None if self.settle is None else bool(self.settle))
        if self.solver is None:
            set_(self, "solver", default_solver())
