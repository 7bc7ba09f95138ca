"""Classifying motion from its Poincare samples and Lyapunov exponent (any system).

The rules, in order:

1. **period-n**: the smallest ``n <= max_period`` (16) for which every
   sample repeats its n-th predecessor, ``max |P_j - P_{j-n}| <= tol * S``
   over all recorded samples, ``S`` the largest ``|P|`` (the attractor's
   size), ``tol = 1e-3`` by default (a thousand times looser than the
   settle test, so a settled orbit is never missed).
2. Otherwise, with a Lyapunov exponent ``mle`` and its uncertainty ``u``
   (both per sampling period): **chaotic** if ``mle > max(3 u, floor)``;
   **quasi-periodic** if ``|mle| <= max(3 u, floor)`` (zero within its
   uncertainty; ``floor = 0.005`` per period absorbs a vanishing ``u``)
   *and* the Poincare points lie on a curve (:func:`section_dimension`
   below 1.5: a torus cuts the section in a closed curve);
   **unsettled** otherwise: the exponent is significantly negative (the
   motion contracts towards an orbit the transient was too short to reach,
   or of a period above ``max_period``), or it is zero while the points
   fill an area. We say so rather than guess.
3. Without an exponent, a non-periodic point is **non-periodic** (not
   classified further).

The 0-1 test for chaos (Gottwald & Melbourne, SIAM J. Appl. Dyn. Syst. 8,
2009, correlation method) is reported beside as a second opinion: ``K``
near 0 for regular, near 1 for chaotic motion.
"""

from __future__ import annotations

import math

import numpy as np

REGIMES = ("period-n", "quasi-periodic", "chaotic", "unsettled", "failed", "non-periodic")
REGIME_CODES = {name: code for code, name in enumerate(REGIMES)}
PERIOD_TOL = 1e-3
MAX_PERIOD = 16
MLE_FLOOR = 0.005
CURVE_DIMENSION = 1.5  # section points below this dimension lie on a curve


def poincare_period(points: np.ndarray, tol: float = PERIOD_TOL, max_period: int = MAX_PERIOD) -> int:
    """Smallest n with all samples repeating their n-th predecessor within ``tol`` x size, else 0."""
    pts = np.asarray(points, dtype=float)
    if pts.ndim == 1:
        pts = pts[:, None]
    if pts.shape[0] < 2 or not np.all(np.isfinite(pts)):
        return 0
    scale = float(np.abs(pts).max())
    limit = tol * scale
    for n in range(1, min(max_period, pts.shape[0] // 2) + 1):
        if np.abs(pts[n:] - pts[:-n]).max() <= limit:
            return n
    return 0


def section_dimension(points: np.ndarray, q1: float = 0.02, q2: float = 0.1) -> float:
    """Correlation dimension of a set of section points (1: a curve, 2: a filled area).

    The fraction ``C(r)`` of point pairs closer than ``r`` scales as
    ``r**D`` at small ``r`` (Grassberger-Procaccia). With ``r1``, ``r2`` the
    pair distances at the fractions ``q1``, ``q2``,
    ``D = log(q2 / q1) / log(r2 / r1)``. Each coordinate is scaled by its
    spread first. NaN for fewer than 40 points. At a few hundred points it
    is rough (about +-0.2), which is enough to tell a curve from an area.
    """
    pts = np.asarray(points, dtype=float)
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    if pts.shape[0] < 40:
        return math.nan
    spread = pts.std(axis=0)
    pts = pts[:, spread > 0] / spread[spread > 0]
    if pts.shape[1] == 0:
        return 0.0
    i, j = np.triu_indices(pts.shape[0], k=1)
    d = np.sqrt(((pts[i] - pts[j]) ** 2).sum(axis=1))
    r1, r2 = np.quantile(d, [q1, q2])
    if not (r1 > 0 and r2 > r1):
        return math.nan
    return float(math.log(q2 / q1) / math.log(r2 / r1))


def zero_one_test(x: np.ndarray, n_c: int = 100, seed: int = 0) -> float:
    """Gottwald-Melbourne 0-1 test (correlation method, median over ``n_c`` random c in (pi/5, 4 pi/5)).

    ``x`` should be a scalar observable sampled at most once per
    characteristic time (the Poincare samples of one coordinate are).
    Returns K in about [0, 1]; NaN for fewer than 40 samples or a constant series.
    """
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    N = x.size
    if N < 40 or np.ptp(x) == 0.0:
        return math.nan
    x = x - x.mean()
    rng = np.random.default_rng(seed)
    cs = rng.uniform(math.pi / 5, 4 * math.pi / 5, n_c)
    ncut = N // 10
    phase = np.outer(cs, np.arange(1, N + 1))  # (c, samples)
    p = np.cumsum(x * np.cos(phase), axis=1)
    q = np.cumsum(x * np.sin(phase), axis=1)
    ns = np.arange(1, ncut + 1)
    M = np.stack([np.mean((p[:, n:] - p[:, :-n]) ** 2 + (q[:, n:] - q[:, :-n]) ** 2, axis=1) for n in ns], axis=1)
    # subtract the oscillatory term so the correlation sees the growth only
    D = M - np.mean(x * x) * (1 - np.cos(np.outer(cs, ns))) / (1 - np.cos(cs))[:, None]
    dn = ns - ns.mean()
    dD = D - D.mean(axis=1, keepdims=True)
    norm = np.sqrt((dn * dn).sum() * (dD * dD).sum(axis=1))
    ok = norm > 0
    if not ok.any():
        return math.nan
    K = (dD[ok] @ dn) / norm[ok]
    return float(np.median(K))


def classify_motion(points: np.ndarray, mle: float = math.nan, uncertainty: float = math.nan,
                    tol: float = PERIOD_TOL, max_period: int = MAX_PERIOD) -> tuple[str, int]:
    """``(regime, period)`` by the rules of the module docstring; ``period`` is 0 unless period-n."""
    n = poincare_period(points, tol, max_period)
    if n:
        return "period-n", n
    if not math.isfinite(mle):
        return "non-periodic", 0
    margin = max(3.0 * uncertainty if math.isfinite(uncertainty) else 0.0, MLE_FLOOR)
    if mle > margin:
        return "chaotic", 0
    if mle >= -margin and section_dimension(points) < CURVE_DIMENSION:
        return "quasi-periodic", 0
    return "unsettled", 0
