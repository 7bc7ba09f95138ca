"""Rotor files: rotorrub's own finite-element rotor TOML, ROSS 2.x's saved rotors, and machine files.

Three kinds of TOML document, told apart by their keys
(:func:`rotorrub.rotor.params.loader.fe_document_kind`):

- **rotorrub's rotor file** (``[[section]]`` tables), SI units in comments as
  in the parameter presets::

      [[material]]          # name, rho [kg/m^3], E [Pa], G [Pa] (or poisson [-] instead of one of E, G)
      name = "steel"
      rho = 7810.0
      E = 211e9
      G = 81.2e9

      [[section]]           # a run of equal shaft elements, left to right
      material = "steel"
      length = 0.5          # m     the whole section (split into `elements` equal elements)
      elements = 4          # -     default 1
      od = 0.05             # m     outer diameter (or odl, odr for a taper along the section)
      id = 0.0              # m     inner diameter (or idl, idr); default 0
      # alpha [1/s], beta [s] (proportional damping), shear_effects, rotary_inertia, gyroscopic (true)

      [[disk]]              # node, m [kg], Id, Ip [kg m^2]
      [[bearing]]           # node, kxx kxy kyx kyy [N/m], cxx cxy cyx cyy [N s/m]: numbers or lists
                            # against frequency = [...] [rad/s] (linear, held at the ends); rigid = true pins the node
      [[unbalance]]         # node, magnitude [kg m], phase [deg]

  Nodes are numbered 0, 1, ... from the left end; section ``k``'s elements
  follow those of section ``k - 1``.
- **ROSS's saved rotor** (``ross_version`` and ``ShaftElement_*``,
  ``DiskElement_*``, ``BearingElement_*``, ``SealElement_*`` tables with their
  ``.material``), as ``ross.Rotor.save`` writes it (ROSS 2.x), read without
  importing ROSS. Node numbers are ROSS's ``n``. A coefficient given as a
  one-element list (or a number) without ``frequency`` is a constant; a
  table is interpolated as ROSS does (``Bearing.interpolation = "ross"``).
  Cosmetic keys (``color``, ``tag``, ``scale_factor``, ``[parameters]``) are
  ignored, so are zero values of what rotorrub does not model (axial force,
  torque, ``kzz``, ``czz``, bearing mass ``mxx``...) and a seal's
  ``seal_leakage`` (information, not dynamics); a nonzero one, an
  element rotorrub does not know, or a key it does not know is refused by
  name, never dropped.
- **A machine file**: ``rotor = "file.toml"`` (relative to the machine file;
  a ROSS file, rotorrub's own, or the name of a packaged finite-element
  preset) plus what the rotor file lacks: ``[[unbalance]]`` tables with
  ``node``, ``magnitude`` [kg m] and ``phase`` [deg; 0 is a force along +x
  at t = 0, turning from +x towards +y with the shaft].

``--set`` reaches the rotor after reading: ``unbalance.I.magnitude``,
``unbalance.I.phase`` [deg], ``unbalance.I.node``, ``disk.I.m`` / ``Id`` /
``Ip``, ``bearing.I.kxx`` ... ``cyy`` (a constant), ``element.I.alpha`` /
``beta`` (I the 0-based position in the file's order; elements sorted by node).
"""

from __future__ import annotations

import math
import tomllib
from importlib import resources
from pathlib import Path
from typing import Any

from ..params.loader import fe_document_kind, is_preset_name
from ..params.schema import ParameterError
from .assembly import COEFFICIENTS, Bearing, FERotor, Unbalance, build_rotor
from .elements import Disk, Material, ShaftElement
from .machine import (NONLINEAR_KEYS, Machine, apply_machine_overrides, is_machine_key, read_machine, refuse_unknown_keys,
                      toml_tables)
from .overrides import apply_overrides

_PRESETS = "rotorrub.rotor.fe.presets"

_ROSS_ELEMENTS = {"ShaftElement", "DiskElement", "BearingElement", "SealElement"}
_ROSS_REFUSED = {
    "PointMass": "point masses (on linked nodes)", "MagneticBearingElement": "magnetic bearings",
    "CouplingElement": "couplings", "GearElement": "gears", "BearingFluidFlow": "fluid-flow bearings",
    "BallBearingElement": "ball bearings (save the rotor with plain BearingElement coefficients)",
    "RollerBearingElement": "roller bearings (save the rotor with plain BearingElement coefficients)",
    "CylindricalBearing": "cylindrical bearings (save the rotor with plain BearingElement coefficients)",
}
_COSMETIC = {"color", "tag", "scale_factor"}
_UNMODELLED_ZERO = ("kzz", "czz", "mzz", "mxx", "mxy", "myx", "myy")


def preset_names() -> list[str]:
    """Names of the packaged finite-element rotor presets."""
    root = resources.files(_PRESETS)
    return sorted(p.name[:-5] for p in root.iterdir() if p.name.endswith(".toml"))


def preset_text(name: str) -> str:
    if name not in preset_names():
        raise ParameterError(f"unknown finite-element preset {name!r}; available: {', '.join(preset_names())}")
    return resources.files(_PRESETS).joinpath(f"{name}.toml").read_text(encoding="utf-8")


def _read_toml(path: Path, shown: str) -> dict[str, Any]:
    if path.is_dir():
        raise ParameterError(f"rotor file {shown!r} is a folder; give a .toml file")
    if not path.is_file():
        raise ParameterError(f"rotor file {shown!r} not found")
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{shown}: malformed TOML ({exc})") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ParameterError(f"{shown}: cannot be read ({exc})") from None


def is_fe_source(source: str | Path) -> bool:
    """Whether ``source`` (a preset name or a path) is a finite-element rotor, ROSS or machine file."""
    if is_preset_name(source):
        return str(source) in preset_names()
    path = Path(source).expanduser()
    if not path.is_file():
        return False
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, OSError, UnicodeDecodeError):
        return False
    return fe_document_kind(doc) is not None


def load_rotor(source: str | Path, overrides: dict[str, str] | None = None) -> FERotor:
    """A checked :class:`~rotorrub.rotor.fe.assembly.FERotor` from a preset name, a rotor file (rotorrub's or ROSS's) or a
    machine file, with ``overrides`` (``--set`` keys of the module docs). Raises ParameterError (one line, naming the field)."""
    if is_preset_name(source):
        name = str(source)
        doc = tomllib.loads(preset_text(name))
        shown, folder = f"preset {name}", None
    else:
        path = Path(source).expanduser()
        shown, folder = str(source), path.parent
        doc = _read_toml(path, shown)
    rotor_parts = _document(doc, shown, folder, depth=0)
    rotor = build_rotor(*rotor_parts, source=shown)
    if overrides:
        rotor = apply_overrides(rotor, overrides)
    return rotor


def load_machine(source: str | Path, overrides: dict[str, str] | None = None) -> Machine:
    """A checked :class:`~rotorrub.rotor.fe.machine.Machine` from a machine file (or a preset name, or a rotor file: a machine
    without nonlinear elements), with ``overrides`` (``--set``: the rotor's keys of the module docs and the machine's,
    :data:`~rotorrub.rotor.fe.machine.MACHINE_SET_HELP`). ParameterError (one line, naming the field) for bad input."""
    overrides = dict(overrides or {})
    machine_sets = {k: v for k, v in overrides.items() if is_machine_key(k)}
    rotor = load_rotor(source, {k: v for k, v in overrides.items() if k not in machine_sets})
    if is_preset_name(source):
        doc, shown = tomllib.loads(preset_text(str(source))), f"preset {source}"
    else:
        shown = str(source)
        doc = _read_toml(Path(source).expanduser(), shown)
    if fe_document_kind(doc) == "machine":
        machine = read_machine(doc, shown, rotor, toml_tables(doc, "bearing", shown))
    else:
        machine = read_machine({}, shown, rotor, [])
    if machine_sets:
        machine = apply_machine_overrides(machine, machine_sets, rotor)
    return machine


def _document(doc: dict, shown: str, folder: Path | None, depth: int):
    kind = fe_document_kind(doc)
    if kind == "ross":
        return _ross(doc, shown)
    if kind == "rotorrub":
        return _own(doc, shown)
    if kind == "machine":
        return _machine(doc, shown, folder, depth)
    raise ParameterError(f"{shown}: not a rotor file: expected [[section]] tables (rotorrub's), a ROSS file (ross_version, "
                         "ShaftElement_* tables) or a machine file (rotor = \"file.toml\")")


def _machine(doc: dict, shown: str, folder: Path | None, depth: int):
    if depth >= 1:
        raise ParameterError(f"{shown}: rotor = ... names another machine file; name a rotor file (rotorrub's or ROSS's)")
    known = {"rotor", "unbalance", "bearing", "title"} | NONLINEAR_KEYS
    unknown = set(doc) - known
    if unknown:
        raise ParameterError(f"{shown}: unknown key {sorted(unknown)[0]!r} in a machine file; known: {', '.join(sorted(known))}")
    for i, t in enumerate(toml_tables(doc, "bearing", shown)):
        if t.get("model") != "oil-film":
            raise ParameterError(f"{shown}: bearing {i}: a machine file's [[bearing]] needs model = \"oil-film\" (linear bearings "
                                 "belong in the rotor file), got model = {t.get('model')!r}")
    ref = doc["rotor"]
    if not isinstance(ref, str) or not ref.strip():
        raise ParameterError(f"{shown}: rotor must be a file path or a finite-element preset name, got {ref!r}")
    if is_preset_name(ref):
        if ref not in preset_names():
            raise ParameterError(f"{shown}: rotor = {ref!r}: unknown finite-element preset; available: {', '.join(preset_names())}")
        inner, inner_shown = tomllib.loads(preset_text(ref)), f"preset {ref}"
    else:
        p = Path(ref).expanduser()
        if not p.is_absolute() and folder is not None:
            p = folder / p
        if not p.exists():
            raise ParameterError(f"{shown}: rotor = {ref!r}: file {str(p)!r} not found (a relative path is read from the machine file's folder)")
        inner, inner_shown = _read_toml(p, str(p)), str(p)
    elements, disks, bearings, unbalances = _document(inner, inner_shown, p.parent if not is_preset_name(ref) else None, depth + 1)
    extra = _unbalances(doc.get("unbalance", []), shown)
    return elements, disks, bearings, tuple(unbalances) + tuple(extra)


def _number(table: dict, key: str, where: str, default: float | None = None, *, lo: float | None = None, strict: bool = False) -> float:
    if key not in table:
        if default is None:
            raise ParameterError(f"{where}: {key} is missing")
        return default
    v = table[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ParameterError(f"{where}: {key} must be a number, got {v!r}")
    v = float(v)
    if not math.isfinite(v):
        raise ParameterError(f"{where}: {key} must be finite, got {v!r}")
    if lo is not None and (v <= lo if strict else v < lo):
        raise ParameterError(f"{where}: {key} must be {'>' if strict else '>='} {lo:g}, got {v:g}")
    return v


def _node(table: dict, where: str, key: str = "node") -> int:
    if key not in table:
        raise ParameterError(f"{where}: {key} is missing")
    v = table[key]
    if isinstance(v, bool) or not isinstance(v, int):
        raise ParameterError(f"{where}: {key} must be an integer node number, got {v!r}")
    return v


def _unbalances(tables, shown: str) -> list[Unbalance]:
    if isinstance(tables, dict):
        tables = [tables]
    out = []
    for i, t in enumerate(tables):
        where = f"{shown}: unbalance {i}"
        if not isinstance(t, dict):
            raise ParameterError(f"{shown}: unbalance must be [[unbalance]] tables")
        refuse_unknown_keys(t, {"node", "magnitude", "phase"}, where)
        out.append(Unbalance(_node(t, where), _number(t, "magnitude", where, lo=0.0), math.radians(_number(t, "phase", where, 0.0))))
    return out


def _own(doc: dict, shown: str):
    refuse_unknown_keys(doc, {"material", "section", "disk", "bearing", "unbalance", "title"}, shown)
    materials: dict[str, Material] = {}
    for i, t in enumerate(toml_tables(doc, "material", shown)):
        where = f"{shown}: material {i}"
        refuse_unknown_keys(t, {"name", "rho", "E", "G", "poisson"}, where)
        name = t.get("name")
        if not isinstance(name, str) or not name:
            raise ParameterError(f"{where}: name must be a non-empty string")
        materials[name] = _material(t, where, "G", "poisson")
    elements: list[ShaftElement] = []
    n = 0
    sections = toml_tables(doc, "section", shown)
    if not sections:
        raise ParameterError(f"{shown}: no [[section]] tables; a rotor needs at least one shaft section")
    keys = {"material", "length", "elements", "od", "id", "odl", "odr", "idl", "idr", "alpha", "beta", "shear_effects", "rotary_inertia", "gyroscopic"}
    for i, t in enumerate(sections):
        where = f"{shown}: section {i}"
        refuse_unknown_keys(t, keys, where)
        mat = t.get("material")
        if mat not in materials:
            raise ParameterError(f"{where}: material {mat!r} is not one of the [[material]] names ({', '.join(materials) or 'none given'})")
        length = _number(t, "length", where, lo=0.0, strict=True)
        count = t.get("elements", 1)
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise ParameterError(f"{where}: elements must be an integer >= 1, got {count!r}")
        for a, b in (("od", "odl"), ("od", "odr"), ("id", "idl"), ("id", "idr")):
            if a in t and b in t:
                raise ParameterError(f"{where}: give {a} or {b}, not both")
        odl = _number(t, "odl" if "odl" in t else "od", where, lo=0.0)
        odr = _number(t, "odr", where, lo=0.0) if "odr" in t else (odl if "odl" in t else odl)
        idl = _number(t, "idl" if "idl" in t else "id", where, 0.0, lo=0.0)
        idr = _number(t, "idr", where, lo=0.0) if "idr" in t else idl
        flags = {}
        for f in ("shear_effects", "rotary_inertia", "gyroscopic"):
            v = t.get(f, True)
            if not isinstance(v, bool):
                raise ParameterError(f"{where}: {f} must be true or false, got {v!r}")
            flags[f] = v
        alpha, beta = _number(t, "alpha", where, 0.0, lo=0.0), _number(t, "beta", where, 0.0, lo=0.0)
        for k in range(count):
            s0, s1 = k / count, (k + 1) / count
            elements.append(ShaftElement(n, length / count, idl + (idr - idl) * s0, odl + (odr - odl) * s0, idl + (idr - idl) * s1,
                                         odl + (odr - odl) * s1, materials[mat], alpha, beta, **flags))
            n += 1
    disks = []
    for i, t in enumerate(toml_tables(doc, "disk", shown)):
        where = f"{shown}: disk {i}"
        refuse_unknown_keys(t, {"node", "m", "Id", "Ip"}, where)
        disks.append(Disk(_node(t, where), _number(t, "m", where, lo=0.0), _number(t, "Id", where, 0.0, lo=0.0), _number(t, "Ip", where, 0.0, lo=0.0)))
    bearings = []
    for i, t in enumerate(toml_tables(doc, "bearing", shown)):
        where = f"{shown}: bearing {i}"
        refuse_unknown_keys(t, {"node", "rigid", "frequency", "name", *COEFFICIENTS}, where)
        node = _node(t, where)
        rigid = t.get("rigid", False)
        if not isinstance(rigid, bool):
            raise ParameterError(f"{where}: rigid must be true or false")
        if rigid:
            if set(t) & set(COEFFICIENTS):
                raise ParameterError(f"{where}: a rigid bearing takes no coefficients; drop {sorted(set(t) & set(COEFFICIENTS))[0]} or rigid")
            bearings.append(Bearing(node, {}, rigid=True, name=str(t.get("name", ""))))
            continue
        coeffs, freq = _coefficients(t, where, defaults_yy=False)
        bearings.append(Bearing(node, coeffs, freq, "linear", name=str(t.get("name", ""))))
    return elements, disks, bearings, _unbalances(doc.get("unbalance", []), shown)


def _material(t: dict, where: str, gkey: str, nukey: str) -> Material:
    rho = _number(t, "rho", where, lo=0.0)
    E = _number(t, "E", where, lo=0.0, strict=True) if "E" in t else None
    G = _number(t, gkey, where, lo=0.0, strict=True) if gkey in t else None
    nu = _number(t, nukey, where) if nukey in t else None
    given = [v is not None for v in (E, G, nu)]
    if sum(given) < 2:
        raise ParameterError(f"{where}: give two of E, {gkey} and {nukey}")
    if E is None:
        E = G * 2 * (1 + nu)
    elif G is None:
        if not -1 < nu < 0.5:
            raise ParameterError(f"{where}: {nukey} must lie in (-1, 0.5), got {nu:g}")
        G = E / (2 * (1 + nu))
    return Material(str(t.get("name", "")), rho, E, G)


def _values(t: dict, key: str, where: str) -> tuple[float, ...] | None:
    if key not in t:
        return None
    v = t[key]
    items = v if isinstance(v, list) else [v]
    if not items:
        raise ParameterError(f"{where}: {key} is an empty list")
    for x in items:
        if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
            raise ParameterError(f"{where}: {key} must hold finite numbers, got {v!r}")
    return tuple(float(x) for x in items)


def _coefficients(t: dict, where: str, defaults_yy: bool) -> tuple[dict, tuple[float, ...] | None]:
    freq = _values(t, "frequency", where)
    coeffs = {}
    for name in COEFFICIENTS:
        v = _values(t, name, where)
        if v is None and defaults_yy and name in ("kyy", "cyy"):
            v = _values(t, name[0] + "xx", where)
        coeffs[name] = v if v is not None else (0.0,)
    if freq is not None and len(freq) == 1 and all(len(v) == 1 for v in coeffs.values()):
        freq = None  # a one-speed "table" is a constant
    for name, v in coeffs.items():
        if len(v) != 1 and (freq is None or len(v) != len(freq)):
            have = "no frequency" if freq is None else f"frequency has {len(freq)}"
            raise ParameterError(f"{where}: {name} has {len(v)} values but {have}; give one value (a constant) or one per entry of frequency")
    if freq is not None and len(freq) != 1:
        for name, v in coeffs.items():
            if len(v) == 1:
                coeffs[name] = v * len(freq)
    return coeffs, freq


def _ross(doc: dict, shown: str):
    elements, disks, bearings = [], [], []
    for key, table in doc.items():
        if key in ("ross_version", "parameters") or key.startswith("_"):
            continue
        cls, _, tag = key.partition("_")
        where = f"{shown}: [{key}]"
        if cls in _ROSS_REFUSED:
            raise ParameterError(f"{where}: rotorrub does not model {_ROSS_REFUSED[cls]}; remove the element or replace it")
        if cls not in _ROSS_ELEMENTS or not isinstance(table, dict):
            raise ParameterError(f"{where}: unknown ROSS element {cls!r}; rotorrub reads ShaftElement, DiskElement, BearingElement, SealElement")
        if cls == "ShaftElement":
            elements.append(_ross_shaft(table, where))
        elif cls == "DiskElement":
            refuse_unknown_keys(table, {"n", "m", "Id", "Ip"} | _COSMETIC, where)
            disks.append(Disk(_node(table, where, "n"), _number(table, "m", where, lo=0.0), _number(table, "Id", where, lo=0.0), _number(table, "Ip", where, lo=0.0)))
        else:
            bearings.append(_ross_bearing(table, where, tag, seal=cls == "SealElement"))
    if not elements:
        raise ParameterError(f"{shown}: a ROSS file without ShaftElement tables")
    return elements, disks, bearings, []


def _ross_shaft(t: dict, where: str) -> ShaftElement:
    known = {"L", "idl", "odl", "idr", "odr", "n", "axial_force", "torque", "shear_effects", "rotary_inertia", "gyroscopic",
             "shear_method_calc", "alpha", "beta", "material"} | _COSMETIC
    refuse_unknown_keys(t, known, where)
    for key in ("axial_force", "torque"):
        if _number(t, key, where, 0.0) != 0.0:
            raise ParameterError(f"{where}: {key} = {t[key]!r}: rotorrub does not model axial force or torque (axial and torsional "
                                 "motion are out of scope); set it to 0")
    method = t.get("shear_method_calc", "cowper")
    if method != "cowper":
        raise ParameterError(f"{where}: shear_method_calc = {method!r}: rotorrub uses Cowper's shear coefficient; save with \"cowper\"")
    mat = t.get("material")
    if not isinstance(mat, dict):
        raise ParameterError(f"{where}: material must be a table [{where.split('[', 1)[1][:-1]}.material] with rho, E, G_s (ROSS's save writes one)")
    refuse_unknown_keys(mat, {"name", "rho", "E", "G_s", "Poisson", "color"}, f"{where}.material")
    material = _material(mat, f"{where}.material", "G_s", "Poisson")
    odl = _number(t, "odl", where)
    idl = _number(t, "idl", where)
    flags = {}
    for f in ("shear_effects", "rotary_inertia", "gyroscopic"):
        v = t.get(f, True)
        if not isinstance(v, bool):
            raise ParameterError(f"{where}: {f} must be true or false")
        flags[f] = v
    return ShaftElement(_node(t, where, "n"), _number(t, "L", where), idl, odl, _number(t, "idr", where, idl), _number(t, "odr", where, odl),
                        material, _number(t, "alpha", where, 0.0), _number(t, "beta", where, 0.0), **flags)


def _ross_bearing(t: dict, where: str, tag: str, seal: bool = False) -> Bearing:
    # A seal's leakage [kg/s] is information, not dynamics: read past it.
    known = {"n", "frequency", *COEFFICIENTS, *_UNMODELLED_ZERO, "n_link"} | _COSMETIC | ({"seal_leakage"} if seal else set())
    refuse_unknown_keys(t, known, where)
    if "n_link" in t:
        raise ParameterError(f"{where}: n_link = {t['n_link']!r}: bearings linked to a support node are not modelled; ground the bearing")
    for key in _UNMODELLED_ZERO:
        v = _values(t, key, where)
        if v is not None and any(x != 0 for x in v):
            what = "bearing mass" if key.startswith("m") else "axial stiffness/damping (axial motion is out of scope)"
            raise ParameterError(f"{where}: {key} = {list(v)!r}: rotorrub does not model {what}; set it to 0")
    coeffs, freq = _coefficients(t, where, defaults_yy=True)
    return Bearing(_node(t, where, "n"), coeffs, freq, "ross", name=tag)
