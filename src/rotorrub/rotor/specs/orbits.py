"""Specs of the periodic-orbit jobs: one orbit (``floquet``), a branch (``continue``), a bifurcation curve.

Import-cheap (no compiled module): the command line builds these from its
options and lets them validate before the kernels load. Rules that need the
model's parameters (a key the model ignores, a value the schema refuses)
are in each spec's ``check_params``, which the library calls too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...dynamics.integrate.solvers import Solver
from ..params.nondim import coefficients
from ..params.schema import NUMERIC_KEYS, ParameterError, Params, check_speed
from . import check_count, check_finite, check_positive, check_state, default_solver

MAX_ORBIT_PERIOD = 64  # the longest orbit period [revolutions] shooting is asked for
ORBIT_TOL = 1e-8  # Newton converges when max|P(y) - y| <= tol max(1, max|y|)
ORBIT_MAX_ITER = 30  # most Newton steps
BRANCH_STEP = 0.02  # first arclength step, (state / h) + (share of the range) units
MAX_STEP = 1.0  # a first step across the whole range would see no branch at all
BRANCH_MAX_POINTS = 300  # most points per branch
BRANCH_MAX_PERIOD = 4  # period doublings followed up to this period
CURVE_MAX_POINTS = 100  # most points of a bifurcation curve


def check_orbit_period(value: object, field_name: str = "n") -> int:
    """An orbit period: an integer number of revolutions in 1..:data:`MAX_ORBIT_PERIOD`."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 1 <= value <= MAX_ORBIT_PERIOD:
        raise ParameterError(f"{field_name}: the orbit's period in revolutions must lie in 1..{MAX_ORBIT_PERIOD} "
                             f"(an integer), got {value!r}")
    return int(value)


def check_tolerance(field_name: str, value: object) -> float:
    """Newton's tolerance: a number in (0, 1). It is relative to max(1, max|y|): at 1 or more any start
    "converges" at once, and the orbit reported would be the start itself."""
    v = check_positive(field_name, value)
    if not v < 1.0:
        raise ParameterError(f"{field_name}: must be < 1 (a relative tolerance such as {ORBIT_TOL:g}), got {value!r}")
    return v


def check_key(field_name: str, key: str, params: Params) -> None:
    """``key`` is a numeric parameter ``params``' model uses."""
    if key not in NUMERIC_KEYS:
        raise ParameterError(f"{field_name}: unknown parameter {key!r}; use speed or one of {', '.join(NUMERIC_KEYS)}")
    if key in params.unused_keys:
        raise ParameterError(f"{field_name}: the model ignores {key} ({params.unused_keys[key]}); choose a parameter it uses")


def check_value(field_name: str, params: Params, key: str, value: float | None) -> None:
    """``params`` with ``key = value`` passes the schema (None: nothing to check)."""
    if value is not None:
        try:
            params.replace(**{key: value})
        except ParameterError as exc:
            raise ParameterError(f"{field_name}: {exc}") from None


@dataclass(frozen=True, kw_only=True)
class OrbitSpec:
    """The period-``n`` orbit at ``speed`` [rad/s] by shooting, with its Floquet multipliers.

    ``y0``: dimensionless state at tau = 0 (lengths / h, d/dtau); None = the
    end of a transient from rest. Newton stops when max|P(y) - y| <=
    ``tol`` max(1, max|y|) or after ``max_iter`` steps. ``solver`` None =
    :func:`~rotorrub.rotor.specs.default_solver` ("shooting").
    """

    speed: float
    n: int = 1
    y0: tuple[float, ...] | None = None
    solver: Solver | None = None
    tol: float = ORBIT_TOL
    max_iter: int = ORBIT_MAX_ITER

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "speed", check_speed(self.speed))
        set_(self, "n", check_orbit_period(self.n))
        set_(self, "tol", check_tolerance("tol", self.tol))
        set_(self, "max_iter", check_count("max_iter", self.max_iter, 1))
        set_(self, "y0", check_state(self.y0))
        if self.solver is None:
            set_(self, "solver", default_solver("shooting"))


@dataclass(frozen=True, kw_only=True)
class BranchSpec:
    """A branch of period-``n`` orbits continued in ``param`` from ``start`` towards ``to``.

    ``param``: ``"speed"`` [rad/s] (``start`` required, no ``speed``) or a
    numeric key of the parameters (SI; ``start`` None = its value in the
    parameters; ``speed`` [rad/s] the shaft speed held). ``y0``: the start
    state (None = the end of a transient from rest at ``start``). ``step``:
    the first arclength step; at most ``max_points`` points per branch;
    period doublings switch to the doubled branch (``switch``) up to period
    ``max_period``. ``tol``: Newton's tolerance. ``solver`` None =
    :func:`~rotorrub.rotor.specs.default_solver` ("shooting").
    """

    param: str = "speed"
    to: float
    start: float | None = None
    speed: float | None = None
    n: int = 1
    y0: tuple[float, ...] | None = None
    step: float = BRANCH_STEP
    max_points: int = BRANCH_MAX_POINTS
    max_period: int = BRANCH_MAX_PERIOD
    switch: bool = True
    tol: float = ORBIT_TOL
    solver: Solver | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "to", check_finite("to", self.to))
        if self.start is not None:
            set_(self, "start", check_finite("start", self.start))
            if self.start == self.to:
                raise ParameterError("to: must differ from the start value")
        if self.param == "speed":
            if self.speed is not None:
                raise ParameterError("speed: not used when the continued parameter is speed (the range is from .. to)")
            if self.start is None:
                raise ParameterError("start: give the first speed of the branch [rad/s]")
            set_(self, "start", check_speed(self.start, "start"))
            set_(self, "to", check_speed(self.to, "to"))
        else:
            if self.param not in NUMERIC_KEYS:
                raise ParameterError(f"param: unknown parameter {self.param!r}; use speed or one of {', '.join(NUMERIC_KEYS)}")
            if self.speed is None:
                raise ParameterError(f"speed: continuing in {self.param} needs the fixed shaft speed > 0 rad/s")
            set_(self, "speed", check_speed(self.speed))
        set_(self, "n", check_orbit_period(self.n))
        set_(self, "step", check_positive("step", self.step, at_most=MAX_STEP, unit="(a share of the range plus state / h: 1 crosses the whole range)"))
        set_(self, "max_points", check_count("max_points", self.max_points, 2))
        set_(self, "max_period", check_count("max_period", self.max_period, 1))
        set_(self, "tol", check_tolerance("tol", self.tol))
        set_(self, "y0", check_state(self.y0))
        if self.solver is None:
            set_(self, "solver", default_solver("shooting"))

    def check_params(self, params: Params) -> None:
        """The rules that need the model: ``param`` is a key it uses, ``start``/``to`` values it accepts, a range it responds to
        (a finite-element machine: speed only, so far)."""
        if not isinstance(params, Params):
            if self.param != "speed":
                raise ParameterError(f"param: a finite-element machine is continued in speed only so far, got {self.param!r}")
            if self.start is None:
                raise ParameterError("start: give the first speed (--from)")
            check_speed(self.start)
            check_speed(self.to)
            return
        if self.param != "speed":
            check_key("param", self.param, params)
            check_value("start", params, self.param, self.start)
            check_value("to", params, self.param, self.to)

        def p_of(value: float) -> np.ndarray:
            if self.param == "speed":
                return coefficients(params, check_speed(value))
            return coefficients(params.replace(**{self.param: float(value)}), self.speed)

        start = self.start_value(params)
        try:
            same = np.array_equal(p_of(start), p_of(self.to))
        except (ParameterError, ValueError) as exc:
            raise ParameterError(f"{self.param}: {exc}") from None
        if same:
            raise ParameterError(f"to: the model's coefficients are the same at {start!r} and {self.to!r}; "
                                 "give a range the model responds to")

    def start_value(self, params: Params) -> float:
        """The first value of ``param``: ``start``, or (another key than speed) its value in ``params``."""
        return float(getattr(params, self.param)) if self.start is None else float(self.start)


@dataclass(frozen=True, kw_only=True)
class CurveSpec:
    """The curve of a bifurcation found on a branch in ``param``, traced in the plane (``param``, ``param2``).

    ``param2`` (a numeric key, SI) goes from ``start2`` (None = its value in
    the parameters) towards ``to2``; ``param`` follows the curve. ``speed``
    [rad/s]: the shaft speed held when ``param`` is not speed. ``step``,
    ``max_points``: as a branch's. ``solver`` None = :func:`~rotorrub.rotor.specs.default_solver` ("shooting").
    """

    param: str = "speed"
    param2: str = "ks"
    to2: float
    start2: float | None = None
    speed: float | None = None
    step: float = BRANCH_STEP
    max_points: int = CURVE_MAX_POINTS
    solver: Solver | None = None

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        if self.param2 == self.param or self.param2 == "speed" or self.param2 not in NUMERIC_KEYS:
            raise ParameterError(f"param2: a numeric parameter other than {self.param} ({', '.join(NUMERIC_KEYS)}), "
                                 f"got {self.param2!r}")
        try:
            set_(self, "to2", check_finite("to2", self.to2))
        except ParameterError:
            raise ParameterError(f"to2: give the finite value {self.param2} goes towards, got {self.to2!r}") from None
        if self.start2 is not None:
            set_(self, "start2", check_finite("start2", self.start2))
        if self.param != "speed":
            if self.param not in NUMERIC_KEYS:
                raise ParameterError(f"param: {self.param!r} is not a numeric parameter; use speed or one of {', '.join(NUMERIC_KEYS)}")
            set_(self, "speed", check_speed(self.speed))
        set_(self, "step", check_positive("step", self.step, at_most=MAX_STEP, unit="(a share of the range plus state / h: 1 crosses the whole range)"))
        set_(self, "max_points", check_count("max_points", self.max_points, 2))
        if self.solver is None:
            set_(self, "solver", default_solver("shooting"))

    def check_params(self, params: Params) -> None:
        """The rules that need the model: both keys used by it, ``start2``/``to2`` values it accepts."""
        if self.param != "speed":
            check_key("param", self.param, params)
        check_key("param2", self.param2, params)
        check_value("start2", params, self.param2, self.start2)
        check_value("to2", params, self.param2, self.to2)

    def start2_value(self, params: Params) -> float:
        """The first value of ``param2``: ``start2``, or its value in ``params``."""
        return float(getattr(params, self.param2)) if self.start2 is None else float(self.start2)
