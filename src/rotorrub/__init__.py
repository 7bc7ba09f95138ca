"""rotorrub: nonlinear dynamics of a rub-impact rotor-disk-bearing system.

Layers, data flowing one way (ARCHITECTURE.md; tests/test_architecture.py
checks them): ``dynamics`` (the generic library: any System) and ``files``
(the one writer, the stores) -> ``rotor`` (the application: ``params``,
``models``, ``specs``, the jobs, ``plots``) -> ``sweeps`` -> ``reproduce``
-> ``cli``. Every job is a spec ``FooSpec`` (``rotorrub.rotor.specs``), its
runner ``run_foo(params, spec)``, one keyword form (``rotorrub.simulate``,
``rotorrub.rotor_orbit``, ``rotorrub.campbell``, ...; every rotor job's is
exported here) and a result ``FooResult``; ``progress=`` is
one type everywhere (:mod:`rotorrub.rotor.progress`). ``dir(rotorrub)``
lists the exports.

The compiled layers load on first use (``rotorrub.simulate`` and friends), so
that ``import rotorrub`` and the parameter layer stay instant and the command
line can say when the compiler runs.
"""

from importlib import import_module

from .version import __version__

from .rotor.params import ParameterError, Params, load_params, preset_names  # noqa: E402

_LAZY = {
    "simulate": "rotorrub.rotor.simulation",
    "SimulationResult": "rotorrub.rotor.simulation",
    "sweep": "rotorrub.sweeps",
    "max_lyapunov": "rotorrub.dynamics.lyapunov",
    "rotor_lyapunov": "rotorrub.rotor.exponents",
    "reproduce": "rotorrub.reproduce",
    "rotor_orbit": "rotorrub.rotor.orbits",
    "rotor_branch": "rotorrub.rotor.orbits",
    "rotor_whirl": "rotorrub.rotor.whirl",
    "rotor_basins": "rotorrub.rotor.basins",
    "rotor_fractions": "rotorrub.rotor.basins",
    "campbell": "rotorrub.rotor.linear",
    "unbalance_response": "rotorrub.rotor.linear",
}
# Packages exported as themselves: ``rotorrub.runup`` is callable (``rotorrub.runup(params, profile)``)
# and holds its profiles (``rotorrub.runup.Linear``), whichever is touched first.
_LAZY_MODULES = {"runup": "rotorrub.rotor.runup"}

__all__ = [
    "ParameterError",
    "Params",
    "SimulationResult",
    "__version__",
    "campbell",
    "load_params",
    "max_lyapunov",
    "preset_names",
    "reproduce",
    "rotor_basins",
    "rotor_branch",
    "rotor_fractions",
    "rotor_lyapunov",
    "rotor_orbit",
    "rotor_whirl",
    "runup",
    "simulate",
    "sweep",
    "unbalance_response",
]


def __dir__() -> list[str]:
    """What ``rotorrub`` exports (``__all__``, the lazy names included) and the module's own dunders;
    not the submodules and helpers an import leaves in the namespace."""
    dunders = [k for k in globals() if k.startswith("__") and k.endswith("__")]
    return sorted(set(__all__) | set(dunders))


def __getattr__(name: str):
    if name in _LAZY_MODULES:
        return import_module(_LAZY_MODULES[name])
    if name in _LAZY:
        value = getattr(import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'rotorrub' has no attribute {name!r}")
