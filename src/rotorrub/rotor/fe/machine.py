"""A machine: a finite-element rotor with its nonlinear elements, read from a machine file.

A machine file names a rotor file (``rotor = "file.toml"``, :mod:`.files`) and adds,
all optional (SI units):

```toml
gravity = 9.81              # m/s^2 along -y; 0 leaves it out (default 9.81)
reduction = "craig-bampton" # or "none": integrate every degree of freedom
cutoff = 10000.0            # rad/s  fixed-interface modes kept below this frequency (default DEFAULT_CUTOFF)
keep = [3]                  # nodes kept physical beside the nonlinear ones (their orbits become states)

[[rub]]                     # the paper's contact law (docs/model.md section 3) at a node; several allowed
node = 1
clearance = 0.11e-3         # m     radial clearance h_k, > 0
stiffness = 7.5e6           # N/m   contact stiffness ks1
friction = 0.1              # -     Coulomb coefficient f (default 0)
offset_x = 0.0              # m     stator centre (default 0, 0)
offset_y = 0.0
stator = "rigid"            # or a table {mass = 10.0, stiffness = 7.5e6, damping = 2100.0} [kg, N/m, N s/m]:
                            # the stator dynamics of the paper's eqs 8-11 (it carries its own weight)

[[bearing]]                 # the paper's Capone short-bearing film (docs/model.md section 4) at a node
node = 0                    # replaces the rotor file's bearing there (one must exist)
model = "oil-film"
R = 25e-3                   # m     radius
L = 12e-3                   # m     length
c = 0.11e-3                 # m     radial clearance
mu = 0.018                  # Pa s  viscosity
mass = 4.0                  # kg    journal mass added at the node (default 0: the rotor file's mass there)
damping = 1050.0            # N s/m linear damper to ground beside the film (default 0)
max_eccentricity = 0.999    # -     |journal|/c counted as bearing failure

[[bow]]                     # an initial bow: the force k_n r0 turning with the shaft, on the node alone
node = 1                    # (k_n: the shaft's direct stiffness there, the other nodes held; the paper's
magnitude = 0.02e-3         #  assumption that the bow has no reaction, docs/model.md section 2)   [m]
phase = -45.0               # deg, the unbalance's convention (the paper's beta = 45 deg behind: -45)

[initial]                   # initial state by name (lengths / h, d/dtau); default: at rest, undeflected
x1 = 0.5
```

The length unit ``h`` of the states is the smallest rub clearance (the
first film's clearance without rub). The journal's stations are the nodes
themselves: states ``x0, dx0, y0, dy0`` for node 0.

**The machine's model** (the second half of this module): its state layout and
its compiled system at a speed, the reduced linear part plus the nonlinear
forces. Nondimensionalisation as the Jeffcott models (docs/model.md section 5):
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

- unbalance ``m e Omega^2`` (the rotor file's convention, :mod:`.assembly`) and bow ``k_n r0`` (the
  shaft's direct stiffness at the node, the other nodes' translations held
  and the rotations free; on that node alone, as the paper);
- gravity ``-g M e_y`` (``e_y`` the unit rigid translation along y: the
  consistent weight of shaft and disks);
- rub at each station (clearance, stiffness, friction; a stator with
  dynamics as the paper's eqs 8-11), the oil film at each journal.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..models.machine_model import Journal, MachineModel, RubStation
from ..models.model import BEARING, DISK, POSITION_UNIT, STATOR, VELOCITY_UNIT, Station
from ..params.schema import ParameterError, check_speed
from .assembly import DOF_NAMES, Bearing, FERotor, build_rotor, reduced
from .elements import Disk
from .overrides import apply_overrides
from .reduce import Basis, craig_bampton, identity

DEFAULT_GRAVITY = 9.81  # m/s^2
DEFAULT_CUTOFF = 10000.0  # rad/s: fixed-interface modes kept below it (convergence: docs/guide/own-rotor.md)
REDUCTIONS = ("craig-bampton", "none")
NONLINEAR_KEYS = {"rub", "bow", "gravity", "reduction", "cutoff", "keep", "initial"}


@dataclass(frozen=True)
class Stator:
    """A stator with dynamics at a rub station: ``mass`` [kg], ``stiffness`` [N/m], ``damping`` [N s/m]."""

    mass: float
    stiffness: float
    damping: float


@dataclass(frozen=True)
class Rub:
    """A rub station: ``node``, ``clearance`` [m], ``stiffness`` [N/m], ``friction`` [-], stator offset [m], stator
    (None: rigid)."""

    node: int
    clearance: float
    stiffness: float
    friction: float = 0.0
    offset_x: float = 0.0
    offset_y: float = 0.0
    stator: Stator | None = None


@dataclass(frozen=True)
class Film:
    """An oil-film journal bearing at ``node``: R, L, c [m], mu [Pa s], journal ``mass`` [kg], ``damping`` [N s/m]."""

    node: int
    R: float
    L: float
    c: float
    mu: float
    mass: float = 0.0
    damping: float = 0.0
    max_eccentricity: float = 0.999

    @property
    def scale(self) -> float:
        """``mu R L (R/c)^2 (L/(2R))^2`` [N s]: the film force [N] is this times Omega times (fx, fy) (docs/model.md section 4)."""
        return self.mu * self.R * self.L * (self.R / self.c) ** 2 * (self.L / (2.0 * self.R)) ** 2


@dataclass(frozen=True)
class Bow:
    """An initial bow at ``node``: ``magnitude`` [m], ``phase`` [rad]."""

    node: int
    magnitude: float
    phase: float


@dataclass(frozen=True)
class Machine:
    """A finite-element rotor with rub stations, oil films, bows and gravity (module docs).

    ``rotor`` is the rotor file's rotor with the machine's unbalances, as the
    linear commands see it (its linear bearings where the films go).
    :attr:`rotor_model` is its :class:`~rotorrub.rotor.models.model.RotorModel`
    (states named by node), what every job reads.
    """

    rotor: FERotor
    rubs: tuple[Rub, ...] = ()
    films: tuple[Film, ...] = ()
    bows: tuple[Bow, ...] = ()
    gravity: float = DEFAULT_GRAVITY
    reduction: str = "craig-bampton"
    cutoff: float = DEFAULT_CUTOFF
    keep: tuple[int, ...] = ()
    initial: tuple[tuple[str, float], ...] = ()
    source: str = "machine"
    _cache: dict = field(default_factory=dict, compare=False, repr=False)

    # What the jobs print and store beside a Jeffcott rotor's parameters.
    stator = "rigid"

    @property
    def bearing(self) -> str:
        return "oil-film" if self.films else "linear"

    @property
    def max_eccentricity(self) -> float:
        """The smallest of the films' failure eccentricities (what a failed run's message quotes)."""
        return min((f.max_eccentricity for f in self.films), default=0.999)

    @property
    def h(self) -> float:
        """The length unit of the states [m]: the smallest rub clearance, else the first film's clearance, else 1e-4 m."""
        if self.rubs:
            return min(r.clearance for r in self.rubs)
        if self.films:
            return self.films[0].c
        return 1e-4

    @property
    def nonlinear_rotor(self) -> FERotor:
        """The rotor the films act on: each film's linear bearing removed, its journal mass and damper added."""
        r = self._cache.get("nonlinear_rotor")
        if r is None:
            at = {f.node for f in self.films}
            bearings = [b for b in self.rotor.bearings if b.n not in at]
            disks = list(self.rotor.disks)
            for f in self.films:
                if f.mass > 0:
                    disks.append(Disk(f.node, f.mass, 0.0, 0.0))
                if f.damping > 0:
                    bearings.append(Bearing(f.node, {"cxx": (f.damping,), "cyy": (f.damping,)}, name=f"film damper {f.node}"))
            r = build_rotor(self.rotor.elements, disks, bearings, self.rotor.unbalances, source=self.source)
            self._cache["nonlinear_rotor"] = r
        return r

    @property
    def rotor_model(self):
        """The machine's :class:`~rotorrub.rotor.models.model.RotorModel` (built once; needs no speed)."""
        m = self._cache.get("model")
        if m is None:
            m = machine_model(self)
            self._cache["model"] = m
        return m

    def to_dict(self) -> dict[str, Any]:
        """Plain values for stored results' provenance."""
        return {
            "machine": self.source, "gravity": self.gravity, "reduction": self.reduction, "cutoff": self.cutoff,
            "rub_nodes": ",".join(str(r.node) for r in self.rubs), "film_nodes": ",".join(str(f.node) for f in self.films),
        }

    def describe(self) -> dict[str, Any]:
        """Everything that determines the machine's equations, as plain JSON values (SI units, phases in rad):
        the rotor's elements, disks, bearings and unbalances, the rub stations, films, bows, gravity, the reduction,
        the kept nodes and the initial state. Two machines with equal descriptions give the same numbers: what a
        sweep store records and a resume compares (``source`` is only its name)."""
        from dataclasses import asdict

        r = self.rotor
        return {
            **self.to_dict(),
            "keep": list(self.keep),
            "initial": {k: v for k, v in self.initial},
            "rubs": [asdict(x) for x in self.rubs],
            "films": [asdict(x) for x in self.films],
            "bows": [asdict(x) for x in self.bows],
            "rotor": {
                "source": r.source,
                "elements": [asdict(e) for e in r.elements],
                "disks": [asdict(d) for d in r.disks],
                "bearings": [{"n": b.n, "coefficients": {k: list(v) for k, v in b.coefficients.items()},
                              "frequency": None if b.frequency is None else list(b.frequency),
                              "interpolation": b.interpolation, "rigid": b.rigid, "name": b.name} for b in r.bearings],
                "unbalances": [asdict(u) for u in r.unbalances],
            },
        }

    def replace(self, **values: float) -> Machine:
        """This machine with ``values`` (``--set`` keys, e.g. ``{"rub.0.friction": 0.2}``), by the path ``--set`` takes
        (:func:`override_machine`): what a sweep's grid point is. ParameterError (one line, naming the key) for bad
        values."""
        return override_machine(self, {k: repr(float(v)) for k, v in values.items()})

    def __getstate__(self) -> dict[str, Any]:
        """Pickled without its cache (the model holds a lambda and mapping proxies; a worker rebuilds it)."""
        state = dict(self.__dict__)
        state["_cache"] = {}
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)


# ---- reading -------------------------------------------------------------------------------------------------


def _num(t: dict, key: str, where: str, default: float | None = None, *, positive: bool = False, nonneg: bool = False) -> float:
    if key not in t:
        if default is None:
            raise ParameterError(f"{where}: {key} is missing")
        return default
    v = t[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ParameterError(f"{where}: {key} must be a finite number, got {v!r}")
    v = float(v)
    if positive and not v > 0:
        raise ParameterError(f"{where}: {key} must be > 0, got {v:g}")
    if nonneg and v < 0:
        raise ParameterError(f"{where}: {key} must be >= 0, got {v:g}")
    return v


def toml_tables(doc: dict, key: str, shown: str) -> list[dict]:
    """``doc[key]`` as a list of tables (one table alone counts as a list of one; absent: none); else ParameterError."""
    v = doc.get(key, [])
    if isinstance(v, dict):
        v = [v]
    if not isinstance(v, list) or not all(isinstance(t, dict) for t in v):
        raise ParameterError(f"{shown}: {key} must be [[{key}]] tables")
    return v


def refuse_unknown_keys(t: dict, known: set[str], where: str) -> None:
    """ParameterError naming the first key of ``t`` outside ``known``, and the known ones."""
    extra = sorted(set(t) - known)
    if extra:
        raise ParameterError(f"{where}: unknown key {extra[0]!r}; known keys: {', '.join(sorted(known))}")


def _node(t: dict, where: str, rotor: FERotor) -> int:
    v = t.get("node")
    if v is None:
        raise ParameterError(f"{where}: node is missing")
    if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v < rotor.n_nodes:
        raise ParameterError(f"{where}: node {v!r} does not exist (the rotor has nodes 0..{rotor.n_nodes - 1})")
    return v


def _stator(v: Any, where: str) -> Stator | None:
    if v == "rigid":
        return None
    if not isinstance(v, dict):
        raise ParameterError(f"{where}: stator must be \"rigid\" or a table {{mass, stiffness, damping}}, got {v!r}")
    refuse_unknown_keys(v, {"mass", "stiffness", "damping"}, f"{where}: stator")
    return Stator(_num(v, "mass", f"{where}: stator", positive=True), _num(v, "stiffness", f"{where}: stator", positive=True),
                  _num(v, "damping", f"{where}: stator", 0.0, nonneg=True))


def read_rub(t: dict, where: str, rotor: FERotor) -> Rub:
    refuse_unknown_keys(t, {"node", "clearance", "stiffness", "friction", "offset_x", "offset_y", "stator"}, where)
    return Rub(_node(t, where, rotor), _num(t, "clearance", where, positive=True), _num(t, "stiffness", where, positive=True),
               _num(t, "friction", where, 0.0, nonneg=True), _num(t, "offset_x", where, 0.0), _num(t, "offset_y", where, 0.0),
               _stator(t.get("stator", "rigid"), where))


def read_film(t: dict, where: str, rotor: FERotor) -> Film:
    refuse_unknown_keys(t, {"node", "model", "R", "L", "c", "mu", "mass", "damping", "max_eccentricity"}, where)
    node = _node(t, where, rotor)
    if not any(b.n == node for b in rotor.bearings):
        raise ParameterError(f"{where}: node {node} has no bearing in the rotor file ({rotor.source}); an oil film replaces a "
                             "bearing: add a [[bearing]] at that node to the rotor file or move the film")
    emax = _num(t, "max_eccentricity", where, 0.999)
    if not 0 < emax < 1:
        raise ParameterError(f"{where}: max_eccentricity must lie in (0, 1), got {emax:g}")
    return Film(node, _num(t, "R", where, positive=True), _num(t, "L", where, positive=True), _num(t, "c", where, positive=True),
                _num(t, "mu", where, positive=True), _num(t, "mass", where, 0.0, nonneg=True),
                _num(t, "damping", where, 0.0, nonneg=True), emax)


def read_machine(doc: dict, shown: str, rotor: FERotor, film_tables: list[dict]) -> Machine:
    """The :class:`Machine` of machine file ``doc`` on ``rotor`` (its unbalances included); ``film_tables``: the
    ``[[bearing]]`` tables of the machine file. ParameterError (one line, naming the field) for bad input."""
    rubs = tuple(read_rub(t, f"{shown}: rub {i}", rotor) for i, t in enumerate(toml_tables(doc, "rub", shown)))
    films = tuple(read_film(t, f"{shown}: bearing {i}", rotor) for i, t in enumerate(film_tables))
    bows = []
    for i, t in enumerate(toml_tables(doc, "bow", shown)):
        where = f"{shown}: bow {i}"
        refuse_unknown_keys(t, {"node", "magnitude", "phase"}, where)
        bows.append(Bow(_node(t, where, rotor), _num(t, "magnitude", where, nonneg=True), math.radians(_num(t, "phase", where, 0.0))))
    gravity = _num(doc, "gravity", shown, DEFAULT_GRAVITY, nonneg=True)
    reduction = doc.get("reduction", "craig-bampton")
    cutoff = _num(doc, "cutoff", shown, DEFAULT_CUTOFF, positive=True)
    keep = doc.get("keep", [])
    if not isinstance(keep, list) or not all(isinstance(k, int) and not isinstance(k, bool) for k in keep):
        raise ParameterError(f"{shown}: keep must be a list of node numbers, got {keep!r}")
    for k in keep:
        _node({"node": k}, f"{shown}: keep", rotor)
    initial = doc.get("initial", {})
    if not isinstance(initial, dict):
        raise ParameterError(f"{shown}: initial must be a table of state = value (lengths / h), got {initial!r}")
    init = tuple((str(k), _num(initial, k, f"{shown}: initial")) for k in initial)
    m = Machine(rotor, rubs, films, tuple(bows), gravity, str(reduction), cutoff, tuple(keep), init, shown)
    check_machine(m)
    return m


def check_machine(m: Machine) -> Machine:
    """Refuse what cannot run (one line naming the field): a bad reduction, two elements of a kind at one node,
    a rub or film at a node without mass or pinned, an initial state the machine does not have."""
    where = m.source
    if m.reduction not in REDUCTIONS:
        raise ParameterError(f"{where}: reduction must be one of {', '.join(REDUCTIONS)}, got {m.reduction!r}")
    for what, nodes in (("rub", [r.node for r in m.rubs]), ("oil-film bearing", [f.node for f in m.films])):
        dup = sorted({n for n in nodes if nodes.count(n) > 1})
        if dup:
            raise ParameterError(f"{where}: two {what}s at node {dup[0]}; give one per node")
    red = m.nonlinear_rotor.reduction()
    kept = set(int(i) for i in red.kept)
    for what, nodes in (("rub", [r.node for r in m.rubs]), ("bearing (oil film)", [f.node for f in m.films]),
                        ("keep", list(m.keep))):
        for n in nodes:
            if 4 * n in set(int(i) for i in red.pinned):
                raise ParameterError(f"{where}: {what} at node {n}: the node is pinned by a rigid bearing in the rotor file; "
                                     "move it or drop rigid")
            if 4 * n not in kept or 4 * n + 1 not in kept:
                fix = "give the film a journal mass (mass = ...)" if what.startswith("bearing") else "put a disk there or give the shaft a density"
                raise ParameterError(f"{where}: {what} at node {n}: the node has no mass, so no force can act on it alone; {fix}")
    if m.initial:
        names = m.rotor_model.states
        for k, _ in m.initial:
            if k not in names:
                raise ParameterError(f"{where}: initial: unknown state {k!r}; states are {', '.join(names)}")
    return m


# ---- --set on a machine --------------------------------------------------------------------------------------

_RUB_FIELDS = ("clearance", "stiffness", "friction", "offset_x", "offset_y")
_STATOR_FIELDS = ("mass", "stiffness", "damping")
_FILM_FIELDS = ("R", "L", "c", "mu", "mass", "damping", "max_eccentricity")
MACHINE_SET_HELP = ("gravity, reduction (craig-bampton|none), cutoff [rad/s], rub.I." + "|".join(_RUB_FIELDS)
                    + ", rub.I.stator." + "|".join(_STATOR_FIELDS) + ", film.I." + "|".join(_FILM_FIELDS)
                    + ", bow.I.magnitude|phase")


def is_machine_key(key: str) -> bool:
    """Whether ``--set key`` addresses the machine's nonlinear part (else the rotor's, :func:`.overrides.apply_overrides`)."""
    return key in ("gravity", "reduction", "cutoff") or key.split(".", 1)[0] in ("rub", "film", "bow")


def apply_machine_overrides(m: Machine, overrides: dict[str, str], rotor: FERotor) -> Machine:
    """``m`` with the machine's ``--set`` values (:data:`MACHINE_SET_HELP`) on ``rotor`` (the rotor with its own overrides)."""
    rubs, films, bows = list(m.rubs), list(m.films), list(m.bows)
    top: dict[str, Any] = {}
    for key, raw in overrides.items():
        if key == "reduction":
            top["reduction"] = raw
            continue
        try:
            value = float(raw)
        except ValueError:
            raise ParameterError(f"{key}: {raw!r} is not a number") from None
        if not math.isfinite(value):
            raise ParameterError(f"{key}: must be finite, got {raw!r}")
        if key in ("gravity", "cutoff"):
            if value < 0 or (key == "cutoff" and value == 0):
                raise ParameterError(f"{key}: must be {'> 0 rad/s' if key == 'cutoff' else '>= 0 m/s^2'}, got {raw}")
            top[key] = value
            continue
        table, _, rest = key.partition(".")
        index, _, fld = rest.partition(".")
        items = {"rub": rubs, "film": films, "bow": bows}[table]
        fields = {"rub": _RUB_FIELDS + tuple(f"stator.{s}" for s in _STATOR_FIELDS), "film": _FILM_FIELDS,
                  "bow": ("magnitude", "phase")}[table]
        if not index.isdigit() or fld not in fields:
            raise ParameterError(f"{key}: unknown key for a machine; give {MACHINE_SET_HELP}")
        i = int(index)
        if i >= len(items):
            raise ParameterError(f"{key}: the machine has {len(items)} {table} entr{'y' if len(items) == 1 else 'ies'}")
        obj = items[i]
        if fld.startswith("stator."):
            if obj.stator is None:
                raise ParameterError(f"{key}: rub {i} has a rigid stator; give it a stator table in the machine file")
            if not value > 0 and fld != "stator.damping" or value < 0:
                raise ParameterError(f"{key}: must be {'>= 0' if fld == 'stator.damping' else '> 0'}, got {raw}")
            items[i] = replace(obj, stator=replace(obj.stator, **{fld.split('.')[1]: value}))
            continue
        if fld in ("clearance", "stiffness", "R", "L", "c", "mu") and not value > 0:
            raise ParameterError(f"{key}: must be > 0, got {raw}")
        if fld in ("friction", "mass", "damping", "magnitude") and value < 0:
            raise ParameterError(f"{key}: must be >= 0, got {raw}")
        if fld == "max_eccentricity" and not 0 < value < 1:
            raise ParameterError(f"{key}: must lie in (0, 1), got {raw}")
        items[i] = replace(obj, **{fld: math.radians(value) if fld == "phase" else value})
    out = Machine(rotor, tuple(rubs), tuple(films), tuple(bows), top.get("gravity", m.gravity), top.get("reduction", m.reduction),
                  top.get("cutoff", m.cutoff), m.keep, m.initial, m.source)
    return check_machine(out)


def override_machine(m: Machine, overrides: dict[str, str]) -> Machine:
    """``m`` with ``--set`` values (the rotor's keys, :mod:`.overrides`, and the machine's, :data:`MACHINE_SET_HELP`), as
    :func:`.files.load_machine` applies them: the rotor's first, then the machine's on that rotor."""
    machine_sets = {k: v for k, v in overrides.items() if is_machine_key(k)}
    rotor_sets = {k: v for k, v in overrides.items() if k not in machine_sets}
    rotor = apply_overrides(m.rotor, rotor_sets) if rotor_sets else m.rotor
    return apply_machine_overrides(m, machine_sets, rotor)


# Units of the numeric --set keys of a machine (what a sweep axis over one records); TABLE.I.FIELD with I any index.
AXIS_UNITS = {
    "gravity": "m/s^2", "cutoff": "rad/s",
    "rub.clearance": "m", "rub.stiffness": "N/m", "rub.friction": "-", "rub.offset_x": "m", "rub.offset_y": "m",
    "rub.stator.mass": "kg", "rub.stator.stiffness": "N/m", "rub.stator.damping": "N s/m",
    "film.R": "m", "film.L": "m", "film.c": "m", "film.mu": "Pa s", "film.mass": "kg", "film.damping": "N s/m",
    "film.max_eccentricity": "-", "bow.magnitude": "m", "bow.phase": "deg",
    "unbalance.magnitude": "kg m", "unbalance.phase": "deg", "disk.m": "kg", "disk.Id": "kg m^2", "disk.Ip": "kg m^2",
    **{f"bearing.{c}": "N/m" if c.startswith("k") else "N s/m" for c in ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")},
    "element.alpha": "1/s", "element.beta": "s",
}


def axis_unit(key: str) -> str | None:
    """The unit of machine ``--set`` key ``key`` as a sweep axis (:data:`AXIS_UNITS`), None when it is not a numeric
    one (``reduction``, ``unbalance.I.node``, an unknown key). Whether the machine has that entry is for
    :meth:`Machine.replace` to say."""
    if key in AXIS_UNITS:
        return AXIS_UNITS[key]
    table, _, rest = key.partition(".")
    index, _, fld = rest.partition(".")
    return AXIS_UNITS.get(f"{table}.{fld}") if index.isdigit() else None


# ---- the machine's model: state layout, reduced matrices, compiled system ----------------------------------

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
    F = rotor.unbalance_force(W).astype(complex) + bow_force(m)
    return {"M": Mr, "D": Dr, "K": Kr, "T": T, "F": F, "Fg": weight_force(m, W), "speed": W}


def bow_force(m: Machine) -> np.ndarray:
    """The bows' synchronous force amplitude [N] on every degree of freedom of ``m.nonlinear_rotor`` (complex:
    x + i y rotating with the shaft; the bow pulls the shaft as its stiffness times the bow's offset)."""
    F = np.zeros(m.nonlinear_rotor.n_dof, complex)
    for b in m.bows:
        f = bow_stiffness(m, b.node) * b.magnitude * np.exp(1j * b.phase)
        F[4 * b.node] += f
        F[4 * b.node + 1] += -1j * f
    return F


def weight_force(m: Machine, speed: float) -> np.ndarray:
    """The weight [N] on every degree of freedom of ``m.nonlinear_rotor`` (gravity along -y)."""
    rotor = m.nonlinear_rotor
    Mfull, _, _, _ = rotor.matrices(speed)
    ey = np.zeros(rotor.n_dof)
    ey[1::4] = 1.0
    return -m.gravity * (Mfull @ ey)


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
