"""Systems built from other systems: user functions, tangent (variational) equations.

* :func:`system_from_function` compiles a Python ``f(t, y, p) -> dy/dt``
  (and optionally ``jac(t, y, p) -> J``) with numba into a
  :class:`~rotorrub.dynamics.system.System`.
* :func:`tangent_system` appends ``k`` tangent vectors to a system's state:
  ``Y = (y, v_1, ..., v_k)`` with ``v_j' = J(t, y) v_j``.

Numerical contract of the derivatives (``System.derivatives`` says which
applies, ``System.derivatives_note`` why):

* ``"analytic"``: the user's ``jac``; the tangent products ``J v`` are exact.
* ``"complex-step"`` (the default without ``jac``): ``f`` is compiled a
  second time for a complex128 state and ``J v = Im f(t, y + i h v / s, p) s / h``
  with ``h = 1e-30``, ``s = max|v|``: exact to rounding (no subtraction, so
  no cancellation) for an ``f`` analytic in ``y``. One complex evaluation
  per tangent vector; ``System.jac`` is the same with ``v = e_j``, so the
  monodromy matrix, the Floquet multipliers, Lyapunov exponents and the
  implicit method all see the exact Jacobian. It is chosen when ``f``
  compiles for a complex state, names none of the non-analytic functions
  in :data:`NON_ANALYTIC` (``abs``, ``min``, ``max``, ``sign``, ...; a
  comparison of the complex state does not compile) and its complex-step
  Jacobian agrees with central differences at ``y0`` and a nearby point.
* ``"central-difference"`` (the fallback): ``J v = (f(y + e v) - f(y - e v)) / 2e``,
  ``e = eps^(1/3) sqrt(1 + |y|^2) / |v|`` (2-norms): relative error about
  ``eps^(2/3)`` ~ 4e-11, well below the shooting runs' rtol 1e-9, and the
  step is a smooth function of the state, so the integrator's step control
  does not chase it. Two evaluations per vector; ``System.jac`` stays
  ``None`` (the integrators' forward differences serve the implicit
  method, where an inexact matrix costs order, not accuracy).

The tangent system's own Jacobian (for the implicit method and stiffness
detection) is block diagonal, ``diag(J, ..., J)``: it leaves out the
second-derivative coupling ``d(J v)/dy``, which makes the Rosenbrock step a
W-method step (the error control still holds; the stiff eigenvalues are
exactly J's). The contact event and the monitor act on the ``y`` part.

A continuous right-hand side with a kink (the rub contact) needs no jump of
the tangent vectors at the switching surface: the saltation matrix
``I + (f+ - f-) n^T / (n . f-)`` is the identity when ``f+ = f-``.

These builders compile closures, which numba cannot cache on disk: each new
system compiles once per process (seconds). Both keep what they compiled:
:func:`system_from_function` per function object (and ``jac``, state and
parameter sizes), and per what it compiles to (its code, and the globals and
closure values it reads, by identity: the same source defined again, as a
notebook cell run twice, compiles nothing), :func:`tangent_system` per
compiled right-hand side and ``k``, so calling an analysis twice with the
same Python function compiles nothing the second time (:func:`compilations`
counts the builds). Systems
may ship cached tangent kernels instead (``System.tangent``; the rotor's
are in :mod:`rotorrub.rotor.models.rotor_tangent`): they read ``n`` from the last
entry of the parameter vector and use the ``n^2 + n`` entries before it as
scratch, which :func:`tangent_parameters` (called by :func:`tangent_system`)
appends.
"""

from __future__ import annotations

import ast
import dis
import inspect
import math
import textwrap
import weakref
from collections.abc import Callable
from dataclasses import replace

import numba as nb
import numpy as np
from numba import types
from numpy.typing import ArrayLike

from .errors import ParameterError
from .system import (
    EVENTS_SIG,
    JAC_SIG,
    JVP_SIG,
    MONITOR_SIG,
    RHS_SIG,
    System,
    block_diagonal,
    no_events,
    no_monitor,
    tangent_products,
)

SQRT_EPS = math.sqrt(2.220446049250313e-16)
CBRT_EPS = 2.220446049250313e-16 ** (1.0 / 3.0)
COMPLEX_STEP = 1e-30

# Names that make f non-analytic in y (or strip the complex part the complex step carries):
# their presence sends f to central differences even when it compiles for a complex state.
# Conservative: a name applied only to t or p costs the exactness of the complex step, not
# correctness (int and float stay allowed: they convert parameters, and fail to type on y).
NON_ANALYTIC = frozenset({
    "abs", "fabs", "absolute", "sign", "copysign", "max", "min", "maximum", "minimum", "fmax", "fmin",
    "amax", "amin", "nanmax", "nanmin", "argmax", "argmin", "clip", "where", "select", "piecewise",
    "heaviside", "floor", "ceil", "round", "rint", "trunc", "fix", "mod", "fmod", "remainder", "sort",
    "real", "imag", "conj", "conjugate", "angle", "hypot",
})

_compilations = 0
_SYSTEMS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()  # f -> {(jac, n, n_params): System}
# The same, by what f compiles to (_fingerprint): a function defined again with the same code compiles nothing.
_BY_CODE: dict[tuple, System] = {}
_TANGENTS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()  # system.rhs -> {(jac, jvp, events, monitor, k, n): kernels}


def compilations() -> int:
    """How many systems and tangent systems this module has compiled in this process."""
    return _compilations


def _count_compilation() -> None:
    global _compilations
    _compilations += 1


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


def _non_analytic_names(f: Callable) -> list[str]:
    """The :data:`NON_ANALYTIC` names that ``f``'s code (nested code included) refers to."""
    py = getattr(f, "py_func", f)
    code = getattr(py, "__code__", None)
    found: set[str] = set()
    stack = [code] if code is not None else []
    while stack:
        c = stack.pop()
        found.update(n for n in c.co_names + c.co_freevars if n in NON_ANALYTIC)
        stack.extend(k for k in c.co_consts if hasattr(k, "co_names"))
    return sorted(found)


def _cs_pow(a, b):
    """``a ** b`` with the complex step kept (the overload below is what compiled code runs)."""
    return a ** b


@nb.extending.overload(_cs_pow)
def _cs_pow_overload(a, b):
    # numba lowers complex ** n through the polar form (cpow): for a negative real part the
    # angle's rounding (~1e-16) swamps a 1e-30 imaginary part. Integer powers by products and
    # real ones by their first-order expansion keep it exact.
    if isinstance(a, types.Complex) and isinstance(b, types.Integer):
        def impl(a, b):
            return _complex_int_pow(a, b)
        return impl
    if isinstance(a, types.Complex) and isinstance(b, types.Float):
        def impl(a, b):
            if b == math.floor(b) and abs(b) <= 64.0:
                return _complex_int_pow(a, int(b))
            x = a.real
            return complex(x ** b, b * x ** (b - 1.0) * a.imag)
        return impl
    if isinstance(a, types.Array) and isinstance(a.dtype, types.Complex) and isinstance(b, (types.Integer, types.Float)):
        def impl(a, b):
            out = np.empty_like(a)
            fa = a.ravel()
            fo = out.ravel()
            for i in range(fa.size):
                fo[i] = _cs_pow(fa[i], b)
            return out
        return impl

    def impl(a, b):
        return a ** b
    return impl


@nb.njit(cache=True)  # plain IEEE arithmetic: no reassociation of the products
def _complex_int_pow(a, n):
    m = -n if n < 0 else n
    r = complex(1.0, 0.0)
    base = a
    while m > 0:
        if m & 1:
            r = r * base
        base = base * base
        m >>= 1
    return 1.0 / r if n < 0 else r


class _PowToCall(ast.NodeTransformer):
    def visit_BinOp(self, node: ast.BinOp) -> ast.AST:
        self.generic_visit(node)
        if isinstance(node.op, ast.Pow):
            return ast.copy_location(ast.Call(ast.Name("__cs_pow", ast.Load()), [node.left, node.right], []), node)
        return node

    def visit_AugAssign(self, node: ast.AugAssign) -> ast.AST:
        self.generic_visit(node)
        if isinstance(node.op, ast.Pow) and isinstance(node.target, ast.Name):
            call = ast.Call(ast.Name("__cs_pow", ast.Load()), [ast.Name(node.target.id, ast.Load()), node.value], [])
            return ast.copy_location(ast.Assign([node.target], call), node)
        return node


def _uses_power(code) -> bool:
    stack = [code]
    while stack:
        c = stack.pop()
        if any(ins.opname == "BINARY_POWER" or ins.opname == "INPLACE_POWER"
               or (ins.opname == "BINARY_OP" and "**" in str(ins.argrepr)) for ins in dis.get_instructions(c)):
            return True
        stack.extend(k for k in c.co_consts if hasattr(k, "co_names"))
    return False


def _complex_version(f: Callable) -> tuple[Callable | None, str]:
    """``f`` for a complex state: its powers through :func:`_cs_pow`; (None, why) when that cannot be done.

    The powers are rewritten in f's source (a copy of f, compiled with its
    globals and closure values), since numba's own complex power is not
    exact enough for the complex step.
    """
    py = getattr(f, "py_func", f)
    code = getattr(py, "__code__", None)
    if code is None:
        return None, "f has no Python code to compile for a complex state"
    if not _uses_power(code):
        return py, ""
    try:
        return _rewrite_powers(py, code)
    except (OSError, TypeError, SyntaxError, ValueError, NameError, KeyError):  # no usable source: differences instead
        return None, "f uses powers and its source is not available to keep them exact for a complex state"


def _rewrite_powers(py: Callable, code) -> tuple[Callable | None, str]:
    tree = ast.parse(textwrap.dedent(inspect.getsource(py)))
    namespace = dict(py.__globals__)
    for name, cell in zip(code.co_freevars, py.__closure__ or (), strict=True):
        namespace[name] = cell.cell_contents
    namespace["__cs_pow"] = _cs_pow
    filename = getattr(code, "co_filename", "<f>")
    if py.__name__ == "<lambda>":
        args = list(code.co_varnames[:code.co_argcount])
        lambdas = [node for node in ast.walk(tree) if isinstance(node, ast.Lambda) and [a.arg for a in node.args.args] == args]
        if len(lambdas) != 1:
            return None, "f uses powers and its lambda cannot be told apart in its source line to keep them exact"
        expr = ast.fix_missing_locations(ast.Expression(_PowToCall().visit(lambdas[0])))
        return eval(compile(expr, filename, "eval"), namespace), ""
    fdef = next((node for node in ast.walk(tree) if isinstance(node, ast.FunctionDef) and node.name == py.__name__), None)
    if fdef is None:
        return None, "f uses powers and its definition is not in its source to keep them exact for a complex state"
    fdef.decorator_list = []
    module = ast.fix_missing_locations(ast.Module([_PowToCall().visit(fdef)], []))
    exec(compile(module, filename, "exec"), namespace)
    return namespace[fdef.name], ""


def _code_fingerprint(code) -> tuple:
    """What a code object compiles to: its bytecode, constants (nested code by its own fingerprint) and names."""
    consts = tuple(_code_fingerprint(c) if hasattr(c, "co_code") else (type(c).__name__, repr(c)) for c in code.co_consts)
    return (code.co_code, consts, code.co_names, code.co_varnames, code.co_freevars, code.co_argcount)


def _fingerprint(f: Callable | None) -> tuple | None:
    """A key equal for two function objects that numba compiles to the same machine code; None if there is none.

    The same source defined again (a notebook cell run twice, a ``def``
    inside a function called twice) makes a new function object with equal
    code. Numba freezes the globals and closure values a function reads, so
    the key holds those objects themselves (compared by identity, and kept
    alive by the key, so an identity is never reused): a global rebound to
    another value, or another helper function, gives another key.
    """
    if f is None:
        return None
    py = getattr(f, "py_func", f)
    code = getattr(py, "__code__", None)
    if code is None:
        return None
    names, stack = set(), [code]
    while stack:
        c = stack.pop()
        names.update(c.co_names)
        stack.extend(k for k in c.co_consts if hasattr(k, "co_code"))
    glob = getattr(py, "__globals__", {})
    refs = tuple((name, _Identity(glob[name])) for name in sorted(names) if name in glob)
    cells = tuple(_Identity(cell.cell_contents) for cell in (py.__closure__ or ()))
    defaults = tuple(_Identity(d) for d in (py.__defaults__ or ()))
    return (_code_fingerprint(code), refs, cells, defaults)


class _Identity:
    """An object compared and hashed by identity, kept alive by the key it is part of."""

    __slots__ = ("obj",)

    def __init__(self, obj: object) -> None:
        self.obj = obj

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Identity) and other.obj is self.obj

    def __hash__(self) -> int:
        return id(self.obj)


def _lookup(f: Callable, key: tuple) -> System | None:
    try:
        hit = _SYSTEMS.get(f, {}).get(key)
    except TypeError:  # not weak-referenceable: found by its fingerprint only
        hit = None
    if hit is not None:
        return hit
    fp = _fingerprint(f)
    return None if fp is None else _BY_CODE.get((fp, _fingerprint(key[0]), key[1:]))


def _store(f: Callable, key: tuple, system: System) -> None:
    try:
        _SYSTEMS.setdefault(f, {})[key] = system
    except TypeError:
        pass
    fp = _fingerprint(f)
    if fp is not None and (key[0] is None or _fingerprint(key[0]) is not None):
        _BY_CODE[(fp, _fingerprint(key[0]), key[1:])] = system


def system_from_function(
    f: Callable, y0: ArrayLike, p: ArrayLike = (), *, jac: Callable | None = None, period: float = 1.0,
    name: str = "user system",
) -> tuple[System, np.ndarray]:
    """Compile ``f(t, y, p) -> dy/dt`` (numpy arrays; numba-compilable) into a System.

    Returns the system and ``y0`` as a float array. Without ``jac`` the
    Jacobian and tangent products are exact by the complex step when ``f``
    allows it, else central differences (module docstring; the choice is in
    ``System.derivatives`` and ``System.derivatives_note``). The compiled
    system is kept per ``(f, jac, state size, parameter size)``: a second
    call with the same function compiles nothing. Raises ParameterError for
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
    key = (jac, n, p.size)
    cached = _lookup(f, key)
    if cached is not None:
        return replace(cached, p=p, period=float(period), name=name), y0
    system = _compile_system(f, y0, p, jac, n)
    _store(f, key, system)
    return replace(system, p=p, period=float(period), name=name), y0


def _compile_system(f: Callable, y0: np.ndarray, p: np.ndarray, jac: Callable | None, n: int) -> System:
    _count_compilation()
    f_jit = f if isinstance(f, nb.core.registry.CPUDispatcher) else nb.njit(f)

    @nb.njit(RHS_SIG)
    def rhs(t, y, p, out):
        r = f_jit(t, y, p)
        for i in range(n):
            out[i] = r[i]

    names = tuple(f"y{i}" for i in range(n))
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

        return System(rhs=rhs, jac=jac_c, p=p, state_names=names, derivatives="analytic")

    note = ""
    bad = _non_analytic_names(f)
    if bad:
        note = f"f uses {', '.join(bad)} (not analytic in y)"
    else:
        f_complex, why = _complex_version(f)
        if f_complex is None:
            note = why
    if not note:
        try:
            same = f_complex is getattr(f, "py_func", f)  # no powers to rewrite: one dispatcher for both
            jvp_c, jac_c = _complex_step_kernels(f_jit if same else nb.njit(f_complex), f_jit, n)
        except Exception as exc:  # numba's typing errors: f is not written for a complex state
            lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
            why = next((ln for ln in lines if ln.startswith(("No implementation", "Cannot", "Invalid use"))), lines[0] if lines else "")
            note = f"f does not compile for a complex state ({type(exc).__name__}: {why[:160]})"
        else:
            mismatch = _complex_step_mismatch(rhs, jac_c, y0, p)
            if mismatch is None:
                return System(rhs=rhs, jac=jac_c, jvp=jvp_c, p=p, state_names=names, derivatives="complex-step")
            note = f"the complex-step Jacobian differs from central differences by {mismatch:.2g} relative at y0"
    return System(rhs=rhs, jac=None, p=p, state_names=names, derivatives="central-difference", derivatives_note=note)


def _complex_step_kernels(f_jit, f_real, n: int):
    """``jvp(t, y, p, v, out)`` and ``jac(t, y, p, J, dfdt)`` of ``f`` by the complex step; raises if f does not type.

    ``f_jit`` is f for a complex state, ``f_real`` the real one (for df/dt).
    """
    @nb.njit(JVP_SIG)
    def jvp(t, y, p, v, out):
        s = 0.0
        for i in range(n):
            s = max(s, abs(v[i]))
        if s == 0.0:
            for i in range(n):
                out[i] = 0.0
            return
        h = COMPLEX_STEP / s  # the perturbation h v is ~1e-30 whatever the size of v
        z = np.empty(n, dtype=np.complex128)
        for i in range(n):
            z[i] = complex(y[i], h * v[i])
        r = f_jit(t, z, p)
        for i in range(n):
            out[i] = r[i].imag / h

    @nb.njit(JAC_SIG)
    def jac_c(t, y, p, J, dfdt):
        e = np.zeros(n)
        col = np.empty(n)
        for j in range(n):
            e[j] = 1.0
            jvp(t, y, p, e, col)
            e[j] = 0.0
            for i in range(n):
                J[i, j] = col[i]
        # d f / d t by a central difference (only the implicit method uses it)
        dt = SQRT_EPS * max(1.0, abs(t))
        a = f_real(t + dt, y, p)
        b = f_real(t - dt, y, p)
        for i in range(n):
            dfdt[i] = (a[i] - b[i]) / (2.0 * dt)

    return jvp, jac_c


def _complex_step_mismatch(rhs, jac_c, y0: np.ndarray, p: np.ndarray) -> float | None:
    """None when the complex-step Jacobian matches central differences at y0 and a nearby point, else the mismatch.

    Catches what the name check cannot see (a non-analytic helper function
    called by f): such an f compiles for a complex state but drops the
    imaginary part somewhere.
    """
    n = y0.size
    rng = np.random.default_rng(7)
    for y in (y0, y0 + 1e-2 * max(1.0, float(np.abs(y0).max())) * rng.standard_normal(n)):
        y = np.ascontiguousarray(y)
        J = np.empty((n, n))
        jac_c(0.3, y, p, J, np.empty(n))
        D = np.empty((n, n))
        fa, fb = np.empty(n), np.empty(n)
        for j in range(n):
            e = CBRT_EPS * max(1.0, abs(y[j]))
            ya, yb = y.copy(), y.copy()
            ya[j] += e
            yb[j] -= e
            rhs(0.3, ya, p, fa)
            rhs(0.3, yb, p, fb)
            D[:, j] = (fa - fb) / (2.0 * e)
        if not np.all(np.isfinite(D)):  # f undefined near y0: nothing to compare with here
            continue
        if not np.all(np.isfinite(J)):
            return math.inf
        scale = max(1.0, float(np.abs(D).max()))
        err = float(np.abs(J - D).max()) / scale
        if err > 1e-6:
            return err
    return None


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
    over its functions are compiled here, once per process for each
    compiled right-hand side and ``k``. The products are ``system.jvp``
    when it has one (exact), else ``J v`` from ``system.jac``, else central
    differences.
    """
    n = system.n_states
    names = system.state_names + tuple(f"d{j}_{s}" for j in range(k) for s in system.state_names)
    if system.tangent is not None:
        rhs_t, jac_t, events_t, monitor_t = system.tangent
        return System(rhs=rhs_t, jac=jac_t, p=tangent_parameters(system, system.p), state_names=names, events=events_t,
                      n_events=system.n_events,
                      monitor=monitor_t, acc_init=system.acc_init, period=system.period,
                      name=f"{system.name} + {k} tangent vector(s)", second_order=system.second_order,
                      limit_status=system.limit_status, derivatives=system.derivatives,
                      derivatives_note=system.derivatives_note)
    # n too: the closures are compiled for one state size, and one right-hand side can serve systems of several
    # (a finite-element machine's kernels read their size from p); a kernel of another size overruns its arrays.
    key = (system.jac, system.jvp, system.events, system.monitor, int(k), int(n))
    try:
        kernels = _TANGENTS.get(system.rhs, {}).get(key)
    except TypeError:
        kernels = None
    if kernels is None:
        kernels = _compile_tangent(system, n, int(k))
        try:
            _TANGENTS.setdefault(system.rhs, {})[key] = kernels
        except TypeError:
            pass
    aug_rhs, aug_jac, aug_events, aug_monitor = kernels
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
        derivatives=system.derivatives,
        derivatives_note=system.derivatives_note,
    )


def _compile_tangent(system: System, n: int, k: int) -> tuple:
    _count_compilation()
    rhs = system.rhs
    jac = system.jac
    jvp = system.jvp
    events = system.events
    monitor = system.monitor
    # 0: exact products from jvp; 1: J v from the analytic jac; 2: central differences
    mode = 0 if jvp is not None else (1 if jac is not None else 2)
    if jac is None:
        from .system import no_jacobian as jac  # never called in mode 2
    if jvp is None:
        from .system import no_jvp as jvp  # never called in modes 1 and 2

    @nb.njit(RHS_SIG)
    def aug_rhs(t, Y, p, out):
        # Views, not copies: an allocation per call costs more than a small system's products.
        y = Y[:n]
        rhs(t, y, p, out[:n])
        if mode == 1:
            J = np.empty((n, n))
            dfdt = np.empty(n)
            jac(t, y, p, J, dfdt)
            tangent_products(J, Y, n, k, out)
            return
        if mode == 0:
            for j in range(k):
                base = n * (j + 1)
                jvp(t, y, p, Y[base:base + n], out[base:base + n])
            return
        # The step is a smooth function of (y, v), so the products carry no kinks for the step control to chase.
        ysq = 1.0
        for i in range(n):
            ysq += y[i] * y[i]
        v = np.empty(n)
        w = np.empty(n)
        f = np.empty(n)
        fm = np.empty(n)
        for j in range(k):
            base = n * (j + 1)
            vsq = 0.0
            for i in range(n):
                vsq += Y[base + i] * Y[base + i]
            if vsq == 0.0:
                for i in range(n):
                    out[base + i] = 0.0
                continue
            e = CBRT_EPS * math.sqrt(ysq / vsq)
            for i in range(n):
                v[i] = y[i] + e * Y[base + i]
                w[i] = y[i] - e * Y[base + i]
            rhs(t, v, p, f)
            rhs(t, w, p, fm)
            for i in range(n):
                out[base + i] = (f[i] - fm[i]) / (2.0 * e)

    aug_jac = None
    if mode != 2:

        @nb.njit(JAC_SIG)
        def aug_jac(t, Y, p, JJ, dfdt_all):
            y = Y[:n]
            J = np.empty((n, n))
            dfdt = np.empty(n)
            jac(t, y, p, J, dfdt)
            block_diagonal(J, dfdt, n, k, JJ, dfdt_all)

    # The defaults read no state, so they serve the tangent system as they are (two compilations fewer).
    aug_events, aug_monitor = events, monitor
    if events is not no_events:

        @nb.njit(EVENTS_SIG)
        def aug_events(t, Y, p, g):
            events(t, Y[:n], p, g)

    if monitor is not no_monitor:

        @nb.njit(MONITOR_SIG)
        def aug_monitor(t, dt, Y_old, Y_new, p, acc, record):
            return monitor(t, dt, Y_old[:n], Y_new[:n], p, acc, record)

    return aug_rhs, aug_jac, aug_events, aug_monitor
