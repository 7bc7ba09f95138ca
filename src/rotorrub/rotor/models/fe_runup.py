"""A finite-element machine with a shaft speed that varies in time (run-up, coast-down), compiled.

The machine's kernels (:mod:`.fe_kernels`) are written in ``tau = Omega t``
for one speed; as the Jeffcott run-up (:mod:`.runup`) this model takes the
**shaft angle phi as the independent variable** and the scaled time
``s = Omega_ref t`` as one more state, so that the keyphasor samples are
the integrator's period samples and the dense samples are uniform in angle.

With ``W = Omega(t)``, ``W' = dW/dt``, ``a = W' / W^2`` and ``d/dt = W d/dphi``,
the machine's equations ``M q'' + (C + W G) q' + K q = f`` become, on the
coordinates ``Q`` (lengths / h, derivatives d/dphi)::

    Q_phiphi = -(Mr^-1 K / W^2) Q - (Mr^-1 C / W + Mr^-1 G + a) Q_phi + forces / (W^2 h)

the constant-speed equations at the instantaneous speed plus ``-a Q_phi``.
The unbalance ``m e (W^2 cos(phi + th) + W' sin(phi + th), ...)`` gives its
constant-speed part (speed-independent once divided by ``W^2``) plus the
tangential part ``a`` times the complex amplitude times ``-i``; a dynamic
stator's velocity gets the same ``-a``. Every slot of the kernels'
parameter vector (:func:`.fe_kernels.pack`) is therefore

    P0 + s P1 + s^2 P2 + a P3,        s = Omega_ref / W

(stiffness, gravity, bow and rub force maps ~ s^2; damping, the film's
force map and a stator's damping ~ s; the gyroscopic term and the
unbalance ~ 1; ``a`` on the damping diagonals and the unbalance's sine and
cosine parts). The fe layer builds the four vectors once
(:func:`rotorrub.rotor.fe.runup.runup_vectors`) and each call of the right-hand side writes their
combination into a scratch copy, so that the machine's own compiled
right-hand side, Jacobian, contact events and monitor are reused
unchanged. The profile is read by :func:`.runup.speed_profile`, from the
same slots as the Jeffcott run-up's (its block starts at
:data:`.runup.R_KIND`). A vector serves one integration at a time.

Bearings whose coefficients depend on speed are refused (the linear part is
assembled once).
"""

from __future__ import annotations


from ._jit import FASTMATH_ORDERED, jit
from ...dynamics.system import EVENTS_SIG, JAC_SIG, MONITOR_SIG, RHS_SIG
from .fe_kernels import fe_events, fe_jac, fe_monitor, fe_rhs
from .runup import speed_profile

# Header (slots below R_KIND, which the Jeffcott layout keeps for its coefficients).
X_WREF = 0  # reference speed [rad/s]
X_LEN = 1  # length L of one packed kernel vector
X_P0 = 2  # offset of P0; P1, P2, P3 and the scratch follow, L apart


@jit(inline="always")
def _fold(p, s, a):
    """Write ``P0 + s P1 + s^2 P2 + a P3`` into the scratch block; returns its offset."""
    L = int(p[X_LEN])
    o = int(p[X_P0])
    q = o + 4 * L
    s2 = s * s
    for i in range(L):
        p[q + i] = p[o + i] + s * p[o + L + i] + s2 * p[o + 2 * L + i] + a * p[o + 3 * L + i]
    return q


@jit(RHS_SIG, fastmath=FASTMATH_ORDERED)
def fe_runup_rhs(phi, y, p, out):
    n = y.shape[0] - 1
    wref = p[X_WREF]
    w, wd = speed_profile(y[n] / wref, p)
    q = _fold(p, wref / w, wd / (w * w))
    L = int(p[X_LEN])
    fe_rhs(phi, y[:n], p[q : q + L], out[:n])
    out[n] = wref / w


@jit(JAC_SIG)
def fe_runup_jac(phi, y, p, J, dfdt):
    """Analytic in the machine's state (its own Jacobian at the folded vector); the column of the scaled time by one
    forward difference of the right-hand side (as the Jeffcott run-up)."""
    n = y.shape[0] - 1
    wref = p[X_WREF]
    L = int(p[X_LEN])
    s = y[n]
    ds = 1.5e-8 * max(abs(s), 1.0)
    w0, wd0 = speed_profile(s / wref, p)
    w1, wd1 = speed_profile((s + ds) / wref, p)
    a0 = wd0 / (w0 * w0)
    f0 = J[n, :n]
    f1 = dfdt[:n]
    yq = y[:n]
    q = _fold(p, wref / w1, wd1 / (w1 * w1))
    fe_rhs(phi, yq, p[q : q + L], f1)
    q = _fold(p, wref / w0, a0)
    fe_rhs(phi, yq, p[q : q + L], f0)
    for i in range(n):
        J[i, n] = (f1[i] - f0[i]) / ds
    fe_jac(phi, yq, p[q : q + L], J, dfdt[:n])
    for j in range(n):
        J[n, j] = 0.0
    J[n, n] = -a0
    dfdt[n] = 0.0


@jit(EVENTS_SIG)
def fe_runup_events(phi, y, p, g):
    o = int(p[X_P0])  # the events read only P0's slots (layout, clearances, offsets, node maps)
    fe_events(phi, y[: y.shape[0] - 1], p[o : o + int(p[X_LEN])], g)


@jit(MONITOR_SIG)
def fe_runup_monitor(phi, dphi, y_old, y_new, p, acc, record):
    n = y_new.shape[0] - 1
    o = int(p[X_P0])  # so does the monitor (plus the films' h/c and failure eccentricity)
    return fe_monitor(phi, dphi, y_old[:n], y_new[:n], p[o : o + int(p[X_LEN])], acc, record)
