"""The finite-element rotor with rub and oil film, compiled: one set of kernels for every machine.

The machine's reduced linear part and its nonlinear elements arrive packed
in the parameter vector ``p`` (:func:`pack`, built by
:mod:`rotorrub.rotor.fe.machine`), so one compiled right-hand side,
Jacobian, event and monitor function serves every machine and is cached on
disk like the Jeffcott rotor's.

Units (the Jeffcott models' choice, docs/model.md section 5): time is
``tau = Omega t``; every length is divided by the machine's length unit
``h`` (its smallest rub clearance, see :mod:`rotorrub.rotor.fe.machine`);
derivatives are d/dtau. With ``R`` generalised coordinates ``Q`` (physical
displacements / h, or modal amplitudes of the reduction) the state is

    y[2 i] = Q_i,  y[2 i + 1] = Q_i'      i = 0 .. R-1
    y[2R + 4 s + (0, 1, 2, 3)] = (xs, xs', ys, ys')   of each stator with dynamics

and the equations are (``Ak = -Mr^-1 K / Omega^2``, ``Ad = -Mr^-1 (C + Omega G) / Omega``)

    Q'' = Ak Q + Ad Q' + Fc cos(tau) + Fs sin(tau) + Fg + sum_e (Bx_e fx_e + By_e fy_e)

where each nonlinear element ``e`` sees its node's physical position
``(Sx_e . Q, Sy_e . Q)`` and returns a dimensionless force ``(fx_e, fy_e)``:
the rub law of :mod:`.rub` on the clearance ``hk`` (force / (ks1 hk)), or
the Capone film of :mod:`.oil_film` (force / (film scale Omega)); ``B``
holds ``Mr^-1 T^T`` at the node's x, y times that force scale over
``Omega^2 h``. A dynamic stator at rub station ``k`` obeys the paper's
eqs 8-11 (docs/model.md section 2)::

    XS'' = -CS XS' - KS XS - KRS fx_k,    YS'' = -CS YS' - KS YS - KRS fy_k - G

the contact law seeing the node relative to ``stator + offset``.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import FASTMATH_ORDERED, jit
from ...dynamics.system import EVENTS_SIG, JAC_SIG, MONITOR_SIG, RHS_SIG, System
from .oil_film import film_force, film_force_and_jac
from .rotor import BEARING_FAILURE, STATUS_BEARING_FAILURE, step_extremes
from .rub import contact_gap, rub_force, rub_force_jac
from .trig import sincos

# Header of p.
H_R = 0  # number of generalised coordinates R
H_NRUB = 1  # rub stations
H_NFILM = 2  # oil-film bearings
H_AK = 3  # offset of Ak (R x R, row-major)
H_AD = 4  # offset of Ad
H_F = 5  # offset of Fc, Fs, Fg (R each)
H_RUB = 6  # offset of the first rub record
H_FILM = 7  # offset of the first film record
H_G = 8  # g / (Omega^2 h): gravity on a dynamic stator
HEADER = 10

# A rub record: these, then Sx, Sy, Bx, By (R each).
R_HK = 0  # clearance / h
R_FRIC = 1  # friction coefficient f
R_DYN = 2  # 1.0: the stator has dynamics
R_BASE = 3  # index of its xs in y
R_CS = 4  # cs / (ms Omega)
R_KS = 5  # ks / (ms Omega^2)
R_KRS = 6  # ks1 hk / (ms Omega^2 h): the stator's acceleration per unit of the dimensionless rub force
R_OX = 7  # stator offset / h
R_OY = 8
RUB_HEAD = 10

# A film record: these, then Sx, Sy, Bx, By.
F_HC = 0  # h / c
F_EMAX = 1  # eccentricity ratio counted as bearing failure
FILM_HEAD = 4

# Monitor accumulators (slots 0-5 mean what they mean for the Jeffcott rotor, models/rotor.py).
ACC_MAX_RADIUS = 0  # max over rub stations of |node - stator| / clearance
ACC_MAX_ECC = 1  # max journal eccentricity ratio over the films
ACC_CONTACT_TIME = 2  # tau with any station in contact
ACC_TIME = 3  # tau recorded
ACC_MIN_AMPLITUDE = 4  # min |first rub node| / h
ACC_MAX_AMPLITUDE = 5  # max |first rub node| / h
ACC_STATIONS = 6  # then per rub station k: max relative radius (6 + 2k), contact time (7 + 2k); then per film: max ecc


def pack(R: int, Ak: np.ndarray, Ad: np.ndarray, Fc: np.ndarray, Fs: np.ndarray, Fg: np.ndarray, g_stator: float,
         rubs: list[tuple[list[float], np.ndarray, np.ndarray, np.ndarray, np.ndarray]],
         films: list[tuple[list[float], np.ndarray, np.ndarray, np.ndarray, np.ndarray]]) -> np.ndarray:
    """The parameter vector of the kernels (module docs): ``rubs`` / ``films`` as ``(head values, Sx, Sy, Bx, By)``
    with the head values in the order of the ``R_*`` / ``F_*`` slots."""
    parts = []
    head = np.zeros(HEADER)
    off = HEADER
    head[H_R], head[H_NRUB], head[H_NFILM] = R, len(rubs), len(films)
    head[H_AK] = off
    parts.append(np.ascontiguousarray(Ak, float).ravel())
    off += R * R
    head[H_AD] = off
    parts.append(np.ascontiguousarray(Ad, float).ravel())
    off += R * R
    head[H_F] = off
    parts += [np.asarray(Fc, float), np.asarray(Fs, float), np.asarray(Fg, float)]
    off += 3 * R
    head[H_G] = g_stator
    for key, records, size in ((H_RUB, rubs, RUB_HEAD), (H_FILM, films, FILM_HEAD)):
        head[key] = off
        for values, *rows in records:
            h = np.zeros(size)
            h[:len(values)] = values
            parts.append(h)
            parts += [np.asarray(r, float) for r in rows]
            off += size + 4 * R
    out = np.concatenate([head] + parts)
    assert out.size == off
    return out


@jit(inline="always")
def _dot(p, off, y, start, R):
    """sum_j p[off + j] y[start + 2 j]: a row of S applied to the positions (start 0) or velocities (start 1)."""
    s = 0.0
    for j in range(R):
        s += p[off + j] * y[start + 2 * j]
    return s


@jit(RHS_SIG, fastmath=FASTMATH_ORDERED)
def fe_rhs(t, y, p, out):
    R = int(p[H_R])
    ak = int(p[H_AK])
    ad = int(p[H_AD])
    f = int(p[H_F])
    st, ct = sincos(t)
    for i in range(R):
        out[2 * i] = y[2 * i + 1]
        s = p[f + i] * ct + p[f + R + i] * st + p[f + 2 * R + i]
        row_k = ak + i * R
        row_d = ad + i * R
        for j in range(R):
            s += p[row_k + j] * y[2 * j] + p[row_d + j] * y[2 * j + 1]
        out[2 * i + 1] = s
    size = RUB_HEAD + 4 * R
    for k in range(int(p[H_NRUB])):
        o = int(p[H_RUB]) + k * size
        hk = p[o + R_HK]
        dyn = p[o + R_DYN] != 0.0
        xs = 0.0
        ys = 0.0
        b = 0
        if dyn:
            b = int(p[o + R_BASE])
            xs = y[b]
            ys = y[b + 2]
        sx = o + RUB_HEAD
        dx = _dot(p, sx, y, 0, R) - xs - p[o + R_OX]
        dy = _dot(p, sx + R, y, 0, R) - ys - p[o + R_OY]
        fx, fy = rub_force(dx / hk, dy / hk, p[o + R_FRIC])
        if fx != 0.0 or fy != 0.0:
            bx = sx + 2 * R
            by = sx + 3 * R
            for i in range(R):
                out[2 * i + 1] += p[bx + i] * fx + p[by + i] * fy
        if dyn:
            out[b] = y[b + 1]
            out[b + 1] = -p[o + R_CS] * y[b + 1] - p[o + R_KS] * xs - p[o + R_KRS] * fx
            out[b + 2] = y[b + 3]
            out[b + 3] = -p[o + R_CS] * y[b + 3] - p[o + R_KS] * ys - p[o + R_KRS] * fy - p[H_G]
    size = FILM_HEAD + 4 * R
    for k in range(int(p[H_NFILM])):
        o = int(p[H_FILM]) + k * size
        hc = p[o + F_HC]
        sx = o + FILM_HEAD
        x = hc * _dot(p, sx, y, 0, R)
        yy = hc * _dot(p, sx + R, y, 0, R)
        xd = hc * _dot(p, sx, y, 1, R)
        yd = hc * _dot(p, sx + R, y, 1, R)
        fx, fy = film_force(x, yy, xd, yd)
        bx = sx + 2 * R
        by = sx + 3 * R
        for i in range(R):
            out[2 * i + 1] += p[bx + i] * fx + p[by + i] * fy


@jit(JAC_SIG)
def fe_jac(t, y, p, J, dfdt):
    n = y.shape[0]
    for i in range(n):
        dfdt[i] = 0.0
        for j in range(n):
            J[i, j] = 0.0
    R = int(p[H_R])
    ak = int(p[H_AK])
    ad = int(p[H_AD])
    f = int(p[H_F])
    st, ct = sincos(t)
    for i in range(R):
        J[2 * i, 2 * i + 1] = 1.0
        dfdt[2 * i + 1] = -p[f + i] * st + p[f + R + i] * ct
        for j in range(R):
            J[2 * i + 1, 2 * j] = p[ak + i * R + j]
            J[2 * i + 1, 2 * j + 1] = p[ad + i * R + j]
    size = RUB_HEAD + 4 * R
    for k in range(int(p[H_NRUB])):
        o = int(p[H_RUB]) + k * size
        hk = p[o + R_HK]
        dyn = p[o + R_DYN] != 0.0
        xs = 0.0
        ys = 0.0
        b = 0
        if dyn:
            b = int(p[o + R_BASE])
            xs = y[b]
            ys = y[b + 2]
        sx = o + RUB_HEAD
        sy = sx + R
        bx = sx + 2 * R
        by = sx + 3 * R
        dx = _dot(p, sx, y, 0, R) - xs - p[o + R_OX]
        dy = _dot(p, sy, y, 0, R) - ys - p[o + R_OY]
        jxx, jxy, jyx, jyy = rub_force_jac(dx / hk, dy / hk, p[o + R_FRIC])
        # d(f)/d(dx) in units of h: the law is evaluated on dx / hk.
        jxx /= hk
        jxy /= hk
        jyx /= hk
        jyy /= hk
        if jxx != 0.0 or jxy != 0.0 or jyx != 0.0 or jyy != 0.0:
            for i in range(R):
                ax = p[bx + i] * jxx + p[by + i] * jyx  # d acc_i / d dx
                ay = p[bx + i] * jxy + p[by + i] * jyy  # d acc_i / d dy
                for j in range(R):
                    J[2 * i + 1, 2 * j] += ax * p[sx + j] + ay * p[sy + j]
                if dyn:
                    J[2 * i + 1, b] -= ax
                    J[2 * i + 1, b + 2] -= ay
        if dyn:
            krs = p[o + R_KRS]
            J[b, b + 1] = 1.0
            J[b + 2, b + 3] = 1.0
            J[b + 1, b] = -p[o + R_KS] + krs * jxx
            J[b + 1, b + 1] = -p[o + R_CS]
            J[b + 1, b + 2] = krs * jxy
            J[b + 3, b] = krs * jyx
            J[b + 3, b + 2] = -p[o + R_KS] + krs * jyy
            J[b + 3, b + 3] = -p[o + R_CS]
            for j in range(R):
                J[b + 1, 2 * j] = -krs * (jxx * p[sx + j] + jxy * p[sy + j])
                J[b + 3, 2 * j] = -krs * (jyx * p[sx + j] + jyy * p[sy + j])
    size = FILM_HEAD + 4 * R
    for k in range(int(p[H_NFILM])):
        o = int(p[H_FILM]) + k * size
        hc = p[o + F_HC]
        sx = o + FILM_HEAD
        sy = sx + R
        bx = sx + 2 * R
        by = sx + 3 * R
        x = hc * _dot(p, sx, y, 0, R)
        yy = hc * _dot(p, sy, y, 0, R)
        xd = hc * _dot(p, sx, y, 1, R)
        yd = hc * _dot(p, sy, y, 1, R)
        _, _, jf = film_force_and_jac(x, yy, xd, yd)
        for i in range(R):
            # d acc_i / d (x, y, xd, yd) of the node, times hc (the film sees positions / c).
            a0 = hc * (p[bx + i] * jf[0] + p[by + i] * jf[4])
            a1 = hc * (p[bx + i] * jf[1] + p[by + i] * jf[5])
            a2 = hc * (p[bx + i] * jf[2] + p[by + i] * jf[6])
            a3 = hc * (p[bx + i] * jf[3] + p[by + i] * jf[7])
            for j in range(R):
                J[2 * i + 1, 2 * j] += a0 * p[sx + j] + a1 * p[sy + j]
                J[2 * i + 1, 2 * j + 1] += a2 * p[sx + j] + a3 * p[sy + j]


@jit(EVENTS_SIG)
def fe_events(t, y, p, g):
    R = int(p[H_R])
    size = RUB_HEAD + 4 * R
    for k in range(int(p[H_NRUB])):
        o = int(p[H_RUB]) + k * size
        hk = p[o + R_HK]
        xs = 0.0
        ys = 0.0
        if p[o + R_DYN] != 0.0:
            b = int(p[o + R_BASE])
            xs = y[b]
            ys = y[b + 2]
        sx = o + RUB_HEAD
        dx = _dot(p, sx, y, 0, R) - xs - p[o + R_OX]
        dy = _dot(p, sx + R, y, 0, R) - ys - p[o + R_OY]
        g[k] = contact_gap(dx / hk, dy / hk)


@jit(inline="always")
def _relative(p, o, R, y):
    """(dx, dy, du, dw): rub station record ``o``'s node relative to its stator (+ offset), and its velocity, in h."""
    sx = o + RUB_HEAD
    dx = _dot(p, sx, y, 0, R) - p[o + R_OX]
    dy = _dot(p, sx + R, y, 0, R) - p[o + R_OY]
    du = _dot(p, sx, y, 1, R)
    dw = _dot(p, sx + R, y, 1, R)
    if p[o + R_DYN] != 0.0:
        b = int(p[o + R_BASE])
        dx -= y[b]
        du -= y[b + 1]
        dy -= y[b + 2]
        dw -= y[b + 3]
    return dx, dy, du, dw


@jit(MONITOR_SIG)
def fe_monitor(t, dt, y_old, y_new, p, acc, record):
    R = int(p[H_R])
    nrub = int(p[H_NRUB])
    fsize = FILM_HEAD + 4 * R
    for k in range(int(p[H_NFILM])):
        o = int(p[H_FILM]) + k * fsize
        hc = p[o + F_HC]
        sx = o + FILM_HEAD
        x = hc * _dot(p, sx, y_new, 0, R)
        yy = hc * _dot(p, sx + R, y_new, 0, R)
        if x * x + yy * yy >= p[o + F_EMAX] * p[o + F_EMAX]:
            return STATUS_BEARING_FAILURE
    if not record:
        return 0
    rsize = RUB_HEAD + 4 * R
    any_contact = False
    for k in range(nrub):
        o = int(p[H_RUB]) + k * rsize
        hk = p[o + R_HK]
        ox, oy, ou, ow = _relative(p, o, R, y_old)
        nx, ny, nu, nw = _relative(p, o, R, y_new)
        _, r2 = step_extremes(ox, oy, ou, ow, nx, ny, nu, nw, dt)
        rel = math.sqrt(r2) / hk
        if rel > acc[ACC_STATIONS + 2 * k]:
            acc[ACC_STATIONS + 2 * k] = rel
        if rel > acc[ACC_MAX_RADIUS]:
            acc[ACC_MAX_RADIUS] = rel
        # Steps end on the contact surface (events), so the sum of both ends' gaps tells the side.
        if contact_gap(nx / hk, ny / hk) + contact_gap(ox / hk, oy / hk) > 0.0:
            acc[ACC_STATIONS + 2 * k + 1] += dt
            any_contact = True
        if k == 0:
            sx = o + RUB_HEAD
            a2_lo, a2_hi = step_extremes(_dot(p, sx, y_old, 0, R), _dot(p, sx + R, y_old, 0, R),
                                         _dot(p, sx, y_old, 1, R), _dot(p, sx + R, y_old, 1, R),
                                         _dot(p, sx, y_new, 0, R), _dot(p, sx + R, y_new, 0, R),
                                         _dot(p, sx, y_new, 1, R), _dot(p, sx + R, y_new, 1, R), dt)
            if a2_lo < acc[ACC_MIN_AMPLITUDE] * acc[ACC_MIN_AMPLITUDE]:
                acc[ACC_MIN_AMPLITUDE] = math.sqrt(a2_lo)
            if a2_hi > acc[ACC_MAX_AMPLITUDE] * acc[ACC_MAX_AMPLITUDE]:
                acc[ACC_MAX_AMPLITUDE] = math.sqrt(a2_hi)
    for k in range(int(p[H_NFILM])):
        o = int(p[H_FILM]) + k * fsize
        hc = p[o + F_HC]
        sx = o + FILM_HEAD
        _, e2 = step_extremes(_dot(p, sx, y_old, 0, R), _dot(p, sx + R, y_old, 0, R),
                              _dot(p, sx, y_old, 1, R), _dot(p, sx + R, y_old, 1, R),
                              _dot(p, sx, y_new, 0, R), _dot(p, sx + R, y_new, 0, R),
                              _dot(p, sx, y_new, 1, R), _dot(p, sx + R, y_new, 1, R), dt)
        ecc = hc * math.sqrt(e2)
        if ecc > acc[ACC_MAX_ECC]:
            acc[ACC_MAX_ECC] = ecc
        if ecc > acc[ACC_STATIONS + 2 * nrub + k]:
            acc[ACC_STATIONS + 2 * nrub + k] = ecc
    if any_contact:
        acc[ACC_CONTACT_TIME] += dt
    acc[ACC_TIME] += dt
    return 0


def acc_init(n_rub: int, n_film: int) -> tuple[float, ...]:
    """Starting accumulators of a machine with ``n_rub`` rub stations and ``n_film`` films (slots above)."""
    return (0.0, 0.0, 0.0, 0.0, math.inf, 0.0) + (0.0, 0.0) * n_rub + (0.0,) * n_film


def accumulator_merger(n_rub: int, n_film: int):
    """``merge(total, part)`` folding a later stretch's accumulators into ``total`` (maxima, the minimum, times)."""
    maxima = [ACC_MAX_RADIUS, ACC_MAX_ECC, ACC_MAX_AMPLITUDE] + [ACC_STATIONS + 2 * k for k in range(n_rub)] + \
        [ACC_STATIONS + 2 * n_rub + k for k in range(n_film)]
    sums = [ACC_CONTACT_TIME, ACC_TIME] + [ACC_STATIONS + 2 * k + 1 for k in range(n_rub)]

    def merge(total, part) -> None:
        for i in maxima:
            total[i] = max(total[i], part[i])
        total[ACC_MIN_AMPLITUDE] = min(total[ACC_MIN_AMPLITUDE], part[ACC_MIN_AMPLITUDE])
        for i in sums:
            total[i] += part[i]

    return merge


def fe_system(p: np.ndarray, state_names: tuple[str, ...], n_rub: int, n_film: int, name: str) -> System:
    """The machine's :class:`~rotorrub.dynamics.system.System` from its packed ``p`` (:func:`pack`).

    Sampling period one revolution (2 pi in tau); ``g[k]`` of the events is
    rub station k's contact (``r^2 / hk^2 - 1``, positive in contact); the
    monitor stops a run with ``bearing-failure`` when a journal reaches its
    film's ``max_eccentricity``.
    """
    return System(rhs=fe_rhs, jac=fe_jac, p=np.ascontiguousarray(p, float), state_names=tuple(state_names),
                  events=fe_events, n_events=n_rub, monitor=fe_monitor, acc_init=acc_init(n_rub, n_film), name=name,
                  second_order=True, limit_status=BEARING_FAILURE)
