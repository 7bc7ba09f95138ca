"""The generic examples of docs/guide/orbits.md run as written from rotorrub.dynamics, with the results they claim."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

GUIDE = Path(__file__).resolve().parents[2] / "docs" / "guide" / "orbits.md"


def _generic_blocks() -> list[str]:
    """The guide's python blocks that use only rotorrub.dynamics (the rotor's blocks are the rotor tests' business)."""
    blocks = re.findall(r"^```python\n(.*?)^```", GUIDE.read_text(), flags=re.S | re.M)
    return [b for b in blocks if "rotorrub.dynamics" in b and not re.search(r"\brotorrub\.(?!dynamics\b)", b)
            and not re.search(r"^import rotorrub\b|, rotorrub\b", b, flags=re.M)]


def test_the_guide_has_the_generic_examples():
    code = "\n".join(_generic_blocks())
    for name in ("logistic", "henon", "duffing"):
        assert name in code


@pytest.mark.skipif(not GUIDE.exists(), reason="the docs are not shipped with this checkout")
def test_the_guides_generic_examples_run_and_give_what_they_say():
    namespace: dict = {}
    logistic_branch = None
    for block in _generic_blocks():
        exec(compile(block, str(GUIDE), "exec"), namespace)
        if "logistic" in block:  # later blocks (the Hopf cycles) name their own branch `br` too
            logistic_branch = namespace["br"]
    pds = sorted(x.value for x in logistic_branch.all_bifurcations() if x.kind == "period-doubling")
    assert pds[0] == pytest.approx(3.0, abs=1e-6) and pds[1] == pytest.approx(1 + math.sqrt(6), abs=1e-6)
    assert namespace["pd"].value == pytest.approx(0.3675, abs=1e-9)  # 3 (1 - b)^2 / 4 at b = 0.3
    curve = namespace["curve"]
    assert curve.status == "ok" and np.max(np.abs(curve.values - 3 * (1 - curve.values2) ** 2 / 4)) < 1e-6
    mult = namespace["find_orbit"](namespace["duffing"]).multipliers
    assert np.all(np.abs(mult) < 1)  # damped: the forced orbit is stable
    # the product of the multipliers is exp(trace * T) = exp(-2 zeta T) for any orbit of the damped Duffing
    assert abs(np.prod(mult)) == pytest.approx(math.exp(-2 * 0.05 * 2 * math.pi), rel=1e-7)
