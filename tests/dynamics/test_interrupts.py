"""A Ctrl-C that a library swallowed still stops the run at the next compiled call (rotorrub.dynamics.interrupts)."""

from __future__ import annotations

import signal

import numpy as np
import pytest

from rotorrub.dynamics import Flow, interrupts


def harmonic(t, y, p):
    return np.array([y[1], -p[0] ** 2 * y[0]])


def swallowed(exc_type: type[BaseException] = KeyboardInterrupt) -> None:
    """What C code that clears errors does to the exception a signal handler raised in Python it called."""
    try:
        interrupts.handler(exc_type)(signal.SIGINT, None)
    except exc_type:
        pass


def test_a_swallowed_interrupt_is_raised_at_the_next_compiled_call_and_only_once():
    flow = Flow(harmonic, [1.0, 0.0], [1.0])
    interrupts.reset()
    try:
        swallowed()
        with pytest.raises(KeyboardInterrupt):
            flow.integrate(10.0)
        tr = flow.integrate(2 * np.pi)  # consumed: the next call runs (cos t, one period on)
        assert tr.status == "ok" and abs(tr.y_final[0] - 1.0) < 1e-6
    finally:
        interrupts.reset()


def test_the_recorded_exception_type_is_the_one_raised():
    class Terminated(KeyboardInterrupt):
        pass

    interrupts.reset()
    try:
        swallowed(Terminated)
        with pytest.raises(Terminated):
            interrupts.check()
        interrupts.check()  # nothing left
    finally:
        interrupts.reset()


def test_without_a_handler_nothing_is_recorded():
    interrupts.reset()
    with pytest.raises(KeyboardInterrupt):
        raise KeyboardInterrupt  # Python's own handler raises; the library records nothing
    interrupts.check()
