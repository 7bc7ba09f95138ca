"""Dimensionless coefficients of the rotor equations (MODEL.md section 5).

Lengths are divided by the rub clearance ``h`` and time is ``tau = Omega t``;
each equation is divided by ``m Omega**2 h`` of its own mass. The coefficients
are packed into one float64 vector whose layout (the ``I_*`` indices below)
the compiled models read. Nothing else in the package depends on the layout.
"""

from __future__ import annotations

import math

import numpy as np

from .schema import MAX_SPEED, ParameterError, Params, check_speed, describe

I_C1 = 0  # c1 / (m1 W)                    disk damping
I_K1 = 1  # k / (m1 W^2)                   shaft stiffness on the disk
I_KR1 = 2  # ks1 / (m1 W^2)                rub stiffness on the disk
I_FA = 3  # em/h + (k r0/(m1 W^2 h)) cos(beta)   forcing, cos(tau) part
I_FB = 4  # (k r0/(m1 W^2 h)) sin(beta)           forcing, sin(tau) part
I_G = 5  # g / (W^2 h)                     gravity
I_FRIC = 6  # f                            friction coefficient
I_C2 = 7  # c2 / (m2 W)                    journal damping
I_K2 = 8  # k / (2 m2 W^2)                 shaft stiffness on the journal
I_FILM = 9  # mu R L (R/c)^2 (L/2R)^2 / (m2 W h)   oil-film force scale
I_HC = 10  # h / c                          journal position in clearance units
I_CS = 11  # cs / (ms W)                    stator damping
I_KS = 12  # ks / (ms W^2)                  stator support stiffness
I_KRS = 13  # ks1 / (ms W^2)                rub stiffness on the stator
I_PINNED = 14  # 1.0: journal pinned at the bearing centre; 0.0: oil film
I_EMAX = 15  # journal eccentricity ratio at which the bearing has failed
N_COEFFS = 16


# Each coefficient that can leave the floating-point range: its formula (for messages), the keys that
# raise it (numerators) and lower it (denominators), and the power of 1/speed it carries. A coefficient
# that overflows at MAX_SPEED overflows at every speed: then a parameter is at fault, not the speed.
_TERMS = (
    (I_C1, "c1 / (m1 speed)", ("c1",), ("m1",), 1),
    (I_K1, "k / (m1 speed^2)", ("k",), ("m1",), 2),
    (I_KR1, "ks1 / (m1 speed^2)", ("ks1",), ("m1",), 2),
    (I_FA, "em / h + k r0 / (m1 speed^2 h)", ("em", "k", "r0"), ("h", "m1"), 2),
    (I_FB, "k r0 / (m1 speed^2 h)", ("k", "r0"), ("h", "m1"), 2),
    (I_G, "g / (speed^2 h)", ("g",), ("h",), 2),
    (I_C2, "c2 / (m2 speed)", ("c2",), ("m2",), 1),
    (I_K2, "k / (2 m2 speed^2)", ("k",), ("m2",), 2),
    (I_FILM, "mu R L (R/c)^2 (L/2R)^2 / (m2 speed h)", ("mu", "R", "L"), ("c", "m2", "h"), 1),
    (I_HC, "h / c", ("h",), ("c",), 0),
    (I_CS, "cs / (ms speed)", ("cs",), ("ms",), 1),
    (I_KS, "ks / (ms speed^2)", ("ks",), ("ms",), 2),
    (I_KRS, "ks1 / (ms speed^2)", ("ks1",), ("ms",), 2),
)


def coefficients(params: Params, speed: float) -> np.ndarray:
    """Dimensionless coefficient vector for shaft speed ``speed`` [rad/s] (:func:`check_speed`: > 0, finite, not a bool).

    Raises ParameterError (``speed: ...``) when the speed is so low that the
    coefficients, which grow as 1/speed^2, leave the floating-point range,
    naming the coefficient; a parameter that overflows one at every speed
    is named instead (``h: ...``; :class:`Params` refuses such values itself).
    """
    W = check_speed(speed)
    q = _filled(params, W)
    bad = _overflowing(params, q)
    if bad is not None:
        if _overflowing(params, _filled(params, MAX_SPEED)) is not None:
            check_scalable(params)
        raise ParameterError(f"speed: {speed:g} rad/s is too slow to scale the equations with these parameters "
                             f"({bad[1]} grows as 1/speed^{bad[4]} and overflows); give a larger speed")
    return q


def check_scalable(params: Params) -> None:
    """Refuse parameters for which a dimensionless coefficient overflows at every speed (even
    :data:`MAX_SPEED`), naming the key at fault: the one that pushes the coefficient furthest, in
    orders of magnitude, towards overflow (``em = 1e308`` over ``h = 1e-3``: em)."""
    bad = _overflowing(params, _filled(params, MAX_SPEED))
    if bad is None:
        return
    _, formula, up, down, _ = bad
    values = params.to_dict()

    def push(key: str, sign: float) -> float:
        v = abs(float(values[key]))
        return -math.inf if v == 0.0 else sign * math.log10(v)

    key = max([(push(k, 1.0), k) for k in up] + [(push(k, -1.0), k) for k in down])[1]
    raise ParameterError(f"{key}: {values[key]!r} makes the dimensionless coefficient {formula} overflow at every "
                         f"shaft speed ({', '.join(f'{k} = {values[k]:g}' for k in (*up, *down))}); give a physical "
                         f"value in SI units ({describe(key)})")


def _overflowing(params: Params, q: np.ndarray):
    """The first entry of :data:`_TERMS` whose coefficient in ``q`` is not finite (None: all are)."""
    if np.all(np.isfinite(q)):
        return None
    unused = params.unused_keys
    for term in _TERMS:
        if not math.isfinite(q[term[0]]) and not any(k in unused for k in (*term[2], *term[3])):
            return term
    return next(term for term in _TERMS if not math.isfinite(q[term[0]]))


def _filled(params: Params, W: float) -> np.ndarray:
    q = np.zeros(N_COEFFS)
    for i, value in enumerate(_terms(params, W)):
        with np.errstate(all="ignore"):
            try:
                q[i] = value()
            except (ZeroDivisionError, OverflowError):
                q[i] = math.inf
    return q


def _terms(p: Params, W: float):
    """One function per coefficient, in the layout's order (each evaluated alone, so an overflow is traced to it)."""
    def bow() -> float:
        return p.k * p.r0 / (p.m1 * W * W * p.h)

    return (
        lambda: p.c1 / (p.m1 * W),
        lambda: p.k / (p.m1 * W * W),
        lambda: p.ks1 / (p.m1 * W * W),
        lambda: p.em / p.h + bow() * math.cos(p.beta),
        lambda: bow() * math.sin(p.beta),
        lambda: p.g / (W * W * p.h),
        lambda: p.f,
        lambda: p.c2 / (p.m2 * W),
        lambda: p.k / (2.0 * p.m2 * W * W),
        lambda: film_scale(p) / (p.m2 * W * p.h),
        lambda: p.h / p.c,
        lambda: p.cs / (p.ms * W),
        lambda: p.ks / (p.ms * W * W),
        lambda: p.ks1 / (p.ms * W * W),
        lambda: 1.0 if p.bearing == "rigid" else 0.0,
        lambda: p.max_eccentricity,
    )


def film_scale(params: Params) -> float:
    """``mu R L (R/c)^2 (L/(2R))^2`` [N s]: the film force [N] is this times Omega [rad/s] times (fx, fy)."""
    p = params
    return p.mu * p.R * p.L * (p.R / p.c) ** 2 * (p.L / (2.0 * p.R)) ** 2
