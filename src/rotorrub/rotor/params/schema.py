"""Physical parameters of the rotor-disk-bearing-stator system, in SI units.

Keys are the symbols of docs/model.md. :class:`Params` is immutable and validated
on construction; every error is a :class:`ParameterError` whose message names
the field and says how to fix it.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from dataclasses import dataclass, field
from collections.abc import Iterable
from typing import Any

from ...dynamics.numbers import is_subnormal
from ...errors import ParameterError  # noqa: F401  (the parameter layer's error is the package's one)


def _f(unit: str, doc: str, rule: str) -> Any:
    return field(metadata={"unit": unit, "doc": doc, "rule": rule})


@dataclass(frozen=True)
class Params:
    """All inputs of the rotor model.

    Rules (checked on construction): masses, stiffnesses and lengths are
    ``> 0``; damping coefficients, friction ``f``, bow ``r0`` and unbalance
    eccentricity ``em`` are ``>= 0``. Stator keys (``ms``, ``cs``, ``ks``)
    are unused with ``stator = "rigid"``; bearing keys (``mu``, ``R``, ``L``,
    ``c``, ``max_eccentricity``) are unused with ``bearing = "rigid"``
    (:attr:`unused_keys`).
    """

    m1: float = _f("kg", "disk mass", "positive")
    m2: float = _f("kg", "lumped journal (bearing) mass", "positive")
    c1: float = _f("N s/m", "disk (shaft) viscous damping", "nonneg")
    c2: float = _f("N s/m", "journal viscous damping", "nonneg")
    k: float = _f("N/m", "shaft stiffness", "positive")
    ks1: float = _f("N/m", "disk-stator contact (rub) stiffness", "positive")
    r0: float = _f("m", "initial shaft bow", "nonneg")
    beta: float = _f("rad", "angle between unbalance and bow", "finite")
    em: float = _f("m", "mass eccentricity of the disk (unbalance)", "nonneg")
    h: float = _f("m", "radial rub clearance between disk and stator", "positive")
    g: float = _f("m/s^2", "gravitational acceleration", "nonneg")
    f: float = _f("-", "Coulomb friction coefficient disk-stator", "nonneg")
    ms: float = _f("kg", "stator mass", "positive")
    cs: float = _f("N s/m", "stator support damping", "nonneg")
    ks: float = _f("N/m", "stator support stiffness", "positive")
    mu: float = _f("Pa s", "oil dynamic viscosity", "positive")
    R: float = _f("m", "journal bearing radius", "positive")
    L: float = _f("m", "journal bearing length", "positive")
    c: float = _f("m", "journal bearing radial clearance", "positive")
    stator: str = field(default="rigid", metadata={"unit": "", "doc": "stator model", "rule": "choice:rigid,dynamic"})
    bearing: str = field(
        default="oil-film", metadata={"unit": "", "doc": "bearing model", "rule": "choice:oil-film,rigid"}
    )
    max_eccentricity: float = field(
        default=0.999,
        metadata={
            "unit": "-",
            "doc": "journal eccentricity ratio |journal|/c counted as bearing failure",
            "rule": "unit-open",
        },
    )

    def __post_init__(self) -> None:
        for fl in dataclasses.fields(self):
            _check(fl.name, getattr(self, fl.name), fl.metadata["rule"])
        # Each value may be fine alone while a ratio the equations use (em / h, h / c) is not a float:
        # refused here, naming the key, so no entry point blames the speed for it.
        check_scalable(self)

    def replace(self, **overrides: Any) -> Params:
        """A copy with some keys changed (validated like the original)."""
        return from_mapping({**self.to_dict(), **overrides}, source="overrides")

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @property
    def unused_keys(self) -> dict[str, str]:
        """Keys the chosen models ignore, each with the reason (``{"ks": "stator = rigid", ...}``)."""
        out = {}
        if self.stator == "rigid":
            out.update(dict.fromkeys(("ms", "cs", "ks"), "stator = rigid"))
        if self.bearing == "rigid":
            out.update(dict.fromkeys(("mu", "R", "L", "c", "max_eccentricity"), "bearing = rigid"))
        return out

    def check_used(self, keys: Iterable[str], action: str) -> None:
        """Refuse to change a key the chosen models ignore (the one rule for every entry point).

        ``action`` says what was asked (``"setting it"``, ``"sweeping it"``).
        Raises :class:`ParameterError` naming the first such key, why it is
        unused and what to set instead, e.g. ``ks: unused with stator =
        rigid, so setting it changes nothing; set stator = dynamic ...``.
        """
        unused = self.unused_keys
        for name in keys:
            if name in unused:
                fix = (
                    "stator = dynamic (e.g. the paper-stator preset)"
                    if unused[name].startswith("stator")
                    else "bearing = oil-film"
                )
                raise ParameterError(f"{name}: unused with {unused[name]}, so {action} changes nothing; set {fix}")


FIELDS = {fl.name: fl for fl in dataclasses.fields(Params)}
NUMERIC_KEYS = tuple(k for k, fl in FIELDS.items() if not fl.metadata["rule"].startswith("choice"))


def describe(key: str) -> str:
    meta = FIELDS[key].metadata
    return f"{meta['doc']} [{meta['unit']}]" if meta["unit"] else meta["doc"]


# The largest value of each kind a rotor can have, an order of magnitude or more above the largest built:
# past these a number is a typo or a unit slip (mm for m), and the equations, though they may still
# be floats, describe no machine.
CEILINGS = {
    "kg": (1e7, "ten times the heaviest turbine-generator rotor"),
    "N/m": (1e14, "a thousand times the stiffest stator of the paper"),
    "N s/m": (1e12, "far beyond any bearing or support damping"),
    "m": (100.0, "a rotor part longer than any machine"),
    "m/s^2": (1e4, "a thousand times gravity"),
    "Pa s": (1e3, "a thousand times a heavy gear oil"),
    "-": (100.0, "a friction coefficient is of order 1"),
}


def _check(name: str, value: Any, rule: str) -> None:
    if rule.startswith("choice:"):
        choices = rule.split(":", 1)[1].split(",")
        if value not in choices:
            raise ParameterError(f"{name}: must be one of {', '.join(repr(c) for c in choices)}, got {value!r}")
        return
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{name}: expected a number in SI units ({describe(name)}), got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ParameterError(f"{name}: must be a finite number ({describe(name)}), got {value!r}")
    if is_subnormal(v):
        # A subnormal value has lost its precision, and its reciprocal (every length and mass is divided
        # by somewhere) overflows: it cannot be a physical input.
        zero = " (or 0 to switch it off)" if rule == "nonneg" else ""
        raise ParameterError(f"{name}: {value!r} is a subnormal number ({describe(name)}); give a value of at least "
                             f"{sys.float_info.min:.3g}{zero} in SI units")
    if rule == "positive" and v <= 0.0:
        raise ParameterError(f"{name}: must be > 0 ({describe(name)}), got {value!r}; give a positive SI value")
    if rule == "nonneg" and v < 0.0:
        raise ParameterError(f"{name}: must be >= 0 ({describe(name)}), got {value!r}; use 0 to switch it off")
    if rule == "unit-open" and not 0.0 < v < 1.0:
        raise ParameterError(f"{name}: must lie strictly between 0 and 1, got {value!r}")
    unit = FIELDS[name].metadata["unit"] if name in FIELDS else ""
    if unit in CEILINGS and abs(v) > CEILINGS[unit][0]:
        ceiling, what = CEILINGS[unit]
        raise ParameterError(f"{name}: {v:g} {unit} is beyond any machine ({describe(name)}; at most {ceiling:g} {unit}, "
                             f"{what}); give the value in SI units")


def coerce(name: str, raw: Any) -> Any:
    """Convert a raw value (TOML value or ``--set`` string) for key ``name``."""
    if name not in FIELDS:
        known = ", ".join(FIELDS)
        raise ParameterError(f"unknown parameter {name!r}; known keys: {known}")
    rule = FIELDS[name].metadata["rule"]
    if rule.startswith("choice"):
        return raw if not isinstance(raw, str) else raw.strip()
    if isinstance(raw, str):
        try:
            return float(raw)
        except ValueError:
            raise ParameterError(f"{name}: {raw!r} is not a number; give an SI float such as 1e-4") from None
    if isinstance(raw, int) and not isinstance(raw, bool):
        return float(raw)
    return raw


def from_mapping(values: dict[str, Any], source: str) -> Params:
    """Build :class:`Params` from a flat mapping (values coerced and checked).

    Every numeric key is required; ``stator``, ``bearing`` and
    ``max_eccentricity`` have defaults. Raises :class:`ParameterError`
    naming the first bad or missing key.
    """
    coerced = {k: coerce(k, v) for k, v in values.items()}
    required = [k for k, fl in FIELDS.items() if fl.default is dataclasses.MISSING]
    missing = [k for k in required if k not in coerced]
    if missing:
        raise ParameterError(f"{source}: missing parameter(s) {', '.join(missing)}; every numeric key must be given")
    return Params(**coerced)


# The fastest rotors built spin at about 5e4 rad/s (micro gas turbines, ultracentrifuges); a speed 20 times
# that is no machine, and past it the dimensionless equations (divided by m speed^2 h) lose every force
# but inertia to rounding, so the answer would be a number without a meaning.
MAX_SPEED = 1.0e6  # rad/s


def _is_numpy_bool(value: Any) -> bool:
    return type(value).__module__ == "numpy" and type(value).__name__ in ("bool", "bool_")


def real_number(value: Any) -> float | None:
    """``value`` as a float when it is a real number (int, float, numpy integer or floating), else None.

    A bool (Python's or numpy's) is a flag, and a string is text: neither is
    a number here, although ``float()`` would take them.
    """
    import numbers

    if isinstance(value, (bool, str, bytes)) or _is_numpy_bool(value):
        return None
    if not isinstance(value, numbers.Real):
        return None
    return float(value)


def check_speed(speed: Any, name: str = "speed") -> float:
    """A shaft speed as a float [rad/s]: a real number in (0, :data:`MAX_SPEED`], else :class:`ParameterError`.

    ``True``/``False`` (and numpy's bools) are refused although Python counts
    them as 1 and 0: a flag is not a speed; so is a string such as ``"800"``.
    A subnormal speed (below 2.2e-308) is refused as well: nothing derived
    from it can be computed. Every entry point that takes a speed uses this.
    """
    if isinstance(speed, bool) or _is_numpy_bool(speed):
        raise ParameterError(f"{name}: {speed!r} is a flag, not a speed; give the shaft speed in rad/s, e.g. 361.0")
    value = real_number(speed)
    if value is None:
        raise ParameterError(f"{name}: {speed!r} is not a number; give the shaft speed in rad/s, e.g. 361.0")
    if not (value > 0.0 and math.isfinite(value)):
        raise ParameterError(f"{name}: must be a finite number > 0 rad/s, got {speed!r}")
    if value < sys.float_info.min:
        raise ParameterError(f"{name}: {speed!r} rad/s is a subnormal number, not a shaft speed; give a speed in rad/s")
    if value > MAX_SPEED:
        raise ParameterError(f"{name}: {value:g} rad/s is beyond any rotor (at most {MAX_SPEED:g} rad/s); "
                             "give the shaft speed in rad/s")
    return value


def _film(p: Params) -> float:
    return p.mu * p.R * p.L * (p.R / p.c) ** 2 * (p.L / (2.0 * p.R)) ** 2


# The ratios of the dimensionless equations (params.nondim), each with the keys that raise it (numerators)
# and lower it (denominators), the power of 1/speed it carries, and its value at speed W. A ratio that
# overflows at MAX_SPEED overflows at every speed: then a parameter is at fault, not the speed.
SCALED_TERMS = (
    ("c1 / (m1 speed)", ("c1",), ("m1",), 1, lambda p, W: p.c1 / (p.m1 * W)),
    ("k / (m1 speed^2)", ("k",), ("m1",), 2, lambda p, W: p.k / (p.m1 * W * W)),
    ("ks1 / (m1 speed^2)", ("ks1",), ("m1",), 2, lambda p, W: p.ks1 / (p.m1 * W * W)),
    ("em / h", ("em",), ("h",), 0, lambda p, W: p.em / p.h),
    ("k r0 / (m1 speed^2 h)", ("k", "r0"), ("m1", "h"), 2, lambda p, W: p.k * p.r0 / (p.m1 * W * W * p.h)),
    ("g / (speed^2 h)", ("g",), ("h",), 2, lambda p, W: p.g / (W * W * p.h)),
    ("c2 / (m2 speed)", ("c2",), ("m2",), 1, lambda p, W: p.c2 / (p.m2 * W)),
    ("k / (2 m2 speed^2)", ("k",), ("m2",), 2, lambda p, W: p.k / (2.0 * p.m2 * W * W)),
    ("mu R L (R/c)^2 (L/2R)^2 / (m2 speed h)", ("mu", "R", "L"), ("c", "m2", "h"), 1,
     lambda p, W: _film(p) / (p.m2 * W * p.h)),
    ("h / c", ("h",), ("c",), 0, lambda p, W: p.h / p.c),
    ("cs / (ms speed)", ("cs",), ("ms",), 1, lambda p, W: p.cs / (p.ms * W)),
    ("ks / (ms speed^2)", ("ks",), ("ms",), 2, lambda p, W: p.ks / (p.ms * W * W)),
    ("ks1 / (ms speed^2)", ("ks1",), ("ms",), 2, lambda p, W: p.ks1 / (p.ms * W * W)),
)


def scaling_overflow(params: Params, speed: float) -> tuple | None:
    """The first of :data:`SCALED_TERMS` that is not a finite float at ``speed`` [rad/s] (None: all are);
    the terms of a model left out (the stator's with ``stator = rigid``) do not count."""
    unused = params.unused_keys
    for term in SCALED_TERMS:
        if any(k in unused for k in (*term[1], *term[2])):
            continue
        try:
            value = term[4](params, speed)
        except (ZeroDivisionError, OverflowError):
            value = math.inf
        if not math.isfinite(value):
            return term
    return None


def check_scalable(params: Params) -> None:
    """Refuse parameters for which a ratio of the dimensionless equations overflows at every speed (even
    :data:`MAX_SPEED`), naming the key at fault: the one that pushes the ratio furthest, in orders of
    magnitude, towards overflow (``em = 1e308`` over ``h = 1e-3``: em)."""
    term = scaling_overflow(params, MAX_SPEED)
    if term is None:
        return
    formula, up, down = term[0], term[1], term[2]
    values = params.to_dict()

    def push(key: str, sign: float) -> float:
        v = abs(float(values[key]))
        return -math.inf if v == 0.0 else sign * math.log10(v)

    key = max([(push(k, 1.0), k) for k in up] + [(push(k, -1.0), k) for k in down])[1]
    raise ParameterError(f"{key}: {values[key]!r} makes the dimensionless coefficient {formula} overflow at every "
                         f"shaft speed ({', '.join(f'{k} = {values[k]:g}' for k in (*up, *down))}); give a physical "
                         f"value in SI units ({describe(key)})")


def check_params(params: Any, where: str) -> Params:
    """``params`` itself if it is a :class:`Params`; a plain mapping gets a :class:`TypeError` naming the fix.

    A dict is refused rather than read as overrides of some preset: which
    preset it would extend is the caller's choice, not a guess.
    """
    if isinstance(params, Params):
        return params
    if isinstance(params, dict):
        raise TypeError(
            f"{where}: params must be a rotorrub Params, got a dict; build it with "
            "rotorrub.load_params('paper-rigid', your_dict) (a preset or .toml path plus overrides)"
        )
    raise TypeError(
        f"{where}: params must be a rotorrub Params (from rotorrub.load_params), got {type(params).__name__}"
    )


