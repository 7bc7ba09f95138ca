"""The rotor as a :class:`~rotorrub.dynamics.system.System`: its kernels, its tangent kernels, its coefficients at a speed."""

from __future__ import annotations

from ..params.nondim import coefficients
from ..params.schema import Params
from ...dynamics.system import System
from .rotor import ACC_INIT, BEARING_FAILURE, N_EVENTS, rotor_events, rotor_jac, rotor_jvp, rotor_monitor, rotor_rhs
from .rotor_tangent import KERNELS as tangent_kernels


def jeffcott_system(params: Params, speed: float, state_names: tuple[str, ...]) -> System:
    """The Jeffcott rotor (either stator) at shaft speed ``speed`` [rad/s] as a :class:`~rotorrub.dynamics.system.System`,
    its states named ``state_names`` (:attr:`.model.RotorModel.states`).

    Time is ``tau = speed * t`` and the sampling period is one shaft
    revolution, ``2 pi``.
    """
    return System(
        rhs=rotor_rhs,
        jac=rotor_jac,
        jvp=rotor_jvp,  # exact J v without forming J (the film force in forward mode)
        p=coefficients(params, speed),
        state_names=state_names,
        events=rotor_events,  # g[0]: the disk-stator contact (rotor.EVENT_CONTACT)
        n_events=N_EVENTS,
        monitor=rotor_monitor,
        acc_init=ACC_INIT,
        name=f"rotor ({params.stator} stator, {params.bearing} bearing) at {float(speed):g} rad/s",
        second_order=True,  # (position, d/dtau) pairs; a pinned journal has dq/dtau = 0
        limit_status=BEARING_FAILURE,
        tangent=tangent_kernels,
    )
