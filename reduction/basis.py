"""The modal basis of a reduced carbody: which elastic modes to keep and their damping.

Selection (:func:`select_modes`) keeps the elastic modes, in ascending frequency, that pass every
filter given: a frequency band, label prefixes, then a count. Damping (:func:`modal_damping`)
gives each kept mode a viscous ratio from one of three models:

- ``constant``: the same ratio for every mode;
- ``bands``: a table of ``(up_to_hz, ratio)`` rows, increasing; a mode takes the ratio of the
  first row whose ``up_to_hz`` is at or above its frequency, and the last row's beyond;
- ``rayleigh``: ``C = alpha M + beta K``, so ``zeta = alpha / (2 omega) + beta omega / 2``.
"""

import numpy as np

__all__ = ["DAMPING_KINDS", "select_modes", "modal_damping"]

DAMPING_KINDS = ("constant", "bands", "rayleigh")


def select_modes(frequency_hz, labels=(), n_modes=None, band_hz=None, label_contains=()):
    """Indices of the kept elastic modes.

    Parameters
    ----------
    frequency_hz : (n,) float, Hz
        Elastic frequencies, ascending.
    labels : sequence of str
        One label per mode (needed only with ``label_contains``).
    n_modes : int, optional
        Keep at most this many of the modes that pass the other filters (the lowest).
    band_hz : (2,) float, Hz, optional
        Keep modes with ``low <= f <= high``.
    label_contains : sequence of str
        Keep modes whose label contains one of these, ignoring case (``"vertical bending"``
        keeps ``"1st vertical bending"``, ``"2nd vertical bending"``, ...).

    Returns
    -------
    (n_kept,) int
        Indices into the modes, ascending.
    """
    f = np.asarray(frequency_hz, float)
    keep = np.ones(len(f), bool)
    if band_hz is not None:
        low, high = band_hz
        keep &= (f >= low) & (f <= high)
    if label_contains:
        if len(labels) != len(f):
            raise ValueError(f"selection by label needs one label per mode: {len(labels)} "
                             f"labels for {len(f)} modes")
        wanted = [p.lower() for p in label_contains]
        keep &= np.array([any(p in str(label).lower() for p in wanted) for label in labels],
                         bool)
    index = np.flatnonzero(keep)
    if n_modes is not None:
        if n_modes < 0:
            raise ValueError(f"n_modes must be >= 0, got {n_modes}")
        index = index[:n_modes]
    return index


def modal_damping(omega, kind="constant", ratio=0.02, bands=(), alpha=0.0, beta=0.0):
    """Viscous damping ratio of each mode.

    Parameters
    ----------
    omega : (n,) float, rad/s
    kind : {"constant", "bands", "rayleigh"}
    ratio : float
        ``constant``: the ratio of every mode.
    bands : sequence of (up_to_hz, ratio)
        ``bands``: increasing ``up_to_hz`` (Hz).
    alpha : float, 1/s
        ``rayleigh``: mass-proportional coefficient.
    beta : float, s
        ``rayleigh``: stiffness-proportional coefficient.

    Returns
    -------
    (n,) float
    """
    omega = np.asarray(omega, float)
    if kind == "constant":
        return np.full(omega.shape, float(ratio))
    if kind == "bands":
        if not bands:
            raise ValueError("damping kind 'bands' needs at least one (up_to_hz, ratio) row")
        edges = np.array([b[0] for b in bands], float)
        ratios = np.array([b[1] for b in bands], float)
        if np.any(np.diff(edges) <= 0):
            raise ValueError(f"damping bands: up_to_hz must increase, got {edges.tolist()}")
        row = np.searchsorted(edges, omega / (2.0 * np.pi), side="left")
        return ratios[np.minimum(row, len(ratios) - 1)]
    if kind == "rayleigh":
        if np.any(omega <= 0):
            raise ValueError("Rayleigh damping needs elastic frequencies > 0")
        return alpha / (2.0 * omega) + beta * omega / 2.0
    raise ValueError(f"damping kind must be one of {DAMPING_KINDS}, got {kind!r}")
