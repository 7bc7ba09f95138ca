"""Lyapunov exponents of the rotor at one shaft speed (the paper's Figs 12-13).

The generic estimators are in :mod:`rotorrub.dynamics.lyapunov`; this module
runs them on the rotor's compiled right-hand side and analytic Jacobian (oil
film and rub included) and converts the units: the integrator's time is
``tau = speed * t``, so an exponent ``l`` per unit tau is ``2 pi l`` per
forcing period (revolution) and ``speed * l`` per second.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..dynamics import lyapunov as generic
from ..dynamics.lyapunov import lyapunov_system
from ..dynamics.integrate import Solver
from .specs import LYAPUNOV_PERIODS, LYAPUNOV_TRANSIENT, LyapunovSpec
from .models import rotor_system
from ..dynamics.numbers import finite_or_none
from .params import Params
from .models.model import check_model_params, initial_state, rotor_model

if TYPE_CHECKING:
    from matplotlib.figure import Figure



@dataclass
class LyapunovResult:
    """Exponent of the rotor at ``speed`` [rad/s]; ``mle`` and ``uncertainty`` per revolution."""

    params: Params
    speed: float
    transient: int
    periods: int
    result: generic.LyapunovResult  # the generic estimate, per unit tau

    @property
    def mle(self) -> float:
        """Largest exponent per forcing period (per 2 pi of tau)."""
        return 2.0 * math.pi * self.result.mle

    @property
    def uncertainty(self) -> float:
        """Batch-means standard error of :attr:`mle`, per forcing period."""
        return 2.0 * math.pi * self.result.uncertainty

    @property
    def mle_per_second(self) -> float:
        return self.speed * self.result.mle

    @property
    def exponents(self) -> np.ndarray:
        """All computed exponents, per forcing period, largest first."""
        return 2.0 * math.pi * self.result.exponents

    @property
    def running(self) -> np.ndarray:
        """Running estimate per forcing period after each measured revolution."""
        return 2.0 * math.pi * self.result.running

    @property
    def status(self) -> str:
        return self.result.status

    def summary(self) -> dict:
        out = {
            "speed": self.speed,
            "mle": finite_or_none(self.mle),
            "mle_per_second": finite_or_none(self.mle_per_second),
            "uncertainty": finite_or_none(self.uncertainty),
            "exponents": [finite_or_none(v) for v in self.exponents],
            "transient": self.transient,
            "periods": self.periods,
            "periods_measured": int(self.result.running.size),
            "estimator": self.result.estimator,
            "status": self.status,
        }
        if self.result.message:
            out["message"] = self.result.message
        return out

    def plot(self, path: str | os.PathLike | None = None) -> Figure:
        """The running estimate per revolution (the paper's Figs 12-13); saved to ``path`` if given."""
        from .plots import plot_lyapunov

        return plot_lyapunov(self, path)


def rotor_lyapunov(
    params: Params,
    speed: float,
    *,
    transient: int = LYAPUNOV_TRANSIENT,
    periods: int = LYAPUNOV_PERIODS,
    n_exponents: int = 1,
    estimator: str = "tangent",
    solver: Solver | None = None,
    y0: np.ndarray | None = None,
) -> LyapunovResult:
    """Largest Lyapunov exponent of the rotor at ``speed`` [rad/s].

    ``transient`` revolutions from ``y0`` (default: at rest, centred) are
    discarded, then the tangent equations (``estimator="tangent"``, the
    default; ``"benettin"`` for two trajectories) are integrated for
    ``periods`` revolutions and renormalised once per revolution. Defaults:
    500 + 1000 revolutions, enough for the paper's cases at 361 and 900
    rad/s (the running estimate is flat over the last half; the batch-means
    uncertainty is reported). Solver default: ``auto`` at rtol 1e-8, atol
    1e-10. ``n_exponents > 1`` gives the leading spectrum (QR, tangent
    method only). ``y0`` is dimensionless (lengths / h, d/dtau). Raises
    ParameterError for ``transient < 0``, ``periods < 20`` (the uncertainty
    needs batches), a bad ``n_exponents`` or ``estimator``.
    """
    spec = LyapunovSpec(speed=speed, transient=transient, periods=periods, n_exponents=n_exponents, estimator=estimator,
                        solver=solver, y0=None if y0 is None else tuple(np.ravel(y0)))
    return run_lyapunov(params, spec)


def run_lyapunov(params: Params, spec: LyapunovSpec) -> LyapunovResult:
    """Run a validated :class:`~rotorrub.rotor.specs.LyapunovSpec` (what :func:`rotor_lyapunov` does after building one)."""
    check_model_params(params, "rotor_lyapunov")  # a finite-element machine too
    spec.check_states(rotor_model(params).n_states)
    speed, transient, periods = spec.speed, spec.transient, spec.periods
    system = rotor_system(params, speed)
    res = lyapunov_system(
        system,
        initial_state(params, spec.y0),
        intervals=int(periods),
        transient_intervals=int(transient),
        k=spec.n_exponents,
        estimator=spec.estimator,
        solver=spec.solver,
    )
    return LyapunovResult(params=params, speed=speed, transient=int(transient), periods=int(periods), result=res)
