"""The specs of the orbit, basin, linear and run-up jobs (``rotorrub.rotor.specs.*``).

Each spec refuses a bad value with a ParameterError naming its field; its
defaults are the command line's; building one loads no compiled module;
and the library run from a spec gives what the keyword call gives.
"""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import numpy as np
import pytest

from rotorrub.rotor.params import ParameterError, load_params
from rotorrub.rotor.runup.profiles import Linear
from rotorrub.rotor.specs import default_solver
from rotorrub.rotor.specs.basins import DEFAULT_BOX, BasinsSpec, FractionsSpec
from rotorrub.rotor.specs.linear import CampbellSpec, ResponseSpec
from rotorrub.rotor.specs.orbits import BranchSpec, CurveSpec, OrbitSpec
from rotorrub.rotor.specs.runup import RunupSpec
from rotorrub.rotor.models.model import rotor_model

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
], ids=["branch-unused", "branch-value", "curve-unused", "curve-value"])
def test_the_rules_that_need_the_model_name_the_field_too(spec, fields, field):
    with pytest.raises(ParameterError) as exc:
        spec.check_params(load_params("paper-rigid"))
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


BUILD_EVERY_SPEC = """
import sys
from rotorrub.rotor.specs.basins import DEFAULT_BOX, BasinsSpec, FractionsSpec
from rotorrub.rotor.specs.linear import CampbellSpec, ResponseSpec
from rotorrub.rotor.specs.orbits import BranchSpec, CurveSpec, OrbitSpec
from rotorrub.rotor.specs.runup import RunupSpec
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
compiled = ("rotorrub.rotor.simulation", "rotorrub.dynamics.integrate.driver", "rotorrub.rotor.models", "rotorrub.rotor.orbits",
            "rotorrub.rotor.basins", "rotorrub.rotor.linear", "rotorrub.rotor.runup.run", "rotorrub.dynamics.orbits", "rotorrub.dynamics.basins")
print(sorted(m for m in sys.modules if any(m == c or m.startswith(c + ".") for c in compiled)))
"""


def test_building_a_spec_loads_no_compiled_module():
    res = subprocess.run([sys.executable, "-c", BUILD_EVERY_SPEC], capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    assert res.stdout.strip() == "[]", res.stdout


# ---- the library from a spec = the library from keywords (cheap cases) ------------------------------


def _same(a: dict, b: dict) -> None:
    assert json.dumps(a, sort_keys=True, default=str) == json.dumps(b, sort_keys=True, default=str)


@pytest.fixture(scope="module")
def linear_rotor():
    """A rotor that never rubs (pinned journal, wide clearance): shooting converges in a step or two."""
    return load_params("paper-rigid", bearing="rigid", h=0.01)


def test_orbit_and_branch_from_a_spec(linear_rotor):
    from rotorrub.rotor.orbits import rotor_branch, rotor_orbit, run_branch, run_orbit

    y0 = np.zeros(rotor_model(linear_rotor).n_states)
    _same(run_orbit(linear_rotor, OrbitSpec(speed=300.0, y0=tuple(y0))).summary(),
          rotor_orbit(linear_rotor, 300.0, y0=y0).summary())
    spec = BranchSpec(start=300.0, to=310.0, y0=tuple(y0), max_points=3, switch=False)
    _same(run_branch(linear_rotor, spec).summary(),
          rotor_branch(linear_rotor, "speed", start=300.0, to=310.0, y0=y0, max_points=3, switch=False).summary())


def test_basins_and_fractions_from_a_spec(linear_rotor):
    from rotorrub.rotor.basins import rotor_basins, rotor_fractions, run_basins, run_fractions

    grid = {"x1": (-0.5, 0.5, 2), "y1": (-0.5, 0.5, 2)}
    kw = {"transient": 20, "periods": 10, "lyapunov_periods": 0}
    _same(run_basins(linear_rotor, BasinsSpec(speed=300.0, grid=grid, **kw)).summary(),
          rotor_basins(linear_rotor, 300.0, grid=grid, **kw).summary())
    _same(run_fractions(linear_rotor, FractionsSpec(speeds=(300.0, 310.0), box=DEFAULT_BOX, samples=2, **kw)).summary(),
          rotor_fractions(linear_rotor, [300.0, 310.0], box=DEFAULT_BOX, samples=2, **kw).summary())


def test_campbell_and_response_from_a_spec():
    from rotorrub.rotor.linear import campbell, run_campbell, run_response, unbalance_response

    p = load_params("paper-rigid-calibrated")
    _same(run_campbell(p, CampbellSpec(speeds=(300.0, 400.0))).to_dict(), campbell(p, [300.0, 400.0]).to_dict())
    _same(run_response(p, ResponseSpec(speeds=(300.0, 400.0), operating=(320.0, 380.0))).to_dict(),
          unbalance_response(p, [300.0, 400.0], operating=(320.0, 380.0)).to_dict())


def test_runup_from_a_spec():
    from rotorrub.rotor.runup import run_runup, runup

    p = load_params("paper-rigid-calibrated")
    prof = Linear(200.0, 210.0, rate=50.0)
    y0 = np.zeros(rotor_model(p).n_states)
    a = run_runup(p, RunupSpec(profile=prof, initial=tuple(y0), samples_per_revolution=8))
    b = runup(p, prof, initial=y0, samples_per_revolution=8)
    _same(a.summary(tracking=True), b.summary(tracking=True))
    assert np.array_equal(a.keyphasor, b.keyphasor)
