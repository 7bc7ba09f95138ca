"""Nothing silently wrong: tolerances the methods can honour,
settled windows, numerical vs physical failures, exit codes, figure layout, Ctrl-C.

The 0-1 test is tested in test_classify.py.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
import xarray as xr
from commandline import ctrl_c_delivered, interrupted_when_under_way, own_lines, under_way_script

from rotorrub.dynamics.classify import window_settled
from rotorrub.dynamics.integrate import RK4, Auto, Dop853, Dopri5, Rodas
from rotorrub.rotor.params import load_params
from rotorrub.rotor.plots.sweep import cell_edges, plot_bifurcation, plot_map
from rotorrub.rotor.simulation import simulate


def run_cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "rotorrub", *args], capture_output=True, text=True, timeout=300)


# ---- tolerances, settled, failure kinds -----------------------------------------


@pytest.mark.parametrize("cls", [Dopri5, Dop853, Rodas, Auto])
def test_tolerances_outside_what_the_methods_honour_are_refused(cls):
    for bad in ({"rtol": 1.0}, {"rtol": 0.05}, {"rtol": 1e-14}, {"atol": 1.0}, {"rtol": math.nan}):
        with pytest.raises(ValueError, match="rtol|atol"):
            cls(**bad)
    cls(rtol=1e-13, atol=1e-14)  # the bounds themselves are allowed
    cls(rtol=1e-2, atol=1e-2)


def test_window_settled_on_synthetic_series():
    n = np.arange(100)
    # a spiral decaying by e^-3 over the window onto a fixed point: a transient
    spiral = np.c_[0.5 + np.exp(-0.03 * n) * np.cos(0.7 * n), np.exp(-0.03 * n) * np.sin(0.7 * n)]
    assert window_settled(spiral) is False
    assert window_settled(spiral[::-1]) is False  # growing out (a diverging transient)
    # attractors: a torus section, a chaotic map, a period-3 orbit with round-off, a fixed point
    theta = 2 * np.pi * (np.sqrt(5) - 1) / 2 * n
    assert window_settled(np.c_[np.cos(theta), np.sin(theta)]) is True
    x = np.empty(100)
    x[0] = 0.3
    for i in range(1, 100):
        x[i] = 3.97 * x[i - 1] * (1 - x[i - 1])
    assert window_settled(x) is True
    assert window_settled(np.tile([0.2, 0.9, 0.5], 34)[:100] + 1e-12 * np.cos(n)) is True
    assert window_settled(np.full((100, 2), 0.3)) is True
    assert window_settled(np.r_[x[:50], np.full(50, np.nan)]) is None  # failed inside the window


def test_settled_flag_of_the_rotor_against_its_attractor():
    """At 361 rad/s from rest, a window sampled from revolution 0 is far from where the motion ends up."""
    p = load_params("paper-rigid")
    early = simulate(p, 361.0, transient=0, periods=60, samples_per_period=8)
    late = simulate(p, 361.0, transient=300, periods=60, samples_per_period=8)
    # independent ground truth: the distance of the early window from the late one's attractor
    size = np.abs(late.poincare).max()
    gap = np.linalg.norm(early.poincare[:10, None, :] - late.poincare[None, :, :], axis=2).min(axis=1).max()
    assert gap > 0.1 * size
    assert early.settled is False and early.summary()["settled"] is False
    assert late.settled is True and late.summary()["settled"] is True
    assert early.to_dataset().attrs["settled"] == "false"


def test_failure_kinds_physical_numerical_and_possibly_numerical():
    p = load_params("paper-stator", {"mu": 1e-8})  # a film a billionth of the preset's drops the journal
    tight = simulate(p, 100.0, transient=5, periods=2, samples_per_period=8)
    assert tight.status == "bearing-failure" and tight.failure_kind == "physical"
    assert tight.message.startswith("physical failure") and tight.settled is None
    # the same failure from a method without error control is not trusted as physical
    rk4 = simulate(p, 100.0, transient=5, periods=2, samples_per_period=8, solver=RK4(steps_per_period=400))
    assert rk4.status == "bearing-failure" and rk4.failure_kind == "numerical"
    assert "possibly numerical" in rk4.message and "tighter --rtol" in rk4.message
    loose = simulate(p, 100.0, transient=5, periods=2, samples_per_period=8, solver=Auto(rtol=1e-3, atol=1e-5))
    assert loose.status == "bearing-failure" and loose.failure_kind == "numerical"
    # RK4 with 20 steps per revolution is unstable on the oil film: a blow-up of the numerics
    blow = simulate(load_params("paper-rigid"), 361.0, transient=5, periods=10, samples_per_period=8,
                    solver=RK4(steps_per_period=20))
    assert blow.status == "blow-up" and blow.failure_kind == "numerical"
    assert blow.message.startswith("numerical failure")
    s = blow.summary()
    assert s["failure_kind"] == "numerical" and s["settled"] is None
    assert blow.to_dataset().attrs["failure_kind"] == "numerical"


# ---- exit codes -------------------------------------------------------------


def run_main(capsys, *args: str) -> tuple[int, str, str]:
    """The console entry point in this process (kernels already loaded): exit code, stdout, stderr."""
    from rotorrub.cli import main

    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_exit_codes_of_completed_runs_with_their_json(capsys):
    code, out, err = run_main(capsys, "simulate", "--speed", "300", "--rtol", "1", "--json")
    assert code == 2 and out == "" and len(own_lines(err)) == 1
    assert "--rtol" in err and "1e-13 <= rtol <= 0.01" in err
    code, out, err = run_main(capsys, "simulate", "--speed", "361", "--method", "rk4", "--rk4-steps", "20",
                              "--transient", "5", "--periods", "10", "--json")
    assert code == 4, err
    assert json.loads(out)["failure_kind"] == "numerical" and "numerical failure" in err
    code, out, err = run_main(capsys, "simulate", "--speed", "361", "--transient", "0", "--periods", "60", "--json")
    assert code == 5, err
    assert json.loads(out)["settled"] is False and "had not settled" in err
    code, out, err = run_main(capsys, "simulate", "--speed", "361", "--transient", "300", "--periods", "60",
                              "--samples-per-period", "8", "--json")
    assert code == 0, err
    assert json.loads(out)["settled"] is True
    # the journal leaves the bearing within 70 revolutions at 1e6 rad/s, at rtol 1e-8
    code, out, err = run_main(capsys, "lyapunov", "--speed", "1e6", "--transient", "100", "--periods", "20", "--json")
    assert code == 3, err
    d = json.loads(out)
    assert d["status"] == "bearing-failure" and d["failure_kind"] == "physical" and "physical failure" in err
    # a sweep that completed exits 0 whatever its points did: the counts say it
    code, out, err = run_main(capsys, "bifurcation", "--speeds", "9e5:1e6:1e5", "--transient", "100", "--periods",
                              "10", "--workers", "1", "--quiet", "--json")
    assert code == 0, err
    assert json.loads(out)["status_counts"] == {"bearing-failure": 2}
    code, out, err = run_main(capsys, "simulate", "--help")
    assert code == 0 and "Exit codes" in out and "3 physical failure" in " ".join(out.split())
    # and through the installed entry point, in a process of its own: the code reaches the shell
    blow = run_cli("simulate", "--speed", "361", "--method", "rk4", "--rk4-steps", "20", "--transient", "5",
                   "--periods", "10", "--json")
    assert blow.returncode == 4 and json.loads(blow.stdout)["status"] == "blow-up", blow.stderr


# ---- figure layout ------------------------------------------------------------


def sweep_dataset(speeds: np.ndarray, values2: np.ndarray | None = None, periods: int = 5) -> xr.Dataset:
    """A sweep-shaped Dataset (what the stores hold) with synthetic Poincare points."""
    rng = np.random.default_rng(0)
    states = ["x1", "dx1", "y1", "dy1"]
    if values2 is None:
        dims, shape = ("speed",), (speeds.size,)
        coords = {"speed": ("speed", speeds, {"units": "rad/s"})}
    else:
        dims, shape = ("speed", "ks"), (speeds.size, values2.size)
        coords = {"speed": ("speed", speeds, {"units": "rad/s"}), "ks": ("ks", values2, {"units": "N/m"})}
    coords["state"] = states
    return xr.Dataset(
        {
            "poincare": (dims + ("sample", "state"), rng.uniform(-1, 1, shape + (periods, len(states)))),
            "status": (dims, np.zeros(shape, dtype="i1")),
            "distinct_points": (dims, rng.integers(1, 20, shape)),
            "regime": (dims, rng.integers(0, 4, shape).astype("i1")),
        },
        coords=coords,
        attrs={"param_stator": "rigid"},
    )


@pytest.mark.parametrize("n", [5, 11, 400])
def test_bifurcation_limits_contain_the_end_points_and_markers_are_visible(n):
    speeds = np.linspace(100.0, 140.0, n)
    fig = plot_bifurcation(sweep_dataset(speeds))
    ax = fig.axes[0]
    lo, hi = ax.get_xlim()
    step = speeds[1] - speeds[0]
    # the end columns lie inside the frame by at least 0.4 of a grid step
    assert lo <= speeds[0] - 0.4 * step and hi >= speeds[-1] + 0.4 * step
    assert lo >= speeds[0] - step and hi <= speeds[-1] + step
    sizes = np.concatenate([c.get_sizes() for c in ax.collections])
    # dots at least 0.5 pt across, and for sparse diagrams several points
    assert sizes.min() >= 0.25
    if n <= 11:
        assert sizes.min() >= 9.0  # >= 3 pt diameter: visible, not a pixel
    matplotlib.pyplot.close(fig)


def test_map_limits_are_the_cell_edges_and_start_at_zero():
    speeds = np.arange(50.0, 2500.0, 200.0)  # midway edges would start at -50 rad/s
    ks = np.array([1e6, 2e6, 3e6])
    fig = plot_map(sweep_dataset(speeds, ks, periods=2))
    ax = fig.axes[0]
    assert ax.get_xlim()[0] == 0.0 and ax.get_xlim()[1] == pytest.approx(speeds[-1] + 100.0)
    assert ax.get_ylim() == pytest.approx((0.5e6, 3.5e6))
    edges = cell_edges(speeds, log=False)
    assert edges[0] == 0.0 and np.all(np.diff(edges) > 0)
    matplotlib.pyplot.close(fig)


def test_failed_run_figure_keeps_its_panels():
    """The figure of a failed run (long status message) has the same panel layout as an ok run's."""
    import matplotlib.pyplot as plt

    p = load_params("paper-rigid")
    ok = simulate(p, 361.0, transient=5, periods=10, samples_per_period=16)
    failed = simulate(p, 361.0, transient=5, periods=10, samples_per_period=16, solver=RK4(steps_per_period=20))
    assert failed.message and len(failed.message) > 100
    boxes = []
    for r in (ok, failed):
        fig = r.plot()
        fig.canvas.draw()
        boxes.append([ax.get_position().bounds for ax in fig.axes[:5]])
        plt.close(fig)
    ok_boxes, failed_boxes = np.array(boxes[0]), np.array(boxes[1])
    assert np.all(failed_boxes[:, 2] > 0.2) and np.all(failed_boxes[:, 3] > 0.25)  # no slivers
    np.testing.assert_allclose(failed_boxes[:, 2:], ok_boxes[:, 2:], atol=0.03)


# ---- Ctrl-C ---------------------------------------------------------------


# ``rotorrub simulate`` with a line on stderr once its second compiled call returns: the run is under way.
SAY_WHEN_UNDER_WAY = under_way_script("rotorrub.dynamics.integrate.chunks", 2)


@pytest.mark.skipif(os.name != "posix", reason="SIGINT to a child process")
def test_ctrl_c_in_simulate_stops_the_run_under_way():
    """A run of 20,000 revolutions, interrupted once under way, stops with one line and exit 130 (was: ran to its end).

    How long Ctrl-C waits (one compiled call) is what benchmarks/interrupt.py measures; here the signal comes at a
    known point of the run, so nothing depends on the machine's speed."""
    code, out, err = interrupted_when_under_way(SAY_WHEN_UNDER_WAY, "simulate", "--speed", "100", "--transient", "20000",
                                                "--periods", "10", "--json")
    assert code == 130, (err, out[-500:])
    assert "interrupted" in err and "Traceback" not in err
    assert json.loads(out)["status"] == "interrupted"  # --json: its one object, also when interrupted


SWALLOW_WHEN_UNDER_WAY = """
import os, signal, sys
import rotorrub.dynamics.integrate.chunks as chunks
from rotorrub.cli.main import main

real, calls = chunks.integrate, []

def integrate(*args, **kwargs):
    result = real(*args, **kwargs)
    calls.append(1)
    if len(calls) == 2:
        try:
            os.kill(os.getpid(), signal.SIGINT)
            signal.pthread_sigmask(signal.SIG_BLOCK, [])  # a C call: the handler has run before it returns
        except KeyboardInterrupt:
            print("SWALLOWED", file=sys.stderr, flush=True)  # as C code that clears errors would
    return result

chunks.integrate = integrate
sys.exit(main(sys.argv[1:]))
"""


@pytest.mark.skipif(os.name != "posix", reason="SIGINT")
def test_ctrl_c_that_a_library_swallowed_still_stops_the_run():
    """The KeyboardInterrupt of a Ctrl-C lost inside Python code that C called (numpy/numpy#20596's PyErr_Clear):
    the command line's handler recorded it, and the next compiled call raises it (was: the run went on to its end)."""
    proc = subprocess.run([sys.executable, "-c", SWALLOW_WHEN_UNDER_WAY, "simulate", "--speed", "100", "--transient",
                           "20000", "--periods", "10", "--json"], capture_output=True, text=True, timeout=600,
                          preexec_fn=ctrl_c_delivered)
    assert "SWALLOWED" in proc.stderr, proc.stderr
    assert proc.returncode == 130, proc.stderr
    assert "interrupted" in proc.stderr and "Traceback" not in proc.stderr
    assert json.loads(proc.stdout)["status"] == "interrupted"


def test_chunked_run_agrees_with_one_compiled_call(monkeypatch):
    """Second method: the same run as one call of integrate(); many small chunks forced."""
    import rotorrub.dynamics.integrate.chunks as chunks
    import rotorrub.rotor.simulation as sim
    from rotorrub.dynamics.integrate import Output, Settle, integrate
    from rotorrub.rotor.models import rotor_system

    p = load_params("paper-rigid")
    monkeypatch.setattr(sim, "CHUNK_RHS", 20_000)  # a few revolutions per call
    calls = []
    monkeypatch.setattr(chunks, "integrate", lambda *a, **k: calls.append(1) or integrate(*a, **k))
    for speed, transient, settle in ((255.0, 300, Settle()), (361.0, 60, None)):
        calls.clear()
        r = simulate(p, speed, transient=transient, periods=30, samples_per_period=16, settle=settle)
        assert len(calls) >= 8
        one = integrate(rotor_system(p, speed), np.zeros(8), sim.default_solver(), transient=transient, periods=30,
                        output=Output(samples_per_period=16), settle=settle)
        assert r.trajectory.transient == one.transient and r.trajectory.settled_order == one.settled_order
        if settle is not None:
            assert 0 < one.transient < transient  # the settle test did end it early, in both
        assert r.trajectory.n_accepted > 0 and r.status == one.status == "ok"
        np.testing.assert_allclose(r.trajectory.sample_t, one.sample_t, rtol=1e-15)
        np.testing.assert_allclose(r.poincare, one.samples, rtol=0, atol=1e-7)
        np.testing.assert_allclose(r.time_series, one.dense, rtol=0, atol=1e-5)
        np.testing.assert_allclose(r.trajectory.acc, one.acc, rtol=1e-6, atol=1e-6)
