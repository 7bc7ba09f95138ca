"""Whirl direction of a mode shape or an orbit: forward, backward or mixed (ROSS's rule, with nodes at rest left out)."""

from __future__ import annotations

import numpy as np

_MOVING = 1e-6  # a node whose orbit is below this share of the largest one is at rest in the mode
# A node whose orbit's minor semi-axis | |X+| - |X-| | is below this share of its major one |X+| + |X-| moves on a straight
# line: it turns neither way. (At rest on anisotropic bearings every orbit is a line, and the sign of the difference is
# rounding noise of the eigensolver, 1e-12 for the dense one, about 1e-9 for the modal reduction.)
_STRAIGHT = 1e-6


def _kinds(shape: np.ndarray) -> np.ndarray:
    """Per node +1 forward, -1 backward, 0 at rest or on a straight line (module constants)."""
    X, Y = shape[:, 0], shape[:, 1]
    fwd, bwd = np.abs(X + 1j * Y), np.abs(X - 1j * Y)
    tot = fwd + bwd
    big = max(float(np.max(tot)), 1e-300)
    k = np.sign(fwd - bwd)
    k[(tot <= _MOVING * big) | (np.abs(fwd - bwd) <= _STRAIGHT * tot)] = 0
    return k


def node_whirl(shape: np.ndarray) -> list[str | None]:
    """Per node "forward", "backward" or None (not moving, or a straight line) of a shape (n_nodes x 2 complex)."""
    return [{1: "forward", -1: "backward"}.get(int(v)) for v in _kinds(shape)]


def mode_whirl(shape: np.ndarray) -> str:
    """"forward" / "backward" when every moving node turns that way, else "mixed" (ROSS's rule, nodes at rest left out)."""
    k = _kinds(shape)
    if np.all(k >= 0) and np.any(k > 0):
        return "forward"
    if np.all(k <= 0) and np.any(k < 0):
        return "backward"
    return "mixed"
