"""What a sweep computes, cut into blocks that workers can take.

A :class:`SweepSpec` is everything that determines a sweep's numbers: the
parameters, one or two axes, the continuation, the transient rule, the
sampled periods, the solver, the block size and the initial state. It is
cut into :class:`BlockTask` s of ``block`` contiguous points of the first
axis (at one value of the second axis, in one direction); each task is
computed start to finish by one worker, so the results are the same
whatever the number of workers or the scheduler.

Continuation ``up`` (``down``) starts each point from the previous
(next-higher) point's final state; a point after a failed one starts
fresh. **Block seams**: the first point of each block does not follow the
previous block's last point (another worker computes that). Instead each
block first runs ``lead`` points of warm-up continuation over the grid
values just before it (in its direction), from the fresh initial state,
and discards them; so a seam restarts the branch-following ``lead`` grid
points early. A branch that the warm-up does not find again (near a jump,
where two attractors coexist) can show as a jump at a seam: seams lie at
multiples of ``block`` points of the first axis, and the Dataset records
``block`` and ``lead`` in its attributes.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field

import numpy as np

from ..dynamics.integrate.settle import Settle
from ..dynamics.integrate.solvers import Solver
from ..dynamics.integrate.solvers import describe as describe_solver
from ..rotor.specs import DEFAULT_MAX_TRANSIENT, DEFAULT_PERIODS, check_count, check_lyapunov_periods
from ..rotor.params import ParameterError, Params, check_speed
from ..rotor.params.schema import NUMERIC_KEYS
from .grid import MAX_POINTS, Axis
from ..rotor.models.model import check_model_params, rotor_model

CONTINUATIONS = ("fresh", "up", "down", "both")
DEFAULT_BLOCK = {"fresh": 8, "continued": 32}
DEFAULT_LEAD = 4


@dataclass(frozen=True)
class BlockTask:
    """One unit of work: a run of points integrated in order by one worker.

    ``points`` are (parameters, speed) in integration order; the first
    ``n_lead`` are warm-up (not stored). ``indices`` are the first-axis
    indices of the stored points, in the same order.
    """

    key: tuple[int, int, int]  # (block, second-axis index, direction index)
    points: tuple[tuple[Params, float], ...]
    n_lead: int
    indices: tuple[int, ...]
    continued: bool
    y0: tuple[float, ...] | None
    transient: int
    settle: Settle | None
    periods: int
    solver: Solver
    lyapunov_periods: int = 0


@dataclass(frozen=True)
class SweepSpec:
    """A sweep over ``axis`` (and ``axis2`` for a map) of the rotor with ``params``.

    ``speed`` [rad/s] is the fixed shaft speed when no axis is ``speed``.
    ``transient`` revolutions are discarded (the maximum when ``settle`` is
    given; ``settle=None`` means a fixed count). ``block`` is the number of
    first-axis points per task and per store chunk (default 8 for
    ``fresh``, 32 for continuation), ``lead`` the warm-up points of a
    continued block (see the module docstring). ``lyapunov_periods >= 20``
    (0: off) classifies every point (:mod:`rotorrub.dynamics.classify`), computing the
    largest Lyapunov exponent over that many revolutions where the Poincare
    samples are not periodic.

    ``params`` may also be a finite-element machine
    (:class:`~rotorrub.rotor.fe.machine.Machine`): swept in speed or in any
    numeric ``--set`` key of it (``rub.0.friction``, ``bearing.0.kxx``...),
    each grid point's machine made by :meth:`~rotorrub.rotor.fe.machine.Machine.replace`,
    the path ``--set`` takes; the store records the base machine's whole description
    (:meth:`~rotorrub.rotor.fe.machine.Machine.describe`), so a resume on
    another machine is refused, naming what differs.
    """

    params: Params
    axis: Axis
    solver: Solver
    axis2: Axis | None = None
    speed: float | None = None
    continuation: str = "fresh"
    periods: int = DEFAULT_PERIODS
    transient: int = DEFAULT_MAX_TRANSIENT
    settle: Settle | None = field(default_factory=Settle)
    block: int | None = None
    lead: int = DEFAULT_LEAD
    y0: tuple[float, ...] | None = None
    lyapunov_periods: int = 0

    def __post_init__(self) -> None:
        check_model_params(self.params, "sweep")
        if self.continuation not in CONTINUATIONS:
            raise ParameterError(f"continuation: must be one of {', '.join(CONTINUATIONS)}, got {self.continuation!r}")
        names = [a.name for a in self.axes]
        if len(set(names)) != len(names):
            raise ParameterError(f"the two sweep axes must differ, both are {names[0]!r}")
        if "speed" in names and self.speed is not None:
            raise ParameterError("speed: it is swept; do not also give a fixed --speed")
        if "speed" not in names:
            if self.speed is None:
                raise ParameterError(f"speed: sweeping {names[0]!r} needs a fixed shaft speed (--speed, rad/s)")
            object.__setattr__(self, "speed", check_speed(self.speed))
        if isinstance(self.params, Params):
            machine_keys = [n for n in names if n != "speed" and n not in NUMERIC_KEYS]
            if machine_keys:
                raise ParameterError(f"param: {machine_keys[0]!r} is a finite-element machine's key; the Jeffcott rotor's "
                                     f"are {', '.join(NUMERIC_KEYS)}")
            self.params.check_used(names, "sweeping it")
        for label, value, low in (("periods", self.periods, 1), ("transient", self.transient, 0), ("lead", self.lead, 0)):
            check_count(label, value, low)
        check_lyapunov_periods(self.lyapunov_periods, allow_off=True)
        if self.block is None:
            object.__setattr__(self, "block", DEFAULT_BLOCK["fresh" if self.continuation == "fresh" else "continued"])
        check_count("block", self.block, 1, high=MAX_POINTS)
        if self.y0 is not None:
            y0 = tuple(float(v) for v in self.y0)
            if len(y0) != rotor_model(self.params).n_states or not all(math.isfinite(v) for v in y0):
                raise ParameterError(f"initial state: expected {rotor_model(self.params).n_states} finite values, got {self.y0!r}")
            object.__setattr__(self, "y0", y0)
        # Every value of each axis must make valid parameters (e.g. ks > 0).
        for ax in self.axes:
            if ax.name != "speed":
                for v in (ax.values[0], ax.values[-1]):
                    self.params.replace(**{ax.name: float(v)})
        if not isinstance(self.params, Params):
            self._check_machine_states()

    def _check_machine_states(self) -> None:
        """Every grid point's machine must have the base machine's states (one store layout, one continued state):
        a value that changes the modes the reduction keeps (``cutoff``, a disk's mass moving a mode across the
        cut-off) is refused, naming the first such point."""
        swept = [ax for ax in self.axes if ax.name != "speed"]
        if not swept:
            return
        base = rotor_model(self.params).states
        grids = [[(ax.name, float(v)) for v in ax.values] for ax in swept]
        combos = [[a] for a in grids[0]] if len(grids) == 1 else [[a, b] for a in grids[0] for b in grids[1]]
        for combo in combos:
            states = rotor_model(self.params.replace(**dict(combo))).states
            if states != base:
                at = ", ".join(f"{k} = {v:g}" for k, v in combo)
                raise ParameterError(
                    f"{at}: the machine has {len(states)} states there, not its {len(base)} (its reduction keeps other "
                    "modes); a sweep keeps one state layout: sweep a range that keeps the same modes, or set "
                    "reduction = none (every degree of freedom)")

    # ---- shape ---------------------------------------------------------
    @property
    def axes(self) -> tuple[Axis, ...]:
        return (self.axis,) if self.axis2 is None else (self.axis, self.axis2)

    @property
    def directions(self) -> tuple[str, ...]:
        return ("up", "down") if self.continuation == "both" else (self.continuation,)

    @property
    def has_direction_dim(self) -> bool:
        return self.continuation == "both"

    @property
    def n_blocks(self) -> int:
        return -(-self.axis.size // self.block)

    @property
    def n_points(self) -> int:
        n2 = 1 if self.axis2 is None else self.axis2.size
        return self.axis.size * n2 * len(self.directions)

    def block_range(self, b: int) -> tuple[int, int]:
        return b * self.block, min((b + 1) * self.block, self.axis.size)

    def keys(self) -> list[tuple[int, int, int]]:
        n2 = 1 if self.axis2 is None else self.axis2.size
        return [(b, j, d) for d in range(len(self.directions)) for j in range(n2) for b in range(self.n_blocks)]

    # ---- work ----------------------------------------------------------
    def point(self, i: int, j: int) -> tuple[Params, float]:
        """Parameters and speed [rad/s] of grid point (i, j)."""
        values = {self.axis.name: float(self.axis.values[i])}
        if self.axis2 is not None:
            values[self.axis2.name] = float(self.axis2.values[j])
        speed = values.pop("speed", self.speed)
        return (self.params.replace(**values) if values else self.params), float(speed)

    def task(self, key: tuple[int, int, int]) -> BlockTask:
        b, j, d = key
        i0, i1 = self.block_range(b)
        direction = self.directions[d]
        stored = list(range(i0, i1))
        lead: list[int] = []
        if direction == "up":
            lead = list(range(max(0, i0 - self.lead), i0))
        elif direction == "down":
            stored.reverse()
            lead = list(range(min(self.axis.size, i1 + self.lead) - 1, i1 - 1, -1))
        return BlockTask(
            key=key,
            points=tuple(self.point(i, j) for i in lead + stored),
            n_lead=len(lead),
            indices=tuple(stored),
            continued=direction != "fresh",
            y0=self.y0,
            transient=int(self.transient),
            settle=self.settle,
            periods=int(self.periods),
            solver=self.solver,
            lyapunov_periods=int(self.lyapunov_periods),
        )

    # ---- identity ------------------------------------------------------
    def fingerprint(self) -> dict:
        """Everything that determines the numbers (what a resumed store must match)."""
        return {
            "parameters": self.params.to_dict() if isinstance(self.params, Params) else self.params.describe(),
            "axes": [{**ax.describe(), "values_sha256": _digest(ax.values)} for ax in self.axes],
            "speed": self.speed,
            "continuation": self.continuation,
            "periods": int(self.periods),
            "transient": int(self.transient),
            "settle": None if self.settle is None else {
                "tol": self.settle.tol, "max_order": int(self.settle.max_order), "min_transient": int(self.settle.min_transient)
            },
            "solver": describe_solver(self.solver),
            "block": int(self.block),
            "lead": int(self.lead),
            "y0": None if self.y0 is None else list(self.y0),
            "lyapunov_periods": int(self.lyapunov_periods),
        }

    def fingerprint_json(self) -> str:
        return json.dumps(self.fingerprint(), sort_keys=True)


def _digest(values: np.ndarray) -> str:
    return hashlib.sha256(np.ascontiguousarray(values, dtype="<f8").tobytes()).hexdigest()


def differences(stored: dict, wanted: dict, prefix: str = "") -> list[str]:
    """Human-readable list of the settings in which two fingerprints differ."""
    out: list[str] = []
    for key in sorted(set(stored) | set(wanted)):
        a, b = stored.get(key), wanted.get(key)
        if isinstance(a, dict) and isinstance(b, dict):
            out += differences(a, b, f"{prefix}{key}.")
        elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b) and all(isinstance(x, dict) for x in a + b):
            for n, (x, y) in enumerate(zip(a, b, strict=True)):
                out += differences(x, y, f"{prefix}{key}[{n}].")
        elif a != b:
            out.append(f"{prefix}{key}: store has {_short(a)}, this run {_short(b)}")
    return out


def _short(value, limit: int = 80) -> str:
    """``repr(value)``, cut to ``limit`` characters (a machine's table of films, say)."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."
