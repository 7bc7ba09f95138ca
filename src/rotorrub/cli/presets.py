"""Parameter presets: ``presets`` and ``show-preset``."""

from __future__ import annotations


import click

from ..rotor.params import ParameterError, preset_names, preset_text
from .app import cli, fail


@cli.command()
def presets() -> None:
    """List the packaged parameter presets (the Jeffcott rotor's, then the finite-element rotors' for `campbell` / `response`)."""
    from ..rotor.fe.files import preset_names as fe_names, preset_text as fe_text

    names = preset_names() + fe_names()
    width = max(map(len, names))
    for name in names:
        first = (preset_text(name) if name in preset_names() else fe_text(name)).splitlines()[0].lstrip("# ").strip()
        click.echo(f"{name:{width}s}  {first.split(':', 1)[-1].strip()}")


@cli.command("show-preset")
@click.argument("name")
def show_preset(name: str) -> None:
    """Print a preset's TOML (copy it to start your own file)."""
    from ..rotor.fe.files import preset_names as fe_names, preset_text as fe_text

    if name in fe_names():
        click.echo(fe_text(name), nl=False)
        return
    try:
        click.echo(preset_text(name), nl=False)
    except ParameterError as exc:
        fail(str(exc))
