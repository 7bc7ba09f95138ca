"""Linearised bearing coefficients of the Capone film at the static equilibrium.

The field's convention: about the equilibrium the film force on the journal
is ``-K d - C d'`` with ``d`` the journal's displacement [m] in the model's
x, y axes and ``d'`` its velocity [m/s]. The coefficients come from the
film's analytic Jacobian (:func:`rotorrub.rotor.models.oil_film.film_force_and_jac`):
with ``(px, py) = film_scale Omega (fx, fy)(x2/c, y2/c, x2'/(Omega c), y2'/(Omega c))``,

    K_ij = -film_scale Omega / c * dfi/dxj        [N/m]
    C_ij = -film_scale / c * dfi/dxj'             [N s/m]
"""

from __future__ import annotations

from dataclasses import dataclass

from ..models.oil_film import film_force_and_jac
from ..params.nondim import film_scale
from .equilibrium import Equilibrium

NAMES = ("kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy")


@dataclass(frozen=True)
class BearingCoefficients:
    """Stiffness [N/m] and damping [N s/m] of the film, ``kxy = -d px / d y2`` and so on."""

    kxx: float
    kxy: float
    kyx: float
    kyy: float
    cxx: float
    cxy: float
    cyx: float
    cyy: float

    def to_dict(self) -> dict[str, float]:
        return {n: getattr(self, n) for n in NAMES}

    @property
    def K(self):
        """2x2 stiffness matrix [N/m] (rows: force x, y; columns: displacement x, y)."""
        import numpy as np

        return np.array([[self.kxx, self.kxy], [self.kyx, self.kyy]])

    @property
    def C(self):
        """2x2 damping matrix [N s/m]."""
        import numpy as np

        return np.array([[self.cxx, self.cxy], [self.cyx, self.cyy]])


def bearing_coefficients(eq: Equilibrium) -> BearingCoefficients | None:
    """The eight coefficients at equilibrium ``eq`` (None for a pinned bearing)."""
    p = eq.params
    if p.bearing == "rigid":
        return None
    x, y = eq.journal[0] / p.c, eq.journal[1] / p.c
    _, _, j = film_force_and_jac(x, y, 0.0, 0.0)
    ks = film_scale(p) * eq.speed / p.c
    cs = film_scale(p) / p.c
    return BearingCoefficients(
        kxx=-ks * j[0], kxy=-ks * j[1], kyx=-ks * j[4], kyy=-ks * j[5],
        cxx=-cs * j[2], cxy=-cs * j[3], cyx=-cs * j[6], cyy=-cs * j[7],
    )
