"""Solver choices as explicit objects (no flag soup).

Each object only describes a method and its numerical settings; the compiled
loop in :mod:`.driver` does the work. Tolerances apply to the dimensionless
state: a trial step passes when the RMS over components of
``err_i / (atol + rtol * max(|y_i|, |y1_i|))`` is <= 1 (local error per step,
not global error).
"""

from __future__ import annotations

import math
import sys
from dataclasses import asdict, dataclass

import numpy as np

from . import layout


# Tolerances the adaptive methods can honour. Below 1e-13 the local error
# target nears the round-off of a step (~10 u |y| with u = 1.1e-16 summed
# over the stages), so the controller chases noise into step-underflow;
# above 1e-2 the error estimate no longer scales like h^(q+1) (steps of a
# sizeable part of a revolution straddle the contact dynamics), and what
# comes back is not a solution of the model (rtol 1 gave a "bearing-failure").
RTOL_MIN = 1e-13
RTOL_MAX = 1e-2
ATOL_MAX = 1e-2  # the state is O(1) (lengths / h): a larger atol ignores the motion itself


@dataclass(frozen=True)
class _Adaptive:
    """Settings shared by the adaptive methods (``Dopri5``, ``Dop853``, ``Rodas``, ``Auto``).

    ``rtol``, ``atol``: tolerances on the dimensionless state (module
    docstring), ``1e-13 <= rtol <= 1e-2`` and ``0 < atol <= 1e-2``
    (:data:`RTOL_MIN`, :data:`RTOL_MAX`, :data:`ATOL_MAX`: what the methods
    can honour). ``locate_events``: end steps on
    the system's event zeros (the rotor's contact surface). ``h0``: first
    trial step (0: Hairer's automatic choice). ``hmax_per_period``,
    ``hmin_per_period``: step bounds as fractions of the sampling period
    (below ``hmin`` the run ends with status step-underflow).
    ``max_steps``: trial steps before status max-steps. ``blowup``: a state
    component beyond it (or a non-finite one) ends the run with status
    blow-up. ``pi_beta``: the PI controller's exponent in [0, 0.2] (None:
    the method's, 0.04, or 0.08 for DOP853; 0: plain I control). Invalid
    settings raise ValueError on construction.
    """

    rtol: float = 1e-6
    atol: float = 1e-9
    locate_events: bool = True
    h0: float = 0.0  # first trial step (0: automatic)
    hmax_per_period: float = 0.25  # largest step, as a fraction of the sampling period
    hmin_per_period: float = 1e-14  # smaller steps mean step-underflow
    max_steps: int = 50_000_000
    blowup: float = 1e8  # |state| beyond this is a blow-up
    pi_beta: float | None = None  # PI controller exponent; None: the method's (0.04; 0.08 for DOP853), 0: plain I control

    def __post_init__(self) -> None:
        if self.pi_beta is not None and not (0.0 <= self.pi_beta <= 0.2):
            raise ValueError(f"pi_beta must be in [0, 0.2] (or None for the method's default), got {self.pi_beta!r}")
        if not (self.rtol > 0 and self.atol > 0 and math.isfinite(self.rtol) and math.isfinite(self.atol)):
            raise ValueError(f"rtol and atol must be positive numbers, got rtol={self.rtol!r}, atol={self.atol!r}")
        if not (RTOL_MIN <= self.rtol <= RTOL_MAX):
            raise ValueError(f"rtol={self.rtol!r} is outside what the methods can honour; use {RTOL_MIN:g} <= rtol <= {RTOL_MAX:g}")
        if self.atol < sys.float_info.min:
            raise ValueError(f"atol={self.atol!r} is a subnormal number; use atol >= {sys.float_info.min:.3g} (or a sane 1e-9)")
        if self.atol > ATOL_MAX:
            raise ValueError(f"atol={self.atol!r} is looser than the methods can honour on the dimensionless state; use atol <= {ATOL_MAX:g}")


@dataclass(frozen=True)
class Dopri5(_Adaptive):
    """Explicit Dormand-Prince 5(4) with its order-4 error estimate.

    Best where the oil-film mode is not stiff (high speeds); at low speed it
    is stability-limited (docs/model.md section 8)."""

    method_code = layout.METHOD_DOPRI5
    name = "dopri5"


@dataclass(frozen=True)
class Dop853(_Adaptive):
    """Explicit Dormand-Prince 8(5,3) (Hairer's DOP853), twelve evaluations a step.

    Fewer evaluations than DOPRI5 at equal error wherever the film is not
    stiff; stability-limited at low speed like DOPRI5. PI step control with
    ``beta = 0.08`` (``pi_beta=0``: plain I control, as scipy's DOP853 and
    the default of Hairer's code, which rejects several times more trial
    steps on this rotor; ``benchmarks/integrate.py`` prints both shares).
    Dense output is Hairer's continuous extension of order 7 (three more
    evaluations per step that holds a dense sample), as accurate as the
    steps themselves where they are accuracy-limited. Where
    the steps are stability-limited (the stiff film, low speed) the stiff
    components are less accurate between the step ends than at them; AUTO
    hands such stretches to RODAS. Events are located on the cubic Hermite
    interpolant (see :mod:`.dop853`). ``benchmarks/integrate.py`` prints the
    dense-output errors between the steps and at the samples."""

    method_code = layout.METHOD_DOP853
    name = "dop853"


@dataclass(frozen=True)
class Rodas(_Adaptive):
    """Stiffly accurate Rosenbrock RODAS 4(3) with the analytic Jacobian (L-stable)."""

    method_code = layout.METHOD_RODAS
    name = "rodas"


@dataclass(frozen=True)
class Auto(_Adaptive):
    """Stiffness switching between an explicit method and RODAS (the default).

    ``explicit``: ``"dop853"`` (default) or ``"dopri5"``. Starts explicit.
    Every 4th accepted step (not one shortened to land on a sample time or
    an event zero) is a check. On the explicit method a check whose free
    stage estimate of ``h |lambda|`` exceeds 0.6 of the method's stability
    bound (~3.3 DOPRI5, ~6.1 DOP853) takes the Jacobian and is positive when
    ``h rho(J)`` exceeds 3/4 of the bound; on RODAS a check is positive when
    ``h rho(J)`` is below the break-even point (6.0 with DOPRI5, 7.5 with
    DOP853) (``rho``: power-iteration estimate of the Jacobian's spectral
    radius). Each positive check adds 4 steps to a streak, a negative one
    restarts it; the method switches once the streak reaches ``16 << level``
    steps.

    Hysteresis: each direction has its own level, at the start 1 towards
    RODAS (a transient from an arbitrary state must look stiff for 32 steps)
    and 0 back. A phase that ends within twice the streak that ended it,
    having advanced no faster per unit of work than the phase before it (a
    RODAS step counted as 1.2 DOP853 or 2.2 DOPRI5 steps, rejected trials
    included), undid the switch that began it without gain: the level of that
    switch rises by one (to RODAS at most 3, a 128-step streak; back to the
    explicit method at most 6, 1024 steps). Each stretch of 32 times its own
    streak that a phase lasts lowers the level of the switch that began it by
    one. So stiffness that comes and goes faster than a switch pays off stays
    on one method, and a lasting change of regime is followed after at most
    128 steps towards RODAS, 1024 back (constants in :mod:`.driver`).

    The methods share the step-size sequence, the error norm and the
    tolerances: every accepted step meets the tolerance of the
    method that took it, as for that method alone; which method takes which
    stretch, hence the trajectory's rounding and truncation errors, depends on
    this rule.
    """

    explicit: str = "dop853"

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.explicit not in ("dop853", "dopri5"):
            raise ValueError(f"explicit must be 'dop853' or 'dopri5', got {self.explicit!r}")

    method_code = layout.METHOD_AUTO
    name = "auto"


# A fixed step of 1e-7 of a period: past it, the run's step budget (max_steps) ends every run in its
# first transient revolutions, and round-off in t + h dominates the truncation error.
RK4_MAX_STEPS_PER_PERIOD = 10_000_000


@dataclass(frozen=True)
class RK4:
    """Classical fixed-step RK4, ``steps_per_period`` equal steps per sampling period.

    No error control and no event location: the method of the cited studies,
    for comparison. Trust it only after a refinement study."""

    steps_per_period: int = 400
    max_steps: int = 50_000_000
    blowup: float = 1e8
    method_code = layout.METHOD_RK4
    name = "rk4"

    def __post_init__(self) -> None:
        if isinstance(self.steps_per_period, bool) or not 1 <= int(self.steps_per_period) <= RK4_MAX_STEPS_PER_PERIOD:
            raise ValueError(f"steps_per_period must be an integer in 1..{RK4_MAX_STEPS_PER_PERIOD:,}, got {self.steps_per_period!r}")


Solver = Auto | Dopri5 | Dop853 | Rodas | RK4

SOLVERS = {"auto": Auto, "dopri5": Dopri5, "dop853": Dop853, "rodas": Rodas, "rk4": RK4}


def make_solver(method: str, **options: float | bool | str | None) -> Solver:
    """``make_solver("rodas", rtol=1e-8)``; unknown names raise ValueError."""
    try:
        cls = SOLVERS[method]
    except KeyError:
        raise ValueError(f"unknown method {method!r}; choose one of {', '.join(SOLVERS)}") from None
    return cls(**options)


def describe(solver: Solver) -> dict:
    """Plain-dict description (for result metadata)."""
    out = {"method": solver.name}
    out.update({k: (float(v) if isinstance(v, float) else v) for k, v in asdict(solver).items()})
    return out


def config_vector(solver: Solver, *, period: float, t0: float, transient: int, periods: int, samples_per_period: int) -> np.ndarray:
    cfg = np.zeros(layout.N_CFG)
    cfg[layout.C_METHOD] = solver.method_code
    cfg[layout.C_T0] = t0
    cfg[layout.C_PERIOD] = period
    cfg[layout.C_N_TRANSIENT] = transient
    cfg[layout.C_N_PERIODS] = periods
    cfg[layout.C_SAMPLES_PER_PERIOD] = samples_per_period
    cfg[layout.C_MAX_STEPS] = solver.max_steps
    cfg[layout.C_BLOWUP] = solver.blowup
    if isinstance(solver, RK4):
        cfg[layout.C_RK4_STEPS] = int(solver.steps_per_period)
        cfg[layout.C_HMAX] = period
        cfg[layout.C_RTOL] = 1.0
        cfg[layout.C_ATOL] = 1.0
    else:
        cfg[layout.C_RTOL] = solver.rtol
        cfg[layout.C_ATOL] = solver.atol
        cfg[layout.C_H0] = solver.h0
        cfg[layout.C_HMAX] = solver.hmax_per_period * period
        cfg[layout.C_HMIN] = solver.hmin_per_period * period
        cfg[layout.C_LOCATE] = 1.0 if solver.locate_events else 0.0
        cfg[layout.C_BETA] = -1.0 if solver.pi_beta is None else float(solver.pi_beta)
    if isinstance(solver, Auto):
        cfg[layout.C_EXPLICIT] = 1.0 if solver.explicit == "dop853" else 0.0
    return cfg
