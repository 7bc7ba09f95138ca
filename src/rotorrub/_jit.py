"""The one way this package compiles numerical kernels.

``cache=True``: compiled machine code is kept on disk, so only the first run
waits for the compiler. ``error_model="numpy"``: division by zero gives
inf/NaN (which the integrators detect and reject) instead of a Python
exception check on every division, which costs speed in the hot loops.
"""

from __future__ import annotations

import numba as nb


def jit(*args, **options):
    """``@jit``, ``@jit(signature)`` or ``@jit(inline="always")``: numba's njit with the package defaults."""
    if len(args) == 1 and callable(args[0]) and not options:
        return nb.njit(cache=True, error_model="numpy")(args[0])
    return nb.njit(*args, cache=True, error_model="numpy", **options)
