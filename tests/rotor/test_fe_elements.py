"""Finite-element rotor: element matrices and the closed-form Timoshenko beam.

References: the pinned-pinned (simply supported) uniform Timoshenko beam in
closed form (rotary inertia and shear deformation, Cowper's coefficient),
solved for each mode number from the 2 x 2 determinant of the Timoshenko
equations with ``w = W sin(k z)``, ``psi = Psi cos(k z)``, ``k = n pi / L``:

    (kGA k^2 - rho A w^2)(E I k^2 + kGA - rho I w^2) = (kGA k)^2

and the Euler-Bernoulli element without shear (Friswell et al. 2010, eq. 5.52).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorrub.rotor.fe import Bearing, Disk, Material, ShaftElement, build_rotor, modes
from rotorrub.rotor.fe.elements import ShaftElement as SE

STEEL = Material("steel", 7810.0, 211e9, 81.2e9)
L, D = 1.0, 0.04  # a slender shaft, 1 m by 40 mm


def closed_form(n: int) -> float:
    """The n-th natural frequency [rad/s] of the pinned-pinned Timoshenko beam (module docs)."""
    nu = STEEL.poisson
    kappa = 6 * (1 + nu) / (7 + 6 * nu)  # Cowper (1966), solid circle
    area, inertia = math.pi * D**2 / 4, math.pi * D**4 / 64
    k = n * math.pi / L
    kga = kappa * STEEL.G * area
    a = STEEL.rho * area * STEEL.rho * inertia
    b = -(STEEL.rho * area * (STEEL.E * inertia * k**2 + kga) + STEEL.rho * inertia * kga * k**2)
    c = kga * k**2 * STEEL.E * inertia * k**2
    return math.sqrt((-b - math.sqrt(b * b - 4 * a * c)) / (2 * a))


def pinned_shaft(n_el: int, **flags):
    els = [ShaftElement(i, L / n_el, 0.0, D, 0.0, D, STEEL, gyroscopic=False, **flags) for i in range(n_el)]
    return build_rotor(els, (), (Bearing(0, {}, rigid=True), Bearing(n_el, {}, rigid=True)), source="pinned")


def frequencies(rotor, count: int) -> list[float]:
    f = sorted(m.frequency for m in modes(rotor, 0.0) if m.whirl is not None)
    return f[0:2 * count:2]  # each frequency twice (x and y planes)


def test_pinned_pinned_timoshenko_converges_to_the_closed_form():
    """Observed order about 4 while the elements are long against the diameter (shear parameter phi < 1), tending to 2
    as phi = 12 E I / (kappa G A Le^2) grows past 1 on fine meshes (Nelson's interpolation then degenerates towards a
    linear shear element): 2 elements 4e-3, 8 elements 3.5e-5, 64 elements 2.9e-7 (mode 1)."""
    exact = [closed_form(n) for n in (1, 2, 3)]
    meshes = (2, 4, 8, 16, 32, 64)
    errors = np.array([[f / e - 1 for f, e in zip(frequencies(pinned_shaft(m), 3), exact, strict=True)] for m in meshes])
    orders = np.log2(errors[:-1] / errors[1:])
    print("relative errors (rows: 2..64 elements; columns: modes 1-3):\n", errors, "\nobserved orders:\n", orders)
    assert np.all(errors > 0)  # a Rayleigh-Ritz bound: consistent mass, conforming element
    assert np.all(errors[-1] < 3e-5) and errors[-1, 0] < 5e-7, errors
    assert np.all(orders[1] > 3.0) and np.all(orders[-1] > 1.95), orders


def test_shear_and_rotary_inertia_lower_the_frequencies():
    full = frequencies(pinned_shaft(32), 3)
    bare = frequencies(pinned_shaft(32, shear_effects=False, rotary_inertia=False), 3)
    EI, rhoA = STEEL.E * math.pi * D**4 / 64, STEEL.rho * math.pi * D**2 / 4
    euler = [(n * math.pi / L) ** 2 * math.sqrt(EI / rhoA) for n in (1, 2, 3)]
    assert np.allclose(bare, euler, rtol=1e-5)
    assert all(f < e for f, e in zip(full, bare, strict=True))


def test_element_matrices_symmetric_and_euler_bernoulli_limit():
    e = SE(0, 0.3, 0.01, 0.06, 0.02, 0.04, STEEL)
    for m in (e.M(), e.K()):
        assert np.allclose(m, m.T, rtol=0, atol=1e-12 * np.max(np.abs(m)))
        assert np.all(np.linalg.eigvalsh(e.M()) > 0)
    G = e.G()
    assert np.allclose(G, -G.T)
    u = SE(0, 0.3, 0.0, 0.05, 0.0, 0.05, STEEL, shear_effects=False)
    EI, Le = STEEL.E * math.pi * 0.05**4 / 64, 0.3
    plane = EI / Le**3 * np.array([[12, 6 * Le, -12, 6 * Le], [6 * Le, 4 * Le**2, -6 * Le, 2 * Le**2],
                                   [-12, -6 * Le, 12, -6 * Le], [6 * Le, 2 * Le**2, -6 * Le, 4 * Le**2]])
    assert np.allclose(u.K()[np.ix_([0, 3, 4, 7], [0, 3, 4, 7])], plane, rtol=1e-12)
    assert u.mass == pytest.approx(STEEL.rho * math.pi * 0.05**2 / 4 * 0.3, rel=1e-12)
    assert u.M()[0, 0] + u.M()[0, 4] == pytest.approx(u.mass / 2, rel=1e-2)  # a rigid translation carries half the mass per node


def test_rigid_body_mass_and_gyroscopic_disk():
    els = [ShaftElement(i, 0.25, 0.01, 0.06, 0.01, 0.05 + 0.01 * (i % 2), STEEL) for i in range(4)]
    rotor = build_rotor(els, (Disk(2, 10.0, 0.1, 0.2),), (), source="free")
    M, _, G, _ = rotor.matrices(0.0)
    ux = np.zeros(rotor.n_dof)
    ux[0::4] = 1.0
    assert ux @ M @ ux == pytest.approx(rotor.mass, rel=1e-12)
    assert G[4 * 2 + 2, 4 * 2 + 3] >= 0.2
