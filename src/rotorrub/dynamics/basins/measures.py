"""Ensembles of starts and what is measured on their assignment (any system).

* :func:`grid_starts`, :func:`box_starts`: starts on a grid in a slice of
  chosen coordinates, or uniform at random in a box (seeded).
* :func:`basin_fractions`: share of starts per attractor, with the binomial
  standard error ``sqrt(f (1 - f) / N)`` and the 95 % Wilson score interval
  (:func:`wilson_interval`; both exact in their assumptions for independent
  uniform samples, on a grid only nominal figures, the grid is not random).
  The Wilson interval is the one to read at a share of 0 or 1, where the
  standard error is 0 while ``N`` starts only bound the share to about
  ``3.8 / N``. Unresolved and failed starts are their own shares, so all
  sum to 1; :func:`status_counts` says how the failed ones failed.
* :func:`basin_entropy`: Daza, Wagemakers, Georgeot, Guery-Odelin and
  Sanjuan, Sci. Rep. 6:31416 (2016). The image is tiled with boxes of
  ``eps x eps`` pixels (incomplete boxes at the far edges dropped); in box
  i with shares ``p_ij`` of the outcomes j, the Gibbs entropy is
  ``S_i = sum_j p_ij ln(1 / p_ij)``. Basin entropy ``S_b`` is the mean of
  ``S_i`` over all boxes, boundary basin entropy ``S_bb`` the mean over the
  boxes with more than one outcome. ``S_bb > ln 2`` is their sufficient
  condition for a fractal boundary. Every label (attractors, unresolved,
  failed) counts as an outcome.
* :func:`perturbed_starts`: disturbances of a given size about points of an
  attractor, for its basin stability (the share of them that return).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .attractors import Attractor
from .mapper import FAILED, UNRESOLVED

LN2 = math.log(2.0)


def grid_starts(base: np.ndarray, axes: Sequence[tuple[int, np.ndarray]]) -> tuple[np.ndarray, tuple[int, ...]]:
    """Starts on the grid of ``axes`` = ((state index, values), ...), other states from ``base``.

    Returns ``(starts, shape)``: starts (prod(shape), states) in C order of
    the axes (the last axis varies fastest), shape the lengths of the axes.
    """
    base = np.asarray(base, dtype=float)
    values = [np.asarray(v, dtype=float) for _, v in axes]
    mesh = np.meshgrid(*values, indexing="ij")
    starts = np.tile(base, (mesh[0].size, 1)) if values else base[None, :].copy()
    for (index, _), m in zip(axes, mesh, strict=True):
        starts[:, index] = m.ravel()
    return starts, tuple(v.size for v in values)


def box_starts(base: np.ndarray, box: Sequence[tuple[int, float, float]], samples: int, seed: int | None) -> np.ndarray:
    """``samples`` starts uniform in the box ((state index, lo, hi), ...), others from ``base``."""
    rng = np.random.default_rng(seed)
    starts = np.tile(np.asarray(base, dtype=float), (int(samples), 1))
    for index, lo, hi in box:
        starts[:, index] = rng.uniform(lo, hi, int(samples))
    return starts


WILSON_Z = 1.959963984540054  # two-sided 95 % normal quantile


def wilson_interval(count: int, n: int, z: float = WILSON_Z) -> tuple[float, float]:
    """Wilson score interval of a binomial share ``count / n`` (95 % for the default ``z``); NaNs for ``n = 0``.

    ``(f + z^2 / 2n -+ z sqrt(f (1 - f) / n + z^2 / 4n^2)) / (1 + z^2 / n)``:
    unlike ``f -+ z se`` it stays inside [0, 1] and does not shrink to a
    point at ``f = 0`` or 1 (Wilson, J. Am. Stat. Assoc. 22:209, 1927).
    """
    if n <= 0:
        return math.nan, math.nan
    f = count / n
    z2 = z * z
    centre = (f + z2 / (2 * n)) / (1 + z2 / n)
    half = z * math.sqrt(f * (1 - f) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    # Exact at the ends: there the formula's bound is 0 or 1 only up to round-off.
    low = 0.0 if count <= 0 else max(0.0, centre - half)
    high = 1.0 if count >= n else min(1.0, centre + half)
    return low, high


@dataclass(frozen=True)
class Fraction:
    """Share of the starts, its standard error and its 95 % Wilson interval ``[low, high]`` (module docstring)."""

    fraction: float
    uncertainty: float
    count: int
    low: float = math.nan
    high: float = math.nan


def _share(count: int, n: int) -> Fraction:
    f = count / n if n else math.nan
    low, high = wilson_interval(count, n)
    return Fraction(f, math.sqrt(f * (1.0 - f) / n) if n else math.nan, count, low, high)


def basin_fractions(labels: np.ndarray, ids: Sequence[int]) -> dict[int, Fraction]:
    """Per attractor id, and for :data:`UNRESOLVED` and :data:`FAILED`: share of ``labels``; they sum to 1."""
    labels = np.asarray(labels).ravel()
    n = labels.size
    out = {i: _share(int(np.sum(labels == i)), n) for i in ids}
    out[UNRESOLVED] = _share(int(np.sum(labels == UNRESOLVED)), n)
    out[FAILED] = _share(int(np.sum(labels == FAILED)), n)
    return out


def status_counts(labels: np.ndarray, status: Sequence[str], label: int = FAILED) -> dict[str, int]:
    """How many starts with ``label`` (default :data:`FAILED`) ended with each integrator status, by status."""
    labels = np.asarray(labels).ravel()
    status = np.asarray(status, dtype=object).ravel()
    names, counts = np.unique(status[labels == label].astype(str), return_counts=True)
    return {str(k): int(c) for k, c in zip(names, counts, strict=True)}


@dataclass(frozen=True)
class Entropy:
    """Basin entropy ``S_b`` and boundary basin entropy ``S_bb`` (nats) over boxes of ``eps`` pixels."""

    basin: float
    boundary: float
    eps: int
    boxes: int
    boundary_boxes: int

    @property
    def fractal_boundary(self) -> bool:
        """Daza et al.'s sufficient condition ``S_bb > ln 2`` (False does not prove a smooth boundary)."""
        return self.boundary > LN2


def basin_entropy(image: np.ndarray, eps: int = 5) -> Entropy:
    """:class:`Entropy` of a 2-D label image (module docstring). Raises ValueError for ``eps`` < 1
    or an image smaller than one box."""
    img = np.asarray(image)
    if img.ndim != 2:
        raise ValueError(f"basin entropy needs a 2-D image, got shape {img.shape}")
    if isinstance(eps, bool) or int(eps) != eps or eps < 1:
        raise ValueError(f"eps: must be an integer >= 1 pixel, got {eps!r}")
    eps = int(eps)
    ny, nx = img.shape[0] // eps, img.shape[1] // eps
    if ny == 0 or nx == 0:
        raise ValueError(f"eps: {eps} pixels is larger than the image {img.shape}")
    boxes = img[: ny * eps, : nx * eps].reshape(ny, eps, nx, eps).transpose(0, 2, 1, 3).reshape(ny * nx, eps * eps)
    entropies = np.empty(boxes.shape[0])
    mixed = np.zeros(boxes.shape[0], dtype=bool)
    for i, box in enumerate(boxes):
        _, counts = np.unique(box, return_counts=True)
        p = counts / box.size
        entropies[i] = float(-(p * np.log(p)).sum())
        mixed[i] = counts.size > 1
    s_b = float(entropies.mean())
    s_bb = float(entropies[mixed].mean()) if mixed.any() else 0.0
    return Entropy(s_b, s_bb, eps, int(boxes.shape[0]), int(mixed.sum()))


def perturbed_starts(attractor: Attractor, size: float, samples: int, seed: int | None,
                     coords: Sequence[int] | None = None) -> np.ndarray:
    """``samples`` states: a random stored point of ``attractor`` plus a disturbance uniform in
    ``[-size, size]`` on each of ``coords`` (default all), in the state's units."""
    rng = np.random.default_rng(seed)
    pts = attractor.points
    starts = pts[rng.integers(0, pts.shape[0], int(samples))].copy()
    idx = list(range(pts.shape[1])) if coords is None else list(coords)
    starts[:, idx] += rng.uniform(-size, size, (int(samples), len(idx)))
    return starts


def stability(labels: np.ndarray, target: int) -> Fraction:
    """Basin stability: share of the perturbed starts' ``labels`` equal to ``target``, with its error."""
    labels = np.asarray(labels).ravel()
    return _share(int(np.sum(labels == target)), labels.size)
