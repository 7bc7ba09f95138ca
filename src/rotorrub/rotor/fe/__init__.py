"""Finite-element rotors: lateral Timoshenko shaft elements, disks, linear bearings and seals, unbalances.

``elements`` (shaft element and disk matrices) -> ``assembly`` (the rotor,
global matrices, rigid supports, static condensation of massless degrees of
freedom) -> ``files`` (rotorrub's rotor TOML, ROSS's saved rotors, machine
files, presets) -> ``linear`` (modes, Campbell diagram, threshold, critical
speeds, unbalance response, API 684 amplification factors and separation
margins, undamped critical speed map) -> ``plots``; ``whirl`` (whirl
direction of a mode shape), ``overrides`` (``--set`` on a rotor's values).
The nonlinear machine: ``machine`` (a rotor with rubs, oil films, bows and
gravity; its reduced model, :class:`~rotorrub.rotor.models.machine_model.MachineModel`)
on ``reduce`` (Craig-Bampton), and ``runup`` (its speed-dependent vectors
for a run-up). Axial and torsional motion are out of scope. SI units
throughout.

>>> from rotorrub.rotor.fe import load_rotor, campbell
>>> r = load_rotor("fe-two-disk")
>>> c = campbell(r, range(100, 2001, 10)); c.critical_speeds   # doctest: +SKIP
"""

from .assembly import Bearing, FERotor, Unbalance, build_rotor, harmonic_response, state_matrix
from .elements import Disk, Material, ShaftElement
from .files import is_fe_source, load_rotor, preset_names, preset_text
from .linear import campbell, modal_point, modes, ucs_map, unbalance_response, undamped_critical_speeds

__all__ = [
    "Bearing", "Disk", "FERotor", "Material", "ShaftElement", "Unbalance", "build_rotor", "campbell", "harmonic_response",
    "is_fe_source", "load_rotor", "modal_point", "modes", "preset_names", "preset_text", "state_matrix", "ucs_map",
    "unbalance_response", "undamped_critical_speeds",
]
