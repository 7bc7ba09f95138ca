"""Numbers as JSON can hold them (a foundation module: it imports nothing of the package)."""

from __future__ import annotations

import math
import sys

# The smallest normal float (2.2e-308): below it a value has lost its precision, and its reciprocal (or any
# quantity derived by dividing by it) overflows, so no input below it is a physical one.
SMALLEST_NORMAL = sys.float_info.min


def finite_or_none(v: float | None) -> float | None:
    """``float(v)`` if it is finite, else None (JSON has no NaN or infinity; None means "not defined")."""
    if v is None:
        return None
    v = float(v)
    return v if math.isfinite(v) else None


def is_subnormal(v: float) -> bool:
    """True for a nonzero value smaller in magnitude than :data:`SMALLEST_NORMAL` (0 itself is not)."""
    return v != 0.0 and abs(v) < SMALLEST_NORMAL
