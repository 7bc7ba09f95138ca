"""Writing outputs without losing anything: atomic files, folders the tool owns, locks.

Generic (nothing rotor-specific): every command that writes a file, a
report folder or a store goes through here, so the rules are the same
everywhere:

* :func:`check_writable` before any computing: the folder exists, is a
  folder and is writable, so a long run does not fail at its last step;
* :func:`atomic_path` / :func:`write_text`: a file is written under a
  temporary name in its own folder and renamed over the target
  (``os.replace``, atomic on POSIX), so a reader never sees half a file and
  a failed write (full disk) leaves the old file, or nothing;
* :func:`check_replaceable` / :func:`remove_tree`: a folder is deleted only
  when the tool recognises it as its own (the caller says how), never the
  root, a home folder, the current folder or one of its parents, never a
  path spelled with ``..``; deletion renames the folder aside first, so an
  interruption never leaves a half-deleted folder under the old name;
* :class:`FolderLock`: one writer per store; a lock held by a live process
  is refused naming it, a lock left by a dead one is taken over.
"""

from __future__ import annotations

import errno
import json
import os
import shutil
import socket
import stat
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

MARKER = ".rotorrub"  # written into every report/calibration folder the tool creates


class OutputError(OSError):
    """An output that cannot be written, replaced or locked; the message is one line naming the path."""


def _why(exc: BaseException) -> str:
    if isinstance(exc, OSError) and exc.errno == errno.ENOSPC:
        return "no space left on the device"
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror.lower()
    return str(exc).splitlines()[0] if str(exc) else type(exc).__name__


def check_writable(path: str | os.PathLike, label: str) -> Path:
    """``path`` can be created or replaced: its folder exists, is a folder, and is writable.

    Raises :class:`OutputError` ("LABEL: ...") otherwise; an existing
    folder at ``path`` is refused (a file was asked for), and so is an
    existing file that rotorrub did not write (:func:`written_by_rotorrub`):
    rotorrub replaces only its own files. A device such as ``/dev/null`` is
    written in place. Returns the path.
    """
    target = Path(path)
    parent = target.absolute().parent
    if target.is_dir():
        raise OutputError(f"{label}: {str(target)!r} is a folder; give a file name")
    for up in (parent, *parent.parents):
        if up.exists():
            if not up.is_dir():
                raise OutputError(f"{label}: {str(up)!r} is a file, not a folder; choose another path")
            break
    if not parent.is_dir():
        raise OutputError(f"{label}: folder {str(parent)!r} does not exist; create it first")
    if target.exists() and not target.is_file():  # a device such as /dev/null: written in place
        if not os.access(target, os.W_OK):
            raise OutputError(f"{label}: {str(target)!r} is not writable")
        return target
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"{label}: folder {str(parent)!r} is not writable; choose another folder")
    _probe(parent, label)
    if target.is_file() and not written_by_rotorrub(target):
        raise OutputError(f"{label}: will not replace {str(target)!r}: rotorrub did not write it; choose another "
                          "name, or move it away yourself")
    return target


# Every file rotorrub writes carries this word where its format keeps text: a figure's Software or
# Creator metadata, a NetCDF file's `software` attribute, a text file's first lines (TOML, Markdown, HTML).
# It is how a later run knows the file is its own to replace.
SOFTWARE = "rotorrub"
_SCAN_BYTES = 1 << 20  # where a marker is looked for: the first and last MiB (metadata sit at either end)


def software_tag() -> str:
    """``"rotorrub VERSION"``: the value of the marker rotorrub writes into its files."""
    try:
        from importlib.metadata import version

        return f"{SOFTWARE} {version('rotorrub')}"
    except Exception:  # noqa: BLE001 - running from a source tree without metadata
        return SOFTWARE


def written_by_rotorrub(path: str | os.PathLike) -> bool:
    """Whether the regular file ``path`` is one rotorrub wrote (so it may be replaced), by its marker.

    An empty file holds nothing to lose and counts as replaceable. A NetCDF
    file is recognised by its ``software`` (or, for files of earlier
    versions, ``rotorrub_version``) attribute; any other file by the word
    ``rotorrub`` in its first or last MiB, where figures keep their
    metadata and text files their header.
    """
    target = Path(path)
    try:
        size = target.stat().st_size
    except OSError:
        return False
    if size == 0:
        return True
    if target.suffix.lower() in (".nc", ".nc4", ".netcdf"):
        try:
            import netCDF4

            with netCDF4.Dataset(target, "r") as ds:
                attrs = set(ds.ncattrs())
                return "rotorrub_version" in attrs or str(getattr(ds, "software", "")).startswith(SOFTWARE)
        except Exception:  # noqa: BLE001 - not a NetCDF file: not ours
            return False
    marker = SOFTWARE.encode()
    try:
        with open(target, "rb") as f:
            head = f.read(_SCAN_BYTES)
            if marker in head:
                return True
            if size > _SCAN_BYTES:
                f.seek(max(size - _SCAN_BYTES, _SCAN_BYTES - len(marker)))
                return marker in f.read()
    except OSError:
        return False
    return False


def _probe(folder: Path, label: str) -> None:
    """Create and remove a file in ``folder``: permission bits do not tell (root may write everywhere by
    them, yet not into /proc or a read-only mount), so a run would otherwise fail at its last step."""
    probe = folder / f".rotorrub-probe-{os.getpid()}"
    try:
        fd = os.open(probe, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o600)
    except FileExistsError:
        return
    except OSError as exc:
        raise OutputError(f"{label}: folder {str(folder)!r} is not writable ({_why(exc)}); choose another folder") from None
    os.close(fd)
    try:
        probe.unlink()
    except OSError:
        pass


@contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success it replaces ``path``, on any error it is removed.

    The temporary name keeps the suffix (tools that choose the format by
    it, such as matplotlib, write the same format). A target that exists
    and is not a regular file (``/dev/null``, a pipe) is written in place:
    replacing a device node would be wrong. An ``OSError`` while writing
    (full disk, permissions) becomes an :class:`OutputError` naming ``path``.
    """
    target = Path(path)
    if target.exists() and not target.is_file():
        try:
            yield target
        except OSError as exc:
            if isinstance(exc, OutputError):
                raise
            raise OutputError(f"{target}: cannot write ({_why(exc)})") from None
        return
    tmp = target.with_name(f".{target.stem}.tmp-{os.getpid()}{target.suffix}")
    try:
        yield tmp
        os.replace(tmp, target)
    except BaseException as exc:
        try:
            tmp.unlink()
        except OSError:
            pass
        if isinstance(exc, OSError) and not isinstance(exc, OutputError):
            raise OutputError(f"{target}: cannot write ({_why(exc)}); nothing was written") from None
        raise


def write_text(path: str | os.PathLike, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically (see :func:`atomic_path`)."""
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())  # the bytes are on disk before the rename makes them visible


def _guarded(path: Path) -> str | None:
    """Why ``path`` must never be deleted or taken over as an output folder (None: it may be)."""
    if ".." in Path(path).parts:
        return "a path with '..' (spell the folder without it)"
    real = Path(os.path.realpath(path))
    if real == Path(real.anchor):
        return "the root folder"
    if real == Path(os.path.realpath(Path.home())):
        return "the home folder"
    cwd = Path(os.path.realpath(os.getcwd()))
    if real == cwd:
        return "the current folder"
    if real in cwd.parents:
        return "a parent of the current folder"
    return None


def check_replaceable(path: str | os.PathLike, label: str, owned: Callable[[Path], str | None]) -> None:
    """Refuse to replace ``path`` unless it is a folder the tool recognises as its own.

    ``owned(path)`` returns None when the folder is one the tool wrote (a
    store, a report folder) or a reason why it is not. Raises
    :class:`OutputError` with one line naming the option ``label``.
    """
    target = Path(path)
    why = _guarded(target)
    if why is None and target.is_symlink():
        why = "a symbolic link"
    if why is None and not target.is_dir():
        why = "not a folder"
    if why is None:
        why = owned(target)
    if why is not None:
        raise OutputError(f"{label}: will not replace {str(target)!r}: {why}; choose another path, "
                          "or move it away yourself")


def remove_tree(path: str | os.PathLike) -> None:
    """Delete a folder (already checked with :func:`check_replaceable`): renamed aside first, then removed.

    After the rename the old name is free at once; an interruption during
    the deletion leaves a hidden ``.NAME.deleting-PID`` folder, never a
    half-deleted one under the old name.
    """
    target = Path(path)
    aside = target.with_name(f".{target.name}.deleting-{os.getpid()}")
    if aside.exists():
        shutil.rmtree(aside)
    os.rename(target, aside)
    shutil.rmtree(aside)


def mark_folder(path: str | os.PathLike, kind: str) -> None:
    """Write the marker that says rotorrub made this folder (``kind``: what it holds)."""
    write_text(Path(path) / MARKER, json.dumps({"tool": "rotorrub", "kind": kind}) + "\n")


def folder_kind(path: str | os.PathLike) -> str | None:
    """The ``kind`` in a folder's marker, or None when it has none (or an unreadable one)."""
    try:
        doc = json.loads((Path(path) / MARKER).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return doc.get("kind") if isinstance(doc, dict) and doc.get("tool") == "rotorrub" else None


def own_folder(path: str | os.PathLike, label: str, kind: str, signature: str | None = None) -> Path:
    """Prepare an output folder: created (and marked) when absent or empty, reused when marked ``kind``.

    A folder holding anything else (the user's files, another kind of
    output) is refused with an :class:`OutputError`: the tool would write
    over files it did not make. ``signature``: a file name that identifies
    a folder of this kind written before folders were marked (it is then
    marked and reused). Returns the folder.
    """
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{label}: {str(folder)!r} is a file; give a folder")
    legacy = signature is not None and folder_kind(folder) is None and (folder / signature).is_file()
    if folder.is_dir() and folder_kind(folder) != kind and not legacy:
        entries = sorted(p.name for p in folder.iterdir())
        if entries:
            found = folder_kind(folder)
            what = f"a rotorrub {found} folder" if found else f"it holds files rotorrub did not write ({', '.join(entries[:3])}{', ...' if len(entries) > 3 else ''})"
            raise OutputError(f"{label}: will not write into {str(folder)!r}: {what}; give a new or empty folder")
    for up in folder.absolute().parents:
        if up.exists():
            if not up.is_dir():
                raise OutputError(f"{label}: {str(up)!r} is a file, not a folder; choose another path")
            if not os.access(up, os.W_OK | os.X_OK) and not folder.exists():
                raise OutputError(f"{label}: folder {str(up)!r} is not writable; choose another folder")
            break
    try:
        folder.mkdir(parents=True, exist_ok=True)
        if folder_kind(folder) != kind:
            mark_folder(folder, kind)
    except OSError as exc:
        if isinstance(exc, OutputError):
            raise
        raise OutputError(f"{label}: cannot create {str(folder)!r} ({_why(exc)})") from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputError(f"{label}: folder {str(folder)!r} is not writable")
    return folder


class LockedError(OutputError):
    """The folder is locked by a live process (``pid``)."""

    def __init__(self, message: str, pid: int | None) -> None:
        super().__init__(message)
        self.pid = pid


class FolderLock:
    """An exclusive lock on ``target`` (a store), held in the hidden sibling file ``.NAME.lock``.

    ``flock`` makes the lock die with its process (kill -9 included); the
    file also records ``pid host``, named in the refusal, and, where the
    file system has no ``flock``, decides alone: a lock whose process is
    dead on this host is stale and taken over. Released (the file removed)
    by :meth:`release` or on leaving the ``with`` block. A lock is
    refused across processes and also within one process (a second
    ``FolderLock`` on the same target).
    """

    def __init__(self, target: str | os.PathLike, what: str = "store") -> None:
        self.target = Path(target)
        self.path = self.target.with_name(f".{self.target.name}.lock")
        self.what = what
        self._fd: int | None = None

    def _holder(self) -> tuple[int | None, str | None]:
        try:
            pid, host = self.path.read_text().split()[:2]
            return int(pid), host
        except (OSError, ValueError):
            return None, None

    def _refuse(self, pid: int | None):
        who = f"process {pid}" if pid is not None else "another process"
        return LockedError(f"{self.what} {str(self.target)!r} in use by {who}; wait for it to finish, or stop it", pid)

    def acquire(self) -> FolderLock:
        import fcntl

        while True:
            try:
                fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
            except OSError as exc:
                raise OutputError(f"{self.what} {str(self.target)!r}: cannot create its lock file ({_why(exc)})") from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                os.close(fd)
                raise self._refuse(self._holder()[0]) from None
            except OSError:  # no flock on this file system: the recorded pid decides
                pid, host = self._holder()
                if pid is not None and pid != os.getpid() and host == socket.gethostname() and _alive(pid):
                    os.close(fd)
                    raise self._refuse(pid) from None
            # The holder may have removed the file between our open and flock: then we locked a
            # file nobody else sees, and must try again on the current one.
            try:
                same = os.fstat(fd).st_ino == os.stat(self.path).st_ino
            except FileNotFoundError:
                same = False
            if not same:
                os.close(fd)
                continue
            os.ftruncate(fd, 0)
            os.write(fd, f"{os.getpid()} {socket.gethostname()}\n".encode())
            self._fd = fd
            return self

    def held_by(self) -> int | None:
        """The pid of the live process holding the lock, or None; creates nothing (read-only)."""
        import fcntl

        try:
            fd = os.open(self.path, os.O_RDONLY)
        except OSError:
            return None
        try:
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            return self._holder()[0] or -1
        except OSError:
            pid, host = self._holder()
            return pid if pid is not None and host == socket.gethostname() and _alive(pid) else None
        finally:
            os.close(fd)
        return None

    def release(self) -> None:
        if self._fd is None:
            return
        try:
            self.path.unlink()
        except FileNotFoundError:
            pass
        os.close(self._fd)
        self._fd = None

    def __enter__(self) -> FolderLock:
        return self.acquire()

    def __exit__(self, *exc: object) -> None:
        self.release()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def is_regular_or_absent(path: str | os.PathLike) -> bool:
    """True when ``path`` does not exist or is a regular file (what :func:`atomic_path` replaces)."""
    try:
        return stat.S_ISREG(os.stat(path).st_mode)
    except FileNotFoundError:
        return True


# Figure formats whose files keep rotorrub's marker (metadata), so a later run knows them as its own.
FIGURE_FORMATS = ("png", "pdf", "svg", "eps", "ps")
_METADATA_KEY = {"png": "Software", "pdf": "Creator", "svg": "Creator", "eps": "Creator", "ps": "Creator"}


def save_figure(fig, path: str | os.PathLike, **savefig_kwargs) -> Path:
    """``fig.savefig`` through :func:`atomic_path`: a full disk leaves no 0-byte or partial figure.

    The figure carries rotorrub's marker in its metadata (one of
    :data:`FIGURE_FORMATS`). A name without a suffix gets PNG, as
    ``savefig`` would; a device (``/dev/null``) is written in place as PNG.
    Returns the path written.
    """
    target = Path(path)
    if not target.suffix and is_regular_or_absent(target):
        target = target.with_name(f"{target.name}.png")
    fmt = savefig_kwargs.pop("format", None) or (target.suffix.lstrip(".").lower() or "png")
    if fmt not in FIGURE_FORMATS:
        raise OutputError(f"{target}: cannot write a .{fmt} figure; use one of "
                          f"{', '.join('.' + f for f in FIGURE_FORMATS)}")
    savefig_kwargs.setdefault("metadata", {_METADATA_KEY[fmt]: software_tag()})
    with atomic_path(target) as tmp:
        try:
            fig.savefig(tmp, format=fmt, **savefig_kwargs)
        except (RuntimeError, ValueError) as exc:
            if isinstance(exc.__context__, OSError):
                raise exc.__context__ from None
            raise
    return target
