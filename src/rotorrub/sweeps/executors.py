"""Where the blocks of a sweep run: in this process, a local process pool, or Dask.

Every executor has one method, ``imap_unordered(fn, tasks)``: it yields
``fn(task)`` for each task as it finishes, with at most ``2 * workers``
tasks submitted ahead (so an interruption loses only those, and memory
does not grow with the sweep). Results come back to the calling process,
which alone writes the store, also under a remote Dask scheduler.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from ..rotor.params import ParameterError


# More processes than this compete for any one machine's cores instead of using them.
MAX_WORKERS = 1024


def check_workers(workers: object) -> int:
    """A number of worker processes: an integer in 1..:data:`MAX_WORKERS` (ParameterError naming ``workers``)."""
    from ..rotor.specs import check_count

    return check_count("workers", workers, 1, high=MAX_WORKERS)


def default_workers() -> int:
    """The CPU cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def _worker_init(parent_pid: int) -> None:
    """Pool workers leave Ctrl-C to the parent, which cancels the queue and keeps what is stored
    (otherwise every idle worker prints a KeyboardInterrupt traceback); and they end when the
    parent is gone (after a kill -9 nothing stops the pool, and idle workers would wait for ever)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _die_with_parent()
    threading.Thread(target=_exit_with_parent, args=(parent_pid,), daemon=True, name="rotorrub-parent-watch").start()


def _die_with_parent() -> None:
    """Ask Linux to SIGKILL this process when its parent (the forkserver) exits.

    The watching thread below cannot act while a compiled kernel runs: the
    kernels hold the GIL for a whole integration, which can last minutes
    (the cause of workers outliving a killed sweep). The kernel's signal is
    immediate. The forkserver itself ends as soon as the sweep's process is
    gone (its "alive" pipe reaches EOF), however that process died.
    """
    if not sys.platform.startswith("linux"):
        return
    import ctypes

    PR_SET_PDEATHSIG = 1
    parent = os.getppid()
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):
        return
    if os.getppid() != parent:  # the parent died before the request took effect
        os._exit(0)


def _exit_with_parent(parent_pid: int, every: float = 1.0) -> None:
    while True:
        time.sleep(every)
        try:
            os.kill(parent_pid, 0)
        except ProcessLookupError:
            os._exit(0)
        except PermissionError:  # the pid exists (signals not permitted): still there
            pass


class Serial:
    """Run every block here, one after the other (debugging, tiny sweeps)."""

    workers = 1
    name = "serial"

    def warm_up(self) -> None:
        pass

    def imap_unordered(self, fn: Callable[[Any], Any], tasks: Iterable[Any]) -> Iterator[Any]:
        for task in tasks:
            yield fn(task)

    def close(self) -> None:
        pass


class LocalPool:
    """A pool of ``workers`` processes on this machine (default: all cores).

    Workers are forked from a server that has already imported the compiled
    kernels, so each starts in milliseconds. As with any Python process
    pool, a script that starts a sweep must guard its top level with
    ``if __name__ == "__main__":`` (the workers import the main module).
    """

    name = "processes"

    def __init__(self, workers: int | None = None) -> None:
        self.workers = default_workers() if workers is None else check_workers(workers)
        self._pool: ProcessPoolExecutor | None = None
        self._warming: threading.Thread | None = None

    def _start(self) -> ProcessPoolExecutor:
        if self._pool is None:
            ctx = multiprocessing.get_context("forkserver")
            ctx.set_forkserver_preload(["rotorrub.sweeps.worker"])
            self._pool = ProcessPoolExecutor(
                max_workers=self.workers, mp_context=ctx, initializer=_worker_init, initargs=(os.getpid(),)
            )
        return self._pool

    def warm_up(self) -> None:
        """Start the worker processes in the background and return at once.

        The server the workers fork from imports the kernels first (about a
        second, during which starting a worker blocks); begun here, that
        overlaps the caller's own set-up (creating the store) instead of
        following it.
        """
        if self._pool is None and self._warming is None:
            def start() -> None:
                pool = self._start()
                for _ in range(self.workers):
                    pool.submit(os.getpid)

            self._warming = threading.Thread(target=start, name="rotorrub-pool-start", daemon=True)
            self._warming.start()

    def _ready(self) -> ProcessPoolExecutor:
        if self._warming is not None:
            self._warming.join()
            self._warming = None
        return self._start()

    def imap_unordered(self, fn: Callable[[Any], Any], tasks: Iterable[Any]) -> Iterator[Any]:
        pool = self._ready()
        todo = iter(tasks)
        running: set = set()
        try:
            while True:
                while len(running) < 2 * self.workers:
                    task = next(todo, None)
                    if task is None:
                        break
                    running.add(pool.submit(fn, task))
                if not running:
                    return
                done, running = wait(running, return_when=FIRST_COMPLETED)
                for fut in done:
                    try:
                        result = fut.result()
                    except BrokenProcessPool:
                        raise RuntimeError(
                            "a sweep worker process died (killed, out of memory, or a script without "
                            "an `if __name__ == \"__main__\":` guard); stored blocks are kept, rerun with resume"
                        ) from None
                    yield result
        finally:
            for fut in running:
                fut.cancel()

    def worker_pids(self) -> list[int]:
        """Process ids of the running workers (for monitoring)."""
        return [] if self._pool is None else list(self._pool._processes or {})

    def abort(self) -> None:
        """Stop the workers now, dropping the tasks in flight (after an interruption).

        :meth:`close` would wait for the running blocks, minutes for a slow
        one; their results would be lost anyway. The pool starts afresh on
        its next use.
        """
        if self._warming is not None:
            self._warming.join()
            self._warming = None
        pool, self._pool = self._pool, None
        if pool is None:
            return
        processes = list((pool._processes or {}).values())
        for proc in processes:
            try:
                proc.kill()
            except (OSError, ValueError):
                pass
        pool.shutdown(wait=True, cancel_futures=True)
        for proc in processes:
            proc.join(timeout=5)

    def close(self) -> None:
        if self._warming is not None:
            self._warming.join()
            self._warming = None
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


class DaskCluster:
    """Dask ``distributed``: a running scheduler at ``address`` (``tcp://host:8786``),
    or, with ``address=None``, a :class:`distributed.LocalCluster` of ``workers``
    single-threaded worker processes started here and stopped by :meth:`close`.

    Workers need rotorrub installed (the same version) to import the task function.
    """

    name = "dask"

    def __init__(self, address: str | None = None, workers: int | None = None) -> None:
        from distributed import Client, LocalCluster

        self._cluster = None
        try:
            if address is None:
                n = default_workers() if workers is None else check_workers(workers)
                self._cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
                self.client = Client(self._cluster)
            else:
                self.client = Client(address, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise ParameterError(f"--scheduler: cannot reach the Dask scheduler at {address!r} ({exc})") from None
        except ValueError as exc:  # distributed's parser: e.g. "missing port number in address"
            raise ParameterError(f"--scheduler: {exc}; give an address such as tcp://HOST:8786") from None
        self.workers = max(1, sum(self.client.nthreads().values()))

    def warm_up(self) -> None:
        pass  # the cluster is up once the client is

    def imap_unordered(self, fn: Callable[[Any], Any], tasks: Iterable[Any]) -> Iterator[Any]:
        from distributed import as_completed

        todo = iter(tasks)
        queue = as_completed()
        outstanding: set = set()

        def submit() -> None:
            task = next(todo, None)
            if task is not None:
                fut = self.client.submit(fn, task, pure=False)
                outstanding.add(fut)
                queue.add(fut)

        for _ in range(2 * self.workers):
            submit()
        try:
            for fut in queue:
                outstanding.discard(fut)
                result = fut.result()
                fut.release()
                submit()
                yield result
        finally:
            if outstanding:
                self.client.cancel(list(outstanding))

    def close(self) -> None:
        self.client.close()
        if self._cluster is not None:
            self._cluster.close()


Executor = Serial | LocalPool | DaskCluster
