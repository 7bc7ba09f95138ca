"""Random starts drawn in batches until every fraction is known to a stated width (any system).

A fixed number of starts says nothing of how well a fraction is known; a
stated width does. :func:`assign_in_batches` draws batch ``k = 0, 1, ...``
of ``Sampling.batch`` starts (``draw(k)``: a function of the seed and ``k``
only, so a rerun draws the same starts, and the first ``N`` starts of a run
are the same whatever its cap), assigns it with :func:`.mapper.assign`, the
attractors found so far priming the early stop, and stops as soon as the 95 %
Wilson interval (:func:`.measures.wilson_interval`) of every counted fraction
is narrower than ``Sampling.width`` (its full width ``high - low``), or at
``Sampling.cap`` starts, whichever comes first (the last batch cut to the
cap). ``width=None`` draws exactly ``cap`` starts (the same starts, in the
same batches).

The counted fractions are by default each attractor's, the unresolved and
the failed share (the ones :func:`.measures.basin_fractions` reports); a
caller reporting groups of attractors (by regime, say) passes ``counts``
so that each group is counted too.

What it does not promise: the stop is a sequential look at the widths,
never at the fractions' values, so the intervals keep close to their
nominal 95 % coverage (a width does not depend on where the fraction lies
relative to another one), but they are not adjusted for the looks. A width
below about ``3.9 / N`` cannot be reached with ``N`` starts where a share
is 0 (its Wilson interval is ``[0, z^2 / (N + z^2)]``); at a share of 1/2
a width ``w`` needs about ``(2 z / w)^2 / 4 = 1537`` starts for ``w = 0.05``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from .attractors import Attractor
from .mapper import FAILED, UNRESOLVED, Assignment, MapperSettings, assign
from .measures import wilson_interval

if TYPE_CHECKING:
    from ..integrate import Solver
    from ..maps import Flow, StroboscopicMap
    from ..system import System

DEFAULT_WIDTH = 0.05  # full width of every 95 % interval at which the drawing stops
DEFAULT_BATCH = 100  # starts per batch: the stop is looked at after each

Counts = Callable[[np.ndarray, Sequence[Attractor]], Sequence[int]]


@dataclass(frozen=True)
class Sampling:
    """How many random starts: batches of ``batch`` until every counted 95 % Wilson interval is narrower
    than ``width`` (full width, a share), at most ``cap`` starts; ``width=None`` draws exactly ``cap``.

    Raises ValueError (naming the field) for a ``cap`` or ``batch`` below 1 or a ``width`` outside (0, 1).
    """

    cap: int
    width: float | None = DEFAULT_WIDTH
    batch: int = DEFAULT_BATCH

    def __post_init__(self) -> None:
        for name in ("cap", "batch"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise ValueError(f"{name}: must be an integer >= 1, got {value!r}")
        if self.width is not None and not (isinstance(self.width, (int, float)) and 0.0 < self.width < 1.0):
            raise ValueError(f"width: must lie in (0, 1) (the full width of a 95 % interval of a share), got {self.width!r}")

    @property
    def fixed(self) -> bool:
        return self.width is None

    def sizes(self) -> Iterator[int]:
        """The size of each batch as drawn: ``batch`` each, the last cut so that they sum to ``cap``."""
        left = int(self.cap)
        while left > 0:
            yield min(int(self.batch), left)
            left -= int(self.batch)


@dataclass(frozen=True)
class Sampled:
    """What the drawing did: ``starts`` assigned in ``batches``; ``widest`` the widest counted 95 %
    interval at the end; ``reached`` whether it is narrower than ``width`` (None when the number was fixed)."""

    starts: int
    batches: int
    width: float | None
    widest: float
    reached: bool | None
    cap: int

    def summary(self) -> dict[str, Any]:
        """As JSON: ``starts``, ``batches``, ``cap``, ``width`` (None: fixed), ``widest``, ``width_reached``."""
        return {"starts": self.starts, "batches": self.batches, "cap": self.cap, "width": self.width,
                "widest": None if not math.isfinite(self.widest) else self.widest, "width_reached": self.reached}


def widest_interval(counts: Sequence[int], n: int) -> float:
    """The widest 95 % Wilson interval (``high - low``) of the shares ``count / n`` (NaN for ``n = 0``)."""
    if n <= 0:
        return math.nan
    widths = [hi - lo for lo, hi in (wilson_interval(int(c), int(n)) for c in counts)]
    return max(widths, default=0.0)


def attractor_counts(labels: np.ndarray, attractors: Sequence[Attractor]) -> list[int]:
    """The default counted shares: each attractor's, then the unresolved and the failed starts."""
    labels = np.asarray(labels).ravel()
    return [int(np.sum(labels == a.id)) for a in attractors] + [int(np.sum(labels == UNRESOLVED)),
                                                                 int(np.sum(labels == FAILED))]


def batch_starts(base: np.ndarray, box: Sequence[tuple[int, float, float]], batch: int, seed: int, k: int) -> np.ndarray:
    """Batch ``k`` of a stream of random starts: ``batch`` states uniform in the box ((state index, lo, hi),
    ...), the others from ``base``; a function of ``(seed, k)`` only (numpy's generator seeded with both)."""
    rng = np.random.default_rng([int(seed), int(k)])
    starts = np.tile(np.asarray(base, dtype=float), (int(batch), 1))
    if box:
        u = rng.random((int(batch), len(box)))
        for j, (index, lo, hi) in enumerate(box):
            starts[:, index] = lo + (hi - lo) * u[:, j]
    return starts


def stream_starts(draw: Callable[[int], np.ndarray], sampling: Sampling, n: int | None = None) -> np.ndarray:
    """The first ``n`` starts (default the cap) of the stream ``draw(0), draw(1), ...`` (what a run with
    ``sampling`` draws when it goes to ``n``)."""
    n = sampling.cap if n is None else int(n)
    parts, k, have = [], 0, 0
    while have < n:
        b = np.atleast_2d(draw(k))[: n - have]
        parts.append(b)
        have += b.shape[0]
        k += 1
    return np.concatenate(parts) if parts else np.zeros((0, 0))


def assign_in_batches(
    system: Flow | StroboscopicMap | Callable[[], System],
    solver: Solver | None,
    draw: Callable[[int], np.ndarray],
    sampling: Sampling,
    settings: MapperSettings | None = None,
    *,
    known: list[Attractor] | None = None,
    seeds: np.ndarray | None = None,
    executor: Any | None = None,
    progress: Callable[[int], None] | None = None,
    counts: Counts | None = None,
) -> Assignment:
    """Assign batches of random starts until every counted fraction is known to ``sampling.width`` (module docstring).

    ``draw(k)`` returns batch ``k`` (at least ``sampling.batch`` rows; a function of the seed and ``k``
    only). ``system``, ``solver``, ``settings``, ``known``, ``seeds`` (followed once, before the first
    batch), ``executor`` and ``progress`` as :func:`.mapper.assign`; each batch sees every attractor the
    earlier ones found, so the early stop works across batches. ``counts(labels, attractors)``: the
    shares whose intervals must be narrow (default :func:`attractor_counts`). Returns one
    :class:`~.mapper.Assignment` of all the starts drawn, in order, with ``starts`` (the states) and
    ``sampled`` (a :class:`Sampled`) filled in.
    """
    counts = counts or attractor_counts
    found = list(known or [])
    parts: list[Assignment] = []
    drawn: list[np.ndarray] = []
    seed_labels = np.zeros(0, dtype=np.int64)
    widest, reached = math.nan, None
    for k, size in enumerate(sampling.sizes()):
        starts = np.atleast_2d(np.asarray(draw(k), dtype=float))[:size]
        if starts.shape[0] != size:
            raise ValueError(f"draw({k}) gave {starts.shape[0]} starts; a batch needs {size}")
        res = assign(system, solver, starts, settings, known=found, seeds=seeds if k == 0 else None,
                     executor=executor, progress=progress)
        if k == 0:
            seed_labels = res.seed_labels
        found = list(res.attractors)
        parts.append(res)
        drawn.append(starts)
        labels = np.concatenate([p.labels for p in parts])
        widest = widest_interval(counts(labels, found), labels.size)
        if not sampling.fixed:
            reached = bool(widest < sampling.width)
            if reached:
                break
    labels = np.concatenate([p.labels for p in parts])
    out = Assignment(labels=labels, status=np.concatenate([p.status for p in parts]),
                     periods=np.concatenate([p.periods for p in parts]), attractors=sorted(found, key=lambda a: a.id),
                     seed_labels=seed_labels)
    sampled = Sampled(int(labels.size), len(parts), sampling.width, float(widest), reached, int(sampling.cap))
    return replace(out, starts=np.concatenate(drawn), sampled=sampled)
