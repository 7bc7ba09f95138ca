"""Counting the distinct points of a Poincare section (any system)."""

from __future__ import annotations

import numpy as np


def distinct_points(points: np.ndarray, tol: float) -> int:
    """Number of clusters among ``points`` (shape (samples, dims)) at distance ``tol``.

    A point starts a new cluster when no earlier cluster representative lies
    within ``tol`` (max-norm); rows with non-finite entries are skipped.
    Unlike rounding to a grid, two points a hair apart are never split.
    A period-n orbit gives n; quasi-periodic or chaotic motion gives about
    as many as there are samples.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim == 1:
        pts = pts[:, None]
    pts = pts[np.all(np.isfinite(pts), axis=1)]
    if len(pts) == 0:
        return 0
    near = np.abs(pts[:, None, :] - pts[None, :, :]).max(axis=2) <= tol  # (samples, samples)
    covered = np.zeros(len(pts), dtype=bool)  # within tol of a representative found so far
    count = 0
    for i in range(len(pts)):
        if not covered[i]:
            count += 1
            covered |= near[i]
    return count
