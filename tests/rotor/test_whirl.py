"""The oil-whirl cycle of the autonomous rotor, followed from its Hopf point: character and fold."""

import json

import numpy as np
import pytest

import rotorrub
import rotorrub.rotor.linear as lin
from rotorrub.rotor.models.rotor import ACC_MAX_RADIUS
from rotorrub.rotor.whirl import whirl_cycles

CAL = "paper-rigid-calibrated"


def test_whirl_cycle_from_the_hopf_point_is_subcritical_as_simulated_and_folds():
    p = rotorrub.load_params(CAL)
    threshold = lin.campbell(p, np.arange(1600.0, 1801.0, 100.0)).threshold
    assert threshold.speed == pytest.approx(1719.5, abs=0.05)
    r = whirl_cycles(p, threshold=threshold.speed, bounds=(300.0, 2500.0))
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
    r = whirl_cycles(p, threshold=1719.525, bounds=(1500.0, 1800.0), max_points=4)
    assert abs(r.hopf.value - 1719.525) < 0.01 and r.hopf.l1 > 0
    assert r.hopf.kind == "subcritical" and r.branch.character == "subcritical"
    assert all(pt.value < r.hopf.value and not pt.stable for pt in r.branch.points)
