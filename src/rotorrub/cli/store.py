"""Store commands: ``check`` (a sweep store's integrity)."""

from __future__ import annotations

import json
from pathlib import Path

import click

from .app import cli, fail
from .app import EXIT_OK, finish, json_option

EXIT_DAMAGED = 1  # the store's metadata, or a block marked done, is damaged


@cli.command()
@click.argument("store", type=click.Path(file_okay=False))
@json_option()
def check(store, as_json):
    """Check a sweep store's integrity: which blocks are done, pending, damaged.

    Every block marked done is read back, in every variable: its chunk
    files must exist and decode, and its computed points must have their
    data; every array's own zarr.json must parse.
    A store that a run is writing is reported as in use by that process.
    Exit code 0: intact (possibly incomplete: `--resume` finishes it);
    1: damaged (metadata or done blocks; `--resume` recomputes damaged
    blocks, damaged metadata need `--overwrite`); 2: not a sweep store.
    """
    path = Path(store)
    if not path.is_dir():
        fail(f"store {store!r} does not exist (give the folder of a sweep store)")
    from ..files.stores import metadata_damage
    from ..sweeps.store import DamagedStoreError, StoreError, layout_of, open_store, status_counts, verify

    try:
        broken = metadata_damage(path)  # read from each node's own zarr.json: the consolidated copy hides them
        if broken and (path / "zarr.json").is_file() and "." not in broken:
            open_store(str(path), mode="r")  # not a sweep store at all: exit 2 below, not "damaged"
            raise DamagedStoreError(f"store {str(path)!r}: the metadata (zarr.json) of {', '.join(broken)} are damaged; "
                                    "start it again with --overwrite")
        group, settings = open_store(str(path), mode="r")
    except DamagedStoreError as exc:
        _report({"store": str(path), "intact": False, "complete": False, "error": str(exc)}, EXIT_DAMAGED)
    except StoreError as exc:
        fail(str(exc))
    from ..files.outputs import FolderLock

    in_use = FolderLock(path).held_by()  # a run writing it: its pending blocks are expected to change
    report = verify(group, layout_of(group))
    try:
        counts = status_counts(group)
    except Exception:  # noqa: BLE001 - an undecodable status chunk: reported as a damaged block already
        counts = None
    doc = {"store": str(path), **report.summary(), "status_counts": counts, "in_use_by": in_use,
           "settings": {k: settings.get(k) for k in ("axes", "continuation", "periods", "transient", "lyapunov_periods",
                                                     "block", "speed") if k in settings},
           "consolidated": _consolidated(path)}
    _report(doc, EXIT_OK if report.intact else EXIT_DAMAGED)


def _consolidated(path: Path) -> bool:
    try:
        return "consolidated_metadata" in json.loads((path / "zarr.json").read_text())
    except (OSError, ValueError):
        return False


def _report(doc: dict, code: int) -> None:
    """The report as JSON or text, then the exit code (0 intact, 1 damaged)."""

    def text() -> None:
        if "error" in doc:
            click.echo(f"{doc['store']}: damaged: {doc['error']}")
            return
        state = "intact" if doc["intact"] else "DAMAGED"
        extent = "complete" if doc["complete"] else f"{doc['pending']} of {doc['blocks']} blocks still to compute (--resume)"
        click.echo(f"{doc['store']}: {state}, {extent}; {doc['done']} blocks done, {doc['damaged']} damaged"
                   + (f" (in use by process {doc['in_use_by']})" if doc.get("in_use_by") else ""))
        for item in doc["damaged_blocks"]:
            click.echo(f"  block {tuple(item['block'])}: {item['reason']}")
        for name, why in doc["damaged_coordinates"].items():
            click.echo(f"  coordinate {name}: {why}")
        if not doc["intact"]:
            click.echo(f"  damaged variables: {', '.join(doc['damaged_variables'])}")
            click.echo("  rerun the sweep with --resume to recompute the damaged blocks")
        axes = " x ".join(f"{a.get('name')} {a.get('first'):g}..{a.get('last'):g} ({a.get('size')})" for a in doc["settings"].get("axes", []))
        if axes:
            click.echo(f"  grid: {axes}")
        if doc["status_counts"]:
            click.echo("  status: " + ", ".join(f"{k} {v}" for k, v in doc["status_counts"].items()))

    finish(doc, code, text=text)


