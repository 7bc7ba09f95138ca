"""The console entry point: the group with every command registered."""

from __future__ import annotations

import signal
import sys
import threading

import click

from . import basins, linear, orbits, presets, reproduce, runup, simulate, store, sweeps, whirl  # noqa: F401  (each registers its commands on the group)
from ..dynamics import interrupts
from ..files.outputs import OutputError
from .app import INVOCATION, Terminated, cli, report_interrupt


def main(argv: list[str] | None = None) -> int:
    """Console entry point: one-line errors, exit code 2 for bad input; a completed run's own code (see :mod:`.app`'s EXIT_*).

    SIGTERM ends a command like Ctrl-C (a sweep keeps its finished blocks),
    with exit code 143 (128 + 15) instead of 130.
    """
    INVOCATION.reset()
    interrupts.reset()
    previous = {}
    if threading.current_thread() is threading.main_thread():
        # Ctrl-C recorded as well as raised, so that one a library swallows still stops the run at the next
        # compiled call (rotorrub.dynamics.interrupts); a SIGINT ignored by the parent (nohup) stays ignored.
        if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
            previous[signal.SIGINT] = signal.signal(signal.SIGINT, interrupts.handler(KeyboardInterrupt))
        previous[signal.SIGTERM] = signal.signal(signal.SIGTERM, interrupts.handler(Terminated))
    try:
        rc = cli.main(args=argv, prog_name="rotorrub", standalone_mode=False)
    except click.exceptions.NoArgsIsHelpError as exc:
        # Plain `rotorrub`: the full help, laid out as click lays it out (stderr, exit 2), not squashed into one line.
        exc.show()
        return exc.exit_code
    except click.exceptions.Abort as exc:
        if isinstance(exc.__cause__, Terminated):
            report_interrupt(Terminated.exit_code)
            click.echo("rotorrub: terminated", err=True)
            return Terminated.exit_code
        report_interrupt(130)
        click.echo("rotorrub: interrupted" if isinstance(exc.__cause__, KeyboardInterrupt) else "rotorrub: aborted", err=True)
        return 130
    except click.ClickException as exc:
        msg = exc.format_message().replace("\n", " ")
        click.echo(f"rotorrub: error: {msg}", err=True)
        return 2
    except OutputError as exc:
        click.echo(f"rotorrub: error: {exc}", err=True)
        return 2
    except SystemExit as exc:  # a handler's own exit (an interrupt: 130, 143): the code is returned like any other
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return rc if isinstance(rc, int) else 0  # a command's ctx.exit(code) comes back as its return value


if __name__ == "__main__":
    sys.exit(main())
