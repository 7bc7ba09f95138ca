"""Physical parameters: schema and validation, TOML presets, nondimensionalisation."""

from .loader import is_preset_name, load_params, parse_assignments, preset_names, preset_text, to_toml
from .nondim import coefficients
from .schema import ParameterError, Params, check_params, check_speed

__all__ = [
    "ParameterError",
    "Params",
    "check_params",
    "check_speed",
    "coefficients",
    "is_preset_name",
    "load_params",
    "parse_assignments",
    "preset_names",
    "preset_text",
    "to_toml",
]
