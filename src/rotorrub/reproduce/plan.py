"""What ``rotorrub reproduce`` computes: the paper's figures, and the settings of a full or a quick run."""

from __future__ import annotations

from dataclasses import dataclass

from ..rotor.params import ParameterError, load_params, preset_names


@dataclass(frozen=True)
class SweepFigure:
    """A bifurcation diagram of the paper: ``coord`` against speed over ``lo``-``hi`` rad/s."""

    number: int
    model: str  # "rigid", "stator" or "stiff" (stator model with ks = STIFF_KS)
    coord: str
    lo: float
    hi: float
    caption: str


@dataclass(frozen=True)
class SpeedFigure:
    """A single-speed figure: time series, phase plane, spectrum, Poincare map (or the MLE)."""

    number: int
    model: str
    speed: float  # rad/s
    kind: str  # "response" or "lyapunov"
    coord: str
    caption: str


STIFF_KS = 7.5e10  # N/m, Fig. 19 (docs/model.md section 6: the text's 7.5e6 is a slip)

FIGURES: tuple[SweepFigure | SpeedFigure, ...] = (
    SweepFigure(4, "rigid", "x1", 100.0, 1000.0, "Bifurcation diagram of the rotor-bearing system with the initial deflection, considering nonlinear oil film pressure (rigid stator), x1 against shaft speed, 100-1000 rad/s"),
    SweepFigure(5, "rigid", "x1", 1000.0, 2500.0, "Bifurcation diagram, rigid stator (continued), 1000-2500 rad/s"),
    *(SpeedFigure(n, "rigid", s, "response", "x1", f"Time series, phase plane, power spectrum and Poincare map at {s:g} rad/s (rigid stator)")
      for n, s in ((6, 255.0), (7, 280.0), (8, 361.0), (9, 700.0), (10, 900.0), (11, 2400.0))),
    SpeedFigure(12, "rigid", 361.0, "lyapunov", "x1", "Maximum Lyapunov exponent at 361 rad/s (rigid stator)"),
    SpeedFigure(13, "rigid", 900.0, "lyapunov", "x1", "Maximum Lyapunov exponent at 900 rad/s (rigid stator)"),
    SweepFigure(14, "stator", "y1", 100.0, 1000.0, "Bifurcation diagram of the rotor-bearing-stator system with the initial deflection, taking into account nonlinear oil film pressure (stator dynamics), y1 against shaft speed, 100-1000 rad/s"),
    SweepFigure(15, "stator", "y1", 1000.0, 2500.0, "Bifurcation diagram, stator dynamics (continued), 1000-2500 rad/s"),
    *(SpeedFigure(n, "stator", s, "response", "y1", f"Time series, phase plane, power spectrum and Poincare map at {s:g} rad/s (stator dynamics)")
      for n, s in ((16, 170.0), (17, 1100.0), (18, 1450.0))),
    SweepFigure(19, "stiff", "x1", 100.0, 1000.0, f"Bifurcation diagram of the rotor-disk-bearing-stator system with stator dynamics for ks = {STIFF_KS:.2g} N/m (to compare with Fig. 4)"),
)


@dataclass(frozen=True)
class ReproducePlan:
    """Grids and lengths of a run (speeds in rad/s, lengths in shaft revolutions).

    ``quick`` uses coarser grids and shorter runs, documented in the
    report: its regime table scores far fewer speeds, and its Lyapunov
    estimates carry larger uncertainties.
    """

    quick: bool
    rigid_preset: str
    stator_preset: str
    speed_step: float  # both models' bifurcation sweeps, 100-2500 rad/s
    stiff_step: float  # Fig. 19, 100-1000 rad/s
    assumed_step: float  # the uncalibrated presets, for comparison (0: skipped)
    max_transient: int  # transient auto, at most this
    periods: int  # sampled per point
    lyapunov_periods: int  # at non-periodic points
    response_transient: int  # Figs 6-11, 16-18
    response_periods: int
    mle_transient: int  # Figs 12-13
    mle_periods: int
    design_speed_step: float  # the speed x ks map
    design_ks: tuple[float, ...]  # N/m
    robust_per_range: int  # speeds per chaotic/QP range rechecked
    robust_max: int  # at most this many speeds per model
    robust_rtol: tuple[float, float]  # the two tolerances (auto)
    robust_rk4: tuple[int, int]  # the two RK4 step counts per revolution
    linear_step: float = 5.0  # the linear rotordynamics' speed grid (Campbell diagram, unbalance response)
    branch_range: tuple[float, float] = (100.0, 2500.0)  # the period-1 branch followed by continuation [rad/s]
    branch_switch: bool = True  # follow the period-doubled branches too
    basin_samples: int = 400  # the most random starts per speed and model for the basins' claim (0: skipped)
    basin_width: float = 0.05  # starts drawn until every category's 95 % interval is narrower than this
    basin_batch: int = 100  # starts per batch (the widths looked at after each)
    basin_step: float = 10.0  # the speed grid the basins' speed set is taken from [rad/s]
    basin_max_speeds: int = 24  # at most this many speeds per bearing
    basin_transient: int = 500  # revolutions at most before a start must have settled
    basin_periods: int = 100  # revolutions sampled for a new attractor
    basin_lyapunov_periods: int = 300  # each non-periodic attractor's exponent
    basin_slices: int = 4  # speeds (where the models differ most) with a basin slice of each model (0: none)
    basin_slice_points: int = 25  # points per axis of a slice (disk x1-y1, at rest otherwise)

    @property
    def name(self) -> str:
        return "quick" if self.quick else "full"


def calibrated_or(base: str) -> str:
    """The calibrated preset when it ships (``rotorrub calibrate`` made it), else ``base``."""
    name = f"{base}-calibrated"
    return name if name in preset_names() else base


# The stator model each role of the reproduction needs (the report labels its results by role).
ROLES = {"rigid_preset": ("rigid", "paper-rigid-calibrated"), "stator_preset": ("dynamic", "paper-stator-calibrated")}


def check_role(label: str, source: str) -> None:
    """Refuse parameters whose stator model does not match the role ``label`` they are given.

    ``label`` is ``"rigid_preset"`` (needs ``stator = rigid``) or
    ``"stator_preset"`` (needs ``stator = dynamic``); ``source`` is a preset
    name or a .toml path (:func:`rotorrub.rotor.params.is_preset_name`). Raises
    :class:`ParameterError` whose message starts with ``label``.
    """
    wanted, example = ROLES[label]
    try:
        stator = load_params(source).stator
    except ParameterError as exc:
        raise ParameterError(f"{label}: {exc}") from None
    if stator != wanted:
        raise ParameterError(
            f"{label}: {source!r} has stator = {stator}, but this role needs stator = {wanted} "
            f"(e.g. {example}); its results would be labelled with the wrong model"
        )


def make_plan(quick: bool = False, rigid_preset: str | None = None, stator_preset: str | None = None) -> ReproducePlan:
    """The settings of a full or ``quick`` run, with the presets checked against their roles (:func:`check_role`)."""
    rigid = rigid_preset or calibrated_or("paper-rigid")
    stator = stator_preset or calibrated_or("paper-stator")
    check_role("rigid_preset", rigid)
    check_role("stator_preset", stator)
    ks_full = tuple(10.0 ** (6 + 0.5 * i) for i in range(9))  # 1e6 .. 1e10, two per decade
    if quick:
        return ReproducePlan(True, rigid, stator, linear_step=20.0, branch_range=(200.0, 400.0), branch_switch=False,
                             basin_samples=24, basin_batch=12, basin_max_speeds=2, basin_transient=150,
                             basin_periods=50, basin_lyapunov_periods=100, basin_slices=2, basin_slice_points=7,
                             speed_step=20.0, stiff_step=50.0, assumed_step=50.0,
                             max_transient=150, periods=50, lyapunov_periods=100, response_transient=150,
                             response_periods=60, mle_transient=100, mle_periods=200, design_speed_step=300.0,
                             design_ks=(1e6, 1e7, 1e8, 1e9, 1e10), robust_per_range=1, robust_max=2,
                             robust_rtol=(1e-6, 1e-8), robust_rk4=(1000, 2000))
    return ReproducePlan(False, rigid, stator, speed_step=1.0, stiff_step=5.0, assumed_step=10.0,
                         max_transient=500, periods=100, lyapunov_periods=300, response_transient=500,
                         response_periods=100, mle_transient=500, mle_periods=1000, design_speed_step=50.0,
                         design_ks=ks_full, robust_per_range=2, robust_max=60,
                         robust_rtol=(1e-6, 1e-8), robust_rk4=(1000, 2000))
