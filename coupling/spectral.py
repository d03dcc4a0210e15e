r"""One-sided power spectral densities on a frequency grid: the one quadrature of the project.

A PSD ``S(omega)`` is **one-sided**, in (unit)^2/(rad/s): the variance is
:math:`\int_0^\infty S\,d\omega`. Every integral over a sampled PSD in carbody (RMS values,
weighted RMS, Sperling and EN 12299 indices, per-mode shares, tuning objectives) is the sum
:math:`\sum_k S_k\,\Delta\omega_k` with the line widths of :func:`line_widths`, through
:func:`rms_from_psd` or the same widths: each sample stands for the cell around it, bounded
half-way to its neighbours, the two end cells symmetric about their sample. On carbody's ride
grid (``lines`` equal intervals over the band, one line at each interval's midpoint, as Wang et
al. 2022 samples it) every width is the interval and the sum is the midpoint rule over exactly
the band, second order in the spacing. (A trapezoid sum on the same samples would leave out
half a cell at each end: 0.1-0.35 % of the variance of a carbody acceleration on the German
track, whose acceleration PSD is still large at 0.3 Hz.)

Two spectral conventions, :data:`PSD_CONVENTIONS`, name how a line of the grid is turned into a
sine (Wang et al. 2022, eq. (22), :math:`a_k^2 = c\,S_k\,\Delta\omega_k`):

- ``"physical"``, c = 2: a one-sided S puts the variance :math:`S\Delta\omega` into the line
  and a sine of amplitude a has variance :math:`a^2/2`;
- ``"paper"``, c = 4, as Wang et al. 2022 prints it (right for a two-sided PSD only): the lines
  carry twice the variance, so the RMS is :math:`\sqrt 2` times the physical one.
"""

import numpy as np

__all__ = ["PSD_CONVENTIONS", "frequency_grid", "line_amplitudes", "line_widths", "rms_from_psd",
           "track_input_psd"]

# a_k^2 = c S(omega_k) d omega_k: 2 for a one-sided PSD, 4 as printed in Wang et al. 2022
# eq. (22) (right only for a two-sided PSD S_2 = S / 2).
PSD_CONVENTIONS = {"physical": 2.0, "paper": 4.0}


def _convention(convention):
    if convention not in PSD_CONVENTIONS:
        raise ValueError(
            f"unknown convention {convention!r}; allowed: {tuple(PSD_CONVENTIONS)}"
        )
    return PSD_CONVENTIONS[convention]


def check_grid(omega, strict=False):
    """Validated frequency grid: 1-D, at least 2 points, finite, strictly increasing.

    Parameters
    ----------
    omega : (n,) array_like, rad/s
    strict : bool
        Require omega > 0 (True) or omega >= 0 (False).

    Returns
    -------
    omega : (n,) float ndarray
    """
    omega = np.asarray(omega, dtype=float)
    if omega.ndim != 1 or omega.size < 2:
        raise ValueError(
            f"omega must be a 1-D grid of at least 2 frequencies (rad/s) spanning the band, "
            f"got shape {omega.shape}"
        )
    if not np.all(np.isfinite(omega)):
        raise ValueError(f"omega (rad/s) must be finite, got {omega[~np.isfinite(omega)][:3]}")
    bad = omega <= 0.0 if strict else omega < 0.0
    if np.any(bad):
        rule = "> 0 (F(f)/f is undefined at 0)" if strict else ">= 0"
        raise ValueError(f"omega (rad/s) must be {rule}, got {omega[bad].min()!r}")
    step = np.diff(omega)
    if np.any(step <= 0.0):
        i = int(np.argmax(step <= 0.0))
        raise ValueError(
            f"omega must be strictly increasing, got omega[{i}] = {omega[i]!r} >= "
            f"omega[{i + 1}] = {omega[i + 1]!r}"
        )
    return omega


def check_spectrum(omega, psd, strict=False):
    """Validated ``(omega, psd)``: a grid of :func:`check_grid` and a PSD >= 0 on it.

    ``psd`` has shape (n,) or (n, m) (m spectra on the same grid).
    """
    omega = check_grid(omega, strict)
    psd = np.asarray(psd, dtype=float)
    if psd.ndim not in (1, 2) or psd.shape[0] != omega.shape[0]:
        raise ValueError(
            f"psd must have the shape of omega {omega.shape} (or (n, m) for m spectra), "
            f"got {psd.shape}"
        )
    if not np.all(np.isfinite(psd)) or np.any(psd < 0.0):
        i = np.unravel_index(int(np.argmax(~(psd >= 0.0))), psd.shape)
        index = i[0] if psd.ndim == 1 else i
        raise ValueError(
            f"psd must be finite and >= 0 ((unit)^2/(rad/s)), psd[{index}] = {psd[i]!r}"
        )
    return omega, psd


def line_widths(omega):
    r"""Width :math:`\Delta\omega_k` of the cell each sample of the grid stands for.

    Cells are bounded half-way between neighbouring samples; the first and last cells are
    symmetric about their sample. For equal intervals with the samples at their midpoints
    (:func:`frequency_grid`) every width is the interval, and
    :math:`\sum_k w_k g_k` is the midpoint rule over the band. The widths are also the line
    widths of the discrete Sperling form (Wang et al. 2022, eq. (22)).

    Parameters
    ----------
    omega : (n,) array_like, rad/s, strictly increasing, n >= 2

    Returns
    -------
    w : (n,) float ndarray, rad/s
    """
    omega = check_grid(omega)
    step = np.diff(omega)
    return np.concatenate([step[:1], (step[1:] + step[:-1]) / 2.0, step[-1:]])


def rms_from_psd(omega, psd, convention="physical"):
    r"""RMS of a one-sided PSD, :math:`\sqrt{(c/2) \sum_k S_k \Delta\omega_k}`.

    The widths :math:`\Delta\omega_k` are those of :func:`line_widths`.

    Parameters
    ----------
    omega : (n,) array_like, rad/s, strictly increasing, >= 0
    psd : (n,) or (n, m) array_like, (unit)^2/(rad/s), >= 0
    convention : {"physical", "paper"}
        ``"paper"`` (c = 4) is the RMS :math:`\sqrt{\sum_k a_k^2/2}` of Wang et al. 2022's
        lines, :math:`\sqrt 2` times the ``"physical"`` (c = 2) value.

    Returns
    -------
    rms : float, or (m,) float ndarray for (n, m) spectra; unit of the PSD's square root
    """
    c = _convention(convention)
    omega, psd = check_spectrum(omega, psd)
    w = line_widths(omega)
    # an element-wise sum, not a BLAS dot: the same bits whatever the BLAS threads
    variance = 0.5 * c * np.sum((w if psd.ndim == 1 else w[:, None]) * psd, axis=0)
    return float(np.sqrt(variance)) if psd.ndim == 1 else np.sqrt(variance)


def line_amplitudes(omega, psd, convention="physical"):
    r"""Amplitudes :math:`\sqrt{c S_k \Delta\omega_k}` of the sines that stand for the lines.

    Wang et al. 2022's eq. (22) with the widths of :func:`line_widths`; :math:`\sum_k a_k^2/2`
    is the square of :func:`rms_from_psd` in the same convention.

    Parameters
    ----------
    omega : (n,) array_like, rad/s
    psd : (n,) or (n, m) array_like, (unit)^2/(rad/s)
    convention : {"physical", "paper"}

    Returns
    -------
    a : float ndarray, shape of ``psd``, unit of the PSD's square root
    """
    c = _convention(convention)
    omega, psd = check_spectrum(omega, psd)
    w = line_widths(omega)
    return np.sqrt(c * psd * (w if psd.ndim == 1 else w[:, None]))


def frequency_grid(band_hz, lines):
    """Midpoints (rad/s) of ``lines`` equal intervals over ``band_hz`` and the spacing."""
    low, high = 2 * np.pi * np.asarray(band_hz, float)
    if not 0.0 < low < high:
        raise ValueError(f"band_hz must be [low, high] with 0 < low < high, got {band_hz}")
    if lines < 1:
        raise ValueError(f"lines must be >= 1, got {lines}")
    d_omega = (high - low) / lines
    return low + d_omega * (np.arange(lines) + 0.5), d_omega


def track_input_psd(spectrum, omega, speed, convention="physical"):
    """Temporal track PSD at the first wheelset, m^2/(rad/s), in the chosen convention.

    ``"paper"``: 2 pi times the physical one (Wang et al. 2022 as printed, docs/papers.md).
    ``spectrum`` is a coupling.track.TrackSpectrum; ``speed`` in m/s.
    """
    if convention not in PSD_CONVENTIONS:
        raise ValueError(f"convention must be one of {tuple(PSD_CONVENTIONS)}, got "
                         f"{convention!r}")
    psd = spectrum.temporal_psd(omega, speed)
    return 2.0 * np.pi * psd if convention == "paper" else psd
