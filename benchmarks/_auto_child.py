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


def runs_cpu(out_dirs: list[str], repeats: int) -> list[float]:
    """CPU seconds of the whole chain of runs (each executable once), ``repeats`` times: one entry each."""
    return [sum(core_cpu(d) for d in out_dirs) for _ in range(repeats)]


def special_points(res) -> list:
    return [pt for b in res.branches for pt in b.points if pt.point_type.name not in ("REGULAR", "END_POINT")]


def main() -> None:
    job = json.load(sys.stdin)
    out = []
    for run in job["runs"]:
        p0, period = run["p0"], run["period"]

        def stpnt(u, par, t, p0=p0, period=period):  # the orbit itself comes from dat
            par[0] = p0
            par[10] = period

        f = MODELS[run["model"]]
        settings = dict(ips=auto.IPS_PERIODIC_ORBIT, ndim=4, npar=11, **run["settings"])
        res = auto.run(f, stpnt, settings, icu=[1, 11], dat=(run["times"], run["states"]),
                       transpile=True, keep_output=True)
        results = [res]
        # then switch (ISW = -1) at the first special point of each kind named in "switch", in turn, on the
        # branch the previous switch gave: a branch point, then period doublings (the period-2, -4 branches)
        for kind in run.get("switch", []):
            at = next((pt for pt in special_points(results[-1]) if pt.point_type.name == kind), None)
            if at is None:
                break
            results.append(auto.restart(f, dict(settings, **run.get("switch_settings", {})), at, icu=[1, 11],
                                        isw=-1, transpile=True, keep_output=True))
        cpus = runs_cpu([r.output_directory for r in results], int(job.get("repeats", 1)))
        special = [(pt.point_type.name, pt.parameters[0]) for r in results for pt in special_points(r)]
        points = sum(len(b.points) for r in results for b in r.branches)
        out.append(dict(name=run["name"], cpu=min(cpus), cpus=cpus, points=points, special=special, switched=len(results) - 1))
        for r in results:
            shutil.rmtree(r.output_directory, ignore_errors=True)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
