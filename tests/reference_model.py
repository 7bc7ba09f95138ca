"""Independent plain-Python reference of the rotor equations (docs/model.md sections 2-5).

Written from docs/model.md alone, *not* from ``rotorrub``'s source, so that tests
can compare the compiled model against it. The route is deliberately
different from the package's: the dimensionless state is turned back into SI
units, the SI equations of motion of docs/model.md section 2 are evaluated as
printed (forces in newtons, accelerations in m/s^2), and the accelerations are
scaled back to the dimensionless time ``tau = W t`` and lengths ``/ h``.
The package instead works with a precomputed dimensionless coefficient vector.

The film angle uses the paper's own form (docs/model.md section 4)::

    a = atan(v/u) - (pi/2) sign(v/u) - (pi/2) sign(v),   u = x - 2y',  v = y + 2x'

where it is well defined (u != 0 and v != 0). On the axes it is replaced by
``atan2(v, u) - pi``, which equals the paper's form modulo 2 pi in each open
quadrant (checked case by case: u>0,v>0: atan(q) - pi; u<0,v>0: atan(q);
u<0,v<0: atan(q) = atan2 - pi + 2 pi; u>0,v<0: atan(q) + pi = atan2 - pi + 2 pi)
and is the continuous extension onto the axes.

Importable from tests via ``sys.path`` insertion of the tests directory::

    sys.path.insert(0, str(Path(__file__).parent))
    from reference_model import reference_rhs

The only object used from ``rotorrub`` is the ``Params`` record (plain
attributes ``m1, m2, c1, c2, k, ks1, r0, beta, em, h, g, f, ms, cs, ks, mu,
R, L, c, stator, bearing``). A ``bearing == "rigid"`` journal is held at the
bearing centre (its four states are ignored and their derivatives are zero),
which is the package's documented meaning of a pinned bearing.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["capone_force", "film_scale_si", "reference_rhs", "rub_force_si"]


def _sign(q: float) -> float:
    return 1.0 if q > 0.0 else (-1.0 if q < 0.0 else 0.0)


def capone_force(x: float, y: float, xd: float, yd: float) -> tuple[float, float]:
    """Dimensionless Capone short-bearing force (docs/model.md section 4).

    ``x, y`` journal position over the bearing clearance ``c``; ``xd, yd``
    their derivatives with respect to ``tau``. NaN when ``x^2 + y^2 >= 1``.
    """
    x, y, xd, yd = float(x), float(y), float(xd), float(yd)
    d = 1.0 - x * x - y * y
    if not d > 0.0:
        return math.nan, math.nan
    u = x - 2.0 * yd
    v = y + 2.0 * xd
    rho = math.sqrt(u * u + v * v)
    if rho == 0.0:
        return 0.0, 0.0  # the prefactor sqrt(u^2 + v^2) vanishes
    if u != 0.0 and v != 0.0:
        q = v / u
        a = math.atan(q) - 0.5 * math.pi * _sign(q) - 0.5 * math.pi * _sign(v)
    else:
        a = math.atan2(v, u) - math.pi
    ca, sa = math.cos(a), math.sin(a)
    sd = math.sqrt(d)
    G = 2.0 / sd * (0.5 * math.pi + math.atan((y * ca - x * sa) / sd))
    V = (2.0 + (y * ca - x * sa) * G) / d
    b = x * ca + y * sa
    S = b / (1.0 - b * b)
    pre = -rho / d
    fx = pre * (3.0 * x * V - sa * G - 2.0 * ca * S)
    fy = pre * (3.0 * y * V + ca * G - 2.0 * sa * S)
    return fx, fy


def rub_force_si(dx: float, dy: float, h: float, ks1: float, f: float) -> tuple[float, float]:
    """``D * (Fx, Fy)`` in newtons on the disk (docs/model.md section 3); ``dx, dy`` in metres."""
    r = math.hypot(dx, dy)
    if r <= h:
        return 0.0, 0.0
    pen = 1.0 - h / r
    return -ks1 * pen * (dx - f * dy), -ks1 * pen * (f * dx + dy)


def film_scale_si(params) -> float:
    """``mu R L (R/c)^2 (L/(2R))^2`` [N s/m] (docs/model.md section 4)."""
    p = params
    return p.mu * p.R * p.L * (p.R / p.c) ** 2 * (p.L / (2.0 * p.R)) ** 2


def reference_rhs(tau: float, y, params, speed: float) -> np.ndarray:
    """d(state)/d(tau) of the dimensionless rotor, 8 or 12 states.

    State (lengths / h, velocities d/dtau): x1, dx1, y1, dy1, x2, dx2, y2,
    dy2 [, xs, dxs, ys, dys]. ``params`` is a rotorrub ``Params``; ``speed``
    is Omega in rad/s.
    """
    p = params
    W = float(speed)
    h = p.h
    y = [float(v) for v in np.asarray(y, dtype=float).ravel()]
    n = 12 if p.stator == "dynamic" else 8
    if len(y) != n:
        raise ValueError(f"{p.stator} stator needs {n} states, got {len(y)}")
    t = tau / W

    # Back to SI: position [m] = h * X, velocity [m/s] = W * h * dX/dtau.
    x1, vx1, y1, vy1 = h * y[0], W * h * y[1], h * y[2], W * h * y[3]
    pinned = p.bearing == "rigid"
    if pinned:
        x2 = vx2 = y2 = vy2 = 0.0
    else:
        x2, vx2, y2, vy2 = h * y[4], W * h * y[5], h * y[6], W * h * y[7]
    if n == 12:
        xs, vxs, ys, vys = h * y[8], W * h * y[9], h * y[10], W * h * y[11]
    else:
        xs = vxs = ys = vys = 0.0

    DFx, DFy = rub_force_si(x1 - xs, y1 - ys, h, p.ks1, p.f)

    # Disk (docs/model.md section 2, rows 1-2).
    ax1 = (-p.c1 * vx1 - p.k * (x1 - x2) + DFx + p.m1 * p.em * W**2 * math.cos(W * t)
           + p.k * p.r0 * math.cos(W * t - p.beta)) / p.m1
    ay1 = (-p.c1 * vy1 - p.k * (y1 - y2) + DFy + p.m1 * p.em * W**2 * math.sin(W * t)
           + p.k * p.r0 * math.sin(W * t - p.beta) - p.m1 * p.g) / p.m1

    # Journal (rows 3-4) with the Capone film in clearance units, d/dtau velocities.
    if pinned:
        ax2 = ay2 = 0.0
    else:
        fx, fy = capone_force(x2 / p.c, y2 / p.c, vx2 / (W * p.c), vy2 / (W * p.c))
        px, py = film_scale_si(p) * W * fx, film_scale_si(p) * W * fy
        ax2 = (-p.c2 * vx2 - 0.5 * p.k * (x2 - x1) + px) / p.m2
        ay2 = (-p.c2 * vy2 - 0.5 * p.k * (y2 - y1) + py - p.m2 * p.g) / p.m2

    # Back to dimensionless: d^2X/dtau^2 = a / (W^2 h).
    s = 1.0 / (W * W * h)
    out = np.zeros(n)
    out[0], out[1], out[2], out[3] = y[1], ax1 * s, y[3], ay1 * s
    if not pinned:
        out[4], out[5], out[6], out[7] = y[5], ax2 * s, y[7], ay2 * s

    if n == 12:
        # Stator (rows 5-6): reaction of the rub force, own weight on its spring.
        axs = (-p.cs * vxs - p.ks * xs - DFx) / p.ms
        ays = (-p.cs * vys - p.ks * ys - DFy - p.ms * p.g) / p.ms
        out[8], out[9], out[10], out[11] = y[9], axs * s, y[11], ays * s
    return out


def closed_form(p, W, tau):
    """(X, dX/dtau, Y, dY/dtau) of the steady Jeffcott orbit, lengths / h, at tau = W t."""
    A = (p.m1 * p.em * W**2 + p.k * p.r0 * np.exp(-1j * p.beta)) / (p.k - p.m1 * W**2 + 1j * p.c1 * W)
    zs = -1j * p.m1 * p.g / p.k
    e = np.exp(1j * np.asarray(tau))
    z = (A * e + zs) / p.h
    dz = 1j * A * e / p.h
    return np.stack([z.real, dz.real, z.imag, dz.imag], axis=-1), abs(A) / p.h, abs(zs) / p.h
