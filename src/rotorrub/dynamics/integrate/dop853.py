"""Dormand-Prince 8(5,3) step (explicit), the coefficients of Hairer's DOP853.

Twelve stages per step; the state at the step's end is of order 8, and the
error estimate combines the embedded 5th- and 3rd-order ones as in Hairer &
Wanner (and scipy's ``DOP853``)::

    err = h * e5**2 / sqrt(n * (e5**2 + 0.01 * e3**2))

with ``e5``, ``e3`` the 2-norms of the scaled estimates. It behaves like an
error of order 7, so the step-size exponent is 1/8. The slope at the step's
end (a thirteenth evaluation) is not part of the estimate; it is the next
step's first stage (so a step costs twelve evaluations). Dense output uses
Hairer's continuous extension of order 7 (:func:`dop853_dense_prepare`: three
more evaluations, made only for steps that hold a dense sample); events are
located on the driver's cubic Hermite interpolant, and the step is retaken
until it ends on the zero (:mod:`.driver`): on DOP853's long steps one
retake alone left the zero off by up to 1.6e-4 h, and the error at a kink
then fell only as the straddle did (``tests/test_integrator.py`` measures
the order with and without).

The coefficients are Hairer's (``dop853.f``), as scipy tabulates them.
"""

from __future__ import annotations

import numpy as np

from .._jit import jit

N_STAGES = 12

C = np.array(
    [
        0.0,
        0.05260015195876773,
        0.0789002279381516,
        0.1183503419072274,
        0.2816496580927726,
        0.3333333333333333,
        0.25,
        0.3076923076923077,
        0.6512820512820513,
        0.6,
        0.8571428571428571,
        1.0,
    ]
)
A = np.zeros((12, 12))
A[1, 0] = 0.05260015195876773
A[2, 0] = 0.0197250569845379
A[2, 1] = 0.0591751709536137
A[3, 0] = 0.02958758547680685
A[3, 2] = 0.08876275643042054
A[4, 0] = 0.2413651341592667
A[4, 2] = -0.8845494793282861
A[4, 3] = 0.924834003261792
A[5, 0] = 0.037037037037037035
A[5, 3] = 0.17082860872947386
A[5, 4] = 0.12546768756682242
A[6, 0] = 0.037109375
A[6, 3] = 0.17025221101954405
A[6, 4] = 0.06021653898045596
A[6, 5] = -0.017578125
A[7, 0] = 0.03709200011850479
A[7, 3] = 0.17038392571223998
A[7, 4] = 0.10726203044637328
A[7, 5] = -0.015319437748624402
A[7, 6] = 0.008273789163814023
A[8, 0] = 0.6241109587160757
A[8, 3] = -3.3608926294469414
A[8, 4] = -0.868219346841726
A[8, 5] = 27.59209969944671
A[8, 6] = 20.154067550477894
A[8, 7] = -43.48988418106996
A[9, 0] = 0.47766253643826434
A[9, 3] = -2.4881146199716677
A[9, 4] = -0.590290826836843
A[9, 5] = 21.230051448181193
A[9, 6] = 15.279233632882423
A[9, 7] = -33.28821096898486
A[9, 8] = -0.020331201708508627
A[10, 0] = -0.9371424300859873
A[10, 3] = 5.186372428844064
A[10, 4] = 1.0914373489967295
A[10, 5] = -8.149787010746927
A[10, 6] = -18.52006565999696
A[10, 7] = 22.739487099350505
A[10, 8] = 2.4936055526796523
A[10, 9] = -3.0467644718982196
A[11, 0] = 2.273310147516538
A[11, 3] = -10.53449546673725
A[11, 4] = -2.0008720582248625
A[11, 5] = -17.9589318631188
A[11, 6] = 27.94888452941996
A[11, 7] = -2.8589982771350235
A[11, 8] = -8.87285693353063
A[11, 9] = 12.360567175794303
A[11, 10] = 0.6433927460157636
B = np.array(
    [
        0.054293734116568765,
        0.0,
        0.0,
        0.0,
        0.0,
        4.450312892752409,
        1.8915178993145003,
        -5.801203960010585,
        0.3111643669578199,
        -0.1521609496625161,
        0.20136540080403034,
        0.04471061572777259,
    ]
)
E3 = np.array(
    [
        -0.18980075407240762,
        0.0,
        0.0,
        0.0,
        0.0,
        4.450312892752409,
        1.8915178993145003,
        -5.801203960010585,
        -0.4226823213237919,
        -0.1521609496625161,
        0.20136540080403034,
        0.02265179219836082,
    ]
)
E5 = np.array(
    [
        0.01312004499419488,
        0.0,
        0.0,
        0.0,
        0.0,
        -1.2251564463762044,
        -0.4957589496572502,
        1.6643771824549864,
        -0.35032884874997366,
        0.3341791187130175,
        0.08192320648511571,
        -0.022355307863886294,
    ]
)


@jit(inline="always")
def dop853_step(rhs, p, t, y, f0, h, K, ytmp, y1, f1, rtol, atol):
    """One trial step from ``(t, y)`` with ``f0 = f(t, y)``; writes ``y1``, ``f1 = f(t + h, y1)``.

    ``K`` (12 x n) receives the stages 2..12 in rows 1..11 (row 0 is unused:
    the first stage is ``f0``). Returns the error's mean square
    (:mod:`.norms`), as the other adaptive steps do.

    The tableau is written out row by row (zero entries left out), each
    stage's state with the newest slope added last: only that multiply-add
    waits for the evaluation just made. (A loop over the tableau accumulated
    in memory, and the chain of stores and loads made every step dearer.)
    The error norm is computed before the last evaluation, which it does not
    need, so that it runs in that evaluation's shadow.
    """
    n = y.shape[0]
    k2, k3, k4, k5, k6, k7 = K[1], K[2], K[3], K[4], K[5], K[6]
    k8, k9, k10, k11, k12 = K[7], K[8], K[9], K[10], K[11]
    for i in range(n):
        ytmp[i] = y[i] + (h * A[1, 0]) * f0[i]
    rhs(t + C[1] * h, ytmp, p, k2)
    for i in range(n):
        ytmp[i] = (y[i] + h * (A[2, 0] * f0[i])) + (h * A[2, 1]) * k2[i]
    rhs(t + C[2] * h, ytmp, p, k3)
    for i in range(n):
        ytmp[i] = (y[i] + h * (A[3, 0] * f0[i])) + (h * A[3, 2]) * k3[i]
    rhs(t + C[3] * h, ytmp, p, k4)
    for i in range(n):
        ytmp[i] = (y[i] + h * (A[4, 0] * f0[i] + A[4, 2] * k3[i])) + (h * A[4, 3]) * k4[i]
    rhs(t + C[4] * h, ytmp, p, k5)
    for i in range(n):
        ytmp[i] = (y[i] + h * (A[5, 0] * f0[i] + A[5, 3] * k4[i])) + (h * A[5, 4]) * k5[i]
    rhs(t + C[5] * h, ytmp, p, k6)
    for i in range(n):
        ytmp[i] = (y[i] + h * (A[6, 0] * f0[i] + A[6, 3] * k4[i] + A[6, 4] * k5[i])) + (h * A[6, 5]) * k6[i]
    rhs(t + C[6] * h, ytmp, p, k7)
    for i in range(n):
        ytmp[i] = (y[i] + h * (A[7, 0] * f0[i] + A[7, 3] * k4[i] + A[7, 4] * k5[i] + A[7, 5] * k6[i])) + (
            h * A[7, 6]
        ) * k7[i]
    rhs(t + C[7] * h, ytmp, p, k8)
    for i in range(n):
        ytmp[i] = (
            y[i] + h * (A[8, 0] * f0[i] + A[8, 3] * k4[i] + A[8, 4] * k5[i] + A[8, 5] * k6[i] + A[8, 6] * k7[i])
        ) + (h * A[8, 7]) * k8[i]
    rhs(t + C[8] * h, ytmp, p, k9)
    for i in range(n):
        ytmp[i] = (
            y[i]
            + h
            * (
                A[9, 0] * f0[i]
                + A[9, 3] * k4[i]
                + A[9, 4] * k5[i]
                + A[9, 5] * k6[i]
                + A[9, 6] * k7[i]
                + A[9, 7] * k8[i]
            )
        ) + (h * A[9, 8]) * k9[i]
    rhs(t + C[9] * h, ytmp, p, k10)
    for i in range(n):
        ytmp[i] = (
            y[i]
            + h
            * (
                A[10, 0] * f0[i]
                + A[10, 3] * k4[i]
                + A[10, 4] * k5[i]
                + A[10, 5] * k6[i]
                + A[10, 6] * k7[i]
                + A[10, 7] * k8[i]
                + A[10, 8] * k9[i]
            )
        ) + (h * A[10, 9]) * k10[i]
    rhs(t + C[10] * h, ytmp, p, k11)
    for i in range(n):
        ytmp[i] = (
            y[i]
            + h
            * (
                A[11, 0] * f0[i]
                + A[11, 3] * k4[i]
                + A[11, 4] * k5[i]
                + A[11, 5] * k6[i]
                + A[11, 6] * k7[i]
                + A[11, 7] * k8[i]
                + A[11, 8] * k9[i]
                + A[11, 9] * k10[i]
            )
        ) + (h * A[11, 10]) * k11[i]
    rhs(t + C[11] * h, ytmp, p, k12)
    for i in range(n):
        y1[i] = (
            y[i]
            + h
            * (
                B[0] * f0[i]
                + B[5] * k6[i]
                + B[6] * k7[i]
                + B[7] * k8[i]
                + B[8] * k9[i]
                + B[9] * k10[i]
                + B[10] * k11[i]
            )
        ) + (h * B[11]) * k12[i]
    e5 = 0.0
    e3 = 0.0
    for i in range(n):
        w = 1.0 / (atol + rtol * max(abs(y[i]), abs(y1[i])))
        r5 = (
            E5[0] * f0[i]
            + E5[5] * k6[i]
            + E5[6] * k7[i]
            + E5[7] * k8[i]
            + E5[8] * k9[i]
            + E5[9] * k10[i]
            + E5[10] * k11[i]
            + E5[11] * k12[i]
        ) * w
        r3 = (
            E3[0] * f0[i]
            + E3[5] * k6[i]
            + E3[6] * k7[i]
            + E3[7] * k8[i]
            + E3[8] * k9[i]
            + E3[9] * k10[i]
            + E3[10] * k11[i]
            + E3[11] * k12[i]
        ) * w
        e5 += r5 * r5
        e3 += r3 * r3
    rhs(t + h, y1, p, f1)
    den = e5 + 0.01 * e3
    if den == 0.0:
        return 0.0
    return h * h * e5 * e5 / (den * n)


# Continuous extension (Hairer's CONTD8; the coefficients as scipy tabulates
# them). It needs three more stages, 14-16, which also use stage 13, the slope
# at the step's end. Stage index j of A_EXTRA and D: 0 is f0, 1-11 the rows of
# K, 12 the slope at the end, 13-15 the extra stages.
N_STAGES_DENSE = 16
N_DENSE_COEF = 7
C_EXTRA = np.array([0.1, 0.2, 0.7777777777777778])
A_EXTRA = np.zeros((3, N_STAGES_DENSE))
D = np.zeros((4, N_STAGES_DENSE))
A_EXTRA[0, 0] = 0.056167502283047954
A_EXTRA[0, 6] = 0.25350021021662483
A_EXTRA[0, 7] = -0.2462390374708025
A_EXTRA[0, 8] = -0.12419142326381637
A_EXTRA[0, 9] = 0.15329179827876568
A_EXTRA[0, 10] = 0.00820105229563469
A_EXTRA[0, 11] = 0.007567897660545699
A_EXTRA[0, 12] = -0.008298
A_EXTRA[1, 0] = 0.03183464816350214
A_EXTRA[1, 5] = 0.028300909672366776
A_EXTRA[1, 6] = 0.053541988307438566
A_EXTRA[1, 7] = -0.05492374857139099
A_EXTRA[1, 10] = -0.00010834732869724932
A_EXTRA[1, 11] = 0.0003825710908356584
A_EXTRA[1, 12] = -0.00034046500868740456
A_EXTRA[1, 13] = 0.1413124436746325
A_EXTRA[2, 0] = -0.42889630158379194
A_EXTRA[2, 5] = -4.697621415361164
A_EXTRA[2, 6] = 7.683421196062599
A_EXTRA[2, 7] = 4.06898981839711
A_EXTRA[2, 8] = 0.3567271874552811
A_EXTRA[2, 12] = -0.0013990241651590145
A_EXTRA[2, 13] = 2.9475147891527724
A_EXTRA[2, 14] = -9.15095847217987
D[0, 0] = -8.428938276109013
D[0, 5] = 0.5667149535193777
D[0, 6] = -3.0689499459498917
D[0, 7] = 2.38466765651207
D[0, 8] = 2.117034582445028
D[0, 9] = -0.871391583777973
D[0, 10] = 2.2404374302607883
D[0, 11] = 0.6315787787694688
D[0, 12] = -0.08899033645133331
D[0, 13] = 18.148505520854727
D[0, 14] = -9.194632392478356
D[0, 15] = -4.436036387594894
D[1, 0] = 10.427508642579134
D[1, 5] = 242.28349177525817
D[1, 6] = 165.20045171727028
D[1, 7] = -374.5467547226902
D[1, 8] = -22.113666853125306
D[1, 9] = 7.733432668472264
D[1, 10] = -30.674084731089398
D[1, 11] = -9.332130526430229
D[1, 12] = 15.697238121770845
D[1, 13] = -31.139403219565178
D[1, 14] = -9.35292435884448
D[1, 15] = 35.81684148639408
D[2, 0] = 19.985053242002433
D[2, 5] = -387.0373087493518
D[2, 6] = -189.17813819516758
D[2, 7] = 527.8081592054236
D[2, 8] = -11.57390253995963
D[2, 9] = 6.8812326946963
D[2, 10] = -1.0006050966910838
D[2, 11] = 0.7777137798053443
D[2, 12] = -2.778205752353508
D[2, 13] = -60.19669523126412
D[2, 14] = 84.32040550667716
D[2, 15] = 11.99229113618279
D[3, 0] = -25.69393346270375
D[3, 5] = -154.18974869023643
D[3, 6] = -231.5293791760455
D[3, 7] = 357.6391179106141
D[3, 8] = 93.40532418362432
D[3, 9] = -37.45832313645163
D[3, 10] = 104.0996495089623
D[3, 11] = 29.8402934266605
D[3, 12] = -43.53345659001114
D[3, 13] = 96.32455395918828
D[3, 14] = -39.17726167561544
D[3, 15] = -149.72683625798564


@jit(inline="always")
def dop853_dense_prepare(rhs, p, t, h, y, f0, y1, f1, K, work, F):
    """Coefficients ``F`` (7 x n) of the continuous extension of the step just taken.

    ``K`` (16 x n) holds that step's stages 2-12 in rows 1-11, as
    :func:`dop853_step` left them; rows 0 and 12 receive ``f0`` and ``f1``,
    rows 13-15 the three extra stages (three evaluations of ``rhs``).
    ``work`` is scratch. The extension is of order 7: its error is O(h^8),
    the order of the step itself (Hairer, Norsett & Wanner, II.6).
    """
    n = y.shape[0]
    for i in range(n):
        K[0, i] = f0[i]
        K[12, i] = f1[i]
    for s in range(3):
        row = 13 + s
        for i in range(n):
            acc = 0.0
            for j in range(row):
                acc += A_EXTRA[s, j] * K[j, i]
            work[i] = y[i] + h * acc
        rhs(t + C_EXTRA[s] * h, work, p, K[row])
    for i in range(n):
        dy = y1[i] - y[i]
        F[0, i] = dy
        F[1, i] = h * f0[i] - dy
        F[2, i] = 2.0 * dy - h * (f1[i] + f0[i])
        for r in range(4):
            acc = 0.0
            for j in range(N_STAGES_DENSE):
                acc += D[r, j] * K[j, i]
            F[3 + r, i] = h * acc


@jit(inline="always")
def dop853_dense_eval(theta, y, F, out):
    """The continuous extension at ``t + theta h`` (``y`` the state at ``t``) written into ``out``.

    ``y + theta (F0 + (1-theta) (F1 + theta (F2 + (1-theta) (F3 + ...))))``:
    it matches ``y`` at ``theta = 0``, the step's end at 1, and both slopes.
    """
    s1 = 1.0 - theta
    for i in range(y.shape[0]):
        v = F[6, i] * theta
        v = (v + F[5, i]) * s1
        v = (v + F[4, i]) * theta
        v = (v + F[3, i]) * s1
        v = (v + F[2, i]) * theta
        v = (v + F[1, i]) * s1
        v = (v + F[0, i]) * theta
        out[i] = y[i] + v
