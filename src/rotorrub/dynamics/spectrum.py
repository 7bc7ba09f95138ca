"""Amplitude spectrum of a uniformly sampled signal over whole forcing periods."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Spectrum:
    """One-sided amplitude spectrum.

    ``order`` is the harmonic order, the frequency in multiples of the running speed (1 = one
    per revolution, 0.5 = half-frequency whirl), ``hz`` the same in Hz and
    ``amplitude`` the peak amplitude of each sinusoid, in the signal's units
    (Hann window, amplitude-corrected: a pure sine of amplitude A reads A
    on its bin).
    """

    order: np.ndarray
    hz: np.ndarray
    amplitude: np.ndarray


def amplitude_spectrum(signal: np.ndarray, samples_per_period: int, speed: float) -> Spectrum:
    """Spectrum of ``signal`` sampled ``samples_per_period`` times per revolution at ``speed`` [rad/s].

    The mean is removed first; the record should span whole periods so the
    forcing harmonics fall on bins (they do for our dense output).
    """
    x = np.asarray(signal, dtype=float)
    n = x.size
    if n < 4:
        raise ValueError("need at least 4 samples for a spectrum")
    x = x - x.mean()
    window = 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(n) / n)  # periodic Hann: exact on bins
    amp = 2.0 * np.abs(np.fft.rfft(x * window)) / window.sum()
    order = np.fft.rfftfreq(n, d=1.0 / samples_per_period)
    return Spectrum(order=order, hz=order * speed / (2.0 * np.pi), amplitude=amp)
