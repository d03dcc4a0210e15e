# The built-in shell carbody: Wang et al. 2022's aluminium body as an extruded
# double-skin shell. L = 24.5 m, 3.1 m wide, 3.5 m high (mid-surface), 0.4 m corner radius,
# end walls, 12 windows (1.2 x 0.85 m, sill 0.95 m, 1.6 m pitch) and 2 doors (1.3 x 2.0 m,
# 1.6 m from the ends) per side. Double-skin extrusions: two 3.5 mm skins 70 mm apart, core
# webs 30 % of the skins; total mass 29 000 kg (the paper's m_b), the rest of the structure's
# weight spread as non-structural mass. Ring frames (120 x 60 mm boxes, 4 mm walls) every
# 1.6 m at the window pillars. First vertical bending 11.7 Hz at 0.25 m elements (the paper
# uses 12.3 Hz; the built-in body is held to 10-14 Hz); the first mode is racking at 9.3 Hz.
carbody:
  model: shell
  length: 24.5
  shell:
    width: 3.1
    height: 3.5
    corner_radius: 0.4
    thickness: 0.004
    material: {E: 70.0e+9, nu: 0.33, rho: 2700.0}
    end_walls: true
    element_size: 0.25
    double_skin: {skin_thickness: 0.0035, core_depth: 0.07, web_fraction: 0.3}
    total_mass: 29000.0
    windows: {count: 12, width: 1.2, height: 0.85, sill: 0.95, sides: both, pitch: 1.6}
    doors: {count: 2, width: 1.3, height: 2.0, sides: both, first_x: 1.6}
    frames: {spacing: 1.6, depth: 0.12, width: 0.06, thickness: 0.004, first_x: 1.05}
  reduction:                        # the FE modes coupled to the vehicle (modes: fe below)
    n_modes: 80                     # up to ~60 Hz: floor-panel modes move the seats, so the
    residual_modes: false           # RMS needs ~75 modes for 1 % (docs/reduction.md)
    seat_y: 1.0                     # m, air springs 2 m apart, on the floor (z = 0)
    hanger_dx: 1.0                  # m, the device hangs at x -/+ 1 m, y -/+ 0.6 m
    hanger_y: 0.6
analysis:
  n_modes: 30
vehicle:
  carbody:
    mass: 29000.0
    pitch_inertia: 1.42e+6
    modes: fe                       # the shell body's own modes, reduced (carbody.reduction)
    n_modes: 2                      # (closed_form only: the paper's 12.3 and 17 Hz)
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
