"""Static equilibrium of the rotor under gravity.

Unbalance and bow are synchronous forcing, not static load, so the
equilibrium is the rest point of the model with ``em = r0 = 0`` and the rub
force left out: the linear model is the rub-free one, and a disk that already
presses into the stator at rest is flagged (:attr:`Equilibrium.touches_stator`),
not modelled.

The journal carries the bearing load ``W = (m2 + m1/2) g`` [N] (the disk's
weight reaches it through the shaft's ``k/2`` coupling, docs/model.md section 2).
The Ocvirk short bearing (the Capone film at rest, docs/model.md section 4) gives
the start in closed form; Newton's method on the model's own right-hand side,
with its analytic Jacobian, then solves ``rhs = 0`` for every position
(disk, journal, stator) to rounding.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..models.rotor import rotor_jac, rotor_rhs
from ..params import Params
from ..params.nondim import I_FA, I_FB, I_G, I_KR1, I_KRS, coefficients, film_scale
from ..models.model import BEARING, DISK, STATOR, rotor_model


class EquilibriumError(ValueError):
    """No static equilibrium at ``speed`` [rad/s] (the message is one line and names the speed)."""

    def __init__(self, message: str, speed: float) -> None:
        super().__init__(message)
        self.speed = float(speed)


def bearing_load(params: Params) -> float:
    """Static load on the bearing [N]: ``(m2 + m1/2) g``."""
    return (params.m2 + 0.5 * params.m1) * params.g


def ocvirk_load_function(eps: float) -> float:
    """Dimensionless Ocvirk load ``eps/(1-eps^2)^2 sqrt(16 eps^2 + pi^2 (1-eps^2))``; W = film_scale Omega times this."""
    d = 1.0 - eps * eps
    return eps / (d * d) * math.sqrt(16.0 * eps * eps + math.pi**2 * d)


def ocvirk_eccentricity(params: Params, speed: float) -> float:
    """Eccentricity ratio [-] of the Ocvirk short bearing carrying :func:`bearing_load` at ``speed`` [rad/s].

    Returns 1.0 where the load cannot be carried below eccentricity 1 - 1e-12.
    """
    target = bearing_load(params) / (film_scale(params) * float(speed))
    if target <= 0.0:
        return 0.0
    hi = 1.0 - 1e-12
    if ocvirk_load_function(hi) <= target:
        return 1.0
    return brentq(lambda e: ocvirk_load_function(e) - target, 0.0, hi, xtol=1e-15, rtol=1e-15)


def minimum_speed(params: Params) -> float:
    """Lowest shaft speed [rad/s] at which the (Ocvirk) bearing carries its load below ``max_eccentricity``."""
    return bearing_load(params) / (film_scale(params) * ocvirk_load_function(params.max_eccentricity))


@dataclass(frozen=True)
class Equilibrium:
    """The static equilibrium at one shaft speed (SI units; model axes, gravity along -y).

    ``disk``, ``journal``, ``stator`` are centre positions ``(x, y)`` [m];
    ``eccentricity`` = |journal|/c [-], ``attitude_deg`` the angle [deg]
    between the load line (-y) and the journal's displacement, measured in
    the sense of rotation (+x towards +y); ``sommerfeld`` S = (mu N L D / W)
    (R/c)^2 with N = Omega/(2 pi) [rev/s], D = 2R and W = :func:`bearing_load`
    [N] (None without gravity); ``min_film_thickness`` = c (1 - e/c) [m].
    The bearing fields are None for a pinned bearing (``bearing = "rigid"``).
    ``touches_stator``: |disk - stator| >= h at rest (the linear model leaves
    the rub out either way). ``state`` is the model's dimensionless state
    vector at the equilibrium (lengths / h, zero velocities).
    """

    params: Params
    speed: float
    disk: tuple[float, float]
    journal: tuple[float, float]
    stator: tuple[float, float]
    eccentricity: float | None
    attitude_deg: float | None
    sommerfeld: float | None
    min_film_thickness: float | None
    load: float
    touches_stator: bool
    state: np.ndarray

    @property
    def relative_radius(self) -> float:
        """|disk - stator| / h [-] at rest."""
        return math.hypot(self.disk[0] - self.stator[0], self.disk[1] - self.stator[1]) / self.params.h

    def to_dict(self) -> dict:
        """JSON-ready summary (SI units)."""
        return {
            "speed": self.speed,
            "eccentricity": self.eccentricity,
            "attitude_deg": self.attitude_deg,
            "sommerfeld": self.sommerfeld,
            "min_film_thickness": self.min_film_thickness,
            "load": self.load,
            "disk": list(self.disk),
            "journal": list(self.journal),
            "stator": list(self.stator),
            "relative_radius": self.relative_radius,
            "touches_stator": self.touches_stator,
        }


def static_coefficients(params: Params, speed: float) -> np.ndarray:
    """The model's coefficient vector at ``speed`` [rad/s] without forcing and without rub (the linear model)."""
    q = coefficients(params, speed)
    q[I_FA] = 0.0
    q[I_FB] = 0.0
    q[I_KR1] = 0.0
    q[I_KRS] = 0.0
    return q




def equilibrium(params: Params, speed: float, *, tol: float = 1e-13, max_iter: int = 50) -> Equilibrium:
    """Static equilibrium at shaft speed ``speed`` [rad/s] (module docs).

    Contract: the returned state makes the model's rub-free, unforced
    right-hand side vanish to ``tol`` times ``max(1, g / (Omega^2 h))``
    (or Newton's step falls to rounding, 1e-13 relative, with the residual
    below 1e-8 on that scale: near the bearing wall)
    (dimensionless accelerations, i.e. relative to ``Omega^2 h``; the
    gravity term sets the size of the static forces). Raises :class:`EquilibriumError` where the
    bearing cannot carry its load below ``max_eccentricity`` (the journal
    would reach the bearing wall) or Newton's method does not converge,
    and ``ValueError`` for a speed that is not a positive number.
    """
    W = float(speed)
    if not (W > 0.0 and math.isfinite(W)):
        raise ValueError(f"speed must be a positive number of rad/s, got {speed!r}")
    p = params
    q = static_coefficients(p, W)
    model = rotor_model(p)
    n = model.n_states
    disk, journal, stator = model.disk, model.stations[BEARING], model.stator
    y = np.zeros(n)
    load = bearing_load(p)
    pinned = bool(model.pinned(p.bearing))
    if not pinned:
        eps0 = ocvirk_eccentricity(p, W)
        if eps0 >= p.max_eccentricity:
            raise EquilibriumError(
                f"no equilibrium at {W:g} rad/s: the bearing cannot carry its load {load:.4g} N "
                f"(the journal would sit at eccentricity {min(eps0, 1.0):.4f} >= max_eccentricity {p.max_eccentricity:g}); "
                f"the lowest speed it carries it at is {minimum_speed(p):.4g} rad/s",
                W,
            )
        psi = math.atan2(math.pi * math.sqrt(1.0 - eps0 * eps0), 4.0 * eps0) if eps0 > 0 else 0.5 * math.pi
        phi = -0.5 * math.pi + psi  # the journal sits psi ahead of the load line in the sense of rotation
        y[journal.x] = eps0 * p.c * math.cos(phi) / p.h
        y[journal.y] = eps0 * p.c * math.sin(phi) / p.h
    y[disk.x] = y[journal.x]
    y[disk.y] = y[journal.y] - p.m1 * p.g / (p.k * p.h)
    if stator is not None:
        y[stator.y] = -p.ms * p.g / (p.ks * p.h)
    # Newton on the positions; the static equations are the rows of their accelerations.
    moving = model.moving_stations(p.bearing)
    slots = [i for s in moving for i in s.positions]
    rows = [i for s in moving for i in (s.dx, s.dy)]
    f = np.zeros(n)
    J = np.zeros((n, n))
    dfdt = np.zeros(n)
    for _ in range(max_iter):
        rotor_rhs(0.0, y, q, f)
        res = f[rows]
        if not np.all(np.isfinite(res)):
            break
        # Gravity sets the size of every static term (g / (Omega^2 h)), so the tolerance is relative to it.
        if np.max(np.abs(res)) <= tol * max(1.0, q[I_G]):
            return _finish(p, W, y, load)
        rotor_jac(0.0, y, q, J, dfdt)
        step = np.linalg.solve(J[np.ix_(rows, slots)], -res)
        # Near the bearing wall the film force is evaluated to a few ulps of a large number:
        # a step at rounding level means converged, provided the residual is small on that scale.
        if np.max(np.abs(step)) <= 1e-13 * np.max(np.abs(y[slots])) and np.max(np.abs(res)) <= 1e-8 * max(1.0, q[I_G]):
            return _finish(p, W, y, load)
        # Keep the journal inside the bearing: halve a step that would leave it.
        for _halve in range(60):
            trial = y.copy()
            trial[slots] += step
            if pinned or (p.h / p.c) ** 2 * (trial[journal.x] ** 2 + trial[journal.y] ** 2) < 1.0:
                break
            step *= 0.5
        y = trial
    raise EquilibriumError(f"no equilibrium found at {W:g} rad/s: Newton's method on the static equations did not converge", W)


def _finish(p: Params, W: float, y: np.ndarray, load: float) -> Equilibrium:
    h = p.h
    model = rotor_model(p)

    def at(station: str, moves: bool = True) -> tuple[float, float]:
        s = model.station(station)
        return (float(y[s.x] * h), float(y[s.y] * h)) if s is not None and moves else (0.0, 0.0)

    disk = at(DISK)
    journal = at(BEARING, not model.pinned(p.bearing))
    stator = at(STATOR)
    if p.bearing == "rigid":
        ecc = att = som = hmin = None
    else:
        ecc = math.hypot(*journal) / p.c
        # Angle from the load line (-y) to the journal, positive in the sense of rotation.
        att = math.degrees(math.atan2(journal[0], -journal[1])) if ecc > 0 else None
        som = (p.mu * (W / (2 * math.pi)) * p.L * 2 * p.R / load) * (p.R / p.c) ** 2 if load > 0 else None
        hmin = p.c * (1.0 - ecc)
    touches = math.hypot(disk[0] - stator[0], disk[1] - stator[1]) >= h
    return Equilibrium(p, W, disk, journal, stator, ecc, att, som, hmin, load, touches, y.copy())
