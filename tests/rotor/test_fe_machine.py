"""The nonlinear finite-element machine: rub stations, oil-film journals, reduction, `simulate`.

References, each independent of the code under test:
(a) the paper's Jeffcott rotor (today's compiled `paper-rigid` model) against the same rotor written as a
    finite-element machine (preset fe-paper-rigid), rubbing and not;
(b) part 1's linear harmonic response (assembly.harmonic_response) against the machine's steady orbit below
    the clearance;
(c) the Craig-Bampton reduction against `reduction = none`;
(d) scipy's solve_ivp (DOP853, rtol 1e-10) of the global matrices M, C, G, K plus the rub force, written here;
(e) bad input refused in one line, exit 2.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import rotorrub
from rotorrub.dynamics.integrate import make_solver
from rotorrub.rotor.fe.assembly import harmonic_response
from rotorrub.rotor.fe.files import load_machine
from rotorrub.rotor.models.model import rotor_model
from rotorrub.rotor.params import ParameterError
from rotorrub.rotor.simulation import simulate

from commandline import own_lines, run

DENSE = Path(__file__).resolve().parents[1] / "data" / "fe_dense" / "machine.toml"
TIGHT = dict(rtol=1e-10, atol=1e-12)


def _columns(result, names):
    return result.poincare[:, [result.state_names.index(n) for n in names]]


# ---- (a) the paper's Jeffcott rotor as a machine ----------------------------------------------------------------

CALIBRATED = {f"film.{i}.{k}": v for i in (0, 1) for k, v in (("c", "0.07e-3"), ("mu", "0.013"))}


@pytest.mark.parametrize("speed, calibrated, rubs", [(150.0, False, True), (361.0, False, True), (200.0, True, False)])
def test_paper_machine_gives_the_jeffcott_poincare_samples(speed, calibrated, rubs):
    p = rotorrub.load_params("paper-rigid-calibrated" if calibrated else "paper-rigid")
    m = load_machine("fe-paper-rigid", CALIBRATED if calibrated else None)
    solver = make_solver("auto", **TIGHT)
    jeff = simulate(p, speed, transient=100, periods=10, solver=solver)
    fe = simulate(m, speed, transient=100, periods=10, solver=solver)
    assert jeff.status == fe.status == "ok"
    # The disk is node 1, the journal of the Jeffcott rotor is node 0 (and node 2, by symmetry).
    a = _columns(fe, ["x1", "dx1", "y1", "dy1", "x0", "dx0", "y0", "dy0"])
    b = _columns(jeff, ["x1", "dx1", "y1", "dy1", "x2", "dx2", "y2", "dy2"])
    assert np.max(np.abs(a - b)) < 1e-7
    assert np.max(np.abs(_columns(fe, ["x0", "y0"]) - _columns(fe, ["x2", "y2"]))) < 1e-9
    assert fe.max_relative_radius == pytest.approx(jeff.max_relative_radius, abs=1e-7)
    assert (fe.rub_fraction > 0) == rubs and fe.rub_fraction == pytest.approx(jeff.rub_fraction, abs=1e-5)
    st = fe.summary()["rub_stations"]
    assert [s["node"] for s in st] == [1] and st[0]["max_relative_radius"] == fe.max_relative_radius
    assert st[0]["rub"] == jeff.rub_type and st[0]["whirl"] == jeff.whirl


# ---- (b) below the clearance: part 1's linear response ----------------------------------------------------------


def _free_machine(tmp_path, reduction="craig-bampton"):
    f = tmp_path / "free.toml"
    f.write_text('rotor = "fe-two-disk"\ngravity = 0.0\nreduction = "%s"\n[[rub]]\nnode = 3\nclearance = 1.0\nstiffness = 1e7\n'
                 % reduction)
    return f


def test_steady_orbit_below_the_clearance_is_the_linear_response(tmp_path):
    """Started on part 1's harmonic solution, the full model stays on it; the reduced one reaches it from rest."""
    speed = 200.0
    m = load_machine(_free_machine(tmp_path, "none"))
    rotor = m.nonlinear_rotor
    q = harmonic_response(rotor, speed, rotor.unbalance_force(speed)) / m.h  # complex amplitudes [h]
    model = rotor_model(m)
    y0 = np.zeros(model.n_states)
    short = {"x": 0, "y": 1, "a": 2, "b": 3}
    for i, name in enumerate(model.states):
        d = name.startswith("d")
        dof = 4 * int(name.lstrip("d")[1:]) + short[name.lstrip("d")[0]]
        y0[i] = (1j * q[dof]).real if d else q[dof].real  # q(tau) = Re(q e^{i tau}), d/dtau = Re(i q e^{i tau})
    r = simulate(m, speed, transient=0, periods=20, y0=y0, solver=make_solver("auto", **TIGHT))
    for node in (2, 3, 4):
        got = _columns(r, [f"x{node}", f"y{node}"])
        want = np.array([q[4 * node].real, q[4 * node + 1].real])
        assert np.max(np.abs(got - want)) < 1e-7 * np.abs(q[4 * node]).max() + 1e-12
    # The reduced model (default cut-off) from rest, with the bearings' damping raised so the transient dies.
    sets = {f"bearing.{i}.{c}": "2e4" for i in (0, 1) for c in ("cxx", "cyy")}
    m2 = load_machine(_free_machine(tmp_path), sets)
    rotor2 = m2.nonlinear_rotor
    q2 = harmonic_response(rotor2, speed, rotor2.unbalance_force(speed)) / m2.h
    r2 = simulate(m2, speed, transient=300, periods=5, solver=make_solver("auto", **TIGHT))
    got = _columns(r2, ["x3", "y3"])[-1]
    assert np.max(np.abs(got - [q2[12].real, q2[13].real])) < 1e-5 * np.abs(q2[12:14]).max()


# ---- (c) reduction convergence ----------------------------------------------------------------------------------


@pytest.mark.parametrize("source, speed", [("fe-two-disk-rub", 95.0), ("fe-two-disk-rub", 105.0), ("fe-paper-rigid", 361.0)])
def test_default_cutoff_within_5e4_of_the_full_model(source, speed):
    full = simulate(load_machine(source, {"reduction": "none"}), speed, transient=300, periods=10)
    red = simulate(load_machine(source), speed, transient=300, periods=10)
    assert full.status == red.status == "ok"
    assert full.rub_fraction > 0.5  # rubbing
    assert abs(red.max_relative_radius - full.max_relative_radius) < 5e-4
    assert len(red.state_names) < len(full.state_names) or source == "fe-paper-rigid"


def _in_full_coordinates(red, full, y):
    """The reduced machine's state ``y`` as the full one's (the physical displacements and velocities T Q)."""
    from rotorrub.rotor.fe.machine import machine_matrices

    T = machine_matrices(red, 95.0)["T"]  # the basis does not depend on the speed
    kept = [int(i) for i in full.nonlinear_rotor.reduction().kept]
    out = np.empty(2 * len(kept))
    out[0::2], out[1::2] = (T @ y[0::2])[kept], (T @ y[1::2])[kept]
    return out


# Material damping for the dense mesh: beta = 1e-6 s, a modal damping ratio beta w / 2 of 5e-5 at 95 rad/s, 0.2 % at
# the first bending mode (~4000 rad/s), 2 % at 40000 rad/s.
DENSE_DAMPED = {f"element.{i}.beta": "1e-6" for i in range(30)}


@pytest.mark.parametrize("damping", [{}, DENSE_DAMPED], ids=["undamped", "damped"])
def test_default_cutoff_keeps_the_dense_mesh_orbit(damping):
    """The rub at node 15 of a 30-element mesh (between the disks): the reduced model's settled rubbing orbit, as the
    full model's initial state, stays the full model's orbit, and max_relative_radius over 5 revolutions from it moves
    by less than 5e-4. From the same state, not after 300 revolutions from rest each: without material damping the
    orbit is unstable in the full model (modes above 1.3e4 rad/s, the next test), which leaves it after ~190
    revolutions for another motion no cut-off converges to (docs/guide/own-rotor.md)."""
    speed = 95.0
    red, full = load_machine(DENSE, damping), load_machine(DENSE, {"reduction": "none", **damping})
    settled = simulate(red, speed, transient=60, periods=1, samples_per_period=0).trajectory.y_final
    a = simulate(red, speed, transient=0, periods=5, y0=settled)
    b = simulate(full, speed, transient=0, periods=5, y0=_in_full_coordinates(red, full, settled))
    assert a.status == b.status == "ok" and a.rub_fraction > 0.5
    assert np.max(np.abs(_columns(a, ["x15", "y15"]) - _columns(b, ["x15", "y15"]))) < 5e-4
    assert abs(a.max_relative_radius - b.max_relative_radius) < 5e-4
    assert len(a.state_names) < len(b.state_names)


def test_dense_mesh_orbit_is_unstable_through_undamped_modes_above_the_default_cutoff():
    """Why the long runs disagree: the same rubbing orbit (max_relative_radius to 1e-5) at every cut-off, but without
    material damping the modes kept above 1.3e4 rad/s make it unstable (a multiplier outside the unit circle), which the
    default cut-off's model cannot show; with beta = 1e-6 s it is stable with them, its multipliers those of the default."""
    from rotorrub.rotor.orbits import rotor_orbit

    def orbit(sets):
        m = load_machine(DENSE, sets)
        start = simulate(m, 95.0, transient=50, periods=1, samples_per_period=0).trajectory.y_final
        o = rotor_orbit(m, 95.0, y0=start)
        assert o.status == "ok"
        return o

    default, high = orbit({}), orbit({"cutoff": "40000"})
    assert default.max_abs < 0.9 and high.max_abs > 1.03
    assert high.max_relative_radius == pytest.approx(default.max_relative_radius, abs=1e-5)
    damped_default, damped_high = orbit(DENSE_DAMPED), orbit({"cutoff": "40000", **DENSE_DAMPED})
    assert damped_high.max_abs < 0.9 and damped_high.max_abs == pytest.approx(damped_default.max_abs, abs=1e-4)


@pytest.mark.parametrize("source, node", [("fe-two-disk-rub", 3), (str(DENSE), 15)])
def test_reduced_linear_response_converges_with_the_cutoff(source, node):
    """The reduced matrices' synchronous response against part 1's full one: the error falls as the cut-off rises,
    below 2e-5 (relative) at the default cut-off and 200 rad/s, and to rounding with every mode kept."""
    from rotorrub.rotor.fe.machine import machine_matrices

    def error(cutoff, W=200.0):
        m = load_machine(source, {"cutoff": str(cutoff)})
        mm = machine_matrices(m, W)
        eta = np.linalg.solve(mm["K"] - W**2 * mm["M"] + 1j * W * mm["D"], mm["T"].T @ mm["F"])
        q = harmonic_response(m.nonlinear_rotor, W, m.nonlinear_rotor.unbalance_force(W))
        i = slice(4 * node, 4 * node + 2)
        return float(np.max(np.abs((mm["T"] @ eta)[i] - q[i]) / np.abs(q[i])))

    errors = [error(c) for c in (1000.0, 3000.0, 10000.0)]
    assert errors[0] > errors[1] > errors[2] and errors[2] < 2e-5
    assert error(1e9) < 1e-10


def test_cutoff_above_every_mode_is_the_full_model():
    m = load_machine("fe-two-disk-rub", {"cutoff": "1e9"})
    full = load_machine("fe-two-disk-rub", {"reduction": "none"})
    a = simulate(m, 95.0, transient=20, periods=5, solver=make_solver("auto", **TIGHT))
    b = simulate(full, 95.0, transient=20, periods=5, solver=make_solver("auto", **TIGHT))
    assert a.max_relative_radius == pytest.approx(b.max_relative_radius, abs=1e-8)
    assert np.max(np.abs(_columns(a, ["x3", "y3"]) - _columns(b, ["x3", "y3"]))) < 1e-8


# ---- (d) scipy on the global matrices plus the rub force ---------------------------------------------------------


def test_rubbing_run_agrees_with_scipy_on_the_global_matrices():
    from scipy.integrate import solve_ivp

    speed, revs = 95.0, 40
    m = load_machine("fe-two-disk-rub")
    rub = m.rubs[0]
    rotor = m.nonlinear_rotor
    M, C, G, K = rotor.matrices(speed)
    n = rotor.n_dof
    assert len(rotor.reduction().kept) == n  # every degree of freedom has mass: nothing to condense
    Minv = np.linalg.inv(M)
    D = C + speed * G
    F = rotor.unbalance_force(speed)
    ix, iy = 4 * rub.node, 4 * rub.node + 1

    def rub_force(x, y):
        r = math.hypot(x, y)
        if r <= rub.clearance:
            return 0.0, 0.0
        pen = 1.0 - rub.clearance / r
        return -rub.stiffness * pen * (x - rub.friction * y), -rub.stiffness * pen * (rub.friction * x + y)

    def f(t, u):
        q, v = u[:n], u[n:]
        load = (F * np.exp(1j * speed * t)).real
        fx, fy = rub_force(q[ix], q[iy])
        load[ix] += fx
        load[iy] += fy
        return np.concatenate([v, Minv @ (load - D @ v - K @ q)])

    period = 2 * math.pi / speed
    ref = solve_ivp(f, (0.0, revs * period), np.zeros(2 * n), method="DOP853", rtol=1e-10, atol=1e-10 * rub.clearance,
                    dense_output=True, t_eval=period * np.arange(1, revs + 1))
    assert ref.success
    ours = simulate(load_machine("fe-two-disk-rub", {"reduction": "none"}), speed, transient=0, periods=revs,
                    samples_per_period=64, solver=make_solver("auto", **TIGHT))
    h = m.h
    want = ref.y[[ix, iy]].T / h
    got = _columns(ours, ["x3", "y3"])
    assert np.max(np.abs(got - want)) < 1e-6
    tt = np.linspace(20 * period, revs * period, 40000)
    qq = ref.sol(tt)
    r_ref = np.max(np.hypot(qq[ix], qq[iy])) / rub.clearance
    # the kept window here is the whole run; the largest radius is reached late (the orbit grows into the rub)
    assert ours.max_relative_radius == pytest.approx(max(r_ref, np.max(np.hypot(*ref.sol(np.linspace(0, 20 * period, 20000))[[ix, iy]])) / rub.clearance), abs=2e-5)
    assert ours.rub_fraction > 0
    reduced = simulate(load_machine("fe-two-disk-rub"), speed, transient=0, periods=revs, solver=make_solver("auto", **TIGHT))
    assert abs(reduced.max_relative_radius - ours.max_relative_radius) < 5e-4


# ---- the interface -----------------------------------------------------------------------------------------------


def test_states_are_named_by_node_and_stations_by_role():
    m = load_machine("fe-paper-rigid")
    model = rotor_model(m)
    assert model.states == ("x1", "dx1", "y1", "dy1", "x0", "dx0", "y0", "dy0", "x2", "dx2", "y2", "dy2")
    assert model.disk.name == "1" and model.station("journal").name == "0" and model.stator is None
    assert model.pinned("oil-film") == () and model.bearings == ("0", "2")
    full = rotor_model(load_machine("fe-two-disk-rub", {"reduction": "none"}))
    assert full.states[:8] == ("x0", "dx0", "y0", "dy0", "a0", "da0", "b0", "db0")
    red = rotor_model(load_machine("fe-two-disk-rub"))
    assert red.states[0] == "q0" and red.states[-20:-16] == ("x3", "dx3", "y3", "dy3") and "x2" in red.states and "x4" in red.states


def test_dynamic_stator_and_two_rub_stations(tmp_path):
    f = tmp_path / "m.toml"
    f.write_text('rotor = "fe-two-disk"\ngravity = 0.0\n'
                 '[[rub]]\nnode = 3\nclearance = 1e-5\nstiffness = 1e7\nfriction = 0.1\n'
                 '[rub.stator]\nmass = 10.0\nstiffness = 7.5e6\ndamping = 2100.0\n'
                 '[[rub]]\nnode = 2\nclearance = 2e-5\nstiffness = 1e7\noffset_x = 1e-6\n')
    m = load_machine(f)
    model = rotor_model(m)
    assert model.states[-4:] == ("xs3", "dxs3", "ys3", "dys3") and model.stator.name == "s3"
    r = simulate(m, 95.0, transient=100, periods=10)
    assert r.status == "ok"
    st = r.summary()["rub_stations"]
    assert [s["node"] for s in st] == [3, 2]
    assert r.max_relative_radius == max(s["max_relative_radius"] for s in st)
    # the stator of the machine obeys the paper's stator law: it moves only while in contact
    assert np.max(np.abs(_columns(r, ["xs3", "ys3"]))) > 0


# ---- the command line and bad input --------------------------------------------------------------------------------


def test_simulate_command_on_a_machine(tmp_path, capsys):
    out, data = tmp_path / "s.png", tmp_path / "s.nc"
    code, stdout, err = run(capsys, "simulate", "--preset", "fe-paper-rigid", "--speed", "361", "--transient", "50",
                            "--periods", "8", "--coord", "x0", "--out", str(out), "--data", str(data), "--json")
    assert code in (0, 5), err
    d = json.loads(stdout)
    assert d["periods"] == 8 and d["transient"] == 50 and len(d["poincare"]) == 8
    assert d["rub_stations"][0]["node"] == 1 and d["max_relative_radius"] == d["rub_stations"][0]["max_relative_radius"]
    assert set(d["rub_stations"][0]) >= {"node", "max_relative_radius", "rub_fraction", "rub", "whirl"}
    assert out.stat().st_size > 0 and data.stat().st_size > 0


@pytest.mark.parametrize("body, message", [
    ('[[rub]]\nnode = 9\nclearance = 1e-5\nstiffness = 1e7\n', "rub 0: node 9 does not exist"),
    ('[[rub]]\nnode = 3\nclearance = 0.0\nstiffness = 1e7\n', "rub 0: clearance must be > 0"),
    ('[[rub]]\nnode = 3\nclearance = -1e-5\nstiffness = 1e7\n', "rub 0: clearance must be > 0"),
    ('[[rub]]\nnode = 3\nclearance = 1e-5\nstiffness = 1e7\nstator = "soft"\n', "stator must be \"rigid\" or a table"),
    ('[[bearing]]\nnode = 3\nmodel = "oil-film"\nR = 0.025\nL = 0.012\nc = 1e-4\nmu = 0.018\n', "node 3 has no bearing in the rotor file"),
    ('[[bearing]]\nnode = 0\nR = 0.025\nL = 0.012\nc = 1e-4\nmu = 0.018\n', "needs model = \"oil-film\""),
    ('reduction = "modal"\n', "reduction must be one of craig-bampton, none"),
    ('[[rub]]\nnode = 3\nclearance = 1e-5\nstiffness = 1e7\nfrction = 0.1\n', "unknown key 'frction'"),
])
def test_bad_machine_refused_in_one_line(tmp_path, capsys, body, message):
    f = tmp_path / "m.toml"
    f.write_text('rotor = "fe-two-disk"\n' + body)
    with pytest.raises(ParameterError, match=message.replace("(", r"\(").replace(")", r"\)")):
        load_machine(f)
    code, stdout, err = run(capsys, "simulate", "--params", str(f), "--speed", "100")
    assert code == 2 and len(err.strip().splitlines()) == 1 and message in err


@pytest.mark.parametrize("args, message", [
    (["--initial", "x0=2"], "starts outside its film"),
    (["--initial", "x7=0.1"], "unknown state 'x7'"),
    (["--set", "rub.0.clearance=0"], "rub.0.clearance: must be > 0"),
    (["--set", "rub.3.friction=0.1"], "the machine has 1 rub entry"),
    (["--set", "film.0.mu=-1"], "film.0.mu: must be > 0"),
    (["--coord", "x7"], "unknown state 'x7'"),
])
def test_bad_command_line_on_a_machine(capsys, args, message):
    code, stdout, err = run(capsys, "simulate", "--preset", "fe-paper-rigid", "--speed", "100", *args)
    assert code == 2 and len(err.strip().splitlines()) == 1 and message in err, err


@pytest.mark.parametrize("command, args, message", [
    ("floquet", ["--initial", "x0=2"], "starts outside its film"),
    ("floquet", ["--initial", "x7=0.1"], "unknown state 'x7'"),
    ("floquet", ["--set", "rub.0.clearance=0"], "rub.0.clearance: must be > 0"),
    ("lyapunov", ["--set", "rub.0.clearance=-1e-5"], "rub.0.clearance: must be > 0"),
    ("lyapunov", ["--set", "film.3.mu=0.01"], "the machine has 2 film entries"),
])
def test_bad_input_to_lyapunov_and_floquet_on_a_machine(capsys, command, args, message):
    code, stdout, err = run(capsys, command, "--preset", "fe-paper-rigid", "--speed", "100", *args)
    lines = own_lines(err)
    assert code == 2 and len(lines) == 1 and message in lines[0], err


@pytest.mark.parametrize("args", [
    ["design", "--speeds", "300:400:3", "--param", "ks", "--values", "1e7:2e7", "--num", "2"],
])
@pytest.mark.parametrize("source", [["--params", str(DENSE)], ["--preset", "fe-paper-rigid"]])
def test_a_jeffcott_key_on_a_machine_is_refused_in_one_line(capsys, args, source):
    """design takes machines; the Jeffcott rotor's ks is not a machine's key (its stator's
    stiffness is rub.0.stator.stiffness)."""
    code, stdout, err = run(capsys, *args, *source)
    lines = own_lines(err)
    assert code == 2 and len(lines) == 1 and "--param: 'ks' is not a numeric value of a finite-element machine" in lines[0], err


# ---- lyapunov and floquet on a machine -------------------------------------------------------------------------


def test_lyapunov_command_on_a_machine(capsys):
    """The paper's rotor as a machine at 361 rad/s (a stable rubbing orbit, the paper's Fig 13): the same exponent as
    the Jeffcott rotor's, within the two estimates' batch-means errors (3 sigma of their difference)."""
    common = ["--speed", "361", "--transient", "100", "--periods", "60", "--json"]
    code, stdout, err = run(capsys, "lyapunov", "--preset", "fe-paper-rigid", *common)
    assert code == 0, err
    fe = json.loads(stdout)
    code, stdout, err = run(capsys, "lyapunov", "--preset", "paper-rigid", *common)
    jeff = json.loads(stdout)
    assert fe["status"] == jeff["status"] == "ok" and fe["mle"] < 0
    assert abs(fe["mle"] - jeff["mle"]) < 3 * math.hypot(fe["uncertainty"], jeff["uncertainty"])


def test_floquet_on_the_paper_machine_gives_the_jeffcott_multipliers(capsys):
    """Shooting on the machine finds the Jeffcott rotor's orbit at 361 rad/s; its multipliers are the Jeffcott
    rotor's (8 states) plus those of the journals' antisymmetric motion x0 - x2 (which the Jeffcott rotor lacks)."""
    code, stdout, err = run(capsys, "floquet", "--preset", "fe-paper-rigid", "--speed", "361", "--json")
    assert code == 0, err
    fe = json.loads(stdout)
    code, stdout, err = run(capsys, "floquet", "--preset", "paper-rigid", "--speed", "361", "--json")
    jeff = json.loads(stdout)
    assert fe["converged"] and jeff["converged"] and fe["stable"] == jeff["stable"]
    a = np.array([complex(*m) for m in fe["multipliers"]])
    for m in (complex(*m) for m in jeff["multipliers"]):
        if abs(m) > 1e-6:  # below: rounding of the shooting Jacobian
            assert np.min(np.abs(a - m)) < 1e-6 * max(1.0, abs(m))
    assert fe["max_abs"] == pytest.approx(jeff["max_abs"], abs=1e-7)
    for k in ("x1", "y1", "dx1", "dy1"):
        assert fe["state"][k] == pytest.approx(jeff["state"][k], abs=1e-7)
    st = fe["rub_stations"]
    assert [s["node"] for s in st] == [1] and set(st[0]) >= {"node", "max_relative_radius", "rub_fraction", "rub", "whirl"}
    assert st[0]["max_relative_radius"] == pytest.approx(jeff["max_relative_radius"], abs=1e-7)
    assert st[0]["rub"] == "partial" and 0 < st[0]["rub_fraction"] < 1


@pytest.mark.parametrize("source, speed", [("fe-paper-rigid", 361.0), ("fe-two-disk-rub", 105.0)])
def test_floquet_multiplier_is_the_lyapunov_exponent_of_a_rubbing_orbit(source, speed):
    """Two methods on one stable rubbing orbit: ln of the largest Floquet multiplier's modulus (shooting's monodromy
    matrix) is the largest Lyapunov exponent per revolution (tangent equations renormalised each revolution).
    The Lyapunov estimate started on the orbit is off by at most ln|c|/N (c: the start vector's share of the leading
    direction, |ln c| < 3 for a start not nearly orthogonal to it) plus its batch-means error."""
    from rotorrub.rotor.exponents import rotor_lyapunov
    from rotorrub.rotor.orbits import rotor_orbit

    m = load_machine(source)
    orbit = rotor_orbit(m, speed)
    assert orbit.converged and orbit.stable
    assert orbit.summary()["rub_stations"][0]["rub_fraction"] > 0  # a rubbing orbit
    periods = 200
    lam = rotor_lyapunov(m, speed, transient=0, periods=periods, y0=orbit.state)
    assert lam.status == "ok"
    assert abs(lam.mle - math.log(orbit.max_abs)) < 3.0 / periods + 3 * lam.uncertainty


def test_tangent_kernels_of_machines_of_two_sizes():
    """Machines share one compiled right-hand side whatever their size; each one's tangent system must still be
    its own (a kernel compiled for another size overran its arrays: a crash or wrong products). Reference: the
    tangent product of the augmented system against J v from the machine's Jacobian, written out here."""
    from rotorrub.dynamics.tangent import tangent_system
    from rotorrub.rotor.models.model import rotor_system

    rng = np.random.default_rng(0)
    for source, speed in (("fe-paper-rigid", 361.0), ("fe-two-disk-rub", 105.0)):
        system = rotor_system(load_machine(source), speed)
        n = system.n_states
        aug = tangent_system(system, 1)
        y = rng.normal(scale=0.3, size=n)  # inside the films (|journal| < c); the rub law is checked elsewhere
        v = rng.normal(size=n)
        out = np.empty(2 * n)
        aug.rhs(0.4, np.concatenate([y, v]), aug.p, out)
        J, dfdt, f = np.empty((n, n)), np.empty(n), np.empty(n)
        system.jac(0.4, y, system.p, J, dfdt)
        system.rhs(0.4, y, system.p, f)
        assert np.allclose(out[:n], f, rtol=1e-13, atol=1e-13)
        assert np.allclose(out[n:], J @ v, rtol=1e-12, atol=1e-12 * np.abs(J).max())


def test_continue_in_speed_on_a_machine_below_the_clearance_is_the_linear_response(capsys):
    """`continue` on fe-two-disk-rub below its rub (grazing near 74.5 rad/s): each orbit is linear, so node 3's
    largest radius is the major semi-axis of part 1's unbalance-response ellipse, 1/2 (|w|^2 + |w . w|) for the
    complex amplitudes w = (x3, y3) (x = Re(w e^{i tau})). Tolerance: the reduction's synchronous error (< 2e-5,
    test_reduced_linear_response_converges_with_the_cutoff) with room for the shooting tolerance."""
    code, stdout, err = run(capsys, "continue", "--preset", "fe-two-disk-rub", "--param", "speed", "--from", "70",
                            "--to", "72", "--max-points", "4", "--quiet", "--json")
    assert code == 0, err
    d = json.loads(stdout)
    points = [pt for br in d["branches"] for pt in br["points"]]
    assert len(points) >= 2
    m = load_machine("fe-two-disk-rub")
    rotor = m.nonlinear_rotor
    for pt in points:
        speed = pt["value"]
        q = harmonic_response(rotor, speed, rotor.unbalance_force(speed)) / m.rubs[0].clearance
        w = q[12:14]
        want = math.sqrt(0.5 * (np.vdot(w, w).real + abs(w @ w)))
        st = pt["rub_stations"]
        assert [s["node"] for s in st] == [3] and st[0]["max_relative_radius"] < 1  # not rubbing
        assert st[0]["max_relative_radius"] == pytest.approx(want, rel=1e-4)
        assert pt["max_relative_radius"] == st[0]["max_relative_radius"] and pt["stable"]


def test_continue_on_a_machine_refuses_what_it_cannot_do(capsys):
    code, stdout, err = run(capsys, "continue", "--preset", "fe-two-disk-rub", "--param", "ks", "--from", "1e6", "--to", "2e6",
                            "--speed", "90")
    lines = own_lines(err)
    assert code == 2 and len(lines) == 1 and "continued in speed only" in lines[0], err
    code, stdout, err = run(capsys, "continue", "--preset", "fe-two-disk-rub", "--param", "speed", "--from", "70", "--to", "72",
                            "--param2", "ks", "--to2", "2e7")
    lines = own_lines(err)
    assert code == 2 and len(lines) == 1 and "--param2" in lines[0], err
