"""The application's input-error type, importable from every layer.

It is :class:`rotorrub.dynamics.errors.ParameterError` itself, the one the
generic library raises for unusable settings: the rotor's parameter layer
raises it for unusable parameters, and the command line turns it into one
line and exit code 2. Its message is one line and starts with the name of
the field at fault.
"""

from .dynamics.errors import ParameterError

__all__ = ["ParameterError"]
