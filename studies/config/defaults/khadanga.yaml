# The vehicle of Khadanga and Lee, Table II, for `carbody reproduce khadanga`:
# a 26 t, 24.5 m Shinkansen E6-class carbody as a uniform Euler-Bernoulli beam
# (EI = 2.18e9 N m^2, first bending 8.5024 Hz, damping from mu I = 7.4e5 N m^2 s: 0.91 %), bogies of
# 7000 kg and 7865 kg m^2 at L/2 -/+ 8.75 m, wheelsets at -/+ 1.25 m; primary 2.37e6 N/m and
# 78 400 N s/m per wheelset (eqs. (12)-(15)), secondary 355 900 N/m and 113 000 N s/m per
# bogie: K_s, C_s secondary as in eqs. (8)-(15), not as Table I's labels read ("primary and
# secondary"; docs/papers.md); FRA class 6 track. The paper does not state its speed: these
# are service speeds (its Table III belongs to 219.2 m/s, `reproduce khadanga --convention
# paper`).
carbody:
  length: 24.5
  model: beam
  beam:
    theory: euler-bernoulli
    elements: 100
    EI_vertical: 2.18e+9
    EI_lateral: 6.0e+9
    GJ: 3.0e+9
    EA: 5.0e+9
    mass_per_length: 1061.2244897959183
    section_width: 3.0
    section_height: 3.0
analysis:
  n_modes: 20
vehicle:
  carbody:
    mass: 26000.0
    pitch_inertia: 2345778.0
    modes: closed_form
    n_modes: 1
    damping_ratio: 0.00907
  bogies:
    semi_spacing: 8.75
    mass: 7000.0
    pitch_inertia: 7865.0
    half_wheelbase: 1.25
    primary_stiffness: 2.37e+6
    primary_damping: 78400.0
    secondary_stiffness: 355900.0
    secondary_damping: 113000.0
track:
  spectrum: fra_6
  speeds_kmh: [200, 250, 300, 350]
response:
  band_hz: [0.3, 100.0]
  lines: 2500
  convention: physical
