"""The AUTO half of benchmarks/continuation_auto.py, run with the python of a venv that has bifpy.

Reads a JSON job on stdin ({"runs": [...]}, built by continuation_auto.auto_jobs), runs each through
bifpy's transpile=True path (a generated Fortran model compiled against AUTO-07p), then runs the compiled
executable once more in its directory and takes that child's CPU time from getrusage: AUTO's compiled core
alone. Prints one JSON line: per run its name, core CPU seconds, point count and special points.
"""

from __future__ import annotations

import json
import resource
import shutil
import subprocess
import sys

from bifpy import auto


def duffing(u, par):  # x'' + 0.2x' + x + x^3 = cos(w t); (u2, u3) = (sin, cos)(w t), a unit oscillator
    w = par[0]
    r2 = u[2] * u[2] + u[3] * u[3]
    return [u[1], -0.2 * u[1] - u[0] - u[0] ** 3 + u[3],
            u[2] + w * u[3] - u[2] * r2, u[3] - w * u[2] - u[3] * r2]


def ueda(u, par):  # x'' + 0.1x' + x^3 = B cos t
    r2 = u[2] * u[2] + u[3] * u[3]
    return [u[1], -0.1 * u[1] - u[0] ** 3 + par[0] * u[3],
            u[2] + u[3] - u[2] * r2, u[3] - u[2] - u[3] * r2]


MODELS = {"duffing": duffing, "ueda": ueda}


def core_cpu(out_dir: str) -> float:
    """CPU seconds of one more run of the compiled AUTO executable in its own directory."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(["./model_exe"], cwd=out_dir, capture_output=True, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main() -> None:
    job = json.load(sys.stdin)
    out = []
    for run in job["runs"]:
        p0, period = run["p0"], run["period"]

        def stpnt(u, par, t, p0=p0, period=period):  # the orbit itself comes from dat
            par[0] = p0
            par[10] = period

        settings = dict(ips=auto.IPS_PERIODIC_ORBIT, ndim=4, npar=11, **run["settings"])
        res = auto.run(MODELS[run["model"]], stpnt, settings, icu=[1, 11], dat=(run["times"], run["states"]),
                       transpile=True, keep_output=True)
        pts = [pt for b in res.branches for pt in b.points]
        special = [(pt.point_type.name, pt.parameters[0]) for pt in pts
                   if pt.point_type.name not in ("REGULAR", "END_POINT")]
        out.append(dict(name=run["name"], cpu=core_cpu(res.output_directory), points=len(pts), special=special))
        shutil.rmtree(res.output_directory, ignore_errors=True)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
