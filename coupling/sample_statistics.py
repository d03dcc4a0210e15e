r"""Statistics of sampled random series: standard errors of an RMS, batch means, periodogram.

For a stationary Gaussian zero-mean process of one-sided PSD S (rad/s) the sample mean square
over a duration T has variance :math:`(2\pi/T)\int_0^\infty S^2\,d\omega` (Bendat & Piersol,
*Random Data*, 4th ed., 2010, section 8.2), hence :func:`rms_relative_error` and
:func:`required_duration`; a series that is not Gaussian or not linear in its input gets its
error by batch means (:func:`batch_means_error`, and :func:`ratio_batch_error` for the ratio of
two series on one input). :func:`periodogram` is the raw one-sided FFT periodogram.
Used by :mod:`coupling.realisation`; tested in tests/test_realisation.py.
"""

import numpy as np

from .spectral import check_spectrum, line_widths

__all__ = ["batch_means_error", "periodogram", "ratio_batch_error", "required_duration",
           "rms_relative_error"]


def rms_relative_error(omega, psd, duration):
    r"""Relative standard error of the sample RMS of a Gaussian process over ``duration``.

    .. math:: \varepsilon = \frac{\sqrt{2\pi \int_0^\infty S^2\,d\omega / T}}
              {2 \int_0^\infty S\,d\omega}

    (module docstring), both integrals by the line widths of :func:`coupling.spectral.line_widths`.

    Parameters
    ----------
    omega : (n,) array_like, rad/s
    psd : (n,) or (n, m) array_like, (unit)^2/(rad/s), one-sided
    duration : float, s

    Returns
    -------
    float or (m,) float ndarray, dimensionless
    """
    omega, psd = check_spectrum(omega, psd)
    if not duration > 0.0:
        raise ValueError(f"duration must be > 0 s, got {duration!r}")
    w = line_widths(omega) if psd.ndim == 1 else line_widths(omega)[:, None]
    return np.sqrt(2.0 * np.pi * np.sum(w * psd**2, axis=0) / duration) / (
        2.0 * np.sum(w * psd, axis=0))


def required_duration(omega, psd, target_error=0.02):
    """Duration (s) at which :func:`rms_relative_error` equals ``target_error``; largest of m."""
    if not 0.0 < target_error < 1.0:
        raise ValueError(f"target_error must be in (0, 1), got {target_error!r}")
    return float(np.max(rms_relative_error(omega, psd, 1.0) ** 2 / target_error**2))


def batch_means_error(y, batches=10):
    """Relative standard error of the RMS of each column of ``y`` by batch means.

    The series is cut into ``batches`` contiguous batches, each much longer than the
    correlation time; their mean squares ``m_j`` give the standard error
    ``std(m_j) / sqrt(batches)`` of the mean square, halved for the RMS.

    Parameters
    ----------
    y : (n_t,) or (n_t, m) float
    batches : int, >= 2

    Returns
    -------
    float or (m,) float ndarray, dimensionless
    """
    y = np.asarray(y, dtype=float)
    if isinstance(batches, bool) or int(batches) != batches or not 2 <= batches <= len(y):
        raise ValueError(f"batches must be an integer from 2 to len(y) = {len(y)}, got "
                         f"{batches!r}")
    n = len(y) // int(batches) * int(batches)
    m = np.mean(y[:n].reshape(int(batches), -1, *y.shape[1:]) ** 2, axis=1)
    return np.std(m, axis=0, ddof=1) / np.sqrt(batches) / (2.0 * np.mean(m, axis=0))


def ratio_batch_error(y, y_reference, batches=10):
    """Relative standard error of ``rms(y) / rms(y_reference)`` by batch means.

    Both series are cut into the same ``batches``; the ratios ``r_j`` of their batch mean
    squares give the standard error ``std(r_j) / sqrt(batches)`` of the mean-square ratio,
    halved for the RMS ratio. Arguments as :func:`batch_means_error`, same shapes.
    """
    y, y_reference = np.asarray(y, dtype=float), np.asarray(y_reference, dtype=float)
    if y.shape != y_reference.shape:
        raise ValueError(f"y_reference: expected shape {y.shape} (as y), got "
                         f"{y_reference.shape}")
    batch_means_error(y, batches)  # checks batches
    n = len(y) // int(batches) * int(batches)

    def batch_ms(z):
        return np.mean(z[:n].reshape(int(batches), -1, *z.shape[1:]) ** 2, axis=1)

    r = batch_ms(y) / batch_ms(y_reference)
    return np.std(r, axis=0, ddof=1) / np.sqrt(batches) / (2.0 * np.mean(r, axis=0))


def periodogram(y, dt):
    r"""One-sided FFT periodogram of a sampled series.

    :math:`S_k = |Y_k|^2 dt / (\pi N)` at :math:`\omega_k = 2\pi k / (N dt)`,
    k = 1 .. ceil(N/2) - 1.

    Its line-width sum is the mean square of ``y`` without the mean and the Nyquist line
    (Parseval); no window, no averaging: a weighted sum over it (RMS, Sperling's ``"rms"`` form)
    is as accurate as the series.

    Parameters
    ----------
    y : (n_t,) or (n_t, m) float
    dt : float, s

    Returns
    -------
    omega : (n_k,) float ndarray, rad/s
    psd : (n_k,) or (n_k, m) float ndarray, (unit)^2/(rad/s)
    """
    y = np.asarray(y, dtype=float)
    N = len(y)
    k = np.arange(1, (N + 1) // 2)
    Y = np.fft.rfft(y, axis=0)[k]
    return k * 2.0 * np.pi / (N * dt), np.abs(Y) ** 2 * dt / (np.pi * N)
