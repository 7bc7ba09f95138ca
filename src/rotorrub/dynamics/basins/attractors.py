"""Attractors of a stroboscopic map, represented by the Poincare points they visit (any system).

An :class:`Attractor` is a finite sample of its Poincare set: the ``n``
points of a period-n orbit, or the cloud a quasi-periodic or chaotic motion
visits. A cloud the mapper found on a closed invariant curve (a torus cut
by the section) is flagged ``quasi_periodic`` (:mod:`.mapper`, step 4).
A point ``q`` lies *on* it when its distance (max-norm over all
state components, in the state's own units) to the nearest stored point is
at most :attr:`Attractor.radius`:

* period-n orbit: ``radius = tol * S``,
* cloud: ``radius = max(tol * S, CLOUD_SPACING * d90)``, with ``d90`` the
  90th percentile of the cloud's nearest-neighbour distances (a cloud of a
  few hundred points leaves gaps of about that size between its points, and
  a point of the attractor falls in such a gap),

where ``S = max(max |P|, scale)`` is the attractor's size with an absolute
floor ``scale`` (an attractor at the origin has no size of its own).

The distance between two attractors (:func:`set_distance`) is the larger of
the two mean nearest-neighbour distances (each set to the other, a
symmetric chamfer distance), divided by the larger size: 0 for the same
set, about 1 for sets as far apart as they are large. It matches
attractors from one parameter value to the next (:func:`match_attractors`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

CLOUD_SPACING = 2.0  # a cloud's radius in units of its 90th-percentile nearest-neighbour distance
MAX_CLOUD_POINTS = 2000  # a merged cloud keeps at most this many points (evenly thinned)
MERGE_COVERAGE = 0.5  # share of a new cloud's points on a known attractor that merges the two


def _nearest(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Max-norm distance from each row of ``a`` to its nearest row of ``b`` (inf if ``b`` is empty)."""
    if b.shape[0] == 0:
        return np.full(a.shape[0], np.inf)
    out = np.empty(a.shape[0])
    step = max(1, 200_000 // max(b.shape[0] * b.shape[1], 1))  # bounded memory for big clouds
    for i in range(0, a.shape[0], step):
        out[i:i + step] = np.abs(a[i:i + step, None, :] - b[None, :, :]).max(axis=2).min(axis=1)
    return out


@dataclass
class Attractor:
    """A sample of an attractor's Poincare set.

    ``points`` (K, states) in the state's units; ``period`` n > 0 for a
    period-n orbit (then K = n), 0 for a cloud (quasi-periodic, chaotic or
    of a period above the detection limit). ``tol`` and ``scale`` fix the
    :attr:`radius` (module docstring). ``id`` is assigned by the caller
    (1, 2, ... in order of discovery; 0 until then). ``quasi_periodic``:
    the cloud's points lie on a closed curve (set by the mapper).
    """

    points: np.ndarray
    period: int
    tol: float
    scale: float
    id: int = 0
    quasi_periodic: bool = False
    radius: float = field(init=False)
    size: float = field(init=False)

    def __post_init__(self) -> None:
        self.points = np.ascontiguousarray(np.atleast_2d(np.asarray(self.points, dtype=float)))
        self._update()

    def _update(self) -> None:
        pts = self.points
        self.size = max(float(np.abs(pts).max()) if pts.size else 0.0, float(self.scale))
        radius = self.tol * self.size
        if self.period == 0 and pts.shape[0] > 1:
            nn = _nearest_within(pts)
            radius = max(radius, CLOUD_SPACING * float(np.quantile(nn, 0.9)))
        self.radius = radius

    @property
    def kind(self) -> str:
        return "periodic" if self.period > 0 else "cloud"

    @property
    def regime(self) -> str:
        """In :data:`rotorrub.dynamics.classify.REGIMES`' words: ``"period-n"``, ``"quasi-periodic"``,
        or ``"non-periodic"`` (a cloud not on a curve: chaotic, or periodic above the detection limit;
        without an exponent the mapper does not say which)."""
        if self.period > 0:
            return "period-n"
        return "quasi-periodic" if self.quasi_periodic else "non-periodic"

    def distances(self, q: np.ndarray) -> np.ndarray:
        """Distance of each row of ``q`` to the nearest stored point."""
        return _nearest(np.atleast_2d(np.asarray(q, dtype=float)), self.points)

    def coverage(self, q: np.ndarray) -> float:
        """Share of the rows of ``q`` that lie on this attractor (within :attr:`radius`)."""
        d = self.distances(q)
        return float(np.mean(d <= self.radius)) if d.size else 0.0

    def contains_all(self, q: np.ndarray) -> bool:
        """Whether every row of ``q`` lies on this attractor."""
        return bool(np.all(self.distances(q) <= self.radius))

    def absorb(self, q: np.ndarray) -> None:
        """Add the points ``q`` of the same attractor (a cloud grows; an orbit keeps its points)."""
        if self.period > 0:
            return
        # Unique rows: the same points may come back (a block returns the cloud it was given, grown).
        # First occurrences in stored order, so the last row stays the latest sample.
        pts = np.concatenate([self.points, np.atleast_2d(q)])
        _, first = np.unique(pts, axis=0, return_index=True)
        pts = pts[np.sort(first)]
        if pts.shape[0] > MAX_CLOUD_POINTS:
            pts = pts[np.linspace(0, pts.shape[0] - 1, MAX_CLOUD_POINTS).astype(int)]
        self.points = np.ascontiguousarray(pts)
        self._update()

    def representative(self, k: int = 8) -> np.ndarray:
        """At most ``k`` of the stored points, evenly spread over the stored order."""
        idx = np.unique(np.linspace(0, self.points.shape[0] - 1, min(k, self.points.shape[0])).astype(int))
        return self.points[idx]


def _nearest_within(pts: np.ndarray) -> np.ndarray:
    """Each point's max-norm distance to its nearest other point of the same set."""
    out = np.empty(pts.shape[0])
    step = max(1, 200_000 // max(pts.shape[0] * pts.shape[1], 1))
    for i in range(0, pts.shape[0], step):
        d = np.abs(pts[i:i + step, None, :] - pts[None, :, :]).max(axis=2)
        d[np.arange(d.shape[0]), np.arange(i, i + d.shape[0])] = np.inf
        out[i:i + step] = d.min(axis=1)
    return out


def set_distance(a: Attractor, b: Attractor) -> float:
    """Symmetric chamfer distance of two Poincare sets divided by the larger size (module docstring)."""
    d_ab = float(np.mean(_nearest(a.points, b.points)))
    d_ba = float(np.mean(_nearest(b.points, a.points)))
    return max(d_ab, d_ba) / max(a.size, b.size)


def find_on(known: list[Attractor], q: np.ndarray) -> int:
    """Index in ``known`` of the attractor every row of ``q`` lies on (the nearest in units of the
    radius where several qualify), or -1."""
    best, best_score = -1, np.inf
    for i, att in enumerate(known):
        d = att.distances(q)
        if np.all(d <= att.radius):
            score = float(d.mean()) / att.radius if att.radius > 0 else 0.0
            if score < best_score:
                best, best_score = i, score
    return best


def same_attractor(known: Attractor, new: Attractor) -> bool:
    """Whether ``new`` (freshly found) is ``known`` again.

    Two orbits of the same period are the same when each point of one lies
    on the other; two clouds (quasi-periodic or not) when at least
    :data:`MERGE_COVERAGE` of the points of one lie on the other (a cloud
    sampled twice overlaps only partly; two tori are told apart as any two
    clouds, by their points); an orbit and a cloud never.
    """
    if known.period > 0 and new.period > 0:
        return known.period == new.period and known.contains_all(new.points) and new.contains_all(known.points)
    if known.period > 0 or new.period > 0:
        # An orbit is never merged into a cloud (or back): a period-n point inside a chaotic
        # cloud's radius is still a different attractor.
        return False
    # Either way round: a cloud sampled in a laminar phase of an intermittent attractor is a small
    # dense patch lying wholly on the full cloud, while few of the full cloud's points lie on it.
    return max(known.coverage(new.points), new.coverage(known.points)) >= MERGE_COVERAGE


def add_attractor(known: list[Attractor], new: Attractor) -> int:
    """Merge ``new`` into ``known`` (same attractor: the cloud grows) or append it; returns its index."""
    for i, att in enumerate(known):
        if same_attractor(att, new):
            att.absorb(new.points)
            # One sample of it off a curve (a chaotic stretch) says the attractor is not a torus.
            att.quasi_periodic = att.quasi_periodic and new.quasi_periodic
            return i
    new.id = max((a.id for a in known), default=0) + 1
    known.append(new)
    return len(known) - 1


def match_attractors(previous: list[Attractor], current: list[Attractor], threshold: float = 0.25) -> dict[int, int]:
    """Pair the attractors at one parameter value with those at the previous one.

    Returns ``{index in current: index in previous}`` for the pairs with
    :func:`set_distance` below ``threshold``, closest pairs first, each
    attractor used at most once (Attractors.jl's matching by distance).
    Unpaired current attractors are new at this parameter value.
    """
    pairs = sorted(
        (set_distance(p, c), j, i) for i, p in enumerate(previous) for j, c in enumerate(current)
    )
    out: dict[int, int] = {}
    used: set[int] = set()
    for d, j, i in pairs:
        if d >= threshold:
            break
        if j in out or i in used:
            continue
        out[j] = i
        used.add(i)
    return out
