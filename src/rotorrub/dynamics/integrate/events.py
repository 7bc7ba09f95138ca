"""The event list of a run: the system's switching functions, then the output's planes.

Event ``k < n_sys`` is ``g[k]`` of the system's ``events(t, y, p, g)``;
event ``n_sys + j`` is the plane ``planes[j, :n] . y - planes[j, n]``.
The loop (:mod:`.driver`) evaluates them all at each step's end and finds
the zeros of those that changed sign on the step's interpolant.
"""

from __future__ import annotations

from .._jit import jit
from .dense import hermite


@jit(inline="always")
def evaluate_events(events, n_sys, planes, t, y, p, g):
    """All events at ``(t, y)`` into ``g`` (length ``n_sys + planes.shape[0]``)."""
    if n_sys > 0:
        events(t, y, p, g)
    n = y.shape[0]
    for j in range(planes.shape[0]):
        s = -planes[j, n]
        for i in range(n):
            s += planes[j, i] * y[i]
        g[n_sys + j] = s


@jit(inline="always")
def event_value(events, n_sys, planes, k, t, y, p, g):
    """Event ``k`` at ``(t, y)`` (``g``: scratch of the list's length)."""
    n = y.shape[0]
    if k >= n_sys:
        j = k - n_sys
        s = -planes[j, n]
        for i in range(n):
            s += planes[j, i] * y[i]
        return s
    events(t, y, p, g)
    return g[k]


@jit
def locate_zero(events, n_sys, planes, k, p, t0, h, y0, f0, y1, f1, g0, g1, work, g):
    """``theta`` in (0, 1) where event ``k`` vanishes on the step's cubic Hermite interpolant.

    ``g0`` and ``g1`` are its values at the step ends, of opposite signs.
    Illinois (modified regula falsi) iteration to |dtheta| < 1e-13: it
    converges superlinearly and never leaves the bracket. ``work`` (n) and
    ``g`` (the list's length) are scratch.
    """
    lo = 0.0
    hi = 1.0
    glo = g0
    ghi = g1
    side = 0
    theta = 0.5
    for _ in range(60):
        theta = (lo * ghi - hi * glo) / (ghi - glo)
        if not (lo < theta < hi):
            theta = 0.5 * (lo + hi)
        hermite(theta, h, y0, f0, y1, f1, work)
        v = event_value(events, n_sys, planes, k, t0 + theta * h, work, p, g)
        if v == 0.0:
            return theta
        if (v > 0.0) == (ghi > 0.0):
            hi = theta
            ghi = v
            if side == 1:
                glo *= 0.5
            side = 1
        else:
            lo = theta
            glo = v
            if side == -1:
                ghi *= 0.5
            side = -1
        if hi - lo < 1e-13:
            break
    return theta


@jit(inline="always")
def hermite_extremes(h, y0, f0, y1, f1, lo, hi):
    """Lower ``lo`` / raise ``hi`` (per component) to the extremes of the step's cubic Hermite interpolant, ends included.

    With ``s`` in [0, 1] the interpolant is ``a + b s + c s^2 + d s^3``; its
    interior extremes are the roots of ``b + 2 c s + 3 d s^2`` in (0, 1).
    """
    for i in range(y0.shape[0]):
        a = y0[i]
        b = h * f0[i]
        dy = y1[i] - a
        c = 3.0 * dy - 2.0 * b - h * f1[i]
        d = -2.0 * dy + b + h * f1[i]
        lo[i] = min(lo[i], a, y1[i])
        hi[i] = max(hi[i], a, y1[i])
        qa = 3.0 * d
        qb = 2.0 * c
        if qa == 0.0:
            if qb != 0.0:
                s = -b / qb
                if 0.0 < s < 1.0:
                    v = a + s * (b + s * c)
                    lo[i] = min(lo[i], v)
                    hi[i] = max(hi[i], v)
            continue
        disc = qb * qb - 4.0 * qa * b
        if disc < 0.0:
            continue
        r = disc ** 0.5
        # The root pair without cancellation (q = -(qb + sign(qb) r) / 2).
        q = -0.5 * (qb + r) if qb >= 0.0 else -0.5 * (qb - r)
        for s in (q / qa, b / q if q != 0.0 else -1.0):
            if 0.0 < s < 1.0:
                v = a + s * (b + s * (c + s * d))
                lo[i] = min(lo[i], v)
                hi[i] = max(hi[i], v)
