"""Loading parameters: packaged TOML presets, users' TOML files, overrides.

A TOML file may group keys in tables (``[disk]``, ``[bearing]``, ...) for
reading; all keys share one flat namespace. A user's file may start from a
preset with ``extends = "paper-rigid"`` and change only some keys.
"""

from __future__ import annotations

import tomllib
from collections.abc import Iterable
from importlib import resources
from pathlib import Path
from typing import Any

from .schema import ParameterError, Params, coerce, from_mapping

_PRESET_PACKAGE = "rotorrub.params.presets"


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


def _parse(text: str, source: str) -> dict[str, Any]:
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{source}: malformed TOML ({exc})") from None
    return _flatten(doc, source)


def _read_source(name_or_path: str | Path, depth: int = 0) -> dict[str, Any]:
    if depth > 8:
        raise ParameterError(f"{name_or_path}: 'extends' chain is too long (a cycle?)")
    text_name = str(name_or_path)
    path = Path(text_name)
    if isinstance(name_or_path, Path) or text_name.endswith(".toml") or path.exists():
        if path.is_dir():
            raise ParameterError(f"parameter file {text_name!r} is a folder; give a .toml file or a preset name")
        if not path.is_file():
            raise ParameterError(f"parameter file {text_name!r} not found; give an existing .toml path or a preset name")
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise ParameterError(f"parameter file {text_name!r} cannot be read: {exc.strerror}") from None
        except UnicodeDecodeError as exc:
            raise ParameterError(
                f"{text_name}: malformed TOML (not UTF-8 text: byte {exc.object[exc.start]:#04x} at offset {exc.start}); "
                "save the file as UTF-8"
            ) from None
        values = _parse(text, text_name)
    else:
        values = _parse(preset_text(text_name), f"preset {text_name}")
    base = values.pop("extends", None)
    if base is not None:
        if not isinstance(base, str):
            raise ParameterError(f"{text_name}: 'extends' must be a preset name or path string")
        values = {**_read_source(base, depth + 1), **values}
    return values


def load_params(source: str | Path = "paper-rigid", overrides: dict[str, Any] | None = None, **kw: Any) -> Params:
    """Parameters from a preset name or a TOML path, with overrides.

    >>> p = load_params("paper-rigid", ks=7.5e10, stator="dynamic")

    Overrides may be given as a mapping or as keyword arguments; values may be
    numbers or strings (as from the command line). Raises
    :class:`ParameterError` with a one-line message for anything unusable.
    """
    values = _read_source(source)
    changes = {**(overrides or {}), **kw}
    for key, raw in changes.items():
        values[key] = coerce(key, raw)
    return from_mapping(values, source=str(source))


def parse_assignments(items: Iterable[str], option: str = "--set", example: str = "ks=7.5e10") -> dict[str, str]:
    """``["ks=7.5e10", "mu=0.02"]`` -> ``{"ks": "7.5e10", "mu": "0.02"}``; errors name ``option``."""
    out: dict[str, str] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip() or not value.strip():
            raise ParameterError(f"{option} {item!r}: expected KEY=VALUE, e.g. {option} {example}")
        out[key.strip()] = value.strip()
    return out


def to_toml(params: Params) -> str:
    """A flat TOML document that :func:`load_params` reads back to the same values."""
    lines = []
    for key, value in params.to_dict().items():
        lines.append(f'{key} = "{value}"' if isinstance(value, str) else f"{key} = {float(value)!r}")
    return "\n".join(lines) + "\n"
