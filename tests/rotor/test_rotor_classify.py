"""Motion classification: period detection, the 0-1 test, the rules, rub type and whirl. (on the rotor)"""

from __future__ import annotations

import numpy as np
import pytest

from rotorrub.dynamics.integrate import Auto
from rotorrub.rotor.params import load_params
from rotorrub.rotor.simulation import simulate
from rotorrub.sweeps import Serial, sweep
from rotorrub.sweeps.regimes import regime_records, regime_table


def test_jeffcott_whirls_forward_once_per_revolution_without_rub():
    p = load_params("paper-rigid", bearing="rigid", h=0.01)
    r = simulate(p, 500.0, transient=300, periods=20, samples_per_period=32, solver=Auto(rtol=1e-9, atol=1e-12))
    assert r.winding == pytest.approx(1.0, abs=1e-3)
    assert r.whirl == "forward" and r.rub_type == "none"



def test_rub_types_of_the_preset():
    p = load_params("paper-rigid")
    assert simulate(p, 500.0, transient=100, periods=20, samples_per_period=32).rub_type == "full"
    assert simulate(p, 300.0, transient=100, periods=20, samples_per_period=32).rub_type == "partial"



def test_sweep_classifies_and_tabulates():
    p = load_params("paper-rigid")
    ds = sweep(p, "speed", [300.0, 310.0, 880.0], transient=100, periods=40, lyapunov_periods=100, executor=Serial())
    recs = regime_records(ds)
    assert [r["regime"] for r in recs[:2]] == ["period-n", "period-n"] and recs[0]["period"] == 1
    assert recs[0]["mle"] is None  # periodic points need no exponent
    # 880 rad/s lies in the preset's chaotic band (730-990 rad/s, README): a positive exponent, well clear of
    # its uncertainty (0.40 +- 0.05 per revolution here; 0.30 +- 0.03 from 300 + 300 revolutions)
    assert recs[2]["regime"] == "chaotic" and recs[2]["mle"] > 3 * recs[2]["uncertainty"]
    table = regime_table(recs)
    assert table[0].startswith("300.0-310.0 rad/s  period-1  partial rub  forward whirl")



def test_chaos_free_sentence_on_a_synthetic_map():
    import xarray as xr

    from rotorrub.dynamics.classify import REGIMES
    from rotorrub.sweeps.regimes import chaos_by_value, chaos_free_sentence

    P, C = REGIMES.index("period-n"), REGIMES.index("chaotic")
    regime = np.array([[P, P, P, C], [P, P, P, P], [P, P, P, P], [C, P, P, P]], dtype="i1").T  # (speed, ks)
    ds = xr.Dataset({"regime": (("speed", "ks"), regime), "status": (("speed", "ks"), np.zeros((4, 4), "i1"))},
                    coords={"speed": ("speed", [100.0, 200, 300, 400], {"units": "rad/s"}),
                            "ks": ("ks", [1e6, 1e7, 1e8, 1e9], {"units": "N/m"})})
    assert [c["chaotic"] for c in chaos_by_value(ds)] == [1, 0, 0, 1]
    assert chaos_free_sentence(ds) == "The range 100-400 rad/s is free of chaos (on this grid) for ks = 1e+07 to 1e+08 N/m."

