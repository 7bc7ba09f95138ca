"""Whirl direction of a mode shape or an orbit: forward, backward or mixed (ROSS's rule, with nodes at rest left out)."""

from __future__ import annotations

import numpy as np

_MOVING = 1e-6  # a node whose orbit is below this share of the largest one is at rest in the mode


def node_whirl(shape: np.ndarray) -> list[str | None]:
    """Per node "forward", "backward" or None (not moving, or a straight line) of a shape (n_nodes x 2 complex)."""
    X, Y = shape[:, 0], shape[:, 1]
    fwd, bwd = np.abs(X + 1j * Y), np.abs(X - 1j * Y)
    big = max(float(np.max(fwd + bwd)), 1e-300)
    out: list[str | None] = []
    for f, b in zip(fwd, bwd, strict=True):
        if f + b <= _MOVING * big or abs(f - b) <= 1e-12 * (f + b):
            out.append(None)
        else:
            out.append("forward" if f > b else "backward")
    return out


def mode_whirl(shape: np.ndarray) -> str:
    """"forward" / "backward" when every moving node turns that way, else "mixed" (module docs)."""
    kinds = {w for w in node_whirl(shape) if w is not None}
    return kinds.pop() if len(kinds) == 1 else "mixed"
