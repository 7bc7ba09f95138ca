import shutil
import sys
from pathlib import Path

import pytest

# Lets tests import the independent reference implementation beside them.
sys.path.insert(0, str(Path(__file__).parent))


def pytest_sessionstart(session):
    """Compile (or load) every family of kernels once, before any test starts its clock.

    On a fresh install numba compiles them on first use (tens of seconds, longer on a loaded machine);
    a test that waits for a subprocess, or counts its lines of stderr, must not pay or see that. The
    cache is numba's own on disk, so the subprocesses the tests start find the kernels ready too.
    """
    import time

    start = time.perf_counter()
    import rotorrub
    from rotorrub.rotor.runup import Linear, runup

    for preset in ("paper-rigid", "paper-stator"):
        p = rotorrub.load_params(preset)
        rotorrub.simulate(p, speed=300.0, transient=2, periods=2)
        rotorrub.rotor_lyapunov(p, 300.0, transient=2, periods=20)
        runup(p, Linear(300.0, 301.0, rate=50.0))
    rotorrub.rotor_orbit(rotorrub.load_params("paper-rigid"), speed=300.0)
    elapsed = time.perf_counter() - start
    if elapsed > 5.0:
        print(f"\nconftest: kernels compiled in {elapsed:.0f} s before the tests", file=sys.stderr)


@pytest.fixture(scope="module")
def pristine(tmp_path_factory):
    """A complete small sweep store (``commandline.SMALL_SWEEP``) and its data, computed once per module."""
    import xarray as xr
    from commandline import SMALL_SWEEP

    from rotorrub.cli.main import main

    store = tmp_path_factory.mktemp("pristine") / "s.zarr"
    assert main([*SMALL_SWEEP, "--store", str(store)]) == 0
    return store, xr.open_zarr(store).load()


@pytest.fixture
def store(pristine, tmp_path):
    """A copy of the pristine store, for a test to damage."""
    copy = tmp_path / "s.zarr"
    shutil.copytree(pristine[0], copy)
    return copy


@pytest.fixture(autouse=True)
def _close_figures():
    """Close the figures a test drew (pyplot keeps every open one alive and warns past 20)."""
    yield
    if "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close("all")
