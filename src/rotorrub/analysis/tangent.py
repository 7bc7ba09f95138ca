"""Systems built from other systems: user functions, tangent (variational) equations.

* :func:`system_from_function` compiles a Python ``f(t, y, p) -> dy/dt``
  (and optionally ``jac(t, y, p) -> J``) with numba into a
  :class:`~rotorrub.system.System`.
* :func:`tangent_system` appends ``k`` tangent vectors to a system's state:
  ``Y = (y, v_1, ..., v_k)`` with ``v_j' = J(t, y) v_j``. With an analytic
  Jacobian the products are exact; without one they are directional
  differences ``(f(y + e v) - f(y)) / e``, ``e = sqrt(eps) max(1, |y|) / |v|``
  (one extra evaluation per vector, relative error ~1e-8). The tangent
  system's own Jacobian (for the implicit method and stiffness detection)
  is block diagonal, ``diag(J, ..., J)``: it leaves out the second-derivative
  coupling ``d(J v)/dy``, which makes the Rosenbrock step a W-method step
  (the error control still holds; the stiff eigenvalues are exactly J's).
  The contact event and the monitor act on the ``y`` part.

A continuous right-hand side with a kink (the rub contact) needs no jump of
the tangent vectors at the switching surface: the saltation matrix
``I + (f+ - f-) n^T / (n . f-)`` is the identity when ``f+ = f-``.

These builders compile closures, which numba cannot cache on disk: each new
system compiles once per process (seconds). Systems may ship cached tangent
kernels instead (``System.tangent``; the rotor's are in
:mod:`rotorrub.models.rotor_tangent`): they read ``n`` from the last entry of
the parameter vector and use the ``n^2 + n`` entries before it as scratch,
which :func:`tangent_parameters` (called by :func:`tangent_system`) appends.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numba as nb
import numpy as np
from numpy.typing import ArrayLike

from ..errors import ParameterError
from ..system import EVENTS_SIG, JAC_SIG, MONITOR_SIG, RHS_SIG, System, block_diagonal, tangent_products

SQRT_EPS = math.sqrt(2.220446049250313e-16)


def _check_function(f: Callable, y0: np.ndarray, p: np.ndarray, what: str, shape: tuple[int, ...], t_arg: bool = True):
    try:
        out = f(0.0, y0.copy(), p) if t_arg else f(y0.copy(), p)
    except Exception as exc:  # the user's function: report what it raised, in one line
        raise ParameterError(f"{what}: calling it with y0 raised {type(exc).__name__}: {exc}") from None
    out = np.asarray(out, dtype=float)
    if out.shape != shape:
        raise ParameterError(f"{what}: must return an array of shape {shape} for a state of {y0.size} values, got shape {out.shape}")
    if not np.all(np.isfinite(out)):
        raise ParameterError(f"{what}: returned non-finite values at the initial state")


def system_from_function(
    f: Callable, y0: ArrayLike, p: ArrayLike = (), *, jac: Callable | None = None, period: float = 1.0,
    name: str = "user system",
) -> tuple[System, np.ndarray]:
    """Compile ``f(t, y, p) -> dy/dt`` (numpy arrays; numba-compilable) into a System.

    Returns the system and ``y0`` as a float array. Raises ParameterError for
    a function of the wrong shape or a non-finite start.
    """
    y0 = np.ascontiguousarray(np.asarray(y0, dtype=float).ravel())
    p = np.ascontiguousarray(np.atleast_1d(np.asarray(p, dtype=float)))
    if y0.size == 0 or not np.all(np.isfinite(y0)):
        raise ParameterError("y0: the initial state must be a non-empty array of finite numbers")
    n = y0.size
    _check_function(f, y0, p, "f(t, y, p)", (n,))
    if jac is not None:
        _check_function(jac, y0, p, "jac(t, y, p)", (n, n))
    f_jit = f if isinstance(f, nb.core.registry.CPUDispatcher) else nb.njit(f)

    @nb.njit(RHS_SIG)
    def rhs(t, y, p, out):
        r = f_jit(t, y, p)
        for i in range(n):
            out[i] = r[i]

    jac_c = None
    if jac is not None:
        jac_jit = jac if isinstance(jac, nb.core.registry.CPUDispatcher) else nb.njit(jac)

        @nb.njit(JAC_SIG)
        def jac_c(t, y, p, J, dfdt):
            m = jac_jit(t, y, p)
            for i in range(n):
                for j in range(n):
                    J[i, j] = m[i, j]
            # d f / d t by a central difference (only the implicit method uses it)
            dt = SQRT_EPS * max(1.0, abs(t))
            a = f_jit(t + dt, y, p)
            b = f_jit(t - dt, y, p)
            for i in range(n):
                dfdt[i] = (a[i] - b[i]) / (2.0 * dt)

    names = tuple(f"y{i}" for i in range(n))
    return System(rhs=rhs, jac=jac_c, p=p, state_names=names, period=float(period), name=name), y0


def tangent_parameters(system: System, p: np.ndarray) -> np.ndarray:
    """The parameter vector of a cached tangent system: ``p``, scratch for J and dJ/dt (``n^2 + n``), then ``n``.

    The scratch lets the cached kernels work without allocating on every
    call; they read ``n`` from the last entry.
    """
    n = system.n_states
    return np.concatenate([np.asarray(p, dtype=float), np.zeros(n * n + n), [float(n)]])


def tangent_system(system: System, k: int = 1) -> System:
    """The system with ``k`` tangent vectors appended (see the module docstring).

    A system that ships precompiled tangent kernels (``system.tangent``, as
    the rotor does) uses them, so nothing is compiled; otherwise closures
    over its functions are compiled here.
    """
    n = system.n_states
    if system.tangent is not None:
        rhs_t, jac_t, events_t, monitor_t = system.tangent
        names = system.state_names + tuple(f"d{j}_{s}" for j in range(k) for s in system.state_names)
        return System(rhs=rhs_t, jac=jac_t, p=tangent_parameters(system, system.p), state_names=names, events=events_t,
                      n_events=system.n_events,
                      monitor=monitor_t, acc_init=system.acc_init, period=system.period,
                      name=f"{system.name} + {k} tangent vector(s)", second_order=system.second_order,
                      limit_status=system.limit_status)
    rhs = system.rhs
    jac = system.jac
    events = system.events
    monitor = system.monitor
    analytic = jac is not None
    if jac is None:
        from ..system import no_jacobian as jac  # never called: directional differences instead

    @nb.njit(RHS_SIG)
    def aug_rhs(t, Y, p, out):
        y = Y[:n].copy()
        f = np.empty(n)
        rhs(t, y, p, f)
        for i in range(n):
            out[i] = f[i]
        if analytic:
            J = np.empty((n, n))
            dfdt = np.empty(n)
            jac(t, y, p, J, dfdt)
            tangent_products(J, Y, n, k, out)
        else:
            ynorm = 0.0
            for i in range(n):
                ynorm = max(ynorm, abs(y[i]))
            yp = np.empty(n)
            fp = np.empty(n)
            for j in range(k):
                base = n * (j + 1)
                vnorm = 0.0
                for i in range(n):
                    vnorm = max(vnorm, abs(Y[base + i]))
                if vnorm == 0.0:
                    for i in range(n):
                        out[base + i] = 0.0
                    continue
                e = SQRT_EPS * max(1.0, ynorm) / vnorm
                for i in range(n):
                    yp[i] = y[i] + e * Y[base + i]
                rhs(t, yp, p, fp)
                for i in range(n):
                    out[base + i] = (fp[i] - f[i]) / e

    aug_jac = None
    if analytic:

        @nb.njit(JAC_SIG)
        def aug_jac(t, Y, p, JJ, dfdt_all):
            y = Y[:n].copy()
            J = np.empty((n, n))
            dfdt = np.empty(n)
            jac(t, y, p, J, dfdt)
            block_diagonal(J, dfdt, n, k, JJ, dfdt_all)

    @nb.njit(EVENTS_SIG)
    def aug_events(t, Y, p, g):
        events(t, Y[:n].copy(), p, g)

    @nb.njit(MONITOR_SIG)
    def aug_monitor(t, dt, Y_old, Y_new, p, acc, record):
        return monitor(t, dt, Y_old[:n].copy(), Y_new[:n].copy(), p, acc, record)

    names = system.state_names + tuple(f"d{j}_{s}" for j in range(k) for s in system.state_names)
    return System(
        rhs=aug_rhs,
        jac=aug_jac,
        p=system.p,
        state_names=names,
        events=aug_events,
        n_events=system.n_events,
        monitor=aug_monitor,
        acc_init=system.acc_init,
        period=system.period,
        name=f"{system.name} + {k} tangent vector(s)",
        second_order=system.second_order,
        limit_status=system.limit_status,
    )
