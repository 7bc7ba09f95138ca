"""Run-ups of finite-element machines: `rotorrub runup --preset fe-...`, order tracking at a node.

References, each independent of the machine's run-up model (rotorrub.rotor.models.fe_runup):
(1) the paper's Jeffcott rotor (the compiled `paper-rigid` run-up, models/runup.py) against the same rotor written
    as a machine (fe-paper-rigid) over the same profile, rubbing and accelerating;
(2) part 1's steady linear unbalance response (rotorrub.rotor.fe.linear) against a slow run-up through the first
    critical of a machine without rub: the run-up's 1X approaches it as the rate falls;
(3) bad input refused in one line, exit 2.
"""

from __future__ import annotations

import dataclasses
import json
from importlib.resources import files
from pathlib import Path

import numpy as np
import pytest

from rotorrub.rotor.fe.files import load_machine
from rotorrub.rotor.fe.linear import response_point
from rotorrub.rotor.runup import Linear
from rotorrub.rotor.runup.run import runup

from commandline import own_lines, run


# ---- (1) the Jeffcott rotor as a machine, through the command ---------------------------------------------------


def _with_dynamic_stator(tmp_path) -> Path:
    """fe-paper-rigid with paper-stator's stator (Table 2) on its rub station."""
    text = (files("rotorrub.rotor.fe") / "presets" / "fe-paper-rigid.toml").read_text()
    assert text.count('stator = "rigid"') == 1
    f = tmp_path / "fe-paper-stator.toml"
    f.write_text(text.replace('stator = "rigid"', "[rub.stator]\nmass = 10.0\nstiffness = 7.5e6\ndamping = 2100.0"))
    return f


@pytest.mark.parametrize("jeffcott", ["paper-rigid", "paper-stator"])
def test_paper_machine_runup_gives_the_jeffcott_runup(capsys, tmp_path, jeffcott):
    # 200 -> 260 rad/s at 200 rad/s^2: the rotor starts rubbing at once and the angular acceleration is large
    # (W'/W^2 = 0.005), so the tangential unbalance and the -a q' terms both count; paper-stator adds the
    # stator's dynamics and weight.
    common = ["--from", "200", "--to", "260", "--rate", "200", "--rtol", "1e-9", "--atol", "1e-11", "--json", "--quiet"]
    machine = ["--preset", "fe-paper-rigid"] if jeffcott == "paper-rigid" else ["--params", str(_with_dynamic_stator(tmp_path))]
    code, stdout, err = run(capsys, "runup", *machine, *common, "--data", str(tmp_path / "fe.nc"))
    assert code == 0, err
    fe = json.loads(stdout)
    code, stdout, err = run(capsys, "runup", "--preset", jeffcott, *common)
    assert code == 0, err
    jeff = json.loads(stdout)
    assert fe["node"] == 1 and "fe-paper" in fe["machine"]  # the first rub station's node, the disk
    assert fe["status"] == jeff["status"] == "ok" and fe["revolutions"] == jeff["revolutions"] > 5
    assert jeff["rub_intervals"] and len(fe["rub_intervals"]) == len(jeff["rub_intervals"])
    peak = jeff["max_amplitude"]
    # The journal: node 0 of the machine, x2 of the Jeffcott rotor (both films, by symmetry).
    for key in ("amplitude_1x", "amplitude_2x", "journal_amplitude_1x", "journal_eccentricity", "rub_fraction", "speed"):
        a = np.array([row[key] for row in fe["tracking"]], dtype=float)
        b = np.array([row[key] for row in jeff["tracking"]], dtype=float)
        scale = peak if "amplitude" in key else 1.0
        assert np.max(np.abs(a - b)) < 1e-6 * scale, key
    assert fe["max_relative_radius"] == pytest.approx(jeff["max_relative_radius"], abs=1e-6)
    assert fe["speed_at_max"] == pytest.approx(jeff["speed_at_max"], abs=1e-9)
    assert (tmp_path / "fe.nc").stat().st_size > 0


# ---- (2) a slow run-up without rub through the first critical: the steady linear response -------------------------


def test_slow_runup_through_the_first_critical_approaches_the_linear_response():
    # fe-two-disk (no rub, no film) with its bearings' damping raised as tests/rotor/test_fe_machine.py does, so that
    # its start transient dies; a cut-off of 3000 rad/s keeps the run short (the reduced model is the reference's
    # rotor: the linear response below is of the full rotor).
    sets = {f"bearing.{i}.{c}": "2e4" for i in (0, 1) for c in ("cxx", "cyy")}
    m = load_machine("fe-two-disk", {**sets, "cutoff": "3000"})
    errors = {}
    for rate in (2.0, 0.5):
        r = runup(m, Linear(60.0, 120.0, rate=rate), node="2")
        assert r.status == "ok"
        tr = r.tracking
        w, amp = tr["speed"], tr["amplitude_1x"]
        lin = np.array([response_point(m.nonlinear_rotor, float(v)).amplitude(2) for v in w])
        k = int(np.argmax(lin))
        assert 0 < k < w.size - 1 and lin[k] > 3 * lin[0]  # the run passes through the critical's peak
        errors[rate] = np.max(np.abs(amp - lin)) / lin[k]
        if rate == 0.5:
            assert errors[rate] < 0.005
            assert abs(w[int(np.argmax(amp))] - w[k]) < 1.0  # the peak where the steady response has it
            other = dataclasses.replace(r, node="0")  # another node (a bearing), from the same run
            lin0 = np.array([response_point(m.nonlinear_rotor, float(v)).amplitude(0) for v in w])
            assert np.max(np.abs(other.tracking["amplitude_1x"] - lin0)) < 0.005 * lin0.max()
            assert np.max(np.abs(lin0 - lin)) > 0.05 * lin[k]  # node 0 is not node 2
    # Approaching: four times slower, the lag behind the steady response at least halves.
    assert errors[0.5] < 0.5 * errors[2.0], errors


# ---- (3) bad input --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("args, message", [
    (["--preset", "fe-two-disk-rub", "--node", "5"], "--node: unknown node '5'; the nodes of preset fe-two-disk-rub with a lateral state are 0, 2, 3, 4, 6"),
    (["--preset", "fe-two-disk-rub", "--node", "disk"], "--node: unknown node 'disk'"),
    (["--preset", "paper-rigid", "--node", "1"], "--node: belongs to finite-element machines"),
    (["--preset", "fe-two-disk-rub", "--set", "rub.0.clearance=0"], "rub.0.clearance: must be > 0"),
    (["--preset", "fe-two-disk-rub", "--kind", "centreline", "--out", "x.png"], "--kind centreline: the machine has no oil-film journal"),
])
def test_bad_input_to_runup_on_a_machine(capsys, args, message):
    code, stdout, err = run(capsys, "runup", "--from", "60", "--to", "120", "--rate", "20", *args)
    lines = own_lines(err)
    assert code == 2 and len(lines) == 1 and message in lines[0], err
