"""Super- or subcritical: what the nonlinear model does at the stability threshold.

The linear analysis says where the equilibrium loses stability, not what
replaces it. Here the full model (oil film and rub, ``em = r0 = 0``) is
simulated on both sides of the threshold ``Ws``:

* at ``(1 + d) Ws`` for ``d`` = ``above[0]``, ``above[1]`` from the equilibrium plus a
  disturbance of 1 % of the bearing clearance on the journal, until the
  whirl has settled; the settled whirl amplitude ``A(d)`` is the journal's
  largest distance from its equilibrium over the last revolutions, over c;
* at ``(1 - below) Ws`` started on the orbit found at the larger ``d``.

A supercritical Hopf bifurcation grows a small orbit, ``A ~ sqrt(d)`` (so
``A(d2)/A(d1)`` near ``sqrt(d2/d1)``), that shrinks back onto the stable
equilibrium below ``Ws``. A subcritical one jumps to a large orbit that
persists below ``Ws`` (hysteresis: the orbit coexists with the stable
equilibrium). Anything else is "undetermined". This is a simulation, not a
normal-form computation: it classifies the bifurcation the model shows at
these distances from the threshold.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..params import Params
from .equilibrium import equilibrium
from ..models.model import BEARING, rotor_model

_SMALL = 1e-3  # a whirl below this share of the clearance has died out


@dataclass(frozen=True)
class HopfCharacter:
    """``kind`` ("supercritical", "subcritical", "undetermined") with the evidence.

    ``amplitudes_above`` {d: A(d)} and ``amplitude_below`` are whirl
    amplitudes over c [-]; ``rub_above`` {d: rub fraction} [-]; speeds in rad/s.
    """

    kind: str
    threshold: float
    amplitudes_above: dict[float, float]
    rub_above: dict[float, float]
    below: float
    amplitude_below: float

    def to_dict(self) -> dict:
        return {
            "kind": self.kind,
            "threshold": self.threshold,
            "amplitudes_above": {f"{d:g}": a for d, a in self.amplitudes_above.items()},
            "rub_above": {f"{d:g}": a for d, a in self.rub_above.items()},
            "below": self.below,
            "amplitude_below": self.amplitude_below,
        }

    def sentence(self) -> str:
        (d1, a1), (d2, a2) = sorted(self.amplitudes_above.items())
        what = {"subcritical": "subcritical (hard onset with hysteresis)", "supercritical": "supercritical (soft onset)"}.get(self.kind, "undetermined")
        return (f"The Hopf bifurcation at {self.threshold:.1f} rad/s is {what}: {100 * d1:g} % and {100 * d2:g} % above it the journal "
                f"whirls at {a1:.3g} c and {a2:.3g} c about its equilibrium (disk in contact {100 * max(self.rub_above.values()):.0f} % of the time); "
                f"{100 * self.below:g} % below it, started on that orbit, at {self.amplitude_below:.3g} c.")


def _whirl_amplitude(params: Params, speed: float, y0: np.ndarray, transient: int):
    from ..simulation import simulate

    eq = equilibrium(params, speed)
    sim = simulate(params, speed, transient=transient, periods=20, samples_per_period=32, y0=y0)
    if sim.status != "ok":
        return math.nan, math.nan, None
    journal = rotor_model(params).stations[BEARING].positions
    dev = sim.time_series[:, journal] - eq.state[journal]
    amp = float(np.sqrt(np.max(np.sum(dev**2, axis=1))) * params.h / params.c)
    return amp, float(sim.rub_fraction), sim.poincare[-1].copy()


def hopf_character(params: Params, threshold: float, *, above: tuple[float, float] = (0.01, 0.02), below: float = 0.02,
                   transient: int = 2500) -> HopfCharacter:
    """Classify the bifurcation at ``threshold`` [rad/s] by simulation (module docs); a few seconds per call.

    Needs an oil-film bearing (a pinned journal has no oil whip: ValueError).
    ``transient`` is the revolutions allowed for the whirl to settle.
    """
    if params.bearing == "rigid":
        raise ValueError("hopf_character: a pinned bearing has no oil-film instability")
    p = params.replace(em=0.0, r0=0.0)
    amps, rubs, last = {}, {}, None
    for d in sorted(above):
        w = (1.0 + d) * threshold
        y0 = equilibrium(p, w).state.copy()
        y0[rotor_model(p).stations[BEARING].x] += 0.01 * p.c / p.h  # a kick off the equilibrium, for the whirl to grow from
        amps[d], rubs[d], last = _whirl_amplitude(p, w, y0, transient)
    a_below = math.nan
    if last is not None:
        a_below, _, _ = _whirl_amplitude(p, (1.0 - below) * threshold, last, max(transient // 5, 100))
    (d1, a1), (d2, a2) = sorted(amps.items())
    kind = "undetermined"
    if all(math.isfinite(a) for a in (a1, a2, a_below)):
        if a_below > _SMALL and a_below > 0.5 * a2:
            kind = "subcritical"
        elif a_below < _SMALL and _SMALL < a1 < a2 and abs(math.log(a2 / a1) / math.log(d2 / d1) - 0.5) < 0.2:
            kind = "supercritical"
    return HopfCharacter(kind, float(threshold), amps, rubs, below, a_below)
