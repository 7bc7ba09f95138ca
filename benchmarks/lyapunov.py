#!/usr/bin/env python
"""Lyapunov benchmark: the cost of the largest exponent against the trajectory alone.

    python benchmarks/lyapunov.py            # 361 and 900 rad/s, 200 revolutions each (~1 min)

For ``paper-rigid`` at each speed, kernels warmed first, in this run: the
trajectory alone (``integrate``, ``periods`` revolutions, one call) against
``rotor_lyapunov`` over the same revolutions from the same state (the
tangent equations with one vector, renormalised once per revolution: one
integrator call per revolution), with the same solver, for the explicit
methods (DOP853, DOPRI5) and ``auto``. Target: <= 3x with the explicit
method.
"""

from __future__ import annotations

import argparse
import time


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--periods", type=int, default=200)
    ap.add_argument("--speeds", default="361,900")
    args = ap.parse_args()

    import rotorrub
    from rotorrub.dynamics.integrate import Auto, Dop853, Dopri5, integrate
    from rotorrub.rotor.models import rotor_system

    p = rotorrub.load_params("paper-rigid")
    solvers = {"dop853": Dop853(rtol=1e-8, atol=1e-10), "dopri5": Dopri5(rtol=1e-8, atol=1e-10),
               "auto": Auto(rtol=1e-8, atol=1e-10)}
    rotorrub.rotor_lyapunov(p, 361.0, transient=0, periods=20)  # warm-up
    for speed in (float(s) for s in args.speeds.split(",")):
        y = rotorrub.simulate(p, speed, transient=200, periods=1, samples_per_period=0).trajectory.y_final
        system = rotor_system(p, speed)
        for name, solver in solvers.items():
            t0 = time.perf_counter()
            tr = integrate(system, y, solver, transient=0, periods=args.periods)
            t_traj = time.perf_counter() - t0
            t0 = time.perf_counter()
            r = rotorrub.rotor_lyapunov(p, speed, transient=0, periods=args.periods, solver=solver, y0=y)
            t_lyap = time.perf_counter() - t0
            print(f"{speed:6.0f} rad/s {name:<7} trajectory {t_traj:6.3f} s ({tr.n_accepted} steps), exponent {t_lyap:6.3f} s"
                  f" (mle {r.mle:+.4f}/rev): ratio {t_lyap / t_traj:5.2f}")


if __name__ == "__main__":
    main()
