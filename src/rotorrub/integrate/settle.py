"""Transients that end when the stroboscopic map has settled.

A sweep spends most of its time discarding transients. A fixed count is
either wasteful (a period-1 orbit reached after 40 revolutions) or too short.
:class:`Settle` makes the transient stop as soon as the Poincare samples sit
on a period-n orbit, up to the transient count given to the integrator,
which then acts as the maximum.

The criterion (checked after every transient period, in the compiled loop
of :mod:`.driver`, by :func:`settled_order`): with ``P_k`` the state at the
k-th period boundary, the transient has settled on period ``n`` (the
smallest ``n <= max_order`` that passes) at boundary ``k`` when, for the
``w = max(2 n, 8)`` latest boundaries ``j = k - w + 1 ... k``,

    max_i |P_j,i - P_{j-n},i|  <=  tol * S,

where ``S`` is the largest ``|P_j,i|`` over the ``w + n`` samples involved
(all states, dimensionless: lengths / h, velocities d/dtau), i.e. the
tolerance is relative to the attractor's size. ``k >= min_transient`` is
also required. Every sample of the last ``w`` is compared with its
``n``-th predecessor, so ``w / n >= 2`` full cycles repeat within ``tol``.

What it does not promise: for an orbit contracting slowly, with Floquet
multiplier modulus ``rho`` close to 1, the remaining distance to the orbit
can be up to ``tol * S * rho / (1 - rho)``. Quasi-periodic and chaotic
motion never settle (their samples do not repeat) and run the full length.
The tolerance should stay above the integrator's noise floor (about
``10 * rtol`` for the adaptive methods), or nothing settles.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .._jit import jit


@dataclass(frozen=True)
class Settle:
    """Stop the transient once the Poincare samples repeat with period <= ``max_order``.

    ``tol`` is relative to the attractor's size (see the module docstring);
    ``min_transient`` revolutions are always discarded.
    """

    tol: float = 1e-6
    max_order: int = 16
    min_transient: int = 0

    def __post_init__(self) -> None:
        if not (0.0 < self.tol < 1.0) or not math.isfinite(self.tol):
            raise ValueError(f"settle tolerance must lie in (0, 1), got {self.tol!r}")
        if int(self.max_order) < 1:
            raise ValueError(f"settle max_order must be >= 1, got {self.max_order!r}")
        if int(self.min_transient) < 0:
            raise ValueError(f"settle min_transient must be >= 0, got {self.min_transient!r}")


@jit
def history_length(max_order: int) -> int:
    """Samples kept by the loop: enough for ``w + n`` at ``n = max_order``."""
    return max(3 * max_order, max_order + 8) + 1


@jit
def window(order):
    return max(2 * order, 8)


@jit
def settled_order(hist, count, max_order, tol):
    """Smallest period ``n <= max_order`` on which the last samples repeat, or 0.

    ``hist`` is a ring buffer of the boundary states: sample ``j`` (1-based)
    is row ``(j - 1) % len(hist)``; ``count`` samples have been stored.
    """
    size = hist.shape[0]
    n_states = hist.shape[1]
    for order in range(1, max_order + 1):
        w = window(order)
        if count < w + order or w + order > size:
            continue
        scale = 0.0
        for j in range(count - w - order + 1, count + 1):
            row = (j - 1) % size
            for i in range(n_states):
                scale = max(scale, abs(hist[row, i]))
        limit = tol * scale
        ok = True
        for j in range(count - w + 1, count + 1):
            row = (j - 1) % size
            back = (j - 1 - order) % size
            for i in range(n_states):
                if not abs(hist[row, i] - hist[back, i]) <= limit:
                    ok = False
                    break
            if not ok:
                break
        if ok:
            return order
    return 0
