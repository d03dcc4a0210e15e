# The vehicle of Wang et al. 2022, Table 1, for `carbody reproduce wang2022`.
# Carbody: 29 t, L = 24.5 m, pitch inertia 1420 t m^2, two elastic modes with the paper's
# prescribed frequencies 12.3 and 17 Hz (damping 1.5 %) and free-free Euler-Bernoulli shapes.
# The beam below is the Wang et al. 2022 beam (EI tuned to 12.3 Hz); the vehicle model overrides its
# frequencies with the paper's. Bogies: m_t = 2200 kg (the table's "2200 t" is a typo),
# I_t = 1200 kg m^2, l_b = 8.75 m, l_w = 1.25 m; primary 2000 kN/m and 20 kN s/m per wheelset
# (the table says "per bogie", the equations (12)-(15) and matrix (A3) use it per wheelset),
# secondary 260 kN/m and 20 kN s/m per bogie. Track: German low interference, 200-350 km/h.
# The device listed is the passive inerter-based one (PIB); the study also runs the paper's
# traditional device PT (k = 1.5e6 N/m, c = 1e5 N s/m) and the two LQR-controlled ones.
carbody:
  length: 24.5
  model: beam
  beam:
    theory: euler-bernoulli
    elements: 100
    EI_vertical: 5.088698069592363e+9
    EI_lateral: 1.2e+10
    GJ: 4.0e+9
    EA: 6.0e+9
    mass_per_length: 1183.6734693877552
    section_width: 3.1
    section_height: 3.5
analysis:
  n_modes: 20
vehicle:
  carbody:
    mass: 29000.0
    pitch_inertia: 1.42e+6
    modes: closed_form
    n_modes: 2
    frequencies_hz: [12.3, 17.0]
    damping_ratio: 0.015
  bogies:
    semi_spacing: 8.75
    mass: 2200.0
    pitch_inertia: 1200.0
    half_wheelbase: 1.25
    primary_stiffness: 2.0e+6
    primary_damping: 2.0e+4
    secondary_stiffness: 2.6e+5
    secondary_damping: 2.0e+4
  devices:
    - {name: PIB, x: 12.25, mass: 4500.0, stiffness: 160798.0, damping: 8000.0, inertance: 2080.0,
       damping_range: [0.0, 2.0e+5], inertance_range: [0.0, 1.0e+4]}
track:
  spectrum: german_low
  speeds_kmh: [200, 230, 260, 290, 320, 350]
response:
  band_hz: [0.3, 100.0]
  lines: 2500
  convention: physical
