"""The rub-impact rotor-disk-bearing system (docs/model.md section 2), compiled.

State (dimensionless, lengths / h, derivatives d/dtau with tau = Omega t)::

    0 x1  1 dx1  2 y1  3 dy1      disk centre
    4 x2  5 dx2  6 y2  7 dy2      journal centre
    8 xs  9 dxs 10 ys 11 dys      stator centre (dynamic stator only)

A state of length 8 is the rigid-stator model (stator fixed at the origin),
12 the stator-dynamics model. With the bearing pinned (``I_PINNED``) the
journal is held at the bearing centre: its slots are ignored and their
derivatives are zero, which turns the disk into the classical Jeffcott rotor.

The right-hand side, its analytic Jacobian, the contact switching function
and the run monitor follow the fixed signatures of :mod:`rotorrub.dynamics.system`.
"""

from __future__ import annotations

import math

from ._jit import FASTMATH_ORDERED, jit
from ..params.nondim import (
    I_C1,
    I_C2,
    I_CS,
    I_EMAX,
    I_FA,
    I_FB,
    I_FILM,
    I_FRIC,
    I_G,
    I_HC,
    I_K1,
    I_K2,
    I_KR1,
    I_KRS,
    I_KS,
    I_PINNED,
)
from ...dynamics.system import EVENTS_SIG, JAC_SIG, JVP_SIG, MONITOR_SIG, RHS_SIG, STATUS_NAMES, STATUS_PHYSICAL_LIMIT
from .oil_film import film_force, film_force_and_jac, film_force_jvp_at, film_force_jvp_limit, film_primal
from .rub import contact_gap, rub_force, rub_force_jac
from .trig import sincos

STATUS_BEARING_FAILURE = STATUS_PHYSICAL_LIMIT  # the rotor's physical limit: the journal reached the bearing wall
BEARING_FAILURE = "bearing-failure"
# The rotor's run statuses by name, as stored in sweep stores (CF flag values).
STATUS_CODES = {**{name: code for code, name in STATUS_NAMES.items() if code != STATUS_PHYSICAL_LIMIT},
                BEARING_FAILURE: STATUS_PHYSICAL_LIMIT}


# Accumulator slots written by `monitor` (all over the recorded window).
ACC_MAX_RADIUS = 0  # max |disk - stator| / h
ACC_MAX_ECC = 1  # max journal eccentricity ratio |journal| / c
ACC_CONTACT_TIME = 2  # tau spent in contact
ACC_TIME = 3  # tau recorded
ACC_MIN_AMPLITUDE = 4  # min |disk| / h (disk orbit radius about the bearing axis)
ACC_MAX_AMPLITUDE = 5  # max |disk| / h
ACC_INIT = (0.0, 0.0, 0.0, 0.0, math.inf, 0.0)


def merge_accumulators(total, part) -> None:
    """Fold the monitor's accumulators of a later stretch of one run into ``total`` (extremes stay extremes, times add)."""
    total[ACC_MAX_RADIUS] = max(total[ACC_MAX_RADIUS], part[ACC_MAX_RADIUS])
    total[ACC_MAX_ECC] = max(total[ACC_MAX_ECC], part[ACC_MAX_ECC])
    total[ACC_MAX_AMPLITUDE] = max(total[ACC_MAX_AMPLITUDE], part[ACC_MAX_AMPLITUDE])
    total[ACC_MIN_AMPLITUDE] = min(total[ACC_MIN_AMPLITUDE], part[ACC_MIN_AMPLITUDE])
    total[ACC_CONTACT_TIME] += part[ACC_CONTACT_TIME]
    total[ACC_TIME] += part[ACC_TIME]


@jit(RHS_SIG, fastmath=FASTMATH_ORDERED)
def rotor_rhs(t, y, p, out):
    x1 = y[0]
    v1 = y[1]
    y1 = y[2]
    w1 = y[3]
    pinned = p[I_PINNED] != 0.0
    if pinned:
        x2 = 0.0
        y2 = 0.0
    else:
        x2 = y[4]
        y2 = y[6]
    dynamic = y.shape[0] == 12
    if dynamic:
        xs = y[8]
        ys = y[10]
    else:
        xs = 0.0
        ys = 0.0
    fxr, fyr = rub_force(x1 - xs, y1 - ys, p[I_FRIC])
    st, ct = sincos(t)
    g = p[I_G]

    out[0] = v1
    out[1] = -p[I_C1] * v1 - p[I_K1] * (x1 - x2) + p[I_KR1] * fxr + p[I_FA] * ct + p[I_FB] * st
    out[2] = w1
    out[3] = -p[I_C1] * w1 - p[I_K1] * (y1 - y2) + p[I_KR1] * fyr + p[I_FA] * st - p[I_FB] * ct - g

    if pinned:
        out[4] = 0.0
        out[5] = 0.0
        out[6] = 0.0
        out[7] = 0.0
    else:
        v2 = y[5]
        w2 = y[7]
        hc = p[I_HC]
        fx, fy = film_force(x2 * hc, y2 * hc, v2 * hc, w2 * hc)
        out[4] = v2
        out[5] = -p[I_C2] * v2 - p[I_K2] * (x2 - x1) + p[I_FILM] * fx
        out[6] = w2
        out[7] = -p[I_C2] * w2 - p[I_K2] * (y2 - y1) + p[I_FILM] * fy - g

    if dynamic:
        out[8] = y[9]
        out[9] = -p[I_CS] * y[9] - p[I_KS] * xs - p[I_KRS] * fxr
        out[10] = y[11]
        out[11] = -p[I_CS] * y[11] - p[I_KS] * ys - p[I_KRS] * fyr - g


@jit(JAC_SIG)
def rotor_jac(t, y, p, J, dfdt):
    n = y.shape[0]
    for i in range(n):
        dfdt[i] = 0.0
        for j in range(n):
            J[i, j] = 0.0
    x1 = y[0]
    y1 = y[2]
    pinned = p[I_PINNED] != 0.0
    dynamic = n == 12
    xs = y[8] if dynamic else 0.0
    ys = y[10] if dynamic else 0.0

    jxx, jxy, jyx, jyy = rub_force_jac(x1 - xs, y1 - ys, p[I_FRIC])
    kr1 = p[I_KR1]
    k1 = p[I_K1]
    c1 = p[I_C1]

    J[0, 1] = 1.0
    J[1, 0] = -k1 + kr1 * jxx
    J[1, 1] = -c1
    J[1, 2] = kr1 * jxy
    J[2, 3] = 1.0
    J[3, 0] = kr1 * jyx
    J[3, 2] = -k1 + kr1 * jyy
    J[3, 3] = -c1
    st, ct = sincos(t)
    dfdt[1] = -p[I_FA] * st + p[I_FB] * ct
    dfdt[3] = p[I_FA] * ct + p[I_FB] * st

    if not pinned:
        J[1, 4] = k1
        J[3, 6] = k1
        hc = p[I_HC]
        _, _, jf = film_force_and_jac(y[4] * hc, y[6] * hc, y[5] * hc, y[7] * hc)
        a = p[I_FILM] * hc
        k2 = p[I_K2]
        c2 = p[I_C2]
        J[4, 5] = 1.0
        J[5, 0] = k2
        J[5, 4] = -k2 + a * jf[0]
        J[5, 5] = -c2 + a * jf[2]
        J[5, 6] = a * jf[1]
        J[5, 7] = a * jf[3]
        J[6, 7] = 1.0
        J[7, 2] = k2
        J[7, 4] = a * jf[4]
        J[7, 5] = a * jf[6]
        J[7, 6] = -k2 + a * jf[5]
        J[7, 7] = -c2 + a * jf[7]

    if dynamic:
        krs = p[I_KRS]
        J[1, 8] = -kr1 * jxx
        J[1, 10] = -kr1 * jxy
        J[3, 8] = -kr1 * jyx
        J[3, 10] = -kr1 * jyy
        J[8, 9] = 1.0
        J[9, 0] = -krs * jxx
        J[9, 2] = -krs * jxy
        J[9, 8] = -p[I_KS] + krs * jxx
        J[9, 9] = -p[I_CS]
        J[9, 10] = krs * jxy
        J[10, 11] = 1.0
        J[11, 0] = -krs * jyx
        J[11, 2] = -krs * jyy
        J[11, 8] = krs * jyx
        J[11, 10] = -p[I_KS] + krs * jyy
        J[11, 11] = -p[I_CS]


@jit(inline="always")
def tangent_parts(y, p):
    """What every Jacobian-vector product at ``y`` shares: the rub force's 2x2 Jacobian and the film's primal.

    ``(jxx, jxy, jyx, jyy, film)``, ``film`` from
    :func:`~.oil_film.film_primal` at the journal's film coordinates (at the
    origin, unused, when the bearing is pinned).
    """
    n = y.shape[0]
    dynamic = n == 12
    xs = y[8] if dynamic else 0.0
    ys = y[10] if dynamic else 0.0
    jxx, jxy, jyx, jyy = rub_force_jac(y[0] - xs, y[2] - ys, p[I_FRIC])
    if p[I_PINNED] != 0.0:
        film = film_primal(0.0, 0.0, 0.0, 0.0)
    else:
        hc = p[I_HC]
        film = film_primal(y[4] * hc, y[6] * hc, y[5] * hc, y[7] * hc)
    return jxx, jxy, jyx, jyy, film


@jit(inline="always")
def film_direction(film, y, p, dx, dy, dxd, dyd):
    """The film force's directional derivative in film coordinates, at the state ``film`` was taken at.

    Exact forward mode where the film angle is defined; the limit
    Jacobian's product at ``rho = 0`` (see :mod:`.oil_film`).
    """
    if p[I_PINNED] != 0.0:
        return 0.0, 0.0  # the journal is held: no film force acts
    if film[0] == 1.0:
        return film_force_jvp_at(film, dx, dy, dxd, dyd)
    hc = p[I_HC]
    return film_force_jvp_limit(y[4] * hc, y[6] * hc, y[5] * hc, y[7] * hc, dx, dy, dxd, dyd)


@jit(inline="always")
def jvp_with(parts, fj, p, v, out, n):
    """``out = J v`` from :func:`tangent_parts`'s ``parts`` and the film's product ``fj = (dfx, dfy)`` along the journal's part of ``v``.

    The rows of :func:`rotor_jac` multiplied out by hand: the Jacobian is
    sparse (about 30 of its 64 or 144 entries are nonzero), so this is
    about a third of a dense product. ``fj`` is in film coordinates (the
    derivative along ``(v4, v6, v5, v7)``), scaled here by ``film * hc``.
    """
    jxx, jxy, jyx, jyy, _ = parts
    pinned = p[I_PINNED] != 0.0
    dynamic = n == 12
    kr1 = p[I_KR1]
    k1 = p[I_K1]
    c1 = p[I_C1]
    dxr = v[0] - (v[8] if dynamic else 0.0)
    dyr = v[2] - (v[10] if dynamic else 0.0)
    x2 = 0.0 if pinned else v[4]
    y2 = 0.0 if pinned else v[6]
    out[0] = v[1]
    out[1] = -c1 * v[1] - k1 * (v[0] - x2) + kr1 * (jxx * dxr + jxy * dyr)
    out[2] = v[3]
    out[3] = -c1 * v[3] - k1 * (v[2] - y2) + kr1 * (jyx * dxr + jyy * dyr)
    if pinned:
        out[4] = 0.0
        out[5] = 0.0
        out[6] = 0.0
        out[7] = 0.0
    else:
        a = p[I_FILM] * p[I_HC]
        k2 = p[I_K2]
        c2 = p[I_C2]
        out[4] = v[5]
        out[5] = -c2 * v[5] - k2 * (v[4] - v[0]) + a * fj[0]
        out[6] = v[7]
        out[7] = -c2 * v[7] - k2 * (v[6] - v[2]) + a * fj[1]
    if dynamic:
        krs = p[I_KRS]
        ks = p[I_KS]
        cs = p[I_CS]
        out[8] = v[9]
        out[9] = -cs * v[9] - ks * v[8] - krs * (jxx * dxr + jxy * dyr)
        out[10] = v[11]
        out[11] = -cs * v[11] - ks * v[10] - krs * (jyx * dxr + jyy * dyr)


@jit(JVP_SIG)
def rotor_jvp(t, y, p, v, out):
    """``out = J(t, y) v``, exact, without forming ``J`` (the film force's forward-mode directional derivative)."""
    parts = tangent_parts(y, p)
    fj = film_direction(parts[4], y, p, v[4], v[6], v[5], v[7])
    jvp_with(parts, fj, p, v, out, y.shape[0])


N_EVENTS = 1
EVENT_CONTACT = 0  # g[0]: the disk-stator gap (positive in contact), a kink of the rub force


@jit(EVENTS_SIG)
def rotor_events(t, y, p, g):
    if y.shape[0] == 12:
        g[EVENT_CONTACT] = contact_gap(y[0] - y[8], y[2] - y[10])
    else:
        g[EVENT_CONTACT] = contact_gap(y[0], y[2])


# Cubic Hermite weights (h00, h10, h01, h11) at theta = 1/4, 1/2, 3/4 of a step.
_HERMITE_QUARTERS = (
    (0.84375, 0.140625, 0.15625, -0.046875),
    (0.5, 0.125, 0.5, -0.125),
    (0.15625, 0.046875, 0.84375, -0.140625),
)


@jit(inline="always")
def _parabola_peak(a, b, c):
    """Extreme value of the parabola through (-1, a), (0, b), (1, c), its vertex kept within [-1, 1]."""
    den = a - 2.0 * b + c
    if den == 0.0:
        return b
    d = min(1.0, max(-1.0, 0.5 * (a - c) / den))
    return b - 0.25 * (a - c) * d


@jit(inline="always")
def step_extremes(x0, y0, u0, w0, x1, y1, u1, w1, dt):
    """Smallest and largest ``x^2 + y^2`` over one step, on the cubic Hermite interpolant.

    ``(x, y)`` is a position with derivatives ``(u, w)`` (d/dtau) at both ends
    of a step of length ``dt``. The square radius is sampled at the ends and
    the quarter points, and an interior extreme is refined by the parabola
    through it and its neighbours. Step ends alone miss the extremes of an
    orbit by ``1 - cos(pi / steps per revolution)``: 8 % with the eight
    steps a revolution that DOP853 takes on a smooth orbit; this is within
    1e-4 of the interpolant's extremes there.
    """
    s0 = x0 * x0 + y0 * y0
    s4 = x1 * x1 + y1 * y1
    ax, bx, cx, dx = x0, dt * u0, x1, dt * u1
    ay, by, cy, dy = y0, dt * w0, y1, dt * w1
    h = _HERMITE_QUARTERS
    q1x = h[0][0] * ax + h[0][1] * bx + h[0][2] * cx + h[0][3] * dx
    q1y = h[0][0] * ay + h[0][1] * by + h[0][2] * cy + h[0][3] * dy
    q2x = h[1][0] * ax + h[1][1] * bx + h[1][2] * cx + h[1][3] * dx
    q2y = h[1][0] * ay + h[1][1] * by + h[1][2] * cy + h[1][3] * dy
    q3x = h[2][0] * ax + h[2][1] * bx + h[2][2] * cx + h[2][3] * dx
    q3y = h[2][0] * ay + h[2][1] * by + h[2][2] * cy + h[2][3] * dy
    s1 = q1x * q1x + q1y * q1y
    s2 = q2x * q2x + q2y * q2y
    s3 = q3x * q3x + q3y * q3y
    lo = min(s0, s4)
    hi = max(s0, s4)
    if s1 <= s0 and s1 <= s2:
        lo = min(lo, _parabola_peak(s0, s1, s2))
    if s2 <= s1 and s2 <= s3:
        lo = min(lo, _parabola_peak(s1, s2, s3))
    if s3 <= s2 and s3 <= s4:
        lo = min(lo, _parabola_peak(s2, s3, s4))
    if s1 >= s0 and s1 >= s2:
        hi = max(hi, _parabola_peak(s0, s1, s2))
    if s2 >= s1 and s2 >= s3:
        hi = max(hi, _parabola_peak(s1, s2, s3))
    if s3 >= s2 and s3 >= s4:
        hi = max(hi, _parabola_peak(s2, s3, s4))
    return max(lo, 0.0), hi


@jit(MONITOR_SIG)
def rotor_monitor(t, dt, y_old, y_new, p, acc, record):
    hc = p[I_HC]
    pinned = p[I_PINNED] != 0.0
    if not pinned:
        ecc2_end = hc * hc * (y_new[4] * y_new[4] + y_new[6] * y_new[6])
        if ecc2_end >= p[I_EMAX] * p[I_EMAX]:
            return STATUS_BEARING_FAILURE
    if not record:
        return 0
    # Extremes over the whole step (not only its ends), see step_extremes.
    dynamic = y_new.shape[0] == 12
    if dynamic:
        _, r2 = step_extremes(y_old[0] - y_old[8], y_old[2] - y_old[10], y_old[1] - y_old[9], y_old[3] - y_old[11],
                              y_new[0] - y_new[8], y_new[2] - y_new[10], y_new[1] - y_new[9], y_new[3] - y_new[11], dt)
    a2_lo, a2_hi = step_extremes(y_old[0], y_old[2], y_old[1], y_old[3], y_new[0], y_new[2], y_new[1], y_new[3], dt)
    if not dynamic:
        r2 = a2_hi
    if r2 > acc[ACC_MAX_RADIUS] * acc[ACC_MAX_RADIUS]:
        acc[ACC_MAX_RADIUS] = math.sqrt(r2)
    if a2_lo < acc[ACC_MIN_AMPLITUDE] * acc[ACC_MIN_AMPLITUDE]:
        acc[ACC_MIN_AMPLITUDE] = math.sqrt(a2_lo)
    if a2_hi > acc[ACC_MAX_AMPLITUDE] * acc[ACC_MAX_AMPLITUDE]:
        acc[ACC_MAX_AMPLITUDE] = math.sqrt(a2_hi)
    if not pinned:
        _, e2 = step_extremes(y_old[4], y_old[6], y_old[5], y_old[7], y_new[4], y_new[6], y_new[5], y_new[7], dt)
        ecc = hc * math.sqrt(e2)
        if ecc > acc[ACC_MAX_ECC]:
            acc[ACC_MAX_ECC] = ecc
    # Steps end on the contact surface, so each step lies wholly on one side
    # of it and the gap at one end is ~0: the sum of both ends tells which.
    ox = y_old[0] - (y_old[8] if dynamic else 0.0)
    oy = y_old[2] - (y_old[10] if dynamic else 0.0)
    dx = y_new[0] - (y_new[8] if dynamic else 0.0)
    dy = y_new[2] - (y_new[10] if dynamic else 0.0)
    if contact_gap(dx, dy) + contact_gap(ox, oy) > 0.0:
        acc[ACC_CONTACT_TIME] += dt
    acc[ACC_TIME] += dt
    return 0
