"""Mode shapes in the browser: the only user of meshcat.

``mode_set`` (the modes to draw, from an analysis, a reduced body or a file), ``scene`` (the
meshcat scene and ``carbody view``), ``geometry`` (surfaces to draw), ``page`` (one HTML file)
and ``server`` (live on 127.0.0.1).
"""
