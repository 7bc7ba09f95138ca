"""One notion of a system (rotorrub.dynamics.maps): flows of plain functions, their maps, and every estimator on them."""

from __future__ import annotations

import math
import pickle
import subprocess
import sys

import numpy as np
import pytest

import rotorrub.dynamics as rd
from rotorrub.dynamics import ExplicitMap, Flow, ParameterError, StroboscopicMap, dynamical_system
from rotorrub.dynamics.integrate import Dopri5, Settle


def lorenz(t, y, p):
    return np.array([p[0] * (y[1] - y[0]), y[0] * (p[1] - y[2]) - y[1], y[0] * y[1] - p[2] * y[2]])


def harmonic(t, y, p):
    return np.array([y[1], -p[0] ** 2 * y[0]])


def double_well(t, y, p):
    """x'' + delta x' - x + x^3 = 0: wells at x = +-1 (autonomous)."""
    return np.array([y[1], -p[0] * y[1] + y[0] - y[0] ** 3])


def duffing(t, y, p):
    """x'' + 2 zeta x' + x + a x^3 = F cos t; p = (a, zeta, F)."""
    return np.array([y[1], p[2] * np.cos(t) - 2 * p[1] * y[1] - y[0] - p[0] * y[0] ** 3])


LORENZ_Y0, LORENZ_P = [1.0, 1.0, 1.0], [10.0, 28.0, 8.0 / 3.0]
LORENZ_MLE = 0.9056  # Sprott, Chaos and Time-Series Analysis (2003), table: sigma 10, rho 28, beta 8/3


def test_lorenz_largest_exponent_from_an_autonomous_flow_with_no_period():
    """The published 0.9056 within 4 standard errors of the run (batch means: they shrink as 1 / sqrt(t_total)).

    At t_total = 2000 the batch-means error is about 0.01, so the test bounds the
    estimate to about +-0.04 (4 %) and also checks that the error is that small.
    """
    flow = Flow(lorenz, LORENZ_Y0, LORENZ_P)
    assert flow.period is None and flow.autonomous
    r = rd.max_lyapunov(flow, t_total=2000.0, t_transient=50.0)
    assert r.status == "ok" and 0 < r.uncertainty < 0.02
    assert abs(r.mle - LORENZ_MLE) <= 4 * r.uncertainty
    assert r.times[-1] == pytest.approx(2000.0) and r.interval == 1.0


def test_the_keyword_form_is_a_thin_constructor_of_the_same_flow():
    by_object = rd.max_lyapunov(Flow(lorenz, LORENZ_Y0, LORENZ_P), t_total=50.0, t_transient=5.0)
    by_keywords = rd.max_lyapunov(lorenz, LORENZ_Y0, LORENZ_P, 50.0, t_transient=5.0)
    np.testing.assert_array_equal(by_object.running, by_keywords.running)  # bit for bit


def test_a_flow_integrates_to_any_time_not_only_whole_periods():
    w = 1.3
    flow = Flow(harmonic, [1.0, 0.0], [w])
    tr = flow.integrate(1.234, samples=3, solver=Dopri5(rtol=1e-11, atol=1e-13))
    assert tr.ok and tr.sample_t == pytest.approx(1.234 * np.arange(1, 4) / 3, rel=1e-15)
    np.testing.assert_allclose(tr.samples[:, 0], np.cos(w * tr.sample_t), atol=1e-9)
    later = flow.integrate(2.0, y0=[0.0, -w], t0=0.5, solver=Dopri5(rtol=1e-11, atol=1e-13))  # sin phase: x = -sin(w (t - 0.5))
    assert later.y_final[0] == pytest.approx(-math.sin(w * 1.5), abs=1e-9)
    with pytest.raises(ParameterError, match="t1"):
        flow.integrate(0.0)


def test_the_maps_of_a_flow_and_their_refusals():
    auto = Flow(harmonic, [1.0, 0.0], [1.0])
    with pytest.raises(ParameterError, match="autonomous flow has no period"):
        auto.stroboscopic()
    m = auto.stroboscopic(2 * math.pi, Dopri5(rtol=1e-11, atol=1e-13))  # the time-2 pi map: the identity here
    assert isinstance(m, StroboscopicMap) and m.step_time == 2 * math.pi
    step = rd.monodromy(m, auto.y0)
    np.testing.assert_allclose(step.y, auto.y0, atol=1e-9)
    np.testing.assert_allclose(step.V, np.eye(2), atol=1e-9)
    forced = Flow(duffing, [0.1, 0.0], [1.0, 0.05, 0.1], period=2 * math.pi)
    assert forced.stroboscopic().step_time == 2 * math.pi
    with pytest.raises(ParameterError, match="stroboscopic map"):
        forced.section([1.0, 0.0])
    with pytest.raises(ParameterError, match="y0"):
        Flow(lorenz)
    with pytest.raises(ParameterError, match="period"):
        Flow(lorenz, LORENZ_Y0, LORENZ_P, period=0.0)


def test_one_constructor_sorts_out_every_form():
    flow = dynamical_system(lorenz, LORENZ_Y0, LORENZ_P)
    assert isinstance(flow, Flow) and flow.period is None
    assert dynamical_system(flow) is flow
    moved = dynamical_system(flow, [2.0, 2.0, 2.0], [10.0, 30.0, 8 / 3])
    assert moved.system.rhs is flow.system.rhs and moved.p[1] == 30.0 and moved.y0[0] == 2.0  # nothing compiled again
    henon = dynamical_system(lambda y, p: np.array([1 - p[0] * y[0] ** 2 + y[1], p[1] * y[0]]), [0.1, 0.1], [1.4, 0.3],
                             discrete=True)
    assert isinstance(henon, ExplicitMap)
    compiled = dynamical_system(flow.system, LORENZ_Y0)  # the keyword form samples a System over its own period
    assert isinstance(compiled, Flow) and compiled.period == flow.system.period
    assert Flow(flow.system).autonomous  # a System's period field alone is a sampling interval, not a forcing
    assert Flow(flow.system, LORENZ_Y0).section([0, 0, 1], 27.0, -1).iterate(np.array(LORENZ_Y0)).ok
    for kwargs, needle in (({"period": 1.0}, "carries its own"), ({"discrete": True}, "discrete")):
        with pytest.raises(ParameterError, match=needle):
            dynamical_system(flow, **kwargs)
    with pytest.raises(ParameterError, match="discrete"):
        dynamical_system(flow.system, discrete=True)
    with pytest.raises(ParameterError, match="map has no forcing period"):
        dynamical_system(henon.g, [0.1, 0.1], [1.4, 0.3], discrete=True, period=1.0)
    with pytest.raises(ParameterError, match="forcing period"):
        rd.find_orbit(flow)  # an autonomous flow has no stroboscopic map of its own


def test_estimators_take_the_object():
    forced = Flow(duffing, [0.1, 0.0], [1.0, 0.05, 0.1], period=2 * math.pi)
    orbit = rd.find_orbit(forced)
    same = rd.find_orbit(duffing, [0.1, 0.0], [1.0, 0.05, 0.1], period=2 * math.pi)
    assert orbit.ok and np.array_equal(orbit.state, same.state)
    flow = Flow(lorenz, LORENZ_Y0, LORENZ_P)
    points = rd.poincare_section(flow, normal=[0, 0, 1], offset=27.0, direction=-1, n_points=5, t_transient=10.0)
    assert points.shape == (5, 3) and np.allclose(points[:, 2], 27.0, atol=1e-8)
    per_return = rd.max_lyapunov(flow.section([0, 0, 1], 27.0, -1), y0=points[0], t_total=30)
    assert per_return.status == "ok" and per_return.mle > 0  # chaotic on the section too, per return


def test_the_basin_mapper_takes_a_flow_and_its_workers_get_it_pickled():
    flow = Flow(double_well, [0.0, 0.0], [0.25])
    starts = np.array([[0.5, 0.0], [-0.5, 0.0], [1.3, 0.0], [-1.3, 0.0]])  # energy < 0: each stays in its well
    with pytest.raises(ParameterError, match="autonomous"):
        rd.assign(flow, None, starts)
    res = rd.assign(flow.stroboscopic(2 * math.pi), Dopri5(rtol=1e-9, atol=1e-11), starts)
    assert len(res.attractors) == 2 and res.labels[0] == res.labels[2] != res.labels[1] == res.labels[3]
    centres = sorted(float(a.points[:, 0].mean()) for a in res.attractors)
    assert centres == pytest.approx([-1.0, 1.0], abs=1e-6)
    again = pickle.loads(pickle.dumps(flow))  # what a worker process receives: the function, p and y0
    np.testing.assert_array_equal(again.integrate(3.0).y_final, flow.integrate(3.0).y_final)


def test_chunked_integration_is_one_run_in_bounded_calls():
    system = Flow(duffing, [0.1, 0.0], [1.0, 0.05, 0.1], period=2 * math.pi).sampled(2 * math.pi)
    solver = Dopri5(rtol=1e-10, atol=1e-12)
    for settle in (None, Settle(tol=1e-6)):
        one = rd.integrate(system, np.array([0.1, 0.0]), solver, transient=200, periods=20,
                           output=rd.Output(samples_per_period=4), settle=settle)
        chunked = rd.integrate_in_chunks(system, np.array([0.1, 0.0]), solver, transient=200, periods=20,
                                         samples_per_period=4, settle=settle, chunk_rhs=2_000)  # many calls
        assert chunked.status == one.status == "ok"
        assert chunked.transient == one.transient and chunked.settled_order == one.settled_order
        if settle is not None:
            assert 0 < one.transient < 200
        np.testing.assert_allclose(chunked.sample_t, one.sample_t, rtol=1e-15)
        np.testing.assert_allclose(chunked.samples, one.samples, atol=1e-8)
        np.testing.assert_allclose(chunked.dense, one.dense, atol=1e-8)
        assert chunked.n_accepted >= one.n_accepted


def test_the_python_settle_rule_is_the_compiled_one():
    """poincare_period(latest=True) and the compiled loop's settled_period_n agree sample by sample."""
    from rotorrub.dynamics.integrate.settle import history_length, settled_period_n

    rng = np.random.default_rng(5)
    cycle = 1.0 + rng.random((3, 2))
    k = np.arange(120)
    samples = cycle[k % 3] + 0.5 * 0.8 ** k[:, None] * rng.standard_normal((120, 2))  # a decaying approach to a 3-cycle
    hist = np.empty((history_length(16), 2))
    found = set()
    for count in range(1, samples.shape[0] + 1):
        hist[(count - 1) % hist.shape[0]] = samples[count - 1]
        compiled = int(settled_period_n(hist, count, 16, 1e-6))
        assert rd.poincare_period(samples[:count], 1e-6, 16, latest=True) == compiled
        found.add(compiled)
    assert found == {0, 3}


def test_the_package_imports_cheaply_and_lists_its_names():
    code = ("import sys, rotorrub.dynamics, rotorrub.errors; "
            "assert 'numba' not in sys.modules, 'numba loaded on import'; print(len(rotorrub.dynamics.__all__))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    for name in ("integrate", "find_orbit", "continue_branch", "continue_curve", "max_lyapunov", "poincare_section",
                 "assign", "Flow", "StroboscopicMap", "SectionMap", "ExplicitMap", "ParameterError"):
        assert name in rd.__all__ and name in dir(rd)
        assert getattr(rd, name) is not None
    assert [n for n in dir(rd) if not n.startswith("__")] == sorted(rd.__all__)  # the exports, not what imports leave
    assert callable(rd.integrate) and rd.integrate.integrate is rd.integrate.solve.integrate
