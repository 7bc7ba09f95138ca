"""Before a run starts: its points, memory and time estimated, and huge requests refused.

A command estimates what it was asked for from its options alone (nothing
is allocated first), refuses a run that needs more memory than the machine
has or more than a day of its cores unless the user confirms it (``--yes``),
and says what a run of more than a minute will take before starting it.

The estimate multiplies the most revolutions the settings allow (the
whole ``--max-transient`` of an ``auto`` transient; a Lyapunov exponent at
every point of a classification) by the *fastest* cost per revolution
measured (paper-rigid, 150-2000 rad/s, on a loaded 2-core machine): it is
the right order of magnitude, not a promise, and a refusal needs the run to
be far out of reach.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

# Seconds per revolution on a fast core, the low end of what the benchmarks print (benchmarks/integrate.py
# for simulate at rtol 1e-7, benchmarks/lyapunov.py for the tangent estimate; sweeps run at rtol 1e-6,
# which takes fewer steps): a lower bound, so an estimate never refuses a run that would fit.
SIMULATE_S_PER_REV = 2.0e-4
LYAPUNOV_S_PER_REV = 6.9e-4  # benchmarks/lyapunov.py: 900 rad/s, DOPRI5, one exponent
SWEEP_S_PER_REV = 1.3e-4
# A run-up revolution: the CPU per revolution benchmarks/runup.py prints for its default run
# (paper-rigid-calibrated, 100-2500 rad/s at 20 rad/s^2).
RUNUP_S_PER_REV = 1.9e-4
# A dense sample of a run-up, interpolated, tracked and summarised: the difference of a run-up at 32 and
# at 2048 samples per revolution, per sample; it dominates the cost at a few hundred samples per revolution.
RUNUP_S_PER_SAMPLE = 1.0e-6

SWEEP_POINT_ARRAYS = 20  # a store's per-point arrays (18, rotorrub.sweeps.worker.POINT_VARIABLES) and coordinates

DAY_S = 86_400.0
LONG_S = 60.0  # a run longer than this is announced before it starts

_F8 = 8  # bytes of a float64


@dataclass(frozen=True)
class Estimate:
    """What a run will need: points, revolutions in all, bytes of memory, seconds on ``cores`` cores."""

    points: int
    revolutions: float
    memory_bytes: float
    seconds: float
    cores: int

    def describe(self) -> str:
        """``"9000000 points, 5.4e+09 revolutions: about 12 GB of memory, 3.1 days on 2 cores"``."""
        pts = f"{self.points} point{'s' if self.points != 1 else ''}, " if self.points > 1 else ""
        return (f"{pts}{self.revolutions:.3g} revolutions: about {_bytes(self.memory_bytes)} of memory, "
                f"{duration(self.seconds)} on {self.cores} core{'s' if self.cores != 1 else ''}")


def duration(seconds: float) -> str:
    """A duration for people: ``"45 s"``, ``"12 min"``, ``"3.5 h"``, ``"2.1 days"``."""
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    if seconds < 2 * DAY_S:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / DAY_S:.3g} days"


def _bytes(n: float) -> str:
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6)):
        if n >= size:
            return f"{n / size:.3g} {unit}"
    return f"{n / 1e3:.3g} kB"


def machine_memory() -> int:
    """Physical memory of this machine [bytes] (0 where it cannot be read: no memory check then)."""
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return 0


def simulate_estimate(transient: int, periods: int, samples_per_period: int, n_states: int) -> Estimate:
    """One simulation: the dense series (``periods * samples_per_period`` rows of the state, time and
    angle) is held about four times over (result, Dataset, spectrum, figure)."""
    rows = float(periods) * float(samples_per_period)
    memory = 4.0 * rows * (n_states + 2) * _F8
    revs = float(transient) + float(periods)
    return Estimate(1, revs, memory, revs * SIMULATE_S_PER_REV, 1)


def lyapunov_estimate(transient: int, periods: int, n_exponents: int, n_states: int) -> Estimate:
    """One Lyapunov estimate: per measured revolution its rates and the sampled state, twice over."""
    memory = 2.0 * float(periods) * (n_exponents + n_states) * _F8
    revs = float(transient) + float(periods)
    return Estimate(1, revs, memory, revs * LYAPUNOV_S_PER_REV, 1)


def sweep_estimate(points: int, revolutions_per_point: float, periods: int, n_states: int, n_variables: int,
                   block: int, cores: int) -> Estimate:
    """A sweep: the parent holds every per-point variable about three times (template, store
    writes, reads for the summary); each of the ``2 * cores`` blocks in flight holds its samples twice."""
    memory = 3.0 * float(points) * (n_states + n_variables) * _F8 + 2.0 * 2 * cores * block * float(periods) * n_states * _F8
    revs = float(points) * float(revolutions_per_point)
    return Estimate(int(points), revs, memory, revs * SWEEP_S_PER_REV / max(cores, 1), cores)


def runup_estimate(revolutions: float, samples_per_revolution: int, n_states: int, settle_revolutions: float = 0.0,
                   reverse_revolutions: float = 0.0) -> Estimate:
    """A run-up (and, with ``reverse_revolutions``, its way back): the dense samples of every revolution
    (state and time) held about four times over (result, tracking, spectra, Dataset or figure), both runs
    at once; the keyphasor and tracking per revolution. Time: each revolution and each dense sample at
    its measured cost, and the constant-speed start of ``settle_revolutions`` (at most the whole
    maximum transient of ``simulate --transient auto``) at simulate's."""
    revs = float(revolutions) + float(reverse_revolutions)
    rows = revs * float(samples_per_revolution)
    memory = 4.0 * rows * (n_states + 1) * _F8 + revs * (n_states + 1 + 40) * _F8
    seconds = revs * RUNUP_S_PER_REV + rows * RUNUP_S_PER_SAMPLE + float(settle_revolutions) * SIMULATE_S_PER_REV
    return Estimate(1, revs + float(settle_revolutions), memory, seconds, 1)


def refusal(estimate: Estimate, options: str, time_limited: bool = True) -> str | None:
    """Why the run must not start without ``--yes`` (one line naming ``options``), or None.

    Refused: memory above the machine's physical memory, or (with
    ``time_limited``) more than a day on its cores.
    """
    total = machine_memory()
    if total and estimate.memory_bytes > total:
        return (f"{options}: this run needs {estimate.describe()}, more memory than this machine has "
                f"({_bytes(total)}); ask for less, or pass --yes to run it anyway")
    if time_limited and estimate.seconds > DAY_S:
        return (f"{options}: this run needs {estimate.describe()}, more than a day; ask for less, "
                "or pass --yes to run it anyway")
    return None


def announcement(estimate: Estimate) -> str | None:
    """A line to print before a run of more than a minute, or None."""
    if estimate.seconds <= LONG_S:
        return None
    return f"rotorrub: estimated {estimate.describe()} (Ctrl-C stops it)"


def store_bytes(points: int, periods: int, n_states: int) -> float:
    """Bytes a sweep store takes on disk, uncompressed: the Poincare samples and final states of every
    point and its per-point arrays (chaotic samples barely compress, so this is also the practical size)."""
    return float(points) * ((float(periods) + 1.0) * n_states + SWEEP_POINT_ARRAYS) * _F8


def disk_refusal(points: int, periods: int, n_states: int, folder: str | os.PathLike, options: str) -> str | None:
    """Why a store of this size must not be started in ``folder`` without ``--yes`` (more than its free space), or None."""
    import shutil

    need = store_bytes(points, periods, n_states)
    try:
        free = shutil.disk_usage(folder).free
    except OSError:
        return None
    if need > free:
        return (f"{options}: the store needs about {_bytes(need)} on disk, more than the {_bytes(free)} free "
                f"in {str(folder)!r}; ask for less, or pass --yes to start it anyway")
    return None


# ---- basins, periodic orbits ----------------------------------------------------------------------

BASIN_ATTRACTORS = 4  # attractors described per speed in the estimate (each: a simulation and, if not periodic, an exponent)
BASIN_DESCRIBE_PERIODS = 100  # revolutions simulated to describe an attractor (rotorrub.rotor.basins.DESCRIBE_PERIODS)
SHOOTING_S_PER_REV = 2.0e-3  # one revolution with the monodromy's tangents (benchmarks/orbits.py)
SHOOTING_EVALUATIONS = 9  # the most period-map evaluations of one continuation point (corrector, 8 steps + 1)
ORBIT_START_TRANSIENT = 500  # revolutions from rest before shooting, at most (rotorrub.rotor.orbits.start_from_rest)


def basins_estimate(starts: int, speeds: int, transient: int, periods: int, lyapunov_periods: int, n_states: int,
                    cores: int) -> Estimate:
    """Basins: every start of every speed may run its ``transient + periods`` revolutions (the early stop
    only shortens that; ``starts`` is the cap where starts are drawn until a stated width, which may stop
    the drawing sooner, never later), and :data:`BASIN_ATTRACTORS` attractors per speed are described (a simulation and
    an exponent over ``lyapunov_periods``). Memory: the starts, their labels, status and revolution counts
    of every speed kept, and one start's ``transient + periods`` samples per core, twice over."""
    per_start = float(transient) + float(periods)
    per_speed_described = BASIN_ATTRACTORS * (BASIN_DESCRIBE_PERIODS + float(lyapunov_periods))
    revs = float(starts) * float(speeds) * per_start + float(speeds) * per_speed_described
    seconds = (float(starts) * float(speeds) * per_start * SIMULATE_S_PER_REV / max(cores, 1)
               + float(speeds) * BASIN_ATTRACTORS * (BASIN_DESCRIBE_PERIODS * SIMULATE_S_PER_REV
                                                     + float(lyapunov_periods) * LYAPUNOV_S_PER_REV))
    memory = (float(starts) * (n_states + 3 * float(speeds)) * _F8
              + 2.0 * max(cores, 1) * per_start * n_states * _F8)
    return Estimate(int(starts) * int(speeds), revs, memory, seconds, max(cores, 1))


def orbit_estimate(n: int, max_iter: int, n_states: int, from_rest: bool) -> Estimate:
    """One periodic orbit by shooting: the transient from rest (when no start is given), then at most
    ``max_iter`` Newton steps of ``n`` revolutions with the tangents (plus the first evaluation)."""
    rest = float(ORBIT_START_TRANSIENT) if from_rest else 0.0
    shooting = (float(max_iter) + 1.0) * float(n)
    return Estimate(1, rest + shooting, float(n_states) * (n_states + 1) * 4 * _F8,
                    rest * SIMULATE_S_PER_REV + shooting * SHOOTING_S_PER_REV, 1)


def branch_estimate(n: int, max_points: int, max_period: int, n_states: int, curve_points: int = 0) -> Estimate:
    """A continuation: each branch of the cascade of period doublings from period ``n`` up to
    ``max_period`` (n, 2n, 4n, ...: one branch per period, as in a cascade) takes at most ``max_points``
    points of :data:`SHOOTING_EVALUATIONS` period-map evaluations each; a bifurcation curve adds
    ``curve_points`` points at period ``n``. Memory: each point keeps its state, multipliers and tangent."""
    periods = []
    m = max(int(n), 1)
    while m <= max(int(max_period), int(n)):
        periods.append(m)
        m *= 2
    points = float(max_points) * len(periods) + float(curve_points)
    revs = (float(max_points) * sum(periods) + float(curve_points) * n) * SHOOTING_EVALUATIONS + ORBIT_START_TRANSIENT
    memory = 4.0 * points * (n_states + 1) * (n_states + 3) * _F8
    seconds = (revs - ORBIT_START_TRANSIENT) * SHOOTING_S_PER_REV + ORBIT_START_TRANSIENT * SIMULATE_S_PER_REV
    return Estimate(int(points), revs, memory, seconds, 1)
