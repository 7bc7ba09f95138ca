"""Eigenvalues of the linearised rotor: Campbell diagram, whirl, log decrement, stability threshold, critical speeds.

The linear model is the model's own analytic Jacobian
(:func:`rotorrub.rotor.models.rotor.rotor_jac`) at the static equilibrium, without
forcing and without rub, converted to SI: with the dimensionless state
``z`` (lengths / h, derivatives d/dtau, tau = Omega t) and the physical
state ``u = S z``, ``S = diag(h, Omega h, ...)``,

    du/dt = A u,   A = Omega S J S^-1        [1/s]

so every eigenvalue is ``Omega`` times one of ``J`` and every eigenvector
is in metres and metres per second. A pinned journal (``bearing = "rigid"``)
drops its four states, the stator's four stay with ``stator = "dynamic"``.

Whirl direction: the positional part of a mode ``(X_b, Y_b)`` of each body
``b`` splits into a forward circular part ``(X_b + i Y_b)/2`` (turning with
the shaft, +x towards +y) and a backward one ``(X_b - i Y_b)/2``; a mode
whirls forward when the forward parts carry more of the motion summed over
the bodies. Where two modes share an eigenvalue (an isotropic rotor: pinned
bearing, a free stator) the eigensolver's basis of their common eigenspace
is arbitrary, so it is rotated to the purely forward and purely backward
combinations first. Participation: each body's share of ``sum |X_b|^2 + |Y_b|^2``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..modal_results import (ModeValues, Stability, circular_parts, degenerate_groups, is_real, log_decrement, one_x_crossings, select,
                             shared_rotation, threshold_crossing)
from ..models.rotor import rotor_jac
from ..params import Params
from .coefficients import BearingCoefficients, bearing_coefficients
from .equilibrium import Equilibrium, equilibrium, static_coefficients
from ..models.model import POSITION_UNIT, Station, rotor_model

BODIES = ("disk", "journal", "stator")


def bodies(params: Params) -> list[Station]:
    """The moving bodies, indexed into :func:`state_matrix`'s rows (the pinned journal left out)."""
    return rotor_model(params).free_stations(params.bearing)


def state_matrix(eq: Equilibrium) -> np.ndarray:
    """The SI state matrix ``A`` [1/s] at equilibrium ``eq`` (module docs; states in model order, pinned journal dropped)."""
    p = eq.params
    W = eq.speed
    q = static_coefficients(p, W)
    n = rotor_model(p).n_states
    J = np.zeros((n, n))
    rotor_jac(0.0, eq.state.copy(), q, J, np.zeros(n))
    model = rotor_model(p)
    keep = model.free(p.bearing)
    J = J[np.ix_(keep, keep)]
    # A length in h is a length times h; a d/dtau in h/rad is a velocity times W h.
    s = np.array([p.h if model.units[i] == POSITION_UNIT else W * p.h for i in keep])
    return W * (s[:, None] * J / s[None, :])


@dataclass(frozen=True)
class Mode(ModeValues):
    """One eigenvalue ``lam`` [1/s] (the one with Im >= 0 of a conjugate pair).

    ``frequency`` = Im(lam) [rad/s] (damped natural frequency); ``whirl``
    "forward"/"backward" (None for a real eigenvalue); ``log_decrement``
    = -2 pi Re(lam)/|Im(lam)| [-] (None for a real eigenvalue);
    ``participation`` {body: share} [-].
    """

    lam: complex
    whirl: str | None
    log_decrement: float | None
    participation: dict[str, float]


def modes_of(A: np.ndarray, bodies: list[Station]) -> list[Mode]:
    """Modes of the state matrix ``A`` [1/s]: one per conjugate pair (Im > 0) and each real eigenvalue, sorted by frequency.

    The selection, the shared eigenspaces' rotation and the log decrement are
    :mod:`rotorrub.rotor.modal_results`' (the finite-element rotor's too); the
    whirl here sums the forward and backward parts over the bodies (module docs).
    """
    lam, V = np.linalg.eig(A)
    idx = select(lam)
    lam, V = lam[idx], V[:, idx]
    xs, ys = [b.x for b in bodies], [b.y for b in bodies]
    out: list[Mode] = []
    for group in degenerate_groups(lam):
        vecs = V[:, group]
        if len(group) > 1:
            vecs = vecs @ shared_rotation(vecs[xs], vecs[ys])
        for j, i in enumerate(group):
            v = vecs[:, j]
            li = complex(lam[i])
            energy = {b.name: float(abs(v[b.x]) ** 2 + abs(v[b.y]) ** 2) for b in bodies}
            tot = sum(energy.values()) or 1.0
            part = {k: e / tot for k, e in energy.items()}
            if is_real(li):
                out.append(Mode(complex(li.real, 0.0), None, None, part))
                continue
            fwd, bwd = circular_parts(v[xs], v[ys])
            whirl = "forward" if np.sum(np.abs(fwd) ** 2) >= np.sum(np.abs(bwd) ** 2) else "backward"
            out.append(Mode(li, whirl, log_decrement(li), part))
    out.sort(key=lambda m: (m.lam.imag, m.lam.real))
    return out


@dataclass(frozen=True)
class ModalPoint(Stability):
    """Equilibrium, bearing coefficients and modes at one speed [rad/s]; ``max_real`` [1/s] and ``stable`` (:class:`~rotorrub.rotor.modal_results.Stability`)."""

    speed: float
    equilibrium: Equilibrium
    coefficients: BearingCoefficients | None
    modes: list[Mode]

    def to_dict(self) -> dict:
        """The JSON point (SI; bearing fields None for a pinned bearing)."""
        eq = self.equilibrium
        return {
            "speed": self.speed,
            "eccentricity": eq.eccentricity,
            "attitude_deg": eq.attitude_deg,
            "sommerfeld": eq.sommerfeld,
            "coefficients": None if self.coefficients is None else self.coefficients.to_dict(),
            "eigenvalues": [[m.lam.real, m.lam.imag] for m in self.modes],
            "whirl": [m.whirl for m in self.modes],
            "log_decrement": [m.log_decrement for m in self.modes],
            "stable": self.stable,
        }


def modal_point(params: Params, speed: float) -> ModalPoint:
    """Linear analysis at one speed [rad/s]; raises :class:`~rotorrub.rotor.linear.equilibrium.EquilibriumError` where no equilibrium exists."""
    eq = equilibrium(params, speed)
    A = state_matrix(eq)
    return ModalPoint(float(speed), eq, bearing_coefficients(eq), modes_of(A, bodies(params)))


def max_real_part(params: Params, speed: float) -> float:
    """Largest real part [1/s] of the linearised system at ``speed`` [rad/s]."""
    return modal_point(params, speed).max_real


@dataclass(frozen=True)
class Threshold:
    """Stability threshold: ``speed`` [rad/s], the crossing mode's ``whirl_frequency`` [rad/s] and ``frequency_ratio`` [-]."""

    speed: float
    whirl_frequency: float
    frequency_ratio: float
    whirl: str | None

    def to_dict(self) -> dict:
        return {"speed": self.speed, "whirl_frequency": self.whirl_frequency, "frequency_ratio": self.frequency_ratio}


@dataclass(frozen=True)
class CriticalSpeed:
    """A speed [rad/s] where a damped natural frequency meets the 1X line, with the mode's whirl there."""

    speed: float
    whirl: str | None


def find_threshold(params: Params, points: list[ModalPoint], xtol: float = 0.01) -> Threshold | None:
    """The lowest grid interval where the modes turn from stable to growing (their
    :func:`~rotorrub.rotor.modal_results.growth` from < 0 to >= 0), refined by Brent's method to ``xtol`` [rad/s]
    (:func:`~rotorrub.rotor.modal_results.threshold_crossing`, the finite-element rotor's too).

    None where every grid point is stable or the first one is already
    unstable (the threshold then lies below the range).
    """
    found = threshold_crossing(points, lambda w: modal_point(params, w).growth, lambda w: modal_point(params, w).modes, xtol)
    if found is None:
        return None
    s, m = found
    wf = abs(m.frequency)
    return Threshold(s, wf, wf / s, m.whirl)


def _frequencies(mp: ModalPoint) -> list[float]:
    return sorted(m.frequency for m in mp.modes if m.whirl is not None)


def find_critical_speeds(params: Params, points: list[ModalPoint]) -> list[CriticalSpeed]:
    """Speeds [rad/s] where a damped natural frequency (sorted, k-th smallest) crosses the 1X line, refined by Brent's method
    (:func:`~rotorrub.rotor.modal_results.one_x_crossings`, the finite-element rotor's too).

    Coinciding crossings (a forward and a backward mode of an isotropic rotor)
    are listed once per whirl direction.
    """
    out: list[CriticalSpeed] = []
    for s, m, _ in one_x_crossings(points, lambda w: _frequencies(modal_point(params, w)), lambda w: modal_point(params, w).modes):
        if not any(abs(c.speed - s) <= 1e-6 * s and c.whirl == m.whirl for c in out):
            out.append(CriticalSpeed(s, m.whirl))
    return out
