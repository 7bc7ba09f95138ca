#!/usr/bin/env python
"""Rubbing finite-element rotor benchmark: cost per revolution against the Jeffcott rotor, and against ROSS.

    python benchmarks/fe_rub.py                                          # rotorrub; ROSS too when importable
    python benchmarks/fe_rub.py --ross-python /tmp/ross-venv/bin/python  # ROSS from its own venv, same run

1. rotorrub ``simulate`` of the 7-node rubbing rotor (preset ``fe-two-disk-rub``: 6 Timoshenko elements,
   two disks, two cross-coupled damped bearings, a rub at node 3 through 10 micrometres; Craig-Bampton
   reduction, default cut-off) at 105 rad/s, where it rubs all the time, against the paper's Jeffcott
   rotor (``paper-rigid``) at 361 rad/s, where it rubs 85 % of the time. Both with the default solver
   (``auto``), after a warm-up run that compiles the kernels; the printed cost is wall seconds per
   revolution and the ratio FE / Jeffcott (the issue's target: within 10x).

2. ROSS 2.x ``Rotor.run_rubbing`` on the same rotor read from the same file (ROSS's own file
   tests/data/ross/two_disk.toml; rotorrub reads it too, so both halves integrate one rotor, with the same
   rub at node 3 and the same unbalances): its fixed-step integration of the full model over the same
   number of revolutions, ``dt`` = 1/1000 revolution, ROSS's pseudo-modal reduction to 12 modes. ROSS is never a dependency of rotorrub: it is imported
   where the running Python has it, or run in a subprocess with ``--ross-python``; otherwise that half is
   skipped and said so. The ratio ROSS / rotorrub per revolution is printed. The two integrate different
   things to different accuracies (rotorrub: adaptive steps with the contact events located, the reduced
   model; ROSS: the step given, the full model), so the ratio is a cost, not a like-for-like accuracy match.
"""

from __future__ import annotations

import os

# One BLAS thread (set before numpy loads): the matrices are small, and oversubscribed threads on a shared
# machine only slow both halves down.
for _v in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

HERE = Path(__file__).resolve().parent
ROSS_FILE = HERE.parent / "tests" / "data" / "ross" / "two_disk.toml"
SPEED = 105.0  # rad/s: the 7-node rotor rubs through its first critical speeds
JEFFCOTT_SPEED = 361.0  # rad/s: the paper's rotor rubs
RUB = {"node": 3, "clearance": 1.0e-5, "stiffness": 1.0e7, "friction": 0.1}
ROSS_STEPS = 1000  # fixed steps per revolution of ROSS's Newmark integration
UNBALANCES = [{"node": 2, "magnitude": 2.0e-4, "phase": 0.0}, {"node": 4, "magnitude": 1.0e-4, "phase": 60.0}]  # kg m, deg


def _machine_text(rotor: Path) -> str:
    """The machine file of the ROSS rotor with the rub and unbalances above, gravity left out (as fe-two-disk-rub)."""
    lines = [f'rotor = "{rotor}"', "gravity = 0.0", "", "[[rub]]"] + [f"{k} = {v!r}" for k, v in RUB.items()]
    for u in UNBALANCES:
        lines += ["", "[[unbalance]]"] + [f"{k} = {v!r}" for k, v in u.items()]
    return "\n".join(lines) + "\n"


def _timed_simulate(model, speed: float, transient: int, periods: int) -> dict:
    from rotorrub.rotor.simulation import simulate

    simulate(model, speed, transient=2, periods=2)  # compile / warm up outside the timing
    t0, c0 = time.perf_counter(), time.process_time()
    r = simulate(model, speed, transient=transient, periods=periods)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    revs = transient + periods
    return {"wall": wall, "cpu": cpu, "revolutions": revs, "per_rev": wall / revs, "states": len(r.state_names),
            "status": r.status, "rub_fraction": r.rub_fraction, "max_relative_radius": r.max_relative_radius}


def run_rotorrub(revolutions: int) -> tuple[dict, dict, dict]:
    """The FE preset, the Jeffcott rotor and the ROSS file's machine, each over ``revolutions`` revolutions."""
    import rotorrub
    from rotorrub.rotor.fe.files import load_machine

    fe = _timed_simulate(load_machine("fe-two-disk-rub"), SPEED, revolutions // 2, revolutions - revolutions // 2)
    jeff = _timed_simulate(rotorrub.load_params("paper-rigid"), JEFFCOTT_SPEED, revolutions // 2, revolutions - revolutions // 2)
    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "machine.toml"
        f.write_text(_machine_text(ROSS_FILE))
        same = _timed_simulate(load_machine(f), SPEED, revolutions // 2, revolutions - revolutions // 2)
    return fe, jeff, same


def run_ross(revolutions: int) -> dict:
    """ROSS's half (in a Python that has ROSS): ``run_rubbing`` on the saved rotor, timed."""
    import numpy as np
    import ross as rs

    rotor = rs.Rotor.load(str(ROSS_FILE))
    period = 2 * np.pi / SPEED
    # 1000 steps a revolution: at 200 ROSS's Newton iterations on the contact do not converge (measured).
    t = np.arange(0.0, revolutions * period, period / ROSS_STEPS)
    kw = dict(n=RUB["node"], distance=RUB["clearance"], contact_stiffness=RUB["stiffness"], contact_damping=0.0,
              friction_coeff=RUB["friction"], torque=False, node=[u["node"] for u in UNBALANCES],
              unbalance_magnitude=[u["magnitude"] for u in UNBALANCES],
              unbalance_phase=[np.radians(u["phase"]) for u in UNBALANCES], speed=SPEED,
              model_reduction={"method": "pseudomodal", "num_modes": 12})  # ROSS's documented example's reduction
    t0, c0 = time.perf_counter(), time.process_time()
    res = rotor.run_rubbing(t=t, **kw)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    yout = np.asarray(res.yout)
    dof = rotor.number_dof
    x, y = yout[:, dof * RUB["node"]], yout[:, dof * RUB["node"] + 1]
    keep = slice(len(t) // 2, None)  # the kept half, as rotorrub's periods
    r = float(np.max(np.hypot(x[keep], y[keep])) / RUB["clearance"])
    return {"version": rs.__version__, "wall": wall, "cpu": cpu, "revolutions": revolutions, "per_rev": wall / revolutions,
            "steps": len(t), "dof": int(rotor.ndof), "max_relative_radius": r}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    ap.add_argument("--revolutions", type=int, default=200, help="revolutions per run (half discarded, half kept)")
    ap.add_argument("--ross-revolutions", type=int, default=10,
                    help="revolutions of ROSS's run (its cost per revolution is about constant; 10 keep it near a minute)")
    ap.add_argument("--ross-python", help="a Python interpreter with ROSS installed (run in a subprocess)")
    ap.add_argument("--ross-only", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.ross_only:  # the subprocess's half: --revolutions carries --ross-revolutions
        print(json.dumps(run_ross(args.revolutions)))
        return 0
    fe, jeff, same = run_rotorrub(args.revolutions)
    for label, r in (("fe-two-disk-rub at 105 rad/s", fe), ("paper-rigid (Jeffcott) at 361 rad/s", jeff),
                     ("ROSS two_disk.toml + rub, rotorrub", same)):
        print(f"rotorrub {label}: {r['per_rev'] * 1e3:.2f} ms/rev wall ({r['cpu'] / r['revolutions'] * 1e3:.2f} ms CPU), "
              f"{r['states']} states, {r['revolutions']} rev, status {r['status']}, rub fraction {r['rub_fraction']:.3f}, "
              f"max r/h {r['max_relative_radius']:.4f}")
    print(f"ratio FE / Jeffcott per revolution: {fe['per_rev'] / jeff['per_rev']:.2f} (wall), "
          f"{fe['cpu'] / jeff['cpu']:.2f} (CPU) (target: within 10)")
    ross = None
    try:
        import ross  # noqa: F401
    except ImportError:
        if args.ross_python:
            # cwd: the benchmarks folder, so that no stray ross.py in the caller's folder shadows the package.
            out = subprocess.run([args.ross_python, str(HERE / "fe_rub.py"), "--ross-only", "--revolutions", str(args.ross_revolutions)],
                                 capture_output=True, text=True, cwd=HERE)
            if out.returncode == 0 and out.stdout.strip():
                ross = json.loads(out.stdout.strip().splitlines()[-1])
            else:
                why = out.stderr.strip().splitlines()[-1] if out.stderr.strip() else f"exit {out.returncode}"
                print(f"ROSS half skipped: it failed in {args.ross_python}: {why}")
        else:
            print("ROSS half skipped: ROSS not importable here (give --ross-python PATH to run it from ROSS's own venv)")
    else:
        ross = run_ross(args.ross_revolutions)
    if ross is not None:
        print(f"ROSS {ross['version']} run_rubbing: {ross['per_rev'] * 1e3:.2f} ms/rev wall ({ross['cpu'] / ross['revolutions'] * 1e3:.2f} ms "
              f"CPU), {ross['dof']} DOF, {ross['steps']} fixed steps, max r/h {ross['max_relative_radius']:.4f}")
        print(f"ratio ROSS / rotorrub per revolution (same rotor file): {ross['per_rev'] / same['per_rev']:.2f} (wall), "
              f"{(ross['cpu'] / ross['revolutions']) / (same['cpu'] / same['revolutions']):.2f} (CPU)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
