"""`campbell` and `response` on finite-element rotors: presets, ROSS files, machine files; the JSON contract;
mode shapes and the undamped critical speed map; bad input in one line, exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from commandline import own_lines, run

DATA = Path(__file__).resolve().parents[1] / "data" / "ross"


@pytest.fixture
def machine(tmp_path):
    p = tmp_path / "machine.toml"
    p.write_text(f'rotor = "{DATA / "tapered_overhung.toml"}"\n[[unbalance]]\nnode = 6\nmagnitude = 5e-4\nphase = 30.0\n')
    return p


@pytest.mark.parametrize("source", ["--preset=fe-two-disk", "--preset=fe-overhung", "--preset=fe-jeffcott", "machine", "ross"])
def test_campbell_json_contract_and_figures(source, machine, tmp_path, capsys):
    opt = {"machine": f"--params={machine}", "ross": f"--params={DATA / 'seal_midspan.toml'}"}.get(source, source)
    out, modes_out = tmp_path / "c.png", tmp_path / "m.png"
    code, stdout, err = run(capsys, "campbell", opt, "--speeds", "0:2000:50", "--out", str(out), "--modes-out", str(modes_out),
                            "--modes-at", "500", "--json", "--quiet")
    assert code == 0, err
    d = json.loads(stdout)
    assert len(d["points"]) == 41 and d["points"][0]["speed"] == 0.0
    for p in d["points"]:
        assert set(p) >= {"speed", "eigenvalues", "whirl", "log_decrement", "stable"}
        assert len(p["eigenvalues"]) == len(p["whirl"]) == len(p["log_decrement"])
        assert set(p["whirl"]) <= {"forward", "backward", "mixed", None}
    assert "critical_speeds" in d and "threshold" in d
    assert out.stat().st_size > 0 and modes_out.stat().st_size > 0
    if source == "ross":  # a destabilising seal: unstable from rest, a result, not an error
        assert "linearly unstable at" in err and not d["points"][0]["stable"]


def test_n_modes_and_full(capsys):
    """The default: the lowest 12 by the checked reduction; --n-modes N; --full: every mode by the dense solver."""
    base = ["campbell", "--params", str(DATA / "tapered_overhung.toml"), "--speeds", "0:2000:100", "--json", "--quiet"]
    outs = {}
    for key, extra in (("default", []), ("four", ["--n-modes", "4"]), ("full", ["--full"]), ("full4", ["--full", "--n-modes", "4"])):
        code, stdout, err = run(capsys, *base, *extra)
        assert code == 0, err
        outs[key] = json.loads(stdout)
    assert outs["default"]["solver"]["method"] == "reduced" and outs["default"]["solver"]["n_modes"] == 12
    assert outs["full"]["solver"] == {"method": "full", "n_modes": None}
    assert all(sum(w is not None for w in p["whirl"]) == 4 for p in outs["four"]["points"])
    assert len(outs["full"]["points"][5]["eigenvalues"]) == 28  # every mode of the 28-DOF rotor
    for a, b in zip(outs["four"]["points"], outs["full4"]["points"], strict=True):
        assert sum(a["eigenvalues"], []) == pytest.approx(sum(b["eigenvalues"], []), rel=1e-6, abs=1e-6) and a["whirl"] == b["whirl"]
    assert outs["default"]["critical_speeds"] == pytest.approx(outs["full"]["critical_speeds"], rel=1e-9)
    code, stdout, err = run(capsys, "campbell", "--preset", "fe-two-disk", "--speeds", "0:20000:1000", "--quiet")
    assert code == 0 and "by modal reduction" in stdout and "give --n-modes N for more" in err


@pytest.mark.parametrize("source", ["--preset=fe-two-disk", "--preset=fe-overhung", "--preset=fe-jeffcott", "ross"])
def test_ucs_map_on_every_preset_and_a_ross_file(source, tmp_path, capsys):
    """fe-jeffcott stands on rigid bearings only: its map varies those (approaching the pinned critical speed, 883 rad/s)."""
    opt = f"--params={DATA / 'two_disk.toml'}" if source == "ross" else source
    ucs = tmp_path / "u.png"
    code, stdout, err = run(capsys, "campbell", opt, "--speeds", "0:2000:100", "--ucs-out", str(ucs), "--json", "--quiet")
    assert code == 0, err
    rows = json.loads(stdout)["ucs"]["critical_speeds"]
    assert ucs.stat().st_size > 0 and rows[0][0] < rows[-1][0]  # stiffer bearings, higher first critical speed
    if source == "--preset=fe-jeffcott":
        assert rows[-1][0] == pytest.approx(883.27, rel=1e-2)


def test_ucs_map_and_table(tmp_path, capsys):
    ucs = tmp_path / "u.png"
    code, stdout, err = run(capsys, "campbell", "--preset", "fe-overhung", "--speeds", "100:2000:100", "--ucs-out", str(ucs), "--table", "--quiet")
    assert code == 0, err
    assert "undamped critical speeds at the softest / stiffest bearing" in stdout and "stability threshold 983" in stdout
    assert "kxx" in stdout and ucs.stat().st_size > 0


def test_response_json_is_keyed_by_node(machine, tmp_path, capsys):
    code, stdout, err = run(capsys, "response", "--params", str(machine), "--speeds", "10:1500:10", "--operating", "800:1000",
                            "--out", str(tmp_path / "r.png"), "--json", "--quiet")
    assert code == 0, err
    d = json.loads(stdout)
    pt = d["points"][0]
    assert set(pt["amplitude"]) == {str(i) for i in range(7)} and set(pt["phase_deg"]) == set(pt["amplitude"])
    assert d["peaks"]["6"] and all(k["separation_margin"] is not None for k in d["peaks"]["6"])


def test_response_set_reaches_the_machine_file(machine, capsys):
    _, a, _ = run(capsys, "response", "--params", str(machine), "--speeds", "100:300:100", "--json", "--quiet")
    _, b, _ = run(capsys, "response", "--params", str(machine), "--speeds", "100:300:100", "--json", "--quiet",
                  "--set", "unbalance.0.magnitude=1e-3")
    ra, rb = json.loads(a)["points"][1]["amplitude"]["6"], json.loads(b)["points"][1]["amplitude"]["6"]
    assert rb == pytest.approx(2 * ra, rel=1e-12)


def _bad(tmp_path, old, new, name="two_disk"):
    text = (DATA / f"{name}.toml").read_text()
    p = tmp_path / "bad.toml"
    p.write_text(text.replace(old, new, 1))
    return str(p)


@pytest.mark.parametrize("argv, needle", [
    (lambda t: ["campbell", "--params", _bad(t, "n = 2\nm = ", "n = 9\nm = "), "--speeds", "0:100:10"], "node 9 does not exist"),
    (lambda t: ["campbell", "--params", _bad(t, "odl = 0.05", "odl = -0.05"), "--speeds", "0:100:10"], "odl must be >= 0 m"),
    (lambda t: ["campbell", "--params", _bad(t, '["DiskElement_Disk 0"]', '["GizmoElement_Disk 0"]'), "--speeds", "0:100:10"],
     "unknown ROSS element 'GizmoElement'"),
    (lambda t: ["campbell", "--params", _bad(t, "frequency = [ 0.0, 400.0, 800.0, 1200.0, 1600.0,]", "frequency = [ 0.0, 1600.0,]",
                                             "tapered_overhung"), "--speeds", "0:100:10"], "kxx has 5 values but frequency has 2"),
    (lambda t: ["campbell", "--params", _bad(t, "axial_force = 0", "axial_force = 10.0"), "--speeds", "0:100:10"], "axial_force = 10.0"),
    (lambda t: ["response", "--params", str(DATA / "two_disk.toml"), "--speeds", "10:100:10"], "no unbalance to respond to"),
    (lambda t: ["campbell", "--preset", "fe-two-disk", "--speeds", "0:100:10", "--hopf"], "--hopf: a finite-element rotor has no nonlinear"),
    (lambda t: ["campbell", "--speeds", "100:200:10", "--modes-out", str(t / "m.png")], "--modes-out: only for a finite-element rotor"),
    (lambda t: ["campbell", "--preset", "fe-two-disk", "--speeds", "0:100:10", "--set", "disk.7.m=3"], "--set disk.7.m: the rotor has 2 disks"),
    (lambda t: ["campbell", "--preset", "fe-two-disk", "--speeds", "0:100:10", "--modes-at", "-5"], "--modes-at: must be a finite number > 0"),
    # simulate takes a ROSS rotor file (a machine without rub); a rub it does not have is refused.
    (lambda t: ["simulate", "--params", str(DATA / "two_disk.toml"), "--speed", "300", "--set", "rub.0.clearance=1e-5"],
     "--set rub.0.clearance: the machine has 0 rub entries"),
    (lambda t: ["bifurcation", "--params", str(DATA / "two_disk.toml"), "--param", "disk.0.m", "--values", "-1:2", "--num", "2",
                "--speed", "300"], "--values disk.0.m = -1: "),
    (lambda t: ["bifurcation", "--params", str(DATA / "two_disk.toml"), "--param", "disk.7.m", "--values", "1:2", "--num", "2",
                "--speed", "300"], "--param: disk.7.m: the rotor has 2 disks"),
    (lambda t: ["bifurcation", "--params", str(DATA / "two_disk.toml"), "--param", "rub.0.friction", "--values", "0.1:0.2",
                "--num", "2", "--speed", "300"], "--param: rub.0.friction: the machine has 0 rub entries"),
    (lambda t: ["design", "--params", str(DATA / "two_disk.toml"), "--speeds", "300:400:50", "--values", "1:2", "--num", "2"],
     "has no rub station, so the default design parameter rub.0.stator.stiffness has nothing to vary"),
    (lambda t: ["campbell", "--preset", "fe-two-disk", "--speeds", "-10:100:10"], "--speeds: -10 rad/s is negative; give speeds >= 0"),
    (lambda t: ["campbell", "--preset", "fe-two-disk", "--speeds", "0:100:10", "--n-modes", "0"], "--n-modes: must be an integer >= 1"),
    (lambda t: ["campbell", "--speeds", "100:200:10", "--full"], "--full: only for a finite-element rotor"),
])
def test_bad_input_is_one_line_exit_2(argv, needle, tmp_path, capsys):
    code, _, err = run(capsys, *argv(tmp_path))
    lines = own_lines(err)
    assert code == 2, err
    assert len(lines) == 1 and needle in lines[0], lines


def test_the_jeffcott_path_is_unchanged(capsys):
    code, stdout, err = run(capsys, "campbell", "--set", "bearing=rigid", "--speeds", "100:1500:100", "--json", "--quiet")
    assert code == 0, err
    d = json.loads(stdout)
    assert set(d["points"][0]) == {"speed", "eccentricity", "attitude_deg", "sommerfeld", "coefficients", "eigenvalues", "whirl",
                                   "log_decrement", "stable"}
    assert d["critical_speeds"] == pytest.approx([883.2742155433668], rel=1e-6)


def test_show_preset_starts_a_rotor_file_of_your_own(tmp_path, capsys):
    code, text, _ = run(capsys, "show-preset", "fe-overhung")
    assert code == 0 and text.startswith("# fe-overhung:")
    mine = tmp_path / "mine.toml"
    mine.write_text(text)
    code, stdout, err = run(capsys, "campbell", "--params", str(mine), "--speeds", "900:1100:50", "--quiet")
    assert code == 0, err
    assert "stability threshold 983.4" in stdout and "linearly unstable at 3 of 5 speeds" in err
    code, stdout, err = run(capsys, "response", "--params", str(mine), "--speeds", "100:2000:20", "--operating", "1000:1200", "--quiet")
    assert code == 0 and "node 6: peak" in stdout and "separation margin" in stdout, err
    assert "linearly unstable at" in err and "never reached" in err  # above 983 rad/s: a result, exit 0, a note


def test_data_files_hold_the_numbers(tmp_path, capsys):
    import xarray as xr

    c, r = tmp_path / "c.nc", tmp_path / "r.nc"
    assert run(capsys, "campbell", "--preset", "fe-two-disk", "--speeds", "0:500:100", "--data", str(c), "--quiet")[0] == 0
    assert run(capsys, "response", "--preset", "fe-two-disk", "--speeds", "10:500:10", "--data", str(r), "--quiet")[0] == 0
    with xr.open_dataset(c) as ds:
        assert ds.sizes["speed"] == 6 and float(ds.eigenvalue_imag[0].min()) > 0
    with xr.open_dataset(r) as ds:
        assert ds.sizes["node"] == 7 and float(ds.amplitude.max()) > 0
