"""rotorrub: nonlinear dynamics of a rub-impact rotor-disk-bearing system.

Layers, data flowing one way: ``params`` (TOML presets, SI units,
validation, nondimensionalisation) -> ``models`` (compiled right-hand sides)
-> ``integrate`` (compiled integrators) -> ``analysis`` and ``simulate``
-> ``plots``, ``io`` -> ``cli``.
"""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("rotorrub")
except PackageNotFoundError:  # running from a source tree
    __version__ = "0.0.0+unknown"

from .params import ParameterError, Params, load_params, preset_names
from .simulate import SimulationResult, simulate

__all__ = ["ParameterError", "Params", "SimulationResult", "__version__", "load_params", "preset_names", "simulate"]
