"""Finite-element rotors side by side with ROSS.

The rotors were built in ROSS 2.3.0 and saved with ``Rotor.save`` by
tests/data/ross_reference.py, which recorded ROSS's results next to them.
rotorrub reads the TOML files alone (no ROSS import) and must agree within
1e-4 relative; it does to about 1e-11 (eigenvalues 4.3e-12, log decrements 8.1e-10, responses 2e-13; same element matrices: Nelson's
Timoshenko element and Genta & Gugliotta's conical element).

Whirl: ROSS calls a mode "mixed" as soon as one node's orbit turns the
other way, even a node that does not move in that mode (an antisymmetric
mode's midspan node, orbit 1e-14 of the largest: its sign is rounding
noise). rotorrub ignores nodes below 1e-6 of the largest orbit; the whirl
is compared where no node is at rest.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from rotorrub.rotor.fe import load_rotor, modes
from rotorrub.rotor.fe.assembly import FERotor, Unbalance, harmonic_response

DATA = Path(__file__).resolve().parents[1] / "data" / "ross"
ROTORS = ("two_disk", "tapered_overhung", "seal_midspan", "seal_element")
TOL = 1e-4


def reference(name: str) -> dict:
    return json.loads((DATA / f"{name}.json").read_text())


def _still_node(shape: np.ndarray) -> bool:
    X, Y = shape[:, 0], shape[:, 1]
    r = np.abs(X + 1j * Y) + np.abs(X - 1j * Y)
    return bool(np.any((r > 0) & (r < 1e-6 * r.max())))


@pytest.mark.parametrize("name", ROTORS)
def test_damped_frequencies_log_decrements_and_whirl_match_ross(name):
    ref = reference(name)
    rotor = load_rotor(DATA / f"{name}.toml")
    worst_lam = worst_wd = worst_ld = 0.0
    compared = same = 0
    for speed, rows in zip(ref["speeds"], ref["modes"], strict=True):
        ours = [m for m in modes(rotor, speed) if m.whirl is not None][:len(rows)]
        assert len(ours) == len(rows)
        for m, r in zip(ours, rows, strict=True):
            lam = complex(*r["eigenvalue"])
            worst_lam = max(worst_lam, abs(m.lam - lam) / abs(lam))
            worst_wd = max(worst_wd, abs(m.frequency - r["wd"]) / r["wd"])
            worst_ld = max(worst_ld, abs(m.log_decrement - r["log_dec"]) / max(abs(r["log_dec"]), 1e-2))
            if not _still_node(m.shape):
                compared += 1
                same += m.whirl == r["whirl"]
    print(f"{name}: eigenvalue {worst_lam:.1e}, wd {worst_wd:.1e}, log dec {worst_ld:.1e}; whirl {same}/{compared}")
    assert worst_lam < TOL and worst_wd < TOL and worst_ld < TOL
    assert compared >= 20 and same == compared


@pytest.mark.parametrize("name", ROTORS)
def test_unbalance_response_matches_ross_at_every_node(name):
    ref = reference(name)
    rotor = load_rotor(DATA / f"{name}.toml")
    ub = tuple(Unbalance(u["node"], u["magnitude"], u["phase"]) for u in ref["unbalance"])
    rotor = FERotor(rotor.elements, rotor.disks, rotor.bearings, ub, rotor.source)
    worst = 0.0
    for i, speed in enumerate(ref["speeds"]):
        q = harmonic_response(rotor, speed, rotor.unbalance_force(speed))
        for node in ref["response"]:
            n = node["node"]
            X, Y = complex(*node["x"][i]), complex(*node["y"][i])
            scale = max(abs(X), abs(Y))
            worst = max(worst, abs(q[4 * n] - X) / scale, abs(q[4 * n + 1] - Y) / scale)
    print(f"{name}: unbalance response {worst:.1e}")
    assert worst < TOL


@pytest.mark.parametrize("name", ROTORS)
def test_bearing_coefficients_match_ross_including_tables(name):
    """Coefficients, not ROSS's attitude angle (its formula is wrong)."""
    ref = reference(name)
    rotor = load_rotor(DATA / f"{name}.toml")
    for speed, rows in zip(ref["speeds"], ref["bearings"], strict=True):
        ours = sorted(rotor.bearings, key=lambda b: b.n)
        for b, r in zip(ours, sorted(rows, key=lambda r: r["node"]), strict=True):
            c = b.at(speed)
            for k, v in c.items():
                assert v == pytest.approx(r[k], rel=1e-9, abs=1e-9), (name, speed, b.n, k)


def test_machine_file_adds_unbalance_to_a_ross_rotor(tmp_path):
    ref = reference("two_disk")
    lines = ['rotor = "' + str(DATA / "two_disk.toml") + '"']
    for u in ref["unbalance"]:
        lines += ["[[unbalance]]", f"node = {u['node']}", f"magnitude = {u['magnitude']!r}", f"phase = {math.degrees(u['phase'])!r}"]
    (tmp_path / "m.toml").write_text("\n".join(lines) + "\n")
    from rotorrub.rotor.fe.linear import response_point

    rotor = load_rotor(tmp_path / "m.toml")
    for i, speed in enumerate(ref["speeds"]):
        p = response_point(rotor, speed)
        for node in ref["response"]:
            X = complex(*node["x"][i])
            assert abs(p.xy[node["node"], 0] - X) <= 1e-9 * max(abs(X), 1e-30) + 1e-18


def test_rub_orbit_matches_ross_run_rubbing_within_its_step_error(tmp_path):
    """ROSS's ``run_rubbing`` (tests/data/ross_rub_reference.py: no friction, as ROSS's friction is not tangential)
    at dt and dt/2: first order in dt (its contact force lags a step), so its error at dt/2 is about the
    difference |ROSS(dt/2) - ROSS(dt)| and its Richardson value 2 ROSS(dt/2) - ROSS(dt) is better. rotorrub (its
    Craig-Bampton model, adaptive steps) must be within half that difference of the Richardson value, plus 2e-3 h,
    at each once-a-revolution sample and each revolution's largest radius."""
    ref = json.loads((DATA / "two_disk_rub.json").read_text())
    rub, (a, b) = ref["rub"], ref["runs"]
    lines = ['rotor = "' + str(DATA / ref["rotor"]) + '"', f"gravity = {ref['gravity']!r}", "[[rub]]"]
    lines += [f"{k} = {v!r}" for k, v in rub.items()]
    for u in ref["unbalance"]:
        lines += ["[[unbalance]]", f"node = {u['node']}", f"magnitude = {u['magnitude']!r}", f"phase = {math.degrees(u['phase'])!r}"]
    (tmp_path / "m.toml").write_text("\n".join(lines) + "\n")
    from rotorrub.rotor.fe.files import load_machine
    from rotorrub.rotor.simulation import simulate

    n = ref["revolutions"]
    r = simulate(load_machine(tmp_path / "m.toml"), ref["speed"], transient=0, periods=n, samples_per_period=400)
    ix, iy = r.state_names.index(f"x{rub['node']}"), r.state_names.index(f"y{rub['node']}")
    ours = r.poincare[:, [ix, iy]]
    radius = np.hypot(r.time_series[:, ix], r.time_series[:, iy]).reshape(n, -1).max(axis=1)
    for mine, key in ((ours, "poincare"), (radius, "max_relative_radius")):
        A, B = np.asarray(a[key]), np.asarray(b[key])
        tol = 0.5 * np.abs(B - A) + 2e-3
        assert np.all(np.abs(mine - (2 * B - A)) <= tol), (key, mine, 2 * B - A, tol)
