"""Validated, import-cheap specifications of the single-speed jobs.

A spec holds everything that determines a job's numbers and states each rule
and each default once: :class:`SimulationSpec` (``rotorrub.simulate``) and
:class:`LyapunovSpec` (``rotorrub.rotor_lyapunov``); the sweeps'
:class:`~rotorrub.sweeps.plan.SweepSpec` follows the same pattern and uses
the rules below. Building a spec compiles nothing, so the command line builds
one from its options, lets it validate them and only then loads the kernels.
Errors are :class:`~rotorrub.rotor.params.ParameterError` whose message starts
with the spec's field name (``"speed: ..."``); the command line spells
field names as its options in one place (:mod:`rotorrub.cli.app`).

The other job families have one module each, on the same pattern (and the
helpers here): :mod:`.orbits` (``OrbitSpec``, ``BranchSpec``,
``CurveSpec``), :mod:`.whirl` (``WhirlSpec``), :mod:`.basins` (``BasinsSpec``, ``FractionsSpec``),
:mod:`.linear` (``CampbellSpec``, ``ResponseSpec``), :mod:`.runup`
(``RunupSpec``). A spec whose rules need the model's parameters has
``check_params(params)``, which the command line calls before the kernels
load and the library calls again.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from ...dynamics.integrate.settle import Settle
from ...dynamics.integrate.solvers import Auto, Solver
from ...dynamics.numbers import is_subnormal
from ..params.schema import MAX_SPEED, ParameterError, check_speed, real_number

DEFAULT_TRANSIENT = 200  # revolutions discarded by simulate with a fixed transient
DEFAULT_MAX_TRANSIENT = 500  # the most revolutions transient="auto" discards
DEFAULT_PERIODS = 100  # revolutions sampled (one Poincare point each)
DEFAULT_SAMPLES_PER_PERIOD = 128  # dense samples per revolution
LYAPUNOV_TRANSIENT = 500  # revolutions before an exponent is measured
LYAPUNOV_PERIODS = 1000  # revolutions measured (renormalised once each)
MIN_LYAPUNOV_PERIODS = 20  # the batch-means uncertainty needs at least this many revolutions
CLASSIFY_LYAPUNOV_PERIODS = 300  # revolutions of the exponent at a sweep's non-periodic points (classify, design)


def check_count(field_name: str, value: object, low: int, hint: str = "", high: int | None = None) -> int:
    """An integer count >= ``low`` (and <= ``high`` where given; a bool is not a count); else ParameterError naming the field."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
        raise ParameterError(f"{field_name}: must be an integer >= {low}{hint}, got {value!r}")
    if high is not None and value > high:
        raise ParameterError(f"{field_name}: must be an integer <= {high:,}{hint}, got {value!r}")
    return int(value)


def check_lyapunov_periods(value: object, field_name: str = "lyapunov_periods", allow_off: bool = False) -> int:
    """Revolutions of a Lyapunov estimate: >= :data:`MIN_LYAPUNOV_PERIODS` (or 0 = off where ``allow_off``)."""
    n = check_count(field_name, value, 0)
    if allow_off and 0 < n < MIN_LYAPUNOV_PERIODS:
        raise ParameterError(f"{field_name}: 0 (no classification) or >= {MIN_LYAPUNOV_PERIODS} revolutions "
                             f"(the uncertainty needs batches), got {n}")
    if not allow_off and n < MIN_LYAPUNOV_PERIODS:
        raise ParameterError(f"{field_name}: must be >= {MIN_LYAPUNOV_PERIODS} revolutions (the uncertainty needs batches), got {n}")
    return n


def _real(value: object) -> float:
    """``value`` as a float, NaN if it is not a real number (a bool or a string is not one)."""
    v = real_number(value)
    return math.nan if v is None else v


def check_positive(field_name: str, value: object, at_most: float | None = None, unit: str = "") -> float:
    """A finite real number > 0, not subnormal (a bool is not one), at most ``at_most`` where given.

    A subnormal value (below 2.2e-308) is refused: its reciprocal, or any
    quantity derived from it, overflows.
    """
    v = _real(value)
    if not (math.isfinite(v) and v > 0):
        raise ParameterError(f"{field_name}: must be a finite number > 0, got {value!r}")
    if is_subnormal(v):
        raise ParameterError(f"{field_name}: {value!r} is a subnormal number; give a value >= {sys.float_info.min:.3g}")
    if at_most is not None and v > at_most:
        suffix = f" {unit}" if unit else ""
        raise ParameterError(f"{field_name}: must be at most {at_most:g}{suffix}, got {value!r}")
    return v


def check_speeds(values: object, field_name: str = "speeds") -> tuple[float, ...]:
    """Each of ``values`` a shaft speed by :func:`~rotorrub.rotor.params.schema.check_speed` (the same messages).

    A float array is checked at once, vectorised (so a budget refusal of a grid of millions of speeds
    is quick); anything else speed by speed, so a flag or a string is refused.
    """
    arr = np.asarray(values) if isinstance(values, np.ndarray) else None
    if arr is not None and arr.dtype.kind == "f":
        flat = arr.ravel().astype(float)
        good = np.isfinite(flat) & (flat >= sys.float_info.min) & (flat <= MAX_SPEED)
        if not good.all():
            check_speed(float(flat[np.argmin(good)]), field_name)
        return tuple(flat.tolist())
    return tuple(check_speed(v, field_name) for v in np.ravel(np.asarray(values, dtype=object)))


def check_finite(field_name: str, value: object) -> float:
    """A finite real number."""
    v = _real(value)
    if not math.isfinite(v):
        raise ParameterError(f"{field_name}: must be a finite number, got {value!r}")
    return v


def check_state(value: object | None) -> tuple[float, ...] | None:
    """A dimensionless state (lengths / h, d/dtau) as a tuple of finite floats, or None."""
    if value is None:
        return None
    y = np.asarray(value, dtype=float).ravel()
    if not np.all(np.isfinite(y)):
        raise ParameterError("initial state: all values must be finite numbers")
    return tuple(float(v) for v in y)


SolverUse = Literal["simulation", "sweep", "lyapunov", "shooting"]
SHOOTING_RTOL = 1e-9  # rtol of the shooting runs (atol = rtol / 100)


def shooting_solver(rtol: float = SHOOTING_RTOL) -> Solver:
    """The method of the shooting runs: ``auto`` at ``rtol`` (default 1e-9), atol = rtol / 100.

    Tighter than a plain simulation: Newton's method converges only as far
    as the period map is reproducible, and the multipliers come from the
    same run. ValueError for an unusable ``rtol``.
    """
    return Auto(rtol=rtol, atol=rtol * 1e-2)


def default_solver(use: SolverUse = "simulation") -> Solver:
    """The method of each job when none is given (tolerances on the dimensionless state):

    * ``"simulation"`` (``simulate``, basins, run-ups): ``auto`` at rtol 1e-7,
      atol 1e-9 (see benchmarks/integrate.py);
    * ``"sweep"``: ``auto`` with DOPRI5 for the explicit part, rtol 1e-6, atol
      1e-8. Ten times looser than a simulation: the contract is that period-n
      Poincare points agree with rtol 1e-7 to about 1e-6 h (three orders below
      what a bifurcation diagram resolves) and the noise floor stays below the
      settle tolerance (1e-6), so transients still end early. DOPRI5 is the
      explicit partner because at this accuracy it is the cheaper one (the
      work-precision table of ``benchmarks/integrate.py``);
    * ``"lyapunov"``: ``auto`` at rtol 1e-8, atol 1e-10;
    * ``"shooting"`` (periodic orbits, branches, curves): :func:`shooting_solver`,
      rtol 1e-9, atol 1e-11.
    """
    if use == "simulation":
        return Auto(rtol=1e-7, atol=1e-9)
    if use == "sweep":
        return Auto(rtol=1e-6, atol=1e-8, explicit="dopri5")
    if use == "lyapunov":
        return Auto(rtol=1e-8, atol=1e-10)
    if use == "shooting":
        return shooting_solver()
    raise ValueError(f"default_solver: unknown use {use!r}; one of simulation, sweep, lyapunov, shooting")


@dataclass(frozen=True)
class SimulationSpec:
    """One shaft speed: ``transient`` revolutions discarded, ``periods`` sampled.

    ``speed`` [rad/s]. ``transient``: a number of revolutions, or ``"auto"``
    (discard until the Poincare samples repeat, :class:`Settle`, at most
    ``max_transient``); an integer with a ``settle`` is the maximum.
    ``samples_per_period`` dense samples per revolution (0: none). ``y0`` the
    dimensionless initial state (lengths / h, d/dtau), None = at rest.
    ``solver`` None = :func:`default_solver`.
    """

    speed: float
    transient: int | Literal["auto"] = DEFAULT_TRANSIENT
    periods: int = DEFAULT_PERIODS
    samples_per_period: int = DEFAULT_SAMPLES_PER_PERIOD
    solver: Solver | None = None
    y0: tuple[float, ...] | None = None
    settle: Settle | None = None
    max_transient: int = DEFAULT_MAX_TRANSIENT

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "speed", check_speed(self.speed))
        if isinstance(self.transient, str):
            if self.transient.strip().lower() != "auto":
                raise ParameterError(f"transient: a number of revolutions or 'auto', got {self.transient!r}")
            set_(self, "transient", check_count("max_transient", self.max_transient, 0))
            set_(self, "settle", self.settle or Settle())
        else:
            set_(self, "transient", check_count("transient", self.transient, 0, " or 'auto'"))
        set_(self, "periods", check_count("periods", self.periods, 1))
        set_(self, "samples_per_period", check_count("samples_per_period", self.samples_per_period, 0))
        if self.solver is None:
            set_(self, "solver", default_solver())
        set_(self, "y0", check_state(self.y0))


@dataclass(frozen=True)
class LyapunovSpec:
    """The largest Lyapunov exponent(s) at one shaft speed.

    ``transient`` revolutions discarded from ``y0`` (None = at rest), then
    ``periods`` (>= :data:`MIN_LYAPUNOV_PERIODS`) revolutions measured,
    renormalised once each. ``estimator``: ``"tangent"`` (variational
    equations with the analytic Jacobian) or ``"benettin"`` (two nearby
    trajectories, the largest exponent only). ``n_exponents`` > 1: the leading
    spectrum by QR (tangent only). ``solver`` None = :func:`default_solver` ("lyapunov").
    """

    speed: float
    transient: int = LYAPUNOV_TRANSIENT
    periods: int = LYAPUNOV_PERIODS
    n_exponents: int = 1
    estimator: str = "tangent"
    solver: Solver | None = None
    y0: tuple[float, ...] | None = field(default=None)

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "speed", check_speed(self.speed))
        set_(self, "transient", check_count("transient", self.transient, 0))
        set_(self, "periods", check_lyapunov_periods(self.periods, "periods"))
        if self.estimator not in ("tangent", "benettin"):
            raise ParameterError(f"estimator: 'tangent' or 'benettin', got {self.estimator!r}")
        set_(self, "n_exponents", check_count("n_exponents", self.n_exponents, 1))
        if self.estimator == "benettin" and self.n_exponents > 1:
            raise ParameterError("n_exponents: the two-trajectory (benettin) estimator gives only the largest; use the tangent estimator")
        if self.solver is None:
            set_(self, "solver", default_solver("lyapunov"))
        set_(self, "y0", check_state(self.y0))

    def check_states(self, n_states: int) -> None:
        """``n_exponents`` fits a system of ``n_states`` states."""
        if self.n_exponents > n_states:
            raise ParameterError(f"n_exponents: must lie in 1..{n_states}, got {self.n_exponents}")
