"""Dimensionless coefficients of the rotor equations (docs/model.md section 5).

Lengths are divided by the rub clearance ``h`` and time is ``tau = Omega t``;
each equation is divided by ``m Omega**2 h`` of its own mass. The coefficients
are packed into one float64 vector whose layout (the ``I_*`` indices below)
the compiled models read. Nothing else in the package depends on the layout.
"""

from __future__ import annotations

import math

import numpy as np

from .schema import ParameterError, Params, check_scalable, check_speed, scaling_overflow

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


def coefficients(params: Params, speed: float) -> np.ndarray:
    """Dimensionless coefficient vector for shaft speed ``speed`` [rad/s] (:func:`check_speed`: > 0, finite, not a bool).

    Raises ParameterError (``speed: ...``) when the speed is so low that the
    coefficients, which grow as 1/speed^2, leave the floating-point range,
    naming the coefficient (:func:`~rotorrub.rotor.params.schema.scaling_overflow`);
    parameters that overflow one at every speed are refused by
    :class:`Params` itself, naming the key.
    """
    W = check_speed(speed)
    p = params
    q = np.zeros(N_COEFFS)
    with np.errstate(all="ignore"):
        try:
            _fill(q, p, W)
        except (ZeroDivisionError, OverflowError):
            q[:] = math.inf
    if not np.all(np.isfinite(q)):
        check_scalable(p)
        term = scaling_overflow(p, W)
        which = f" ({term[0]} grows as 1/speed^{term[3]} and overflows)" if term is not None else ""
        raise ParameterError(f"speed: {speed:g} rad/s is too slow to scale the equations with these parameters{which}; "
                             "give a larger speed")
    return q


def _fill(q: np.ndarray, p: Params, W: float) -> None:
    # Every ratio here is listed, with the keys it depends on, in schema.SCALED_TERMS (for the messages).
    bow = p.k * p.r0 / (p.m1 * W * W * p.h)
    q[I_C1] = p.c1 / (p.m1 * W)
    q[I_K1] = p.k / (p.m1 * W * W)
    q[I_KR1] = p.ks1 / (p.m1 * W * W)
    q[I_FA] = p.em / p.h + bow * math.cos(p.beta)
    q[I_FB] = bow * math.sin(p.beta)
    q[I_G] = p.g / (W * W * p.h)
    q[I_FRIC] = p.f
    q[I_C2] = p.c2 / (p.m2 * W)
    q[I_K2] = p.k / (2.0 * p.m2 * W * W)
    q[I_FILM] = film_scale(p) / (p.m2 * W * p.h)
    q[I_HC] = p.h / p.c
    q[I_CS] = p.cs / (p.ms * W)
    q[I_KS] = p.ks / (p.ms * W * W)
    q[I_KRS] = p.ks1 / (p.ms * W * W)
    q[I_PINNED] = 1.0 if p.bearing == "rigid" else 0.0
    q[I_EMAX] = p.max_eccentricity


def film_scale(params: Params) -> float:
    """``mu R L (R/c)^2 (L/(2R))^2`` [N s]: the film force [N] is this times Omega [rad/s] times (fx, fy)."""
    p = params
    return p.mu * p.R * p.L * (p.R / p.c) ** 2 * (p.L / (2.0 * p.R)) ** 2
