"""Calls into a system's compiled functions, with direct calls for built-in models.

Generic systems arrive as first-class function values (see
:mod:`rotorrub.system`): one compiled integrator serves them all, but each
call through a function value costs ~35 ns more than a direct call, because
the compiler must treat it as opaque. The rotor right-hand side runs about
six times per step, so for the built-in models (``System.builtin``) the
integrator calls the model's functions directly; the branch on ``kind`` is
the same every time and costs nothing measurable.
"""

from __future__ import annotations

from .._jit import jit
from ..models.rotor import rotor_contact_event, rotor_jac, rotor_monitor, rotor_rhs
from ..system import BUILTIN_ROTOR


@jit(inline="always")
def call_rhs(kind, rhs, t, y, p, out):
    if kind == BUILTIN_ROTOR:
        rotor_rhs(t, y, p, out)
    else:
        rhs(t, y, p, out)


@jit(inline="always")
def call_jac(kind, jac, t, y, p, J, dfdt):
    if kind == BUILTIN_ROTOR:
        rotor_jac(t, y, p, J, dfdt)
    else:
        jac(t, y, p, J, dfdt)


@jit(inline="always")
def call_event(kind, event, t, y, p):
    if kind == BUILTIN_ROTOR:
        return rotor_contact_event(t, y, p)
    return event(t, y, p)


@jit(inline="always")
def call_monitor(kind, monitor, t, dt, y_old, y_new, p, acc, record):
    if kind == BUILTIN_ROTOR:
        return rotor_monitor(t, dt, y_old, y_new, p, acc, record)
    return monitor(t, dt, y_old, y_new, p, acc, record)
