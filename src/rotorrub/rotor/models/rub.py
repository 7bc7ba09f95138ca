"""Rub-impact between disk and stator: radial elastic contact with Coulomb friction.

Dimensionless in the rub clearance ``h``: ``dx = (x1 - xs)/h``,
``dy = (y1 - ys)/h``, ``r = hypot(dx, dy)``. With ``r > 1`` (contact)

    F / (ks1 h) = -(1 - 1/r) * (dx - f dy,  f dx + dy)

and zero otherwise (paper eqs 5 and 9; docs/model.md section 3). The friction term
follows a rotor surface moving from +x towards +y. The force is continuous at
``r = 1`` (it starts from zero) but its derivative jumps there: integrators
locate that surface with :func:`contact_gap`.
"""

from __future__ import annotations

import math

from ._jit import jit


@jit(inline="always")
def rub_force(dx: float, dy: float, f: float) -> tuple[float, float]:
    """Contact force divided by ``ks1 * h`` on the disk (dimensionless)."""
    r2 = dx * dx + dy * dy
    if r2 <= 1.0:
        return 0.0, 0.0
    pen = 1.0 - 1.0 / math.sqrt(r2)
    return -pen * (dx - f * dy), -pen * (f * dx + dy)


@jit(inline="always")
def rub_force_jac(dx: float, dy: float, f: float) -> tuple[float, float, float, float]:
    """Jacobian of :func:`rub_force` with respect to ``(dx, dy)``: ``(Jxx, Jxy, Jyx, Jyy)``.

    Zero inside the clearance; on contact it is the one-sided derivative
    from outside (the surface itself is a kink, which integrators locate).
    """
    r2 = dx * dx + dy * dy
    if r2 <= 1.0:
        return 0.0, 0.0, 0.0, 0.0
    r = math.sqrt(r2)
    pen = 1.0 - 1.0 / r
    r3 = r2 * r
    dpx = dx / r3  # d(pen)/d(dx)
    dpy = dy / r3
    ax = dx - f * dy
    ay = f * dx + dy
    return -(dpx * ax + pen), -(dpy * ax - pen * f), -(dpx * ay + pen * f), -(dpy * ay + pen)


@jit(inline="always")
def contact_gap(dx: float, dy: float) -> float:
    """Switching function ``r**2 - 1``: negative in the clearance, positive in contact."""
    return dx * dx + dy * dy - 1.0
