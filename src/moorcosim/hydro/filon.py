"""Integrals along the hull of station data times a wave phase, int f(x) e^{i kappa x} dx.

Strip integration (thesis eq. 2.65-2.72) multiplies sectional quantities that vary slowly along
the ship by incident-wave phases e^{i k x cos(beta)} that, in short waves, oscillate many times
between stations (lambda/L = 0.01 means a 3 m wave on 8 m station spacing). Filon's idea: take
f linear between stations and integrate the product with the exponential exactly, so the
result does not alias however short the wave.
"""

from __future__ import annotations

import numpy as np


def phase_integrals(theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(int_0^1 e^{i theta t} dt, int_0^1 t e^{i theta t} dt), with series for small theta."""
    th = np.asarray(theta, dtype=float)
    small = np.abs(th) < 1e-3
    ths = np.where(small, 1.0, th)
    e = np.exp(1j * ths)
    phi0 = np.where(small, 1 + 0.5j * th - th**2 / 6 - 1j * th**3 / 24, (e - 1) / (1j * ths))
    phi1 = np.where(small, 0.5 + 1j * th / 3 - th**2 / 8 - 1j * th**3 / 30,
                    (e * (1 - 1j * ths) - 1) / ths**2)
    return phi0, phi1


def filon_weights(x: np.ndarray, kappa: np.ndarray) -> np.ndarray:
    """Weights w[..., i] with int_{x_0}^{x_n} f(x) e^{i kappa x} dx = sum_i w[..., i] f(x_i).

    ``x`` (n,) increasing station positions; ``kappa`` any shape. f is linear between stations.
    Returns an array of shape kappa.shape + (n,).
    """
    x = np.asarray(x, dtype=float)
    kap = np.asarray(kappa, dtype=float)[..., None]
    h = np.diff(x)  # (n-1,)
    phi0, phi1 = phase_integrals(kap * h)  # (..., n-1)
    start = np.exp(1j * kap * x[:-1]) * h  # (..., n-1)
    w = np.zeros(kap.shape[:-1] + (x.shape[0],), dtype=complex)
    w[..., :-1] += start * (phi0 - phi1)
    w[..., 1:] += start * phi1
    return w
