"""Physical parameters: schema and validation, TOML presets, nondimensionalisation."""

from .loader import load_params, parse_assignments, preset_names, preset_text, to_toml
from .nondim import coefficients
from .schema import ParameterError, Params

__all__ = [
    "ParameterError",
    "Params",
    "coefficients",
    "load_params",
    "parse_assignments",
    "preset_names",
    "preset_text",
    "to_toml",
]
