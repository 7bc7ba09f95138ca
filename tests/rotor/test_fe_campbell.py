"""The finite-element Campbell diagram's modal reduction against the dense solve.

Contract (rotorrub.rotor.fe.linear.campbell): with the default
``method="reduced"`` every reported eigenvalue lies within REDUCED_TOL = 1e-6
relative of the dense solve's; here checked at every speed of the grid (the
solver itself checks only the grid's ends), with the whirl of every mode, the
log decrements (1e-5 absolute), the critical speeds (1e-6 relative) and the
threshold (0.02 rad/s: both refined to 0.01 rad/s).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rotorrub.rotor.fe import Bearing, Disk, Material, ShaftElement, build_rotor, load_rotor, preset_names
from rotorrub.rotor.fe.linear import (REDUCED_TOL, DenseModes, ReducedModes, campbell, eigenvalue_mismatch, modal_solver,
                                      modes)
from rotorrub.rotor.params import ParameterError

DATA = Path(__file__).resolve().parents[1] / "data" / "ross"
ROSS = [DATA / f"{n}.toml" for n in ("two_disk", "tapered_overhung", "seal_midspan", "seal_element")]
FE_PRESETS = [n for n in preset_names() if n.startswith("fe-")]


def fifty_elements(tabulated: bool = False):
    """A 1.5 m stepped hollow shaft in 50 elements (204 DOF), three disks, two cross-coupled damped bearings
    (benchmarks/fe_campbell.py's rotor); ``tabulated``: the right bearing's stiffness and damping against speed."""
    steel = Material("steel", rho=7810.0, E=211e9, G=81.2e9)
    L = 1.5 / 50
    els = [ShaftElement(i, L, 0.01 if i < 25 else 0.015, 0.06 if 10 <= i < 40 else 0.05,
                        0.01 if i < 25 else 0.015, 0.06 if 10 <= i < 40 else 0.05, steel) for i in range(50)]
    disks = [Disk(10, 15.0, 0.08, 0.15), Disk(25, 30.0, 0.2, 0.38), Disk(40, 15.0, 0.08, 0.15)]
    coef = {"kxx": (2e7,), "kyy": (1.5e7,), "kxy": (1e6,), "kyx": (-1e6,), "cxx": (2e3,), "cyy": (2.5e3,), "cxy": (50.0,), "cyx": (-50.0,)}
    right = Bearing(50, coef)
    if tabulated:
        right = Bearing(50, {**coef, "kxx": (1e7, 2e7, 4e7), "kyy": (0.8e7, 1.5e7, 3e7), "cxx": (4e3, 2e3, 1e3)},
                        frequency=(0.0, 1000.0, 2000.0))
    return build_rotor(els, disks, [Bearing(0, coef), right], source="fifty")


def compare(rotor, speeds, n_modes):
    """Reduced against dense Campbell diagrams: the worst eigenvalue mismatch (relative) over every speed."""
    red = campbell(rotor, speeds, n_modes=n_modes)
    full = campbell(rotor, speeds, n_modes=n_modes, method="full")
    assert red.solver["method"] == "reduced" and full.solver["method"] == "full"
    worst = 0.0
    for a, b in zip(red.points, full.points, strict=True):
        la, lb = np.array([m.lam for m in a.modes]), np.array([m.lam for m in b.modes])
        worst = max(worst, eigenvalue_mismatch(la, lb))
        assert [m.whirl for m in a.modes] == [m.whirl for m in b.modes], a.speed
        for ma, mb in zip(a.modes, b.modes, strict=True):
            if mb.log_decrement is not None:
                assert abs(ma.log_decrement - mb.log_decrement) <= 1e-5
    assert red.critical_speeds == pytest.approx(full.critical_speeds, rel=1e-6)
    assert [c.whirl for c in red.critical] == [c.whirl for c in full.critical]
    assert (red.threshold is None) == (full.threshold is None)
    if full.threshold is not None:
        assert red.threshold.speed == pytest.approx(full.threshold.speed, abs=0.02)
    assert worst <= REDUCED_TOL
    return worst, red.solver


@pytest.mark.parametrize("source", [*FE_PRESETS, *ROSS], ids=lambda s: Path(str(s)).stem)
@pytest.mark.parametrize("n_modes", [12, 4])
def test_reduced_matches_dense_on_presets_and_ross_rotors(source, n_modes):
    worst, solver = compare(load_rotor(source), np.arange(0.0, 2001.0, 50.0), n_modes)
    print(f"{Path(str(source)).stem} n_modes={n_modes}: basis {solver['basis_size']}, worst {worst:.1e}")


@pytest.mark.parametrize("tabulated", [False, True], ids=["constant", "tabulated"])
def test_reduced_matches_dense_on_a_50_element_rotor(tabulated):
    rotor = fifty_elements(tabulated)
    worst, solver = compare(rotor, np.arange(0.0, 2001.0, 100.0), 12)
    assert solver["basis_size"] < len(rotor.reduction().kept) / 3  # a real reduction: 52 of 204 with the default
    print(f"50 elements, {'tabulated' if tabulated else 'constant'} bearing: basis {solver['basis_size']}, worst {worst:.1e}")


def test_the_check_enlarges_the_basis_until_it_holds():
    rotor, speeds = fifty_elements(), np.array([0.0, 2000.0])
    solver = modal_solver(rotor, speeds, 12, tol=1e-9)
    assert solver.checked_error <= 1e-9 and solver.basis_modes > 24
    dense = DenseModes(rotor, 12)
    assert eigenvalue_mismatch(solver.eigenvalues(1000.0), dense.eigenvalues(1000.0)) <= 1e-8


def test_bearings_on_condensed_freedoms_are_projected_per_speed():
    """Flexible bearings at the massless ends of fe-jeffcott's shaft change the static condensation itself."""
    jeff = load_rotor("fe-jeffcott")
    last = jeff.n_nodes - 1
    rotor = jeff.with_bearings((Bearing(0, {"kxx": (2e7,), "kyy": (1e7,)}), Bearing(last, {"kxx": (2e7,), "kyy": (1e7,), "kxy": (3e6,)})))
    solver = ReducedModes(rotor, 2, 4, 500.0)
    assert not solver._local
    for w in (100.0, 900.0, 2000.0):
        assert eigenvalue_mismatch(solver.eigenvalues(w), DenseModes(rotor, 2).eigenvalues(w)) <= 1e-10


def test_modes_by_default_are_every_mode_and_n_modes_the_lowest():
    rotor = load_rotor("fe-two-disk")
    every = modes(rotor, 500.0)
    assert len(every) == len(rotor.reduction().kept)  # one per conjugate pair: n modes of an n-DOF rotor without real ones
    low = modes(rotor, 500.0, 4)
    assert [m.lam for m in low] == [m.lam for m in every[:4]]
    assert len(campbell(rotor, [100.0, 200.0], n_modes=None).points[0].modes) == len(every)


@pytest.mark.parametrize("kwargs, needle", [({"method": "sparse"}, "method: 'sparse'"), ({"n_modes": 0}, "n_modes: must be an integer >= 1"),
                                            ({"n_modes": 2.5}, "n_modes: must be an integer >= 1")])
def test_bad_solver_options_are_refused(kwargs, needle):
    with pytest.raises(ParameterError, match=needle):
        campbell(load_rotor("fe-two-disk"), [100.0, 200.0], **kwargs)
