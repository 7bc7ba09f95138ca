"""A Rayleigh-Ritz basis for the lowest modes of a second-order system ``M q'' + D q' + K q = 0``.

Generic matrix code (any rotor: the finite-element rotor's Campbell diagram
uses it). The basis spans

1. the lowest ``n_modes`` undamped, non-gyroscopic modes ``phi`` of
   ``sym(K) phi = w^2 M phi`` (``sym(K) = (K + K^T)/2``: cross-coupled
   stiffness left out of the basis, kept in the projected problem);
2. static correction vectors ``S^-1 F`` for each column of ``F``: the
   deflection under a unit load at each bearing's degrees of freedom (so a
   bearing's stiffness and damping, local terms, can change the modes
   without leaving the basis), and the modal-truncation augmentation
   vectors ``S^-1 G phi`` (and ``S^-1 C phi``) of the modes (the first-order
   correction of the modes by the gyroscopic and damping terms: Dickens,
   Nakagawa & Wittbrodt 1997, "A critique of mode acceleration and modal
   truncation augmentation methods", J. Sound Vib. 199(1));

with ``S = sym(K) + sigma M`` (``sigma = 0`` where ``sym(K)`` is positive
definite; else a shift to the basis's top, so that a free-free rotor or a
negative stiffness still has a static solve). The basis is returned
M-orthonormal (``P^T M P = I``), so the projected state matrix needs no
mass solve. Columns that are linearly dependent (a QR pivot below 1e-10 of the
first, columns of unit M-norm) are dropped.
"""

from __future__ import annotations

import numpy as np
from scipy import linalg

_DEPENDENT = 1e-10  # a pivot of the QR below this share of the first: a dependent column, dropped


def symmetric(K: np.ndarray) -> np.ndarray:
    """``(K + K^T)/2``."""
    return 0.5 * (K + K.T)


def undamped_modes(M: np.ndarray, K: np.ndarray, n_modes: int) -> tuple[np.ndarray, np.ndarray]:
    """The lowest ``n_modes`` eigenpairs ``(w^2 [1/s^2], phi)`` of ``sym(K) phi = w^2 M phi`` (M symmetric positive definite)."""
    n = min(n_modes, M.shape[0])
    return linalg.eigh(symmetric(K), M, subset_by_index=[0, n - 1])


def static_solver(M: np.ndarray, K: np.ndarray, w2: np.ndarray):
    """``b -> S^-1 b`` with ``S = sym(K) + sigma M`` (module docs); ``w2``: the basis's squared frequencies, lowest first."""
    Ks = symmetric(K)
    top = float(max(abs(w2[-1]), 1.0))
    sigma = 0.0 if w2[0] > 1e-8 * top else top - float(w2[0])  # singular or indefinite: shift to the basis's top
    factor = linalg.cho_factor(Ks + sigma * M)
    return lambda b: linalg.cho_solve(factor, b)


def m_orthonormal(M: np.ndarray, K: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """An M-orthonormal basis of the span of ``Q``'s columns (dependent ones dropped), ordered by Rayleigh quotient of sym(K).

    Householder QR with column pivoting of ``L^T Q`` (``M = L L^T``): ``P^T M P = I`` to rounding, which the projected
    state matrix relies on (a Gram-matrix orthonormalisation loses it to the square of the columns' condition number).
    """
    L = linalg.cholesky(M, lower=True)
    Z = L.T @ (Q / np.maximum(np.sqrt(np.einsum("ij,ij->j", Q, M @ Q)), 1e-300))  # unit M-norm columns: a fair dependence test
    U, R, _ = linalg.qr(Z, mode="economic", pivoting=True)
    r = np.abs(np.diag(R))
    P = linalg.solve_triangular(L.T, U[:, r > _DEPENDENT * r[0]], lower=False)
    _, W = linalg.eigh(P.T @ symmetric(K) @ P)  # Ritz vectors of the undamped problem; W orthogonal keeps P^T M P = I
    return P @ W


def ritz_basis(M: np.ndarray, K: np.ndarray, n_modes: int, loads: np.ndarray, couplings: list[np.ndarray]) -> np.ndarray:
    """The M-orthonormal basis of the module docs (n x m, m <= n).

    ``n_modes``: undamped modes kept; ``loads`` (n x k): unit loads whose
    static deflections join the basis (the bearings' degrees of freedom);
    ``couplings``: matrices ``X`` (the gyroscopic ``G``, a damping ``C``)
    whose augmentation vectors ``S^-1 X phi`` join it.
    """
    w2, phi = undamped_modes(M, K, n_modes)
    if phi.shape[1] >= M.shape[0]:
        return m_orthonormal(M, K, phi)  # the whole space already
    solve = static_solver(M, K, w2)
    parts = [phi, solve(loads)] + [solve(X @ phi) for X in couplings if np.any(X)]
    return m_orthonormal(M, K, np.hstack([p for p in parts if p.size]))


def modal_state_matrix(Kr: np.ndarray, Dr: np.ndarray) -> np.ndarray:
    """State matrix [1/s] of ``u = (r, r')`` for ``r'' + Dr r' + Kr r = 0`` (an M-orthonormal basis: unit mass)."""
    m = Kr.shape[0]
    A = np.zeros((2 * m, 2 * m))
    A[:m, m:] = np.eye(m)
    A[m:, :m] = -Kr
    A[m:, m:] = -Dr
    return A


__all__ = ["m_orthonormal", "modal_state_matrix", "ritz_basis", "static_solver", "symmetric", "undamped_modes"]
