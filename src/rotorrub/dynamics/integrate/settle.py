"""Transients that end when the stroboscopic map has settled.

A sweep spends most of its time discarding transients. A fixed count is
either wasteful (a period-1 orbit reached after 40 revolutions) or too short.
:class:`Settle` makes the transient stop as soon as the Poincare samples sit
on a period-n orbit, up to the transient count given to the integrator,
which then acts as the maximum.

The criterion (checked after every transient period, in the compiled loop
of :mod:`.driver`, by :func:`settled_period_n`): with ``P_k`` the state at the
k-th period boundary, the transient has settled on period ``n`` (the
smallest ``n <= max_order`` that passes) at boundary ``k`` when, for the
``w = max(2 n, 8)`` latest boundaries ``j = k - w + 1 ... k``,

    max_i |P_j,i - P_{j-n},i|  <=  tol * S,

where ``S`` is the largest ``|P_j,i|`` over the ``w + n`` samples involved
(all states, dimensionless: lengths / h, velocities d/dtau), i.e. the
tolerance is relative to the attractor's size. ``k >= min_transient`` is
also required. Every sample of the last ``w`` is compared with its
``n``-th predecessor, so ``w / n >= 2`` full cycles repeat within ``tol``.
And every shorter period ``m < n`` must be clearly absent, its mismatch
above ``100 tol``: otherwise the samples are still converging to the shorter
period (a decaying spiral can pass the lag-2 test before the lag-1 test),
and the loop waits. Near a period-doubling, where the two points of a
period-2 orbit lie within ``100 tol S`` of each other, nothing is claimed
and the transient runs its full length.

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
    """Stop the transient once the Poincare samples repeat with period n <= ``max_order``.

    ``tol`` is relative to the attractor's size (see the module docstring);
    ``min_transient`` revolutions are always discarded. ``max_order`` is the
    largest period n (its name is kept: sweep stores record the settings).
    """

    tol: float = 1e-6
    max_order: int = 16
    min_transient: int = 0

    def __post_init__(self) -> None:
        if not (1e-15 <= self.tol < 1.0) or not math.isfinite(self.tol):
            raise ValueError(f"settle tolerance must lie in [1e-15, 1) (below it no integrator's noise settles), got {self.tol!r}")
        if int(self.max_order) < 1:
            raise ValueError(f"settle max_order must be >= 1, got {self.max_order!r}")
        if int(self.min_transient) < 0:
            raise ValueError(f"settle min_transient must be >= 0, got {self.min_transient!r}")


AMBIGUITY = 100.0  # a shorter period within this factor of the tolerance blocks a longer one


@jit
def history_length(max_period_n: int) -> int:
    """Samples kept by the loop: enough for ``w + n`` at ``n = max_period_n``."""
    return max(3 * max_period_n, max_period_n + 8) + 1


@jit
def window(period_n):
    return max(2 * period_n, 8)


@jit
def lag_mismatch(hist, count, period_n):
    """max_i |P_j,i - P_{j-period_n},i| / S over the window of ``period_n`` (inf if too few samples)."""
    size = hist.shape[0]
    n_states = hist.shape[1]
    w = window(period_n)
    if count < w + period_n or w + period_n > size:
        return math.inf
    scale = 0.0
    for j in range(count - w - period_n + 1, count + 1):
        row = (j - 1) % size
        for i in range(n_states):
            scale = max(scale, abs(hist[row, i]))
    worst = 0.0
    for j in range(count - w + 1, count + 1):
        row = (j - 1) % size
        back = (j - 1 - period_n) % size
        for i in range(n_states):
            diff = abs(hist[row, i] - hist[back, i])
            if not diff <= worst:  # also catches NaN
                worst = diff if diff == diff else math.inf
    if worst == 0.0:
        return 0.0
    return worst / scale if scale > 0.0 else math.inf


@jit
def settled_period_n(hist, count, max_period_n, tol):
    """Smallest period ``n <= max_period_n`` on which the last samples repeat, or 0.

    ``hist`` is a ring buffer of the boundary states: sample ``j`` (1-based)
    is row ``(j - 1) % len(hist)``; ``count`` samples have been stored.
    A period ``n`` is only claimed while every shorter period ``m < n`` is
    clearly absent (mismatch > ``AMBIGUITY * tol``): a decaying spiral can
    pass the lag-2 test a few periods before the lag-1 test it is really
    converging to, and then the answer is "not yet", not "period 2".
    """
    for period_n in range(1, max_period_n + 1):
        r = lag_mismatch(hist, count, period_n)
        if r <= tol:
            return period_n
        if r <= AMBIGUITY * tol:
            return 0
    return 0
