"""Basin fractions along a parameter, attractors matched from one value to the next (any system).

As Attractors.jl's seeded continuation with matching: at each parameter
value the points of the previous value's attractors are followed first
(seeds, not counted), so the continued attractors are found at once and the
early stop works from the first start; then the ensemble is assigned, and
its attractors are paired with the previous value's: an attractor that all
the seeds of one previous attractor reached continues it (a contested one
goes to the nearest claimant); the others are paired by
:func:`.attractors.match_attractors` (distance of the Poincare sets below a
threshold). A paired attractor keeps its global id; an unpaired one gets a
new id (it appears here); a previous id without a partner has disappeared.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from ..integrate import Solver
from .attractors import Attractor, match_attractors, set_distance

if TYPE_CHECKING:
    from ..system import System  # typing only: the system module compiles its defaults on import
from .mapper import Assignment, MapperSettings, assign
from .sampling import Counts, Sampling, assign_in_batches

SEEDS_PER_ATTRACTOR = 3


@dataclass
class ParameterStep:
    """One parameter value: its assignment, with labels and attractor ids made global."""

    value: float
    assignment: Assignment


def continue_fractions(
    make_system: Callable[[float], System],
    values: Sequence[float],
    solver: Solver,
    starts: np.ndarray | Callable[[int], np.ndarray],
    settings: MapperSettings | None = None,
    *,
    sampling: Sampling | None = None,
    counts: Callable[[float], Counts] | None = None,
    threshold: float = 0.25,
    seeded: bool = True,
    executor: Any | None = None,
    progress: Callable[[int], None] | None = None,
    system_factory: Callable[[float], Callable[[], System]] | None = None,
    previous: list[Attractor] | None = None,
    next_id: int = 1,
    on_step: Callable[[ParameterStep], None] | None = None,
) -> list[ParameterStep]:
    """Assign the same ``starts`` at each of ``values``; attractor ids consistent across values.

    ``make_system(value)`` builds the system at a value; for worker
    processes pass ``system_factory(value)`` returning a picklable
    zero-argument callable instead (it takes precedence). To resume after
    stored values, pass the last stored value's attractors as ``previous``
    and one more than the largest id used so far as ``next_id``.
    ``on_step`` is called with each finished value (e.g. to store it).

    With ``sampling`` (:class:`.sampling.Sampling`), ``starts`` is the
    stream ``draw(k)`` of batches and each value draws from its start
    until its fractions are known to the stated width
    (:func:`.sampling.assign_in_batches`; ``counts(value)`` the shares
    counted there), so the number of starts may differ from one value to
    the next; each step's ``assignment.starts`` holds those it drew.
    """
    settings = settings or MapperSettings()
    steps: list[ParameterStep] = []
    previous = list(previous or [])
    next_id = max([next_id, *[a.id + 1 for a in previous]])
    for value in values:
        factory = system_factory(value) if system_factory is not None else (lambda v=value: make_system(v))
        seeds = None
        owners = np.zeros(0, dtype=int)
        if seeded and previous:
            reps = [a.representative(SEEDS_PER_ATTRACTOR) for a in previous]
            seeds = np.concatenate(reps)
            owners = np.concatenate([np.full(r.shape[0], i) for i, r in enumerate(reps)])
        if sampling is None:
            res = assign(factory, solver, starts, settings, seeds=seeds, executor=executor, progress=progress)
        else:
            res = assign_in_batches(factory, solver, starts, sampling, settings, seeds=seeds, executor=executor,
                                    progress=progress, counts=None if counts is None else counts(value))
        # Attractors found only by seeds that no start reached are dropped: not an attractor of this ensemble.
        reached = [a for a in res.attractors if np.any(res.labels == a.id)]
        pairs = _pair(previous, reached, owners, res.seed_labels, threshold)
        relabel: dict[int, int] = {}
        for j, att in enumerate(reached):
            if j in pairs:
                relabel[att.id] = previous[pairs[j]].id
            else:
                relabel[att.id] = next_id
                next_id += 1
            next_id = max(next_id, relabel[att.id] + 1)
        labels = np.array([relabel.get(int(v), int(v)) if v > 0 else int(v) for v in res.labels], dtype=np.int64)
        for att in reached:
            att.id = relabel[att.id]
        res = replace(res, labels=labels, attractors=sorted(reached, key=lambda a: a.id),
                      seed_labels=np.zeros(0, dtype=np.int64))
        steps.append(ParameterStep(float(value), res))
        if on_step is not None:
            on_step(steps[-1])
        previous = res.attractors
    return steps


def _pair(previous: list[Attractor], current: list[Attractor], owners: np.ndarray, seed_labels: np.ndarray,
          threshold: float) -> dict[int, int]:
    """``{index in current: index in previous}``: first where all seeds of a previous attractor reached
    one current attractor that no other previous attractor's seeds claim (the continuation of that
    orbit, however far it moved), the closest claimant winning a contested one; the rest by the
    distance of the Poincare sets (:func:`.attractors.match_attractors`)."""
    index = {a.id: j for j, a in enumerate(current)}
    claims: dict[int, list[int]] = {}
    for i in range(len(previous)):
        reached = set(int(v) for v in seed_labels[owners == i])
        if len(reached) == 1 and (target := next(iter(reached))) in index:
            claims.setdefault(index[target], []).append(i)
    out: dict[int, int] = {}
    for j, who in claims.items():
        out[j] = min(who, key=lambda i: set_distance(previous[i], current[j]))
    rest_prev = [i for i in range(len(previous)) if i not in out.values()]
    rest_cur = [j for j in range(len(current)) if j not in out]
    more = match_attractors([previous[i] for i in rest_prev], [current[j] for j in rest_cur], threshold)
    out.update({rest_cur[j]: rest_prev[i] for j, i in more.items()})
    return out
