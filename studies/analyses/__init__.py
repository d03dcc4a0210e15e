"""The studies users run on a configured vehicle, one module each.

``ride`` and ``ride_summary`` (ride comfort per speed), ``device_variants`` (the underframe
device and suspension variants), ``tuning`` and ``controller_tuning`` (device designs for the
configured body), ``convergence`` (mode count and mesh), ``equivalent_beam`` (shell beside
beam), ``frequency_check`` (the modes against a golden file: ``carbody check``), ``sweep`` and
``executor`` (parameter sweeps, local or on Dask).
"""
