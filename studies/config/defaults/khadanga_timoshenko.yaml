# The Khadanga and Lee carbody as a Timoshenko beam (shear deformation and rotary inertia) rather than the
# uniform Euler-Bernoulli beam of Khadanga and Lee,
# Table II: L = 24.5 m, EI = 2.18e9 N m^2, M_b = 26 000 kg (mass per length = 26000 / 24.5).
# With kappa G A = 1e9 N the first vertical bending frequency falls below the 8.5024 Hz of the
# Euler-Bernoulli beam.
# The paper gives only the vertical properties; the lateral, torsional and axial ones below are
# plausible values for an aluminium carbody and are ours (see docs/config.md).
carbody:
  length: 24.5                      # m
  model: beam
  beam:
    theory: timoshenko
    elements: 100
    EI_vertical: 2.18e9             # N m^2
    EI_lateral: 6.0e9               # N m^2
    GJ: 3.0e9                       # N m^2
    EA: 5.0e9                       # N
    mass_per_length: 1061.2244897959183   # kg/m (26 000 kg / 24.5 m)
    shear_stiffness_vertical: 1.0e9 # N, kappa G A (timoshenko only)
    shear_stiffness_lateral: 1.0e9  # N
    section_width: 3.0              # m, thin-walled box envelope used for default inertias
    section_height: 3.0             # m
  point_masses: []
analysis:
  n_modes: 20
