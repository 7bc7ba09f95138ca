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

The 0-1 test for chaos (:func:`zero_one_test`; Gottwald & Melbourne, SIAM
J. Appl. Dyn. Syst. 8:129, 2009, the modified mean-square displacement and
the correlation method) is reported beside as a second opinion: ``K`` near
0 for regular, near 1 for chaotic motion, ``NaN`` (JSON null) where it is
not defined (too few samples, or a series constant within the period
tolerance, such as the Poincare samples of period-1 motion).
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


def poincare_period(points: np.ndarray, tol: float = PERIOD_TOL, max_period: int = MAX_PERIOD, *, floor: float = 0.0,
                    latest: bool = False) -> int:
    """Period n: the smallest ``n <= max_period`` on which the samples repeat their n-th predecessor, else 0.

    The one "does it repeat with period n" test of the package's Python
    code (the compiled loop's twin is
    :func:`rotorrub.dynamics.integrate.settle.settled_period_n`).
    ``max_period`` bounds the period n, a count of sampling periods, not a
    time; sizes ``S`` are floored at ``floor`` (the state's typical
    magnitude: an orbit at the origin has no size of its own).

    * ``latest=False`` (the loose test of rule 1): every sample repeats
      its n-th predecessor, ``max |P_j - P_{j-n}| <= tol * S`` over all
      samples, ``S = max(max |P|, floor)``; ``n <= len / 2``; 0 for fewer
      than 2 samples or a non-finite one.
    * ``latest=True`` (the settle rule of :mod:`.integrate.settle`): for lag
      n the latest ``w = max(2 n, 8)`` samples, each compared with its n-th
      predecessor, ``max |P_j - P_{j-n}| / S <= tol`` with ``S`` over those
      ``w + n`` samples; a shorter lag within ``100 tol`` blocks longer ones
      (a decaying spiral passes lag 2 before lag 1) and too few samples or a
      non-finite mismatch give 0.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim == 1:
        pts = pts[:, None]
    if latest:
        return _latest_period(pts, tol, floor, max_period)
    if pts.shape[0] < 2 or not np.all(np.isfinite(pts)):
        return 0
    limit = tol * max(float(np.abs(pts).max()), floor)
    for n in range(1, min(max_period, pts.shape[0] // 2) + 1):
        if np.abs(pts[n:] - pts[:-n]).max() <= limit:
            return n
    return 0


def _latest_period(samples: np.ndarray, tol: float, floor: float, max_period_n: int) -> int:
    count = samples.shape[0]
    for n in range(1, max_period_n + 1):
        w = max(2 * n, 8)
        if count < w + n:
            return 0
        recent = samples[count - w - n:]
        size = max(float(np.abs(recent).max()), floor)
        r = float(np.abs(recent[n:] - recent[:-n]).max()) / size
        if not math.isfinite(r):
            return 0
        if r <= tol:
            return n
        if r <= 100.0 * tol:
            return 0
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


# Below 400 samples (n_cut = 40 displacements) a periodic series is not told from chaos: a short
# period-3 cycle reads as chaotic (tests/dynamics/test_classify.py holds periods 2-7 regular from 400 on).
ZERO_ONE_MIN_SAMPLES = 400
ZERO_ONE_CUT = 10  # D_c(n) is used for n <= N / ZERO_ONE_CUT (Gottwald & Melbourne's n_cut = N/10)
ZERO_ONE_C_RANGE = (math.pi / 5, 4 * math.pi / 5)  # away from the resonances at c = 0 and c = pi


def zero_one_test(x: np.ndarray, n_c: int = 100, seed: int = 0, tol: float = PERIOD_TOL,
                  min_samples: int = ZERO_ONE_MIN_SAMPLES) -> float:
    """Gottwald-Melbourne 0-1 test for chaos: K near 0 for regular, near 1 for chaotic motion; NaN where undefined.

    As published (Gottwald & Melbourne 2009, SIAM J. Appl. Dyn. Syst. 8:129,
    "On the implementation of the 0-1 test for chaos", section 3), for the
    samples ``phi(j)``, ``j = 1..N`` and a frequency ``c``:

    * translation variables ``p_c(n) = sum_{j<=n} phi(j) cos(j c)``,
      ``q_c(n) = sum_{j<=n} phi(j) sin(j c)``;
    * mean-square displacement ``M_c(n) = 1/(N-n) sum_{j=1}^{N-n}
      [p_c(j+n) - p_c(j)]^2 + [q_c(j+n) - q_c(j)]^2`` for ``n <= N/10``;
    * the modified displacement ``D_c(n) = M_c(n) - V_osc(c, n)`` with the
      oscillatory term ``V_osc = (E phi)^2 (1 - cos n c) / (1 - cos c)``
      removed (``E phi`` the sample mean; the term is exactly the
      displacement of the mean's own walk, which is bounded but would make
      the correlation of a regular series depend on its offset);
    * ``K_c = corr(n, D_c(n))`` over ``n = 1..N/10`` (the correlation method);
    * ``K = median K_c`` over ``n_c`` values of ``c`` drawn uniformly from
      (pi/5, 4 pi/5) by ``numpy.random.default_rng(seed)``: deterministic,
      and the median discards the few ``c`` resonant with a period of the
      signal (a period-3 signal at c = 2 pi / 3 grows like chaos).

    ``K`` tends to 0 for periodic and quasi-periodic, to 1 for chaotic data
    as ``N`` grows; at ``N`` of a few hundred expect about +-0.1. In a sweep
    the period-n points keep only their ``periods`` samples (100 by
    default): K is null there (their regime is known); the non-periodic
    points add their Lyapunov revolutions (300) and get a K.

    Undefined (returns NaN): fewer than ``min_samples`` finite samples
    (default :data:`ZERO_ONE_MIN_SAMPLES`, 400: with fewer, the correlation
    over ``N/10`` displacements reads a period-3 cycle as chaos, K ~ 0.9 at
    ``N = 100``), or a series constant within ``tol`` times its size,
    ``max - min <= tol * max |phi|`` (``tol`` = the period test's
    :data:`PERIOD_TOL`). That is the Poincare series of period-1 motion:
    there the walk is driven by the integrator's round-off alone, which is
    noise, and the test would answer "chaotic" (K ~ 1). Period-n series with
    ``n > 1`` are not constant and give K ~ 0.

    Known limits (Gottwald & Melbourne 2009, section 5): oversampled data
    (many samples per characteristic time, e.g. a dense time series instead
    of the once-per-revolution samples) makes a chaotic signal look regular
    (K ~ 0) at any practical ``N``; pass the Poincare samples. Measurement
    noise added to regular data drives K towards 1 once its walk outgrows
    the bounded regular one.
    """
    x = np.asarray(x, dtype=float).ravel()
    x = x[np.isfinite(x)]
    N = x.size
    if N < min_samples:
        return math.nan
    if np.ptp(x) <= tol * float(np.abs(x).max()):
        return math.nan
    rng = np.random.default_rng(seed)
    cs = rng.uniform(*ZERO_ONE_C_RANGE, n_c)
    ncut = N // ZERO_ONE_CUT
    ns = np.arange(1, ncut + 1)
    phase = np.outer(cs, np.arange(1, N + 1))  # (c, j)
    p = np.cumsum(x * np.cos(phase), axis=1)
    q = np.cumsum(x * np.sin(phase), axis=1)
    M = np.stack([np.mean((p[:, n:] - p[:, :-n]) ** 2 + (q[:, n:] - q[:, :-n]) ** 2, axis=1) for n in ns], axis=1)
    V_osc = x.mean() ** 2 * (1.0 - np.cos(np.outer(cs, ns))) / (1.0 - np.cos(cs))[:, None]
    D = M - V_osc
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
    """``(regime, period_n)`` by the rules of the module docstring; ``period_n`` is 0 unless period-n."""
    period_n = poincare_period(points, tol, max_period)
    if period_n:
        return "period-n", period_n
    if not math.isfinite(mle):
        return "non-periodic", 0
    margin = max(3.0 * uncertainty if math.isfinite(uncertainty) else 0.0, MLE_FLOOR)
    if mle > margin:
        return "chaotic", 0
    if mle >= -margin and section_dimension(points) < CURVE_DIMENSION:
        return "quasi-periodic", 0
    return "unsettled", 0


SETTLE_DRIFT = 0.1  # the halves' centres may differ by this share of the attractor's extent
SETTLE_SPREAD = 2.0  # ... and their extents by at most this factor


def window_settled(points: np.ndarray, tol: float = PERIOD_TOL) -> bool | None:
    """Whether a window of Poincare samples shows motion on its attractor, not a transient still decaying.

    ``True`` when the samples are periodic within ``tol`` (:func:`poincare_period`:
    every sample repeats its n-th predecessor within ``tol`` times the
    attractor's size), or, for non-periodic samples, when the window does not
    drift: split into halves, the halves' centres (per coordinate mean) differ
    by at most :data:`SETTLE_DRIFT` (0.1) of the whole window's extent
    ``E = max_i (max - min)`` and their extents agree within a factor
    :data:`SETTLE_SPREAD` (2). A chaotic or quasi-periodic attractor passes (its halves sample
    the same set); a transient spiralling in or out fails once it shrinks or
    grows by more than 2 over the window. ``None`` (undefined) with a
    non-finite sample (the run failed inside the window) or fewer than 8
    samples.

    What it misses: a decay slower than a factor 2 over the window that is
    still above ``tol``; the classifier then finds no period and, with an
    exponent, calls it unsettled.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim == 1:
        pts = pts[:, None]
    if pts.shape[0] < 8 or not np.all(np.isfinite(pts)):
        return None
    if poincare_period(pts, tol, min(MAX_PERIOD, pts.shape[0] // 2)):
        return True
    extent = float(np.ptp(pts, axis=0).max())
    if extent == 0.0:
        return True
    half = pts.shape[0] // 2
    a, b = pts[:half], pts[-half:]
    drift = float(np.abs(a.mean(axis=0) - b.mean(axis=0)).max()) / extent
    ea, eb = float(np.ptp(a, axis=0).max()), float(np.ptp(b, axis=0).max())
    if ea == 0.0 or eb == 0.0:
        return False
    return drift <= SETTLE_DRIFT and 1.0 / SETTLE_SPREAD <= eb / ea <= SETTLE_SPREAD
