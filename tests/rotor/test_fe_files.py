"""Finite-element rotor files: presets, rotorrub's own TOML, ROSS files, machine files, --set, bad input,
and the Jeffcott rotor written as a finite-element rotor against today's Jeffcott linear results."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from rotorrub.rotor.fe import load_rotor, modes, preset_names
from rotorrub.rotor.fe.files import load_machine
from rotorrub.rotor.fe.linear import campbell, response_point, ucs_map, undamped_critical_speeds, unbalance_response
from rotorrub.rotor.params import ParameterError, load_params

DATA = Path(__file__).resolve().parents[1] / "data" / "ross"


def test_presets_load_and_are_commented():
    assert {"fe-two-disk", "fe-overhung", "fe-jeffcott"} <= set(preset_names())
    from rotorrub.rotor.fe import preset_text

    for name in preset_names():
        text = preset_text(name)
        assert text.startswith(f"# {name}:")
        rotor = load_rotor(name)
        # fe-paper is the bare rotor of the machine fe-paper-rigid, which carries its unbalance.
        assert (rotor.unbalances or name == "fe-paper") and rotor.n_nodes >= 3
    assert load_rotor("fe-paper-rigid").unbalances


def test_jeffcott_as_fe_rotor_matches_the_jeffcott_linear_layer():
    """fe-jeffcott (massless shaft, point disk, pinned ends, damper c1) against paper-rigid with bearing = rigid:
    eigenvalues -c1/(2 m1) +- i wd, forward and backward, and the disk's unbalance response (r0 = 0)."""
    import rotorrub.rotor.linear as lin

    p = load_params("paper-rigid", bearing="rigid", r0=0.0)
    fe = load_rotor("fe-jeffcott")
    speeds = np.array([200.0, 700.0, 883.0, 1200.0, 2000.0])
    for w in speeds:
        jm = sorted(lin.modal_point(p, w).modes, key=lambda m: m.whirl)
        fm = sorted((m for m in modes(fe, w) if m.whirl is not None), key=lambda m: m.whirl)
        assert len(fm) == len(jm) == 2
        for a, b in zip(fm, jm, strict=True):
            assert a.whirl == b.whirl
            assert abs(a.lam - b.lam) <= 1e-10 * abs(b.lam)
            assert a.log_decrement == pytest.approx(b.log_decrement, rel=1e-9)
    jr = lin.unbalance_response(p, speeds)
    for w, jp in zip(speeds, jr.points, strict=True):
        fp = response_point(fe, w)
        assert fp.amplitude(1) == pytest.approx(jp.semi_axis("disk"), rel=1e-9)
        assert fp.phase_deg(1) == pytest.approx(jp.phase_deg("disk"), abs=1e-7)
    jc = lin.campbell(p, np.arange(100, 2001, 50.0))
    fc = campbell(fe, np.arange(100, 2001, 50.0))
    assert fc.critical_speeds == pytest.approx(jc.critical_speeds, rel=1e-9)
    assert fc.threshold is None and jc.threshold is None


def test_own_file_machine_file_and_set(tmp_path):
    (tmp_path / "rotors").mkdir()
    (tmp_path / "rotors" / "r.toml").write_text(
        '[[material]]\nname = "s"\nrho = 7800.0\nE = 2e11\npoisson = 0.3\n'
        '[[section]]\nmaterial = "s"\nlength = 1.0\nelements = 4\nod = 0.05\n'
        '[[disk]]\nnode = 2\nm = 20.0\nId = 0.1\nIp = 0.2\n'
        '[[bearing]]\nnode = 0\nkxx = 1e7\nkyy = 1e7\ncxx = 1e3\ncyy = 1e3\n'
        '[[bearing]]\nnode = 4\nfrequency = [0.0, 1000.0]\nkxx = [1e7, 2e7]\nkyy = [1e7, 3e7]\ncxx = 1e3\ncyy = 1e3\n')
    (tmp_path / "m.toml").write_text('rotor = "rotors/r.toml"\n[[unbalance]]\nnode = 2\nmagnitude = 1e-4\nphase = 90.0\n')
    r = load_rotor(tmp_path / "m.toml")
    assert r.n_nodes == 5 and r.unbalances[0].phase == pytest.approx(math.pi / 2)
    assert r.bearings[1].at(500.0)["kyy"] == pytest.approx(2e7)
    assert r.bearings[1].at(5000.0)["kxx"] == pytest.approx(2e7)  # held at the table's end
    # phase 90 deg: the force along +y at t = 0; the response rotates with it
    F = r.unbalance_force(100.0)
    assert F[8] == pytest.approx(1e-4 * 100.0**2 * 1j) and F[9] == pytest.approx(1e-4 * 100.0**2)
    s = load_rotor(tmp_path / "m.toml", {"unbalance.0.magnitude": "2e-4", "bearing.0.kxx": "2e7", "disk.0.m": "25"})
    assert s.unbalances[0].magnitude == 2e-4 and s.bearings[0].at(0)["kxx"] == 2e7 and s.disks[0].m == 25.0
    a, b = response_point(r, 300.0), response_point(s, 300.0)
    assert b.amplitude(2) != a.amplitude(2)


def _write(tmp_path, text: str, name: str = "x.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def _ross_with(tmp_path, old: str, new: str, name: str = "two_disk") -> Path:
    text = (DATA / f"{name}.toml").read_text()
    assert old in text, old
    return _write(tmp_path, text.replace(old, new, 1))


BAD_ROSS = [
    ('n = 2\nm = ', 'n = 17\nm = ', r"disk at node 17: node 17 does not exist \(nodes 0\.\.6\)"),
    ("odl = 0.05", "odl = -0.05", r"shaft element n=0: odl must be >= 0 m"),
    ("axial_force = 0", "axial_force = 1000.0", r"axial_force = 1000.0: rotorrub does not model axial force or torque"),
    ("torque = 0", "torque = 5.0", r"torque = 5.0: rotorrub does not model"),
    ("mxx = [ 0,]", "mxx = [ 2.5,]", r"mxx = \[2.5\]: rotorrub does not model bearing mass"),
    ("kzz = [ 0,]", "kzz = [ 1e6,]", r"kzz = \[1000000.0\]: rotorrub does not model axial stiffness"),
    ('["DiskElement_Disk 0"]', '["GizmoElement_Disk 0"]', r"unknown ROSS element 'GizmoElement'"),
    ('["DiskElement_Disk 0"]', '["MagneticBearingElement_Disk 0"]', r"rotorrub does not model magnetic bearings"),
    ("kxx = [ 1000000.0,]", "kxx = [ 1000000.0, 2e6,]", r"kxx has 2 values but no frequency"),
    ("kxx = [ 1000000.0,]", "kxx = [ 1000000.0,]\nwobble = 3", r"unknown key 'wobble'"),
]


@pytest.mark.parametrize("old, new, needle", BAD_ROSS, ids=[b[2][:40] for b in BAD_ROSS])
def test_bad_ross_files_are_refused_in_one_line_naming_the_field(tmp_path, old, new, needle):
    path = _ross_with(tmp_path, old, new)
    with pytest.raises(ParameterError) as exc:
        load_rotor(path)
    msg = str(exc.value)
    assert "\n" not in msg and re.search(needle, msg), msg


def test_a_speed_table_of_the_wrong_length_is_refused(tmp_path):
    path = _ross_with(tmp_path, "frequency = [ 0.0, 400.0, 800.0, 1200.0, 1600.0,]", "frequency = [ 0.0, 400.0, 800.0, 1200.0,]",
                      "tapered_overhung")
    with pytest.raises(ParameterError, match=r"\[BearingElement_Bearing 0\]: kxx has 5 values but frequency has 4"):
        load_rotor(path)


def test_cosmetic_keys_and_zero_unmodelled_values_are_ignored():
    text = (DATA / "two_disk.toml").read_text()
    assert "color" in text and "scale_factor" in text and "[parameters]" in text and "kzz = [ 0,]" in text
    assert load_rotor(DATA / "two_disk.toml").n_nodes == 7


BAD_OWN = [
    ("[[section]]\nmaterial = \"s\"\nlength = 1.0\nod = -0.05\n", r"section 0: od must be >= 0, got -0.05"),
    ("[[section]]\nmaterial = \"t\"\nlength = 1.0\nod = 0.05\n", r"section 0: material 't' is not one of"),
    ("[[section]]\nmaterial = \"s\"\nlength = 1.0\nod = 0.05\n[[disk]]\nnode = 3\nm = 1.0\n", r"disk at node 3: node 3 does not exist"),
    ("[[section]]\nmaterial = \"s\"\nlength = 1.0\nod = 0.05\n[[bearing]]\nnode = 0\nfrequency = [0.0, 10.0]\nkxx = [1.0, 2.0, 3.0]\n",
     r"bearing 0: kxx has 3 values but frequency has 2"),
    ("[[section]]\nmaterial = \"s\"\nlength = 1.0\nod = 0.05\n[[unbalance]]\nnode = 9\nmagnitude = 1e-4\n", r"unbalance at node 9: node 9 does not exist"),
    ("[[section]]\nmaterial = \"s\"\nlength = 1.0\nod = 0.05\nbore = 0.01\n", r"section 0: unknown key 'bore'"),
]


@pytest.mark.parametrize("body, needle", BAD_OWN, ids=[b[1][:40] for b in BAD_OWN])
def test_bad_own_files_are_refused(tmp_path, body, needle):
    path = _write(tmp_path, '[[material]]\nname = "s"\nrho = 7800.0\nE = 2e11\nG = 8e10\n' + body)
    with pytest.raises(ParameterError) as exc:
        load_rotor(path)
    assert "\n" not in str(exc.value) and re.search(needle, str(exc.value)), str(exc.value)


def test_machine_file_errors_and_set_errors(tmp_path):
    m = _write(tmp_path, 'rotor = "missing.toml"\n', "m.toml")
    with pytest.raises(ParameterError, match=r"rotor = 'missing.toml': file .* not found \(a relative path is read from the machine file's folder\)"):
        load_rotor(m)
    m = _write(tmp_path, 'rotor = "fe-two-disk"\nrubs = 1\n', "m2.toml")
    with pytest.raises(ParameterError, match=r"unknown key 'rubs' in a machine file"):
        load_rotor(m)
    m = _write(tmp_path, 'rotor = "fe-two-disk"\nrub = 1\n', "m3.toml")  # rub is a machine's key
    with pytest.raises(ParameterError, match=r"rub must be \[\[rub\]\] tables"):
        load_machine(m)
    with pytest.raises(ParameterError, match=r"^unbalance.5.magnitude: the rotor has 2 unbalances"):
        load_rotor("fe-two-disk", {"unbalance.5.magnitude": "1"})
    with pytest.raises(ParameterError, match=r"^ks: unknown key for a finite-element rotor"):
        load_rotor("fe-two-disk", {"ks": "1"})


def test_parameter_loader_recognises_fe_files():
    with pytest.raises(ParameterError, match=r"a ROSS rotor file, not a parameter file of the Jeffcott rotor; the commands that take finite-element rotors read it with --params"):
        load_params(DATA / "two_disk.toml")


def test_ucs_map_and_response_peaks():
    r = load_rotor("fe-two-disk")
    ucs = ucs_map(r, np.logspace(5, 9, 9))
    assert np.all(np.diff(ucs.speeds[:, 0]) > 0)  # stiffer bearings, higher critical speeds
    # soft bearings: the first forward critical is near the rigid-body bounce on the springs
    k = 1e4
    first = undamped_critical_speeds(r, k)[0][0]
    assert first == pytest.approx(math.sqrt(2 * k / r.mass), rel=0.05)
    res = unbalance_response(r, np.arange(20.0, 1500.0, 5.0), operating=(400.0, 500.0))
    pk = res.peaks[2]
    assert pk and all(p.separation_margin is not None for p in pk)
    af = [p for p in pk if p.amplification_factor is not None]
    assert af
    d = res.to_dict()
    assert set(d["points"][0]["amplitude"]) == {str(i) for i in range(7)}


def test_undamped_critical_speeds_are_the_campbell_crossings_of_the_undamped_rotor():
    """The synchronous eigenproblem K v = W^2 (M - i G) v against the 1X crossings of the undamped rotor's Campbell diagram
    (forward and backward, gyroscopic overhung disk): to 1e-8."""
    from dataclasses import replace

    from rotorrub.rotor.fe.assembly import Bearing, FERotor

    r = load_rotor("fe-overhung")
    k = 2e7
    und = FERotor(tuple(replace(e, alpha=0.0, beta=0.0) for e in r.elements), r.disks,
                  tuple(Bearing(b.n, {"kxx": (k,), "kyy": (k,)}) for b in r.bearings), (), "undamped")
    ucs = undamped_critical_speeds(r, k)
    crossings = campbell(und, np.arange(10.0, 3000.0, 10.0)).critical
    assert len(crossings) == 5
    for c, (w, whirl) in zip(crossings, ucs, strict=False):
        assert c.speed == pytest.approx(w, rel=1e-8) and c.whirl == whirl
