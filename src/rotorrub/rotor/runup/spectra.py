"""Full spectra of a planar orbit and their short-time versions (waterfall, spectrogram).

Generic signal processing (numpy only; nothing rotor-specific): the orbit is
the complex signal ``z = x + i y``. A component ``A exp(+i w t)`` is forward
whirl (the orbit turns from +x towards +y, the shaft's sense), ``A exp(-i w t)``
backward whirl; the full spectrum puts the first at ``+w`` and the second at
``-w``. An elliptic orbit ``x = a cos t, y = b sin t`` is
``(a+b)/2 e^{it} + (a-b)/2 e^{-it}``: forward ``(a+b)/2``, backward ``|a-b|/2``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class FullSpectrum:
    """``frequency`` [Hz] from negative (backward) to positive (forward), and the
    amplitude of the circular component at each, in the signal's units."""

    frequency: np.ndarray
    amplitude: np.ndarray

    def at(self, f: float) -> float:
        """Amplitude on the bin nearest ``f`` [Hz]."""
        return float(self.amplitude[int(np.argmin(np.abs(self.frequency - f)))])


def full_spectrum(z: np.ndarray, dt: float, window: str = "hann", detrend: bool = True) -> FullSpectrum:
    """Full spectrum of the complex signal ``z`` sampled every ``dt`` [s].

    ``window="rect"``: exact for components on bins (a record of whole
    periods); ``"hann"`` (periodic Hann, amplitude-corrected: a component on
    a bin reads its amplitude; leakage to the neighbouring bins only).
    ``detrend`` removes the mean (the orbit's centre) first.
    """
    z = np.asarray(z, dtype=complex)
    n = z.size
    if n < 4:
        raise ValueError("need at least 4 samples for a spectrum")
    if not dt > 0:
        raise ValueError(f"dt must be > 0, got {dt!r}")
    if detrend:
        z = z - z.mean()
    if window == "rect":
        w = np.ones(n)
    elif window == "hann":
        w = 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(n) / n)
    else:
        raise ValueError(f"window must be 'rect' or 'hann', got {window!r}")
    amp = np.abs(np.fft.fftshift(np.fft.fft(z * w))) / w.sum()
    freq = np.fft.fftshift(np.fft.fftfreq(n, d=dt))
    return FullSpectrum(frequency=freq, amplitude=amp)


@dataclass(frozen=True)
class ShortTimeSpectra:
    """``amplitude[i, j]``: window ``i`` centred at ``time[i]`` [s], frequency ``frequency[j]`` [Hz]
    (negative: backward whirl)."""

    time: np.ndarray
    frequency: np.ndarray
    amplitude: np.ndarray


def short_time_full_spectra(z: np.ndarray, dt: float, nperseg: int, step: int | None = None, window: str = "hann") -> ShortTimeSpectra:
    """Full spectra of consecutive windows of ``nperseg`` samples, ``step`` apart (default half a window)."""
    z = np.asarray(z, dtype=complex)
    nperseg = int(nperseg)
    step = int(step or max(nperseg // 2, 1))
    if nperseg < 4 or nperseg > z.size:
        raise ValueError(f"nperseg must lie in 4..{z.size}, got {nperseg}")
    starts = np.arange(0, z.size - nperseg + 1, step)
    rows = [full_spectrum(z[i : i + nperseg], dt, window=window).amplitude for i in starts]
    freq = np.fft.fftshift(np.fft.fftfreq(nperseg, d=dt))
    return ShortTimeSpectra(time=(starts + 0.5 * (nperseg - 1)) * dt, frequency=freq, amplitude=np.array(rows))
