"""Ctrl-C that reaches the next compiled call, even where a library swallowed its KeyboardInterrupt.

Python's SIGINT handler raises KeyboardInterrupt in whatever Python code the
main thread runs next. When that code was called from C that clears errors
(numpy/numpy#20596 lists such ``PyErr_Clear`` calls; argument typing before a
compiled call runs such code too), the exception is lost and a long run goes
on to its end. :func:`handler` makes a signal handler that raises the
exception and also records it; :func:`check`, called before every compiled
call of :func:`rotorrub.dynamics.integrate.integrate`, raises a recorded one
again. With no handler installed (the library used from Python), nothing is
ever recorded and :func:`check` costs one list test.
"""

from __future__ import annotations

from collections.abc import Callable
from types import FrameType

_recorded: list[type[BaseException]] = []


def handler(exc_type: type[BaseException] = KeyboardInterrupt) -> Callable[[int, FrameType | None], None]:
    """A handler for :func:`signal.signal` that raises ``exc_type`` and records it for :func:`check`."""

    def handle(signum: int, frame: FrameType | None) -> None:
        _recorded.append(exc_type)
        raise exc_type

    return handle


def check() -> None:
    """Raise the first recorded interrupt (and forget them all); return at once if there is none."""
    if _recorded:
        exc_type = _recorded[0]
        _recorded.clear()
        raise exc_type


def reset() -> None:
    """Forget recorded interrupts (the command line's entry point, before a command runs)."""
    _recorded.clear()
