"""Order tracking of a run-up: per revolution 1X, 2X, 1/2X of disk and journal, centreline, rub.

The dense samples are uniform in shaft angle (``phi_j = 2 pi (j + 1) / K``,
``K`` per revolution), so revolution ``k`` holds ``K`` samples at equally
spaced phases and the order ``m`` component of any signal over it is the
exact discrete Fourier coefficient ``mean(q exp(-i m phi))`` at the
instantaneous phase: no resampling, and exact for motion periodic in phi
(at a ramp the amplitude drifts within the revolution, and the coefficient
is its average over it). ``1/2X`` needs two revolutions: revolution ``k``
together with ``k - 1`` (with the next one for the first).

Conventions (Bently Nevada's): the phase of an order of ``x`` is the lag
``theta`` in ``x = A cos(m phi - theta)``, degrees in [0, 360), measured
from the unbalance direction (phi = 0 puts the mass eccentricity on +x);
the orbit of an order is an ellipse whose major semi-axis is
``|c_+m| + |c_-m|`` (``c_+-m`` the forward and backward circular parts of
``z = x + i y``).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..models.model import BEARING, RotorModel

ORDERS = {"1x": 1.0, "2x": 2.0, "half_x": 0.5}
FILTER_REVOLUTIONS = 16


def _centred_mean(v: np.ndarray, n: int) -> np.ndarray:
    """Mean over the ``n`` entries centred on each (fewer at the ends); any length, complex too."""
    c = np.concatenate([[0], np.cumsum(v)])
    i = np.arange(len(v))
    lo = np.maximum(i - n // 2, 0)
    hi = np.minimum(i - n // 2 + n, len(v))
    return (c[hi] - c[lo]) / np.maximum(hi - lo, 1)


def _components(z: np.ndarray, phi: np.ndarray, m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Forward and backward circular coefficients and the x-component's complex amplitude, per row."""
    e = np.exp(-1j * m * phi)
    cp = np.mean(z * e, axis=1)
    cm = np.mean(z * np.conj(e), axis=1)
    ax = 2.0 * np.mean(z.real * e, axis=1)
    return cp, cm, ax


def _two_rev(q: np.ndarray) -> np.ndarray:
    """Rows of revolution k joined to k - 1 (k + 1 for the first): windows of two revolutions."""
    if q.shape[0] < 2:
        return np.concatenate([q, q], axis=1)
    prev = np.vstack([q[1:2], q[:-1]])
    first = np.concatenate([q[:1], q[1:2]], axis=1)
    out = np.concatenate([prev, q], axis=1)
    out[0] = first[0]
    return out


def order_table(z: np.ndarray, K: int, scale: float) -> dict[str, np.ndarray]:
    """Orders 1X, 2X, 1/2X of the complex signal ``z`` (K samples per revolution, uniform in phi).

    ``scale`` converts ``z`` to metres. Returns per revolution
    ``amplitude_<o>`` (major semi-axis [m]), ``phase_<o>_deg`` (lag of x),
    ``forward_<o>``, ``backward_<o>`` [m].
    """
    n_rev = z.size // K
    q = z[: n_rev * K].reshape(n_rev, K)
    phi1 = 2.0 * np.pi * (np.arange(K) + 1) / K
    out: dict[str, np.ndarray] = {}
    for name, m in ORDERS.items():
        if m == 0.5:
            qq = _two_rev(q)
            phi = np.concatenate([phi1, phi1 + 2 * np.pi])[None, :].repeat(n_rev, 0)
            # Revolution k's window starts one revolution earlier (phase 2 pi (k - 1)), except the first.
            base = 2 * np.pi * (np.arange(n_rev) - 1.0)
            base[:1] = 0.0
            phi = phi + base[:, None]
        else:
            qq = q
            phi = phi1[None, :]  # exp(-i m phi) is 2 pi periodic for integer m
        cp, cm, ax = _components(qq, phi, m)
        if name == "1x":
            # A tracking filter: the complex 1X averaged over FILTER_REVOLUTIONS revolutions
            # (bandwidth ~ 1/FILTER_REVOLUTIONS orders) rejects non-synchronous whirl that leaks
            # into a one-revolution window.
            fp, fm, fx = (_centred_mean(v, FILTER_REVOLUTIONS) for v in (cp, cm, ax))
            out["amplitude_1x_filtered"] = scale * (np.abs(fp) + np.abs(fm))
            out["phase_1x_filtered_deg"] = np.mod(-np.degrees(np.angle(fx)), 360.0)
        out[f"amplitude_{name}"] = scale * (np.abs(cp) + np.abs(cm))
        out[f"phase_{name}_deg"] = np.mod(-np.degrees(np.angle(ax)), 360.0)
        out[f"forward_{name}"] = scale * np.abs(cp)
        out[f"backward_{name}"] = scale * np.abs(cm)
    return out


def track(dense: np.ndarray, K: int, *, h: float, c: float, model: RotorModel, pinned: bool, speed_ref: float,
          speed_of_time: Callable[[np.ndarray], np.ndarray], disk=None) -> dict[str, np.ndarray]:
    """The per-revolution table of a run-up from its dense samples (rows: rotor state + scaled time).

    ``speed_of_time(t)`` is the profile's Omega(t) [rad/s]. Keys: ``time``,
    ``speed`` (mid-revolution), the disk's orders (:func:`order_table`,
    no prefix; plus ``x``, ``y`` mean position [m]), the journal's
    (``journal_`` prefix; its mean position ``journal_x``, ``journal_y`` [m]
    and ``journal_eccentricity`` = |mean| / c: the shaft centreline),
    ``rub_fraction`` (share of the revolution's samples with the disk
    beyond the clearance), ``contact_angle_deg`` (direction of the mean
    contact point from the stator centre, NaN without contact) and
    ``whirl`` (+1 forward / -1 backward: the sign of the dominant circular
    part of the disk's motion relative to the stator, orders 1..K/2).
    ``disk``: the station tracked as the disk (default ``model.disk``; a machine's node); the rub columns are
    always the model's first rub station's.
    """
    n_rev = dense.shape[0] // K
    d = dense[: n_rev * K]
    mid = d[K // 2 - 1 :: K]  # phi = 2 pi k + pi
    t_mid = mid[:, model.n_states] / speed_ref  # the run-up's time state, after the rotor's
    out: dict[str, np.ndarray] = {"time": t_mid, "speed": np.asarray(speed_of_time(t_mid), dtype=float)}
    rubbing, stator = model.disk, model.stator
    disk = rubbing if disk is None else disk
    journal = None if pinned else model.stations[BEARING]
    z1 = d[:, disk.x] + 1j * d[:, disk.y]
    out.update(order_table(z1, K, h))
    out["x"] = h * z1.real.reshape(n_rev, K).mean(axis=1)
    out["y"] = h * z1.imag.reshape(n_rev, K).mean(axis=1)
    z1 = d[:, rubbing.x] + 1j * d[:, rubbing.y]
    if not pinned:
        z2 = d[:, journal.x] + 1j * d[:, journal.y]
        for key, v in order_table(z2, K, h).items():
            out[f"journal_{key}"] = v
        jx = h * z2.real.reshape(n_rev, K).mean(axis=1)
        jy = h * z2.imag.reshape(n_rev, K).mean(axis=1)
    else:
        jx = jy = np.zeros(n_rev)
    out["journal_x"], out["journal_y"] = jx, jy
    out["journal_eccentricity"] = np.hypot(jx, jy) / c
    rubs = getattr(model, "rub_stations", None)
    if rubs is None:  # the Jeffcott rotor: clearance h, stator centred
        rel = z1 - ((d[:, stator.x] + 1j * d[:, stator.y]) if stator is not None else 0.0)
    elif rubs:  # a machine: its first rub station relative to stator + offset, per unit of its clearance
        rx, ry = model.relative(d, 0)
        rel = (rx + 1j * ry) / rubs[0].clearance
    else:  # a machine without rub stations never touches
        rel = np.zeros_like(z1)
    r = np.abs(rel).reshape(n_rev, K)
    touch = r > 1.0
    out["rub_fraction"] = touch.mean(axis=1)
    u = np.where(touch, (rel / np.maximum(np.abs(rel), 1e-300)).reshape(n_rev, K), 0.0)
    s = u.sum(axis=1)
    out["contact_angle_deg"] = np.where(touch.any(axis=1), np.degrees(np.angle(s)), np.nan)
    spec = np.fft.fft(rel.reshape(n_rev, K) - rel.reshape(n_rev, K).mean(axis=1, keepdims=True), axis=1)
    fwd = np.sum(np.abs(spec[:, 1 : K // 2]) ** 2, axis=1)
    bwd = np.sum(np.abs(spec[:, K // 2 + 1 :]) ** 2, axis=1)
    out["whirl"] = np.where(fwd >= bwd, 1, -1)
    return out


def rub_intervals(speed: np.ndarray, rub_fraction: np.ndarray, whirl: np.ndarray, gap: int = 10, window: int = 21) -> list[list]:
    """``[[from_speed, to_speed, "forward" | "backward"], ...]``: the rub episodes of a run, in its order.

    Revolutions in contact separated by at most ``gap`` revolutions without
    contact form one episode (intermittent, partial rub is one interval,
    not hundreds); within an episode the whirl sense is the majority of the
    touching revolutions over a sliding ``window`` of revolutions, and the
    episode splits where that majority changes. ``from``/``to`` are the
    mid-revolution speeds of the first and last touching revolution of
    each piece (so a coast-down's go down).
    """
    touching = np.asarray(rub_fraction) > 0
    idx = np.flatnonzero(touching)
    if idx.size == 0:
        return []
    vote = np.where(touching, np.sign(whirl), 0).astype(float)
    votes = _centred_mean(vote, window)
    out: list[list] = []
    breaks = np.flatnonzero(np.diff(idx) > gap + 1)
    for first, last in zip(np.r_[0, breaks + 1], np.r_[breaks, idx.size - 1], strict=True):
        members = idx[first : last + 1]
        label = np.where(votes[members] > 0, 1, np.where(votes[members] < 0, -1, 0))
        # Ties (a zero vote) keep the sense before them (forward at the start).
        for i in range(label.size):
            if label[i] == 0:
                label[i] = label[i - 1] if i else (1 if np.sign(whirl[members[0]]) >= 0 else -1)
        cuts = np.flatnonzero(np.diff(label) != 0)
        for a, b in zip(np.r_[0, cuts + 1], np.r_[cuts, label.size - 1], strict=True):
            out.append([float(speed[members[a]]), float(speed[members[b]]), "forward" if label[a] > 0 else "backward"])
    return out


__all__ = ["ORDERS", "order_table", "rub_intervals", "track"]
