"""What the tests read of a command's stderr: its own lines, without the compiler's notes.

A first run (a fresh install, or sources changed since the kernels were cached) says that it
compiles and when it is ready; those two notes are information, not part of a refusal, so a
test that counts "one line" counts the others.
"""

from __future__ import annotations

COMPILER_NOTES = ("rotorrub: compiling", "rotorrub: kernels ready")


def own_lines(stderr: str) -> list[str]:
    """The non-empty lines of ``stderr`` that are not the compiler's notes."""
    return [line for line in stderr.strip().splitlines() if line.strip() and not line.startswith(COMPILER_NOTES)]
