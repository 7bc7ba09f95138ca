"""The one classification of a rotor motion: regime, period n, largest Lyapunov exponent, 0-1 test.

Used alike by the sweeps (:mod:`rotorrub.sweeps.worker`, both passes) and by
the description of a basin's attractor (:func:`rotorrub.rotor.basins.describe`),
so that a point of a bifurcation diagram and an attractor at the same speed
are called the same.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..dynamics.classify import classify_motion, zero_one_test
from ..dynamics.integrate import Solver
from .models.model import rotor_model
from .params import Params
from .specs import MIN_LYAPUNOV_PERIODS


@dataclass(frozen=True)
class MotionClass:
    """What :func:`classify_run` finds.

    ``regime``: one of :data:`rotorrub.dynamics.classify.REGIMES`;
    ``period_n``: the period n [revolutions] of a ``period-n`` motion, else 0;
    ``mle``, ``uncertainty``: the largest Lyapunov exponent and its standard
    error [1/revolution] (NaN where not computed or failed); ``zero_one``: the
    0-1 test for chaos [-] on the disk's x samples; ``lyapunov_status``: the
    exponent run's status (None where none ran).
    """

    regime: str
    period_n: int
    mle: float = math.nan
    uncertainty: float = math.nan
    zero_one: float = math.nan
    lyapunov_status: str | None = None


def classify_run(params: Params, speed: float, poincare: np.ndarray, final_state: np.ndarray, *, solver: Solver,
                 lyapunov_periods: int, exponent_needed: bool = False) -> MotionClass:
    """Classify the motion whose Poincare samples (revolutions, states) are ``poincare`` and whose run ended at
    ``final_state`` (simulate's units), at shaft speed ``speed`` [rad/s].

    The samples are classified (:func:`~rotorrub.dynamics.classify.classify_motion`);
    where they show no period and ``lyapunov_periods`` >= 20, the largest
    Lyapunov exponent is estimated over ``lyapunov_periods`` revolutions
    from ``final_state`` with ``solver``, and the samples with that run's
    appended are classified again with it. The 0-1 test runs on the disk's
    x over all the samples.

    ``exponent_needed``: the samples are already known not to be periodic (a
    sweep's second pass): the exponent is estimated straight away, and a
    failed estimate makes the regime ``failed``. Without it a failed
    estimate leaves the first verdict (``non-periodic``: to be classified).
    """
    from .exponents import rotor_lyapunov

    x = rotor_model(params).disk.x
    pts = poincare
    mle = unc = math.nan
    status = None
    regime, period_n = ("non-periodic", 0) if exponent_needed else classify_motion(pts)
    if exponent_needed or (regime != "period-n" and lyapunov_periods >= MIN_LYAPUNOV_PERIODS):
        ly = rotor_lyapunov(params, speed, transient=0, periods=lyapunov_periods, y0=final_state, solver=solver)
        status = ly.status
        if ly.status == "ok":
            mle, unc = ly.mle, ly.uncertainty
            pts = np.concatenate([pts, ly.result.samples])  # more section points for the curve test
            regime, period_n = classify_motion(pts, mle, unc)
        elif exponent_needed:
            regime, period_n = "failed", 0
    return MotionClass(regime=regime, period_n=int(period_n), mle=mle, uncertainty=unc,
                       zero_one=zero_one_test(pts[:, x]), lyapunov_status=status)
