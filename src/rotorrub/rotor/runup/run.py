"""Integrate the rotor through a speed profile: the run-up / coast-down driver.

>>> import rotorrub
>>> from rotorrub.rotor.runup import Linear
>>> p = rotorrub.load_params("paper-rigid-calibrated")
>>> r = rotorrub.runup(p, Linear(200.0, 260.0, rate=20.0))
>>> r.status, r.tracking["speed"].shape          # one entry per revolution
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ...dynamics.integrate import Output, Solver, integrate
from ..models.rotor import merge_accumulators
from ..models.runup import runup_system
from ..params import Params
from ..params.schema import ParameterError, check_params
from ..models.model import check_model_params
from ..progress import Progress, Reporter
from ..specs import DEFAULT_MAX_TRANSIENT
from ..specs.runup import MAX_STEPS_PER_CALL, RUNUP_SAMPLES_PER_REV, RunupSpec
from ..simulation import simulate
from .profiles import Profile
from .result import RunupResult
from ..models.model import initial_state, rotor_model

# The compiled loop cannot see Ctrl-C or SIGTERM: Python raises them only when a call returns. So the run
# is integrated in calls of about CHUNK_STEPS trial steps (short, so a stop acts promptly), sized from the steps per revolution
# counted so far (counts, not clocks: the same run gives the same result), and no call may take more than
# MAX_STEPS_PER_CALL trial steps (rotor.specs.runup): a call that reaches it is retaken with fewer revolutions,
# and one revolution that needs more is a numerical failure (max-steps), never an endless loop.
CHUNK_STEPS = 50_000
RETAKE_SHARE = 8  # a retaken call covers this many times fewer revolutions


def settled_start(params: Params, speed: float, solver: Solver | None = None, y0: np.ndarray | None = None) -> tuple[np.ndarray, dict]:
    """The state on the settled motion at ``speed`` [rad/s], at shaft angle 0 mod 2 pi.

    A constant-speed run as ``simulate(..., transient="auto")`` (at most
    500 revolutions, ending at a whole revolution); with the rotor's
    variables d/dtau = d/dphi at constant speed, its final state is the
    run-up's initial rotor state. Returns the state and a small report.
    """
    sim = simulate(params, speed, transient="auto", periods=1, samples_per_period=0, solver=solver, y0=y0)
    info = {"speed": speed, "revolutions": sim.transient_used + 1, "settled_order": sim.settled_order, "status": sim.status}
    if sim.status == "ok" and sim.transient_used >= DEFAULT_MAX_TRANSIENT:
        info["note"] = "did not settle within the maximum transient; starting from where it ended"
    return sim.trajectory.y_final.copy(), info


def runup(
    params: Params,
    profile: Profile,
    *,
    initial: np.ndarray | None = None,
    settle: bool | None = None,
    samples_per_revolution: int = RUNUP_SAMPLES_PER_REV,
    solver: Solver | None = None,
    progress: Progress = None,
    node: str | None = None,
) -> RunupResult:
    """Integrate the rotor through ``profile`` and keep what order tracking and spectra need.

    Start: the settled motion at the profile's start speed
    (:func:`settled_start`) unless ``initial`` is given (the dimensionless
    rotor state of :func:`rotorrub.simulate`: lengths / h, d/dtau), which
    is then the run-up's first state; ``settle=True`` with ``initial``
    settles from it instead, ``settle=False`` without starts at rest. The run covers ``profile.revolutions`` whole
    revolutions from phi = 0, t = 0: one keyphasor sample at each
    ``phi = 2 pi n`` (exact, the integrator lands on it) and
    ``samples_per_revolution`` dense samples per revolution, uniform in
    shaft angle. ``solver`` defaults to the one of ``simulate`` (``auto``,
    rtol 1e-7, atol 1e-9 on the dimensionless state). ``progress``: by
    revolution (:mod:`rotorrub.rotor.progress`). ``params`` may be a finite-element machine, ``node`` the node it
    tracks (:func:`run_runup`).

    A physical failure (bearing failure, blow-up) does not raise: the run
    stops there and ``result.status`` says so. Raises
    :class:`~rotorrub.rotor.params.ParameterError` for unusable input (the rules
    of :class:`~rotorrub.rotor.specs.runup.RunupSpec`).
    """
    check_model_params(params, "runup")
    spec = RunupSpec(profile=profile, initial=None if initial is None else tuple(np.ravel(initial)), settle=settle,
                     samples_per_revolution=samples_per_revolution, solver=solver)
    return run_runup(params, spec, progress=progress, node=node)


def _next_chunk(steps_per_rev: float | None, remaining: int, cap: int) -> int:
    """Revolutions in the next call: about CHUNK_STEPS trial steps (a quarter of the call's ``cap`` at most, so that
    a stretch a few times harder than the last fits) at the last call's rate; one revolution to measure it."""
    if steps_per_rev is None:
        return 1
    target = min(CHUNK_STEPS, cap // 4)
    return int(min(max(target // max(steps_per_rev, 1.0), 1), remaining))


def _allocate(shape: tuple[int, int], what: str) -> np.ndarray:
    try:
        return np.full(shape, np.nan)
    except (MemoryError, ValueError):  # ValueError: more elements than an array can index
        raise ParameterError(f"samples_per_revolution: the {what} ({shape[0]:,} x {shape[1]} values) do not fit in memory; "
                             "ask for fewer revolutions or samples per revolution") from None


def run_runup(params: Params, spec: RunupSpec, *, progress: Progress = None, node: str | None = None) -> RunupResult:
    """Run a validated :class:`~rotorrub.rotor.specs.runup.RunupSpec` (what :func:`runup` does after building one).

    ``progress`` by revolution, after each compiled call (:mod:`rotorrub.rotor.progress`). A constant-speed
    start that fails is a result too: no revolutions, its status, ``start["status"]`` saying so.
    A KeyboardInterrupt (Ctrl-C, or SIGTERM through the command line's handler) propagates within one
    compiled call, at most :data:`~rotorrub.rotor.specs.runup.MAX_STEPS_PER_CALL` trial steps.

    ``params`` may be a finite-element machine (:class:`~rotorrub.rotor.fe.machine.Machine`,
    :mod:`rotorrub.rotor.fe.runup`); ``node`` then names the node whose orders are tracked (default its
    first rub station's, :attr:`~rotorrub.rotor.models.model.RotorModel.disk`).
    """
    machine = not isinstance(params, Params)
    if machine:
        check_model_params(params, "runup")
    else:
        check_params(params, "runup")
    model = rotor_model(params)
    if node is not None and (not machine or str(node) not in model.stations or not str(node).isdigit()):
        nodes = ", ".join(k for k in model.stations if k.isdigit()) if machine else "none: the Jeffcott rotor tracks its disk"
        raise ParameterError(f"node: unknown node {node!r}; nodes with a lateral state are {nodes}")
    profile, solver, K = spec.profile, spec.solver, spec.samples_per_revolution
    w_ref = profile.start
    n = model.n_states
    y_rotor = initial_state(params, spec.initial)
    start_info: dict = {"settled": False}
    if machine:
        from ..fe.runup import fe_runup_system

        system = fe_runup_system(params, w_ref, profile.block())
        merge = model.merge_accumulators
    else:
        system = runup_system(params, w_ref, profile.block())
        merge = merge_accumulators
    counts = {"accepted": 0, "rejected": 0, "rhs": 0, "jac": 0, "events": 0, "stiff_steps": 0}
    acc = np.array(system.acc_init, dtype=float)

    def result(keyphasor: np.ndarray, dense: np.ndarray, status: str, phi_fail: float | None) -> RunupResult:
        return RunupResult(params=params, profile=profile, solver=solver, samples_per_revolution=K, keyphasor=keyphasor,
                           dense=dense, acc=acc, status=status, phi_fail=phi_fail, counts=counts, start=start_info,
                           speed_ref=w_ref, node=None if node is None else str(node))

    if spec.settle:
        y_rotor, info = settled_start(params, w_ref, solver, y_rotor)
        start_info = {"settled": True, **info}
        if info["status"] != "ok":
            return result(np.empty((0, n + 1)), np.empty((0, n + 1)), info["status"], None)
    total = profile.revolutions
    keyphasor = _allocate((total, n + 1), "keyphasor samples")
    dense = _allocate((total * K, n + 1), "dense samples")
    call_solver = dataclasses.replace(solver, max_steps=min(int(solver.max_steps), MAX_STEPS_PER_CALL))
    y = np.concatenate([y_rotor, [0.0]])
    report = Reporter(progress, total, "runup", "rev")
    try:
        status, t_fail, done = _integrate_runup(system, y, solver, call_solver, K, total, keyphasor, dense, acc, counts, report,
                                                model.disk.x, merge)
    finally:
        report.close()
    return result(keyphasor[:done], dense[: done * K], status, t_fail)


def _integrate_runup(system, y, solver, call_solver, K, total, keyphasor, dense, acc, counts, report, disk_x, merge=merge_accumulators):
    """The run-up's compiled calls, filling ``keyphasor`` and ``dense``; returns ``(status, t_fail, revolutions done)``."""
    done = 0
    status, t_fail = "ok", None
    chunk = 0
    rate = None  # trial steps per revolution of the last call
    while done < total:
        chunk = min(chunk, total - done) if chunk else _next_chunk(rate, total - done, call_solver.max_steps)
        traj = integrate(system, y, call_solver, transient=0, periods=chunk, output=Output(samples_per_period=K), t0=2 * math.pi * done)
        if traj.status == "max-steps" and chunk > 1 and call_solver.max_steps < solver.max_steps:
            chunk = max(1, chunk // RETAKE_SHARE)  # a harder stretch than the steps so far foretold: retake it shorter
            continue
        keyphasor[done : done + chunk] = traj.samples
        dense[done * K : (done + chunk) * K] = traj.dense
        merge(acc, traj.acc)
        counts["accepted"] += traj.n_accepted
        counts["rejected"] += traj.n_rejected
        counts["rhs"] += traj.n_rhs
        counts["jac"] += traj.n_jac
        counts["events"] += traj.n_events
        counts["stiff_steps"] += traj.n_stiff_steps
        if not traj.ok:
            status, t_fail = traj.status, traj.t_fail
            done += int(np.isfinite(traj.samples[:, disk_x]).sum())  # the revolutions reached
            break
        done += chunk
        rate = (traj.n_accepted + traj.n_rejected) / chunk
        chunk = 0
        y = traj.y_final
        report.update(done)
    return status, t_fail, done
