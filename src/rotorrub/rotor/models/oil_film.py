"""Nonlinear short-bearing oil film: Capone's closed form, with its exact gradient.

All quantities here are dimensionless in the *bearing clearance* ``c``:
``x = x2 / c``, ``y = y2 / c`` and ``xd = dx/dtau``, ``yd = dy/dtau`` with
``tau = Omega t``. The dimensional force is

    (px, py) = mu * Omega * R * L * (R/c)**2 * (L/(2R))**2 * (fx, fy)      [N]

(docs/model.md section 4). The formula is the paper's eqs (3)-(4) with its
transcription errors corrected; the film angle ``a`` is evaluated through its
robust equivalent ``a = atan2(v, u) - pi`` with ``u = x - 2 yd`` and
``v = y + 2 xd``, so that ``cos a = -u/rho`` and ``sin a = -v/rho``
(``rho = hypot(u, v)``) and no trigonometric call is needed for it.

The force is continuous everywhere inside the bearing and vanishes with
``rho``. Where ``rho = 0`` the film angle is 0/0:

* at the bearing centre at rest (``x = y = xd = yd = 0``, the default initial
  state) the force is differentiable and its Jacobian is the limit
  ``fx = -pi (y + 2 xd)``, ``fy = pi (x - 2 yd)``, which is what
  :func:`film_force_jac` returns there;
* away from the centre ``rho = 0`` (pure half-frequency whirl) is a set of
  measure zero where the force is only Lipschitz; the Jacobian returned there
  is the one-sided limit along ``v = 0, u -> 0+``.

Both functions return NaN when ``x**2 + y**2 >= 1`` (the journal touches the
bearing): callers treat that as a bearing failure, never as a value.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import jit
from .trig import atan_ratio

HALF_PI = 0.5 * math.pi


@jit(inline="always")
def film_force(x: float, y: float, xd: float, yd: float) -> tuple[float, float]:
    """Dimensionless Capone short-bearing force ``(fx, fy)`` (see module docs).

    The closed form rearranged so that its critical path is short: with
    ``N = x v - y u``, ``M = x u + y v`` (so ``a_ = N / rho``, ``b_ = -M / rho``),
    ``S = rho sqrt(d)`` and ``E = rho^2 - M^2 = S^2 + N^2`` (Lagrange's
    identity; > 0),

        fx = rho/d (2 u M / E - 6 x / d) - (pi/2 + atan(N/S)) 2/(d sqrt d) (3 x N / d + v)
        fy = rho/d (2 v M / E - 6 y / d) - (pi/2 + atan(N/S)) 2/(d sqrt d) (3 y N / d - u)

    which is :func:`film_force_and_jac`'s expression (``pref (3 x V - sa G -
    2 ca s)``...) multiplied out. Everything but the angle term is computed
    while the atan runs, and the atan's argument needs no division of its own.
    """
    d = 1.0 - x * x - y * y
    if d <= 0.0:
        return math.nan, math.nan
    u = x - 2.0 * yd
    v = y + 2.0 * xd
    rho2 = u * u + v * v
    if rho2 == 0.0:
        return 0.0, 0.0
    rho = math.sqrt(rho2)
    sd = math.sqrt(d)
    n_ = x * v - y * u
    m_ = x * u + y * v
    at = HALF_PI + atan_ratio(n_, rho * sd)
    inv_d = 1.0 / d
    q = 2.0 * m_ / (rho2 * d + n_ * n_)
    r = rho * inv_d
    c = 2.0 * inv_d / sd
    nd = 3.0 * n_ * inv_d
    fx = r * (u * q - 6.0 * x * inv_d) - at * (c * (x * nd + v))
    fy = r * (v * q - 6.0 * y * inv_d) - at * (c * (y * nd - u))
    return fx, fy


@jit(inline="always")
def film_primal(x: float, y: float, xd: float, yd: float) -> tuple[float, ...]:
    """The intermediates of :func:`film_force`'s expression that its directional derivatives reuse.

    A tuple ``(ok, x, y, u, v, rho2, rho, d, sd, n_, m_, at, inv_d, q, r, c, nd, den)``;
    ``ok`` is 1.0 where :func:`film_force_jvp_at` applies (inside the bearing
    and ``rho > 0``), 0.0 at ``rho = 0`` (:func:`film_force_and_jac`'s limits
    apply) and NaN outside the bearing. Same operations in the same order as
    :func:`film_force`, so the force it implies is that function's to the bit.
    """
    d = 1.0 - x * x - y * y
    u = x - 2.0 * yd
    v = y + 2.0 * xd
    rho2 = u * u + v * v
    if not d > 0.0:
        return math.nan, x, y, u, v, rho2, 0.0, d, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    if rho2 == 0.0:
        return 0.0, x, y, u, v, rho2, 0.0, d, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    rho = math.sqrt(rho2)
    sd = math.sqrt(d)
    n_ = x * v - y * u
    m_ = x * u + y * v
    at = HALF_PI + atan_ratio(n_, rho * sd)
    inv_d = 1.0 / d
    den = rho2 * d + n_ * n_
    q = 2.0 * m_ / den
    r = rho * inv_d
    c = 2.0 * inv_d / sd
    nd = 3.0 * n_ * inv_d
    return 1.0, x, y, u, v, rho2, rho, d, sd, n_, m_, at, inv_d, q, r, c, nd, den


@jit(inline="always")
def film_force_jvp_at(pr: tuple[float, ...], dx: float, dy: float, dxd: float, dyd: float) -> tuple[float, float]:
    """Directional derivative ``(dfx, dfy)`` of the film force along ``(dx, dy, dxd, dyd)``, from :func:`film_primal`'s ``pr``.

    Forward-mode differentiation of :func:`film_force`'s expression written
    out (each line the derivative of the primal line of the same name), so
    it is exact to rounding: no step, no truncation error. Linear in the
    direction. Valid only where ``pr[0] == 1.0`` (inside, ``rho > 0``); see
    :func:`film_force_jvp` for the rest.
    """
    _, x, y, u, v, rho2, rho, d, sd, n_, m_, at, inv_d, q, r, c, nd, den = pr
    du = dx - 2.0 * dyd
    dv = dy + 2.0 * dxd
    dd = -2.0 * (x * dx + y * dy)
    half_drho2 = u * du + v * dv
    drho = half_drho2 / rho
    dsd = 0.5 * dd / sd
    dn = dx * v + x * dv - dy * u - y * du
    dm = dx * u + x * du + dy * v + y * dv
    # at = pi/2 + atan(n / s), s = rho sd, and s^2 + n^2 = den
    dat = (dn * (rho * sd) - n_ * (drho * sd + rho * dsd)) / den
    dinv_d = -dd * inv_d * inv_d
    dden = 2.0 * half_drho2 * d + rho2 * dd + 2.0 * n_ * dn
    dq = (2.0 * dm - q * dden) / den
    dr = drho * inv_d + rho * dinv_d
    dc = (2.0 * dinv_d - c * dsd) / sd
    dnd = 3.0 * (dn * inv_d + n_ * dinv_d)
    ax = u * q - 6.0 * x * inv_d
    bx = x * nd + v
    ay = v * q - 6.0 * y * inv_d
    by = y * nd - u
    dax = du * q + u * dq - 6.0 * (dx * inv_d + x * dinv_d)
    dbx = dx * nd + x * dnd + dv
    day = dv * q + v * dq - 6.0 * (dy * inv_d + y * dinv_d)
    dby = dy * nd + y * dnd - du
    dfx = dr * ax + r * dax - dat * (c * bx) - at * (dc * bx + c * dbx)
    dfy = dr * ay + r * day - dat * (c * by) - at * (dc * by + c * dby)
    return dfx, dfy


@jit(inline="always")
def film_force_jvp(x: float, y: float, xd: float, yd: float, dx: float, dy: float, dxd: float,
                   dyd: float) -> tuple[float, float]:
    """``J (dx, dy, dxd, dyd)``: the film force's Jacobian times a direction, without forming ``J``.

    Exact (forward mode, :func:`film_force_jvp_at`) where ``rho > 0``; at
    ``rho = 0`` the product of :func:`film_force_and_jac`'s limit Jacobian
    (the differentiable limit at the centre at rest, the one-sided one
    elsewhere, see the module docs); NaN outside the bearing. About a third
    of the full Jacobian's cost: one direction instead of four.
    """
    pr = film_primal(x, y, xd, yd)
    if pr[0] == 1.0:
        return film_force_jvp_at(pr, dx, dy, dxd, dyd)
    return film_force_jvp_limit(x, y, xd, yd, dx, dy, dxd, dyd)


@jit
def film_force_jvp_limit(x: float, y: float, xd: float, yd: float, dx: float, dy: float, dxd: float,
                         dyd: float) -> tuple[float, float]:
    """``J v`` with :func:`film_force_and_jac`'s Jacobian: where ``rho = 0`` (its limits) or outside (NaN).

    Inputs and output dimensionless as :func:`film_force`'s (clearance units, d/dtau).
    """
    _, _, J = film_force_and_jac(x, y, xd, yd)
    return (J[0] * dx + J[1] * dy + J[2] * dxd + J[3] * dyd,
            J[4] * dx + J[5] * dy + J[6] * dxd + J[7] * dyd)


@jit(inline="always")
def _directional(c, dx, dy, dxd, dyd):
    """Derivative of (fx, fy) along the input direction (dx, dy, dxd, dyd); a leading "d" marks it.

    ``c`` holds the primal intermediates of :func:`film_force_and_jac`."""
    x, y, u, v, rho, d, ca, sa, sd, a_, b_, w, at, g_, num, v_, one_b2, s_, pref, kx, ky = c
    du = dx - 2.0 * dyd
    dv = dy + 2.0 * dxd
    dd = -2.0 * (x * dx + y * dy)
    drho = (u * du + v * dv) / rho
    dca = -(du * rho - u * drho) / (rho * rho)
    dsa = -(dv * rho - v * drho) / (rho * rho)
    dsd = dd / (2.0 * sd)
    da = ca * dy + y * dca - sa * dx - x * dsa
    db = ca * dx + x * dca + sa * dy + y * dsa
    dw = (da * sd - a_ * dsd) / d
    dg = -2.0 * dsd / d * at + (2.0 / sd) * dw / (1.0 + w * w)
    dV = ((da * g_ + a_ * dg) * d - num * dd) / (d * d)
    ds = db * (1.0 + b_ * b_) / (one_b2 * one_b2)
    dpref = -(drho * d - rho * dd) / (d * d)
    dkx = 3.0 * v_ * dx + 3.0 * x * dV - g_ * dsa - sa * dg - 2.0 * s_ * dca - 2.0 * ca * ds
    dky = 3.0 * v_ * dy + 3.0 * y * dV + g_ * dca + ca * dg - 2.0 * s_ * dsa - 2.0 * sa * ds
    return dpref * kx + pref * dkx, dpref * ky + pref * dky


@jit
def film_force_and_jac(x: float, y: float, xd: float, yd: float):
    """``(fx, fy, J)`` with the 2x4 Jacobian as a flat tuple ``J = (dfx/dx, dfx/dy, dfx/dxd, dfx/dyd, dfy/dx, ...)``.

    Forward-mode differentiation of the same expression as :func:`film_force`,
    one input direction at a time, in scalar code (no allocation), so the
    force and its Jacobian agree to rounding. NaN everywhere for x^2 + y^2 >= 1.
    """
    nan = math.nan
    d = 1.0 - x * x - y * y
    if d <= 0.0:
        return nan, nan, (nan, nan, nan, nan, nan, nan, nan, nan)
    u = x - 2.0 * yd
    v = y + 2.0 * xd
    rho = math.sqrt(u * u + v * v)
    if rho == 0.0:
        if x == 0.0 and y == 0.0:
            # Differentiable limit at the centre at rest: f = pi * (-(y + 2xd), x - 2yd).
            pi = math.pi
            return 0.0, 0.0, (0.0, -pi, -2.0 * pi, 0.0, pi, 0.0, 0.0, -2.0 * pi)
        # One-sided limit along v = 0, u -> 0+ (measure-zero set, see module docs).
        u = 1e-300
        rho = 1e-300
    ca = -u / rho
    sa = -v / rho
    sd = math.sqrt(d)
    a_ = y * ca - x * sa
    b_ = x * ca + y * sa
    w = a_ / sd
    at = HALF_PI + math.atan(w)
    g_ = 2.0 / sd * at
    num = 2.0 + a_ * g_
    v_ = num / d
    one_b2 = 1.0 - b_ * b_
    s_ = b_ / one_b2
    pref = -rho / d
    kx = 3.0 * x * v_ - sa * g_ - 2.0 * ca * s_
    ky = 3.0 * y * v_ + ca * g_ - 2.0 * sa * s_
    c = (x, y, u, v, rho, d, ca, sa, sd, a_, b_, w, at, g_, num, v_, one_b2, s_, pref, kx, ky)
    fx_x, fy_x = _directional(c, 1.0, 0.0, 0.0, 0.0)
    fx_y, fy_y = _directional(c, 0.0, 1.0, 0.0, 0.0)
    fx_xd, fy_xd = _directional(c, 0.0, 0.0, 1.0, 0.0)
    fx_yd, fy_yd = _directional(c, 0.0, 0.0, 0.0, 1.0)
    return pref * kx, pref * ky, (fx_x, fx_y, fx_xd, fx_yd, fy_x, fy_y, fy_xd, fy_yd)


@jit
def film_force_jac(x: float, y: float, xd: float, yd: float, jac: np.ndarray) -> tuple[float, float]:
    """Force ``(fx, fy)`` and its 2x4 Jacobian written into ``jac``.

    ``jac[i, j]`` is the derivative of force component ``i`` (fx, fy) with
    respect to ``(x, y, xd, yd)[j]`` (see :func:`film_force_and_jac`).
    """
    fx, fy, J = film_force_and_jac(x, y, xd, yd)
    for j in range(4):
        jac[0, j] = J[j]
        jac[1, j] = J[4 + j]
    return fx, fy
