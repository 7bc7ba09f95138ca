"""The Zarr stores rotorrub writes: one set of rules for sweeps, basins and branches.

:class:`Store` is the one way a command creates, resumes or replaces a
store folder:

* **create**: written under ``NAME.creating`` and renamed into place, so a
  store that exists is complete; its root carries the attribute
  :data:`MARK` (the kind of store), which is how rotorrub recognises its own;
* **resume**: only a store of the same kind, whose recorded settings equal
  the run's (else one line naming the settings that differ);
* **overwrite**: replaces only a folder :func:`ownership` recognises
  (a rotorrub store holding nothing else); the old one is renamed aside
  first, so an interruption loses nothing;
* **lock**: one writer at a time (:class:`~rotorrub.files.outputs.FolderLock`);
* **verify**: :func:`array_damage` reads every chunk of every array back.

Generic: nothing here knows what a sweep or a basin is; the kinds' own
modules (:mod:`rotorrub.sweeps.store`, :mod:`rotorrub.rotor.basins`) say
what their data mean.
"""

from __future__ import annotations

import json
import os
import shutil
import warnings
from collections.abc import Callable, Iterable
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

from ..errors import ParameterError
from .outputs import FolderLock, OutputError, check_replaceable

MARK = "rotorrub_store"  # root attribute of every store rotorrub writes: its kind ("sweep", "basins", ...)
# Stores written before MARK existed, recognised by the attribute only their kind writes.
LEGACY_MARKS = {"sweep_json": "sweep", "fractions_json": "fractions"}
FINISHED = "finished"  # root attribute of a growing store: how many of its groups are complete


class StoreError(ParameterError):
    """A store that cannot be used as asked (message is one line)."""


class DamagedStoreError(StoreError):
    """A store whose metadata (attributes, array definitions) are damaged or incomplete."""


def _root_attributes(path: Path) -> dict:
    doc = json.loads((path / "zarr.json").read_text())
    attrs = doc.get("attributes", {}) if isinstance(doc, dict) else None
    if not isinstance(attrs, dict):
        raise ValueError("no attributes")
    return attrs


def store_kind(path: str | os.PathLike) -> str | None:
    """The kind of rotorrub store at ``path`` (its :data:`MARK`, or a legacy attribute), or None."""
    try:
        attrs = _root_attributes(Path(path))
    except (OSError, ValueError):
        return None
    if isinstance(attrs.get(MARK), str):
        return attrs[MARK]
    return next((kind for key, kind in LEGACY_MARKS.items() if key in attrs), None)


def ownership(path: str | os.PathLike, partial: bool = False) -> str | None:
    """None when ``path`` is a rotorrub store holding only what rotorrub wrote; else why not.

    A rotorrub store is a Zarr group whose root ``zarr.json`` carries
    :data:`MARK` (or a legacy mark), and whose folder holds nothing but that
    file and Zarr nodes (folders with their own ``zarr.json``): a file the
    user put inside makes it not ours to delete. ``partial``: a store being
    created (an empty folder, or a group without its attributes yet) counts too.
    """
    path = Path(path)
    try:
        _root_attributes(path)
    except FileNotFoundError:
        if partial and path.is_dir() and not any(path.iterdir()):
            return None
        return "it is not a rotorrub store (no zarr.json)"
    except (OSError, ValueError, AttributeError):
        return "it is not a readable rotorrub store (zarr.json is damaged)"
    if store_kind(path) is None and not partial:
        return "it is a Zarr store, but not one rotorrub wrote"
    foreign = sorted(p.name for p in path.iterdir() if p.name != "zarr.json" and not (p.is_dir() and (p / "zarr.json").is_file()))
    if foreign:
        return f"it holds files rotorrub did not write ({', '.join(foreign[:3])}{', ...' if len(foreign) > 3 else ''})"
    return None


@contextmanager
def quiet_zarr() -> Iterator[None]:
    """Silence zarr's warnings that its own format is unstable, while rotorrub writes.

    zarr 3 warns that string arrays (vlen-utf8: the state names) and
    consolidated metadata are not yet in the v3 specification; xarray, the
    reader of every store, supports both, so the warning would only alarm users.
    """
    import zarr.errors

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", category=zarr.errors.UnstableSpecificationWarning)
        warnings.filterwarnings("ignore", message="Consolidated metadata is currently not part", category=UserWarning)
        yield


def consolidate(store: Any) -> None:
    """Consolidate the store's metadata into its root ``zarr.json`` (what ``xr.open_zarr`` reads first)."""
    import zarr

    with quiet_zarr():
        zarr.consolidate_metadata(str(store) if isinstance(store, Path) else store)


@dataclass(frozen=True)
class Store:
    """A store folder of one ``kind``, as given to ``option`` (e.g. ``--store``)."""

    path: Path
    kind: str
    option: str = "--store"

    def __post_init__(self) -> None:
        object.__setattr__(self, "path", Path(self.path))

    @property
    def partial(self) -> Path:
        """Where the store is written before it is renamed into place."""
        return self.path.with_name(self.path.name + ".creating")

    def check(self, *, resume: bool = False, overwrite: bool = False, resumable: bool = True) -> bool:
        """Before computing: may the run write here as asked? Returns whether an existing store is resumed.

        Raises :class:`StoreError` (one line naming the option and the fix)
        for an existing store without ``resume``/``overwrite``, a store to
        resume that is missing, half created or of another kind, a folder
        ``overwrite`` may not replace, a missing or read-only parent
        folder, or a store another run holds.
        """
        o, where = self.option, repr(str(self.path))
        if resume and overwrite:
            raise StoreError(f"{o}: give --resume or --overwrite, not both")
        exists = self.path.exists() or self.path.is_symlink()
        try:
            if resume:
                self.check_resumable()
            elif exists:
                if not overwrite:
                    fix = "pass --resume to continue it, or --overwrite to replace it" if resumable else \
                        "pass --overwrite to replace it, or give another store name"
                    raise StoreError(f"{o}: {where} exists; {fix}")
                check_replaceable(self.path, "--overwrite", ownership)
            else:
                parent = self.path.absolute().parent
                if not parent.is_dir():
                    raise StoreError(f"{o}: folder {str(parent)!r} does not exist; create it first")
                if not os.access(parent, os.W_OK | os.X_OK):
                    raise StoreError(f"{o}: folder {str(parent)!r} is not writable; choose another folder")
            with FolderLock(self.path):  # refused now rather than after the computation
                pass
        except OutputError as exc:
            raise StoreError(str(exc)) from None
        return resume

    def check_resumable(self) -> None:
        """The store to resume exists, is complete and of this kind (a :class:`StoreError` saying why not); takes no lock."""
        o, where = self.option, repr(str(self.path))
        if not self.path.exists():
            if self.partial.exists():
                raise StoreError(f"--resume: store {where} was never completed (its creation was interrupted); "
                                 "run without --resume to start it")
            raise StoreError(f"--resume: store {where} does not exist; run without --resume to start it")
        if not self.path.is_dir():
            raise StoreError(f"{o}: {where} is a file, not a store folder")
        kind = store_kind(self.path)
        if kind != self.kind:
            what = f"a rotorrub {kind} store" if kind else "not a rotorrub store (or its zarr.json is damaged)"
            raise StoreError(f"--resume: {where} is {what}, not a {self.kind} store; give another {o}, "
                             "or --overwrite to start again")

    def lock(self) -> FolderLock:
        """The store's lock, acquired (a :class:`StoreError` naming the holder when another run has it)."""
        try:
            return FolderLock(self.path).acquire()
        except OutputError as exc:
            raise StoreError(str(exc)) from None

    @contextmanager
    def locked(self) -> Iterator[None]:
        """Hold the store's lock for the block (what an interrupted overwrite left beside it is removed)."""
        lock = self.lock()
        try:
            self.remove_leftovers()
            yield
        finally:
            lock.release()

    def write_dataset(self, ds: Any, *, overwrite: bool = False) -> None:
        """Write an xarray Dataset as a whole new store (locked, atomic; every chunk written, so a lost one shows)."""
        with self.locked():
            self.create(lambda folder: ds.to_zarr(folder, mode="w", consolidated=False, write_empty_chunks=True),
                        overwrite=overwrite)

    def create(self, write: Callable[[str], None], *, overwrite: bool = False, consolidated: bool = True) -> None:
        """Write a new store: ``write(folder)`` fills ``NAME.creating``, which is marked, consolidated and renamed.

        ``consolidated=False`` for a store that grows by whole groups after
        its creation (a consolidated root would not list them).

        With ``overwrite`` an existing store is replaced only when
        :func:`ownership` recognises it; the old one is renamed aside
        before the new one takes its name, and put back if that fails. The
        caller holds the lock (a leftover ``NAME.creating`` is then stale).
        """
        import zarr

        path, where = self.path, repr(str(self.path))
        if path.exists() or path.is_symlink():
            if not overwrite:
                raise StoreError(f"{self.option}: {where} exists; pass --overwrite to replace it")
            try:
                check_replaceable(path, "--overwrite", ownership)
            except OutputError as exc:
                raise StoreError(str(exc)) from None
        if not path.absolute().parent.is_dir():
            raise StoreError(f"{self.option}: folder {str(path.absolute().parent)!r} does not exist")
        partial = self.partial
        if partial.exists():
            if ownership(partial, partial=True) is not None:
                raise StoreError(f"{self.option}: {str(partial)!r} is in the way and is not a partial rotorrub store; move it away")
            shutil.rmtree(partial)
        try:
            with quiet_zarr():
                write(str(partial))
                zarr.open_group(str(partial), mode="r+", use_consolidated=False).attrs[MARK] = self.kind
            if consolidated:
                consolidate(partial)
        except BaseException as exc:
            shutil.rmtree(partial, ignore_errors=True)
            if isinstance(exc, OSError):
                raise StoreError(f"{self.option}: cannot write {where} ({exc.strerror or exc}); nothing was left behind") from None
            raise
        if not path.exists():
            partial.rename(path)
            return
        aside = path.with_name(f".{path.name}.deleting-{os.getpid()}")
        if aside.exists():
            shutil.rmtree(aside)
        os.rename(path, aside)
        try:
            partial.rename(path)
        except BaseException:
            os.rename(aside, path)  # the old store back under its name: an interrupted overwrite loses nothing
            shutil.rmtree(partial, ignore_errors=True)
            raise
        shutil.rmtree(aside, ignore_errors=True)  # what an interruption leaves here, the next run removes

    # ---- a store that grows by whole groups (e.g. one per speed) -------------------------------

    def create_growing(self, attrs: dict, *, overwrite: bool = False) -> None:
        """Create an empty store of groups to come: a root with ``attrs`` and :data:`FINISHED` = 0 (caller holds the lock).

        Not consolidated: the groups are added one by one, and a consolidated
        root would hide them.
        """
        import zarr

        self.create(lambda folder: zarr.open_group(folder, mode="w").attrs.update({FINISHED: 0, **attrs}),
                    overwrite=overwrite, consolidated=False)

    def open_to_resume(self, settings_attr: str, settings: dict) -> Any:
        """The store to resume, open for writing (a zarr group; the caller holds the lock).

        :meth:`check_resumable`, then every node's metadata (:func:`metadata_damage`),
        then the settings recorded in the root attribute ``settings_attr``
        (JSON) against ``settings``: a :class:`StoreError` naming what
        differs, or what is damaged.
        """
        import zarr

        self.check_resumable()
        path = str(self.path)
        broken = metadata_damage(path)
        if broken:
            raise StoreError(f"--resume: store {path!r}: the metadata (zarr.json) of {', '.join(broken[:4])} are damaged; "
                             "start it again with --overwrite")
        root = zarr.open_group(path, mode="r+", use_consolidated=False)
        stored = json.loads(root.attrs.get(settings_attr, "{}"))
        diff = settings_differences(stored, json.loads(json.dumps(settings, sort_keys=True)))
        if diff:
            raise StoreError(f"--resume: store {path!r} was made with other settings ({', '.join(diff)}); "
                             f"use the same options, or a new {self.option}")
        return root

    def finished_groups(self, root: Any, name: Callable[[int], str],
                        on_damage: Callable[[int, int, dict[str, str]], None] | None = None) -> int:
        """How many of the groups ``name(0), name(1), ...`` are finished and sound (every chunk read back).

        Only groups counted in :data:`FINISHED` count: one being written when a
        run stopped is redone. The groups build on each other, so the first
        damaged one and all after it are dropped (``on_damage(index, finished,
        {array: why})`` is told) and the count set back to it.
        """
        finished = int(root.attrs.get(FINISHED, 0))
        for i in range(finished):
            why = array_damage(root[name(i)]) if name(i) in root else {"": "missing"}
            if why:
                if on_damage is not None:
                    on_damage(i, finished, why)
                root.attrs[FINISHED] = finished = i
                break
        return finished

    def append_group(self, name: str, index: int, ds: Any) -> None:
        """Write Dataset ``ds`` as group ``name``, the ``index``-th of the store, then count it finished.

        Every chunk is written, so a lost one shows on resume; the count moves
        only once the group is complete, so an interrupted write is never read
        back as finished.
        """
        import zarr

        path = str(self.path)
        with quiet_zarr():
            ds.to_zarr(path, group=name, mode="w", consolidated=False, write_empty_chunks=True)
        zarr.open_group(path, mode="a", use_consolidated=False).attrs[FINISHED] = index + 1

    def remove_leftovers(self) -> None:
        """Remove the old copy an interrupted overwrite left beside the store (only under the lock)."""
        for aside in self.path.absolute().parent.glob(f".{self.path.name}.deleting-*"):
            if aside.is_dir() and ownership(aside, partial=True) is None:
                shutil.rmtree(aside, ignore_errors=True)


def settings_differences(stored: dict, wanted: dict) -> list[str]:
    """The top-level settings that differ between two records, by name (sorted)."""
    return sorted(k for k in set(stored) | set(wanted) if stored.get(k) != wanted.get(k))


# ---- verification ------------------------------------------------------------------------------


def metadata_damage(path: str | os.PathLike) -> list[str]:
    """Nodes of the store folder whose ``zarr.json`` does not parse as a Zarr node (paths relative to it).

    Read from the files, not the consolidated copy in the root: a reader
    that does not use consolidated metadata would fail on them.
    """
    import zarr

    root = Path(path)
    bad = []
    for meta in sorted(root.rglob("zarr.json")):
        rel = meta.parent.relative_to(root).as_posix() or "."
        try:
            doc = json.loads(meta.read_text())
            kind = doc["node_type"]
            if kind == "array":
                zarr.open_array(str(meta.parent), mode="r", zarr_format=3)
            elif kind != "group":
                raise ValueError(kind)
        except Exception:  # noqa: BLE001 - any failure to read a node's definition is damage
            bad.append(rel)
    return bad


def read_checked(array: Any, chunks: Iterable[tuple[int, ...]] | None = None, *,
                 must_exist: bool = True) -> tuple[Any, dict[tuple[int, ...], str]]:
    """An array's values and its damaged chunks: ``(values, {chunk coords: why})``.

    ``chunks``: the chunk coordinates that must be sound (default all): a
    chunk that does not decode, or (``must_exist``) whose file is missing.
    A missing chunk file reads back as the fill value, so only its absence
    shows it: a writer that writes every chunk (``write_empty_chunks``)
    makes absence damage. ``values`` holds the fill value in damaged chunks.
    Cost: one listing and one read of the array; chunk by chunk only when
    the whole does not decode.
    """
    import asyncio

    import numpy as np
    from zarr.core.sync import sync

    aa = array.async_array
    coords = list(array._iter_chunk_coords() if chunks is None else chunks)
    prefix = f"{aa.store_path.path}/" if aa.store_path.path else ""
    bad: dict[tuple[int, ...], str] = {}
    if must_exist and coords:
        async def listing() -> set[str]:
            return {k async for k in aa.store_path.store.list_prefix(prefix)}

        present = sync(listing())
        bad = {c: "missing chunk" for c in coords if prefix + aa.metadata.encode_chunk_key(c) not in present}
    try:
        return np.asarray(array[...]), bad
    except Exception:  # noqa: BLE001 - any decoder or I/O error: found chunk by chunk below
        pass

    def region(c: tuple[int, ...]) -> tuple[slice, ...]:
        return tuple(slice(i * n, min((i + 1) * n, size)) for i, n, size in zip(c, array.chunks, array.shape, strict=True))

    async def one(c: tuple[int, ...]):
        try:
            return np.asarray(await aa.getitem(region(c)))
        except Exception as exc:  # noqa: BLE001
            return exc

    async def each() -> list:
        return list(await asyncio.gather(*(one(c) for c in array._iter_chunk_coords())))

    values = np.full(array.shape, array.fill_value, dtype=array.dtype)
    wanted = set(coords)
    for c, got in zip(array._iter_chunk_coords(), sync(each()), strict=True):
        if isinstance(got, Exception):
            if c in wanted:
                bad.setdefault(c, f"unreadable chunk ({type(got).__name__})")
        else:
            values[region(c)] = got
    return values, bad


def array_damage(group: Any, *, must_exist: bool = True) -> dict[str, str]:
    """Every array under a zarr group, every chunk: ``{array path: why}`` for the damaged ones."""
    out = {}
    for name, array in sorted(group.arrays()):
        _, bad = read_checked(array, must_exist=must_exist)
        if bad:
            first = next(iter(bad.values()))
            out[name] = f"{len(bad)} of {array.nchunks} chunks damaged ({first})"
    for name, sub in sorted(group.groups()):
        out.update({f"{name}/{k}": v for k, v in array_damage(sub, must_exist=must_exist).items()})
    return out
