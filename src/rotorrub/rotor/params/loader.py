"""Loading parameters: packaged TOML presets, users' TOML files, overrides.

A TOML file may group keys in tables (``[disk]``, ``[bearing]``, ...) for
reading; all keys share one flat namespace. A user's file may start from a
preset with ``extends = "paper-rigid"`` and change only some keys.

Which is which: a :class:`~pathlib.Path`, or a string with a path separator
or a ``.toml`` suffix, is a file; any other string is a packaged preset
(:func:`is_preset_name`).
"""

from __future__ import annotations

import math
import os
import tomllib
from collections.abc import Iterable
from importlib import resources
from pathlib import Path
from typing import Any

from .schema import FIELDS, NUMERIC_KEYS, ParameterError, Params, coerce, describe, from_mapping

_PRESET_PACKAGE = "rotorrub.rotor.params.presets"


def preset_names() -> list[str]:
    """Names of the packaged presets, sorted."""
    root = resources.files(_PRESET_PACKAGE)
    return sorted(p.name[: -len(".toml")] for p in root.iterdir() if p.name.endswith(".toml"))


def preset_text(name: str) -> str:
    """The TOML source of a packaged preset."""
    if name not in preset_names():
        raise ParameterError(f"unknown preset {name!r}; available presets: {', '.join(preset_names())}")
    return resources.files(_PRESET_PACKAGE).joinpath(f"{name}.toml").read_text(encoding="utf-8")


def _flatten(doc: dict[str, Any], source: str) -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for key, value in doc.items():
        items = value.items() if isinstance(value, dict) else [(key, value)]
        for k, v in items:
            if isinstance(v, dict):
                raise ParameterError(f"{source}: table [{key}.{k}] is nested too deep; use one level of tables")
            if k in flat:
                raise ParameterError(f"{source}: key {k!r} is given twice")
            flat[k] = v
    return flat


def fe_document_kind(doc: dict[str, Any]) -> str | None:
    """What a parsed TOML document is, when it is not a parameter file: ``"ross"`` (ROSS's ``Rotor.save``:
    ``ross_version``), ``"machine"`` (``rotor = "file.toml"``), ``"rotorrub"`` (a finite-element rotor file:
    ``[[section]]`` tables), else None (:mod:`rotorrub.rotor.fe.files`)."""
    if "ross_version" in doc:
        return "ross"
    if isinstance(doc.get("rotor"), str):
        return "machine"
    if isinstance(doc.get("section"), list):
        return "rotorrub"
    return None


def _parse(text: str, source: str) -> dict[str, Any]:
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{source}: malformed TOML ({exc})") from None
    kind = fe_document_kind(doc)
    if kind is not None:
        what = {"ross": "a ROSS rotor file", "machine": "a machine file", "rotorrub": "a finite-element rotor file"}[kind]
        raise ParameterError(f"{source}: {what}, not a parameter file of the Jeffcott rotor; the commands "
                             "that take finite-element rotors read it with --params (docs/guide/own-rotor.md lists "
                             "them), Python with rotorrub.rotor.fe.files.load_machine")
    return _flatten(doc, source)


def is_preset_name(source: str | Path) -> bool:
    """The rule that tells a preset name from a file: a :class:`~pathlib.Path`, or a string
    with a path separator (``/``, or the platform's) or ending in ``.toml``, is a file;
    any other string is the name of a packaged preset.

    No file system lookup takes part, so nothing in the current folder can
    stand in for a preset (``load_params("paper-rigid")`` is always the
    packaged one; a file of that name is ``load_params(Path("paper-rigid"))``
    or ``"./paper-rigid"``).
    """
    if isinstance(source, Path):
        return False
    text = str(source)
    separators = {"/", os.sep} | ({os.altsep} if os.altsep else set())
    return not (any(sep in text for sep in separators) or text.lower().endswith(".toml"))


def _read_file(path: Path, shown: str) -> dict[str, Any]:
    if path.is_dir():
        raise ParameterError(f"parameter file {shown!r} is a folder; give a .toml file or a preset name")
    if not path.is_file():
        raise ParameterError(f"parameter file {shown!r} not found; give an existing .toml path or a preset name")
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ParameterError(f"parameter file {shown!r} cannot be read: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise ParameterError(
            f"{shown}: malformed TOML (not UTF-8 text: byte {exc.object[exc.start]:#04x} at offset {exc.start}); "
            "save the file as UTF-8"
        ) from None
    return _parse(text, shown)


def _check_file_values(values: dict[str, Any], source: str) -> None:
    """Keys known and numbers written as numbers (a quoted ``m1 = "32"`` is a slip, not a value)."""
    for key, value in values.items():
        if key == "extends":
            continue
        if key not in FIELDS:
            raise ParameterError(f"{source}: unknown parameter {key!r}; known keys: {', '.join(FIELDS)}")
        if key in NUMERIC_KEYS and isinstance(value, str):
            raise ParameterError(
                f"{source}: {key} = {value!r} is a string; write the number without quotes ({_toml_number(key, value)}), "
                f"SI units: {describe(key)}"
            )


def _toml_number(key: str, text: str) -> str:
    """The TOML line a quoted value meant: ``m1 = 32.0`` for "32", ``m1 = 32.0  # kg`` for "32 kg"
    (a unit after the number is not TOML: it goes into a comment)."""
    number, _, rest = text.strip().partition(" ")
    try:
        value = float(number)
    except ValueError:
        return f"{key} = <a number>"
    if not math.isfinite(value):
        return f"{key} = <a finite number>"
    return f"{key} = {value!r}" + (f"  # {rest.strip()}" if rest.strip() else "")


def _read_source(source: str | Path, referrer: str | None = None, seen: tuple[str, ...] = ()) -> dict[str, Any]:
    """Flat values of a preset or file, ``extends`` chains resolved.

    ``referrer`` is the file whose ``extends`` named ``source`` (None at the
    top): a relative path is taken from that file's folder, never from the
    current directory, and a missing target is reported with the file that
    named it.
    """
    if is_preset_name(source):
        name = str(source)
        if name not in preset_names():
            where = f"{referrer}: extends = {name!r}: " if referrer else ""
            # Said, never done: a file of that name is not read in place of a preset.
            hint = f"; for the file {name!r}, give './{name}'" if referrer is None and Path(name).is_file() else ""
            raise ParameterError(
                f"{where}unknown preset {name!r}; available presets: {', '.join(preset_names())}{hint}"
            )
        shown, identity = f"preset {name}", f"preset:{name}"
        values = _parse(preset_text(name), shown)
        folder = None
    else:
        path = Path(source).expanduser()
        if referrer is not None and not path.is_absolute():
            path = Path(referrer).parent / path
        shown, identity = str(path), str(path.resolve())
        if referrer is not None and not path.exists():
            raise ParameterError(
                f"{referrer}: extends = {str(source)!r}: file {str(path)!r} not found "
                "(a relative path is read from the folder of the file that names it)"
            )
        values = _read_file(path, shown)
        folder = shown
    if identity in seen:
        raise ParameterError(f"{shown}: 'extends' chain comes back to {shown} (a cycle); end it at a preset or a full file")
    if len(seen) >= 8:
        raise ParameterError(f"{shown}: 'extends' chain is longer than 8 files (a cycle?)")
    _check_file_values(values, shown)
    base = values.pop("extends", None)
    if base is not None:
        if not isinstance(base, str) or not base.strip():
            raise ParameterError(f"{shown}: 'extends' must be a preset name or a path string, got {base!r}")
        if folder is None and not is_preset_name(base):
            raise ParameterError(f"{shown}: a packaged preset may extend only another preset, not {base!r}")
        values = {**_read_source(base, folder, (*seen, identity)), **values}
    return values


def load_params(source: str | Path = "paper-rigid", overrides: dict[str, Any] | None = None, **kw: Any) -> Params:
    """Parameters from a packaged preset or a TOML file, with overrides.

    >>> p = load_params("paper-stator", ks=7.5e10)
    >>> q = load_params("machines/mine.toml", {"mu": "0.02"})

    ``source`` is a preset name or a file by :func:`is_preset_name`: a
    :class:`~pathlib.Path`, or a string containing a path separator or
    ending in ``.toml``, is a file; any other string names a packaged preset
    (a file in the current folder never stands in for one). A file may
    start from another with ``extends = "paper-rigid"`` (a preset) or
    ``extends = "base.toml"`` (a path, relative to the file that says it).
    Numbers in a file must be TOML numbers, not quoted strings.

    Overrides may be given as a mapping or as keyword arguments (not the
    same key in both); values may be numbers or strings (as from the command
    line). Overriding a key that the chosen models ignore (``ks`` with
    ``stator = rigid``, ``mu`` with ``bearing = rigid``) is refused, as
    sweeping it is (:meth:`Params.check_used`). Raises
    :class:`ParameterError` with a one-line message for anything unusable.
    """
    values = _read_source(source)
    overrides = dict(overrides or {})
    for key in overrides.keys() & kw.keys():
        raise ParameterError(f"{key}: given twice (in overrides and as a keyword); give it once")
    changes = {**overrides, **kw}
    for key, raw in changes.items():
        values[key] = coerce(key, raw)
    params = from_mapping(values, source=str(source))
    params.check_used(changes, "setting it")
    return params


def parse_assignments(items: Iterable[str], option: str = "--set", example: str = "ks=7.5e10") -> dict[str, str]:
    """``["ks=7.5e10", "mu=0.02"]`` -> ``{"ks": "7.5e10", "mu": "0.02"}``; errors name ``option``.

    A key given twice is refused (the last one would win silently).
    """
    out: dict[str, str] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip() or not value.strip():
            raise ParameterError(f"{option} {item!r}: expected KEY=VALUE, e.g. {option} {example}")
        key = key.strip()
        if key in out:
            raise ParameterError(
                f"{option} {key}: given twice ({out[key]!r} and {value.strip()!r}); give each key once"
            )
        out[key] = value.strip()
    return out


def to_toml(params: Params) -> str:
    """A flat TOML document that :func:`load_params` reads back to the same values."""
    lines = []
    for key, value in params.to_dict().items():
        lines.append(f'{key} = "{value}"' if isinstance(value, str) else f"{key} = {float(value)!r}")
    return "\n".join(lines) + "\n"
