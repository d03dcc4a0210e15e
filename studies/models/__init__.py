"""From a configuration to the models: the FE carbody, its modes, the reduced body, the vehicle.

``carbody`` (beam, shell or mesh body from config), ``shell`` (panel sections of the shell
body), ``modes`` (the free-free modal analysis), ``reduced_body`` (the carbody reduced to its
attachment points), ``vehicle`` (the coupled vertical vehicle) and ``cache`` (the FE solves
kept on disk).
"""
