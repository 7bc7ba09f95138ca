"""The oil-whirl cycle of the autonomous rotor, followed from the Hopf point where the equilibrium loses stability.

With the unbalance and the bow removed (``em = r0 = 0``: the only forcing
terms, docs/model.md section 2) the rotor is autonomous: its equilibrium
under gravity loses stability at the linear threshold
(:func:`rotorrub.rotor.linear.campbell`) by a Hopf bifurcation, the oil
whirl. Here the threshold is refined as a Hopf point of the model's own
right-hand side (:func:`rotorrub.dynamics.orbits.locate_hopf`: the
equilibrium by Newton, the critical pair's real part through zero, the first
Lyapunov coefficient ``l1``), and the whirl cycle born there is continued
in the speed (:func:`rotorrub.dynamics.orbits.continue_from_hopf`), with the
rotor's grazing test (the cycle's largest ``|disk - stator| / h`` through 1)
added to the fold, period-doubling, Neimark-Sacker and branch-point tests.
Time is the model's ``tau = speed * t``: the cycle's ``period`` is in tau,
its frequency ``2 pi / period`` in multiples of the running speed.

``character`` is read twice: from ``l1`` (``hopf.kind``) and from the side
the branch leaves to (``branch.character``: the stable side of the
equilibrium is subcritical); both are compared with the simulation of
:func:`rotorrub.rotor.linear.hopf_character` in the tests.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..dynamics.integrate import Solver
from ..dynamics.maps import Flow
from ..dynamics.orbits import CycleBranch, HopfPoint, continue_from_hopf, locate_hopf
from .models import rotor_system
from .models.rotor import ACC_MAX_RADIUS
from .orbits import grazing_tests
from .params import Params
from .params.nondim import coefficients
from .progress import Progress, Reporter
from .simulation import check_speed
from .specs.whirl import WHIRL_MAX_POINTS, WHIRL_SPEEDS, WHIRL_STEP, WhirlSpec
from . import linear


@dataclass
class WhirlResult:
    """The Hopf point (``hopf``; None when it was not found), the cycle ``branch``, the linear ``threshold`` [rad/s]."""

    threshold: float
    hopf: HopfPoint | None
    branch: CycleBranch | None

    @property
    def folds(self) -> list[float]:
        """Speeds [rad/s] of the branch's folds of cycles."""
        return [] if self.branch is None else [b.value for b in self.branch.bifurcations if b.kind == "fold"]

    def summary(self) -> dict:
        """The JSON view: the threshold, the Hopf point, the character, the branch's status, points and bifurcations.

        Each point: ``speed`` [rad/s], ``period`` (tau), ``frequency`` (multiples of the running speed),
        ``amplitude`` (largest distance of the state from its mean over the cycle, state units: / h),
        ``max_abs_multiplier`` (the largest non-trivial), ``stable``, ``max_relative_radius``.
        """
        br = self.branch
        points = [] if br is None else [
            {"speed": float(pt.value), "period": float(pt.period), "frequency": float(2 * np.pi / pt.period),
             "amplitude": float(pt.amplitude), "max_abs_multiplier": float(pt.max_abs), "stable": bool(pt.stable),
             "max_relative_radius": None if pt.acc is None else float(pt.acc[ACC_MAX_RADIUS])}
            for pt in br.points]
        return {
            "threshold": float(self.threshold),
            "hopf": None if self.hopf is None else self.hopf.summary(),
            "character": None if br is None else br.character,
            "status": "no-hopf-point" if br is None else br.status,
            "message": "no Hopf point found near the threshold" if br is None else br.message,
            "points": points,
            "bifurcations": [] if br is None else [b.summary() for b in br.bifurcations],
        }

    def plot(self, path=None):
        """The cycle's amplitude against speed, stable solid, unstable dashed, bifurcations marked (:mod:`.plots.whirl`)."""
        from .plots.whirl import plot_whirl

        return plot_whirl(self, path)


def rotor_whirl(params: Params, *, threshold: float | None = None, start: float | None = None, to: float | None = None,
                speeds=None, step: float = WHIRL_STEP, max_points: int = WHIRL_MAX_POINTS, solver: Solver | None = None,
                progress: Progress = None) -> WhirlResult:
    """Locate the oil-whirl Hopf point of ``params`` (``em = r0 = 0`` imposed) and follow its cycle (module docstring).

    ``threshold`` [rad/s]: the linear threshold (default: from
    :func:`~rotorrub.rotor.linear.campbell` over ``speeds``, default 100 to
    3000 rad/s by 50). ``start`` / ``to`` [rad/s]: the speed interval the
    cycle is followed in (default 0.2 and 1.5 times the threshold).
    ``progress`` by point (:mod:`rotorrub.rotor.progress`, total
    ``max_points``). Raises ParameterError for a pinned bearing (no oil
    whirl) or a bad value (the rules of
    :class:`~rotorrub.rotor.specs.whirl.WhirlSpec`), ValueError for no
    threshold in ``speeds`` or one outside the interval.
    """
    spec = WhirlSpec(threshold=threshold, start=start, to=to, speeds=None if speeds is None else tuple(np.ravel(speeds)),
                     step=step, max_points=max_points, solver=solver)
    return run_whirl(params, spec, progress=progress)


def run_whirl(params: Params, spec: WhirlSpec, *, progress: Progress = None) -> WhirlResult:
    """Run a validated :class:`~rotorrub.rotor.specs.whirl.WhirlSpec` (what :func:`rotor_whirl` does after building one)."""
    spec.check_params(params)
    p = params.replace(em=0.0, r0=0.0)  # the unbalance and the bow are the only forcing: without them, autonomous
    threshold = spec.threshold
    if threshold is None:
        first, last, spacing = WHIRL_SPEEDS
        grid = np.arange(first, last + 1.0, spacing) if spec.speeds is None else np.asarray(spec.speeds, dtype=float)
        th = linear.campbell(p, grid).threshold
        if th is None:
            raise ValueError("rotor_whirl: no stability threshold in the speeds analysed")
        threshold = float(th.speed)
    lo, hi = spec.interval(threshold)
    if not lo < threshold < hi:
        raise ValueError(f"threshold: the threshold {threshold:.6g} rad/s lies outside {lo:.6g} .. {hi:.6g} rad/s")

    def p_of(speed: float) -> np.ndarray:
        return coefficients(p, check_speed(speed))

    flow = Flow(rotor_system(p, threshold))  # autonomous: no period (the rotor's tau, one revolution = 2 pi)
    y0 = linear.equilibrium(p, threshold).state
    hopf = locate_hopf(flow, y0, p_of, start=threshold)
    if hopf is None:
        return WhirlResult(float(threshold), None, None)
    with Reporter(progress, spec.max_points, "whirl", "pt") as report:
        branch = continue_from_hopf(flow, hopf, p_of, (lo, hi), step=spec.step, max_points=spec.max_points,
                                    solver=spec.solver, tests=grazing_tests(p),
                                    progress=lambda _n, value: report.advance(1, f"speed = {value:.6g}"))
    return WhirlResult(float(threshold), hopf, branch)
