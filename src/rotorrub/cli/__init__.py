"""Command line: ``rotorrub --help`` lists the commands.

One module per command family; each maps options to the library's job
specs and prints the result. The click group and the pipeline every
command shares (options -> spec -> budget -> outputs checked -> compute ->
outputs written -> exit code and JSON) live in :mod:`.app`, the entry point
in :mod:`.main`. A new command goes into its family's module (or a new one,
registered by one import in :mod:`.main`), takes a spec from
:mod:`rotorrub.rotor.specs`, goes through :mod:`.app`'s pipeline, and gets
its base invocation in ``tests/cli/test_bad_input.py``.
"""

from .main import cli, main

__all__ = ["cli", "main"]
