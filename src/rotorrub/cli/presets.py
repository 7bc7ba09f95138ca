"""Parameter presets: ``presets`` and ``show-preset``."""

from __future__ import annotations


import click

from ..rotor.params import ParameterError, preset_names, preset_text
from .app import cli, fail


@cli.command()
def presets() -> None:
    """List the packaged parameter presets."""
    names = preset_names()
    width = max(map(len, names))
    for name in names:
        first = preset_text(name).splitlines()[0].lstrip("# ").strip()
        click.echo(f"{name:{width}s}  {first.split(':', 1)[-1].strip()}")


@cli.command("show-preset")
@click.argument("name")
def show_preset(name: str) -> None:
    """Print a preset's TOML (copy it to start your own file)."""
    try:
        click.echo(preset_text(name), nl=False)
    except ParameterError as exc:
        fail(str(exc))
