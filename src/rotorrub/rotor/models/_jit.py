"""The rotor's kernels compile with :mod:`rotorrub.dynamics._jit`, watched for edits as its own loops are.

The integration loops of :mod:`rotorrub.dynamics` call these models'
right-hand sides, so an edit of a model must drop the cached loops too:
the whole package is added to the watched sources before any kernel runs.
"""

from pathlib import Path

from ...dynamics._jit import FASTMATH, FASTMATH_ORDERED, jit, watch_sources

watch_sources(Path(__file__).resolve().parents[2])

__all__ = ["FASTMATH", "FASTMATH_ORDERED", "jit"]
