"""The oil-whirl cycle of the autonomous rotor, followed from its Hopf point: character and fold."""

import json
import os

import numpy as np
import pytest

import rotorrub
import rotorrub.rotor.linear as lin
from commandline import interrupted_when_under_way, under_way_script
from rotorrub.rotor.models.rotor import ACC_MAX_RADIUS
from rotorrub.rotor.whirl import rotor_whirl

CAL = "paper-rigid-calibrated"


def test_whirl_cycle_from_the_hopf_point_is_subcritical_as_simulated_and_folds():
    p = rotorrub.load_params(CAL)
    threshold = lin.campbell(p, np.arange(1600.0, 1801.0, 100.0)).threshold
    assert threshold.speed == pytest.approx(1719.5, abs=0.05)
    r = rotor_whirl(p, threshold=threshold.speed, start=300.0, to=2500.0)
    h, br = r.hopf, r.branch
    # The Hopf point of the model's own right-hand side is the linear threshold (refined there to 0.01 rad/s),
    # whirling at the linear analysis' frequency ratio (tau is speed * t: omega is a multiple of the running speed).
    assert h.located and abs(h.value - threshold.speed) < 0.01
    assert h.omega == pytest.approx(0.270, abs=5e-4)
    # Character three ways: the first Lyapunov coefficient, the side the branch leaves to, the simulation.
    simulated = lin.hopf_character(p, threshold.speed)
    assert h.l1 > 0 and h.kind == "subcritical" and br.character == "subcritical" and simulated.kind == "subcritical"
    first = br.points[0]
    assert first.value < h.value and lin.modal_point(p.replace(em=0.0, r0=0.0), first.value).stable
    assert not first.stable  # the cycle beside the stable equilibrium is unstable (the basin boundary)
    # The unstable cycle grows towards lower speeds until it rubs, and folds there onto the stable whirl orbit
    # that coexists with the stable equilibrium (the hysteresis the simulation sees 2 % below the threshold).
    kinds = [b.kind for b in br.bifurcations]
    assert "fold" in kinds and "grazing" in kinds
    fold = next(b for b in br.bifurcations if b.kind == "fold")
    graze = next(b for b in br.bifurcations if b.kind == "grazing")
    assert fold.located and 900.0 < fold.value < 1100.0 and fold.value < graze.value < threshold.speed
    after = [pt for pt in br.points if pt.amplitude > br.points[0].amplitude and pt.value > fold.value + 1.0
             and pt.acc[ACC_MAX_RADIUS] > 1.0]
    assert after and all(pt.stable for pt in after)
    below = (1 - simulated.below) * threshold.speed
    assert any(pt.stable and abs(pt.value - below) < 200 for pt in after) and simulated.amplitude_below > 0.1
    assert br.status == "ok" and br.values[-1] == pytest.approx(2500.0)
    summary = json.loads(json.dumps(r.summary()))
    assert summary["character"] == "subcritical" and summary["hopf"]["kind"] == "subcritical"
    assert [b["kind"] for b in summary["bifurcations"]] == kinds


def test_film_alone_whirl_is_subcritical_too():
    # h = 1 cm keeps the disk off the stator: the film alone decides, and tests/rotor/test_linear.py's simulation
    # finds it subcritical as well. Here l1 needs its steps below the bearing clearance (0.005 h): the adaptive step.
    p = rotorrub.load_params(CAL).replace(h=1e-2)
    r = rotor_whirl(p, threshold=1719.525, start=1500.0, to=1800.0, max_points=4)
    assert abs(r.hopf.value - 1719.525) < 0.01 and r.hopf.l1 > 0
    assert r.hopf.kind == "subcritical" and r.branch.character == "subcritical"
    assert all(pt.value < r.hopf.value and not pt.stable for pt in r.branch.points)


def test_whirl_command_json_text_and_figure(tmp_path, capsys):
    from commandline import run

    from rotorrub.files.outputs import written_by_rotorrub

    fig = tmp_path / "w.png"
    code, out, err = run(capsys, "whirl", "--preset", CAL, "--from", "1500", "--to", "1800", "--max-points", "5",
                         "--out", str(fig), "--json", "--quiet")
    assert code == 0, err
    s = json.loads(out)
    assert s["hopf"]["kind"] == "subcritical" and s["character"] == "subcritical" and s["hopf"]["l1"] > 0
    assert abs(s["hopf"]["value"] - s["threshold"]) < 0.01 and abs(s["hopf"]["omega"] - 0.270) < 5e-4
    pts = s["points"]
    assert len(pts) == 5 and all(pt["speed"] < s["hopf"]["value"] and not pt["stable"] for pt in pts)
    # tau is speed * t: the cycle's frequency 2 pi / period is a multiple of the running speed, the Hopf omega at its start
    assert abs(pts[0]["frequency"] - s["hopf"]["omega"]) < 1e-3 and "em = r0 = 0" in err
    assert fig.stat().st_size > 0 and written_by_rotorrub(fig)
    # The same run as text: the Hopf point and the branch, the figure replaced (rotorrub wrote it).
    code, out, err = run(capsys, "whirl", "--preset", CAL, "--from", "1500", "--to", "1800", "--max-points", "3",
                         "--out", str(fig), "--quiet")
    assert code == 0, err
    assert "Hopf point at 1719.5" in out and "(subcritical)" in out and "it bends subcritical" in out, out


def test_whirl_command_keeps_a_user_file_and_answers_ctrl_c(tmp_path, capsys, monkeypatch):
    from commandline import run

    mine = tmp_path / "mine.png"
    mine.write_bytes(b"my own figure")
    code, out, err = run(capsys, "whirl", "--preset", CAL, "--from", "1500", "--to", "1800", "--out", str(mine))
    assert code == 2 and "--out: will not replace" in err and len(err.strip().splitlines()) == 1, err
    assert mine.read_bytes() == b"my own figure"
    # An interval below the threshold (the equilibrium stable throughout): one line naming the interval.
    code, out, err = run(capsys, "whirl", "--preset", CAL, "--from", "300", "--to", "1000", "--quiet")
    assert code == 2 and "--from/--to: no stability threshold in the speeds analysed (300 .. 1000 rad/s)" in err, err

    import rotorrub.rotor.whirl as whirl_module

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(whirl_module, "run_whirl", interrupted)
    code, out, err = run(capsys, "whirl", "--preset", CAL, "--from", "1500", "--to", "1800", "--json", "--quiet")
    assert code == 130 and "rotorrub: interrupted" in err
    doc = json.loads(out)
    assert doc["status"] == "interrupted" and doc["command"] == "whirl" and (doc["from"], doc["to"]) == (1500.0, 1800.0)


SAY_WHEN_UNDER_WAY = under_way_script("rotorrub.dynamics.orbits.cycle_map", 20)


@pytest.mark.skipif(os.name != "posix", reason="SIGINT to a child process")
def test_ctrl_c_stops_the_whirl_command_under_way(tmp_path):
    """A real SIGINT once the cycle's shooting runs are under way: one line, exit 130, the --json object, no figure."""
    fig = tmp_path / "w.png"
    code, out, err = interrupted_when_under_way(SAY_WHEN_UNDER_WAY, "whirl", "--preset", CAL, "--from", "300", "--to",
                                                "2500", "--out", str(fig), "--json", "--quiet")
    assert code == 130, (err, out[-500:])
    assert "rotorrub: interrupted" in err and "Traceback" not in err
    doc = json.loads(out)
    assert doc["status"] == "interrupted" and doc["command"] == "whirl" and (doc["from"], doc["to"]) == (300.0, 2500.0)
    assert not fig.exists()
