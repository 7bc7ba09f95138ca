"""Coexisting attractors of a stroboscopic map: basins, their fractions, entropy and stability (any system).

Generic layer: imports only numpy, :mod:`rotorrub.dynamics.integrate`,
:mod:`rotorrub.dynamics` and :mod:`rotorrub.dynamics.system`.

* :mod:`.attractors`: attractors as samples of their Poincare sets; matching, merging, distances.
* :mod:`.mapper`: following starts until they settle on an attractor (with the early stop).
* :mod:`.measures`: grids and boxes of starts, fractions, basin entropy, basin stability.
* :mod:`.sampling`: random starts in batches until every fraction is known to a stated width.
* :mod:`.continuation`: fractions along a parameter, attractors matched from one value to the next.
"""

from .attractors import Attractor, match_attractors, set_distance
from .continuation import ParameterStep, continue_fractions
from .mapper import FAILED, UNRESOLVED, Assignment, MapperSettings, SampledFlow, assign, follow, sampled_system
from .measures import (
    Entropy,
    Fraction,
    basin_entropy,
    basin_fractions,
    box_starts,
    grid_starts,
    perturbed_starts,
    stability,
    status_counts,
    wilson_interval,
)
from .sampling import (
    DEFAULT_BATCH,
    DEFAULT_WIDTH,
    Sampled,
    Sampling,
    assign_in_batches,
    attractor_counts,
    batch_starts,
    stream_starts,
    widest_interval,
)

__all__ = [
    "DEFAULT_BATCH", "DEFAULT_WIDTH", "Sampled", "Sampling", "assign_in_batches", "attractor_counts", "batch_starts",
    "stream_starts", "widest_interval",
    "FAILED", "UNRESOLVED", "Assignment", "Attractor", "Entropy", "Fraction", "MapperSettings", "ParameterStep",
    "SampledFlow", "assign", "basin_entropy", "basin_fractions", "box_starts", "continue_fractions", "follow", "grid_starts",
    "match_attractors", "perturbed_starts", "sampled_system", "set_distance", "stability", "status_counts", "wilson_interval",
]
