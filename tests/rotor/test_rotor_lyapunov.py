"""Lyapunov exponents: generic estimators against published and exact values, and on the rotor. (on the rotor)"""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

import rotorrub
from rotorrub.dynamics import lyapunov as lyap
from rotorrub.dynamics.lyapunov import max_lyapunov
from rotorrub.rotor.params import ParameterError, load_params


def lorenz(t, y, p):
    return np.array([p[0] * (y[1] - y[0]), y[0] * (p[1] - y[2]) - y[1], y[0] * y[1] - p[2] * y[2]])



def rossler(t, y, p):
    return np.array([-y[1] - y[2], y[0] + p[0] * y[1], p[1] + y[2] * (y[0] - p[2])])



def henon(y, p):
    return np.array([1.0 - p[0] * y[0] ** 2 + y[1], p[1] * y[0]])



def test_bad_input_is_one_clear_error():
    with pytest.raises(ParameterError, match="shape"):
        max_lyapunov(lambda t, y, p: np.array([y[0]]), [1.0, 2.0], [], 10.0)
    with pytest.raises(ParameterError, match="finite"):
        max_lyapunov(lorenz, [1.0, np.nan, 1.0], [10.0, 28.0, 8 / 3], 10.0)
    with pytest.raises(ParameterError, match="shorter than one renormalisation interval"):
        max_lyapunov(lorenz, [1.0, 1.0, 1.0], [10.0, 28.0, 8 / 3], 0.4, interval=1.0)
    with pytest.raises(ParameterError, match="raised"):
        max_lyapunov(lambda t, y, p: y[5], [1.0, 2.0], [], 10.0)



# ------------------------------------------------------------------ the rotor
@pytest.mark.parametrize("speed, sign, periods", [(361.0, -1, 200), (900.0, +1, 500)])
def test_rotor_tangent_and_benettin_agree(speed, sign, periods):
    """The paper's two cases: 361 rad/s (periodic: negative) and 900 rad/s (positive with our presets)."""
    p = load_params("paper-rigid")
    a = rotorrub.rotor_lyapunov(p, speed, transient=200, periods=periods)
    b = rotorrub.rotor_lyapunov(p, speed, transient=200, periods=periods, estimator="benettin")
    assert a.status == b.status == "ok"
    assert a.mle == pytest.approx(b.mle, abs=3 * math.hypot(a.uncertainty, b.uncertainty) + 1e-3)
    assert sign * a.mle > 3 * a.uncertainty  # significantly negative / positive
    assert a.mle_per_second == pytest.approx(a.mle * speed / (2 * math.pi))



def test_rotor_periodic_exponent_against_floquet_multiplier():
    """Period-1 orbit: the largest exponent per revolution is log |largest Floquet multiplier|,
    measured independently by finite differences of the stroboscopic map about the fixed point."""
    from rotorrub.dynamics.integrate import Auto, integrate
    from rotorrub.rotor.models import rotor_system

    p = load_params("paper-rigid")
    speed = 361.0
    s = rotor_system(p, speed)
    solver = Auto(rtol=1e-10, atol=1e-12)
    y_star = integrate(s, np.zeros(8), solver, transient=300, periods=1).y_final
    M = np.empty((8, 8))
    for j in range(8):
        e = np.zeros(8)
        e[j] = 1e-6
        a = integrate(s, y_star + e, solver, transient=0, periods=1, t0=2 * np.pi * 301).y_final
        b = integrate(s, y_star - e, solver, transient=0, periods=1, t0=2 * np.pi * 301).y_final
        M[:, j] = (a - b) / 2e-6
    floquet = math.log(max(abs(np.linalg.eigvals(M))))
    r = rotorrub.rotor_lyapunov(p, speed, transient=300, periods=300)
    assert r.mle == pytest.approx(floquet, abs=max(3 * r.uncertainty, 0.01 * abs(floquet)))



def test_cli_lyapunov_json(tmp_path):
    out = tmp_path / "mle.png"
    res = subprocess.run([sys.executable, "-m", "rotorrub", "lyapunov", "--preset", "paper-rigid", "--speed", "900",
                          "--transient", "100", "--periods", "100", "--out", str(out), "--json"],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    d = json.loads(res.stdout)
    assert set(["speed", "mle", "mle_per_second", "uncertainty"]) <= set(d)
    assert d["estimator"] == "tangent" and "method" not in d
    assert d["speed"] == 900.0 and d["mle_per_second"] == pytest.approx(d["mle"] * 900 / (2 * math.pi))
    assert out.stat().st_size > 10_000
    bad = subprocess.run([sys.executable, "-m", "rotorrub", "lyapunov", "--speed", "-3"], capture_output=True, text=True)
    assert bad.returncode == 2 and "speed" in bad.stderr and "Traceback" not in bad.stderr



def test_rossler_and_lorenz_sections_lie_on_their_planes():
    from rotorrub.dynamics.section import poincare_section

    R = poincare_section(rossler, [1.0, 1.0, 0.0], [0.2, 0.2, 5.7], normal=[1, 0, 0], direction=1, n_points=200, t_transient=100.0)
    assert R.shape == (200, 3) and np.abs(R[:, 0]).max() < 1e-8
    assert (R[:, 1] < 0).all()  # dx/dt = -y - z > 0 on the upward crossing, z ~ 0 there
    L = poincare_section(lorenz, [1.0, 1.0, 1.0], [10.0, 28.0, 8 / 3], normal=[0, 0, 1], offset=27.0, direction=-1,
                         n_points=300, t_transient=20.0)
    assert L.shape == (300, 3) and np.abs(L[:, 2] - 27.0).max() < 1e-6
    # downward crossings of z = 27: dz/dt = x y - 8/3 * 27 < 0
    assert (L[:, 0] * L[:, 1] - 8.0 / 3.0 * 27.0 < 0).all()
    with pytest.raises(ParameterError, match="normal"):
        poincare_section(lorenz, [1.0, 1.0, 1.0], [10.0, 28.0, 8 / 3], normal=[0, 0], n_points=3)



def test_rotor_lyapunov_refuses_a_bad_estimator():
    p = load_params("paper-rigid")
    with pytest.raises(ParameterError, match="estimator"):
        rotorrub.rotor_lyapunov(p, 361.0, estimator="qr")



@pytest.mark.parametrize("call", [
    lambda: rotorrub.rotor_lyapunov(load_params("paper-rigid"), 361.0, method="benettin"),
    lambda: max_lyapunov(henon, [0.1, 0.1], [1.4, 0.3], 300, discrete=True, method="benettin"),
    lambda: max_lyapunov(henon, [0.1, 0.1], [1.4, 0.3], 300, discrete=True, transient=50),
    lambda: lyap.lyapunov_system(None, None, intervals=20, method="benettin"),
    lambda: lyap.map_lyapunov(None, None, intervals=300, method="benettin"),
], ids=["rotor_lyapunov(method=)", "max_lyapunov(method=)", "max_lyapunov(transient=)", "lyapunov_system(method=)",
        "map_lyapunov(method=)"])
def test_the_removed_keyword_spellings_are_refused(call):
    """Renamed outright (CHANGELOG.md): ``method=`` is ``estimator=``, ``max_lyapunov(transient=)`` is ``t_transient=``."""
    with pytest.raises(TypeError, match="unexpected keyword argument"):
        call()



def test_cli_lyapunov_refuses_method_for_the_estimator(capfd):
    from rotorrub.cli.main import main

    assert main(["lyapunov", "--speed", "361", "--method", "benettin"]) == 2
    out, err = capfd.readouterr()
    assert out == "" and "No such option '--method'" in err

