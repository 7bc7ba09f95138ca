"""Periodic orbits of the rotor, their Floquet multipliers, and branches over speed or any parameter.

The generic shooting and continuation are in :mod:`rotorrub.dynamics.orbits`; this
module builds the rotor's period map and parameter vector:

* The rotor's time is ``tau = speed * t`` (``models/rotor.py``), so the
  forcing period is always ``2 pi`` and the speed enters only through the
  dimensionless coefficients (``params/nondim.py``): continuing in speed
  rebuilds the coefficient vector at each speed; continuing in another key
  (``ks``, ``c``, ``mu``, ``h``, ``em``, ...) rebuilds it from the
  parameters with that key changed, at a fixed speed.
* States are simulate's: lengths / h, derivatives d/dtau, at tau = 2 pi k.
  A pinned journal (``bearing = rigid``) is held at zero (left out of the
  multipliers, which would otherwise include four trivial ones).
* **Grazing**: beside fold, period doubling and Neimark-Sacker, the branch
  locates where the orbit's largest |disk - stator| / h (the monitor's
  extreme over the orbit, on each step's interpolant) crosses 1: the onset
  of rub on that orbit, or the loss of contact; and, for the rigid stator,
  where the smallest |disk| / h crosses 1 (full annular rub begins or
  ends). The contact force is continuous there, so the multipliers are
  continuous through a grazing point, but not smooth: they turn a corner
  (the tangent equations need no saltation matrix; the monodromy's
  derivative in the parameter jumps).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..dynamics.integrate import Solver
from .specs import default_solver
from .specs.orbits import BRANCH_MAX_PERIOD, BRANCH_MAX_POINTS, BRANCH_STEP, CURVE_MAX_POINTS, ORBIT_MAX_ITER, ORBIT_TOL, BranchSpec, CurveSpec, OrbitSpec
from .models import rotor_system
from .models.rotor import ACC_MAX_RADIUS, ACC_MIN_AMPLITUDE
from ..dynamics.orbits import Branch, Orbit, continue_branch, find_orbit
from .params import ParameterError, Params
from .params.schema import check_params
from .progress import Progress, Reporter
from .params.nondim import coefficients
from .simulation import check_speed, failure_kind, simulate
from .models.model import check_model_params, initial_state, rotor_model

if TYPE_CHECKING:
    import xarray as xr


def _frozen(params: Params) -> tuple[int, ...]:
    """The states shooting leaves out: the pinned ones (their multipliers would be trivial)."""
    return rotor_model(params).pinned(params.bearing)  # a machine pins nothing (its supports are out of its coordinates)


def _num(v) -> float | None:
    v = float(v)
    return v if math.isfinite(v) else None


def _state_dict(names, state) -> dict[str, float | None]:
    return {k: _num(v) for k, v in zip(names, state, strict=True)}


def _multipliers_json(mult) -> list[list[float | None]]:
    return [[_num(m.real), _num(m.imag)] for m in mult]


def start_from_rest(params: Params, speed: float, n: int = 1) -> tuple[np.ndarray, str, str | None]:
    """The state at the end of a transient from rest (``transient="auto"``, at most 500 revolutions).

    Returns ``(state, status, message)``.
    """
    r = simulate(params, speed, transient="auto", periods=max(1, int(n)), samples_per_period=0)
    return r.trajectory.y_final.copy(), r.status, r.message


@dataclass
class OrbitResult:
    """A periodic orbit of the rotor at ``speed`` [rad/s] (see :class:`rotorrub.dynamics.orbits.Orbit`)."""

    params: Params
    speed: float
    orbit: Orbit
    start: str  # "transient from rest" or "given"
    solver: Solver | None = None  # the shooting runs' method: whether a bearing failure is trusted depends on its rtol

    state = property(lambda self: self.orbit.state)
    multipliers = property(lambda self: self.orbit.multipliers)
    eigenvectors = property(lambda self: self.orbit.eigenvectors)
    residual = property(lambda self: self.orbit.residual)
    status = property(lambda self: self.orbit.status)
    stable = property(lambda self: self.orbit.stable)
    max_abs = property(lambda self: self.orbit.max_abs)
    n = property(lambda self: self.orbit.n)

    @property
    def converged(self) -> bool:
        """Newton reached the tolerance: the orbit is one (``status`` ``ok``)."""
        return self.orbit.status == "ok"

    @property
    def failure_kind(self) -> str | None:
        """How the runs failed, as :func:`rotorrub.rotor.simulation.failure_kind` says for a simulation:
        ``"physical"`` (bearing failure at a trusted tolerance), ``"numerical"`` (the integrator's failures);
        None when nothing failed (``ok``, or Newton stopping short: ``not-converged``, see :attr:`converged`)."""
        if self.orbit.status in ("ok", "not-converged"):
            return None
        return failure_kind(self.orbit.status, self.solver or default_solver("shooting"))

    @property
    def max_relative_radius(self) -> float:
        """Largest |disk - stator| / h over the orbit (1: grazing; above: it rubs)."""
        acc = self.orbit.acc
        return float(acc[ACC_MAX_RADIUS]) if acc is not None else math.nan

    def summary(self) -> dict[str, Any]:
        """What ``rotorrub floquet --json`` prints."""
        o = self.orbit
        out = {
            "speed": self.speed,
            "n": o.n,
            "state": _state_dict(rotor_model(self.params).states, o.state),
            "multipliers": _multipliers_json(o.multipliers),
            "max_abs": _num(o.max_abs) if o.multipliers.size else None,
            "stable": o.stable,
            "residual": _num(o.residual),
            "status": o.status,
            "converged": self.converged,
            "failure_kind": self.failure_kind,
            "start": self.start,
            "max_relative_radius": _num(self.max_relative_radius),
            "newton_steps": o.iterations,
            "trajectories": {"with_tangents": o.tangent_runs, "state_only": o.state_runs},
        }
        if o.message:
            out["message"] = o.message
        if not isinstance(self.params, Params):  # a machine: each rub station over the orbit
            out["machine"] = self.params.source
            out["rub_stations"] = self.rub_stations()
        return out

    def rub_stations(self) -> list[dict[str, Any]]:
        """A machine's rub stations over one period of the converged orbit (``node``, ``max_relative_radius``,
        ``rub_fraction``, ``rub``, ``whirl``: :meth:`~rotorrub.rotor.simulation.SimulationResult.rub_stations`);
        empty for the Jeffcott rotor or an orbit not found."""
        if isinstance(self.params, Params) or not self.converged:
            return []
        # One more run over the orbit's n revolutions from its state: the per-station maxima, contact times and
        # winding come from the same monitor and time series as simulate's (the shooting runs keep no time series).
        r = simulate(self.params, self.speed, transient=0, periods=self.n, y0=self.orbit.state, solver=self.solver)
        return r.rub_stations()

    def plot(self, path=None):
        """The multipliers in the complex plane with the unit circle."""
        from .plots.orbits import plot_multipliers

        return plot_multipliers(self.multipliers, path, title=f"Floquet multipliers, period-{self.n} orbit at {self.speed:g} rad/s")


def rotor_orbit(
    params: Params,
    speed: float,
    n: int = 1,
    y0: np.ndarray | None = None,
    *,
    solver: Solver | None = None,
    tol: float = ORBIT_TOL,
    max_iter: int = ORBIT_MAX_ITER,
) -> OrbitResult:
    """The rotor's period-``n`` orbit at ``speed`` [rad/s] near ``y0`` and its Floquet multipliers.

    ``y0``: dimensionless state at tau = 0 (lengths / h, d/dtau); default:
    the end of a transient from rest (at most 500 revolutions, ended early
    when the Poincare samples repeat). Newton's method on the n-fold
    revolution map (:func:`rotorrub.dynamics.orbits.find_orbit`; ``solver`` default
    ``auto`` at rtol 1e-9). A start far from any orbit gives status
    ``not-converged`` with the residual; a bearing failure on the way, that
    status. Raises ParameterError for a bad speed, ``n`` or ``y0``
    (the rules of :class:`~rotorrub.rotor.specs.orbits.OrbitSpec`).
    """
    params = check_model_params(params, "rotor_orbit")
    spec = OrbitSpec(speed=speed, n=n, y0=None if y0 is None else tuple(np.ravel(y0)), solver=solver, tol=tol,
                     max_iter=max_iter)
    return run_orbit(params, spec)


def run_orbit(params: Params, spec: OrbitSpec) -> OrbitResult:
    """Run a validated :class:`~rotorrub.rotor.specs.orbits.OrbitSpec` (what :func:`rotor_orbit` does after building one;
    ``params`` a finite-element machine too)."""
    params = check_model_params(params, "run_orbit")
    speed, n = spec.speed, spec.n
    system = rotor_system(params, speed)
    if spec.y0 is None:
        y, st, msg = start_from_rest(params, speed, n)
        start = "transient from rest"
        if st != "ok":
            nan = np.full(len(rotor_model(params).free(params.bearing)), np.nan + 0j)
            orbit = Orbit(state=y, multipliers=nan, eigenvectors=np.diag(nan), residual=math.nan, status=st, n=n,
                          p=system.p, message=f"the transient from rest failed: {msg}")
            # The failed run is the transient (simulate's method), not a shooting run: its tolerance says
            # whether a bearing failure is trusted.
            return OrbitResult(params, speed, orbit, start, default_solver())
    else:
        y, start = initial_state(params, spec.y0), "given"
    orbit = find_orbit(system, y, n=n, solver=spec.solver, tol=spec.tol, max_iter=spec.max_iter, frozen=_frozen(params))
    return OrbitResult(params, speed, orbit, start, spec.solver)


def _parameter_function(params: Params, spec: BranchSpec) -> Callable[[float], np.ndarray]:
    """The coefficient vector as a function of the continued parameter's value (``spec`` checked against ``params``)."""
    if not isinstance(params, Params):  # a machine (speed only: BranchSpec.check_params): its packed matrices
        return lambda v: rotor_system(params, check_speed(v)).p
    if spec.param == "speed":
        return lambda v: coefficients(params, check_speed(v))
    return lambda v: coefficients(params.replace(**{spec.param: float(v)}), spec.speed)


# The rotor's own bifurcation tests: the monitor's extreme over the orbit, minus 1, changes sign
# at a grazing point. Name -> (accumulator slot, what the zero means).
GRAZING_TESTS = {
    "grazing": (ACC_MAX_RADIUS, "the orbit's largest |disk - stator| reaches h: rub begins (or contact is lost) on this orbit"),
    "grazing-full-rub": (ACC_MIN_AMPLITUDE, "the orbit's smallest |disk| reaches h: full annular rub begins or ends"),
}


def grazing_distance(kind: str, acc) -> float:
    """Test ``kind`` of :data:`GRAZING_TESTS` on an orbit's monitor accumulators: its radius [h] minus 1 (0 at grazing)."""
    return float(acc[GRAZING_TESTS[kind][0]]) - 1.0


def _branch_test(kind: str) -> Callable[[Any], float]:
    """Test ``kind`` on a branch point (for :func:`~rotorrub.dynamics.orbits.continue_branch`), with its ``detail``."""
    def test(pt) -> float:
        return grazing_distance(kind, pt.acc)

    test.detail = GRAZING_TESTS[kind][1]  # type: ignore[attr-defined]
    return test


def _station_test(k: int, node: int, acc_index: int) -> Callable[[Any], float]:
    """Grazing of a machine's rub station ``k`` (at ``node``): its largest relative radius over the orbit minus 1."""
    def test(pt) -> float:
        return float(pt.acc[acc_index]) - 1.0

    test.detail = f"the orbit's largest |node {node} - stator| reaches its clearance: rub begins (or contact is lost) there"  # type: ignore[attr-defined]
    return test


def grazing_tests(params: Params) -> dict[str, Callable[[Any], float]]:
    """The grazing tests that apply (branches of orbits here, the whirl cycle in :mod:`.whirl`): full annular
    rub only about a stator fixed at the origin; a machine: the grazing of each rub station (``grazing-node-3``)."""
    if not isinstance(params, Params):
        return {f"grazing-node-{st.node}": _station_test(k, st.node, st.acc)
                for k, st in enumerate(rotor_model(params).rub_stations)}
    kinds = ["grazing"] + (["grazing-full-rub"] if rotor_model(params).stator is None else [])
    return {kind: _branch_test(kind) for kind in kinds}


@dataclass
class BranchResult:
    """Branches of rotor orbits in ``param`` (see :class:`rotorrub.dynamics.orbits.Branch`), with the JSON and dataset views."""

    params: Params
    param: str
    speed: float | None
    branch: Branch
    solver: Solver
    start_note: str

    @property
    def branches(self) -> list[Branch]:
        return self.branch.all_branches()

    @property
    def bifurcations(self):
        return self.branch.all_bifurcations()

    values = property(lambda self: self.branch.values)
    states = property(lambda self: self.branch.states)
    multipliers = property(lambda self: self.branch.multipliers)
    stable = property(lambda self: self.branch.stable)

    def summary(self) -> dict[str, Any]:
        """What ``rotorrub continue --json`` prints."""
        names = rotor_model(self.params).states
        stations = getattr(rotor_model(self.params), "rub_stations", ())  # a machine's, each with its own grazing test
        out_branches = []
        for br in self.branches:
            out_branches.append({
                "n": br.n,
                "status": br.status,
                "message": br.message,
                "points": [{"value": float(pt.value), "state": _state_dict(names, pt.state),
                            "multipliers": _multipliers_json(pt.multipliers), "stable": pt.stable,
                            "max_relative_radius": _num(pt.acc[ACC_MAX_RADIUS]) if pt.acc is not None else None,
                            **({"rub_stations": [{"node": st.node, "max_relative_radius": _num(pt.acc[st.acc])}
                                                 for st in stations]} if stations and pt.acc is not None else {})}
                           for pt in br.points],
            })
        return {"param": self.param, "speed": self.speed, "start": self.start_note, "branches": out_branches,
                "bifurcations": [b.summary() for b in self.bifurcations]}

    def to_dataset(self) -> xr.Dataset:
        """All branches along one ``point`` dimension (``branch`` index and ``n`` per point), bifurcations along ``bifurcation``."""
        import json

        import xarray as xr

        from .datasets import provenance_attrs

        pts = [(i, br.n, pt) for i, br in enumerate(self.branches) for pt in br.points]
        names = list(rotor_model(self.params).states)
        k = max((pt.multipliers.size for _, _, pt in pts), default=0)

        def mult(pt):
            m = np.full(k, np.nan + 0j)
            m[: pt.multipliers.size] = pt.multipliers
            return m

        M = np.array([mult(pt) for _, _, pt in pts]).reshape(len(pts), k)
        bifs = self.bifurcations
        ds = xr.Dataset(
            {
                "value": ("point", np.array([pt.value for _, _, pt in pts], dtype=float)),
                "branch": ("point", np.array([i for i, _, _ in pts], dtype=np.int32)),
                "period": ("point", np.array([n for _, n, _ in pts], dtype=np.int32)),
                "state": (("point", "state_name"), np.array([pt.state for _, _, pt in pts], dtype=float).reshape(len(pts), len(names))),
                "multiplier_real": (("point", "multiplier"), M.real),
                "multiplier_imag": (("point", "multiplier"), M.imag),
                "stable": ("point", np.array([pt.stable for _, _, pt in pts], dtype=np.int8)),
                "max_relative_radius": ("point", np.array([pt.acc[ACC_MAX_RADIUS] if pt.acc is not None else np.nan for _, _, pt in pts], dtype=float)),
                "bifurcation_kind": ("bifurcation", np.array([b.kind for b in bifs], dtype=object).astype(str)),
                "bifurcation_value": ("bifurcation", np.array([b.value for b in bifs], dtype=float)),
                "bifurcation_period": ("bifurcation", np.array([b.n for b in bifs], dtype=np.int32)),
            },
            coords={"state_name": names},
        )
        ds.attrs.update(provenance_attrs(self.params, self.solver))
        ds.attrs["continued_param"] = self.param
        ds.attrs["speed"] = float(self.speed) if self.speed is not None else math.nan
        ds.attrs["bifurcations_json"] = json.dumps([b.summary() for b in bifs])
        ds["value"].attrs["long_name"] = self.param + (" [rad/s]" if self.param == "speed" else " [SI]")
        ds["state"].attrs["units"] = "lengths / h, derivatives d/dtau, at tau = 2 pi k"
        return ds

    def plot(self, path=None, coordinate: str = "x1", background=None):
        """Branch diagram: stable solid, unstable dashed, bifurcations marked and labelled."""
        from .plots.orbits import plot_branches

        return plot_branches(self, path, coordinate=coordinate, background=background)


def rotor_branch(
    params: Params,
    param: str = "speed",
    *,
    to: float,
    start: float | None = None,
    y0: np.ndarray | None = None,
    n: int = 1,
    speed: float | None = None,
    step: float = BRANCH_STEP,
    max_points: int = BRANCH_MAX_POINTS,
    solver: Solver | None = None,
    tol: float = ORBIT_TOL,
    switch: bool = True,
    max_period: int = BRANCH_MAX_PERIOD,
    progress: Progress = None,
) -> BranchResult:
    """Continue the rotor's period-``n`` orbit in ``param`` from ``start`` to ``to`` (see :func:`rotorrub.dynamics.orbits.continue_branch`).

    ``param="speed"`` [rad/s] (``start`` required) or any numeric key of the
    parameters (SI; ``start`` defaults to its value in ``params``; then
    ``speed`` is the fixed shaft speed). ``y0``: the start state (default:
    the end of a transient from rest at the start value). ``step``: first
    arclength step in (state / h) + (share of the interval) units. Stops
    where the branch leaves the interval, after ``max_points`` points per
    branch, or at a physical failure (its status on the branch, e.g.
    ``bearing-failure``). Period doublings switch to the period-2n branch up
    to period ``max_period`` (default 4: in a chaotic range a cascade to 16
    multiplies the branches and costs minutes). Grazing points are located beside the bifurcations
    (module docstring). Raises ParameterError for a parameter the model
    ignores, an unknown one, or a bad range (the rules of
    :class:`~rotorrub.rotor.specs.orbits.BranchSpec`).
    """
    params = check_model_params(params, "rotor_branch")
    spec = BranchSpec(param=param, to=to, start=start, speed=speed, n=n, y0=None if y0 is None else tuple(np.ravel(y0)),
                      step=step, max_points=max_points, max_period=max_period, switch=switch, tol=tol, solver=solver)
    return run_branch(params, spec, progress=progress)


def run_branch(params: Params, spec: BranchSpec, *, progress: Progress = None) -> BranchResult:
    """Run a validated :class:`~rotorrub.rotor.specs.orbits.BranchSpec` (what :func:`rotor_branch` does after building one).

    ``progress`` by point, after each (:mod:`rotorrub.rotor.progress`; the total is ``max_points``
    without branch switching, unknown (0) with it).
    """
    params = check_model_params(params, "run_branch")  # a finite-element machine too (in speed)
    spec.check_params(params)
    param, n, solver = spec.param, spec.n, spec.solver
    p_of = _parameter_function(params, spec)
    start = spec.start_value(params)
    if param == "speed":
        at, run_speed = params, start
    else:
        at, run_speed = params.replace(**{param: start}), spec.speed
    system = rotor_system(at, run_speed)
    if spec.y0 is None:
        y, st, msg = start_from_rest(at, run_speed, n)
        note = "transient from rest"
        if st != "ok":
            return BranchResult(params, param, spec.speed, Branch(n=n, status=st, message=f"the transient from rest failed: {msg}"),
                                solver, note)
    else:
        y, note = initial_state(params, spec.y0), "given"
    tests = grazing_tests(params)
    with Reporter(progress, 0 if spec.switch else spec.max_points, "continue", "pt") as report:
        br = continue_branch(system, y, None, param=p_of, to=spec.to, start=start, n=n, solver=solver,
                             step=spec.step, max_points=spec.max_points, tol=spec.tol, tests=tests, switch=spec.switch,
                             max_period=spec.max_period, frozen=_frozen(params),
                             progress=lambda n_branch, value: report.advance(1, f"period-{n_branch} at {param} = {value:.6g}"))
    return BranchResult(params, param, spec.speed, br, solver, note)


def stable_orbits_at(result: BranchResult, speeds, *, skip: Callable[[float, np.ndarray], bool] | None = None) -> list[dict[str, Any]]:
    """The branch's stable orbits at given ``speeds`` [rad/s] (where the branch passes them stably).

    Branch points do not land on given speeds: between two stable
    neighbours the orbit at a speed starts from the linearly interpolated
    state and is corrected there by Newton (:func:`rotor_orbit`), so what is
    returned is the orbit at exactly that speed. ``skip(speed, interpolated
    state)`` may spare the Newton run where the caller already knows the
    answer. Returns ``[{"speed", "n", "state" (full, simulate's units),
    "stable": True}]``, ordered along the branches.
    """
    out = []
    speeds = np.asarray(speeds, dtype=float)
    for br in result.branches:
        for a, b in zip(br.points[:-1], br.points[1:], strict=False):
            if not (a.stable and b.stable) or a.value == b.value:
                continue
            lo, hi = sorted((a.value, b.value))
            for w in speeds[(speeds >= lo) & (speeds <= hi)]:
                x = a.state + (b.state - a.state) * (float(w) - a.value) / (b.value - a.value)
                if skip is not None and skip(float(w), x):
                    continue
                orbit = rotor_orbit(result.params, float(w), n=br.n, y0=x)
                if orbit.status == "ok" and orbit.stable:
                    out.append({"speed": float(w), "n": br.n, "state": np.asarray(orbit.state, dtype=float), "stable": True})
    return out


def branch_findings(result: BranchResult, sweep: xr.Dataset | None = None, *, coordinate: str = "x1",
                    rtol: float = 1e-3) -> dict[str, Any]:
    """What the reproduction reports of a speed branch: every bifurcation, and where a stable orbit coexists.

    ``sweep``: a bifurcation store's Dataset over speed (``rotorrub.sweep``,
    continuation ``fresh``: the motion found from rest). A stable orbit of
    the branch at a sweep speed (:func:`stable_orbits_at`) coexists with what
    the sweep found when none of that speed's Poincare samples is within
    ``rtol`` times the sweep's range of ``coordinate`` of the orbit's
    ``coordinate``. Returns plain JSON: ``bifurcations`` (kind, value [rad/s],
    n, detail) and ``coexisting`` (list of {"speed", "state"}; None
    without a sweep).
    """
    out: dict[str, Any] = {
        "param": result.param,
        "branches": [{"n": br.n, "points": len(br.points), "status": br.status, "message": br.message,
                      "range": [float(br.values.min()), float(br.values.max())] if br.points else None}
                     for br in result.branches],
        "bifurcations": [{"kind": b.kind, "value": float(b.value), "n": b.n, "detail": b.detail} for b in result.bifurcations],
        "coexisting": None,
    }
    if sweep is None or result.param != "speed":
        return out
    names = list(rotor_model(result.params).states)
    j = names.index(coordinate)
    speeds = np.asarray(sweep["speed"].values, dtype=float)
    pts = sweep["poincare"].sel(state=coordinate)
    if "direction" in pts.dims:
        pts = pts.isel(direction=0)
    pts = np.asarray(pts.transpose("speed", "sample").values, dtype=float)
    scale = float(np.nanmax(pts) - np.nanmin(pts)) if np.isfinite(pts).any() else 1.0
    tol = rtol * max(scale, 1e-12)
    near = {float(w): i for i, w in enumerate(speeds)}
    found = {}
    for orbit in stable_orbits_at(result, speeds, skip=lambda w, x: not np.isfinite(pts[near[w]]).any()
                                  or np.nanmin(np.abs(pts[near[w]] - x[j])) <= 10 * tol):
        samples = pts[near[orbit["speed"]]]
        if orbit["speed"] not in found and np.nanmin(np.abs(samples - orbit["state"][j])) > tol:
            found[orbit["speed"]] = [_num(v) for v in orbit["state"]]
    out["coexisting"] = [{"speed": s, "state": st} for s, st in sorted(found.items())]
    return out


def _curve_test(kind: str) -> Callable[[Any, Any, Any], float] | None:
    """Test ``kind`` of :data:`GRAZING_TESTS` on a curve's evaluation (for
    :func:`~rotorrub.dynamics.orbits.curves.continue_curve`); None for the generic bifurcations."""
    if kind not in GRAZING_TESTS:
        return None
    return lambda mult, ev, state: grazing_distance(kind, ev.acc)


def rotor_curve(
    params: Params,
    bifurcation,
    param: str = "speed",
    param2: str = "ks",
    *,
    to2: float,
    start2: float | None = None,
    speed: float | None = None,
    step: float = BRANCH_STEP,
    max_points: int = CURVE_MAX_POINTS,
    solver: Solver | None = None,
    progress: Progress = None,
):
    """The curve of a located bifurcation of a rotor branch in the plane (``param``, ``param2``).

    ``bifurcation``: one of :attr:`BranchResult.bifurcations` (fold, period
    doubling, Neimark-Sacker or grazing; branch points are refused) found on a
    branch in ``param``. ``param2`` (a numeric key, SI) goes from its value in
    ``params`` (or ``start2``) towards ``to2``; ``param`` follows the curve.
    ``speed``: the fixed shaft speed when neither parameter is speed.
    Returns a :class:`rotorrub.dynamics.orbits.curves.Curve` (``values``:
    ``param``, ``values2``: ``param2``). Raises ParameterError for an
    ignored or unknown key or a bad range (the rules of
    :class:`~rotorrub.rotor.specs.orbits.CurveSpec`).
    """
    params = check_params(params, "rotor_curve")
    spec = CurveSpec(param=param, param2=param2, to2=to2, start2=start2, speed=speed, step=step, max_points=max_points,
                     solver=solver)
    return run_curve(params, bifurcation, spec, progress=progress)


def run_curve(params: Params, bifurcation, spec: CurveSpec, *, progress: Progress = None):
    """Run a validated :class:`~rotorrub.rotor.specs.orbits.CurveSpec` from ``bifurcation`` (what :func:`rotor_curve` does).

    ``progress`` by point, after each, out of at most ``max_points`` (:mod:`rotorrub.rotor.progress`).
    """
    from ..dynamics.orbits.curves import continue_curve

    spec.check_params(params)
    param, param2 = spec.param, spec.param2
    if param == "speed":
        def p_of2(a: float, b: float) -> np.ndarray:
            return coefficients(params.replace(**{param2: float(b)}), check_speed(a))
    else:
        def p_of2(a: float, b: float) -> np.ndarray:
            return coefficients(params.replace(**{param: float(a), param2: float(b)}), spec.speed)
    try:
        p_of2(bifurcation.value, spec.to2)
    except ValueError as exc:
        raise ParameterError(f"to2: {exc}") from None
    base_speed = bifurcation.value if param == "speed" else spec.speed
    system = rotor_system(params, base_speed)
    with Reporter(progress, spec.max_points, "curve", "pt") as report:
        return continue_curve(system, bifurcation.state, None, bifurcation=bifurcation, test=_curve_test(bifurcation.kind),
                              p_of2=p_of2, start=bifurcation.value, start2=spec.start2_value(params), to2=spec.to2,
                              solver=spec.solver, step=spec.step, max_points=spec.max_points,
                              frozen=_frozen(params), progress=lambda a, b: report.advance())
