#!/usr/bin/env python
"""What ``--resume`` pays to verify a store before trusting it.

    python benchmarks/store_verify.py            # 2,401 speeds (the paper's 1 rad/s grid), 100 samples
    python benchmarks/store_verify.py --quick    # 241 speeds

A store of the paper's grid is created and filled with random data (status
ok everywhere, so every block is "done" and every array is read), then timed
in this run:

* the baseline: :func:`rotorrub.sweeps.store.pending` (what resume read
  before: the ``status`` array only);
* :func:`rotorrub.sweeps.store.verify` (every array decoded, computed points
  checked for missing data);
* for scale, one point's computation is ~0.1-0.5 s of one core (README,
  Performance), so a whole-store verification is worth a few points.

Prints each time and the ratio verify / pending.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    from rotorrub.rotor.params import load_params
    from rotorrub.sweeps import Axis, SweepSpec
    from rotorrub.sweeps import store as st
    from rotorrub.sweeps.run import sweep_solver

    step = 10.0 if args.quick else 1.0
    p = load_params("paper-rigid")
    spec = SweepSpec(params=p, axis=Axis("speed", np.arange(100, 2500 + step / 2, step)), solver=sweep_solver(),
                     periods=100, transient=100)
    with tempfile.TemporaryDirectory() as tmp:
        group = st.create(Path(tmp) / "b.zarr", spec, p.state_names)
        rng = np.random.default_rng(0)
        for name in ("poincare", "final_state", "rub_fraction", "max_relative_radius", "min_amplitude", "max_amplitude"):
            group[name][...] = rng.random(group[name].shape)
        group["steps"][...] = 1000
        group["status"][...] = 0
        t = time.perf_counter()
        st.pending(group, spec)
        t_pending = time.perf_counter() - t
        t = time.perf_counter()
        report = st.verify(group, spec)
        t_verify = time.perf_counter() - t
    assert report.intact and len(report.done) == len(spec.keys())
    print(f"{spec.n_points} points, {len(spec.keys())} blocks, {spec.periods} samples")
    print(f"  pending (baseline, status only): {t_pending:.3f} s")
    print(f"  verify (every array decoded):    {t_verify:.3f} s   ratio {t_verify / t_pending:.1f}x")


if __name__ == "__main__":
    sys.exit(main())
