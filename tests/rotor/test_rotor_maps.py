"""The discrete-map protocol (rotorrub.dynamics.maps) against closed forms: monodromy matrices and return maps. (on the rotor)"""

from __future__ import annotations

import numpy as np
import pytest


# --------------------------------------------------------------- the rotor's section keeps its own events
def _rotor_section_run(p, speed, periods, n_points):
    from rotorrub.dynamics.integrate import Dopri5, integrate
    from rotorrub.dynamics.section import section_output
    from rotorrub.rotor.models import rotor_system

    system = rotor_system(p, speed)
    solver = Dopri5(rtol=1e-8, atol=1e-10)
    plain = integrate(system, np.zeros(system.n_states), solver, transient=0, periods=periods)
    section = section_output(system, normal=np.eye(system.n_states)[1], offset=0.0, direction=-1, n_points=n_points)
    with_section = integrate(system, np.zeros(system.n_states), solver, transient=0, periods=periods, output=section)
    return system, plain, with_section, with_section.crossing_y



def test_a_section_of_the_rotor_keeps_contact_location_and_diagnostics():
    """Adding the plane dx1/dtau = 0 (x1's turning points) as a section leaves the rotor's contact event and monitor in place.

    With the uncalibrated paper-rigid bearing the disk rubs at 361 rad/s: the
    contact time, the largest |r|/h and the journal's largest eccentricity the
    rotor's monitor records must agree with the plain run's (the section only
    adds step ends), and every recorded crossing lies on the plane.
    """
    from rotorrub.rotor.models.rotor import ACC_CONTACT_TIME, ACC_MAX_RADIUS
    from rotorrub.rotor.params import load_params

    p = load_params("paper-rigid")
    system, plain, sec, points = _rotor_section_run(p, 361.0, periods=30, n_points=10_000)
    assert plain.status == "ok" and sec.status == "ok"
    assert plain.acc[ACC_CONTACT_TIME] > 0.0 and plain.acc[ACC_MAX_RADIUS] > 1.0  # the disk rubs in this run
    np.testing.assert_allclose(sec.acc, plain.acc, rtol=1e-4)
    # Steps still end on the contact surface (event 0) with the plane (event 1) added.
    assert sec.n_events >= plain.n_events > 0
    assert set(np.unique(sec.crossing_event)) == {system.n_events}
    assert points.shape[0] >= 30 and np.abs(points[:, 1]).max() < 1e-6
    np.testing.assert_allclose(sec.y_final, plain.y_final, rtol=1e-5, atol=1e-7)



def test_a_section_of_the_rotor_still_reports_the_bearing_failure():
    from rotorrub.rotor.params import load_params

    p = load_params("paper-rigid", max_eccentricity=0.5)
    _, plain, sec, _ = _rotor_section_run(p, 255.0, periods=5, n_points=10_000)
    assert plain.status == sec.status == "bearing-failure"
    assert sec.t_fail == pytest.approx(plain.t_fail, rel=1e-6)

