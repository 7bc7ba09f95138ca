"""The rotor application: the paper's rub-impact rotor on the generic :mod:`rotorrub.dynamics` library.

``params`` (TOML presets with units, validation, nondimensionalisation) ->
``models`` (the compiled right-hand sides of the rotor models, each behind
the one rotor-model interface) -> ``specs`` (validated job specs, import-cheap)
-> the jobs: ``simulation``, ``exponents``, ``orbits``, ``whirl``,
``basins``, ``linear``, ``runup`` (each a spec runner ``run_*`` and its
keyword form) -> their
``datasets`` (NetCDF), ``plots`` (figures) and ``budget`` (estimates of time
and memory). ``fe`` holds the finite-element rotors and machines (read from
files; a machine carries its own model). A new rotor model goes into
``models`` as one more instance of the model interface, with its parameters
in ``params``; the jobs above read everything they need of it from the model.
A new job gets its spec in ``specs``, its module here, and its command in
:mod:`rotorrub.cli`. Nothing here imports ``sweeps``, ``reproduce`` or
``cli``.
"""
