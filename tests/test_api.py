"""The package root's public API: ``dir(rotorrub)`` is what it exports, and listing it compiles nothing."""

from __future__ import annotations

import subprocess
import sys

import pytest

import rotorrub


def test_dir_lists_exactly_the_exports_and_the_dunders():
    names = dir(rotorrub)
    assert names == sorted(names)
    public = [n for n in names if not (n.startswith("__") and n.endswith("__"))]
    assert sorted(public) == sorted(n for n in rotorrub.__all__ if n != "__version__")
    assert "__version__" in names and "__doc__" in names and "__name__" in names
    # The imports the root makes for itself are not exports.
    assert "import_module" not in names and "version" not in names and "rotor" not in names


# The root keeps load_params, simulate and the rotor jobs (each job's keyword form) at its top level.
EXPORTS = ["ParameterError", "Params", "SimulationResult", "__version__", "campbell", "load_params", "max_lyapunov",
           "preset_names", "reproduce", "rotor_basins", "rotor_branch", "rotor_fractions", "rotor_lyapunov", "rotor_orbit",
           "rotor_whirl", "runup", "simulate", "sweep", "unbalance_response"]


def test_the_root_exports_every_rotor_job():
    assert sorted(rotorrub.__all__) == EXPORTS


def test_the_root_exports_each_jobs_keyword_form_itself():
    from rotorrub.rotor import basins, linear, orbits, simulation, whirl

    for module, names in ((simulation, ["simulate"]), (orbits, ["rotor_orbit", "rotor_branch"]), (whirl, ["rotor_whirl"]),
                          (basins, ["rotor_basins", "rotor_fractions"]), (linear, ["campbell", "unbalance_response"])):
        for name in names:
            assert getattr(rotorrub, name) is getattr(module, name), name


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


def test_progress_is_one_type_everywhere():
    """Every function of the rotor layer, the sweeps and the reproduction that takes ``progress`` takes a
    :data:`rotorrub.rotor.progress.Progress`, keyword-only, None by default."""
    import importlib
    import inspect

    modules = ["rotorrub.rotor.simulation", "rotorrub.rotor.exponents", "rotorrub.rotor.orbits", "rotorrub.rotor.whirl", "rotorrub.rotor.basins",
               "rotorrub.rotor.runup.run", "rotorrub.rotor.linear.campbell", "rotorrub.rotor.linear.response",
               "rotorrub.sweeps.run", "rotorrub.reproduce", "rotorrub.reproduce.run"]
    found = []
    for name in modules:
        mod = importlib.import_module(name)
        for fname, f in vars(mod).items():
            if fname.startswith("_") or getattr(f, "__module__", None) != mod.__name__ or not callable(f):
                continue
            par = inspect.signature(f).parameters.get("progress")
            if par is not None:
                found.append(f"{name}.{fname}")
                assert par.annotation == "Progress" and par.default is None, f"{name}.{fname}: {par}"
                assert par.kind is par.KEYWORD_ONLY or isinstance(f, type), f"{name}.{fname}: {par}"
    assert len(found) >= 15, found  # the jobs' runners and keyword forms, the sweep, the reproduction


def test_a_progress_callable_gets_done_and_total(capsys):
    from rotorrub.rotor.progress import Reporter

    seen = []
    with Reporter(lambda done, total: seen.append((done, total)), 10, "job", "unit", initial=4) as report:
        report.advance(2)
        report.update(9, "note")
        report.restart(3, "second stage")
        report.advance()
    assert seen == [(6, 10), (9, 10), (1, 3)]
    with Reporter(True, 5, "job", "unit") as report:
        report.advance(5)
    assert "5/5" in capsys.readouterr().err
    for quiet in (None, False):
        with Reporter(quiet, 5, "job", "unit") as report:
            report.advance(5)
        assert capsys.readouterr().err == ""
    with pytest.raises(TypeError, match="progress"):
        Reporter("yes", 5, "job", "unit")
