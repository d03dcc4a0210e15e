"""Studies: configuration, the command line and the studies users run.

One folder per question, each importing only from those before it here: ``config`` (the YAML
configuration), ``models`` (the carbody's description and FE model, its modes, the reduced
body, the vehicle), ``papers`` (the papers' reproductions), ``analyses`` (ride, device
variants, tuning, convergence, sweeps), ``viewer`` (mode shapes in the browser) and
``report`` (the report folder); at the top ``run`` (the main job, ``carbody run``) and
``cli`` (the command line), with ``errors`` and ``files`` (atomic writes) shared by all.

Only this package reads YAML (and reduction's exchange file), parses the command line and
writes report files.
"""

__version__ = "0.1.0"

__all__ = ["__version__"]
