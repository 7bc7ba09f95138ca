"""What the linear analyses of every rotor share (the Jeffcott rotor's, :mod:`rotorrub.rotor.linear.modes`, and the
finite-element rotor's, :mod:`rotorrub.rotor.fe.linear`): one code path for the eigen-analysis and one home for each
small property.

Eigen-analysis, on the eigenvalues ``lam`` [1/s] of a real state matrix and their eigenvectors:

- :func:`select`: the reported eigenvalues, one of each conjugate pair (Im > 0) and each real one (``|Im|`` at most
  ``REAL_TOL`` = 1e-9 of ``|lam|``), sorted by (Im, Re); optionally only the ``n_modes`` lowest oscillating ones.
- :func:`degenerate_groups`: eigenvalues within ``DEGENERATE_TOL`` = 1e-7 (relative to the largest) share an
  eigenspace (an isotropic rotor's forward and backward modes at rest, a free stator): the solver's basis of it is
  arbitrary, and :func:`shared_rotation` turns it to its purely forward and purely backward combinations.
- :func:`circular_parts`: a displacement's forward ``X + iY`` and backward ``X - iY`` parts (both whirl rules start
  from them: the Jeffcott rotor's summed over its bodies, the finite-element rotor's node by node, as ROSS).
- :func:`log_decrement`: ``-2 pi Re(lam)/Im(lam)`` [-], None for a real eigenvalue.

Over a speed grid (each rotor wraps the results in its own dataclasses):

- :func:`threshold_crossing`: the first grid interval where the modes turn from stable to growing, refined by
  Brent's method.
- :func:`one_x_crossings`: where the k-th damped natural frequency meets 1X, refined by Brent's method.

Mixins for frozen dataclasses:

- :class:`ModeValues`: on a mode with ``lam`` [1/s]: ``frequency`` [rad/s], ``damping_ratio`` [-].
- :class:`Stability`: on a point with ``modes`` (each with an eigenvalue ``lam`` [1/s]).
- :class:`SpeedGrid`: on a result with ``points`` (each with a ``speed`` [rad/s]).
- :class:`CriticalSpeeds`: on a result with ``critical`` (each with a ``speed`` [rad/s], sorted).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
from scipy.optimize import brentq

MARGINAL = 1e-10  # relative: a real part within this share of |lambda| of 0 is rounding (an undamped mode), not growth
_SAME_SPEED = 1e-6  # relative: crossings closer than this (a forward and a backward mode at one speed) are one speed


REAL_TOL = 1e-9  # |Im| below this share of |lambda|: a real (non-oscillating) eigenvalue
DEGENERATE_TOL = 1e-7  # eigenvalues this close (relative to the largest) share an eigenspace


def is_real(lam: complex) -> bool:
    """``|Im(lam)| <= REAL_TOL |lam|``: a non-oscillating eigenvalue."""
    return abs(lam.imag) <= REAL_TOL * abs(lam)


def log_decrement(lam: complex) -> float | None:
    """``-2 pi Re(lam) / |Im(lam)|`` [-] of an eigenvalue ``lam`` [1/s]; None for a real one (:func:`is_real`)."""
    return None if is_real(lam) else -2.0 * math.pi * lam.real / abs(lam.imag)


def select(lam: np.ndarray, n_modes: int | None = None) -> np.ndarray:
    """Indices of the reported eigenvalues among ``lam`` [1/s], sorted by (Im, Re): the ``n_modes`` lowest oscillating
    ones (Im > 0, one per conjugate pair; every one where None) and every real one no larger in modulus than the highest
    of them (a real eigenvalue beyond the reported band is as unresolved as the modes there)."""
    lam = np.asarray(lam)
    mag = np.abs(lam)
    real = np.abs(lam.imag) <= REAL_TOL * mag
    osc = np.flatnonzero(~real & (lam.imag > 0))
    osc = osc[np.argsort(lam.imag[osc], kind="stable")]
    reals = np.flatnonzero(real)
    if n_modes is not None:
        osc = osc[:n_modes]
        top = float(mag[osc].max()) if len(osc) else math.inf
        reals = reals[mag[reals] <= top]
    idx = np.concatenate([reals, osc]).astype(int)
    return idx[np.lexsort((lam.real[idx], lam.imag[idx]))]


def degenerate_groups(lam: np.ndarray) -> list[list[int]]:
    """Positions in ``lam`` [1/s] (sorted by Im, as :func:`select` leaves them) grouped where eigenvalues coincide to
    ``DEGENERATE_TOL`` of the largest modulus (a shared eigenspace); every position once, in order."""
    tol = DEGENERATE_TOL * max(float(np.max(np.abs(lam), initial=0.0)), 1e-300)
    groups: list[list[int]] = []
    used: set[int] = set()
    for a in range(len(lam)):
        if a in used:
            continue
        group = [a]
        for b in range(a + 1, len(lam)):  # sorted by imaginary part: a shared eigenvalue lies within tol above
            if lam[b].imag - lam[a].imag > tol:
                break
            if b not in used and abs(lam[b] - lam[a]) <= tol:
                group.append(b)
        used.update(group)
        groups.append(group)
    return groups


def circular_parts(X: np.ndarray, Y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The forward ``X + iY`` (turning with the shaft, +x towards +y) and backward ``X - iY`` parts of displacements
    ``X``, ``Y`` (any unit, the same shape)."""
    return X + 1j * Y, X - 1j * Y


def shared_rotation(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """The k x k combination ``W`` that turns the columns of a shared eigenspace into its forward and backward modes.

    ``X``, ``Y`` (stations x k): the x and y displacements of the k basis vectors at every station (node or body).
    ``W`` diagonalises the forward-minus-backward form ``F^H F - B^H B`` (:func:`circular_parts`) against the total
    motion ``X^H X + Y^H Y``; the identity where that fails (a defective eigenvalue: one eigenvector twice).
    """
    from scipy.linalg import LinAlgError, eigh

    fwd, bwd = circular_parts(X, Y)
    try:
        _, w = eigh(fwd.conj().T @ fwd - bwd.conj().T @ bwd, X.conj().T @ X + Y.conj().T @ Y)
    except LinAlgError:
        return np.eye(X.shape[1])
    return w


class ModeValues:
    """``frequency`` and ``damping_ratio`` of a mode's eigenvalue ``lam`` [1/s]."""

    __slots__ = ()

    @property
    def frequency(self) -> float:
        """Damped natural frequency Im(lam) [rad/s]."""
        return float(self.lam.imag)

    @property
    def damping_ratio(self) -> float:
        """``-Re(lam)/|lam|`` [-]."""
        return float(-self.lam.real / abs(self.lam)) if self.lam != 0 else 0.0


def growth(lam: np.ndarray) -> float:
    """``max(Re(lam) - MARGINAL |lam|)`` [1/s] over eigenvalues ``lam`` [1/s]: >= 0 where a mode grows beyond rounding."""
    lam = np.asarray(lam)
    return float(np.max(lam.real - MARGINAL * np.abs(lam)))


CROSSING_GAP = 1e-3  # rad/s: |f_k - W| where Brent's method (to 1e-6 rad/s) ends; more is a jump of f_k, not a crossing


def oscillating_frequencies(lam: np.ndarray) -> list[float]:
    """The damped natural frequencies Im(lam) [rad/s] of the oscillating eigenvalues among ``lam`` [1/s] with Im > 0,
    ascending."""
    return sorted(float(v.imag) for v in np.asarray(lam) if v.imag > REAL_TOL * abs(v))


def threshold_crossing(points: Sequence, growth_at: Callable[[float], float], modes_at: Callable[[float], list],
                       xtol: float = 0.01) -> tuple[float, object] | None:
    """``(speed [rad/s], mode)``: the first interval of ``points`` (each with ``speed`` and ``growth``,
    :class:`Stability`) where ``growth`` turns from < 0 to >= 0, refined to ``xtol`` [rad/s] by Brent's method on
    ``growth_at(speed)`` [1/s], with the mode of ``modes_at(speed)`` of the largest real part there; None where every
    point is stable or the first is already growing (the threshold then lies below the range)."""
    for a, b in zip(points, points[1:], strict=False):
        if a.growth < 0.0 <= b.growth:
            s = float(brentq(growth_at, a.speed, b.speed, xtol=xtol, rtol=1e-12))
            return s, max(modes_at(s), key=lambda m: m.lam.real)
    return None


def one_x_crossings(points: Sequence, frequencies_at: Callable[[float], list[float]],
                    modes_at: Callable[[float], list]) -> list[tuple[float, object, int]]:
    """``(speed [rad/s], mode, k)`` where the k-th smallest damped natural frequency of ``points`` (each with ``speed``
    and ``modes``; a mode with ``whirl`` None is not oscillating) crosses the 1X line between grid points, refined by
    Brent's method to 1e-6 rad/s on ``frequencies_at(speed)`` (ascending [rad/s]); the mode is the k-th oscillating one
    of ``modes_at`` there. A sign change that is a jump of the k-th frequency (more than ``CROSSING_GAP`` = 1e-3 rad/s
    off 1X where Brent's method ends: a real pair turning oscillating inside the interval) is no crossing. Sorted by
    speed."""
    out: list[tuple[float, object, int]] = []
    for a, b in zip(points, points[1:], strict=False):
        fa = sorted(m.frequency for m in a.modes if m.whirl is not None)
        fb = sorted(m.frequency for m in b.modes if m.whirl is not None)
        if len(fa) != len(fb):
            continue
        for k in range(len(fa)):
            ga, gb = fa[k] - a.speed, fb[k] - b.speed
            if ga > 0 and gb > 0:
                break  # higher frequencies lie above 1X too
            if ga == 0.0 or ga * gb < 0.0:
                def g(w: float, k: int = k) -> float:
                    f = frequencies_at(w)
                    return (f[k] if k < len(f) else math.inf) - w
                s = a.speed if ga == 0.0 else float(brentq(g, a.speed, b.speed, xtol=1e-6, rtol=1e-12))
                if abs(g(s)) > CROSSING_GAP:
                    continue
                osc = sorted((m for m in modes_at(s) if m.whirl is not None), key=lambda m: m.frequency)
                out.append((float(s), osc[min(k, len(osc) - 1)], k))
    out.sort(key=lambda c: c[0])
    return out


class Stability:
    """``max_real``, ``growth`` and ``stable`` of a point's ``modes``."""

    __slots__ = ()

    @property
    def max_real(self) -> float:
        """Largest real part [1/s] of the modes."""
        return max(m.lam.real for m in self.modes)

    @property
    def growth(self) -> float:
        """:func:`growth` of the modes' eigenvalues [1/s] (< 0: linearly stable)."""
        return growth(np.array([m.lam for m in self.modes]))

    @property
    def stable(self) -> bool:
        """Every real part below ``MARGINAL`` = 1e-10 of its eigenvalue's modulus: an undamped rotor's modes, whose real
        parts are the eigensolver's rounding (1e-14 relative, either sign), count as stable, not as growing."""
        return self.growth < 0.0


class SpeedGrid:
    """``speeds`` of a result's ``points``."""

    __slots__ = ()

    @property
    def speeds(self) -> np.ndarray:
        """The points' speeds [rad/s]."""
        return np.array([p.speed for p in self.points])


class CriticalSpeeds:
    """``critical_speeds`` of a result's ``critical`` crossings."""

    __slots__ = ()

    @property
    def critical_speeds(self) -> list[float]:
        """Distinct crossing speeds [rad/s] (forward and backward crossings within 1e-6 relative counted once)."""
        out: list[float] = []
        for c in self.critical:
            if not out or abs(c.speed - out[-1]) > _SAME_SPEED * c.speed:
                out.append(c.speed)
        return out


__all__ = ["CROSSING_GAP", "DEGENERATE_TOL", "MARGINAL", "REAL_TOL", "CriticalSpeeds", "ModeValues", "SpeedGrid", "Stability", "circular_parts",
           "degenerate_groups", "growth", "is_real", "log_decrement", "one_x_crossings", "oscillating_frequencies", "select",
           "shared_rotation", "threshold_crossing"]
