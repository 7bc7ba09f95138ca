"""The designer's linear rotordynamics, rotor-specific.

``equilibrium`` (static equilibrium under gravity) -> ``coefficients``
(linearised film stiffness and damping) -> ``modes`` (eigenvalues, whirl,
log decrement, threshold, critical speeds) -> ``hopf`` (super- or
subcritical, by simulation) -> ``campbell`` (over a speed
grid) and ``response`` (synchronous unbalance response, API 684 amplification
factors, separation margins, clearance speed) -> ``report`` (summary and a
markdown section). SI units throughout: rad/s, m, N/m, N s/m, 1/s.

>>> import numpy as np, rotorrub, rotorrub.rotor.linear as lin
>>> p = rotorrub.load_params("paper-rigid-calibrated")
>>> lin.equilibrium(p, 500.0).eccentricity          # doctest: +SKIP
>>> c = lin.campbell(p, np.arange(100, 3001, 10.0)); c.threshold
>>> r = lin.unbalance_response(p.replace(r0=0.0), np.arange(100, 3001, 10.0), operating=(1000, 1500))
"""

from .campbell import CampbellResult, campbell, run_campbell
from .coefficients import BearingCoefficients, bearing_coefficients
from .equilibrium import Equilibrium, EquilibriumError, bearing_load, equilibrium, minimum_speed, ocvirk_eccentricity
from .hopf import HopfCharacter, hopf_character
from .modes import CriticalSpeed, ModalPoint, Mode, Threshold, modal_point, state_matrix
from .report import describe_band, report_section, summary
from .response import Peak, ResponsePoint, ResponseResult, response_point, run_response, unbalance_response

__all__ = [
    "BearingCoefficients", "CampbellResult", "CriticalSpeed", "Equilibrium", "EquilibriumError", "HopfCharacter", "ModalPoint", "Mode", "Peak",
    "ResponsePoint", "ResponseResult", "Threshold", "bearing_coefficients", "bearing_load", "campbell", "describe_band", "equilibrium",
    "hopf_character", "minimum_speed", "modal_point", "ocvirk_eccentricity", "report_section", "response_point", "run_campbell", "run_response", "state_matrix",
    "summary", "unbalance_response",
]
