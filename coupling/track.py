r"""Vertical track irregularity spectra and their shaping filters.

Convention (the package's only one; docs/track.md): wavenumber ``Omega`` in rad/m, angular
frequency ``omega = v Omega`` in rad/s; every PSD is **one-sided**,
:math:`\sigma^2 = \int_0^\infty S(\Omega)\,d\Omega` with S in m^2/(rad/m), and at speed v (m/s)
:math:`S(\omega) = S(\omega/v)/v` in m^2/(rad/s), with the same variance. Two-sided is half of
it; per Hz (or per cycle/m) is :math:`2\pi` times it.

The rational spectra are :math:`S = C / ((\Omega^2 + a^2)(\Omega^2 + b^2))`:

- German high-speed track, low / high interference (ORE B176; Wang et al. 2022 eq. (39),
  misprinted):
  :math:`C = A_v \Omega_c^2`, :math:`a = \Omega_r = 0.0206`, :math:`b = \Omega_c = 0.8246`
  rad/m, :math:`A_v = 4.032\times10^{-7}` / :math:`1.080\times10^{-6}` m rad, taken as
  one-sided per rad/m (GENSYS tabulates ORE B176 per cycle/m as exactly :math:`2\pi` times this
  formula: a change of units only). A source calling it two-sided means twice this.
- FRA classes 1-6, vertical profile (Hamid et al. 1983, DOT/FRA/ORD-83/03.1; Garg & Dukkipati
  1984): :math:`C = k A_v \Omega_c^2`, ``k = 0.25``, :math:`b = \Omega_c = 0.8245` rad/m,
  ``A_v`` from cm^2 rad/m, and ``a = 0``: infinite variance. ``Omega_r > 0`` gives Khadanga and
  Lee's finite-variance form, which has a stable shaping filter.
- ``"table"``: user values, log-log interpolation; no rational form.

Validation (tests/test_track.py): hand-evaluated values to 4 eps; band variances in space and
time equal (quadrature vs closed form, 1e-11); shaping filter :math:`|H|^2/\pi` equal to the
temporal PSD to 1e-12 and its Lyapunov variance to the closed form.
Random profiles of these spectra: :mod:`coupling.track_realisation`.
"""

import difflib
from dataclasses import dataclass

import numpy as np

from .checks import positive_value

__all__ = [
    "SPECTRUM_NAMES", "TrackSpectrum", "fra_spectrum", "german_spectrum", "shaping_filter",
    "table_spectrum", "track_spectrum"
]

CM2 = 1e-4  # m^2 per cm^2
GERMAN_OMEGA_C = 0.8246  # rad/m, ORE B176
GERMAN_OMEGA_R = 0.0206  # rad/m, ORE B176
GERMAN_A_V = {"low": 4.032e-7, "high": 1.080e-6}  # m rad, ORE B176
FRA_OMEGA_C = 0.8245  # rad/m, all classes (Hamid et al. 1983)
FRA_K = 0.25
FRA_A_V_CM2 = (1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339)  # cm^2 rad/m, classes 1..6
SPECTRUM_NAMES = ("german_low", "german_high") + tuple(f"fra_{i}" for i in range(1, 7))
KINDS = ("german_low", "german_high", "fra", "table")


def _nonnegative_array(name, values):
    values = np.asarray(values, dtype=float)
    if not np.all(np.isfinite(values)) or np.any(values < 0):
        raise ValueError(f"{name} must be finite and >= 0 (one-sided), got {values!r}")
    return values


@dataclass(frozen=True)
class TrackSpectrum:
    """Immutable description of a one-sided vertical track irregularity spectrum.

    Attributes
    ----------
    kind : {"german_low", "german_high", "fra", "table"}
    A_v : float, m rad
        Roughness coefficient (FRA values converted from cm^2 rad/m).
    Omega_c, Omega_r : float, rad/m
        Upper and lower cut-off wavenumbers; ``Omega_r = 0`` for the plain FRA form.
    k : float
        Factor of the FRA form (1 for German).
    fra_class : int or None
        FRA track class 1..6, for reference.
    table_wavenumber, table_psd : tuple of float, rad/m and m^2/(rad/m)
        ``kind="table"`` only: strictly increasing positive wavenumbers, positive values.
    extrapolate : {"error", "zero"}
        Outside the table: raise ValueError, or treat the PSD as 0.
    """

    kind: str
    A_v: float = 0.0
    Omega_c: float = 0.0
    Omega_r: float = 0.0
    k: float = 1.0
    fra_class: int | None = None
    table_wavenumber: tuple = ()
    table_psd: tuple = ()
    extrapolate: str = "error"

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ValueError(f"unknown spectrum kind {self.kind!r}; allowed: {KINDS}")
        if self.kind == "table":
            _check_table(self.table_wavenumber, self.table_psd)
            for name in ("table_wavenumber", "table_psd"):  # hashable, immutable copies
                object.__setattr__(
                    self, name, tuple(np.asarray(getattr(self, name), float).tolist())
                )
            if self.extrapolate not in ("error", "zero"):
                raise ValueError(f"extrapolate must be 'error' or 'zero', got {self.extrapolate!r}")
            return
        for name in ("A_v", "Omega_c", "k"):
            positive_value(name, getattr(self, name))
        allowed = "0 <= Omega_r" if self.kind == "fra" else "0 < Omega_r"
        if not (0.0 <= self.Omega_r < self.Omega_c) or (self.kind != "fra" and self.Omega_r == 0):
            raise ValueError(
                f"{self.kind} spectrum needs {allowed} < Omega_c = {self.Omega_c} rad/m, "
                f"got Omega_r = {self.Omega_r!r}"
            )

    def _rational(self):
        r"""``(C, a, b)`` of :math:`S = C / ((\Omega^2 + a^2)(\Omega^2 + b^2))`, SI."""
        return self.k * self.A_v * self.Omega_c**2, self.Omega_r, self.Omega_c

    def psd(self, wavenumber):
        r"""One-sided spatial PSD :math:`S(\Omega)`.

        Parameters
        ----------
        wavenumber : (n,) array_like, rad/m
            Finite, >= 0.

        Returns
        -------
        S : (n,) float ndarray, m^2/(rad/m)
            Same shape as ``wavenumber``; ``inf`` at 0 for the plain FRA form.
        """
        Omega = _nonnegative_array("wavenumber", wavenumber)
        if self.kind == "table":
            return _table_psd(self, Omega)
        C, a, b = self._rational()
        with np.errstate(divide="ignore"):
            return C / ((Omega**2 + a**2) * (Omega**2 + b**2))

    def temporal_psd(self, omega, speed):
        r"""One-sided temporal PSD :math:`S(\omega) = S(\Omega = \omega / v) / v`.

        Parameters
        ----------
        omega : (n,) array_like, rad/s
            Finite, >= 0.
        speed : float, m/s

        Returns
        -------
        S : (n,) float ndarray, m^2/(rad/s)
        """
        speed = positive_value("speed", speed)
        return self.psd(_nonnegative_array("omega", omega) / speed) / speed

    def band_variance(self, lo, hi):
        r"""Variance :math:`\int_{lo}^{hi} S(\Omega)\,d\Omega` in closed form, m^2.

        Rational forms: the antiderivative of :math:`1/((\Omega^2+a^2)(\Omega^2+b^2))` is
        :math:`(\arctan(\Omega/a)/a - \arctan(\Omega/b)/b)/(b^2 - a^2)` (for ``a = 0``:
        :math:`-(1/\Omega + \arctan(\Omega/b)/b)/b^2`), differences of arctangents taken as one
        ``arctan2`` to keep digits. Tables: exact integral of the log-log interpolant. The
        temporal variance over :math:`[v\,lo, v\,hi]` rad/s is the same number.

        Parameters
        ----------
        lo, hi : float, rad/m
            ``0 <= lo <= hi``; ``hi`` may be ``inf`` for rational forms.
        """
        lo, hi = float(lo), float(hi)
        if not (0.0 <= lo <= hi) or np.isnan(hi) or np.isinf(lo):
            raise ValueError(f"band must satisfy 0 <= lo <= hi, got [{lo!r}, {hi!r}]")
        if self.kind == "table":
            return _table_band_variance(self, lo, hi)
        C, a, b = self._rational()
        if a == 0.0:
            if lo == 0.0:
                return np.inf
            inverse = 1.0 / lo - 1.0 / hi  # exact 0 at hi = inf as well
            return C / b**2 * (inverse - _arctan_difference(lo / b, hi / b) / b)
        upper = _arctan_difference(lo / a, hi / a) / a - _arctan_difference(lo / b, hi / b) / b
        return C * upper / (b**2 - a**2)


def _arctan_difference(u1, u2):
    """``arctan(u2) - arctan(u1)`` for ``0 <= u1 <= u2 <= inf`` without cancellation."""
    if np.isinf(u2):
        return np.arctan2(1.0, u1)
    return np.arctan2(u2 - u1, 1.0 + u1 * u2)


def _check_table(wavenumber, psd):
    Omega, S = np.asarray(wavenumber, dtype=float), np.asarray(psd, dtype=float)
    if Omega.ndim != 1 or S.shape != Omega.shape or Omega.size < 2:
        raise ValueError(
            f"table needs two 1-D arrays of equal length >= 2, got shapes {Omega.shape} "
            f"(wavenumber) and {S.shape} (psd)"
        )
    for name, values in (("wavenumber", Omega), ("psd", S)):
        if not np.all(np.isfinite(values)) or np.any(values <= 0):
            raise ValueError(f"table {name} must be finite and positive, got {values!r}")
    if np.any(np.diff(Omega) <= 0):
        raise ValueError(f"table wavenumber must be strictly increasing, got {Omega!r}")


def _table_psd(spectrum, Omega):
    grid, values = np.log(spectrum.table_wavenumber), np.log(spectrum.table_psd)
    first, last = spectrum.table_wavenumber[0], spectrum.table_wavenumber[-1]
    outside = (Omega < first) | (Omega > last)
    if np.any(outside) and spectrum.extrapolate == "error":
        bad = Omega[outside]
        worst = float(bad.min() if np.any(bad < first) else bad.max())
        raise ValueError(
            f"wavenumber {worst!r} rad/m outside the table range [{first}, {last}] rad/m; "
            "pass extrapolate='zero' to treat it as 0"
        )
    with np.errstate(divide="ignore"):
        inside = np.exp(np.interp(np.log(np.where(outside, first, Omega)), grid, values))
    return np.where(outside, 0.0, inside)


def _table_band_variance(spectrum, lo, hi):
    r"""Exact integral of the piecewise power law :math:`S_i (\Omega / \Omega_i)^{p_i}`."""
    Omega, S = np.array(spectrum.table_wavenumber), np.array(spectrum.table_psd)
    if spectrum.extrapolate == "error" and (lo < Omega[0] or hi > Omega[-1]):
        raise ValueError(
            f"band [{lo}, {hi}] rad/m outside the table range [{Omega[0]}, {Omega[-1]}] rad/m"
        )
    left, right = np.clip(lo, Omega[:-1], Omega[1:]), np.clip(hi, Omega[:-1], Omega[1:])
    p = np.log(S[1:] / S[:-1]) / np.log(Omega[1:] / Omega[:-1])
    q = p + 1.0
    ratio_hi, ratio_lo = np.log(right / Omega[:-1]), np.log(left / Omega[:-1])
    # (r^q - 1)/q written with expm1 so that q -> 0 (p = -1) tends to log(r) smoothly.
    power_law = (np.expm1(q * ratio_hi) - np.expm1(q * ratio_lo)) / np.where(q == 0.0, 1.0, q)
    term = np.where(q == 0.0, ratio_hi - ratio_lo, power_law)
    return float(np.sum(S[:-1] * Omega[:-1] * term))


def german_spectrum(level):
    """German high-speed track spectrum, ``level`` "low" or "high" interference (ORE B176).

    Wang et al. 2022 (section 4) uses ``"low"``.
    """
    if level not in GERMAN_A_V:
        raise ValueError(f"German spectrum level must be 'low' or 'high', got {level!r}")
    return TrackSpectrum(f"german_{level}", GERMAN_A_V[level], GERMAN_OMEGA_C, GERMAN_OMEGA_R)


def fra_spectrum(track_class, Omega_r=0.0, k=FRA_K):
    """FRA vertical-profile spectrum for track class 1 (worst) to 6 (best).

    Parameters
    ----------
    track_class : int
        1..6 (Hamid et al. 1983; the FRA's classes 7-9 have no published spectrum).
    Omega_r : float, rad/m
        0 for the published form; a positive value (e.g. the German 0.0206) gives Khadanga and Lee's
        finite-variance form, needed by :func:`shaping_filter`.
    k : float
        0.25 in the published form; Khadanga and Lee prints no factor (k = 1).
    """
    if isinstance(track_class, bool) or track_class not in range(1, 7):
        raise ValueError(f"FRA track class must be an integer 1..6, got {track_class!r}")
    A_v = FRA_A_V_CM2[track_class - 1] * CM2
    return TrackSpectrum("fra", A_v, FRA_OMEGA_C, float(Omega_r), float(k), track_class)


def table_spectrum(wavenumber, psd, extrapolate="error"):
    """Spectrum from a user table (rad/m, m^2/(rad/m)), log-log interpolation inside.

    Parameters
    ----------
    wavenumber : (n,) array_like, rad/m
        Strictly increasing, positive, finite, n >= 2.
    psd : (n,) array_like, m^2/(rad/m)
        Positive, finite, one-sided.
    extrapolate : {"error", "zero"}
        Outside the table range: raise ValueError (default) or return 0.
    """
    return TrackSpectrum(
        "table", table_wavenumber=wavenumber, table_psd=psd, extrapolate=extrapolate
    )


def track_spectrum(name, **kw):
    """Spectrum by name: one of :data:`SPECTRUM_NAMES`; ``kw`` go to :func:`fra_spectrum`."""
    if name not in SPECTRUM_NAMES:
        close = difflib.get_close_matches(str(name), SPECTRUM_NAMES, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise ValueError(f"unknown track spectrum {name!r}; allowed: {SPECTRUM_NAMES}{hint}")
    if name.startswith("german_"):
        return german_spectrum(name.removeprefix("german_"), **kw)
    return fra_spectrum(int(name.removeprefix("fra_")), **kw)


def shaping_filter(spectrum, speed=None):
    r"""Stable minimum-phase filter turning unit white noise into the track profile.

    .. math:: H(s) = \frac{\sqrt{\pi C v^3}}{(s + v a)(s + v b)}, \qquad
              S(\omega) = \frac{|H(j\omega)|^2}{\pi}

    for :math:`S = C / ((\Omega^2 + a^2)(\Omega^2 + b^2))`. The input ``w`` is white noise
    of unit intensity, :math:`E[w(t) w(t')] = \delta(t - t')` (one-sided PSD
    :math:`1/\pi`, the covariance a Kalman filter or Lyapunov equation takes as 1). State
    :math:`\xi = [\xi_1, z]`: :math:`\dot\xi_1 = -v a\,\xi_1 + \sqrt{\pi C v^3}\,w`,
    :math:`\dot z = -v b\,z + \xi_1`; so ``C = [0, 1]`` gives the profile z (m) and
    ``[1, -v b]`` its rate (m/s). Without ``speed`` the same filter in distance: ``v = 1``,
    ``s`` in rad/m and ``w(x)`` with :math:`E[w(x) w(x')] = \delta(x - x')`.

    Khadanga and Lee (section III-D) builds this second-order filter for its
    FRA-class-6 input; the plain FRA form has a pole at 0 and raises here.

    Parameters
    ----------
    spectrum : TrackSpectrum
        German, or FRA with ``Omega_r > 0``.
    speed : float, m/s, optional

    Returns
    -------
    A : (2, 2) float ndarray, 1/s (1/m without speed)
    B : (2, 1) float ndarray
    C : (1, 2) float ndarray
    D : (1, 1) float ndarray
    """
    if spectrum.kind == "table":
        raise ValueError("a tabulated spectrum has no rational form, hence no shaping filter")
    C0, a, b = spectrum._rational()
    if a == 0.0:
        raise ValueError(
            "the FRA form k A_v Omega_c^2 / (Omega^2 (Omega^2 + Omega_c^2)) has infinite "
            "variance and no stable shaping filter; use fra_spectrum(n, Omega_r=...) "
            "(e.g. Omega_r=0.0206 rad/m, the form of Khadanga and Lee)"
        )
    v = 1.0 if speed is None else positive_value("speed", speed)
    A = np.array([[-v * a, 0.0], [1.0, -v * b]])
    B = np.array([[np.sqrt(np.pi * C0 * v**3)], [0.0]])
    return A, B, np.array([[0.0, 1.0]]), np.zeros((1, 1))
