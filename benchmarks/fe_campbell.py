#!/usr/bin/env python
"""Finite-element Campbell diagram benchmark: a 50-element rotor at 200 speeds, rotorrub beside ROSS.

    python benchmarks/fe_campbell.py                                   # rotorrub; ROSS too when importable
    python benchmarks/fe_campbell.py --ross-python /tmp/ross-venv/bin/python   # ROSS from its own venv, same run

The rotor: a 1.5 m stepped hollow steel shaft in 50 Timoshenko elements (51
nodes, 204 lateral degrees of freedom, a dense 408 x 408 state matrix),
three disks, two anisotropic cross-coupled damped bearings; 200 speeds
from 0 to 2000 rad/s. Timed (wall and process time):

1. ``rotorrub.rotor.fe.campbell``: every mode at every speed (dense
   ``numpy.linalg.eig``), whirl of each mode, log decrements, the stability
   threshold and the critical speeds refined by Brent's method.
Both with one BLAS thread by default (``--threads N``).

2. ROSS 2.x ``Rotor.run_campbell`` on the same rotor (built with ROSS from
   the same numbers; 6 lateral DOF per node: 306 DOF): its default, the
   first 6 frequencies per speed by ARPACK with MAC mode tracking. ROSS is
   never a dependency of rotorrub: it is imported where the running Python
   has it, or run in a subprocess with ``--ross-python``; otherwise that
   half is skipped and said so. The ratio ROSS / rotorrub is printed.
"""

from __future__ import annotations

import os

# One BLAS thread for both halves (set before numpy loads): a dense 408 x 408 eigenproblem gains nothing from threads,
# and on a shared machine oversubscribed threads make it 5-10 times slower. --threads N to change it.
if "--threads" in os.sys.argv:
    _n = os.sys.argv[os.sys.argv.index("--threads") + 1]
else:
    _n = os.environ.get("OPENBLAS_NUM_THREADS", "1")
for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_v] = _n

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

N_EL, SPEEDS = 50, (0.0, 2000.0, 200)


def layout() -> dict:
    """The rotor as plain numbers (both halves build it from these)."""
    L = 1.5 / N_EL
    els = []
    for i in range(N_EL):
        od = 0.06 if 10 <= i < 40 else 0.05
        idd = 0.01 if i < 25 else 0.015
        els.append({"n": i, "L": L, "idl": idd, "odl": od, "idr": idd, "odr": od})
    return {"material": {"rho": 7810.0, "E": 211e9, "G": 81.2e9}, "elements": els,
            "disks": [{"n": 10, "m": 15.0, "Id": 0.08, "Ip": 0.15}, {"n": 25, "m": 30.0, "Id": 0.2, "Ip": 0.38},
                      {"n": 40, "m": 15.0, "Id": 0.08, "Ip": 0.15}],
            "bearings": [{"n": 0, "kxx": 2e7, "kyy": 1.5e7, "kxy": 1e6, "kyx": -1e6, "cxx": 2e3, "cyy": 2.5e3, "cxy": 50.0, "cyx": -50.0},
                         {"n": N_EL, "kxx": 2e7, "kyy": 1.5e7, "kxy": 1e6, "kyx": -1e6, "cxx": 2e3, "cyy": 2.5e3, "cxy": 50.0, "cyx": -50.0}]}


def speeds():
    import numpy as np

    return np.linspace(*SPEEDS)


def run_rotorrub() -> dict:
    from rotorrub.rotor.fe import Bearing, Disk, Material, ShaftElement, build_rotor, campbell

    d = layout()
    mat = Material("steel", **d["material"])
    rotor = build_rotor([ShaftElement(e["n"], e["L"], e["idl"], e["odl"], e["idr"], e["odr"], mat) for e in d["elements"]],
                        [Disk(**k) for k in d["disks"]],
                        [Bearing(b["n"], {k: (v,) for k, v in b.items() if k != "n"}) for b in d["bearings"]], source="benchmark")
    campbell(rotor, speeds()[:3])  # warm-up (imports, BLAS threads)
    w0, c0 = time.perf_counter(), time.process_time()
    r = campbell(rotor, speeds())
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    first = [m.frequency for m in r.points[-1].modes if m.whirl is not None][:6]
    return {"wall": wall, "cpu": cpu, "dof": int(len(rotor.reduction().kept)), "critical_speeds": r.critical_speeds[:6],
            "threshold": None if r.threshold is None else r.threshold.speed, "first_at_top": first}


def run_ross() -> dict:
    import warnings

    import ross as rs

    warnings.simplefilter("ignore")
    d = layout()
    m = d["material"]
    steel = rs.Material(name="Steel", rho=m["rho"], E=m["E"], G_s=m["G"])
    rotor = rs.Rotor([rs.ShaftElement(L=e["L"], idl=e["idl"], odl=e["odl"], idr=e["idr"], odr=e["odr"], material=steel) for e in d["elements"]],
                     [rs.DiskElement(**k) for k in d["disks"]], [rs.BearingElement(**b) for b in d["bearings"]])
    rotor.run_campbell(speeds()[:3])
    w0, c0 = time.perf_counter(), time.process_time()
    camp = rotor.run_campbell(speeds())
    wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    top = [float(v) for v in camp.wd[-1]]
    return {"wall": wall, "cpu": cpu, "dof": int(rotor.ndof), "first_at_top": top, "version": rs.__version__}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ross-python", help="a Python interpreter with ROSS installed (run in a subprocess)")
    ap.add_argument("--ross-only", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--threads", default=os.environ["OPENBLAS_NUM_THREADS"], help="BLAS threads for both halves (default 1)")
    args = ap.parse_args()
    if args.ross_only:
        print(json.dumps(run_ross()))
        return
    print(f"fe_campbell: {N_EL} elements, {SPEEDS[2]} speeds {SPEEDS[0]:g}-{SPEEDS[1]:g} rad/s; {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} CPUs, Python {platform.python_version()}, {os.environ['OPENBLAS_NUM_THREADS']} BLAS thread(s)")
    ours = run_rotorrub()
    print(f"rotorrub campbell: {ours['wall']:.2f} s wall, {ours['cpu']:.2f} s CPU ({ours['dof']} DOF, every mode, whirl, log dec, "
          f"threshold {ours['threshold']}, critical speeds {', '.join(f'{v:.1f}' for v in ours['critical_speeds'])} rad/s)")
    ross = None
    try:
        import ross  # noqa: F401
    except ImportError:
        if args.ross_python:
            here = os.path.dirname(os.path.abspath(__file__))
            out = subprocess.run([args.ross_python, os.path.join(here, "fe_campbell.py"), "--ross-only", "--threads", args.threads],
                                 capture_output=True, text=True)
            if out.returncode == 0:
                ross = json.loads(out.stdout.strip().splitlines()[-1])
            else:
                print(f"ROSS half failed in {args.ross_python}: {out.stderr.strip().splitlines()[-1] if out.stderr.strip() else out.returncode}")
        else:
            print("ROSS not importable here: its half is skipped (give --ross-python PATH to run it from ROSS's own venv)")
    else:
        ross = run_ross()
    if ross is not None:
        print(f"ROSS {ross['version']} run_campbell: {ross['wall']:.2f} s wall, {ross['cpu']:.2f} s CPU ({ross['dof']} DOF, 6 frequencies "
              "per speed, ARPACK + MAC tracking)")
        print(f"ratio ROSS / rotorrub: {ross['wall'] / ours['wall']:.2f} (wall), {ross['cpu'] / ours['cpu']:.2f} (CPU)")
        print("  first frequencies at 2000 rad/s, rotorrub: " + ", ".join(f"{v:.3f}" for v in ours["first_at_top"]))
        print("  first frequencies at 2000 rad/s, ROSS:     " + ", ".join(f"{v:.3f}" for v in ross["first_at_top"]))


if __name__ == "__main__":
    sys.exit(main())
