"""``--set`` on a finite-element rotor: ``unbalance.I.magnitude``, ``disk.I.m``, ``bearing.I.kxx``... (:mod:`.files`'
module docs), apart from the file readers so that :mod:`.machine` applies them too (a sweep's grid point) without
importing :mod:`.files`, which imports it."""

from __future__ import annotations

import math
from dataclasses import replace

from ..params.schema import ParameterError
from .assembly import COEFFICIENTS, FERotor, build_rotor

# --- --set on a rotor --------------------------------------------------------------------------------

_SETTABLE = {
    "unbalance": ("node", "magnitude", "phase"),
    "disk": ("m", "Id", "Ip"),
    "bearing": COEFFICIENTS,
    "element": ("alpha", "beta"),
}


def apply_overrides(rotor: FERotor, overrides: dict[str, str]) -> FERotor:
    """``rotor`` with ``--set`` values (module docs); each key ``TABLE.INDEX.FIELD``, refused in one line when unknown."""
    parts = {"unbalance": list(rotor.unbalances), "disk": list(rotor.disks), "bearing": list(rotor.bearings), "element": list(rotor.elements)}
    for key, raw in overrides.items():
        table, _, rest = key.partition(".")
        index, _, field = rest.partition(".")
        if table not in _SETTABLE or not index.isdigit() or field not in _SETTABLE[table]:
            raise ParameterError(f"{key}: unknown key for a finite-element rotor; give TABLE.INDEX.FIELD, e.g. unbalance.0.magnitude=2e-4 "
                                 f"({'; '.join(f'{t}.I.' + '|'.join(f) for t, f in _SETTABLE.items())})")
        items = parts[table]
        i = int(index)
        if i >= len(items):
            raise ParameterError(f"{key}: the rotor has {len(items)} {table}{'s' if len(items) != 1 else ''} (indices 0..{len(items) - 1})")
        try:
            value = float(raw) if field != "node" else int(raw)
        except ValueError:
            raise ParameterError(f"{key}: {raw!r} is not a {'node number' if field == 'node' else 'number'}") from None
        if field != "node" and not math.isfinite(value):
            raise ParameterError(f"{key}: must be finite, got {raw!r}")
        obj = items[i]
        if table == "unbalance":
            items[i] = replace(obj, **{field: math.radians(value) if field == "phase" else value})
        elif table == "bearing":
            if obj.rigid:
                raise ParameterError(f"{key}: bearing {i} is rigid; it has no coefficients")
            items[i] = replace(obj, coefficients={**obj.coefficients, field: (value,) * (len(obj.frequency) if obj.frequency else 1)}, _splines={})
        else:
            items[i] = replace(obj, **{field: value})
    return build_rotor(parts["element"], parts["disk"], parts["bearing"], parts["unbalance"], source=rotor.source)
