"""Forces and compiled right-hand sides: oil film, rub-impact, the rotor system."""

from .oil_film import film_force, film_force_jac
from ..params.schema import STATE_NAMES_DYNAMIC, STATE_NAMES_RIGID
from .rotor_system import rotor_system
from .rub import rub_force

__all__ = ["STATE_NAMES_DYNAMIC", "STATE_NAMES_RIGID", "film_force", "film_force_jac", "rotor_system", "rub_force"]
