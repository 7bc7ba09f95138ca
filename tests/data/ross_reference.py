"""Reference rotors built in ROSS, saved with ``Rotor.save``, and ROSS's own results on them.

Run with a Python that has ROSS (ross-rotordynamics 2.3.0; never a
dependency of rotorrub), from the repository root:

    python3 -m venv /tmp/ross-venv && /tmp/ross-venv/bin/pip install ross-rotordynamics "plotly<6"
    /tmp/ross-venv/bin/python tests/data/ross_reference.py

For each rotor it writes tests/data/ross/NAME.toml (ROSS's file, read by
tests/rotor/test_fe_ross.py with rotorrub alone) and NAME.json: at each
speed, ROSS's lateral modes (``run_modal(speed, sparse=False)``: damped
natural frequency wd [rad/s], log decrement, whirl direction, the
eigenvalue [1/s]), the bearings' coefficients at that speed, and the
unbalance response (``run_unbalance_response``: complex x and y [m] of
every node). Rotors:

- ``two_disk``: a uniform solid shaft, two disks, two anisotropic
  cross-coupled damped bearings (constant coefficients).
- ``tapered_overhung``: tapered hollow elements, an overhung disk at the
  right end, proportional damping on some elements, a bearing whose
  coefficients are tabulated against speed and a cross-coupled one.
- ``seal_midspan``: a hollow shaft on stiff bearings with a cross-coupled
  damped seal-like element at mid-span (destabilising: log decrements turn negative).
- ``seal_element``: a ROSS ``SealElement`` (with its ``seal_leakage``) at mid-span.
"""

import json
from pathlib import Path

import numpy as np
import ross as rs

HERE = Path(__file__).resolve().parent / "ross"
SPEEDS = [50.0, 300.0, 800.0, 1500.0]
N_MODES = 10


def two_disk() -> tuple:
    steel = rs.Material(name="Steel", rho=7810, E=211e9, G_s=81.2e9)
    shaft = [rs.ShaftElement(L=0.25, idl=0.0, odl=0.05, material=steel) for _ in range(6)]
    disks = [rs.DiskElement.from_geometry(n=2, material=steel, width=0.07, i_d=0.05, o_d=0.28),
             rs.DiskElement.from_geometry(n=4, material=steel, width=0.07, i_d=0.05, o_d=0.35)]
    bearings = [rs.BearingElement(n=0, kxx=1e6, kyy=8e5, kxy=2e5, kyx=-1.5e5, cxx=500, cyy=700, cxy=50, cyx=-30),
                rs.BearingElement(n=6, kxx=1.2e6, kyy=9e5, kxy=1e5, kyx=-1e5, cxx=400, cyy=600, cxy=20, cyx=-20)]
    return rs.Rotor(shaft, disks, bearings), [(2, 2e-4, 0.0), (4, 1e-4, np.pi / 3)]


def tapered_overhung() -> tuple:
    steel = rs.Material(name="Steel", rho=7810, E=211e9, G_s=81.2e9)
    alloy = rs.Material(name="Alloy", rho=7850, E=205e9, Poisson=0.29)
    shaft = [
        rs.ShaftElement(L=0.2, idl=0.01, odl=0.06, idr=0.012, odr=0.07, material=steel),
        rs.ShaftElement(L=0.2, idl=0.012, odl=0.07, idr=0.012, odr=0.07, material=steel, alpha=2.0, beta=1e-5),
        rs.ShaftElement(L=0.25, idl=0.012, odl=0.07, material=alloy),
        rs.ShaftElement(L=0.25, idl=0.012, odl=0.07, idr=0.02, odr=0.06, material=alloy),
        rs.ShaftElement(L=0.15, idl=0.02, odl=0.06, idr=0.02, odr=0.05, material=steel),
        rs.ShaftElement(L=0.15, idl=0.0, odl=0.05, idr=0.0, odr=0.04, material=steel),
    ]
    disks = [rs.DiskElement(n=6, m=25.0, Id=0.15, Ip=0.28), rs.DiskElement(n=2, m=8.0, Id=0.03, Ip=0.05)]
    freq = [0.0, 400.0, 800.0, 1200.0, 1600.0]
    bearings = [
        rs.BearingElement(n=0, kxx=[1.0e7, 1.2e7, 1.5e7, 1.7e7, 1.8e7], kyy=[0.8e7, 1.0e7, 1.3e7, 1.4e7, 1.6e7],
                          kxy=[1e6, 2e6, 3e6, 3.5e6, 4e6], kyx=[-1e6, -2e6, -2.5e6, -3e6, -3.5e6],
                          cxx=[2e3, 2.5e3, 3e3, 3.2e3, 3.3e3], cyy=[2.5e3, 2.8e3, 3.1e3, 3.5e3, 3.6e3],
                          cxy=[100, 120, 150, 160, 170], cyx=[-80, -100, -120, -130, -150], frequency=freq),
        rs.BearingElement(n=4, kxx=2e7, kyy=1.5e7, kxy=3e6, kyx=-2e6, cxx=3e3, cyy=2e3, cxy=200, cyx=-100),
    ]
    return rs.Rotor(shaft, disks, bearings), [(6, 5e-4, 0.5), (2, 1e-4, -1.0)]


def seal_midspan() -> tuple:
    steel = rs.Material(name="Steel", rho=7810, E=211e9, G_s=81.2e9)
    shaft = [rs.ShaftElement(L=0.2, idl=0.02, odl=0.06, material=steel) for _ in range(8)]
    disks = [rs.DiskElement(n=4, m=30.0, Id=0.2, Ip=0.35)]
    bearings = [rs.BearingElement(n=0, kxx=5e7, cxx=800), rs.BearingElement(n=8, kxx=5e7, cxx=800),
                rs.BearingElement(n=4, kxx=1e5, kyy=1e5, kxy=4e6, kyx=-4e6, cxx=300, cyy=300, cxy=0, cyx=0)]
    return rs.Rotor(shaft, disks, bearings), [(4, 3e-4, 0.0)]


def seal_element() -> tuple:
    steel = rs.Material(name="Steel", rho=7810, E=211e9, G_s=81.2e9)
    shaft = [rs.ShaftElement(L=0.25, idl=0.0, odl=0.05, material=steel) for _ in range(4)]
    bearings = [rs.BearingElement(n=0, kxx=1e6, cxx=100), rs.BearingElement(n=4, kxx=1e6, cxx=100),
                rs.SealElement(n=2, kxx=1e5, kxy=2e5, kyx=-2e5, cxx=50, seal_leakage=0.1)]
    return rs.Rotor(shaft, [rs.DiskElement(n=2, m=10, Id=0.05, Ip=0.1)], bearings), [(2, 1e-4, 0.0)]


def record(name: str, rotor, unbalances) -> None:
    path = HERE / f"{name}.toml"
    if path.exists():
        path.unlink()
    rotor.save(str(path))
    out = {"rotor": name, "ross_version": rs.__version__, "speeds": SPEEDS, "modes": [], "bearings": [],
           "unbalance": [{"node": n, "magnitude": m, "phase": p} for n, m, p in unbalances]}
    for w in SPEEDS:
        modal = rotor.run_modal(w, num_modes=2 * rotor.ndof, sparse=False)
        whirl = modal.whirl_direction()
        rows = []
        for i in range(len(modal.wd)):
            if modal.shapes[i].mode_type != "Lateral" or modal.wd[i] <= 0:
                continue
            lam = modal.evalues[i]
            rows.append({"wd": float(modal.wd[i]), "log_dec": float(modal.log_dec[i]), "whirl": str(whirl[i]).lower(),
                         "eigenvalue": [float(lam.real), float(lam.imag)]})
            if len(rows) == N_MODES:
                break
        out["modes"].append(rows)
        out["bearings"].append([{"node": int(b.n), **{k: float(v) for k, v in zip(
            ("kxx", "kxy", "kyx", "kyy"), np.asarray(b.K(w))[:2, :2].ravel(), strict=True)}, **{k: float(v) for k, v in zip(
            ("cxx", "cxy", "cyx", "cyy"), np.asarray(b.C(w))[:2, :2].ravel(), strict=True)}} for b in rotor.bearing_elements])
    resp = rotor.run_unbalance_response(node=[u[0] for u in unbalances], unbalance_magnitude=[u[1] for u in unbalances],
                                        unbalance_phase=[u[2] for u in unbalances], frequency=np.array(SPEEDS))
    fr = resp.forced_resp
    out["response"] = [{"node": int(n), "x": [[float(v.real), float(v.imag)] for v in fr[6 * n]],
                        "y": [[float(v.real), float(v.imag)] for v in fr[6 * n + 1]]} for n in rotor.nodes]
    (HERE / f"{name}.json").write_text(json.dumps(out, indent=1) + "\n")
    print(f"{name}: {rotor.ndof} DOF, written {path.name} and {name}.json")


def main() -> None:
    HERE.mkdir(exist_ok=True)
    for name, build in (("two_disk", two_disk), ("tapered_overhung", tapered_overhung), ("seal_midspan", seal_midspan),
                        ("seal_element", seal_element)):
        rotor, unbalances = build()
        record(name, rotor, unbalances)


if __name__ == "__main__":
    main()
