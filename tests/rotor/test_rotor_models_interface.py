"""The rotor-model interface (rotorrub.rotor.models.model): the layout it states is the one the kernels compute."""

from __future__ import annotations

import numpy as np
import pytest

from rotorrub.rotor.models.model import (
    BEARING,
    DISK,
    RIGID_STATOR,
    STATOR,
    STATOR_DYNAMICS,
    initial_state,
    rotor_model,
    rotor_system,
)
from rotorrub.rotor.params import ParameterError, load_params


def test_the_jeffcott_models_layout():
    assert RIGID_STATOR.states == ("x1", "dx1", "y1", "dy1", "x2", "dx2", "y2", "dy2")
    assert STATOR_DYNAMICS.states == RIGID_STATOR.states + ("xs", "dxs", "ys", "dys")
    assert list(RIGID_STATOR.stations) == [DISK, BEARING] and RIGID_STATOR.stator is None
    assert list(STATOR_DYNAMICS.stations) == [DISK, BEARING, STATOR]
    s = STATOR_DYNAMICS.stations[STATOR]
    assert (s.x, s.dx, s.y, s.dy) == (8, 9, 10, 11) and s.positions == [8, 10]
    assert RIGID_STATOR.units[:2] == ("h", "h/rad")
    assert rotor_model(load_params("paper-rigid")) is RIGID_STATOR
    assert rotor_model(load_params("paper-stator")) is STATOR_DYNAMICS


@pytest.mark.parametrize("model", [RIGID_STATOR, STATOR_DYNAMICS])
def test_pinned_and_free_states(model):
    assert model.pinned("rigid") == (4, 5, 6, 7) and model.pinned("oil-film") == ()
    assert model.free("oil-film") == list(range(model.n_states))
    free = model.free("rigid")
    assert free == [i for i in range(model.n_states) if i not in (4, 5, 6, 7)]
    # Stations indexed into the free states point at the same states as in the full vector.
    for reduced, full in zip(model.free_stations("rigid"), model.moving_stations("rigid"), strict=True):
        assert reduced.name == full.name and [free[i] for i in reduced.indices] == list(full.indices)
    starts = np.ones((3, model.n_states))
    model.hold_pinned(starts, "rigid")
    assert np.all(starts[:, 4:8] == 0.0) and np.all(np.delete(starts, [4, 5, 6, 7], axis=1) == 1.0)


@pytest.mark.parametrize("preset", ["paper-rigid", "paper-stator"])
def test_the_model_agrees_with_its_compiled_system(preset):
    """Names, the pinned journal's zero derivatives and the contact event are the kernels' own."""
    from rotorrub.rotor.models.rotor import EVENT_CONTACT

    params = load_params(preset, bearing="rigid")
    model = rotor_model(params)
    system = rotor_system(params, 300.0)
    assert system.state_names == model.states and system.n_states == model.n_states
    assert model.contact_event == EVENT_CONTACT
    y = np.linspace(0.1, 0.9, model.n_states)
    out = np.empty(model.n_states)
    system.rhs(0.0, y, system.p, out)
    assert np.all(out[list(model.pinned(params.bearing))] == 0.0)
    # The contact switching function is r^2 - 1 of the disk relative to the stator (docs/model.md section 3).
    g = np.empty(system.n_events)
    system.events(0.0, y, system.p, g)
    dx, dy = model.rub_offset(y)
    assert g[model.contact_event] == pytest.approx(dx * dx + dy * dy - 1.0)


def test_initial_state_checks_and_pins():
    p = load_params("paper-rigid", bearing="rigid")
    y = initial_state(p, np.arange(8.0))
    assert np.all(y[4:8] == 0.0) and y[0] == 0.0 and y[1] == 1.0
    with pytest.raises(ParameterError, match="expected 8 values"):
        initial_state(p, np.zeros(12))
    oil = load_params("paper-rigid")
    j = rotor_model(oil).stations[BEARING]
    y = np.zeros(8)
    y[j.x] = 2 * oil.c / oil.h
    with pytest.raises(ParameterError, match="outside the bearing clearance"):
        initial_state(oil, y)
