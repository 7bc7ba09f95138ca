"""The rotor with a shaft speed that varies in time (run-up, coast-down), compiled.

The constant-speed model (:mod:`.rotor`) folds the speed into its
coefficients and runs in ``tau = Omega t``. Here the speed is a prescribed
function ``Omega(t)`` and the **shaft angle phi is the independent
variable**; time is a state. With ``dphi/dt = Omega(t) > 0`` this is the
same ODE as one in t with phi as a state, written the other way round, and
it has three properties the run-up needs for free:

* the once-per-revolution (keyphasor) samples at ``phi = 2 pi n`` are the
  integrator's period samples, landed on exactly (no phase event);
* the dense samples are uniform in shaft angle, so order tracking needs no
  resampling;
* at constant speed the equations are *identically* those of
  :mod:`.rotor` (``phi = tau``), and the cost per revolution is the same.

State (``n`` = 8 rigid or 12 dynamic stator, then one more)::

    0..n-1  the rotor state of .rotor: lengths / h, velocities d/dphi
    n       s = Omega_ref * t, scaled time (rad at the reference speed)

With ``W = Omega(t)``, ``W' = dW/dt`` and ``a = W' / W**2`` (dimensionless
angular acceleration), ``d/dt = W d/dphi`` turns ``m q'' = F`` into
``q_phiphi = F / (m W^2 h) - a q_phi`` for every coordinate: the rotor's
constant-speed right-hand side at the instantaneous ``W`` (its coefficients
rescaled from the reference speed), plus ``-a q_phi`` on each acceleration,
plus the unbalance's tangential term ``(em/h) a (sin phi, -cos phi)``
(docs/model.md section 2 with ``m1 em (W^2 cos phi + W' sin phi, W^2 sin phi -
W' cos phi)``). Both extra terms fold into the rotor's coefficients (extra
damping ``a``; ``em/h a`` on the forcing's sine part), so the rotor's own
right-hand side and Jacobian carry them unchanged. The bow force rotates with phi; the film sees the journal's
speed ``W`` (its squeeze velocities ``dq/dphi`` are Capone's ``dq/dtau``
with the journal speed of that instant). And ``ds/dphi = Omega_ref / W``.

The speed profile is read from the parameter vector by :func:`speed_profile`
(layout below): a linear ramp held at its end speed, an exponential
approach, or a monotone piecewise cubic (the PCHIP coefficients of a table).

The parameter vector also holds a **scratch block** (``R_SCRATCH``) into
which each call writes the constant-speed coefficients at the instantaneous
speed, so that the rotor's own compiled right-hand side, Jacobian, contact
event and monitor are reused unchanged. A vector therefore serves one
integration at a time (each process owns its copy).
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import FASTMATH_ORDERED, jit
from ..params.nondim import (
    I_C1,
    I_C2,
    I_CS,
    I_FA,
    I_FB,
    I_FILM,
    I_G,
    I_K1,
    I_K2,
    I_KR1,
    I_KRS,
    I_KS,
    N_COEFFS,
    coefficients,
)
from ..params.schema import Params
from ...dynamics.system import EVENTS_SIG, JAC_SIG, MONITOR_SIG, RHS_SIG, System
from .rotor import ACC_INIT, BEARING_FAILURE, N_EVENTS, rotor_events, rotor_jac, rotor_monitor, rotor_rhs
from .model import rotor_model

# ---- layout of the parameter vector ------------------------------------
R_BASE = 0  # N_COEFFS constant-speed coefficients at the reference speed
R_EMH = N_COEFFS  # em / h, the unbalance part of I_FA (it does not scale with speed)
R_WREF = N_COEFFS + 1  # reference speed Omega_ref [rad/s]
R_SCRATCH = N_COEFFS + 2  # N_COEFFS slots rewritten on every call (see module docs)
R_KIND = R_SCRATCH + N_COEFFS  # profile kind, PROFILE_*
R_W0 = R_KIND + 1  # start speed [rad/s]
R_W1 = R_KIND + 2  # end speed [rad/s]
R_RATE = R_KIND + 3  # ramp rate [rad/s^2] (signed)
R_TAU = R_KIND + 4  # exponential time constant [s]
R_TEND = R_KIND + 5  # end of the ramp [s]
R_NSEG = R_KIND + 6  # table: number of cubic pieces m
R_TABLE = R_KIND + 7  # table: m + 1 breakpoints [s], then 4 m coefficients (c3, c2, c1, c0 per piece)
N_HEADER = R_TABLE

PROFILE_RAMP = 0.0
PROFILE_EXPONENTIAL = 1.0
PROFILE_TABLE = 2.0


@jit(inline="always")
def speed_profile(t, p):
    """``(Omega, dOmega/dt)`` [rad/s, rad/s^2] at time ``t`` [s] from the profile block of ``p``.

    Ramp: ``W0 + rate t`` up to ``t_end``, then held at ``W1``. Exponential:
    ``W1 + (W0 - W1) exp(-t / tau)``. Table: the piecewise cubic of the
    breakpoints (held at its last value past the last breakpoint).
    """
    kind = p[R_KIND]
    if kind == PROFILE_RAMP:
        if t < p[R_TEND]:
            return p[R_W0] + p[R_RATE] * t, p[R_RATE]
        return p[R_W1], 0.0
    if kind == PROFILE_EXPONENTIAL:
        e = math.exp(-t / p[R_TAU])
        d = p[R_W0] - p[R_W1]
        return p[R_W1] + d * e, -d * e / p[R_TAU]
    m = int(p[R_NSEG])
    knots = R_TABLE
    coef = R_TABLE + m + 1
    if t >= p[knots + m]:
        i = m - 1
        dx = p[knots + m] - p[knots + i]
        c = coef + 4 * i
        return ((p[c] * dx + p[c + 1]) * dx + p[c + 2]) * dx + p[c + 3], 0.0
    lo = 0
    hi = m
    while hi - lo > 1:  # bisection: p[knots + lo] <= t < p[knots + hi]
        mid = (lo + hi) // 2
        if p[knots + mid] <= t:
            lo = mid
        else:
            hi = mid
    dx = max(t - p[knots + lo], 0.0)
    c = coef + 4 * lo
    w = ((p[c] * dx + p[c + 1]) * dx + p[c + 2]) * dx + p[c + 3]
    wd = (3.0 * p[c] * dx + 2.0 * p[c + 1]) * dx + p[c + 2]
    return w, wd


@jit(inline="always")
def _coefficients_at(p, w, a):
    """Write the coefficients at speed ``w`` and dimensionless acceleration ``a`` into the scratch block.

    Damping and film scale as 1/W, stiffnesses, gravity and bow as 1/W^2
    (params.nondim); the speed-independent slots were copied once by
    :func:`parameter_vector`. The variable-speed terms fold into two
    coefficients: ``-a q_phi`` is extra damping on every coordinate (+a on
    I_C1, I_C2, I_CS), and the unbalance's ``(em/h) a (sin phi, -cos phi)``
    has the pattern of the bow's sine part (+em/h a on I_FB).
    """
    s = p[R_WREF] / w
    s2 = s * s
    b = R_BASE
    q = R_SCRATCH
    p[q + I_C1] = p[b + I_C1] * s + a
    p[q + I_C2] = p[b + I_C2] * s + a
    p[q + I_CS] = p[b + I_CS] * s + a
    p[q + I_FILM] = p[b + I_FILM] * s
    p[q + I_K1] = p[b + I_K1] * s2
    p[q + I_KR1] = p[b + I_KR1] * s2
    p[q + I_G] = p[b + I_G] * s2
    p[q + I_K2] = p[b + I_K2] * s2
    p[q + I_KS] = p[b + I_KS] * s2
    p[q + I_KRS] = p[b + I_KRS] * s2
    emh = p[R_EMH]
    p[q + I_FA] = emh + (p[b + I_FA] - emh) * s2
    p[q + I_FB] = p[b + I_FB] * s2 + emh * a


@jit(RHS_SIG, fastmath=FASTMATH_ORDERED)
def runup_rhs(phi, y, p, out):
    n = y.shape[0] - 1
    w, wd = speed_profile(y[n] / p[R_WREF], p)
    _coefficients_at(p, w, wd / (w * w))
    rotor_rhs(phi, y[:n], p[R_SCRATCH : R_SCRATCH + N_COEFFS], out[:n])
    out[n] = p[R_WREF] / w


@jit(JAC_SIG)
def runup_jac(phi, y, p, J, dfdt):
    """Analytic in the rotor state (the rotor's own Jacobian at the folded coefficients);
    the column of the scaled time by one forward difference of the right-hand side."""
    n = y.shape[0] - 1
    wref = p[R_WREF]
    s = y[n]
    ds = 1.5e-8 * max(abs(s), 1.0)
    w0, wd0 = speed_profile(s / wref, p)
    w1, wd1 = speed_profile((s + ds) / wref, p)
    a0 = wd0 / (w0 * w0)
    # The rotor part at both times; the last row of J and dfdt are free until the end.
    f0 = J[n, :n]
    f1 = dfdt[:n]
    yq = y[:n]
    _coefficients_at(p, w1, wd1 / (w1 * w1))
    rotor_rhs(phi, yq, p[R_SCRATCH : R_SCRATCH + N_COEFFS], f1)
    _coefficients_at(p, w0, a0)
    rotor_rhs(phi, yq, p[R_SCRATCH : R_SCRATCH + N_COEFFS], f0)
    for i in range(n):
        J[i, n] = (f1[i] - f0[i]) / ds
    rotor_jac(phi, yq, p[R_SCRATCH : R_SCRATCH + N_COEFFS], J, dfdt[:n])
    for j in range(n):
        J[n, j] = 0.0
    J[n, n] = -a0  # d(wref / W)/ds = -W' / W^2
    dfdt[n] = 0.0


@jit(EVENTS_SIG)
def runup_events(phi, y, p, g):
    rotor_events(phi, y[: y.shape[0] - 1], p, g)


@jit(MONITOR_SIG)
def runup_monitor(phi, dphi, y_old, y_new, p, acc, record):
    n = y_new.shape[0] - 1
    # The monitor reads only speed-independent coefficients (h/c, pinned, e_max).
    return rotor_monitor(phi, dphi, y_old[:n], y_new[:n], p[R_BASE : R_BASE + N_COEFFS], acc, record)


def parameter_vector(params: Params, speed_ref: float, profile_block: np.ndarray) -> np.ndarray:
    """The full parameter vector: coefficients at ``speed_ref`` [rad/s], scratch, then
    ``profile_block`` (the slots from ``R_KIND`` on, see :mod:`rotorrub.rotor.runup.profiles`)."""
    base = coefficients(params, speed_ref)
    block = np.asarray(profile_block, dtype=np.float64)
    if block.ndim != 1 or block.size < N_HEADER - R_KIND:
        raise ValueError(f"profile block must hold at least {N_HEADER - R_KIND} slots, got shape {block.shape}")
    p = np.zeros(R_KIND + block.size)
    p[R_BASE : R_BASE + N_COEFFS] = base
    p[R_EMH] = params.em / params.h
    p[R_WREF] = float(speed_ref)
    p[R_SCRATCH : R_SCRATCH + N_COEFFS] = base
    p[R_KIND:] = block
    return p


def runup_system(params: Params, speed_ref: float, profile_block: np.ndarray) -> System:
    """The variable-speed rotor as a :class:`~rotorrub.dynamics.system.System` in the shaft angle.

    ``speed_ref`` [rad/s] scales the time state (``s = speed_ref * t``);
    take the start speed, so that a constant profile is exactly the
    constant-speed model. The sampling period is one revolution, ``2 pi``.
    """
    names = rotor_model(params).runup_states
    return System(
        rhs=runup_rhs,
        jac=runup_jac,
        p=parameter_vector(params, speed_ref, profile_block),
        state_names=names,
        events=runup_events,
        n_events=N_EVENTS,
        monitor=runup_monitor,
        acc_init=ACC_INIT,
        name=f"rotor ({params.stator} stator, {params.bearing} bearing) with a speed profile",
        second_order=False,  # the time state breaks the (position, velocity) pairing
        limit_status=BEARING_FAILURE,
    )
