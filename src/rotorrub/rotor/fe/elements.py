"""Lateral finite elements of a rotor: the Timoshenko shaft element (uniform, hollow, conical) and the rigid disk.

Four degrees of freedom per node, in this order: ``x``, ``y`` [m] (lateral
displacements), ``alpha``, ``beta`` [rad] (rotations about the x and y axes),
the convention of ROSS (``x_0, y_0, alpha_0, beta_0`` of its 6-DOF node with
the axial ``z`` and torsional ``theta`` left out). The equations of motion of
an element are ``M q'' + (C + Omega G) q' + K q = f`` with ``Omega`` the
shaft speed [rad/s].

The shaft element is the Timoshenko beam of Nelson (1980) with shear
deformation (Cowper's shear coefficient for a hollow circular section,
Cowper 1966), rotary inertia and the gyroscopic matrix (Friswell, Penny,
Garvey & Lees, *Dynamics of Rotating Machines*, Cambridge 2010, section 5.4,
eqs. 5.94-5.103), generalised to a conical (linearly tapered) hollow element
as Genta & Gugliotta (1988), "A conical element for finite element rotor
dynamics", J. Sound Vib. 120(1) 175-182: the area and second moment of area
vary along the element as polynomials in the axial coordinate with the
coefficients ``a1, b1`` (area) and ``a2, b2, gamma, delta`` (second moment),
all zero for a uniform element, for which the matrices reduce to Nelson's.
These are the matrices of ROSS 2.x (``ross.ShaftElement``), so that a rotor
saved by ROSS gives the same numbers here. Axial and torsional motion are
out of scope (an axial force or a torque is refused where it is read).

References
----------
- H. D. Nelson, "A finite rotating shaft element using Timoshenko beam
  theory", J. Mech. Des. 102 (1980) 793-803.
- G. R. Cowper, "The shear coefficient in Timoshenko's beam theory",
  J. Appl. Mech. 33 (1966) 335-340.
- G. Genta, A. Gugliotta, "A conical element for finite element rotor
  dynamics", J. Sound Vib. 120 (1988) 175-182.
- M. I. Friswell, J. E. T. Penny, S. D. Garvey, A. W. Lees, *Dynamics of
  Rotating Machines*, Cambridge University Press 2010.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# Rows/columns of the two planes in the 8 x 8 element matrix (node 0 then node 1).
_XZ = [0, 3, 4, 7]  # x0, beta0, x1, beta1
_YZ = [1, 2, 5, 6]  # y0, alpha0, y1, alpha1
_FLIP = np.diag([1.0, -1.0, 1.0, -1.0])


def _embed(plane: np.ndarray) -> np.ndarray:
    """The 8 x 8 matrix of an axisymmetric element from its 4 x 4 matrix in the x-z plane (x, beta per node).

    In the y-z plane the rotation alpha has the opposite sign to the slope
    (alpha = -dy/dz while beta = dx/dz), hence ``D P D`` with D = diag(1, -1, 1, -1).
    """
    out = np.zeros((8, 8))
    out[np.ix_(_XZ, _XZ)] = plane
    out[np.ix_(_YZ, _YZ)] = _FLIP @ plane @ _FLIP
    return out


@dataclass(frozen=True)
class Material:
    """An isotropic elastic material: ``rho`` [kg/m^3], Young's modulus ``E`` [Pa], shear modulus ``G`` [Pa]."""

    name: str
    rho: float
    E: float
    G: float

    @property
    def poisson(self) -> float:
        """Poisson's ratio E/(2G) - 1 [-]."""
        return self.E / (2.0 * self.G) - 1.0


@dataclass(frozen=True)
class ShaftElement:
    """One shaft element between nodes ``n`` and ``n + 1``.

    ``L`` [m] length; ``idl, odl`` [m] inner and outer diameters at the left
    node, ``idr, odr`` [m] at the right node (linear taper between them;
    equal for a uniform element); ``material``; ``alpha`` [1/s] and
    ``beta`` [s] proportional (Rayleigh) damping, ``C = alpha M + beta K``;
    ``shear_effects``, ``rotary_inertia``, ``gyroscopic`` switch those terms
    (a massless shaft: ``material.rho = 0``).
    """

    n: int
    L: float
    idl: float
    odl: float
    idr: float
    odr: float
    material: Material
    alpha: float = 0.0
    beta: float = 0.0
    shear_effects: bool = True
    rotary_inertia: bool = True
    gyroscopic: bool = True

    # --- section properties (Genta & Gugliotta 1988, as ROSS) ---------------------------------
    @property
    def _geometry(self) -> dict[str, float]:
        roj, rij, rok, rik = self.odl / 2, self.idl / 2, self.odr / 2, self.idr / 2
        A_l = math.pi * (self.odl**2 - self.idl**2) / 4
        Ie_l = math.pi * (self.odl**4 - self.idl**4) / 64
        dro, dri = rok - roj, rik - rij
        a1 = 2 * math.pi * (roj * dro - rij * dri) / A_l
        a2 = math.pi * (roj**3 * dro - rij**3 * dri) / Ie_l
        b1 = math.pi * (dro**2 - dri**2) / A_l
        b2 = 3 * math.pi * (roj**2 * dro**2 - rij**2 * dri**2) / (2 * Ie_l)
        gama = math.pi * (roj * dro**3 - rij * dri**3) / Ie_l
        delta = math.pi * (dro**4 - dri**4) / (4 * Ie_l)
        A = A_l * (1 + a1 * 0.5 + b1 * 0.25)  # area at mid-element
        Ie = Ie_l * (1 + a2 * 0.5 + b2 * 0.25 + gama * 0.125 + delta * 0.0625)  # second moment at mid-element
        phi = 0.0
        if self.shear_effects:
            r = ((self.idl + self.idr) / 2) / ((self.odl + self.odr) / 2)
            r2 = r * r
            r12 = (1 + r2) ** 2
            nu = self.material.poisson
            kappa = 6 * r12 * (1 + nu) / (r12 * (7 + 6 * nu) + r2 * (20 + 12 * nu))  # Cowper (1966), hollow circle
            phi = 12 * self.material.E * Ie / (self.material.G * kappa * A * self.L**2)
        return {"A_l": A_l, "Ie_l": Ie_l, "A": A, "Ie": Ie, "phi": phi, "a1": a1, "a2": a2, "b1": b1, "b2": b2, "gama": gama, "delta": delta}

    @property
    def mass(self) -> float:
        """Mass of the element [kg] (a conical frustum, hollow)."""
        outer = self.odl**2 + self.odl * self.odr + self.odr**2
        inner = self.idl**2 + self.idl * self.idr + self.idr**2
        return self.material.rho * math.pi * (self.L / 12) * (outer - inner)

    @property
    def phi(self) -> float:
        """Shear parameter 12 E I / (G kappa A L^2) [-] at mid-element (0 without shear effects)."""
        return self._geometry["phi"]

    def M(self) -> np.ndarray:
        """Mass matrix [kg, kg m, kg m^2] (8 x 8): translational plus rotary inertia (Nelson 1980; Genta & Gugliotta 1988)."""
        g = self._geometry
        phi, L, a1, b1 = g["phi"], self.L, g["a1"], g["b1"]
        m1 = (468 + 882 * phi + 420 * phi**2) + a1 * (108 + 210 * phi + 105 * phi**2) + b1 * (38 + 78 * phi + 42 * phi**2)
        m2 = ((66 + 115.5 * phi + 52.5 * phi**2) + a1 * (21 + 40.5 * phi + 21 * phi**2) + b1 * (8.5 + 18 * phi + 10.5 * phi**2)) * L
        m3 = (162 + 378 * phi + 210 * phi**2) + a1 * (81 + 189 * phi + 105 * phi**2) + b1 * (46 + 111 * phi + 63 * phi**2)
        m4 = ((39 + 94.5 * phi + 52.5 * phi**2) + a1 * (18 + 40.5 * phi + 21 * phi**2) + b1 * (9.5 + 21 * phi + 10.5 * phi**2)) * L
        m5 = ((12 + 21 * phi + 10.5 * phi**2) + a1 * (4.5 + 9 * phi + 5.25 * phi**2) + b1 * (2 + 4.5 * phi + 3 * phi**2)) * L**2
        m6 = ((39 + 94.5 * phi + 52.5 * phi**2) + a1 * (21 + 54 * phi + 31.5 * phi**2) + b1 * (12.5 + 34.5 * phi + 21 * phi**2)) * L
        m7 = ((9 + 21 * phi + 10.5 * phi**2) + a1 * (4.5 + 10.5 * phi + 5.25 * phi**2) + b1 * (2.5 + 6 * phi + 3 * phi**2)) * L**2
        m8 = (468 + 882 * phi + 420 * phi**2) + a1 * (360 + 672 * phi + 315 * phi**2) + b1 * (290 + 540 * phi + 252 * phi**2)
        m9 = ((66 + 115.5 * phi + 52.5 * phi**2) + a1 * (45 + 75 * phi + 31.5 * phi**2) + b1 * (32.5 + 52.5 * phi + 21 * phi**2)) * L
        m10 = ((12 + 21 * phi + 10.5 * phi**2) + a1 * (7.5 + 12 * phi + 5.25 * phi**2) + b1 * (5 + 7.5 * phi + 3 * phi**2)) * L**2
        rho = self.material.rho
        Mt = np.array([[m1, m2, m3, -m4], [m2, m5, m6, -m7], [m3, m6, m8, -m9], [-m4, -m7, -m9, m10]])
        M = _embed(Mt) * rho * g["A_l"] * L / (1260 * (1 + phi) ** 2)
        if self.rotary_inertia:
            M = M + _embed(self._rotary_plane(g)) * rho * g["Ie_l"] / (210 * L * (1 + phi) ** 2)
        return M

    def _rotary_plane(self, g: dict[str, float]) -> np.ndarray:
        phi, L, a2, b2, gama, delta = g["phi"], self.L, g["a2"], g["b2"], g["gama"], g["delta"]
        r11 = 252 + 126 * a2 + 72 * b2 + 45 * gama + 30 * delta
        r12 = (21 - 105 * phi + a2 * (21 - 42 * phi) + b2 * (15 - 21 * phi) + gama * (10.5 - 12 * phi) + delta * (7.5 - 7.5 * phi)) * L
        r13 = (21 - 105 * phi - 63 * a2 * phi - b2 * (6 + 42 * phi) - gama * (7.5 + 30 * phi) - delta * (7.5 + 22.5 * phi)) * L
        r14 = (28 + 35 * phi + 70 * phi**2 + a2 * (7 - 7 * phi + 17.5 * phi**2) + b2 * (4 - 7 * phi + 7 * phi**2)
               + gama * (2.75 - 5 * phi + 3.5 * phi**2) + delta * (2 - 3.5 * phi + 2 * phi**2)) * L**2
        r15 = (7 + 35 * phi - 35 * phi**2 + a2 * (3.5 + 17.5 * phi - 17.5 * phi**2) + b2 * (3 + 10.5 * phi - 10.5 * phi**2)
               + gama * (2.75 + 7 * phi - 7 * phi**2) + delta * (2.5 + 5 * phi - 5 * phi**2)) * L**2
        r16 = (28 + 35 * phi + 70 * phi**2 + a2 * (21 + 42 * phi + 52.5 * phi**2) + b2 * (18 + 42 * phi + 42 * phi**2)
               + gama * (16.25 + 40 * phi + 35 * phi**2) + delta * (15 + 37.5 * phi + 30 * phi**2)) * L**2
        return np.array([[r11, r12, -r11, r13], [r12, r14, -r12, -r15], [-r11, -r12, r11, -r13], [r13, -r15, -r13, r16]])

    def K(self) -> np.ndarray:
        """Stiffness matrix [N/m, N, N m] (8 x 8): bending with shear deformation (Nelson 1980; Genta & Gugliotta 1988)."""
        g = self._geometry
        phi, L, a1, b1 = g["phi"], self.L, g["a1"], g["b1"]
        a2, b2, gama, delta = g["a2"], g["b2"], g["gama"], g["delta"]
        k1 = 1260 + 630 * a2 + 504 * b2 + 441 * gama + 396 * delta
        sh = phi * (105 * a2 + 105 * b2 + 94.5 * gama + 84 * delta)
        k2 = (630 + 210 * a2 + 147 * b2 + 126 * gama + 114 * delta - sh) * L
        k3 = (630 + 420 * a2 + 357 * b2 + 315 * gama + 282 * delta + sh) * L
        k4 = (420 + 210 * phi + 105 * phi**2 + a2 * (105 + 52.5 * phi**2) + b2 * (56 - 35 * phi + 35 * phi**2)
              + gama * (42 - 42 * phi + 26.25 * phi**2) + delta * (36 - 42 * phi + 21 * phi**2)) * L**2
        k5 = (210 - 210 * phi - 105 * phi**2 + a2 * (105 - 105 * phi - 52.5 * phi**2) + b2 * (91 - 70 * phi - 35 * phi**2)
              + gama * (84 - 52.5 * phi - 26.25 * phi**2) + delta * (78 - 42 * phi - 21 * phi**2)) * L**2
        k6 = (420 + 210 * phi + 105 * phi**2 + a2 * (315 + 210 * phi + 52.5 * phi**2) + b2 * (266 + 175 * phi + 35 * phi**2)
              + gama * (231 + 147 * phi + 26.25 * phi**2) + delta * (204 + 126 * phi + 21 * phi**2)) * L**2
        k7 = 12 + 6 * a1 + 4 * b1
        k8 = (6 + 3 * a1 + 2 * b1) * L
        k9 = (3 + 1.5 * a1 + b1) * L**2
        K1 = np.array([[k1, k2, -k1, k3], [k2, k4, -k2, k5], [-k1, -k2, k1, -k3], [k3, k5, -k3, k6]])
        K2 = np.array([[k7, k8, -k7, k8], [k8, k9, -k8, k9], [-k7, -k8, k7, -k8], [k8, k9, -k8, k9]])
        plane = K1 * g["Ie_l"] / 105 + K2 * g["Ie"] * phi * g["A_l"] / g["A"]
        return _embed(plane) * self.material.E / (L**3 * (1 + phi) ** 2)

    def C(self) -> np.ndarray:
        """Proportional damping matrix ``alpha M + beta K`` [N s/m, ...] (8 x 8)."""
        return self.alpha * self.M() + self.beta * self.K()

    def G(self) -> np.ndarray:
        """Gyroscopic matrix [kg m^2 per rad/s of speed] (8 x 8, skew-symmetric); the element carries ``Omega G q'``."""
        if not self.gyroscopic:
            return np.zeros((8, 8))
        g = self._geometry
        R = self._rotary_plane(g)
        g1, g2, g3, g4, g5, g6 = R[0, 0], R[0, 1], R[0, 3], R[1, 1], -R[1, 3], R[3, 3]
        G = np.array([
            [0, g1, -g2, 0, 0, -g1, -g3, 0],
            [-g1, 0, 0, -g2, g1, 0, 0, -g3],
            [g2, 0, 0, g4, -g2, 0, 0, -g5],
            [0, g2, -g4, 0, 0, -g2, g5, 0],
            [0, -g1, g2, 0, 0, g1, g3, 0],
            [g1, 0, 0, g2, -g1, 0, 0, g3],
            [g3, 0, 0, -g5, -g3, 0, 0, g6],
            [0, g3, g5, 0, 0, -g3, -g6, 0],
        ])
        return G * self.material.rho * g["Ie_l"] * 2 / (210 * self.L * (1 + g["phi"]) ** 2)


@dataclass(frozen=True)
class Disk:
    """A rigid disk at node ``n``: mass ``m`` [kg], diametral and polar moments of inertia ``Id``, ``Ip`` [kg m^2]
    (Friswell et al. 2010, section 5.3.1)."""

    n: int
    m: float
    Id: float
    Ip: float

    def M(self) -> np.ndarray:
        """Mass matrix diag(m, m, Id, Id) (4 x 4)."""
        return np.diag([self.m, self.m, self.Id, self.Id])

    def G(self) -> np.ndarray:
        """Gyroscopic matrix (4 x 4): Ip couples alpha and beta."""
        G = np.zeros((4, 4))
        G[2, 3] = self.Ip
        G[3, 2] = -self.Ip
        return G
