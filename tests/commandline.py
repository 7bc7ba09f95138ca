"""Running a command in the test's process, and what the tests read of its stderr.

A first run (a fresh install, or sources changed since the kernels were cached) says that it
compiles and when it is ready; those two notes are information, not part of a refusal, so a
test that counts "one line" counts the others.
"""

from __future__ import annotations

from rotorrub.cli.main import main

# A small bifurcation sweep (8 speeds, 2 blocks of 4): the store the store and safety tests damage and resume.
SMALL_SWEEP = ["bifurcation", "--speeds", "300:356:8", "--transient", "30", "--periods", "10", "--block", "4",
               "--workers", "1", "--quiet"]

COMPILER_NOTES = ("rotorrub: compiling", "rotorrub: kernels ready")


def own_lines(stderr: str) -> list[str]:
    """The non-empty lines of ``stderr`` that are not the compiler's notes."""
    return [line for line in stderr.strip().splitlines() if line.strip() and not line.startswith(COMPILER_NOTES)]


def run(capsys, *args: str) -> tuple[int, str, str]:
    """The command line in this process: exit code, stdout, stderr (``capsys``: pytest's capture)."""
    try:
        code = main(list(args))
    except SystemExit as exc:  # raised outside the entry point's handlers (none should be)
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


# Runs the CLI in a fresh interpreter, then prints its exit code and which kernel modules it imported.
CHECK_BEFORE_COMPILING = """
import sys
from rotorrub.cli import cli
try:
    cli(sys.argv[1:])
except SystemExit as exc:
    code = exc.code
compiled = sorted(m for m in sys.modules if m in ("rotorrub.dynamics.integrate.driver", "rotorrub.rotor.models.rotor", "rotorrub.rotor.simulation"))
print(code, compiled)
"""


def ctrl_c_delivered() -> None:
    """``preexec_fn`` of a child that a test interrupts: SIGINT and SIGTERM act in it.

    A shell starts background jobs with SIGINT ignored, and a child inherits that disposition;
    a child also inherits the blocked-signal mask of the thread that starts it (a library may leave
    SIGINT blocked in the test process). Either way Python in the child would never see the signal.
    """
    import signal

    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})


def under_way_script(module: str, calls: int) -> str:
    """``python -c`` text of a ``rotorrub`` command line that prints "UNDER WAY" on stderr once ``module``'s
    ``integrate`` has returned ``calls`` times (so a test signals it at a known point of its run)."""
    return f"""
import sys
import {module} as patched
from rotorrub.cli.main import main

real, calls = patched.integrate, []

def integrate(*args, **kwargs):
    result = real(*args, **kwargs)
    calls.append(1)
    if len(calls) == {calls}:
        print("UNDER WAY", file=sys.stderr, flush=True)
    return result

patched.integrate = integrate
sys.exit(main(sys.argv[1:]))
"""


def interrupted_when_under_way(script: str, *args: str) -> tuple[int, str, str]:
    """Run ``script`` (:func:`under_way_script`) with ``args``, send SIGINT once it says "UNDER WAY";
    ``(exit code, stdout, stderr)``. The 600 s timeout is a guard against a hang, not a measurement."""
    import signal
    import subprocess
    import sys

    proc = subprocess.Popen([sys.executable, "-c", script, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, preexec_fn=ctrl_c_delivered)
    try:
        seen = [proc.stderr.readline()]  # blocks until the run is under way (a first run also compiles the kernels)
        while seen[-1] and seen[-1].strip() != "UNDER WAY":
            seen.append(proc.stderr.readline())
        assert seen[-1].strip() == "UNDER WAY", "".join(seen)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=600)
    finally:
        if proc.poll() is None:
            proc.kill()
    return proc.returncode, out, err
