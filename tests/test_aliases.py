"""Deprecated spellings keep working (CHANGELOG.md): a warning on stderr, never on stdout, the same result."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from rotorrub.cli.main import main


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("old, new", [
    (("--continuation", "up"), ("--follow", "up")),
    (("--continuation", "fresh"), ("--follow", "none")),
])
def test_continuation_is_an_alias_of_follow(capsys, old, new):
    """Both spellings reach the same validation (a bad --block, so nothing is computed) with the same message."""
    base = ("bifurcation", "--quiet", "--speeds", "100:120:10", "--block", "0")
    code_old, out_old, err_old = _run(capsys, *base, *old)
    code_new, out_new, err_new = _run(capsys, *base, *new)
    assert code_old == code_new == 2
    assert out_old == out_new == ""
    assert "--continuation is deprecated; use --follow" in err_old
    assert "deprecated" not in err_new
    assert err_old.strip().splitlines()[-1] == err_new.strip().splitlines()[-1]
    assert "--block" in err_new


def test_lyapunov_method_is_an_alias_of_estimator(capsys):
    base = ("lyapunov", "--speed", "361", "--exponents", "2")
    code_old, out_old, err_old = _run(capsys, *base, "--method", "benettin")
    code_new, out_new, err_new = _run(capsys, *base, "--estimator", "benettin")
    assert code_old == code_new == 2 and out_old == out_new == ""
    assert "--method is deprecated; use --estimator" in err_old
    assert err_old.strip().splitlines()[-1] == err_new.strip().splitlines()[-1]
    assert "--exponents" in err_new and "benettin" in err_new


# ---- Python keywords (issue "One way through the code", item 7: one name per quantity) ----------------------


def _henon(y, p):
    return np.array([1.0 - p[0] * y[0] ** 2 + y[1], p[1] * y[0]])


def _oscillator(t, y, p):
    return np.array([y[1], -y[0] - 0.2 * y[1]])


@pytest.mark.parametrize("case", ["flow", "map"])
def test_max_lyapunov_transient_is_an_alias_of_t_transient(capsys, case):
    """``transient=`` (a time for flows, iterations for maps) is the deprecated spelling of ``t_transient=``."""
    from rotorrub.analysis.lyapunov import max_lyapunov

    if case == "flow":
        args, kw = (_oscillator, [1.0, 0.0], [], 20.0), {"interval": 1.0}
        value = 5.0
    else:
        args, kw = (_henon, [0.1, 0.1], [1.4, 0.3], 400), {"discrete": True}
        value = 50
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the new spelling does not warn
        new = max_lyapunov(*args, t_transient=value, **kw)
    with pytest.warns(DeprecationWarning, match=r"max_lyapunov\(transient=\.\.\.\) is deprecated; use t_transient="):
        old = max_lyapunov(*args, transient=value, **kw)
    assert capsys.readouterr().out == ""
    assert np.array_equal(old.running, new.running) and old.mle == new.mle
    assert old.uncertainty == new.uncertainty or (math.isnan(old.uncertainty) and math.isnan(new.uncertainty))


def test_integrate_in_chunks_dense_per_period_is_an_alias_of_samples_per_period(capsys):
    from rotorrub import load_params
    from rotorrub.models import rotor_system
    from rotorrub.simulation import default_solver, integrate_in_chunks

    p = load_params("paper-rigid")
    system, y0 = rotor_system(p, 361.0), np.zeros(p.n_states)
    kw = {"transient": 2, "periods": 2}
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        new = integrate_in_chunks(system, y0, default_solver(), samples_per_period=4, **kw)
    with pytest.warns(DeprecationWarning, match=r"dense_per_period=\.\.\.\) is deprecated; use samples_per_period="):
        old = integrate_in_chunks(system, y0, default_solver(), dense_per_period=4, **kw)
    assert capsys.readouterr().out == ""
    assert new.dense.shape == (8, p.n_states)
    for name in ("samples", "sample_t", "dense", "dense_t", "y_final", "acc"):
        assert np.array_equal(getattr(old, name), getattr(new, name)), name


@pytest.mark.parametrize("function", ["max_lyapunov", "lyapunov_system", "map_lyapunov"])
def test_generic_lyapunov_method_is_an_alias_of_estimator(function, capsys):
    """``method=`` of the generic estimators is the deprecated spelling of ``estimator=`` (``method`` is the integrator elsewhere)."""
    from rotorrub.analysis import lyapunov as L
    from rotorrub.analysis.maps import ExplicitMap
    from rotorrub.analysis.tangent import system_from_function

    def call(**kw):
        if function == "max_lyapunov":
            return L.max_lyapunov(_henon, [0.1, 0.1], [1.4, 0.3], 300, discrete=True, **kw)
        if function == "map_lyapunov":
            m = ExplicitMap(_henon, [0.1, 0.1], [1.4, 0.3])
            return L.map_lyapunov(m, m.y0, intervals=300, **kw)
        system, y0 = system_from_function(_oscillator, [1.0, 0.0], [], period=1.0)
        return L.lyapunov_system(system, y0, intervals=20, **kw)

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        new = call(estimator="benettin")
    with pytest.warns(DeprecationWarning, match=rf"{function}\(method=\.\.\.\) is deprecated; use estimator="):
        old = call(method="benettin")
    assert capsys.readouterr().out == ""
    assert old.estimator == new.estimator == "benettin" and old.method == "benettin"
    assert np.array_equal(old.running, new.running)
    assert new.summary()["method"] == "benettin"  # the JSON key stays


def test_hopf_character_revolutions_is_an_alias_of_transient(monkeypatch):
    """``revolutions=`` of ``hopf_character`` is the deprecated spelling of ``transient=`` (the same count reaches the runs)."""
    from rotorrub import linear
    from rotorrub.linear import hopf
    from rotorrub.params import load_params

    seen = []

    def fake(params, speed, y0, transient):
        seen.append(transient)
        return 0.0, 0.0, y0

    monkeypatch.setattr(hopf, "_whirl_amplitude", fake)
    p = load_params("paper-rigid-calibrated")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        linear.hopf_character(p, 700.0, transient=600)
    with pytest.warns(DeprecationWarning, match=r"hopf_character\(revolutions=\.\.\.\) is deprecated; use transient="):
        linear.hopf_character(p, 700.0, revolutions=600)
    assert seen == [600, 600, 120] * 2
