"""Figures in the style of the paper (dimensionless axes, small dots for maps)."""

import matplotlib

matplotlib.use("Agg")  # headless by default; callers may switch backends first

from .calibration import plot_calibration  # noqa: E402
from .linear import plot_campbell, plot_response  # noqa: E402
from .lyapunov import plot_lyapunov  # noqa: E402
from .simulation import plot_simulation  # noqa: E402
from .sweep import plot_amplitude, plot_bifurcation, plot_map, plot_sweep  # noqa: E402

__all__ = ["plot_amplitude", "plot_bifurcation", "plot_calibration", "plot_campbell", "plot_lyapunov", "plot_map", "plot_response", "plot_simulation", "plot_sweep"]
