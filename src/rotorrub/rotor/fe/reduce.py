"""Craig-Bampton reduction of a finite-element rotor, its nonlinear nodes kept physical.

The degrees of freedom left after the rigid supports and the static
condensation of the massless ones (:func:`rotorrub.rotor.fe.assembly.reduced`)
split into *boundary* ones ``b`` (the x, y of every node a nonlinear force
acts on, and of the nodes asked to stay physical) and *interior* ones ``i``.
The Craig-Bampton basis (Craig & Bampton 1968)

    q = [q_i; q_b] = [[Phi, Psi], [0, I]] [eta; q_b],    Psi = -K_ii^-1 K_ib

keeps the boundary coordinates themselves (so the contact and film laws see
physical displacements, exactly), the static constraint modes ``Psi`` and
the fixed-interface modes ``Phi`` (``K_ii phi = w^2 M_ii phi``) whose
frequency ``w`` lies below the cut-off [rad/s].

Contract: the basis is built once per machine, from ``M`` and the symmetric
part of ``K`` at rest (bearings at 0 rad/s), so the state layout does not
depend on the speed; at each speed the speed-dependent ``M, C + Omega G, K``
are projected on it (a Ritz basis: any basis is valid, the cut-off sets the
accuracy). With a cut-off above every interior frequency the basis spans
the whole space and the reduced model is the full one to rounding. Static
loads on the boundary are represented exactly (the constraint modes).
What the basis cannot represent is the dynamics of the dropped modes: an
orbit the reduced model finds stable may be unstable through them (a rubbing
rotor without material damping, docs/guide/own-rotor.md "The cut-off and its
convergence"); ``floquet`` at a higher cut-off tells.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import eigh

from ..params.schema import ParameterError


@dataclass(frozen=True)
class Basis:
    """``T`` (n_kept x R): kept degrees of freedom = T @ generalised coordinates; ``physical[k]``: the kept-DOF index of
    generalised coordinate k when it is a physical one (boundary), else -1; ``frequencies`` [rad/s] of the kept modes,
    and of the dropped ones (``dropped``)."""

    T: np.ndarray
    physical: np.ndarray
    frequencies: np.ndarray
    dropped: np.ndarray


def identity(n: int) -> Basis:
    """No reduction: every kept degree of freedom is a coordinate."""
    return Basis(np.eye(n), np.arange(n), np.zeros(0), np.zeros(0))


def craig_bampton(M: np.ndarray, K: np.ndarray, boundary: list[int], cutoff: float,
                  loads: np.ndarray | None = None) -> Basis:
    """The Craig-Bampton basis (module docs) of ``M``, ``K`` (n x n on the kept degrees of freedom) with the
    ``boundary`` indices kept physical and fixed-interface modes below ``cutoff`` [rad/s].

    ``loads`` (n x k): load patterns acting on interior degrees of freedom (gravity, distributed weight): for each,
    its static response with the boundary held, M-orthogonalised against the kept modes, is added to the basis
    (a residual attachment vector), so the static response to it is exact however low the cut-off.
    Generalised coordinates: the kept modes first (by frequency), then the attachment vectors, then the boundary
    ones in the order given.
    """
    n = M.shape[0]
    b = list(boundary)
    i = [k for k in range(n) if k not in set(b)]
    Ks = 0.5 * (K + K.T)
    if not i:
        return Basis(np.eye(n)[:, b], np.array(b), np.zeros(0), np.zeros(0))
    Kii = Ks[np.ix_(i, i)]
    try:
        Psi = -np.linalg.solve(Kii, Ks[np.ix_(i, b)]) if b else np.zeros((len(i), 0))
        w2, Phi = eigh(Kii, M[np.ix_(i, i)])
    except (np.linalg.LinAlgError, ValueError) as exc:
        raise ParameterError("reduction: the rotor with its nonlinear nodes held is not supported elsewhere (the interior "
                             f"stiffness is singular: {exc}); give it a bearing or use --set reduction=none") from None
    w = np.sqrt(np.clip(w2, 0.0, None))
    keep = w < cutoff
    modes = Phi[:, keep]
    Mii = M[np.ix_(i, i)]
    extra = []
    for f in ([] if loads is None else np.asarray(loads, float).reshape(n, -1).T):
        v = np.linalg.solve(Kii, f[i])
        for u in [*modes.T, *extra]:  # M-orthogonal to what is kept (Gram-Schmidt, twice for rounding)
            v = v - (u @ Mii @ v) / (u @ Mii @ u) * u
        for u in [*modes.T, *extra]:
            v = v - (u @ Mii @ v) / (u @ Mii @ u) * u
        norm = np.sqrt(v @ Mii @ v)
        if norm > 1e-8 * np.sqrt(np.linalg.solve(Kii, f[i]) @ Mii @ np.linalg.solve(Kii, f[i])) and norm > 0:
            extra.append(v / norm)
    if extra:
        modes = np.column_stack([modes, *extra])
    m = modes.shape[1]
    T = np.zeros((n, m + len(b)))
    T[np.ix_(i, range(m))] = modes
    T[np.ix_(i, range(m, m + len(b)))] = Psi
    T[b, range(m, m + len(b))] = 1.0
    physical = np.array([-1] * m + b, dtype=int)
    return Basis(T, physical, np.concatenate([w[keep], np.full(len(extra), np.nan)]), w[~keep])
