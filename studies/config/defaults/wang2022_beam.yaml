# The carbody of Wang et al. 2022, Table 1, as a uniform Euler-Bernoulli beam:
# L = 24.5 m, m_b = 29 t, first vertical bending 12.3 Hz. The paper gives the frequency, not EI;
# EI is set so that the free-free beam has exactly that frequency:
#   EI = (2 pi 12.3)^2 m L^4 / 4.730041^4 = 5.0887e9 N m^2, with m = 29000 / 24.5 kg/m.
# The paper's second bending frequency, 17 Hz, is not a uniform-beam value (that would be
# (7.853205 / 4.730041)^2 x 12.3 = 33.9 Hz); see docs/papers.md. The underframe device (4500 kg)
# is suspended, not rigidly attached, so it is not a point mass here. Lateral, torsional and
# axial properties are plausible values of ours.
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
    mass_per_length: 1183.6734693877552   # 29 000 kg / 24.5 m
    section_width: 3.1
    section_height: 3.5
analysis:
  n_modes: 20
