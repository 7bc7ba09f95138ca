"""Events as a list and the output specification (rotorrub.dynamics.integrate.output), against closed forms. (on the rotor)"""

from __future__ import annotations

import numpy as np

from rotorrub.dynamics.integrate import Crossing, Dopri5, Output, integrate


def test_the_rotor_contact_event_is_recorded_on_the_clearance_circle():
    """The rotor's own event 0: each recorded entry into contact lies on |r| = h, the rub clearance (lengths are in h)."""
    from rotorrub.rotor.models import rotor_system
    from rotorrub.rotor.models.rotor import EVENT_CONTACT
    from rotorrub.rotor.params import load_params

    p = load_params("paper-rigid")
    system = rotor_system(p, 361.0)
    tr = integrate(system, np.zeros(system.n_states), Dopri5(rtol=1e-8, atol=1e-10), transient=0, periods=30,
                   output=Output(crossings=(Crossing(EVENT_CONTACT, direction=+1),)))
    assert tr.ok
    t, y = tr.crossings(EVENT_CONTACT)
    assert t.size > 5  # the disk rubs at 361 rad/s
    np.testing.assert_allclose(np.hypot(y[:, 0], y[:, 2]), 1.0, rtol=1e-9)
    outward = y[:, 0] * y[:, 1] + y[:, 2] * y[:, 3]  # d(r^2)/dtau / 2 > 0 on entry
    assert (outward > 0).all()

