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
   tests/data/ross/two_disk.toml; rotorrub reads it too), the same rub at node 3 (ROSS's ``n``: shaft element 3,
   whose left node is node 3) and the same unbalances (ROSS's force m e w^2 (cos, sin)(w t + phase), phase in
   rad: rotorrub's convention), gravity left out in both. ROSS's Newmark scheme with fixed steps, its pseudo-modal
   reduction to ``ROSS_MODES`` = 24 modes (12, ROSS's documented example, moves the first revolution's radius by
   0.3 %; 24 and 40 agree to 1e-4 h over three revolutions: measured), from rest, over ``--ross-revolutions`` revolutions of which the
   first ``--ross-transient`` are discarded; the same window of rotorrub's run. Each ROSS run at
   ``ROSS_STEPS`` and twice as many steps a revolution: their difference is ROSS's accuracy as measured.
   ROSS's full model (no reduction) does not run: its Newton loop stops with "taking a long time to converge"
   inside a 10-revolution run at tol 1e-3 and a 30-revolution one at its default 1e-6 (why: not looked into); so
   does ``run_rubbing`` as shipped at 2000 steps a revolution within 40 revolutions (measured).

   Two differences in ROSS's ``Rubbing`` make it another model or a poor integration of this one:

   - its "friction" (``compute_rubbing_force``) is not the tangential Coulomb force of docs/model.md section 3:
     ``f |F_normal|`` componentwise with the x sign flipped (``f (-|Fx|, |Fy|)`` while the surface speed is
     positive, always here); at the orbit point (r, 0) it is radial, f k (r - delta) inward. Its normal force is
     rotorrub's (k on the penetration r - delta, radial), so without friction the laws are the same
     (tests/rotor/test_fe_ross.py compares that case);
   - the contact force enters each Newmark step computed from the previous step's state (``add_to_RHS``): a lag
     of one step, first order in dt, which acts at the contact as a negative damping of about k dt (k = 1e7
     N/m: 150 N s/m at 4000 steps a revolution, beside bearings of 400-700 N s/m).

   So three runs of ROSS's integrator, each at dt and dt/2: ``run_rubbing`` as shipped; with
   ``compute_rubbing_force`` replaced by rotorrub's law (``Fx = -k (1 - delta/r)(x - f y)``,
   ``Fy = -k (1 - delta/r)(f x + y)``) at ROSS's state; and with that law at the state extrapolated one step,
   ``y + dt ydot``, which removes the lag's first-order error. Everything else (matrices, reduction,
   unbalance, Newmark) is ROSS's.

   ROSS is never a dependency of rotorrub: it is imported where the running Python has it, or run in a
   subprocess with ``--ross-python``; otherwise that half is skipped and said so. The ratio ROSS / rotorrub per
   revolution (ROSS's stock run at ``ROSS_STEPS``, or the first that ran; rotorrub's 200-revolution run) is printed as a cost.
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
ROSS_STEPS = 4000  # fixed steps per revolution of ROSS's Newmark integration (and twice as many)
ROSS_MODES = 24  # ROSS's pseudo-modal reduction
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


def _tangential_rub(lead: float):
    """rotorrub's contact law (docs/model.md section 3) in ROSS's ``Rubbing.compute_rubbing_force`` signature,
    evaluated at ``y + lead * ydot`` (``lead`` = 0: at ROSS's state, the previous step's; ``lead`` = dt: at the
    position extrapolated to the step being solved, which removes the lag's first-order error)."""
    import numpy as np

    def force(self, y, ydot, ang_speed):
        F = np.zeros_like(y)
        x_, y_ = y[0] + lead * ydot[0], y[1] + lead * ydot[1]
        r = float(np.hypot(x_, y_))
        if r >= self.delta:
            p = self.contact_stiffness * (r - self.delta) / r
            F[0] = -p * (x_ - self.friction_coeff * y_)
            F[1] = -p * (self.friction_coeff * x_ + y_)
        return F

    return force


def _ross_run(rotor, law: str, steps: int, revolutions: int, transient: int) -> dict:
    """One ROSS ``run_rubbing``, ``steps`` a revolution: ROSS's own rub law (``ross``), rotorrub's at ROSS's
    state (``rotorrub``) or rotorrub's at the extrapolated state (``rotorrub-lead``)."""
    import numpy as np
    from ross.faults.rubbing import Rubbing

    period = 2 * np.pi / SPEED
    own = Rubbing.compute_rubbing_force
    if law != "ross":
        Rubbing.compute_rubbing_force = _tangential_rub(period / steps if law == "rotorrub-lead" else 0.0)
    t = np.arange(revolutions * steps + 1) * (period / steps)  # t[k * steps] = k revolutions exactly
    kw = dict(n=RUB["node"], distance=RUB["clearance"], contact_stiffness=RUB["stiffness"], contact_damping=0.0,
              friction_coeff=RUB["friction"], torque=False, node=[u["node"] for u in UNBALANCES],
              unbalance_magnitude=[u["magnitude"] for u in UNBALANCES],
              unbalance_phase=[np.radians(u["phase"]) for u in UNBALANCES], speed=SPEED,
              model_reduction={"method": "pseudomodal", "num_modes": ROSS_MODES})
    t0, c0 = time.perf_counter(), time.process_time()
    out = {"law": law, "steps": steps, "revolutions": revolutions}
    try:
        res = rotor.run_rubbing(t=t, **kw)
    except Warning as e:  # ROSS's Newton loop: "taking a long time to converge"
        return out | {"error": str(e)}
    finally:
        Rubbing.compute_rubbing_force = own
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    yout = np.asarray(res.yout)
    dof = rotor.number_dof
    x, y = yout[:, dof * RUB["node"]] / RUB["clearance"], yout[:, dof * RUB["node"] + 1] / RUB["clearance"]
    window = slice(transient * steps, None)  # t from transient revolutions on, as rotorrub's kept window
    return out | {"wall": wall, "cpu": cpu, "per_rev": wall / revolutions,
                  "max_relative_radius": float(np.max(np.hypot(x[window], y[window]))),
                  "poincare": [[float(x[k * steps]), float(y[k * steps])] for k in range(transient + 1, revolutions + 1)]}


LAWS = {"ross": "ROSS's own rub law (run_rubbing as shipped)",
        "rotorrub": "rotorrub's rub law at ROSS's state (the previous step's)",
        "rotorrub-lead": "rotorrub's rub law at the state extrapolated one step (y + dt ydot)"}


def run_ross(revolutions: int, transient: int) -> dict:
    """ROSS's half (in a Python that has ROSS): ``run_rubbing`` with each of LAWS, at dt and dt/2."""
    import ross as rs

    rotor = rs.Rotor.load(str(ROSS_FILE))
    runs = [_ross_run(rotor, law, s, revolutions, transient) for law in LAWS for s in (ROSS_STEPS, 2 * ROSS_STEPS)]
    return {"version": rs.__version__, "dof": int(rotor.ndof), "runs": runs}


def rotorrub_window(transient: int, periods: int) -> dict:
    """rotorrub on the ROSS file's machine over ROSS's window: once-per-revolution samples of node 3 and the max radius."""
    from rotorrub.rotor.fe.files import load_machine
    from rotorrub.rotor.simulation import simulate

    with tempfile.TemporaryDirectory() as d:
        f = Path(d) / "machine.toml"
        f.write_text(_machine_text(ROSS_FILE))
        r = simulate(load_machine(f), SPEED, transient=transient, periods=periods)
    ix, iy = r.state_names.index(f"x{RUB['node']}"), r.state_names.index(f"y{RUB['node']}")
    return {"max_relative_radius": r.max_relative_radius, "poincare": [[float(p[ix]), float(p[iy])] for p in r.poincare]}


def _report_agreement(ross: dict, rr: dict, transient: int) -> None:
    import numpy as np

    P = np.asarray(rr["poincare"])
    print(f"rotorrub, revolutions {transient + 1}-{transient + len(P)}: max r/h {rr['max_relative_radius']:.5f}; "
          f"node {RUB['node']} once a revolution (x/h, y/h) first {P[0].round(4).tolist()} last {P[-1].round(4).tolist()}")
    for law, what in LAWS.items():
        a, b = (r for r in ross["runs"] if r["law"] == law)
        for r in (a, b):
            if "error" in r:
                print(f"ROSS {ross['version']}, {what}, {r['steps']} steps/rev: failed ({r['error']})")
            else:
                Q = np.asarray(r["poincare"])
                print(f"ROSS {ross['version']}, {what}, {r['steps']} steps/rev: max r/h {r['max_relative_radius']:.5f}; "
                      f"once a revolution first {Q[0].round(4).tolist()} last {Q[-1].round(4).tolist()}; "
                      f"max |sample - rotorrub's| {np.max(np.abs(Q - P)):.1e} h")
        if "error" not in a and "error" not in b:
            Pa, Pb = np.asarray(a["poincare"]), np.asarray(b["poincare"])
            print(f"  ROSS's accuracy (dt vs dt/2): max r/h differs by {abs(b['max_relative_radius'] - a['max_relative_radius']):.1e}, "
                  f"samples by {np.max(np.abs(Pb - Pa)):.1e} h at most; ROSS (dt/2) - rotorrub: max r/h "
                  f"{b['max_relative_radius'] - rr['max_relative_radius']:+.1e}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    ap.add_argument("--revolutions", type=int, default=200, help="revolutions per run (half discarded, half kept)")
    ap.add_argument("--ross-revolutions", type=int, default=40,
                    help="revolutions of each ROSS run (six runs; about 0.3-1 s a revolution each)")
    ap.add_argument("--ross-transient", type=int, default=30,
                    help="revolutions discarded before ROSS's and rotorrub's compared window (rotorrub settles by 30)")
    ap.add_argument("--ross-python", help="a Python interpreter with ROSS installed (run in a subprocess)")
    ap.add_argument("--ross-only", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.ross_only:
        print(json.dumps(run_ross(args.ross_revolutions, args.ross_transient)))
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
            out = subprocess.run([args.ross_python, str(HERE / "fe_rub.py"), "--ross-only", "--ross-revolutions",
                                  str(args.ross_revolutions), "--ross-transient", str(args.ross_transient)],
                                 capture_output=True, text=True, cwd=HERE)
            if out.returncode == 0 and out.stdout.strip():
                ross = json.loads(out.stdout.strip().splitlines()[-1])
            else:
                why = out.stderr.strip().splitlines()[-1] if out.stderr.strip() else f"exit {out.returncode}"
                print(f"ROSS half skipped: it failed in {args.ross_python}: {why}")
        else:
            print("ROSS half skipped: ROSS not importable here (give --ross-python PATH to run it from ROSS's own venv)")
    else:
        ross = run_ross(args.ross_revolutions, args.ross_transient)
    if ross is not None:
        stock = next(r for r in ross["runs"] if "error" not in r)
        print(f"ROSS {ross['version']} run_rubbing: {stock['per_rev'] * 1e3:.2f} ms/rev wall ({stock['cpu'] / stock['revolutions'] * 1e3:.2f} "
              f"ms CPU), {ross['dof']} DOF reduced to {ROSS_MODES} pseudo-modes, {stock['steps']} fixed steps/rev ({LAWS[stock['law']]})")
        print(f"ratio ROSS / rotorrub per revolution (same rotor file): {stock['per_rev'] / same['per_rev']:.2f} (wall), "
              f"{(stock['cpu'] / stock['revolutions']) / (same['cpu'] / same['revolutions']):.2f} (CPU)")
        _report_agreement(ross, rotorrub_window(args.ross_transient, args.ross_revolutions - args.ross_transient), args.ross_transient)
    return 0


if __name__ == "__main__":
    sys.exit(main())
