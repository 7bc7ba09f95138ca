"""The generic dynamical-systems library: flows and maps, integration, orbits, exponents, sections, basins.

One notion of a system (:mod:`.maps`): a :class:`Flow` (``f(t, y, p)`` in
numpy, compiled here, or a compiled :class:`~.system.System`; autonomous or
forced), its :class:`StroboscopicMap` and :class:`SectionMap`, an
:class:`ExplicitMap`; every estimator below takes it, or its keyword form
(``f, y0, p, period=`` / ``discrete=True``, sorted out by
:func:`dynamical_system`).

>>> import numpy as np, rotorrub.dynamics as rd
>>> lorenz = lambda t, y, p: np.array([p[0] * (y[1] - y[0]), y[0] * (p[1] - y[2]) - y[1], y[0] * y[1] - p[2] * y[2]])
>>> rd.max_lyapunov(rd.Flow(lorenz, [1.0, 1.0, 1.0], [10.0, 28.0, 8 / 3]), t_total=1000.0, t_transient=50.0).mle  # ~0.91

A new estimator goes here: a function of a :class:`Flow` or a map (its
keyword form through :func:`dynamical_system`), exported below and tested
in ``tests/dynamics/`` on a system with a known answer; it never learns
about the rotor. A new integration method goes into :mod:`.integrate`.

The names load on first use (module ``__getattr__``): importing this
package, or :mod:`rotorrub.errors` (which imports :mod:`.errors`), loads
neither numba nor a compiled kernel.
"""

from importlib import import_module

_LAZY = {
    "integrate": ".integrate",
    "integrate_in_chunks": ".integrate.chunks",
    "Output": ".integrate.output",
    "Settle": ".integrate.settle",
    "Auto": ".integrate.solvers",
    "Dop853": ".integrate.solvers",
    "Dopri5": ".integrate.solvers",
    "RK4": ".integrate.solvers",
    "Rodas": ".integrate.solvers",
    "System": ".system",
    "Flow": ".maps",
    "StroboscopicMap": ".maps",
    "SectionMap": ".maps",
    "ExplicitMap": ".maps",
    "MapStep": ".maps",
    "dynamical_system": ".maps",
    "monodromy": ".maps",
    "find_orbit": ".orbits",
    "continue_branch": ".orbits",
    "continue_curve": ".orbits",
    "find_limit_cycle": ".orbits",
    "continue_cycle": ".orbits",
    "locate_hopf": ".orbits",
    "continue_from_hopf": ".orbits",
    "max_lyapunov": ".lyapunov",
    "map_lyapunov": ".lyapunov",
    "poincare_section": ".section",
    "assign": ".basins",
    "MapperSettings": ".basins",
    "continue_fractions": ".basins",
    "classify_motion": ".classify",
    "poincare_period": ".classify",
    "ParameterError": ".errors",
}

__all__ = sorted(_LAZY)


def __getattr__(name: str):
    if name not in _LAZY:
        raise AttributeError(f"module 'rotorrub.dynamics' has no attribute {name!r}")
    module = import_module(_LAZY[name], __name__)
    # "integrate" is the integration layer itself (a callable module); the rest are names inside their modules.
    value = module if name == "integrate" else getattr(module, name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    """What the library exports (``__all__``) and the module's dunders; not the submodules an import leaves here."""
    return sorted(set(__all__) | {k for k in globals() if k.startswith("__") and k.endswith("__")})
