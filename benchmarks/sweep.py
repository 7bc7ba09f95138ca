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
   peak memory (the parent process, and the largest worker, VmHWM), the share of
   points whose transient settled early.
2. A 200-speed subset (every 12th speed from 100 rad/s, paper-rigid): with a
   pool of 1 worker and of 2 (parallel efficiency = T1 / (2 T2)), and with a fixed
   500-revolution transient (the baseline for transient auto), and the same
   peak memory figures (to compare with the full run's).
3. The machine's own ceiling: a pure compute kernel (numba, no memory
   traffic, no I/O) timed alone and as two concurrent processes. On a machine
   whose two CPUs are independent cores the two copies run as fast as one;
   where they share a physical core (SMT siblings, or a VM's vCPUs) they do
   not, and no program can exceed ``T_alone / T_concurrent`` efficiency.
4. The targets: both full diagrams <= 5 min with 2 workers, efficiency >= 90 %,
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

    from rotorrub.rotor.params import load_params
    from rotorrub.sweeps import LocalPool, run_sweep
    from rotorrub.sweeps.grid import Axis
    from rotorrub.sweeps.plan import SweepSpec
    from rotorrub.sweeps.run import sweep_solver
    from rotorrub.dynamics.integrate import Settle

    p = load_params(config["preset"])
    speeds = np.asarray(config["speeds"], dtype=float)
    auto = config["transient"] == "auto"
    spec = SweepSpec(params=p, axis=Axis("speed", speeds), solver=sweep_solver(), periods=100,
                     transient=500, settle=Settle() if auto else None)
    executor = LocalPool(config["workers"])
    start = time.perf_counter()
    try:
        run = run_sweep(spec, Path(config["store"]), executor=executor)
        wall = time.perf_counter() - start
        worker_peak = max(_peak_rss_mib(pid) for pid in executor.worker_pids())
    finally:
        executor.close()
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
        "worker_peak_mib": worker_peak,
    }


def _peak_rss_mib(pid: int) -> float:
    """Peak resident memory (VmHWM) of a running process [MiB]."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return int(line.split()[1]) / 1024
    return float("nan")


CEILING_KERNEL = """
import math, sys, time
import numba as nb
@nb.njit(cache=False)
def work(n):
    s = 0.0
    x = 0.1
    for i in range(n):
        x = x * 1.0000001 + math.sqrt(x + i * 1e-9) * 1e-7
        s += math.sin(x)
    return s
work(10)
t = time.perf_counter(); work(60_000_000); print(time.perf_counter() - t)
"""


def machine_ceiling() -> tuple[float, float]:
    """(seconds alone, seconds each of two concurrent copies) of a pure compute kernel."""
    alone = float(subprocess.run([sys.executable, "-c", CEILING_KERNEL], capture_output=True, text=True).stdout)
    procs = [subprocess.Popen([sys.executable, "-c", CEILING_KERNEL], stdout=subprocess.PIPE, text=True) for _ in range(2)]
    both = [float(p.communicate()[0]) for p in procs]
    return alone, max(both)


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

        alone, both = machine_ceiling()
        ceiling = alone / both
        print("3. machine ceiling: a pure compute kernel alone and as 2 concurrent processes")
        print(f"   alone {alone:.2f} s, concurrent {both:.2f} s each: best possible 2-worker efficiency {100 * ceiling:.1f} %")
        print(f"   the sweep's efficiency relative to that ceiling: {100 * eff / ceiling:.1f} %\n")

        full_parent = max(r["parent_peak_mib"] for r in results.values())
        full_worker = max(r["worker_peak_mib"] for r in results.values())
        mem_ratio = max(full_parent / two["parent_peak_mib"], full_worker / two["worker_peak_mib"])
        print("4. targets")
        verdict = lambda ok: "PASS" if ok else "MISS"  # noqa: E731
        print(f"   both full diagrams <= 300 s with 2 workers: {total:.1f} s  {verdict(total <= 300) if not args.quick else '(quick run: not evaluated)'}")
        print(f"   parallel efficiency >= 90 %: {100 * eff:.1f} %  {verdict(eff >= 0.9)}")
        print(f"   peak memory {len(full)} vs {n_subset} speeds (largest ratio, parent or worker): {mem_ratio:.2f}  {verdict(mem_ratio <= 1.1)}")


if __name__ == "__main__":
    main()
