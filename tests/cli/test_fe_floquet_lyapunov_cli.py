"""The guide's check (docs/guide/own-rotor.md) through the command line: `rotorrub floquet` and `rotorrub lyapunov`
on the same rubbing periodic orbit of a finite-element preset.

Two independent computations of one number: shooting's monodromy matrix (Newton on the period map, its
eigenvalues) and the tangent equations integrated along the trajectory and renormalised each revolution. On a
stable periodic orbit the largest Lyapunov exponent per revolution is ln |mu|max (the period T is one revolution).
The library-level check started on the orbit is test_fe_machine.py's
test_floquet_multiplier_is_the_lyapunov_exponent_of_a_rubbing_orbit; this one runs the two commands as a user
does, each from its own transient from rest.

Tolerance: the Lyapunov estimate's own batch-means uncertainty (3 sigma) plus the start vector's bias: after N
renormalisations the estimate is ln|mu| + ln|c|/N, c the start vector's share of the leading direction (|ln c| < 3
for a start not nearly orthogonal to it). The transient (100 revolutions, the orbit contracts by |mu| = 0.88 each)
leaves the state within 1e-5 of the orbit: no bias of its own. Shooting's multipliers are good to its tolerance
(1e-8), far below.
"""

from __future__ import annotations

import json
import math

import pytest

from commandline import run

SOURCE, SPEED = "fe-two-disk-rub", "105"  # 36 states; rubs all the time at node 3 on a stable period-1 orbit
PERIODS = 1000


def test_floquet_multiplier_is_the_lyapunov_exponent_of_a_rubbing_fe_orbit_via_the_commands(capsys):
    code, stdout, err = run(capsys, "floquet", "--preset", SOURCE, "--speed", SPEED, "--json")
    assert code == 0, err
    fl = json.loads(stdout)
    assert fl["converged"] and fl["stable"] and fl["n"] == 1
    assert fl["rub_stations"][0]["rub_fraction"] > 0  # a rubbing orbit
    code, stdout, err = run(capsys, "lyapunov", "--preset", SOURCE, "--speed", SPEED, "--transient", "100",
                            "--periods", str(PERIODS), "--json")
    assert code == 0, err
    ly = json.loads(stdout)
    assert ly["status"] == "ok" and ly["periods_measured"] == PERIODS
    assert 0 < ly["uncertainty"] < 0.01 * abs(ly["mle"])  # the estimate resolves the exponent
    floquet = math.log(fl["max_abs"])  # per revolution
    assert abs(ly["mle"] - floquet) < 3 * ly["uncertainty"] + 3.0 / PERIODS, (ly["mle"], floquet, ly["uncertainty"])
    assert ly["mle_per_second"] == pytest.approx(ly["mle"] * float(SPEED) / (2 * math.pi), rel=1e-12)
