"""Run-up and coast-down: the rotor through a speed profile, order tracking, full spectra.

``rotorrub.runup(params, profile)`` integrates (:mod:`.run`); profiles are in
:mod:`.profiles`; the per-revolution order tracking in :mod:`.tracking`; the
full and short-time spectra (generic) in :mod:`.spectra`; the result object
in :mod:`.result`. Compiled model: :mod:`rotorrub.rotor.models.runup`.

The profiles import without compiling anything (the command line checks
them before the kernels load); the driver loads with the first use.
"""

import sys
from importlib import import_module
from types import ModuleType

from .profiles import Constant, Exponential, Linear, Profile, Table

_LAZY = {"runup": ".run", "run_runup": ".run", "settled_start": ".run", "RunupResult": ".result"}

__all__ = ["Constant", "Exponential", "Linear", "Profile", "RunupResult", "Table", "run_runup", "runup", "settled_start"]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'rotorrub.runup' has no attribute {name!r}")


class _CallableModule(ModuleType):
    """``rotorrub.runup(...)`` calls :func:`.run.runup` whether the name resolves to this
    package (any ``import rotorrub.rotor.runup...`` sets it on the parent package) or to the
    function (the package root's lazy export)."""

    def __call__(self, *args, **kwargs):
        return import_module(".run", __name__).runup(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
