"""The one way this package compiles numerical kernels.

``cache=True``: compiled machine code is kept on disk, so only the first run
waits for the compiler. ``error_model="numpy"``: division by zero gives
inf/NaN (which the integrators detect and reject) instead of a Python
exception check on every division, which costs speed in the hot loops.
``fastmath`` with the flags that keep IEEE semantics for NaN and inf (so
every non-finite check still works) and allow fused multiply-add,
reassociation, reciprocals and the approximate library functions: faster
steps; results change in the last bits only. They are reproducible on the
same machine from run to run once the kernels are cached; the run that
compiles them may differ in the last bits (amplified by the dynamics, like
any rounding difference), because there the compiler optimizes the
integration loop together with its caller and reassociates it differently
from the loop's own cached code. The measured gains are in the notes that
``benchmarks/integrate.py`` prints.

numba invalidates a cached kernel only when *its own* source file changes,
not when a function it calls from another file does (the integration loop
calls the settle test, a model's right-hand side, ...). So this package
compares a digest of the sources that define kernels with the one the cache
was built from, and drops the whole cache when they differ: after an upgrade
or an edit, the first run recompiles instead of running stale machine code.
An application whose kernels this library's loops call (the rotor's models)
adds its own sources with :func:`watch_sources` before its first kernel runs:
its edits then drop this library's cached loops too, and the other way round.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numba as nb

_ROOTS: list[Path] = [Path(__file__).resolve().parent]


def _sources() -> list[Path]:
    """The watched ``*.py`` files, each once (a watched folder may hold another)."""
    found = {path for root in _ROOTS for path in root.rglob("*.py")}
    return sorted(found)


def _source_digest() -> str:
    """Digest of the watched sources that define compiled kernels (the files that use ``jit``)."""
    h = hashlib.sha256(nb.__version__.encode())
    for path in _sources():
        text = path.read_bytes()
        if b"jit" in text:
            h.update(path.name.encode())
            h.update(text)
    return h.hexdigest()


def _drop_stale_cache() -> None:
    stamp = _ROOTS[0] / "__pycache__" / f"numba-sources-{len(_ROOTS)}.sha256"
    try:
        digest = _source_digest()
        if stamp.is_file() and stamp.read_text() == digest:
            return
        for root in _ROOTS:
            for pattern in ("*.nbi", "*.nbc"):
                for f in root.rglob(f"__pycache__/{pattern}"):
                    f.unlink(missing_ok=True)
        stamp.parent.mkdir(exist_ok=True)
        stamp.write_text(digest)
    except OSError:  # read-only install: numba then caches elsewhere, keyed by file stamps
        pass


def watch_sources(folder: str | Path) -> None:
    """Add ``folder`` (searched recursively) to the sources whose edits drop the kernel cache.

    Call it on import of an application's kernel modules, before any of its
    kernels is called; calling it again with the same folder does nothing.
    """
    folder = Path(folder).resolve()
    if folder in _ROOTS:
        return
    _ROOTS.append(folder)
    _drop_stale_cache()


_drop_stale_cache()


FASTMATH = {"contract", "reassoc", "arcp", "nsz", "afn"}  # not "nnan"/"ninf": NaN and inf checks must hold
# Without reassociation, for code whose association order was chosen for a
# short dependency chain (the rotor's right-hand side: with "reassoc" LLVM moved
# a division behind the atan, which lengthened the chain and slowed every step).
FASTMATH_ORDERED = {"contract", "arcp", "nsz", "afn"}


def jit(*args, allocates: bool = False, **options):
    """``@jit``, ``@jit(signature)`` or ``@jit(inline="always")``: numba's njit with the package defaults.

    Kernels are compiled without numba's reference counting unless
    ``allocates=True``: they only read and write the arrays they are given,
    and the count updates numba would make on every call (one atomic
    increment and decrement per array argument, 11 arrays for a DOPRI5 step)
    cost more than the step's arithmetic at these sizes. A kernel that creates an array without
    ``allocates=True`` fails to compile, so the choice cannot be wrong silently.
    ``fastmath=...`` replaces the package's flags (a kernel whose rounding
    must not be reassociated, for example the rotor's ``models.trig``).
    """
    flags = dict(cache=True, error_model="numpy", fastmath=options.pop("fastmath", FASTMATH), _nrt=allocates)
    if len(args) == 1 and callable(args[0]) and not options:
        return nb.njit(**flags)(args[0])
    return nb.njit(*args, **flags, **options)
