"""`basins` on a finite-element machine: the grid over the machine's named station states.

Reference, independent of the machine's code path: the paper's Jeffcott rotor (today's compiled `paper-rigid`
model) against the same rotor written as a finite-element machine (preset fe-paper-rigid), as in
test_fe_machine.py. The machine's disk is node 1 (states x1, dx1, y1, dy1), its journals nodes 0 and 2; the
Jeffcott rotor's disk is x1, y1 and its journal x2, y2. Both measure lengths in units of their rub clearance h,
so a grid in metres maps to each one's units by its own h. At 700 rad/s the paper's rotor has two coexisting
periodic attractors (a full-rub period-1 orbit and a partial-rub period-2 one), so every start's verdict is
robust to the two models' rounding-level differences.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

import rotorrub
from rotorrub.rotor.basins import rotor_basins
from rotorrub.rotor.fe.files import load_machine
from rotorrub.rotor.models.model import rotor_model

from commandline import own_lines, run

SPEED = 700.0
SPAN_M = (-1.0 * 0.11e-3, 0.0)  # the grid's span of each disk coordinate [m] (the paper's rub clearance is 0.11 mm):
N = 6  # where the period-2 orbit's basin lies among the period-1 orbit's
FE_COLUMNS = ["x1", "dx1", "y1", "dy1", "x0", "dx0", "y0", "dy0"]  # the machine's disk and first journal
JEFF_COLUMNS = ["x1", "dx1", "y1", "dy1", "x2", "dx2", "y2", "dy2"]  # the same bodies of the Jeffcott rotor


def _grid(h: float) -> dict[str, tuple[float, float, int]]:
    """The same physical grid of disk positions [m] in a model's units (lengths / h)."""
    lo, hi = SPAN_M
    return {"x1": (lo / h, hi / h, N), "y1": (lo / h, hi / h, N)}


def _points(result, columns):
    idx = [rotor_model(result.params).states.index(c) for c in columns]
    return {a.id: a.points[:, idx] * _h(result.params) for a in result.attractors}  # metres, d/dtau times h


def _h(params) -> float:
    return float(params.h)


def _set_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance of a point of either set to the other set (a Hausdorff distance)."""
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=-1)
    return float(max(d.min(axis=1).max(), d.min(axis=0).max()))


def _compare(jeff, fe) -> dict[int, int]:
    """The same attractors (paired by their Poincare sets, in metres) and the same verdict at every start."""
    pj, pf = _points(jeff, JEFF_COLUMNS), _points(fe, FE_COLUMNS)
    assert len(pj) == len(pf) >= 2
    pair = {}
    for aid, pts in pj.items():
        dist = {bid: _set_distance(pts, q) for bid, q in pf.items()}
        best = min(dist, key=dist.get)
        assert dist[best] < 1e-3 * jeff.params.h, dist  # the attractors' points agree to 0.1 % of a clearance
        pair[aid] = best
    assert sorted(pair.values()) == sorted(pf)  # one to one
    mapped = np.array([pair.get(int(v), int(v)) for v in jeff.labels])
    assert np.array_equal(mapped, fe.labels), (jeff.labels, fe.labels)
    dj = {d["id"]: d for d in jeff.descriptions}
    df = {d["id"]: d for d in fe.descriptions}
    for a, b in pair.items():
        assert (dj[a]["regime"], dj[a]["period"], dj[a]["rub"]) == (df[b]["regime"], df[b]["period"], df[b]["rub"])
    return pair


def test_fe_paper_rigid_basins_are_the_jeffcott_basins_point_for_point():
    p = rotorrub.load_params("paper-rigid")
    m = load_machine("fe-paper-rigid")
    jeff = rotor_basins(p, SPEED, grid=_grid(p.h), lyapunov_periods=0)
    fe = rotor_basins(m, SPEED, grid=_grid(m.h), lyapunov_periods=0)
    # the starts: the same disk positions in metres, everything else at the machine's default initial state (rest)
    assert np.allclose(fe.starts[:, [0, 2]] * m.h, jeff.starts[:, [0, 2]] * p.h, rtol=0, atol=1e-15)
    assert np.all(fe.starts[:, [1, 3, 4, 5, 6, 7, 8, 9, 10, 11]] == 0)
    pair = _compare(jeff, fe)
    periods = {d["id"]: d["period"] for d in fe.descriptions}
    assert sorted(periods.values()) == [1, 2]  # the two coexisting orbits: a test with one attractor would prove less
    assert all(np.sum(fe.labels == k) >= 3 for k in periods), fe.image  # each basin more than a point
    # basin stability of the period-2 orbit: the same kicks (the disk's four states, one seed) on both rotors
    from rotorrub.rotor.basins import basin_stability

    p2 = next(a for a, b in pair.items() if periods[b] == 2)
    sj = basin_stability(jeff, p2, 0.6, 8, seed=0)
    sf = basin_stability(fe, pair[p2], 0.6, 8, seed=0)
    assert sj["stability"] == sf["stability"] and 0 < sf["stability"] < 1  # some kicks leave it: a real check
    assert {pair[int(k)]: v for k, v in sj["elsewhere"].items()} == {int(k): v for k, v in sf["elsewhere"].items()}


def test_basins_command_on_a_machine_json_store_and_figure(tmp_path, capsys):
    """The command line on the machine: one JSON object (the machine's state names), the store, the figure; its
    labels are the library's Jeffcott ones (the same comparison through the CLI)."""
    fig, store = tmp_path / "b.png", tmp_path / "b.zarr"
    m = load_machine("fe-paper-rigid")
    g = _grid(m.h)
    code, stdout, err = run(capsys, "basins", "--preset", "fe-paper-rigid", "--speed", str(SPEED),
                            *[a for k, (lo, hi, n) in g.items() for a in ("--grid", f"{k}={lo!r}:{hi!r}:{n}")],
                            "--lyapunov-periods", "0", "--workers", "1", "--quiet", "--out", str(fig), "--store",
                            str(store), "--json")
    assert code == 0, err
    d = json.loads(stdout)
    assert d["states"] == list(rotor_model(m).states) and d["starts"] == N * N
    assert fig.stat().st_size > 0
    import xarray as xr

    ds = xr.open_zarr(store, consolidated=False)
    labels = ds["label"].values.ravel()
    assert list(ds["state"].values) == list(rotor_model(m).states)
    p = rotorrub.load_params("paper-rigid")
    jeff = rotor_basins(p, SPEED, grid=_grid(p.h), lyapunov_periods=0)
    # pair the command's attractors with the Jeffcott rotor's by their stored Poincare points (metres)
    idx = [list(ds["state"].values).index(c) for c in FE_COLUMNS]
    stored = {int(aid): ds["attractor_points"].values[k][:, idx] for k, aid in enumerate(ds["attractor"].values)}
    stored = {k: v[np.all(np.isfinite(v), axis=1)] * m.h for k, v in stored.items()}
    pair = {}
    for aid, pts in _points(jeff, JEFF_COLUMNS).items():
        dist = {bid: _set_distance(pts, q) for bid, q in stored.items()}
        pair[aid] = min(dist, key=dist.get)
        assert dist[pair[aid]] < 1e-3 * p.h
    assert np.array_equal([pair.get(int(v), int(v)) for v in jeff.labels], labels)


def test_fractions_on_a_machine_meet_the_continued_orbit(capsys):
    """`--branches` on a machine: the period-1 orbit continued in speed (`continue`'s machine path) is an
    attractor the random starts found at each speed."""
    code, stdout, err = run(capsys, "basins", "--preset", "fe-paper-rigid", "--speeds", "690:700:10", "--samples", "4",
                            "--fixed", "--box", "x1=-1:0", "--box", "y1=-1:0", "--lyapunov-periods", "0", "--branches",
                            "--workers", "1", "--quiet", "--json")
    assert code == 0, err
    d = json.loads(stdout)
    assert [b["speed"] for b in d["branches"]] == [690.0, 700.0]
    assert all(b["verdict"] == "attractor" for b in d["branches"]), d["branches"]


def test_default_box_of_a_machine_is_its_first_rub_node(tmp_path, capsys):
    """fe-two-disk-rub has no node 1 (its rub station is node 3): random starts without --box vary x3, y3 over the
    Jeffcott rotor's default span (-1.5..1.5 h); every other state starts at the machine's default initial state."""
    import xarray as xr

    store = tmp_path / "r.zarr"
    code, stdout, err = run(capsys, "basins", "--preset", "fe-two-disk-rub", "--speed", "105", "--samples", "4", "--fixed",
                            "--lyapunov-periods", "0", "--workers", "1", "--quiet", "--store", str(store), "--json")
    assert code == 0, err
    assert json.loads(stdout)["starts"] == 4
    ds = xr.open_zarr(store, consolidated=False)
    names = list(ds["state"].values)
    starts = ds["start_state"].values
    varied = [names.index("x3"), names.index("y3")]
    assert np.all(np.abs(starts[:, varied]) <= 1.5) and np.all(np.ptp(starts[:, varied], axis=0) > 0)
    rest = [i for i in range(len(names)) if i not in varied]
    base = rotor_model(load_machine("fe-two-disk-rub")).default_state()
    assert np.array_equal(starts[:, rest], np.broadcast_to(base[rest], (4, len(rest))))


@pytest.mark.parametrize("args, needle", [
    (["--grid", "x3=-1:1:3", "--grid", "y1=-1:1:3"], "--grid: unknown state 'x3'; states are x1, dx1, y1, dy1, x0"),
    (["--grid", "x1=-1:1:3", "--grid", "z1=-1:1:3"], "--grid: unknown state 'z1'; states are x1, dx1, y1, dy1, x0"),
    (["--samples", "4", "--box", "x9=-1:1"], "--box: unknown state 'x9'; states are x1"),
    (["--grid", "x1=-1:1:3", "--grid", "y1=-1:1:3", "--initial", "x0=5"], "--initial: the journal at node 0"),
    (["--grid", "x0=-2:2:3", "--grid", "y1=-1:1:3"], "--grid: the journal at node 0 (x0, y0) starts outside its film"),
])
def test_bad_state_on_a_machine_is_one_line_exit_2(capsys, args, needle):
    code, stdout, err = run(capsys, "basins", "--preset", "fe-paper-rigid", "--speed", "700", *args)
    lines = own_lines(err)
    assert code == 2 and len(lines) == 1 and needle in lines[0], err
    assert stdout == ""


def test_fractions_over_speed_on_a_machine_in_worker_processes_and_resumed(tmp_path, capsys):
    """A machine travels to worker processes (its cache does not pickle: it is built again there) and its
    fractions store resumes as the Jeffcott rotor's: the resumed run reads back what the first run wrote, and the
    pool's labels are those of a run here (the same starts, the same deterministic integration)."""
    store = tmp_path / "f.zarr"
    argv = ["basins", "--preset", "fe-paper-rigid", "--speeds", "690:700:10", "--samples", "4", "--fixed",
            "--box", "x1=-1:0", "--box", "y1=-1:0", "--lyapunov-periods", "0", "--quiet", "--json"]
    code, stdout, err = run(capsys, *argv, "--workers", "2", "--store", str(store))
    assert code == 0, err
    pool = json.loads(stdout)
    code, stdout, err = run(capsys, *argv, "--workers", "2", "--store", str(store), "--resume")
    assert code == 0, err
    assert json.loads(stdout) == pool
    code, stdout, err = run(capsys, *argv, "--workers", "1")
    assert code == 0, err
    here = json.loads(stdout)
    for a, b in zip(pool["results"], here["results"], strict=True):
        assert [(x["count"], x["period"]) for x in a["attractors"]] == [(x["count"], x["period"]) for x in b["attractors"]]
    assert [r["speed"] for r in pool["results"]] == [690.0, 700.0]
