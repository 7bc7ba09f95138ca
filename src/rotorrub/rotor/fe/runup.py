"""A finite-element machine's run-up system: the kernels' parameter vectors as functions of speed.

The equations and the vector's layout are :mod:`rotorrub.rotor.models.fe_runup`'s (its module docstring): every
slot of the machine's packed vector is ``P0 + s P1 + s^2 P2 + a P3`` with ``s = Omega_ref / W`` and
``a = W' / W^2``. Here the four vectors are built from the machine's reduced matrices once, and packed with the
speed profile's block into one :class:`~rotorrub.dynamics.system.System` over the compiled run-up kernels.
"""

from __future__ import annotations

import numpy as np

from ...dynamics.system import System
from ..models import fe_kernels as fk
from ..models.fe_runup import X_LEN, X_P0, X_WREF, fe_runup_events, fe_runup_jac, fe_runup_monitor, fe_runup_rhs
from ..models.rotor import BEARING_FAILURE
from ..models.runup import N_HEADER, R_KIND
from ..params.schema import ParameterError, check_speed
from .assembly import reduced
from .machine import basis, bow_force, weight_force


def runup_vectors(m, speed_ref: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(P0, P1, P2, P3)``: the machine's packed kernel vector as ``P0 + s P1 + s^2 P2 + a P3`` (module docs).

    At ``s = 1, a = 0`` it is :func:`rotorrub.rotor.fe.machine.machine_system`'s vector at ``speed_ref``.
    """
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
    Fb = bow_force(m)
    Fg = to_acc @ weight_force(m, W)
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
