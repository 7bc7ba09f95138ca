"""The interface of the compiled loop (:mod:`.driver`): method codes and the slots of ``cfg`` and ``stats``.

Plain constants, importable without compiling anything (the command line
checks a solver's settings before the kernels load).
"""

METHOD_DOPRI5 = 0
METHOD_RODAS = 1
METHOD_RK4 = 2
METHOD_AUTO = 3
METHOD_DOP853 = 4

# Order of each adaptive method's embedded error estimate (the step-size
# exponent is 1 / (order + 1)): the one table the loop reads.
EMBEDDED_ORDER = {METHOD_DOPRI5: 4, METHOD_RODAS: 3, METHOD_DOP853: 7}

C_METHOD = 0
C_RTOL = 1
C_ATOL = 2
C_T0 = 3
C_PERIOD = 4
C_N_TRANSIENT = 5
C_N_PERIODS = 6
C_SAMPLES_PER_PERIOD = 7  # dense samples per period (0: none)
C_H0 = 8
C_HMAX = 9
C_HMIN = 10
C_MAX_STEPS = 11
C_LOCATE = 12
C_RK4_STEPS = 13
C_BLOWUP = 14
C_SECOND_ORDER = 15
C_SETTLE_TOL = 16  # 0: fixed transient; > 0: see .settle
C_SETTLE_ORDER = 17  # the largest period n the settle test looks for (Settle.max_order)
C_SETTLE_MIN = 18
C_FD_JAC = 19  # 1: the system has no Jacobian; use finite differences of rhs
C_EXPLICIT = 20  # AUTO's explicit method: 0 DOPRI5, 1 DOP853
C_BETA = 21  # PI exponent beta; < 0: the method's default
C_N_EVENTS = 22  # the system's own events (the planes of the output follow them)
C_EXTREMES = 23  # 1: keep each component's extremes over the recorded window
C_ORTHO = 24  # k > 0: the state is (y, v_1 .. v_k); the v_j are re-orthonormalised after each recorded sample
N_CFG = 25

S_ACCEPTED = 0
S_REJECTED = 1
S_RHS = 2
S_JAC = 3
S_T_FAIL = 4
S_T_END = 5
S_EVENTS = 6
S_SWITCHES = 7
S_STIFF_STEPS = 8
S_TRANSIENT = 9  # periods actually discarded
S_SETTLED_ORDER = 10  # period n the transient settled on (0: it did not)
S_CROSSINGS = 11  # event crossings recorded
N_STATS = 12
