"""Fallback plain-Python right-hand side, written from MODEL.md (sections 2-5).

Used by ``benchmarks/integrate.py`` only when ``tests/reference_model.py``
(the project's independent plain-Python reference) is not available. Same
call convention: ``plain_rhs(tau, y, params, speed) -> ndarray``.

Scalar ``math`` only (what a straightforward Python implementation looks
like). The dimensionless coefficients are cached per (params, speed) so the
baseline is not slowed down by recomputing them on every call.
"""

from __future__ import annotations

import math

import numpy as np

_CACHE: dict = {}


def _coeffs(P, W):
    key = (id(P), float(W))
    c = _CACHE.get(key)
    if c is None:
        h = P.h
        bow = P.k * P.r0 / (P.m1 * W * W * h)
        film = P.mu * P.R * P.L * (P.R / P.c) ** 2 * (P.L / (2.0 * P.R)) ** 2
        c = dict(
            c1=P.c1 / (P.m1 * W),
            k1=P.k / (P.m1 * W * W),
            kr1=P.ks1 / (P.m1 * W * W),
            fa=P.em / h + bow * math.cos(P.beta),
            fb=bow * math.sin(P.beta),
            g=P.g / (W * W * h),
            f=P.f,
            c2=P.c2 / (P.m2 * W),
            k2=P.k / (2.0 * P.m2 * W * W),
            film=film / (P.m2 * W * h),
            hc=h / P.c,
            cs=P.cs / (P.ms * W),
            ks=P.ks / (P.ms * W * W),
            krs=P.ks1 / (P.ms * W * W),
        )
        _CACHE[key] = c
    return c


def _film(x, y, xd, yd):
    """Capone short-bearing force, MODEL.md section 4 (a via atan2)."""
    d = 1.0 - x * x - y * y
    if d <= 0.0:
        return math.nan, math.nan
    u = x - 2.0 * yd
    v = y + 2.0 * xd
    rho = math.hypot(u, v)
    if rho == 0.0:
        return 0.0, 0.0
    a = math.atan2(v, u) - math.pi
    ca = math.cos(a)
    sa = math.sin(a)
    sd = math.sqrt(d)
    G = 2.0 / sd * (math.pi / 2.0 + math.atan((y * ca - x * sa) / sd))
    V = (2.0 + (y * ca - x * sa) * G) / d
    b = x * ca + y * sa
    S = b / (1.0 - b * b)
    fx = -rho / d * (3.0 * x * V - sa * G - 2.0 * ca * S)
    fy = -rho / d * (3.0 * y * V + ca * G - 2.0 * sa * S)
    return fx, fy


def plain_rhs(tau, y, params, speed):
    c = _coeffs(params, speed)
    x1, v1, y1, w1, x2, v2, y2, w2 = (float(q) for q in y[:8])
    dynamic = len(y) == 12
    xs = float(y[8]) if dynamic else 0.0
    ys = float(y[10]) if dynamic else 0.0
    dx = x1 - xs
    dy = y1 - ys
    r = math.hypot(dx, dy)
    if r > 1.0:
        pen = 1.0 - 1.0 / r
        fxr = -pen * (dx - c["f"] * dy)
        fyr = -pen * (c["f"] * dx + dy)
    else:
        fxr = fyr = 0.0
    ct = math.cos(tau)
    st = math.sin(tau)
    hc = c["hc"]
    fx, fy = _film(x2 * hc, y2 * hc, v2 * hc, w2 * hc)
    out = [
        v1,
        -c["c1"] * v1 - c["k1"] * (x1 - x2) + c["kr1"] * fxr + c["fa"] * ct + c["fb"] * st,
        w1,
        -c["c1"] * w1 - c["k1"] * (y1 - y2) + c["kr1"] * fyr + c["fa"] * st - c["fb"] * ct - c["g"],
        v2,
        -c["c2"] * v2 - c["k2"] * (x2 - x1) + c["film"] * fx,
        w2,
        -c["c2"] * w2 - c["k2"] * (y2 - y1) + c["film"] * fy - c["g"],
    ]
    if dynamic:
        vs = float(y[9])
        ws = float(y[11])
        out += [
            vs,
            -c["cs"] * vs - c["ks"] * xs - c["krs"] * fxr,
            ws,
            -c["cs"] * ws - c["ks"] * ys - c["krs"] * fyr - c["g"],
        ]
    return np.array(out)
