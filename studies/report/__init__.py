"""What ``carbody run`` writes: the report, its device sections, figures and the CalculiX deck.

``run_report`` (report.md, CSV tables, figures, viewer), ``device_sections`` (designs, ranking,
semi-active and active sections), ``plots`` (PNG figures), ``convergence`` (the convergence
study's files) and ``inp_deck`` (the CalculiX / Abaqus input deck of a shell body).
"""
