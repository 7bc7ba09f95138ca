"""The shooting runs' compiled kernels: monodromy and parameter sensitivity in one run, called without overhead.

A Newton step of continuation needs, at ``(y, p)``, the period map ``P``,
its monodromy ``M = dP/dy`` and the parameter column ``dP/dp . d`` (``d``:
the direction in which the continued value moves ``p``). :func:`sensitivity_system`
integrates all three in one run: the state, ``n`` tangent vectors started
at the identity and one more started at zero that obeys
``w' = J w + (df/dp) d``.

Numerical contract: the Jacobian ``J`` and ``(df/dp) d`` come from ``n + 1``
evaluations of the user's ``f`` for a complex state and complex parameters
(the complex step ``Im f(t, y + i h e_j, p) / h`` and
``Im f(t, y, p + i h d) / h``, ``h = 1e-30`` (``/ max|d|``)), so the columns'
derivatives ``J v`` and ``J w + (df/dp) d`` are exact to rounding for an
``f`` analytic in ``y`` and ``p``: the parameter column is as accurate as the
monodromy (the integration's rtol), where a difference of two whole
trajectories is not (its error is the integration error over the step).
Offered only for a plain ``f`` whose exact tangents are the complex step
(``System.derivatives == "complex-step"``) and that compiles for complex
parameters; otherwise None, and the caller differences trajectories.

The integrator takes its functions as numba first-class functions; handing
it a dispatcher costs a look-up of two addresses per function and call
(eight per run: together more than integrating a short period of a small
system). :func:`direct` hands it the addresses found once instead
(:class:`Addressed`), which the compiled loop calls the same way.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable
from dataclasses import replace

import numba as nb
import numpy as np
from numba.core.types import FunctionType
from numba.experimental.function_type import _get_wrapper_address

from ..system import EVENTS_SIG, JAC_SIG, MONITOR_SIG, RHS_SIG, System, block_diagonal, no_events, no_monitor
from ..tangent import COMPLEX_STEP, _complex_version, _count_compilation

_KERNELS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()  # f -> {(n, n_params): (rhs, jac) or None}


class Addressed:
    """A compiled function as the integrator takes it, its address looked up once (numba's address protocol).

    Its numba type is kept too (``_numba_type_``, which numba's typeof reads
    first), so that typing the argument builds nothing per call either.
    """

    def __init__(self, dispatcher, sig) -> None:
        self.dispatcher = dispatcher  # kept alive: the address points into its compiled code
        self.sig = sig
        self.address = _get_wrapper_address(dispatcher, sig)
        self._numba_type_ = FunctionType(sig)

    def __wrapper_address__(self) -> int:
        return self.address

    def signature(self):
        return self.sig


def direct(system: System) -> System:
    """``system`` with its compiled functions as :class:`Addressed` (same results, no per-call look-up)."""
    def wrap(fn, sig):
        if fn is None or isinstance(fn, Addressed) or not hasattr(fn, "get_compile_result"):
            return fn
        return Addressed(fn, sig)

    return replace(system, rhs=wrap(system.rhs, RHS_SIG), jac=wrap(system.jac, JAC_SIG),
                   events=wrap(system.events, EVENTS_SIG), monitor=wrap(system.monitor, MONITOR_SIG))


def sensitivity_system(f: Callable, base: System) -> System | None:
    """The state, its monodromy columns and the parameter column of ``f`` in one system (module docstring).

    State ``Y = (y, v_1 .. v_n, w)`` (size ``n (n + 2)``); parameters
    ``q = (p, d)``. None where the complex step does not serve (``base``,
    the flow's compiled system, says whether it does for the state) or
    ``f`` does not compile for complex parameters. Compiled once per
    ``(f, n, number of parameters)`` and process.
    """
    if base.derivatives != "complex-step" or base.events is not no_events or base.monitor is not no_monitor:
        return None
    n, n_p = base.n_states, int(np.size(base.p))
    key = (n, n_p)
    try:
        cache = _KERNELS.setdefault(f, {})
    except TypeError:  # not weak-referenceable: compiled afresh each time
        cache = {}
    if key not in cache:
        cache[key] = _compile(f, base, n, n_p)
    kernels = cache[key]
    if kernels is None:
        return None
    rhs, jac = kernels
    names = base.state_names + tuple(f"d{j}_{s}" for j in range(n + 1) for s in base.state_names)
    return direct(System(rhs=rhs, jac=jac, p=parameters(base.p, np.zeros(n_p), n), state_names=names,
                         period=base.period, name=f"{base.name} + monodromy + parameter column",
                         second_order=False, limit_status=base.limit_status, derivatives=base.derivatives))


def scratch_size(n: int, n_p: int) -> int:
    """Entries of the kernels' parameter vector after ``(p, d)``: J, df/dp . d and the complex state and parameters."""
    return n * n + n + 2 * n + 2 * n_p


def parameters(p: np.ndarray, d: np.ndarray, n: int) -> np.ndarray:
    """The sensitivity system's parameter vector: ``p``, the direction ``d``, then the kernels' scratch."""
    return np.concatenate([p, d, np.zeros(scratch_size(n, p.size))])


def _compile(f: Callable, base: System, n: int, n_p: int):
    """(rhs, jac) of the sensitivity system, or None when ``f`` does not run for complex parameters."""
    f_complex, _ = _complex_version(f)
    if f_complex is None:
        return None
    _count_compilation()
    f_c = nb.njit(f_complex)
    try:  # the signatures compile eagerly: numba's typing errors say that f is not written for complex parameters
        rhs, jac = _kernels(f_c, n, n_p, base.jac)
        y0 = np.linspace(0.1, 0.3, n)
        Y = np.concatenate([y0, np.eye(n).ravel(), np.zeros(n)])
        q = parameters(np.asarray(base.p, dtype=float), np.ones(n_p), n)
        out = np.empty(Y.size)
        rhs(0.3, Y, q, out)
        jac(0.3, Y, q, np.empty((Y.size, Y.size)), np.empty(Y.size))
    except Exception:  # numba's typing errors: f is not written for complex parameters
        return None
    return rhs, jac


def _kernels(f_c, n: int, n_p: int, base_jac):
    """The sensitivity system's compiled (rhs, jac) for the complex-capable ``f_c`` (see :func:`sensitivity_system`)."""
    k = n + 1

    @nb.njit(RHS_SIG)
    def rhs(t, Y, q, out):
        # n + 1 evaluations of f, the fewest the complex step allows: the Jacobian's columns (perturbing
        # y along e_j; the real part of the first is f itself, exact to rounding since h^2 ~ 1e-60
        # vanishes against it) and df/dp . d (perturbing p along d); the columns' derivatives are then
        # real products. Each evaluation allocates f's result, so their number is what a step costs.
        # Scratch in q past (p, d) (see SCRATCH), so that only f's own results are allocated.
        J = q[2 * n_p:2 * n_p + n * n].reshape((n, n))
        fp = q[2 * n_p + n * n:2 * n_p + n * n + n]
        z = q[2 * n_p + n * n + n:2 * n_p + n * n + 3 * n].view(np.complex128)
        pc = q[2 * n_p + n * n + 3 * n:2 * n_p + n * n + 3 * n + 2 * n_p].view(np.complex128)
        for i in range(n_p):
            pc[i] = q[i]
        for i in range(n):
            z[i] = Y[i]
        for j in range(n):
            z[j] = complex(Y[j], COMPLEX_STEP)
            r = f_c(t, z, pc)
            z[j] = Y[j]
            for i in range(n):
                J[i, j] = r[i].imag / COMPLEX_STEP
            if j == 0:
                for i in range(n):
                    out[i] = r[i].real
        s = 0.0
        for i in range(n_p):
            s = max(s, abs(q[n_p + i]))
        fp[:] = 0.0
        if s > 0.0:
            h = COMPLEX_STEP / s  # the perturbation is ~1e-30 whatever the size of d
            for i in range(n_p):
                pc[i] = complex(q[i], h * q[n_p + i])
            r = f_c(t, z, pc)
            for i in range(n):
                fp[i] = r[i].imag / h
        for c in range(k):
            base = n * (c + 1)
            for i in range(n):
                acc = fp[i] if c == n else 0.0  # the parameter column's inhomogeneous term
                for m in range(n):
                    acc += J[i, m] * Y[base + m]
                out[base + i] = acc

    @nb.njit(JAC_SIG)
    def jac(t, Y, q, JJ, dfdt_all):
        # diag(J, ..., J): the implicit method's W-matrix (the coupling to second derivatives left out, as
        # the tangent systems do; error control still holds).
        J = np.empty((n, n))
        dfdt = np.empty(n)
        base_jac(t, Y[:n].copy(), q[:n_p].copy(), J, dfdt)
        block_diagonal(J, dfdt, n, k, JJ, dfdt_all)

    return rhs, jac
