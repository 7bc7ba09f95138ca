"""Rotor models: their state layout (:mod:`.model`, no compiled code) and their forces and compiled right-hand sides.

The compiled kernels load on first use of their names, so that reading a
model's layout (:func:`rotor_model`) loads none.

A new rotor model goes here: its compiled functions with the
:class:`~rotorrub.dynamics.system.System` signatures, and one more
:class:`RotorModel` instance (states, units, stations, pinned states,
clearances, contact event, builder) returned by :func:`rotor_model` for its
parameters. The jobs above read everything they need from the model.
A new finite-element rotor or machine needs no code here: it is a file
(:mod:`rotorrub.rotor.fe.machine`, packaged in ``rotor/fe/presets/``).
"""

from importlib import import_module

from .model import BEARING, DISK, RIGID_STATOR, STATOR, STATOR_DYNAMICS, RotorModel, Station, rotor_model, rotor_system

_LAZY = {
    "film_force": "rotorrub.rotor.models.oil_film",
    "film_force_jac": "rotorrub.rotor.models.oil_film",
    "rub_force": "rotorrub.rotor.models.rub",
}

__all__ = ["BEARING", "DISK", "RIGID_STATOR", "STATOR", "STATOR_DYNAMICS", "RotorModel", "Station", "film_force",
           "film_force_jac", "rotor_model", "rotor_system", "rub_force"]


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(import_module(_LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
