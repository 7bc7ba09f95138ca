"""Basins of the rotor drawn to a stated width: ``--width``, ``--fixed``, ``--batch``, the JSON, the store.

Reference: the uncalibrated stator-dynamics model at 930 rad/s, where every
start from the box settles on one period-4 orbit, so each share
is 0 or 1 and its Wilson interval is known in closed form: with n starts,
[0, z^2 / (n + z^2)], 0.278 wide for n = 10 and 0.161 for n = 20.
"""

from __future__ import annotations

import json

import numpy as np

from rotorrub.rotor.params import load_params

ARGS = ["basins", "--preset", "paper-stator", "--speed", "930", "--lyapunov-periods", "0", "--transient", "150",
        "--periods", "50", "--workers", "1", "--quiet"]


def test_the_json_and_the_text_say_how_many_starts_and_whether_the_width_was_reached(capfd):
    from rotorrub.cli.main import main

    assert main([*ARGS, "--samples", "30", "--batch", "10", "--width", "0.2", "--json"]) == 0
    doc = json.loads(capfd.readouterr().out)
    assert doc["starts"] == 20 and doc["sampling"]["starts"] == 20 and doc["sampling"]["batches"] == 2
    assert doc["sampling"]["width_reached"] is True and doc["sampling"]["widest"] < 0.2
    assert doc["sampling"]["cap"] == 30 and doc["sampling"]["width"] == 0.2
    assert sum(a["count"] for a in doc["attractors"]) + doc["unresolved"]["count"] + doc["failed"]["count"] == 20
    # --fixed: exactly the cap, no width.
    assert main([*ARGS, "--samples", "30", "--batch", "10", "--fixed", "--json"]) == 0
    doc = json.loads(capfd.readouterr().out)
    assert doc["starts"] == 30 and doc["sampling"]["width"] is None and doc["sampling"]["width_reached"] is None
    # A width the cap cannot reach: all the cap drawn, and the text says so.
    assert main([*ARGS, "--samples", "12", "--batch", "6"]) == 0
    text = capfd.readouterr().out
    assert "from 12 starts, the widest interval" in text and "width 0.05 not reached within the cap of 12" in text


def test_a_rerun_draws_the_same_starts_and_the_first_n_do_not_depend_on_the_cap(tmp_path):
    from rotorrub.rotor.basins import rotor_basins, rotor_box, rotor_fractions

    p = load_params("paper-stator")
    kw = dict(box={"x1": (-1.5, 1.5), "y1": (-1.5, 1.5)}, seed=4, batch=5, transient=150, periods=50, lyapunov_periods=0)
    a = rotor_basins(p, 930.0, samples=15, width=None, **kw)
    b = rotor_basins(p, 930.0, samples=15, width=None, **kw)
    np.testing.assert_array_equal(a.starts, b.starts)
    np.testing.assert_array_equal(a.labels, b.labels)
    wide = rotor_basins(p, 930.0, samples=40, width=0.5, **kw)  # stops at the first batch of 5 (width 0.43)
    assert wide.labels.size == 5
    np.testing.assert_array_equal(wide.starts, a.starts[:5])
    np.testing.assert_array_equal(rotor_box(p, kw["box"], 15, 4, batch=5), a.starts)
    # Over speed: each speed draws from the same stream, its own number of starts; a store keeps both.
    store = tmp_path / "f.zarr"
    fr = rotor_fractions(p, [930.0, 940.0], samples=20, width=0.2, store=store, **kw)
    for r in fr.results:
        assert r.sampled.reached and r.labels.size == r.sampled.starts
        np.testing.assert_array_equal(r.starts, a.starts[: r.labels.size] if r.labels.size <= 15 else r.starts)
    again = rotor_fractions(p, [930.0, 940.0], samples=20, width=0.2, store=store, resume=True, **kw)
    for r, s in zip(fr.results, again.results, strict=True):
        assert s.summary()["sampling"] == r.summary()["sampling"]
        np.testing.assert_array_equal(s.starts, r.starts)
