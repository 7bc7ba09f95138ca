"""The library's exceptions (this module imports nothing).

Every function of :mod:`rotorrub.dynamics` raises :class:`ParameterError`
for a setting it cannot use (a negative tolerance, a period of zero, a
state of the wrong length), with a one-line message that starts with the
name of the argument at fault. An application may subclass it or raise it
for its own inputs: the rotor does (:mod:`rotorrub.errors`), so that its
command line turns either into one line and exit code 2.
"""


class ParameterError(ValueError):
    """An argument, setting, file or preset that cannot be used (message is one line, field name first)."""
