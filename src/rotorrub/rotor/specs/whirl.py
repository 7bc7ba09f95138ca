"""The spec of the oil-whirl cycle (:class:`WhirlSpec`): the Hopf point of the autonomous rotor and its cycle. Import-cheap.

The rule that needs the model's parameters (an oil-film bearing: a pinned
journal has no whirl) is :meth:`WhirlSpec.check_params`, which the command
line calls before the kernels load and the library calls again.
"""

from __future__ import annotations

from dataclasses import dataclass

from ...dynamics.integrate.solvers import Solver
from ..params.schema import ParameterError, Params, check_speed
from . import check_count, check_positive, default_solver
from .linear import check_speed_grid
from .orbits import MAX_STEP

WHIRL_STEP = 0.05  # first arclength step, (state / h) + (share of the range) units
WHIRL_MAX_POINTS = 150  # most points of the cycle's branch
WHIRL_SPEEDS = (100.0, 3000.0, 50.0)  # the linear analysis' default grid [rad/s]: first, last, spacing
WHIRL_BOUNDS = (0.2, 1.5)  # the default interval the cycle is followed in, as multiples of the threshold


@dataclass(frozen=True, kw_only=True)
class WhirlSpec:
    """The oil-whirl Hopf point and the cycle born there, followed in speed from ``start`` to ``to`` [rad/s].

    ``threshold`` [rad/s]: the linear stability threshold the Hopf point is
    looked for near (None: from the Campbell analysis over ``speeds``,
    increasing, default :data:`WHIRL_SPEEDS`). ``start`` / ``to``: the
    speed interval the cycle is followed in (None: :data:`WHIRL_BOUNDS`
    times the threshold); the cycle leaves the Hopf point to its own side,
    so ``to`` must lie above ``start``, and a given threshold inside them.
    ``step``: the first arclength step; at most ``max_points`` points.
    ``solver`` None = :func:`~rotorrub.rotor.specs.default_solver` ("shooting").
    """

    threshold: float | None = None
    start: float | None = None
    to: float | None = None
    speeds: tuple[float, ...] | None = None
    step: float = WHIRL_STEP
    max_points: int = WHIRL_MAX_POINTS
    solver: Solver | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        if self.start is not None:
            set_(self, "start", check_speed(self.start, "start"))
        if self.to is not None:
            set_(self, "to", check_speed(self.to, "to"))
        if self.start is not None and self.to is not None:
            if self.start == self.to:
                raise ParameterError("to: must differ from the start value")
            if not self.start < self.to:
                raise ParameterError(f"to: must be above the start value (got {self.start:g} .. {self.to:g} rad/s); the "
                                     "cycle is followed both ways from the Hopf point inside the interval")
        if self.threshold is not None:
            set_(self, "threshold", check_speed(self.threshold, "threshold"))
            lo, hi = self.interval(self.threshold)
            if not lo < self.threshold < hi:
                raise ParameterError(f"threshold: {self.threshold:.6g} rad/s lies outside {lo:.6g} .. {hi:.6g} rad/s, "
                                     "the interval the cycle is followed in")
        if self.speeds is not None:
            set_(self, "speeds", check_speed_grid(self.speeds))
        set_(self, "step", check_positive("step", self.step, at_most=MAX_STEP, unit="(a share of the range plus state / h: 1 crosses the whole range)"))
        set_(self, "max_points", check_count("max_points", self.max_points, 2))
        if self.solver is None:
            set_(self, "solver", default_solver("shooting"))

    def interval(self, threshold: float) -> tuple[float, float]:
        """The speeds [rad/s] the cycle is followed between: ``start`` and ``to``, each by default
        :data:`WHIRL_BOUNDS` times ``threshold``."""
        lo = WHIRL_BOUNDS[0] * threshold if self.start is None else self.start
        hi = WHIRL_BOUNDS[1] * threshold if self.to is None else self.to
        return float(lo), float(hi)

    def check_params(self, params: Params) -> None:
        """The rule that needs the model: the Jeffcott rotor on an oil-film bearing (a pinned journal has no whirl)."""
        if not isinstance(params, Params):
            raise ParameterError(f"params: the whirl cycle is computed for the Jeffcott rotor's parameters only so far, "
                                 f"got {type(params).__name__}")
        if params.bearing == "rigid":
            raise ParameterError("bearing: a pinned journal (bearing = rigid) has no oil-film instability, so no whirl "
                                 "cycle; use bearing = oil-film (e.g. the preset paper-rigid-calibrated)")
