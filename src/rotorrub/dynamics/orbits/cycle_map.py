"""The time-T map of an autonomous flow with its monodromy, for cycles whose period is an unknown.

A :class:`CycleMap` evaluates, at a state ``y``, a time ``T`` and parameters
``p`` of an autonomous :class:`~rotorrub.dynamics.maps.Flow`:

* ``phi_T(y)`` and the monodromy ``M = d phi_T / dy`` from the variational
  equations integrated with the state (:func:`~rotorrub.dynamics.tangent.tangent_system`,
  compiled once per right-hand side; the flow's events and monitor kept, so
  the rotor's contact kink is stepped onto, not across);
* ``d phi_T / dT = f(phi_T(y))`` exactly (no difference of trajectories);
* ``SAMPLES`` equally spaced states along the run (the last is ``phi_T(y)``),
  from which :attr:`CycleEvaluation.amplitude` is the largest distance of a
  sample from their mean (2-norm, the state's units): a cycle's size, 0 on an
  equilibrium.

Also the right-hand side ``f(y, p)`` and its Jacobian (the system's ``jac``
where it has one, else central differences with step ``1e-7 max(1, |y_j|)``).
Only the sampling interval of the compiled system changes with ``T``, so a
new period compiles nothing.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, replace

import numpy as np

from ..errors import ParameterError
from ..integrate import Solver, integrate
from ..maps import Flow
from ..tangent import tangent_parameters, tangent_system
from .maps import default_solver

SAMPLES = 16  # states kept along one period (the cycle's amplitude)
MAX_STEPS = 200_000  # trial steps of one run before it fails (a Newton trial far from any cycle can be stiff)


@dataclass
class CycleEvaluation:
    """``phi_T(y)`` (``value``), ``monodromy`` (or None), ``flow_end = f(phi_T(y))``, the run's samples and status."""

    value: np.ndarray
    monodromy: np.ndarray | None
    flow_end: np.ndarray | None
    samples: np.ndarray | None
    acc: np.ndarray | None
    status: str = "ok"
    message: str | None = None

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def amplitude(self) -> float:
        """Largest 2-norm distance of the samples along the run from their mean (nan without samples)."""
        if self.samples is None or not self.samples.size:
            return math.nan
        return float(np.max(np.linalg.norm(self.samples - self.samples.mean(axis=0), axis=1)))


class CycleMap:
    """``(y, T, p) -> phi_T(y)`` of an autonomous :class:`Flow`, with ``M`` and ``f(phi_T(y))`` (module docstring).

    ``solver``: default ``auto`` at rtol 1e-9, atol 1e-11 (as the shooting
    of forced orbits), its step budget capped at ``MAX_STEPS``. Raises
    ParameterError for a forced flow.
    """

    def __init__(self, flow: Flow, solver: Solver | None = None) -> None:
        if not isinstance(flow, Flow):
            raise ParameterError(f"flow: a limit cycle is continued on an autonomous Flow, not a {type(flow).__name__}")
        if not flow.autonomous:
            raise ParameterError("flow: a forced flow's periodic orbits are continued by continue_branch; "
                                 "give an autonomous Flow (period=None)")
        self.flow = flow
        self.system = flow.sampled(1.0)
        self.n = self.system.n_states
        solver = solver or default_solver()
        if dataclasses.is_dataclass(solver) and hasattr(solver, "max_steps"):
            solver = replace(solver, max_steps=min(int(solver.max_steps), MAX_STEPS))
        self.solver = solver
        self._tangent = tangent_system(self.system, self.n)
        self.tangent_runs = 0
        self.state_runs = 0

    def refined(self, rtol: float, atol: float) -> CycleMap:
        """The same map integrated at ``rtol``/``atol`` or tighter (nothing compiled again)."""
        if not (dataclasses.is_dataclass(self.solver) and hasattr(self.solver, "rtol")):
            return self
        other = object.__new__(CycleMap)
        other.__dict__.update(self.__dict__)
        other.solver = replace(self.solver, rtol=min(float(self.solver.rtol), rtol), atol=min(float(self.solver.atol), atol))
        return other

    def rhs(self, y: np.ndarray, p: np.ndarray) -> np.ndarray:
        out = np.empty(self.n)
        self.system.rhs(0.0, np.ascontiguousarray(y, dtype=float), np.ascontiguousarray(p, dtype=float), out)
        return out

    def jacobian(self, y: np.ndarray, p: np.ndarray) -> np.ndarray:
        y = np.ascontiguousarray(y, dtype=float)
        p = np.ascontiguousarray(p, dtype=float)
        if self.system.jac is not None:
            J, dfdt = np.empty((self.n, self.n)), np.empty(self.n)
            self.system.jac(0.0, y, p, J, dfdt)
            return J
        J = np.empty((self.n, self.n))
        for j in range(self.n):
            e = 1e-7 * max(1.0, abs(y[j]))
            d = np.zeros(self.n)
            d[j] = e
            J[:, j] = (self.rhs(y + d, p) - self.rhs(y - d, p)) / (2.0 * e)
        return J

    def __call__(self, y: np.ndarray, T: float, p: np.ndarray, monodromy: bool = True) -> CycleEvaluation:
        n = self.n
        y = np.ascontiguousarray(y, dtype=float)
        p = np.ascontiguousarray(p, dtype=float)
        if not (T > 0 and math.isfinite(T)):
            return CycleEvaluation(np.full(n, np.nan), None, None, None, None, "invalid-period",
                                   f"the period {T!r} is not a finite number > 0")
        interval = float(T) / SAMPLES
        if monodromy:
            self.tangent_runs += 1
            pa = tangent_parameters(self.system, p) if self.system.tangent is not None else p
            Y = np.concatenate([y, np.eye(n).ravel()])  # column j of M starts as e_j (rows of the block: tangent j)
            tr = integrate(replace(self._tangent, p=np.ascontiguousarray(pa), period=interval), Y, self.solver,
                           transient=0, periods=SAMPLES)
        else:
            self.state_runs += 1
            tr = integrate(replace(self.system, p=p, period=interval), y, self.solver, transient=0, periods=SAMPLES)
        if not tr.ok:
            at = tr.t_fail if tr.t_fail is not None else tr.t_end
            return CycleEvaluation(tr.y_final[:n].copy(), None, None, None, tr.acc.copy(), tr.status,
                                   f"the integration stopped with {tr.status} at t = {at:.6g}")
        end = tr.y_final[:n].copy()
        M = tr.y_final[n:].reshape(n, n).T.copy() if monodromy else None
        return CycleEvaluation(end, M, self.rhs(end, p), tr.samples[:, :n].copy(), tr.acc.copy())
