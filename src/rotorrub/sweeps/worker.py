"""Computing one block of a sweep (runs in a worker process or a Dask worker).

Pure function of its :class:`~.plan.BlockTask`: the same task gives the same
numbers on any machine with the same build, which is what makes resumed and
distributed sweeps identical to serial ones.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..dynamics.integrate import Solver
from ..rotor.params import Params

from ..dynamics.classify import REGIME_CODES
from ..rotor.classification import classify_run
from ..dynamics.poincare import distinct_points
from ..rotor.models.rotor import STATUS_CODES
from ..rotor.simulation import simulate
from .plan import BlockTask
from ..rotor.models.model import initial_state, rotor_model

SAMPLES_PER_PERIOD = 16  # dense samples per revolution: enough to follow the whirl angle (rub type and whirl direction)
RUB_CODES = {"none": 0, "partial": 1, "full": 2}
WHIRL_CODES = {"backward": -1, None: 0, "forward": 1}

DISTINCT_RTOL = 1e-3  # Poincare points closer than this times the orbit radius count as one

# Per-point variables: name -> (dtype, fill value meaning "not computed").
POINT_VARIABLES: dict[str, tuple[str, float]] = {
    "rub_fraction": ("f8", math.nan),
    "max_relative_radius": ("f8", math.nan),
    "max_contact_force": ("f8", math.nan),
    "min_film_thickness": ("f8", math.nan),
    "min_amplitude": ("f8", math.nan),
    "max_amplitude": ("f8", math.nan),
    "distinct_points": ("i2", -1),
    "transient_used": ("i4", -1),
    "settled_order": ("i2", -1),  # the period n the transient settled on (stored name kept)
    "steps": ("i8", -1),
    "period": ("i2", -1),  # the period n of the Poincare samples (stored name kept)
    "regime": ("i1", -1),
    "mle": ("f8", math.nan),
    "uncertainty": ("f8", math.nan),
    "zero_one": ("f8", math.nan),
    "rub": ("i1", -1),
    "whirl": ("i1", -2),
    "status": ("i1", -1),
}


@dataclass
class BlockResult:
    """Results of a task, stored points only, in the order of ``indices``."""

    key: tuple[int, int, int]
    indices: tuple[int, ...]
    poincare: np.ndarray  # (points, periods, states)
    final_state: np.ndarray  # (points, states): where each point's run ended
    values: dict[str, np.ndarray]  # POINT_VARIABLES, each (points,)


def run_block(task: BlockTask) -> BlockResult:
    """Integrate the task's points in order (continuing the state if asked).

    The disk of the per-point variables (``distinct_points`` in its ``(x, y)``, ``min_amplitude`` and
    ``max_amplitude`` of its orbit radius, ``whirl`` about its stator) is the model's
    :data:`~rotorrub.rotor.models.model.DISK` station: the Jeffcott rotor's disk ``(x1, y1)``; on a
    finite-element machine its **first rub station** (the first ``[[rub]]`` of the machine file, whatever the
    others' radii), else its first journal. On a machine ``max_relative_radius`` (each station's radius over
    its own clearance) and ``max_contact_force`` are the largest over its rub stations, and ``rub_fraction``
    (hence ``rub``) counts the time with any station in contact.
    """
    n_store = len(task.indices)
    first_params = task.points[0][0]
    n_states = rotor_model(first_params).n_states
    poincare = np.full((n_store, task.periods, n_states), np.nan)
    final = np.full((n_store, n_states), np.nan)
    values = {name: np.full(n_store, fill, dtype=dtype) for name, (dtype, fill) in POINT_VARIABLES.items()}
    fresh = initial_state(first_params, None if task.y0 is None else np.asarray(task.y0))
    y = fresh
    for n, (params, speed) in enumerate(task.points):
        if y is not fresh and rotor_model(params).journal_eccentricity(params, y) >= params.max_eccentricity:
            # Continued across a smaller clearance c: the last journal position lies outside this bearing.
            y = fresh
        r = simulate(
            params,
            speed,
            transient=task.transient,
            periods=task.periods,
            samples_per_period=SAMPLES_PER_PERIOD,
            solver=task.solver,
            y0=y,
            settle=task.settle,
        )
        if task.continued:
            y = r.trajectory.y_final.copy() if r.status == "ok" else fresh
        k = n - task.n_lead
        if k < 0:
            continue
        poincare[k] = r.poincare
        lo, hi = r.amplitude_range
        values["rub_fraction"][k] = r.rub_fraction
        values["max_relative_radius"][k] = r.max_relative_radius
        values["max_contact_force"][k] = r.max_contact_force
        values["min_film_thickness"][k] = r.min_film_thickness
        values["min_amplitude"][k] = lo
        values["max_amplitude"][k] = hi
        values["distinct_points"][k] = (
            distinct_points(r.poincare[:, rotor_model(params).disk.positions], DISTINCT_RTOL * max(hi, 1e-12))
            if r.status == "ok" else -1
        )
        values["transient_used"][k] = r.transient_used
        values["settled_order"][k] = r.settled_order
        values["steps"][k] = r.trajectory.n_accepted
        values["status"][k] = STATUS_CODES[r.status]
        final[k] = r.trajectory.y_final
        if r.status == "ok":
            _classify(task, params, speed, r, values, k)
        else:
            values["regime"][k] = REGIME_CODES["failed"]
    return BlockResult(key=task.key, indices=task.indices, poincare=poincare, final_state=final, values=values)


@dataclass(frozen=True)
class ClassifyTask:
    """Points of one stored block that need a Lyapunov exponent to be classified."""

    key: tuple[int, int, int]
    indices: tuple[int, ...]
    points: tuple[tuple[Params, float], ...]
    poincare: np.ndarray  # (points, periods, states)
    final_state: np.ndarray  # (points, states)
    lyapunov_periods: int
    solver: Solver


def run_classify(task: ClassifyTask) -> tuple[ClassifyTask, dict[str, np.ndarray]]:
    """Exponent, regime and 0-1 test of stored points, continuing from their final states."""
    n = len(task.indices)
    out = {"mle": np.full(n, math.nan), "uncertainty": np.full(n, math.nan), "zero_one": np.full(n, math.nan),
           "period": np.zeros(n, dtype="i2"), "regime": np.full(n, REGIME_CODES["unsettled"], dtype="i1")}
    for k, ((params, speed), pts, y) in enumerate(zip(task.points, task.poincare, task.final_state, strict=True)):
        m = classify_run(params, speed, pts, y, solver=task.solver, lyapunov_periods=task.lyapunov_periods,
                         exponent_needed=True)
        out["mle"][k], out["uncertainty"][k] = m.mle, m.uncertainty
        out["regime"][k] = REGIME_CODES[m.regime]
        out["period"][k] = m.period_n
        out["zero_one"][k] = m.zero_one
    return task, out


def _classify(task: BlockTask, params, speed: float, r, values: dict, k: int) -> None:
    """Period n, rub type, whirl, 0-1 test; the Lyapunov exponent where the point is not periodic."""
    values["rub"][k] = RUB_CODES[r.rub_type]
    values["whirl"][k] = WHIRL_CODES[r.whirl]
    m = classify_run(params, speed, r.poincare, r.trajectory.y_final, solver=task.solver,
                     lyapunov_periods=task.lyapunov_periods)
    values["mle"][k] = m.mle
    values["uncertainty"][k] = m.uncertainty
    values["regime"][k] = REGIME_CODES[m.regime]
    values["period"][k] = m.period_n
    values["zero_one"][k] = m.zero_one
