#!/usr/bin/env python
"""Sweep benchmark: the paper's full bifurcation diagrams, parallel efficiency, memory.

    python benchmarks/sweep.py            # full: 2 x 2,401 speeds (~10 min on 2 cores)
    python benchmarks/sweep.py --quick    # 2 x 241 speeds, 40-speed subset (~1.5 min)

Measured in this run, each configuration in a fresh subprocess (so peak
memory is its own; kernels come from the on-disk cache, compiled once by a
warm-up run first):

1. The full range 100-2500 rad/s at 1 rad/s for ``paper-rigid`` and
   ``paper-stator`` (4,802 trajectories): transient auto (at most 500
   revolutions), then 100 sampled revolutions, default sweep solver, 2
   workers, written to a Zarr store. Wall time, trajectories per second,
   peak memory (the parent process, and the largest worker), the share of
   points whose transient settled early.
2. A 200-speed subset (every 12th speed from 100 rad/s, paper-rigid): with 1
   worker and with 2 (parallel efficiency = T1 / (2 T2)), and with a fixed
   500-revolution transient (the baseline for transient auto), and the same
   peak memory figures (to compare with the full run's).
3. The targets: both full diagrams <= 5 min with 2 workers, efficiency >= 90 %,
   the same peak memory for 200 and 4,802 speeds (within 10 %).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def child(config: dict) -> dict:
    """Run one sweep configuration in this process and report it."""
    import numpy as np

    from rotorrub.params import load_params
    from rotorrub.sweeps import LocalPool, Serial, run_sweep
    from rotorrub.sweeps.grid import Axis
    from rotorrub.sweeps.plan import SweepSpec
    from rotorrub.sweeps.run import sweep_solver
    from rotorrub.integrate import Settle

    p = load_params(config["preset"])
    speeds = np.asarray(config["speeds"], dtype=float)
    auto = config["transient"] == "auto"
    spec = SweepSpec(params=p, axis=Axis("speed", speeds), solver=sweep_solver(), periods=100,
                     transient=500, settle=Settle() if auto else None)
    executor = Serial() if config["workers"] == 1 else LocalPool(config["workers"])
    start = time.perf_counter()
    try:
        run = run_sweep(spec, Path(config["store"]), executor=executor)
    finally:
        executor.close()
    wall = time.perf_counter() - start
    ok = run.dataset.status.values == 0
    settled = run.dataset.settled_order.values > 0
    return {
        "wall_s": wall,
        "points": int(speeds.size),
        "status_counts": run.status_counts,
        "settled_share": float(settled[ok].mean()) if ok.any() else float("nan"),
        "mean_transient": float(run.dataset.transient_used.values[ok].mean()),
        "steps": int(run.dataset.steps.values[ok].sum()),
        "parent_peak_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
        "worker_peak_mib": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024,
    }


def run_config(config: dict, tmp: Path) -> dict:
    config = {**config, "store": str(tmp / f"{config['name']}.zarr")}
    out = subprocess.run([sys.executable, __file__, "--child", json.dumps(config)], capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"configuration {config['name']} failed:\n{out.stderr}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="2 x 241 speeds and a 40-speed subset")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(child(json.loads(args.child))))
        return

    import numpy as np

    step = 10 if args.quick else 1
    n_subset = 40 if args.quick else 200
    full = [float(s) for s in np.arange(100.0, 2500.0 + step / 2, step)]
    subset = [100.0 + 12.0 * i for i in range(n_subset)]
    print(f"rotorrub sweep benchmark{' (quick)' if args.quick else ''}")
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}")
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = Path(tmpdir)
        t = time.perf_counter()
        run_config({"name": "warmup", "preset": "paper-rigid", "speeds": [300.0, 301.0], "transient": "auto", "workers": 1}, tmp)
        print(f"warm-up (loads or compiles the kernels): {time.perf_counter() - t:.1f} s\n")

        print(f"1. full range 100-2500 rad/s step {step:g}: {len(full)} speeds per model, 2 workers, transient auto (<= 500) + 100 revolutions")
        results = {}
        for preset in ("paper-rigid", "paper-stator"):
            r = run_config({"name": preset, "preset": preset, "speeds": full, "transient": "auto", "workers": 2}, tmp)
            results[preset] = r
            print(f"   {preset:13s} {r['wall_s']:7.1f} s  {r['points'] / r['wall_s']:6.2f} traj/s  settled early {100 * r['settled_share']:5.1f} %"
                  f"  mean transient {r['mean_transient']:5.1f} rev  {r['steps'] / 1e6:7.1f} M steps  statuses {r['status_counts']}"
                  f"  peak memory parent {r['parent_peak_mib']:.0f} MiB, worker {r['worker_peak_mib']:.0f} MiB")
        total = sum(r["wall_s"] for r in results.values())
        n_total = sum(r["points"] for r in results.values())
        print(f"   both models: {n_total} trajectories in {total:.1f} s = {n_total / total:.2f} traj/s\n")

        print(f"2. subset: {n_subset} speeds (100 + 12 i rad/s), paper-rigid")
        one = run_config({"name": "sub1", "preset": "paper-rigid", "speeds": subset, "transient": "auto", "workers": 1}, tmp)
        two = run_config({"name": "sub2", "preset": "paper-rigid", "speeds": subset, "transient": "auto", "workers": 2}, tmp)
        fixed = run_config({"name": "sub2fixed", "preset": "paper-rigid", "speeds": subset, "transient": 500, "workers": 2}, tmp)
        eff = one["wall_s"] / (2 * two["wall_s"])
        for label, r in (("1 worker, auto", one), ("2 workers, auto", two), ("2 workers, fixed 500", fixed)):
            print(f"   {label:22s} {r['wall_s']:7.1f} s  {r['points'] / r['wall_s']:6.2f} traj/s  "
                  f"peak memory parent {r['parent_peak_mib']:.0f} MiB, worker {r['worker_peak_mib']:.0f} MiB")
        print(f"   parallel efficiency (1 -> 2 workers): {100 * eff:.1f} %")
        print(f"   transient auto vs fixed 500: {fixed['wall_s'] / two['wall_s']:.2f}x faster\n")

        full_parent = max(r["parent_peak_mib"] for r in results.values())
        full_worker = max(r["worker_peak_mib"] for r in results.values())
        mem_ratio = max(full_parent / two["parent_peak_mib"], full_worker / two["worker_peak_mib"])
        print("3. targets")
        verdict = lambda ok: "PASS" if ok else "MISS"  # noqa: E731
        print(f"   both full diagrams <= 300 s with 2 workers: {total:.1f} s  {verdict(total <= 300) if not args.quick else '(quick run: not evaluated)'}")
        print(f"   parallel efficiency >= 90 %: {100 * eff:.1f} %  {verdict(eff >= 0.9)}")
        print(f"   peak memory {len(full)} vs {n_subset} speeds (largest ratio, parent or worker): {mem_ratio:.2f}  {verdict(mem_ratio <= 1.1)}")


if __name__ == "__main__":
    main()
