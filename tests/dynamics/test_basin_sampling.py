"""Random starts drawn in batches until every fraction is known to a stated width (rotorrub.dynamics.basins.sampling).

Reference: the damped double well x'' + delta x' - x + x^3 = 0, whose two
wells share a box symmetric about the origin equally (each basin is the
other's mirror image), so every fraction is 1/2 and the Wilson interval of
a share of 1/2 with n starts is known in closed form.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
import pytest

from rotorrub.dynamics.basins import (
    UNRESOLVED,
    Sampling,
    assign_in_batches,
    batch_starts,
    stream_starts,
    widest_interval,
    wilson_interval,
)
from rotorrub.dynamics.integrate import Dopri5
from rotorrub.dynamics.system import RHS_SIG, System

SOLVER = Dopri5(rtol=1e-9, atol=1e-11)
BOX = ((0, -2.0, 2.0), (1, -2.0, 2.0))


@nb.njit(RHS_SIG, cache=True)
def double_well_rhs(t, y, p, out):
    """x'' + delta x' - x + x^3 = 0; p = (delta,)."""
    out[0] = y[1]
    out[1] = -p[0] * y[1] + y[0] - y[0] ** 3


def double_well() -> System:
    return System(rhs=double_well_rhs, jac=None, p=np.array([0.25]), state_names=("x", "v"), period=2 * math.pi)


def draw(seed: int, batch: int = 20):
    return lambda k: batch_starts(np.zeros(2), BOX, batch, seed, k)


def test_batches_sum_to_the_cap_and_bad_settings_are_refused():
    assert list(Sampling(45, None, 20).sizes()) == [20, 20, 5]
    assert list(Sampling(20, 0.1, 20).sizes()) == [20]
    for kwargs, field in (({"cap": 0}, "cap"), ({"cap": 5, "batch": 0}, "batch"), ({"cap": 5, "width": 1.0}, "width"),
                          ({"cap": 5, "width": 0.0}, "width"), ({"cap": True}, "cap")):
        with pytest.raises(ValueError, match=f"^{field}:"):
            Sampling(**kwargs)


def test_batch_k_is_a_function_of_the_seed_and_k_only():
    a, b = draw(7)(3), draw(7)(3)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(draw(7)(2), a) and not np.array_equal(draw(8)(3), a)
    assert a.min() >= -2.0 and a.max() <= 2.0 and a.shape == (20, 2)
    # The first N starts of the stream do not depend on how many more are drawn.
    np.testing.assert_array_equal(stream_starts(draw(7), Sampling(45, None, 20), 30),
                                  stream_starts(draw(7), Sampling(100, None, 20))[:30])


def test_widest_interval_is_the_widest_wilson_interval():
    n = 40
    widths = [hi - lo for lo, hi in (wilson_interval(c, n) for c in (0, 20, 3))]
    assert widest_interval([0, 20, 3], n) == pytest.approx(max(widths))
    assert math.isnan(widest_interval([0], 0))


def test_drawing_stops_once_every_interval_is_narrower_than_the_width():
    """Shares near 1/2 (and unresolved, failed at 0): the Wilson width of a share of 20 starts is below 0.5
    whatever the share (0.41 at 1/2): one batch for width 0.5; for 0.3 more than one (0.36 at 7/20, 0.30 at
    1/2 of 43), stopping at the first batch that reaches it."""
    wide = assign_in_batches(double_well, SOLVER, draw(3), Sampling(200, 0.5, 20))
    assert wide.sampled.batches == 1 and wide.sampled.starts == 20 and wide.sampled.reached
    assert wide.sampled.widest < 0.5 and wide.labels.size == wide.starts.shape[0] == 20
    narrow = assign_in_batches(double_well, SOLVER, draw(3), Sampling(200, 0.3, 20))
    assert narrow.sampled.reached and narrow.sampled.widest < 0.3
    n = narrow.sampled.starts
    assert n % 20 == 0 and n >= 40
    # Stopped at the first batch that reached the width: one batch fewer had not reached it.
    counts = [int(np.sum(narrow.labels[: n - 20] == a.id)) for a in narrow.attractors] + [0, 0]
    assert widest_interval(counts, n - 20) >= 0.3
    # The same two wells across every batch (the known attractors prime each later batch), every start counted.
    assert len(narrow.attractors) == 2 and not np.any(narrow.labels == UNRESOLVED)
    np.testing.assert_array_equal(narrow.starts, stream_starts(draw(3), Sampling(n, None, 20)))
    # A share of 1/2 within its interval.
    for a in narrow.attractors:
        lo, hi = wilson_interval(int(np.sum(narrow.labels == a.id)), n)
        assert lo <= 0.5 <= hi


def test_a_fixed_number_draws_exactly_the_cap_the_same_starts_as_a_wider_run():
    fixed = assign_in_batches(double_well, SOLVER, draw(3), Sampling(45, None, 20))
    assert fixed.sampled.starts == 45 and fixed.sampled.batches == 3 and fixed.sampled.reached is None
    again = assign_in_batches(double_well, SOLVER, draw(3), Sampling(45, None, 20))
    np.testing.assert_array_equal(fixed.labels, again.labels)  # rerun: the same starts, the same labels
    adaptive = assign_in_batches(double_well, SOLVER, draw(3), Sampling(60, 0.1, 20))  # 0.1 not reached: 60 drawn
    assert adaptive.sampled.starts == 60 and adaptive.sampled.reached is False
    np.testing.assert_array_equal(adaptive.starts[:45], fixed.starts)
    np.testing.assert_array_equal(adaptive.labels[:40], fixed.labels[:40])


def test_a_width_that_cannot_be_reached_stops_at_the_cap_and_says_so():
    res = assign_in_batches(double_well, SOLVER, draw(5), Sampling(30, 0.05, 20))
    assert res.sampled.starts == 30 and res.sampled.reached is False and res.sampled.widest >= 0.05
    assert res.sampled.summary()["width_reached"] is False
    # The caller's counts are what must be narrow: a share nearer 1/2 than any attractor's keeps it drawing.
    res = assign_in_batches(double_well, SOLVER, draw(5), Sampling(60, 0.4, 20),
                            counts=lambda labels, atts: [labels.size // 2, 0])
    assert res.sampled.starts == 40  # 1/2 of 20: width 0.41; of 40: 0.30
