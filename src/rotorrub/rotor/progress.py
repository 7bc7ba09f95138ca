"""The one ``progress=`` of every job that reports progress.

``progress`` is a :data:`Progress`: ``None`` or ``False``, nothing is
reported; ``True``, a progress bar on stderr; a callable, called as
``progress(done, total)`` after each unit of work, ``done`` the units
finished so far (resumed ones included) and ``total`` all of them, or 0
where the count is not known beforehand (the points of a branch that
switches to new branches). The units are each job's own: speeds
(``campbell``, ``unbalance_response``), starts (``rotor_basins``,
``rotor_fractions``: the starts of every speed), points (``sweep``, and
``rotor_branch``, ``rotor_curve``: points computed), revolutions
(``runup``).

The generic tools of :mod:`rotorrub.dynamics` take their own callbacks
(documented with each); the rotor's runners turn those into this one.
"""

from __future__ import annotations

import sys
from typing import Callable, Union

Progress = Union[bool, Callable[[int, int], None], None]


class Reporter:
    """Reports a job's progress as ``progress`` asks (:data:`Progress`); a context manager."""

    def __init__(self, progress: Progress, total: int, desc: str, unit: str, initial: int = 0) -> None:
        if not (progress is None or isinstance(progress, bool) or callable(progress)):
            raise TypeError(f"progress: None, True, False or a callable progress(done, total), got {progress!r}")
        self.done = int(initial)
        self.total = max(int(total), 0)
        self._call = progress if callable(progress) and not isinstance(progress, bool) else None
        self._bar = None
        if progress is True:
            from tqdm import tqdm

            self._bar = tqdm(total=self.total or None, initial=self.done, unit=unit, desc=desc, file=sys.stderr,
                             dynamic_ncols=True, smoothing=0.05)

    def advance(self, n: int = 1, note: str | None = None) -> None:
        """``n`` more units done; ``note`` is shown beside the bar."""
        self.update(self.done + int(n), note)

    def update(self, done: int, note: str | None = None) -> None:
        """``done`` units done in all."""
        step, self.done = int(done) - self.done, int(done)
        if self._bar is not None:
            self._bar.update(step)
            if note:
                self._bar.set_postfix_str(note, refresh=False)
        if self._call is not None:
            self._call(self.done, self.total)

    def restart(self, total: int, desc: str) -> None:
        """A second stage of the job (a sweep's classification of stored points): a new count from 0."""
        self.done, self.total = 0, max(int(total), 0)
        if self._bar is not None:
            self._bar.reset(total=self.total or None)
            self._bar.set_description(desc)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> Reporter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
