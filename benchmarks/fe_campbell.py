#!/usr/bin/env python
"""Finite-element Campbell diagram benchmark: a 50-element rotor at 200 speeds, rotorrub beside ROSS.

    python benchmarks/fe_campbell.py                  # rotorrub; ROSS from /tmp/ross-venv when it is there (else skipped)
    python benchmarks/fe_campbell.py --ross-python /path/to/python --no-full

The rotor: a 1.5 m stepped hollow steel shaft in 50 Timoshenko elements (51
nodes, 204 lateral degrees of freedom, a dense 408 x 408 state matrix),
three disks, two anisotropic cross-coupled damped bearings; 200 speeds
from 0 to 2000 rad/s. Timed (process time, best of ``--repeat`` runs; wall
time beside it):

1. ``rotorrub.rotor.fe.campbell`` as ROSS computes it, the lowest 6
   frequencies per speed, and with rotorrub's default, the lowest 12: the
   modal reduction (52 basis vectors, checked against the dense solve at
   the ends of the range), each mode's whirl, log decrement, the stability
   threshold and the critical speeds refined by Brent's method.
2. The baseline in the same run (``--no-full`` skips it): ``method="full"``,
   the dense ``numpy.linalg.eig`` of the whole 408 x 408 state matrix at
   every speed, every mode; and the reduced eigenvalues' largest relative
   difference from it over all 200 speeds.
3. ROSS 2.x ``Rotor.run_campbell`` on the same rotor (built with ROSS from
   the same numbers; 6 DOF per node: 306): its default, 6 frequencies per
   speed, from 16 eigenvalues by ARPACK (``scipy.sparse.linalg.eigs``) with
   their eigenvectors (log decrement, whirl) and MAC mode tracking. ROSS is
   never a dependency of rotorrub: it is imported where the running Python
   has it, or run in a subprocess with ``--ross-python`` (default
   /tmp/ross-venv/bin/python where it exists); otherwise that half is
   skipped and said so. The ratio ROSS / rotorrub (6 frequencies each) is
   printed.

Both with one BLAS thread by default (``--threads N``).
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


def fifty_element_rotor():
    from rotorrub.rotor.fe import Bearing, Disk, Material, ShaftElement, build_rotor

    d = layout()
    mat = Material("steel", **d["material"])
    return build_rotor([ShaftElement(e["n"], e["L"], e["idl"], e["odl"], e["idr"], e["odr"], mat) for e in d["elements"]],
                       [Disk(**k) for k in d["disks"]],
                       [Bearing(b["n"], {k: (v,) for k, v in b.items() if k != "n"}) for b in d["bearings"]], source="benchmark")


def timed(fn, repeat: int) -> tuple[object, float, float]:
    """``fn()``'s result, its best process time [s] and the wall time [s] of that run."""
    best = None
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        cpu, wall = time.process_time() - c0, time.perf_counter() - w0
        if best is None or cpu < best[1]:
            best = (out, cpu, wall)
    return best


def run_rotorrub(n_modes: int | None, method: str, repeat: int) -> dict:
    from rotorrub.rotor.fe import campbell

    rotor = fifty_element_rotor()
    campbell(rotor, speeds()[:3], n_modes=n_modes, method=method)  # warm-up (imports, BLAS threads)
    r, cpu, wall = timed(lambda: campbell(rotor, speeds(), n_modes=n_modes, method=method), repeat)
    first = [m.frequency for m in r.points[-1].modes if m.whirl is not None][:6]
    return {"wall": wall, "cpu": cpu, "dof": int(len(rotor.reduction().kept)), "critical_speeds": r.critical_speeds[:6],
            "threshold": None if r.threshold is None else r.threshold.speed, "first_at_top": first, "result": r}


def worst_difference(reduced, full) -> float:
    """Largest relative eigenvalue difference of the reduced result's modes from the dense one's, over every speed."""
    import numpy as np

    worst = 0.0
    for a, b in zip(reduced.points, full.points, strict=True):
        lb = np.array([m.lam for m in b.modes])
        for m in a.modes:
            worst = max(worst, float(np.min(np.abs(lb - m.lam)) / abs(m.lam)))
    return worst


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
    camp, cpu, wall = timed(lambda: rotor.run_campbell(speeds()), int(os.environ.get("FE_CAMPBELL_REPEAT", "1")))
    top = [float(v) for v in camp.wd[-1]]
    return {"wall": wall, "cpu": cpu, "dof": int(rotor.ndof), "first_at_top": top, "version": rs.__version__}


ROSS_VENV = "/tmp/ross-venv/bin/python"


def ross_half(ross_python: str | None, threads: str, repeat: int) -> dict | None:
    """ROSS's timings: imported here where it is, else in a subprocess of ``ross_python``; None (said why) otherwise."""
    try:
        import ross  # noqa: F401
    except ImportError:
        pass
    else:
        return run_ross()
    if ross_python is None or not os.path.exists(ross_python):
        print(f"ROSS not importable here and no ROSS Python at {ross_python or ROSS_VENV}: its half is skipped "
              "(give --ross-python PATH to run it from ROSS's own venv)")
        return None
    here = os.path.dirname(os.path.abspath(__file__))
    env = {**os.environ, "FE_CAMPBELL_REPEAT": str(repeat)}
    out = subprocess.run([ross_python, os.path.join(here, "fe_campbell.py"), "--ross-only", "--threads", threads],
                         capture_output=True, text=True, env=env)
    if out.returncode != 0:
        print(f"ROSS half failed in {ross_python}: {out.stderr.strip().splitlines()[-1] if out.stderr.strip() else out.returncode}")
        return None
    return json.loads(out.stdout.strip().splitlines()[-1])


def line(label: str, r: dict) -> str:
    return f"{label}: {r['cpu']:.2f} s CPU, {r['wall']:.2f} s wall"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ross-python", default=ROSS_VENV if os.path.exists(ROSS_VENV) else None,
                    help=f"a Python interpreter with ROSS installed, run in a subprocess (default {ROSS_VENV} where it exists)")
    ap.add_argument("--ross-only", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--no-full", action="store_true", help="skip the dense baseline (every mode at every speed, ~30 s)")
    ap.add_argument("--repeat", type=int, default=3, help="runs of each rotorrub timing; the best process time is kept (default 3)")
    ap.add_argument("--threads", default=os.environ["OPENBLAS_NUM_THREADS"], help="BLAS threads for both halves (default 1)")
    args = ap.parse_args()
    if args.ross_only:
        print(json.dumps(run_ross()))
        return
    print(f"fe_campbell: {N_EL} elements, {SPEEDS[2]} speeds {SPEEDS[0]:g}-{SPEEDS[1]:g} rad/s; {platform.processor() or platform.machine()}, "
          f"{os.cpu_count()} CPUs, Python {platform.python_version()}, {os.environ['OPENBLAS_NUM_THREADS']} BLAS thread(s)")
    six = run_rotorrub(6, "reduced", args.repeat)
    twelve = run_rotorrub(12, "reduced", args.repeat)
    sv = twelve["result"].solver
    print(line("rotorrub campbell, 6 modes (as ROSS)", six) + f" ({six['dof']} DOF; basis {six['result'].solver['basis_size']})")
    print(line("rotorrub campbell, 12 modes (default)", twelve) + f" (basis {sv['basis_size']}, checked {sv['checked_error']:.1e}; "
          f"threshold {twelve['threshold']:.2f} rad/s, critical speeds {', '.join(f'{v:.1f}' for v in twelve['critical_speeds'])} rad/s)")
    if not args.no_full:
        full = run_rotorrub(None, "full", 1)
        print(line("rotorrub campbell, method='full' (dense 408 x 408, every mode; the old default)", full)
              + f"; ratio full / reduced-12: {full['cpu'] / twelve['cpu']:.1f} (CPU)")
        print(f"  reduced vs dense over all {SPEEDS[2]} speeds: eigenvalues within {worst_difference(twelve['result'], full['result']):.1e} "
              f"relative (12 modes), {worst_difference(six['result'], full['result']):.1e} (6 modes); "
              f"threshold {twelve['threshold']:.4f} vs {full['threshold']:.4f} rad/s")
    ross = ross_half(args.ross_python, args.threads, 1)
    if ross is not None:
        print(line(f"ROSS {ross['version']} run_campbell, 6 frequencies", ross) + f" ({ross['dof']} DOF, ARPACK + MAC tracking)")
        print(f"ratio ROSS / rotorrub (6 frequencies each): {ross['cpu'] / six['cpu']:.1f} (CPU), {ross['wall'] / six['wall']:.1f} (wall)")
        print("  first frequencies at 2000 rad/s, rotorrub: " + ", ".join(f"{v:.3f}" for v in six["first_at_top"]))
        print("  first frequencies at 2000 rad/s, ROSS:     " + ", ".join(f"{v:.3f}" for v in ross["first_at_top"]))


if __name__ == "__main__":
    sys.exit(main())
