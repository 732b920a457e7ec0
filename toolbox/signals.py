"""Signal processing of outputs: the EN 1990 A2 frequency range for deck accelerations.

EN 1990:2002+A1 A2.4.4.2.1 (4): peak deck acceleration is assessed with the frequencies up to
the greater of 30 Hz, 1.5 n0 and n3 (n3 = third natural frequency of the member). The rigid
segment model also carries high-frequency content (segment switching of the moving loads,
stiff link modes) that a continuous girder does not; the filtered peak is the design value.
"""
from __future__ import annotations

import numpy as np


def en1990_cutoff(n0: float, n3: float | None = None) -> float:
    """Upper frequency [Hz] of EN 1990 A2.4.4.2.1(4): max(30 Hz, 1.5 n0, n3); n3 = 9 n0 if not given
    (third vertical bending mode of a simply supported Euler-Bernoulli span)."""
    return max(30.0, 1.5 * n0, 9.0 * n0 if n3 is None else n3)


def lowpass(signal: np.ndarray, dt: float, cutoff: float, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth low-pass (scipy filtfilt) along axis 0; the signal unchanged if the
    cutoff is at or above the Nyquist frequency or the signal is too short to filter."""
    from scipy.signal import butter, sosfiltfilt

    nyquist = 0.5 / dt
    x = np.asarray(signal, dtype=float)
    if cutoff >= nyquist or x.shape[0] < 4 * (order + 1):
        return x.copy()
    sos = butter(order, cutoff / nyquist, output="sos")
    return sosfiltfilt(sos, x, axis=0)
