"""A finite-element machine with a shaft speed that varies in time (run-up, coast-down), compiled (issue 25).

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
cosine parts). This module builds the four vectors once
(:func:`runup_vectors`) and each call of the right-hand side writes their
combination into a scratch copy, so that the machine's own compiled
right-hand side, Jacobian, contact events and monitor are reused
unchanged. The profile is read by :func:`.runup.speed_profile`, from the
same slots as the Jeffcott run-up's (its block starts at
:data:`.runup.R_KIND`). A vector serves one integration at a time.

Bearings whose coefficients depend on speed are refused (the linear part is
assembled once).
"""

from __future__ import annotations

import numpy as np

from ._jit import FASTMATH_ORDERED, jit
from ...dynamics.system import EVENTS_SIG, JAC_SIG, MONITOR_SIG, RHS_SIG, System
from ..params.schema import ParameterError, check_speed
from . import fe_kernels as fk
from .fe_kernels import fe_events, fe_jac, fe_monitor, fe_rhs
from .rotor import BEARING_FAILURE
from .runup import N_HEADER, R_KIND, speed_profile

# Header (slots below R_KIND, which the Jeffcott layout keeps for its coefficients).
X_WREF = 0  # reference speed [rad/s]
X_LEN = 1  # length L of one packed kernel vector
X_P0 = 2  # offset of P0; P1, P2, P3 and the scratch follow, L apart


def runup_vectors(m, speed_ref: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(P0, P1, P2, P3)``: the machine's packed kernel vector as ``P0 + s P1 + s^2 P2 + a P3`` (module docs).

    At ``s = 1, a = 0`` it is :func:`rotorrub.rotor.fe.machine_system.machine_system`'s vector at ``speed_ref``.
    """
    from ..fe.assembly import reduced
    from ..fe.machine_system import basis, bow_stiffness

    W = check_speed(speed_ref)
    rotor = m.nonlinear_rotor
    M, C, G, K, T0 = reduced(rotor, W)
    M2, C2, G2, K2, _ = reduced(rotor, 2.0 * W + 1.0)
    for name, a, b in (("mass", M, M2), ("damping", C, C2), ("stiffness", K, K2), ("gyroscopic", G, G2)):
        if not np.allclose(a, b, rtol=1e-12, atol=0.0):
            raise ParameterError(f"runup: the machine's {name} matrix depends on speed (speed-dependent bearing "
                                 "coefficients); a run-up takes speed-independent bearings so far")
    B, _ = basis(m)
    T = T0 @ B.T
    Mr, Cr, Gr, Kr = (B.T.T @ X @ B.T for X in (M, C, G, K))
    h = m.h
    R = T.shape[1]
    Minv = np.linalg.inv(Mr)
    to_acc = Minv @ T.T / (W**2 * h)
    Fu = rotor.unbalance_force(W).astype(complex)  # ~ W^2: speed-independent after to_acc
    Fb = np.zeros(rotor.n_dof, complex)
    for b in m.bows:
        f = bow_stiffness(m, b.node) * b.magnitude * np.exp(1j * b.phase)
        Fb[4 * b.node] += f
        Fb[4 * b.node + 1] += -1j * f
    Mfull, _, _, _ = rotor.matrices(W)
    ey = np.zeros(rotor.n_dof)
    ey[1::4] = 1.0
    Fg = to_acc @ (-m.gravity * (Mfull @ ey))
    uc, us = to_acc @ Fu.real, to_acc @ (-Fu.imag)
    zR, zRR = np.zeros(R), np.zeros((R, R))
    parts = {k: {"Ak": zRR, "Ad": zRR, "Fc": zR, "Fs": zR, "Fg": zR, "g": 0.0, "rubs": [], "films": []} for k in range(4)}
    parts[0].update(Ad=-Minv @ Gr, Fc=uc, Fs=us)
    parts[1].update(Ad=-Minv @ Cr / W)
    parts[2].update(Ak=-Minv @ Kr / W**2, Fc=to_acc @ Fb.real, Fs=to_acc @ (-Fb.imag), Fg=Fg, g=m.gravity / (W**2 * h))
    parts[3].update(Ad=-np.eye(R), Fc=-us, Fs=uc)  # -a Q_phi; the unbalance's tangential part a (-i) F
    base = 2 * R
    for r in m.rubs:
        Sx, Sy = T[4 * r.node], T[4 * r.node + 1]
        scale = r.stiffness * r.clearance
        bx, by = to_acc[:, 4 * r.node] * scale, to_acc[:, 4 * r.node + 1] * scale
        head0 = [r.clearance / h, r.friction, 0.0, 0.0, 0.0, 0.0, 0.0, r.offset_x / h, r.offset_y / h]
        head1, head2, head3 = [0.0] * 9, [0.0] * 9, [0.0] * 9
        if r.stator is not None:
            s = r.stator
            head0[fk.R_DYN], head0[fk.R_BASE] = 1.0, float(base)
            head1[fk.R_CS] = s.damping / (s.mass * W)
            head2[fk.R_KS] = s.stiffness / (s.mass * W**2)
            head2[fk.R_KRS] = scale / (s.mass * W**2 * h)
            head3[fk.R_CS] = 1.0
            base += 4
        parts[0]["rubs"].append((head0, Sx, Sy, zR, zR))
        parts[1]["rubs"].append((head1, zR, zR, zR, zR))
        parts[2]["rubs"].append((head2, zR, zR, bx, by))
        parts[3]["rubs"].append((head3, zR, zR, zR, zR))
    for f in m.films:
        Sx, Sy = T[4 * f.node], T[4 * f.node + 1]
        scale = f.scale * W
        parts[0]["films"].append(([h / f.c, f.max_eccentricity], Sx, Sy, zR, zR))
        parts[1]["films"].append(([0.0, 0.0], zR, zR, to_acc[:, 4 * f.node] * scale, to_acc[:, 4 * f.node + 1] * scale))
        for k in (2, 3):
            parts[k]["films"].append(([0.0, 0.0], zR, zR, zR, zR))
    out = []
    for k in range(4):
        q = parts[k]
        v = fk.pack(R, q["Ak"], q["Ad"], q["Fc"], q["Fs"], q["Fg"], q["g"], q["rubs"], q["films"])
        if k:
            v[: fk.HEADER] = 0.0  # the layout (sizes, offsets) lives in P0 alone; the stator's gravity in P2
            v[fk.H_G] = q["g"]
        out.append(v)
    return tuple(out)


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


def parameter_vector(m, speed_ref: float, profile_block: np.ndarray) -> np.ndarray:
    """Header, the profile block at :data:`.runup.R_KIND`, then P0..P3 and the scratch (module docs)."""
    block = np.asarray(profile_block, dtype=np.float64)
    if block.ndim != 1 or block.size < N_HEADER - R_KIND:
        raise ValueError(f"profile block must hold at least {N_HEADER - R_KIND} slots, got shape {block.shape}")
    P = runup_vectors(m, speed_ref)
    L = P[0].size
    o = R_KIND + block.size
    p = np.zeros(o + 5 * L)
    p[X_WREF], p[X_LEN], p[X_P0] = float(speed_ref), L, o
    p[R_KIND:o] = block
    for k in range(4):
        p[o + k * L : o + (k + 1) * L] = P[k]
    p[o + 4 * L :] = P[0] + P[1] + P[2]
    return p


def fe_runup_system(m, speed_ref: float, profile_block: np.ndarray) -> System:
    """The machine with a speed profile as a :class:`~rotorrub.dynamics.system.System` in the shaft angle
    (sampling period one revolution; the state is the machine's then ``s = speed_ref t``)."""
    model = m.rotor_model
    return System(rhs=fe_runup_rhs, jac=fe_runup_jac, p=parameter_vector(m, speed_ref, profile_block),
                  state_names=model.runup_states, events=fe_runup_events, n_events=len(m.rubs),
                  monitor=fe_runup_monitor, acc_init=fk.acc_init(len(m.rubs), len(m.films)),
                  name=f"{model.name} with a speed profile", second_order=False, limit_status=BEARING_FAILURE)
