"""The specs of the orbit, whirl, basin, linear and run-up jobs (``rotorrub.rotor.specs.*``).

Each spec refuses a bad value with a ParameterError naming its field; its
defaults are the command line's; building one loads no compiled module;
every job is named by one pattern, and its keyword form builds the spec
its keywords give, with the spec's defaults.
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import numpy as np
import pytest

from rotorrub.rotor.params import ParameterError, load_params
from rotorrub.rotor.runup.profiles import Linear
from rotorrub.rotor.specs import default_solver, shooting_solver
from rotorrub.rotor.specs.basins import DEFAULT_BOX, BasinsSpec, FractionsSpec
from rotorrub.rotor.specs.linear import CampbellSpec, ResponseSpec
from rotorrub.rotor.specs.orbits import BranchSpec, CurveSpec, OrbitSpec
from rotorrub.rotor.specs.runup import RunupSpec
from rotorrub.rotor.specs.whirl import WhirlSpec

GRID = {"x1": (-1.0, 1.0, 3), "y1": (-1.0, 1.0, 3)}
BAD = [
    # (spec, fields, the field the message must start with)
    (OrbitSpec, {"speed": 0.0}, "speed"),
    (OrbitSpec, {"speed": 300.0, "n": 0}, "n"),
    (OrbitSpec, {"speed": 300.0, "n": 65}, "n"),
    (OrbitSpec, {"speed": 300.0, "n": True}, "n"),
    (OrbitSpec, {"speed": 300.0, "tol": 0.0}, "tol"),
    (OrbitSpec, {"speed": 300.0, "max_iter": 0}, "max_iter"),
    (OrbitSpec, {"speed": 300.0, "y0": (0.0, float("nan"))}, "initial state"),
    (BranchSpec, {"to": 400.0}, "start"),
    (BranchSpec, {"start": 300.0, "to": 300.0}, "to"),
    (BranchSpec, {"start": 300.0, "to": float("inf")}, "to"),
    (BranchSpec, {"start": -300.0, "to": 400.0}, "start"),
    (BranchSpec, {"start": 300.0, "to": 400.0, "speed": 300.0}, "speed"),
    (BranchSpec, {"param": "nope", "start": 1.0, "to": 2.0, "speed": 300.0}, "param"),
    (BranchSpec, {"param": "mu", "start": 0.1, "to": 0.2}, "speed"),
    (BranchSpec, {"start": 300.0, "to": 400.0, "n": 0}, "n"),
    (BranchSpec, {"start": 300.0, "to": 400.0, "step": -1.0}, "step"),
    (BranchSpec, {"start": 300.0, "to": 400.0, "max_points": 1}, "max_points"),
    (BranchSpec, {"start": 300.0, "to": 400.0, "max_period": 0}, "max_period"),
    (CurveSpec, {"param2": "speed", "to2": 1.0}, "param2"),
    (CurveSpec, {"param2": "mu", "to2": None}, "to2"),
    (CurveSpec, {"param": "mu", "param2": "mu", "to2": 0.2, "speed": 300.0}, "param2"),
    (CurveSpec, {"param": "mu", "param2": "ks", "to2": 1e7}, "speed"),
    (CurveSpec, {"param2": "mu", "to2": 0.2, "max_points": 1}, "max_points"),
    (WhirlSpec, {"start": 0.0}, "start"),
    (WhirlSpec, {"to": float("inf")}, "to"),
    (WhirlSpec, {"start": 300.0, "to": 300.0}, "to"),
    (WhirlSpec, {"start": 2500.0, "to": 300.0}, "to"),
    (WhirlSpec, {"threshold": -1.0}, "threshold"),
    (WhirlSpec, {"threshold": 2000.0, "start": 300.0, "to": 1000.0}, "threshold"),
    (WhirlSpec, {"threshold": 2000.0, "start": 2100.0}, "threshold"),
    (WhirlSpec, {"speeds": (200.0, 100.0)}, "speeds"),
    (WhirlSpec, {"speeds": ()}, "speeds"),
    (WhirlSpec, {"step": 0.0}, "step"),
    (WhirlSpec, {"step": 2.0}, "step"),
    (WhirlSpec, {"max_points": 1}, "max_points"),
    (BasinsSpec, {"speed": -1.0, "grid": GRID}, "speed"),
    (BasinsSpec, {"speed": 800.0}, "grid"),
    (BasinsSpec, {"speed": 800.0, "grid": GRID, "box": DEFAULT_BOX, "samples": 5}, "grid"),
    (BasinsSpec, {"speed": 800.0, "grid": {}}, "grid"),
    (BasinsSpec, {"speed": 800.0, "grid": {"x1": (1.0, -1.0, 3)}}, "grid x1"),
    (BasinsSpec, {"speed": 800.0, "grid": {"x1": (-1.0, 1.0, 1)}}, "grid x1"),
    (BasinsSpec, {"speed": 800.0, "box": {"x1": (0.0, float("nan"))}, "samples": 5}, "box x1"),
    (BasinsSpec, {"speed": 800.0, "box": DEFAULT_BOX, "samples": 0}, "samples"),
    (BasinsSpec, {"speed": 800.0, "grid": GRID, "initial": {"x1": 0.1}}, "initial"),
    (BasinsSpec, {"speed": 800.0, "grid": GRID, "transient": -1}, "transient"),
    (BasinsSpec, {"speed": 800.0, "grid": GRID, "periods": 1}, "periods"),
    (BasinsSpec, {"speed": 800.0, "grid": GRID, "eps": 0}, "eps"),
    (BasinsSpec, {"speed": 800.0, "grid": GRID, "lyapunov_periods": 5}, "lyapunov_periods"),
    (BasinsSpec, {"speed": 800.0, "grid": GRID, "seed": 1.5}, "seed"),
    (FractionsSpec, {"speeds": (), "box": DEFAULT_BOX, "samples": 5}, "speeds"),
    (FractionsSpec, {"speeds": (700.0, 0.0), "box": DEFAULT_BOX, "samples": 5}, "speeds"),
    (FractionsSpec, {"speeds": (700.0,), "box": {}, "samples": 5}, "box"),
    (FractionsSpec, {"speeds": (700.0,), "box": DEFAULT_BOX, "samples": 0}, "samples"),
    (FractionsSpec, {"speeds": (700.0,), "box": DEFAULT_BOX, "samples": 5, "threshold": 0.0}, "threshold"),
    (CampbellSpec, {"speeds": ()}, "speeds"),
    (CampbellSpec, {"speeds": (0.0, 100.0)}, "speeds"),
    (CampbellSpec, {"speeds": (200.0, 100.0)}, "speeds"),
    (ResponseSpec, {"speeds": (100.0, 200.0), "operating": (300.0, 200.0)}, "operating"),
    (ResponseSpec, {"speeds": (100.0, 200.0), "operating": (0.0, 200.0)}, "operating"),
    (ResponseSpec, {"speeds": (100.0, 200.0), "operating": "fast"}, "operating"),
    (RunupSpec, {"profile": "linear"}, "profile"),
    (RunupSpec, {"profile": Linear(200.0, 210.0, 50.0), "samples_per_revolution": 7}, "samples_per_revolution"),
    (RunupSpec, {"profile": Linear(200.0, 210.0, 50.0), "samples_per_revolution": 6}, "samples_per_revolution"),
    (RunupSpec, {"profile": Linear(200.0, 210.0, 50.0), "initial": (float("inf"),)}, "initial state"),
]


@pytest.mark.parametrize("spec, fields, field", BAD, ids=[f"{s.__name__}-{f}-{i}" for i, (s, _, f) in enumerate(BAD)])
def test_a_spec_refuses_a_bad_value_naming_the_field(spec, fields, field):
    with pytest.raises(ParameterError) as exc:
        spec(**fields)
    assert str(exc.value).startswith(f"{field}: ") or str(exc.value).startswith(f"{field} "), str(exc.value)


@pytest.mark.parametrize("spec, fields, field", [
    (BranchSpec(param="ks", start=1e6, to=1e7, speed=361.0), None, "param"),  # unused with a rigid stator
    (BranchSpec(param="c", start=1e-4, to=-1.0, speed=361.0), None, "to"),  # the schema refuses c < 0
    (CurveSpec(param2="ks", to2=1e7), None, "param2"),
    (CurveSpec(param2="mu", to2=-1.0), None, "to2"),
    (WhirlSpec(), {"bearing": "rigid"}, "bearing"),  # a pinned journal has no oil whirl
], ids=["branch-unused", "branch-value", "curve-unused", "curve-value", "whirl-pinned"])
def test_the_rules_that_need_the_model_name_the_field_too(spec, fields, field):
    with pytest.raises(ParameterError) as exc:
        spec.check_params(load_params("paper-rigid").replace(**(fields or {})))
    assert str(exc.value).startswith(f"{field}: "), str(exc.value)


def _defaults(spec) -> dict:
    return {f.name: f.default for f in dataclasses.fields(spec) if f.default is not dataclasses.MISSING}


def _cli_defaults(command: str) -> dict:
    from rotorrub.cli.main import cli

    return {p.name: p.default for p in cli.commands[command].params}


def test_the_specs_defaults_are_the_command_lines():
    floquet, orbit = _cli_defaults("floquet"), _defaults(OrbitSpec)
    assert (floquet["n"], floquet["tol"], floquet["max_iter"]) == (orbit["n"], orbit["tol"], orbit["max_iter"])
    assert floquet["rtol"] == default_solver("shooting").rtol
    cont, branch = _cli_defaults("continue"), _defaults(BranchSpec)
    for option, name in (("param", "param"), ("n", "n"), ("step", "step"), ("max_points", "max_points"),
                         ("max_period", "max_period")):
        assert cont[option] == branch[name], option
    assert cont["rtol"] == default_solver("shooting").rtol
    assert _defaults(CurveSpec)["step"] == cont["step"]
    whirl, cycle = _cli_defaults("whirl"), _defaults(WhirlSpec)
    assert (whirl["step"], whirl["max_points"]) == (cycle["step"], cycle["max_points"])
    assert whirl["rtol"] == default_solver("shooting").rtol
    basins, one, over = _cli_defaults("basins"), _defaults(BasinsSpec), _defaults(FractionsSpec)
    for name in ("transient", "periods", "eps", "lyapunov_periods"):
        assert basins[name] == one[name], name
    for name in ("transient", "periods", "lyapunov_periods", "seed"):
        assert basins[name] == over[name], name
    runup = _cli_defaults("runup")
    assert runup["samples_per_rev"] == _defaults(RunupSpec)["samples_per_revolution"]
    for command in ("basins", "runup"):
        options = _cli_defaults(command)
        assert (options["rtol"], options["atol"]) == (default_solver().rtol, default_solver().atol), command
    assert ResponseSpec(speeds=(100.0,)).operating is None


def test_a_spec_fills_its_solver_and_normalises_its_fields():
    assert OrbitSpec(speed=300).solver == default_solver("shooting")
    assert BranchSpec(start=300, to=400).solver == default_solver("shooting")
    assert BasinsSpec(speed=800, grid={"x1": (-1, 1, 3)}).grid == {"x1": (-1.0, 1.0, 3)}
    assert FractionsSpec(speeds=np.array([700.0, 710.0]), box=DEFAULT_BOX, samples=4).speeds == (700.0, 710.0)
    assert RunupSpec(profile=Linear(200.0, 210.0, 50.0)).settle is True
    assert RunupSpec(profile=Linear(200.0, 210.0, 50.0), initial=(0.0,) * 4).settle is False
    assert CampbellSpec(speeds=[100, 200]).speeds == (100.0, 200.0)
    assert WhirlSpec().solver == default_solver("shooting")
    assert WhirlSpec(speeds=np.array([100.0, 200.0]), start=300).speeds == (100.0, 200.0)
    assert WhirlSpec(threshold=1000.0).interval(1000.0) == (200.0, 1500.0)
    assert WhirlSpec(start=300, to=2500).interval(1719.5) == (300.0, 2500.0)


BUILD_EVERY_SPEC = """
import sys
from rotorrub.rotor.specs.basins import DEFAULT_BOX, BasinsSpec, FractionsSpec
from rotorrub.rotor.specs.linear import CampbellSpec, ResponseSpec
from rotorrub.rotor.specs.orbits import BranchSpec, CurveSpec, OrbitSpec
from rotorrub.rotor.specs.runup import RunupSpec
from rotorrub.rotor.specs.whirl import WhirlSpec
from rotorrub.rotor.params import load_params
from rotorrub.rotor.runup.profiles import Exponential, Linear

p = load_params("paper-rigid")
OrbitSpec(speed=361.0, n=2)
BranchSpec(start=300.0, to=400.0).check_params(p)
BranchSpec(param="mu", start=0.1, to=0.2, speed=361.0).check_params(p)
CurveSpec(param2="mu", to2=0.2).check_params(p)
BasinsSpec(speed=800.0, grid={"x1": (-1.0, 1.0, 3), "y1": (-1.0, 1.0, 3)})
FractionsSpec(speeds=(700.0, 710.0), box=DEFAULT_BOX, samples=5)
CampbellSpec(speeds=(100.0, 200.0))
ResponseSpec(speeds=(100.0, 200.0), operating=(150.0, 160.0))
RunupSpec(profile=Linear(200.0, 260.0, rate=20.0))
RunupSpec(profile=Exponential(200.0, 260.0, tau=1.0), samples_per_revolution=16)
WhirlSpec(start=300.0, to=2500.0, speeds=(300.0, 325.0, 350.0)).check_params(p)
WhirlSpec(threshold=1719.5).check_params(p)
compiled = ("rotorrub.rotor.simulation", "rotorrub.dynamics.integrate.driver", "rotorrub.rotor.models", "rotorrub.rotor.orbits",
            "rotorrub.rotor.whirl", "rotorrub.rotor.basins", "rotorrub.rotor.linear", "rotorrub.rotor.runup.run", "rotorrub.dynamics.orbits", "rotorrub.dynamics.basins")
print(sorted(m for m in sys.modules if any(m == c or m.startswith(c + ".") for c in compiled)))
"""


def test_building_a_spec_loads_no_compiled_module():
    res = subprocess.run([sys.executable, "-c", BUILD_EVERY_SPEC], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "[]", res.stdout


# ---- one pattern per job: FooSpec, run_foo(params, spec), one keyword form, FooResult ----------------
# The keyword form builds the spec and calls the runner, so comparing their results compares a call
# with itself. What can differ is the mapping in between: a keyword that does not reach its spec
# field, or a default of its own. These tests check that mapping, and nothing is computed.

JOBS = [
    # (spec, module, runner, keyword form, result class, positional arguments of the keyword form)
    ("SimulationSpec", "rotorrub.rotor.simulation", "run_simulation", "simulate", "SimulationResult", ("speed",)),
    ("LyapunovSpec", "rotorrub.rotor.exponents", "run_lyapunov", "rotor_lyapunov", "LyapunovResult", ("speed",)),
    ("OrbitSpec", "rotorrub.rotor.orbits", "run_orbit", "rotor_orbit", "OrbitResult", ("speed",)),
    ("BranchSpec", "rotorrub.rotor.orbits", "run_branch", "rotor_branch", "BranchResult", ()),
    ("WhirlSpec", "rotorrub.rotor.whirl", "run_whirl", "rotor_whirl", "WhirlResult", ()),
    ("BasinsSpec", "rotorrub.rotor.basins", "run_basins", "rotor_basins", "BasinsResult", ("speed",)),
    ("FractionsSpec", "rotorrub.rotor.basins", "run_fractions", "rotor_fractions", "FractionsResult", ("speeds",)),
    ("CampbellSpec", "rotorrub.rotor.linear.campbell", "run_campbell", "campbell", "CampbellResult", ("speeds",)),
    ("ResponseSpec", "rotorrub.rotor.linear.response", "run_response", "unbalance_response", "ResponseResult", ("speeds",)),
    ("RunupSpec", "rotorrub.rotor.runup.run", "run_runup", "runup", "RunupResult", ("profile",)),
]
SPEC_MODULES = ("rotorrub.rotor.specs", "rotorrub.rotor.specs.orbits", "rotorrub.rotor.specs.basins",
                "rotorrub.rotor.specs.linear", "rotorrub.rotor.specs.runup", "rotorrub.rotor.specs.whirl")


def _spec_class(name: str):
    import importlib

    for m in SPEC_MODULES:
        cls = getattr(importlib.import_module(m), name, None)
        if cls is not None:
            return cls
    raise AssertionError(f"no spec class {name}")


def test_every_spec_class_is_a_job_of_the_table():
    """A new spec is added to JOBS (and so to the checks below); CurveSpec's runner also takes the bifurcation."""
    import importlib

    found = {n for m in SPEC_MODULES for n, v in vars(importlib.import_module(m)).items()
             if n.endswith("Spec") and isinstance(v, type) and dataclasses.is_dataclass(v)}
    assert found == {row[0] for row in JOBS} | {"CurveSpec"}


@pytest.mark.parametrize("row", JOBS, ids=[r[0] for r in JOBS])
def test_a_job_is_named_by_one_pattern(row):
    import importlib
    import inspect

    spec_name, module, runner, keyword, result, _ = row
    mod = importlib.import_module(module)
    stem = spec_name.removesuffix("Spec")
    assert runner == "run_" + stem.lower() and result == stem + "Result"
    run, kw = getattr(mod, runner), getattr(mod, keyword)
    assert list(inspect.signature(run).parameters)[:2] == ["params", "spec"]
    assert isinstance(getattr(mod, result), type)
    assert inspect.signature(run).return_annotation == result
    assert inspect.signature(kw).return_annotation == result
    for f in (run, kw):  # progress=, where a job reports it, is keyword-only and None by default
        par = inspect.signature(f).parameters.get("progress")
        assert par is None or (par.kind is par.KEYWORD_ONLY and par.default is None and par.annotation == "Progress"), f


@pytest.mark.parametrize("row", JOBS, ids=[r[0] for r in JOBS])
def test_the_keyword_form_takes_every_spec_field_with_the_specs_default(row):
    import importlib
    import inspect

    spec_name, module, _, keyword, _, _ = row
    spec = _spec_class(spec_name)
    params = inspect.signature(getattr(importlib.import_module(module), keyword)).parameters
    for f in dataclasses.fields(spec):
        assert f.name in params, f"{keyword} has no keyword {f.name}"
        if f.default is not dataclasses.MISSING:
            assert params[f.name].default == f.default, f"{keyword}({f.name}=...) defaults to {params[f.name].default!r}, the spec to {f.default!r}"


# Values other than the defaults for every field, and the keyword call that should build the same spec.
_Y0 = tuple(float(v) for v in range(8))
_SOLVER = shooting_solver(1e-8)
_PROFILE = Linear(200.0, 210.0, rate=50.0)
_BOX = {"x1": (-1.0, 1.0), "y1": (-0.5, 0.5)}
NON_DEFAULT = {
    "SimulationSpec": dict(speed=300.0, transient=7, periods=9, samples_per_period=4, solver=_SOLVER, y0=_Y0, max_transient=11),
    "LyapunovSpec": dict(speed=300.0, transient=7, periods=21, n_exponents=2, estimator="tangent", solver=_SOLVER, y0=_Y0),
    "OrbitSpec": dict(speed=300.0, n=2, y0=_Y0, solver=_SOLVER, tol=1e-7, max_iter=5),
    "BranchSpec": dict(param="speed", to=310.0, start=300.0, n=2, y0=_Y0, step=0.01, max_points=7, max_period=2,
                       switch=False, tol=1e-7, solver=_SOLVER),
    "WhirlSpec": dict(threshold=1000.0, start=400.0, to=1200.0, speeds=(300.0, 400.0), step=0.01, max_points=7,
                      solver=_SOLVER),
    "BasinsSpec": dict(speed=300.0, box=_BOX, samples=3, seed=5, initial={"x2": 0.1}, transient=7, periods=9,
                       early_stop=False, eps=2, lyapunov_periods=0, width=0.2, batch=2, solver=_SOLVER),
    "FractionsSpec": dict(speeds=(300.0, 310.0), box=_BOX, samples=3, seed=5, initial={"x2": 0.1}, transient=7, periods=9,
                          lyapunov_periods=0, threshold=0.5, width=None, batch=2, solver=_SOLVER),
    "CampbellSpec": dict(speeds=(300.0, 400.0)),
    "ResponseSpec": dict(speeds=(300.0, 400.0), operating=(320.0, 380.0)),
    "RunupSpec": dict(profile=_PROFILE, initial=_Y0, settle=True, samples_per_revolution=8, solver=_SOLVER),
}


# Fields left at their defaults above: alternatives to a field that is set (a grid or a box; a fixed speed
# where the branch is not in speed; a Settle, which transient="auto" brings).
UNSET = {"SimulationSpec": {"settle"}, "BranchSpec": {"speed"}, "BasinsSpec": {"grid"}}


@pytest.mark.parametrize("row", JOBS, ids=[r[0] for r in JOBS])
def test_the_keyword_form_runs_the_spec_its_keywords_give(row, monkeypatch):
    """Every keyword reaches its own spec field: the runner gets the spec built by hand from the same values."""
    import importlib

    spec_name, module, runner, keyword, _, positional = row
    mod = importlib.import_module(module)
    seen = []
    monkeypatch.setattr(mod, runner, lambda params, spec, **kw: seen.append(spec) or "ran")
    fields = NON_DEFAULT[spec_name]
    assert set(fields) | UNSET.get(spec_name, set()) == {f.name for f in dataclasses.fields(_spec_class(spec_name))}
    args = [fields[k] for k in positional]
    kwargs = {k: v for k, v in fields.items() if k not in positional}
    if spec_name == "BranchSpec":
        args = ["speed"]
        kwargs.pop("param")
    p = load_params("paper-rigid")
    assert getattr(mod, keyword)(p, *args, **kwargs) == "ran"
    assert seen == [_spec_class(spec_name)(**fields)]
