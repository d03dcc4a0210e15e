r"""Seeded random vertical track profiles of a one-sided spectrum (spectral synthesis).

:func:`track_realisation` sums cosines on the wavenumber grid of
:func:`realisation_wavenumbers` by one inverse real FFT; ``spectrum`` is any object with a
one-sided ``psd(Omega)`` in m^2/(rad/m) (coupling.track.TrackSpectrum).

Validation (tests/test_track.py): realisation variance equal to the discrete PSD sum to 1e-12
(Parseval), converging to the band integral with order 3; Gaussian periodograms within 5
standard errors of the PSD; a band-limited profile keeps exactly the band's components.
"""

import numpy as np

from .checks import positive_value

__all__ = ["REALISATION_METHODS", "realisation_wavenumbers", "track_realisation"]

REALISATION_METHODS = ("random_phase", "gaussian")


def realisation_wavenumbers(length, dx):
    r"""Wavenumbers represented by :func:`track_realisation`, rad/m.

    :math:`\Omega_k = k\,\Delta\Omega`, :math:`\Delta\Omega = 2\pi/(N\,dx)`,
    :math:`k = 1 .. \lceil N/2 \rceil - 1`, with :math:`N = \lfloor length/dx \rfloor`
    samples: from :math:`2\pi/length` to just below the Nyquist wavenumber :math:`\pi/dx`
    (the Nyquist term itself is left out; its sampled variance would depend on its phase).

    Returns
    -------
    Omega : (n_k,) float ndarray, rad/m
    dOmega : float, rad/m
    """
    _, Omega, dOmega = _grid(length, dx)
    return Omega, dOmega


def _grid(length, dx):
    length, dx = positive_value("length", length), positive_value("dx", dx)
    n = int(np.floor(length / dx * (1 + 1e-12)))  # 1e-12: 100 / 0.1 is 999.99... in floats
    if n < 4:
        raise ValueError(f"length / dx must give at least 4 samples, got {length} / {dx}")
    dOmega = 2.0 * np.pi / (n * dx)
    return n, dOmega * np.arange(1, (n + 1) // 2), dOmega


def track_realisation(spectrum, length, dx, seed, method="random_phase", band=None):
    r"""Seeded random vertical profile with the given one-sided PSD (spectral synthesis).

    .. math:: z(x) = \sum_k a_k \cos(\Omega_k x + \varphi_k)

    on the grid of :func:`realisation_wavenumbers`, summed by one inverse real FFT, so the
    profile is periodic with period :math:`N\,dx`. ``"random_phase"`` (Shinozuka & Deodatis
    1991): :math:`a_k = \sqrt{2 S(\Omega_k)\Delta\Omega}`, :math:`\varphi_k` uniform, so the
    sample variance is exactly :math:`\sum_k S(\Omega_k)\Delta\Omega` for every seed.
    ``"gaussian"``: complex Gaussian coefficients with :math:`E[a_k^2] = 2 S \Delta\Omega`, an
    exactly Gaussian periodic process whose periodogram scatters as :math:`\chi^2_2/2`.

    Parameters
    ----------
    spectrum : TrackSpectrum
    length : float, m
    dx : float, m
        Sample spacing; resolves wavenumbers up to :math:`\pi/dx`.
    seed : int or numpy.random.Generator
    method : {"random_phase", "gaussian"}
    band : (2,) float, rad/m, optional
        Keep only the wavenumbers in ``[low, high]`` (e.g. those a response band in Hz sees at a
        speed: ``2 pi f / v``); the random draws do not depend on it.

    Returns
    -------
    x : (N,) float ndarray, m
        ``dx * arange(N)``.
    profile : (N,) float ndarray, m
        Zero mean (no component at :math:`\Omega = 0`).
    """
    if method not in REALISATION_METHODS:
        raise ValueError(f"unknown method {method!r}; allowed: {REALISATION_METHODS}")
    n, Omega, dOmega = _grid(length, dx)
    rng = np.random.default_rng(seed)
    power = spectrum.psd(Omega) * dOmega  # variance of each component, m^2
    if band is not None:
        low, high = (float(b) for b in band)
        if not 0.0 <= low < high:
            raise ValueError(f"band must be [low, high] with 0 <= low < high rad/m, got {band!r}")
        power = np.where((Omega >= low) & (Omega <= high), power, 0.0)
    if method == "random_phase":
        coefficient = np.sqrt(2.0 * power) * np.exp(2j * np.pi * rng.random(Omega.size))
    else:
        g = rng.standard_normal((2, Omega.size))
        coefficient = np.sqrt(power) * (g[0] + 1j * g[1])
    X = np.zeros(n // 2 + 1, dtype=complex)
    X[1 : Omega.size + 1] = 0.5 * n * coefficient  # irfft sums Re(X_k e^{i..}) * 2 / n
    return dx * np.arange(n), np.fft.irfft(X, n)
