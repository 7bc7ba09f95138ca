"""Reproducing the source paper: its claims as data, the calibration of what it leaves out, the report.

``claims`` holds the paper's stated speed ranges and the scoring rules;
``calibrate`` searches the bearing clearance and viscosity the paper does not
give; ``plan`` lists the paper's figures and the settings of a full or quick
run; ``run`` computes everything (sweeps, figures, robustness, the design
map); ``report`` renders REPORT.md and index.html from the findings.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..rotor.progress import Progress


def reproduce(out: str | Path, quick: bool = False, *, workers: int | None = None, rigid_preset: str | None = None,
              stator_preset: str | None = None, progress: Progress = None) -> dict[str, Any]:
    """Regenerate the paper's Figs 4-19 and the report into ``out``; returns the findings (as ``findings.json``).

    >>> f = rotorrub.reproduce("report", quick=True)
    >>> f["scores"]["rigid"]["agree"], f["scores"]["rigid"]["scored"]

    Presets default to ``paper-rigid-calibrated`` / ``paper-stator-calibrated``.
    Sweeps are kept in ``out/data`` and resumed when run again. ``progress``:
    each sweep's and basin run's (:mod:`rotorrub.rotor.progress`); ``True``
    also prints what is being done.
    """
    from .plan import make_plan
    from .run import Reproduction

    plan = make_plan(quick, rigid_preset, stator_preset)
    return Reproduction(plan, out, workers=workers, say=print if progress is True else None, progress=progress).run()
