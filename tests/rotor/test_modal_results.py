"""The eigen-analysis both rotors share (rotorrub.rotor.modal_results), on small systems whose answers are known by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rotorrub.rotor.modal_results import (circular_parts, degenerate_groups, growth, is_real, log_decrement, select,
                                          shared_rotation)


def isotropic_state(k: float, c: float, gyro: float) -> np.ndarray:
    """State matrix [1/s] of a unit point mass on an isotropic spring ``k`` [N/m] and damper ``c`` [N s/m], with a
    gyroscopic-like coupling ``gyro`` [1/s] between x and y; states (x, y, x', y')."""
    A = np.zeros((4, 4))
    A[0, 2] = A[1, 3] = 1.0
    A[2, 0] = A[3, 1] = -k
    A[2, 2] = A[3, 3] = -c
    A[2, 3], A[3, 2] = -gyro, gyro
    return A


def test_select_keeps_one_of_each_pair_and_the_real_ones_sorted():
    lam = np.array([-1 + 5j, -1 - 5j, -3.0 + 0j, -2 + 1j, -2 - 1j, -40.0 + 0j])
    idx = select(lam)
    assert list(lam[idx]) == [-40.0, -3.0, -2 + 1j, -1 + 5j]
    low = select(lam, 1)  # the lowest oscillating mode and the real eigenvalues no larger in modulus (|-2+1j| = 2.24)
    assert list(lam[low]) == [-2 + 1j]
    assert list(lam[select(lam, 2)]) == [-3.0, -2 + 1j, -1 + 5j]


def test_log_decrement_and_real_eigenvalues():
    zeta, wn = 0.05, 100.0
    lam = complex(-zeta * wn, wn * math.sqrt(1 - zeta**2))
    assert log_decrement(lam) == pytest.approx(2 * math.pi * zeta / math.sqrt(1 - zeta**2), rel=1e-14)
    assert is_real(complex(-3.0, 1e-12)) and log_decrement(complex(-3.0, 1e-12)) is None
    assert growth(np.array([-1 + 5j, complex(1e-13, 100.0)])) < 0.0  # a real part of rounding size is no growth
    assert growth(np.array([-1 + 5j, complex(1e-6, 100.0)])) > 0.0


def test_a_shared_eigenspace_is_turned_to_its_forward_and_backward_modes():
    """At rest an isotropic mass has one double eigenvalue ``-c/2 + i w_d``: any basis of its eigenspace is an
    eigenbasis, and the rotation turns it to the circular forward (X+ only) and backward (X- only) motions."""
    lam, V = np.linalg.eig(isotropic_state(1e4, 2.0, 0.0))
    idx = select(lam)
    lam, V = lam[idx], V[:, idx]
    groups = degenerate_groups(lam)
    assert [len(g) for g in groups] == [2]
    rng = np.random.default_rng(1)
    vecs = V[:, groups[0]] @ (rng.normal(size=(2, 2)) + 1j * rng.normal(size=(2, 2)))  # an arbitrary basis of it
    vecs = vecs @ shared_rotation(vecs[[0]], vecs[[1]])
    fwd, bwd = circular_parts(vecs[0], vecs[1])
    ratios = sorted(float(min(abs(f), abs(b)) / max(abs(f), abs(b))) for f, b in zip(fwd, bwd, strict=True))
    assert ratios[1] < 1e-12  # each column purely one way
    assert {bool(abs(f) > abs(b)) for f, b in zip(fwd, bwd, strict=True)} == {True, False}  # one forward, one backward


def test_a_split_pair_is_two_groups():
    lam, _ = np.linalg.eig(isotropic_state(1e4, 2.0, 50.0))  # the coupling splits forward and backward
    lam = lam[select(lam)]
    assert [len(g) for g in degenerate_groups(lam)] == [1, 1]
