"""The package root's public API: ``dir(rotorrub)`` is what it exports, and listing it compiles nothing."""

from __future__ import annotations

import subprocess
import sys

import rotorrub


def test_dir_lists_exactly_the_exports_and_the_dunders():
    names = dir(rotorrub)
    assert names == sorted(names)
    public = [n for n in names if not (n.startswith("__") and n.endswith("__"))]
    assert sorted(public) == sorted(n for n in rotorrub.__all__ if n != "__version__")
    assert "__version__" in names and "__doc__" in names and "__name__" in names
    # The imports the root makes for itself are not exports.
    assert "import_module" not in names and "version" not in names and "rotor" not in names


def test_every_export_resolves():
    for name in rotorrub.__all__:
        assert getattr(rotorrub, name) is not None, name


def test_listing_the_exports_loads_no_compiled_layer():
    code = ("import sys, rotorrub; names = dir(rotorrub); "
            "print(sorted(m for m in sys.modules if m.startswith(('rotorrub.rotor.simulation', 'rotorrub.dynamics.integrate', "
            "'rotorrub.rotor.models', 'numba'))))")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "[]", res.stdout
