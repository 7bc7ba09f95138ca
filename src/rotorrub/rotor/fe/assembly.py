"""The finite-element rotor: shaft elements, disks, bearings and seals, unbalances; global matrices.

Global degrees of freedom: node ``i`` (0-based, left to right) owns
``4 i + (0, 1, 2, 3)`` = ``(x, y, alpha, beta)`` (:mod:`rotorrub.rotor.fe.elements`).
The rotor obeys

    M q'' + (C(Omega) + Omega G) q' + K(Omega) q = f(t)

with ``M`` [kg ...] the shaft elements' and disks' mass, ``G`` their
gyroscopic matrix (per rad/s of speed), ``C`` the shaft's proportional
damping (``alpha M_e + beta K_e`` per element) plus the bearings' damping,
``K`` the shaft's stiffness plus the bearings' stiffness, the bearing
coefficients evaluated at the shaft speed ``Omega`` [rad/s]. A bearing or
seal at node ``n`` adds, on the node's ``(x, y)``,

    [[kxx, kxy], [kyx, kyy]] [N/m]   and   [[cxx, cxy], [cyx, cyy]] [N s/m]

(the force on the shaft is ``-K d - C d'``, the convention of ROSS and of
:mod:`rotorrub.rotor.linear.coefficients`), each coefficient a constant or a
table against speed (``frequency`` [rad/s]). A rigid bearing pins the
node's ``x, y`` (those degrees of freedom are removed). Degrees of freedom
without mass, damping or gyroscopic terms (a massless shaft's rotations)
are condensed out statically (Guyan), which is exact for them.

An unbalance ``(node, magnitude [kg m], phase [rad])`` is the force
``f = Re(F e^{i Omega t})`` on the node with ``Fx = m e Omega^2 e^{i phase}``,
``Fy = -i Fx``: a force along +x at ``t = 0`` for phase 0, turning from +x
towards +y with the shaft (as ROSS's ``run_unbalance_response``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from ..params.schema import ParameterError
from .elements import Disk, ShaftElement

COEFFICIENTS = ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")
DOF_NAMES = ("x", "y", "alpha", "beta")


@dataclass(frozen=True)
class Bearing:
    """A linear bearing or seal at node ``n``: the eight coefficients [N/m, N s/m], each constant or tabulated.

    ``coefficients`` maps each name of :data:`COEFFICIENTS` to a tuple of
    values: one value (a constant) or one per entry of ``frequency``
    [rad/s] (a table against shaft speed). ``interpolation``: ``"linear"``
    (rotorrub's files: linear between the table's speeds, held at its end
    values outside it) or ``"ross"`` (ROSS's own: scipy's
    ``UnivariateSpline`` of the table with its default smoothing, quadratic or
    linear ``interp1d`` for 3 or 2 entries, extrapolated), so that a ROSS
    file gives ROSS's numbers. ``rigid``: the node is pinned (no coefficients).
    """

    n: int
    coefficients: dict[str, tuple[float, ...]]
    frequency: tuple[float, ...] | None = None
    interpolation: str = "linear"
    rigid: bool = False
    name: str = ""
    _splines: dict = field(default_factory=dict, compare=False, repr=False)

    def at(self, speed: float) -> dict[str, float]:
        """The eight coefficients at ``speed`` [rad/s]."""
        out = {}
        for name in COEFFICIENTS:
            values = self.coefficients.get(name, (0.0,))
            if len(values) == 1:
                out[name] = float(values[0])
                continue
            f = np.asarray(self.frequency, dtype=float)
            if self.interpolation == "linear":
                out[name] = float(np.interp(speed, f, values))
                continue
            spline = self._splines.get(name)
            if spline is None:
                spline = _ross_interpolant(f, np.asarray(values, dtype=float))
                self._splines[name] = spline
            out[name] = float(spline(speed))
        return out

    def matrices(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """``(K, C)`` 2 x 2 on the node's ``(x, y)`` at ``speed`` [rad/s]."""
        c = self.at(speed)
        return (np.array([[c["kxx"], c["kxy"]], [c["kyx"], c["kyy"]]]),
                np.array([[c["cxx"], c["cxy"]], [c["cyx"], c["cyy"]]]))


def _ross_interpolant(f: np.ndarray, v: np.ndarray):
    """ROSS 2.x's interpolant of a coefficient table (``BearingElement._process_coefficient``)."""
    import warnings

    from scipy import interpolate

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return interpolate.UnivariateSpline(f, v)
    except Exception:  # noqa: BLE001 - scipy raises a bare error for fewer than 4 points, as ROSS catches it
        return interpolate.interp1d(f, v, kind=len(f) - 1, fill_value="extrapolate")


@dataclass(frozen=True)
class Unbalance:
    """An unbalance at ``node``: ``magnitude`` [kg m] (mass times eccentricity), ``phase`` [rad] (module docs)."""

    node: int
    magnitude: float
    phase: float


@dataclass(frozen=True)
class FERotor:
    """A lateral finite-element rotor (module docs): shaft ``elements``, ``disks``, ``bearings``, ``unbalances``.

    Build it with :func:`build_rotor` (which checks it) or read it from a
    file with :func:`rotorrub.rotor.fe.files.load_rotor`. ``source`` names
    where it came from (shown in messages and stored results).
    """

    elements: tuple[ShaftElement, ...]
    disks: tuple[Disk, ...] = ()
    bearings: tuple[Bearing, ...] = ()
    unbalances: tuple[Unbalance, ...] = ()
    source: str = ""

    @property
    def n_nodes(self) -> int:
        return max(e.n for e in self.elements) + 2

    @property
    def n_dof(self) -> int:
        return 4 * self.n_nodes

    @property
    def nodes_pos(self) -> np.ndarray:
        """Axial position of each node [m] from the left end."""
        lengths = {}
        for e in self.elements:
            lengths.setdefault(e.n, e.L)
        return np.concatenate([[0.0], np.cumsum([lengths[i] for i in range(self.n_nodes - 1)])])

    @property
    def mass(self) -> float:
        """Total mass [kg] of shaft and disks."""
        return sum(e.mass for e in self.elements) + sum(d.m for d in self.disks)

    def _shaft(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        n = self.n_dof
        M, K, C, G = (np.zeros((n, n)) for _ in range(4))
        for e in self.elements:
            i = slice(4 * e.n, 4 * e.n + 8)
            Me, Ke = e.M(), e.K()
            M[i, i] += Me
            K[i, i] += Ke
            C[i, i] += e.alpha * Me + e.beta * Ke
            G[i, i] += e.G()
        for d in self.disks:
            i = slice(4 * d.n, 4 * d.n + 4)
            M[i, i] += d.M()
            G[i, i] += d.G()
        return M, K, C, G

    def matrices(self, speed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Global ``(M, C, G, K)`` at ``speed`` [rad/s] (bearings evaluated there; rigid bearings not yet removed)."""
        cache = self.__dict__.get("_shaft_cache")
        if cache is None:
            cache = self._shaft()
            object.__setattr__(self, "_shaft_cache", cache)
        M, K0, C0, G = cache
        K, C = K0.copy(), C0.copy()
        for b in self.bearings:
            if b.rigid:
                continue
            Kb, Cb = b.matrices(speed)
            i = [4 * b.n, 4 * b.n + 1]
            K[np.ix_(i, i)] += Kb
            C[np.ix_(i, i)] += Cb
        return M, C, G, K

    def unbalance_force(self, speed: float, unbalances: tuple[Unbalance, ...] | None = None) -> np.ndarray:
        """Complex force amplitudes [N] on every degree of freedom at ``speed`` [rad/s] (module docs)."""
        F = np.zeros(self.n_dof, complex)
        for u in self.unbalances if unbalances is None else unbalances:
            f = u.magnitude * speed**2 * np.exp(1j * u.phase)
            F[4 * u.node] += f
            F[4 * u.node + 1] += -1j * f
        return F

    def reduction(self) -> Reduction:
        """Which degrees of freedom are pinned, condensed (massless) and kept (cached)."""
        red = self.__dict__.get("_reduction")
        if red is None:
            red = _reduction(self)
            object.__setattr__(self, "_reduction", red)
        return red

    def with_bearings(self, bearings: tuple[Bearing, ...]) -> FERotor:
        """The same rotor on other bearings."""
        return FERotor(self.elements, self.disks, tuple(bearings), self.unbalances, self.source)


@dataclass(frozen=True)
class Reduction:
    """Index sets [global DOF numbers]: ``pinned`` (rigid bearings), ``massless`` (condensed), ``kept`` (the dynamic ones)."""

    pinned: np.ndarray
    massless: np.ndarray
    kept: np.ndarray


def _reduction(rotor: FERotor) -> Reduction:
    M, C, G, _ = rotor.matrices(0.0)
    n = rotor.n_dof
    pinned = sorted({4 * b.n + k for b in rotor.bearings if b.rigid for k in (0, 1)})
    free = [i for i in range(n) if i not in set(pinned)]
    scale = max(float(np.max(np.abs(M))), 1e-300)
    massless = []
    for i in free:
        if np.all(np.abs(M[i, free]) <= 1e-14 * scale):
            massless.append(i)
    # Damping that stays constant (shaft's proportional damping) or the gyroscopic matrix on a massless DOF cannot be condensed.
    bearing_dofs = {4 * b.n + k for b in rotor.bearings if not b.rigid for k in (0, 1)}
    for i in massless:
        if np.any(C[i, free] != 0) or np.any(G[i, free] != 0) or i in bearing_dofs and _has_damping(rotor, i):
            node, dof = divmod(i, 4)
            raise ParameterError(f"node {node}: its {DOF_NAMES[dof]} has no mass but carries damping or gyroscopic terms; "
                                 "give the node mass (a disk, a shaft with density) or drop the damping there")
    kept = [i for i in free if i not in set(massless)]
    if not kept:
        raise ParameterError("rotor: no degree of freedom has mass; give the shaft a density or add a disk")
    return Reduction(np.array(pinned, int), np.array(massless, int), np.array(kept, int))


def _has_damping(rotor: FERotor, i: int) -> bool:
    node, dof = divmod(i, 4)
    for b in rotor.bearings:
        if b.n == node and not b.rigid:
            names = ("cxx", "cxy") if dof == 0 else ("cyx", "cyy")
            if any(v != 0 for nm in names for v in b.coefficients.get(nm, (0.0,))):
                return True
    return False


def reduced(rotor: FERotor, speed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(M, C, G, K, T)`` on the kept degrees of freedom at ``speed`` [rad/s], with ``T`` (n_dof x n_kept) mapping them back
    to every degree of freedom (pinned ones 0, massless ones by static condensation)."""
    M, C, G, K = rotor.matrices(speed)
    r = rotor.reduction()
    m, s = r.kept, r.massless
    T = np.zeros((rotor.n_dof, len(m)))
    T[m, np.arange(len(m))] = 1.0
    Kr = K[np.ix_(m, m)]
    if len(s):
        Kss = K[np.ix_(s, s)]
        X = -np.linalg.solve(Kss, K[np.ix_(s, m)])  # q_s = X q_m
        Kr = Kr + K[np.ix_(m, s)] @ X
        T[s, :] = X
    return M[np.ix_(m, m)], C[np.ix_(m, m)], G[np.ix_(m, m)], Kr, T


def state_matrix(rotor: FERotor, speed: float) -> tuple[np.ndarray, np.ndarray]:
    """The first-order state matrix ``A`` [1/s] of ``u = (q, q')`` on the kept degrees of freedom at ``speed`` [rad/s],
    and the map ``T`` of :func:`reduced`."""
    M, C, G, K, T = reduced(rotor, speed)
    n = M.shape[0]
    Minv_K = np.linalg.solve(M, K)
    Minv_D = np.linalg.solve(M, C + speed * G)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :n] = -Minv_K
    A[n:, n:] = -Minv_D
    return A, T


def harmonic_response(rotor: FERotor, speed: float, F: np.ndarray) -> np.ndarray:
    """Complex amplitudes [m, rad] of every degree of freedom under the synchronous force ``F`` [N] at ``speed`` [rad/s]:
    ``(K - Omega^2 M + i Omega (C + Omega G)) q = F`` (massless degrees of freedom condensed, pinned ones 0)."""
    M, C, G, K = rotor.matrices(speed)
    r = rotor.reduction()
    free = np.concatenate([r.kept, r.massless]).astype(int)
    Z = K - speed**2 * M + 1j * speed * (C + speed * G)
    q = np.zeros(rotor.n_dof, complex)
    q[free] = np.linalg.solve(Z[np.ix_(free, free)], F[free])
    return q


def build_rotor(elements: Iterable[ShaftElement], disks: Iterable[Disk] = (), bearings: Iterable[Bearing] = (),
                unbalances: Iterable[Unbalance] = (), source: str = "rotor") -> FERotor:
    """A checked :class:`FERotor`: node numbers exist, the shaft is connected, sizes are positive.

    Raises :class:`~rotorrub.rotor.params.ParameterError` with one line naming the element and field.
    """
    elements = tuple(sorted(elements, key=lambda e: e.n))
    disks, bearings, unbalances = tuple(disks), tuple(bearings), tuple(unbalances)
    if not elements:
        raise ParameterError(f"{source}: no shaft elements; a rotor needs at least one")
    last = max(e.n for e in elements)
    lengths: dict[int, float] = {}
    for e in elements:
        where = f"{source}: shaft element n={e.n}"
        if e.n < 0:
            raise ParameterError(f"{where}: n must be >= 0 (nodes are numbered from 0, left to right)")
        for key in ("L", "idl", "odl", "idr", "odr", "alpha", "beta"):
            v = getattr(e, key)
            if not (isinstance(v, (int, float)) and math.isfinite(v)):
                raise ParameterError(f"{where}: {key} must be a finite number, got {v!r}")
        if e.L <= 0:
            raise ParameterError(f"{where}: L must be > 0 m, got {e.L:g}")
        for key in ("idl", "idr", "odl", "odr"):
            if getattr(e, key) < 0:
                raise ParameterError(f"{where}: {key} must be >= 0 m (a diameter), got {getattr(e, key):g}")
        for side, i, o in (("left", e.idl, e.odl), ("right", e.idr, e.odr)):
            if not o > i:
                raise ParameterError(f"{where}: the outer diameter must exceed the inner one at the {side} end, got {o:g} <= {i:g} m")
        if e.alpha < 0 or e.beta < 0:
            raise ParameterError(f"{where}: alpha and beta (proportional damping) must be >= 0")
        mat = e.material
        if not (mat.rho >= 0 and math.isfinite(mat.rho)):
            raise ParameterError(f"{where}: material {mat.name!r}: rho must be >= 0 kg/m^3, got {mat.rho!r}")
        if not (mat.E > 0 and math.isfinite(mat.E)):
            raise ParameterError(f"{where}: material {mat.name!r}: E must be > 0 Pa, got {mat.E!r}")
        if not (mat.G > 0 and math.isfinite(mat.G)):
            raise ParameterError(f"{where}: material {mat.name!r}: G must be > 0 Pa, got {mat.G!r}")
        if e.n in lengths and abs(lengths[e.n] - e.L) > 1e-12 * e.L:
            raise ParameterError(f"{where}: elements side by side at one node need the same L ({lengths[e.n]:g} and {e.L:g} m)")
        lengths.setdefault(e.n, e.L)
    missing = [i for i in range(last + 1) if i not in lengths]
    if missing:
        raise ParameterError(f"{source}: no shaft element starts at node {missing[0]}; the shaft must be connected "
                             f"(elements n = 0..{last}, each from node n to n + 1)")
    n_nodes = last + 2

    def check_node(n, what: str) -> None:
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 0 <= n < n_nodes:
            raise ParameterError(f"{source}: {what}: node {n!r} does not exist (nodes 0..{n_nodes - 1})")

    for d in disks:
        check_node(d.n, f"disk at node {d.n}")
        for key in ("m", "Id", "Ip"):
            v = getattr(d, key)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise ParameterError(f"{source}: disk at node {d.n}: {key} must be a finite number >= 0, got {v!r}")
    for b in bearings:
        check_node(b.n, f"bearing {b.name or ''} at node {b.n}".replace("  ", " "))
        _check_bearing(b, source)
    for u in unbalances:
        check_node(u.node, f"unbalance at node {u.node}")
        if not (math.isfinite(u.magnitude) and u.magnitude >= 0):
            raise ParameterError(f"{source}: unbalance at node {u.node}: magnitude must be >= 0 kg m, got {u.magnitude!r}")
        if not math.isfinite(u.phase):
            raise ParameterError(f"{source}: unbalance at node {u.node}: phase must be a finite angle, got {u.phase!r}")
    rotor = FERotor(elements, tuple(disks), tuple(bearings), tuple(unbalances), source)
    rotor.reduction()  # a massless node with damping is refused now, not at the first speed
    return rotor


def _check_bearing(b: Bearing, source: str) -> None:
    where = f"{source}: bearing {b.name + ' ' if b.name else ''}at node {b.n}"
    if b.rigid:
        return
    f = b.frequency
    if f is not None:
        if len(f) < 2:
            raise ParameterError(f"{where}: frequency needs at least two speeds for a table (a constant needs no frequency)")
        if not all(math.isfinite(v) for v in f) or np.any(np.diff(f) <= 0):
            raise ParameterError(f"{where}: frequency must be finite and increase strictly [rad/s]")
    for name in COEFFICIENTS:
        values = b.coefficients.get(name, (0.0,))
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in values):
            raise ParameterError(f"{where}: {name} must be finite numbers, got {list(values)!r}")
        if len(values) != 1 and (f is None or len(values) != len(f)):
            have = "no frequency" if f is None else f"frequency has {len(f)}"
            raise ParameterError(f"{where}: {name} has {len(values)} values but {have}; "
                                 "give one value (a constant) or one per entry of frequency")
