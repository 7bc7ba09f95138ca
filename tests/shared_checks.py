"""Helpers shared by the generic and the rotor tests (importable: ``tests`` is on the path)."""

from __future__ import annotations

import numpy as np

from rotorrub.dynamics.basins import set_distance
from rotorrub.dynamics.maps import StroboscopicMap


def capped(cls, locate):
    """An adaptive method forced to (nearly) uniform steps: tolerance never binds, hmax does.

    The tolerance 1e3 is beyond what the solver objects accept from a user (rtol <= 1e-2: it
    controls nothing); an order study wants exactly that, so it is set past the validation.
    """
    def make(N):
        solver = cls(hmax_per_period=1.0 / N, locate_events=locate)
        object.__setattr__(solver, "rtol", 1e3)
        object.__setattr__(solver, "atol", 1e3)
        return solver

    return make


def same_assignment(a, b) -> bool:
    """Labels equal once attractor ids are paired by the distance of their Poincare sets."""
    pair = {}
    for x in a.attractors:
        d = {y.id: set_distance(x, y) for y in b.attractors}
        best = min(d, key=d.get)
        assert d[best] < 1e-3
        pair[x.id] = best
    mapped = np.array([pair.get(int(v), int(v)) for v in a.labels])
    return bool(np.array_equal(mapped, b.labels))


class PerInterval:
    """A flow's map seen only through :meth:`iterate`: :func:`map_lyapunov` then runs its per-interval Python loop."""

    def __init__(self, inner: StroboscopicMap) -> None:
        self.inner, self.n_states, self.step_time = inner, inner.n_states, inner.step_time

    def iterate(self, y, t=0.0, *, steps=1, V=None):
        return self.inner.iterate(y, t, steps=steps, V=V)
