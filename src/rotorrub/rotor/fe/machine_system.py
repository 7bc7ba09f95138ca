"""A machine's state layout and its compiled system at a speed: the reduced linear part plus the nonlinear forces.

Nondimensionalisation as the Jeffcott models (docs/model.md section 5):
``tau = Omega t``, lengths divided by the machine's ``h``
(:attr:`~rotorrub.rotor.fe.machine.Machine.h`), each row divided by
``Omega^2 h`` after multiplying by the reduced mass matrix's inverse.
The coordinates ``Q`` (:mod:`rotorrub.rotor.models.fe_kernels`) are the
Craig-Bampton ones of :mod:`.reduce` (``reduction = "craig-bampton"``,
modal amplitudes ``q0, q1, ...`` in units of h then the nonlinear and kept
nodes' physical x, y), or every dynamic degree of freedom
(``reduction = "none"``: ``x3, y3`` and the rotations ``a3, b3`` of node 3,
those without mass condensed statically, exactly).

Forces on the physical degrees of freedom (``T`` maps the coordinates to
every one of them; the generalised force is ``T^T f``):

- unbalance ``m e Omega^2`` (part 1's convention) and bow ``k_n r0`` (the
  shaft's direct stiffness at the node, the other nodes' translations held
  and the rotations free; on that node alone, as the paper);
- gravity ``-g M e_y`` (``e_y`` the unit rigid translation along y: the
  consistent weight of shaft and disks);
- rub at each station (clearance, stiffness, friction; a stator with
  dynamics as the paper's eqs 8-11), the oil film at each journal.
"""

from __future__ import annotations

import numpy as np

from ..models.machine_model import Journal, MachineModel, RubStation
from ..models.model import BEARING, DISK, POSITION_UNIT, STATOR, VELOCITY_UNIT, Station
from ..params.schema import check_speed
from .assembly import DOF_NAMES, reduced
from .machine import Machine
from .reduce import Basis, craig_bampton, identity

_SHORT = {"x": "x", "y": "y", "alpha": "a", "beta": "b"}


def _dof_name(dof: int) -> str:
    node, k = divmod(int(dof), 4)
    return f"{_SHORT[DOF_NAMES[k]]}{node}"


def boundary_nodes(m: Machine) -> list[int]:
    """The nodes kept physical: rub nodes, journals, ``keep``, then the unbalances' and bows' nodes and the linear
    bearings' (so that the static part of the response to their forces, the bearings' damping included, is exact:
    the constraint modes), each once, in that order. Pinned and massless nodes are left out (no coordinates)."""
    out: list[int] = []
    kept = {int(i) for i in m.nonlinear_rotor.reduction().kept}
    forced = [u.node for u in m.rotor.unbalances] + [b.node for b in m.bows]
    forced += [b.n for b in m.nonlinear_rotor.bearings if not b.rigid]
    forced = [n for n in forced if 4 * n in kept and 4 * n + 1 in kept]
    for n in [r.node for r in m.rubs] + [f.node for f in m.films] + list(m.keep) + forced:
        if n not in out:
            out.append(n)
    return out


def basis(m: Machine) -> tuple[Basis, list[str]]:
    """The machine's reduction basis on the kept degrees of freedom (cached) and the coordinates' names."""
    cached = m._cache.get("basis")
    if cached is not None:
        return cached
    rotor = m.nonlinear_rotor
    kept = [int(i) for i in rotor.reduction().kept]
    if m.reduction == "none":
        B = identity(len(kept))
        names = [_dof_name(d) for d in kept]
    else:
        M0, _, _, K0, T0 = reduced(rotor, 0.0)
        bnd = [kept.index(4 * n + k) for n in boundary_nodes(m) for k in (0, 1)]
        loads = None
        if m.gravity > 0:  # the weight acts on every node: its static deflection joins the basis (reduce.py)
            Mfull, _, _, _ = rotor.matrices(0.0)
            ey = np.zeros(rotor.n_dof)
            ey[1::4] = 1.0
            loads = T0.T @ (Mfull @ ey)
        B = craig_bampton(M0, K0, bnd, m.cutoff, loads)
        modes = int(np.sum(B.physical < 0))
        names = [f"q{k}" for k in range(modes)] + [_dof_name(kept[i]) for i in B.physical[modes:]]
    m._cache["basis"] = (B, names)
    return B, names


def machine_model(m: Machine) -> MachineModel:
    """The :class:`~rotorrub.rotor.models.machine_model.MachineModel` of ``m`` (layout, stations, accumulators)."""
    from ..models.fe_kernels import ACC_STATIONS, accumulator_merger

    _, coords = basis(m)
    states: list[str] = []
    for c in coords:
        states += [c, "d" + c]
    stators = [r for r in m.rubs if r.stator is not None]
    for r in stators:
        states += [f"xs{r.node}", f"dxs{r.node}", f"ys{r.node}", f"dys{r.node}"]
    units = tuple(VELOCITY_UNIT if s.startswith("d") else POSITION_UNIT for s in states)
    st = tuple(states)
    stations: dict[str, Station] = {}
    for n in range(m.rotor.n_nodes):
        if f"x{n}" in st and f"y{n}" in st:
            stations[str(n)] = Station(str(n), st.index(f"x{n}"), st.index(f"dx{n}"), st.index(f"y{n}"), st.index(f"dy{n}"))
    for r in stators:
        s = f"s{r.node}"
        stations[s] = Station(s, st.index(f"xs{r.node}"), st.index(f"dxs{r.node}"), st.index(f"ys{r.node}"), st.index(f"dys{r.node}"))
    h = m.h
    rubs = tuple(RubStation(r.node, str(r.node), f"s{r.node}" if r.stator is not None else None, r.clearance / h,
                            (r.offset_x / h, r.offset_y / h), ACC_STATIONS + 2 * k) for k, r in enumerate(m.rubs))
    journals = tuple(Journal(f.node, str(f.node), f.c / h, f.max_eccentricity, ACC_STATIONS + 2 * len(m.rubs) + k)
                     for k, f in enumerate(m.films))
    roles: dict[str, Station] = {}
    first = rubs[0].station if rubs else (journals[0].station if journals else next(iter(stations), None))
    if first is not None:
        roles[DISK] = stations[first]
    if journals:
        roles[BEARING] = stations[journals[0].station]
    if rubs and rubs[0].stator is not None:
        roles[STATOR] = stations[rubs[0].stator]
    from types import MappingProxyType

    return MachineModel(
        name=f"machine {m.source}", states=st, units=units, stations=MappingProxyType({**roles, **stations}),
        contact_event=0, build=lambda model, machine, speed: machine_system(machine, speed),
        bearings=tuple(j.station for j in journals), h=h, rub_stations=rubs, journals=journals,
        merge_accumulators=accumulator_merger(len(m.rubs), len(m.films)),
        initial_values=tuple((st.index(k), v / 1.0) for k, v in m.initial))


def bow_stiffness(m: Machine, node: int) -> float:
    """The shaft's direct lateral stiffness [N/m] at ``node``: the other nodes' translations held, rotations free."""
    _, K, _, _ = m.nonlinear_rotor._shaft()
    n = K.shape[0]
    t = [i for i in range(n) if i % 4 < 2]
    r = [i for i in range(n) if i % 4 >= 2]
    Kc = K[np.ix_(t, t)] - K[np.ix_(t, r)] @ np.linalg.solve(K[np.ix_(r, r)], K[np.ix_(r, t)])
    return float(Kc[t.index(4 * node), t.index(4 * node)])


def machine_matrices(m: Machine, speed: float) -> dict:
    """The reduced linear part and the force maps at ``speed`` [rad/s] (module docs), SI before scaling:
    ``Mr, Dr = T^T (C + Omega G) T, Kr`` on the coordinates, ``T`` (n_dof x R, coordinates in m), the complex
    synchronous force amplitude ``F`` [N] (unbalance and bow) and the weight ``Fg`` [N] on every degree of freedom."""
    W = check_speed(speed)
    rotor = m.nonlinear_rotor
    M, C, G, K, T0 = reduced(rotor, W)
    B, _ = basis(m)
    T = T0 @ B.T
    Mr = B.T.T @ M @ B.T
    Dr = B.T.T @ (C + W * G) @ B.T
    Kr = B.T.T @ K @ B.T
    F = rotor.unbalance_force(W).astype(complex)
    for b in m.bows:
        f = bow_stiffness(m, b.node) * b.magnitude * np.exp(1j * b.phase)
        F[4 * b.node] += f
        F[4 * b.node + 1] += -1j * f
    Mfull, _, _, _ = rotor.matrices(W)
    ey = np.zeros(rotor.n_dof)
    ey[1::4] = 1.0
    Fg = -m.gravity * (Mfull @ ey)
    return {"M": Mr, "D": Dr, "K": Kr, "T": T, "F": F, "Fg": Fg, "speed": W}


def machine_system(m: Machine, speed: float):
    """The compiled :class:`~rotorrub.dynamics.system.System` of ``m`` at ``speed`` [rad/s] (one revolution per period)."""
    from ..models.fe_kernels import R_BASE, fe_system, pack

    mm = machine_matrices(m, speed)
    W, h, T = mm["speed"], m.h, mm["T"]
    R = T.shape[1]
    Minv = np.linalg.inv(mm["M"])
    Ak = -Minv @ mm["K"] / W**2
    Ad = -Minv @ mm["D"] / W
    to_acc = Minv @ T.T / (W**2 * h)  # a force [N] on every dof -> d2Q/dtau2 [h / rad^2]
    F = mm["F"]
    Fc = to_acc @ F.real
    Fs = to_acc @ (-F.imag)
    Fg = to_acc @ mm["Fg"]
    rubs, films = [], []
    base = 2 * R
    for r in m.rubs:
        Sx, Sy = T[4 * r.node], T[4 * r.node + 1]
        scale = r.stiffness * r.clearance  # N per unit of the dimensionless rub force
        head = [r.clearance / h, r.friction, 0.0, 0.0, 0.0, 0.0, 0.0, r.offset_x / h, r.offset_y / h]
        if r.stator is not None:
            s = r.stator
            head[2:7] = [1.0, float(base), s.damping / (s.mass * W), s.stiffness / (s.mass * W**2),
                         scale / (s.mass * W**2 * h)]
            assert R_BASE == 3
            base += 4
        rubs.append((head, Sx, Sy, to_acc[:, 4 * r.node] * scale, to_acc[:, 4 * r.node + 1] * scale))
    for f in m.films:
        Sx, Sy = T[4 * f.node], T[4 * f.node + 1]
        scale = f.scale * W
        films.append(([h / f.c, f.max_eccentricity], Sx, Sy, to_acc[:, 4 * f.node] * scale, to_acc[:, 4 * f.node + 1] * scale))
    p = pack(R, Ak, Ad, Fc, Fs, Fg, m.gravity / (W**2 * h), rubs, films)
    model = m.rotor_model
    return fe_system(p, model.states, len(m.rubs), len(m.films), f"{model.name} at {W:g} rad/s")
