description: >
  Seed 000 (Kecskemethy et al.) Table 1, single specimen: the largest sway of the ulna at the
  humero-ulnar joint (7.6 deg, in vivo MRI) and the largest humero-ulnar gap at the trochlear
  edge (0.6 mm, in vitro, cadaveric), reached at full pronation in the seed's Fig. 12.
source: seed 000 Table 1; Fig. 11 for the gap model s-bar = -s + l0 sin(theta) + s-bar0
# Two numbers, so point data: each channel is held out in turn and predicted from a fit to the
# other. Assumptions (the seed gives no uncertainty): the sway is placed at full pronation
# (phi = +90 deg, where the surrogate's sway is largest) with this model's sign (the ulna sways
# to theta < 0 as the forearm pronates); uncertainties 0.5 deg and 0.05 mm, the values the
# surrogate's own identification (eq. 25) uses by default.
channels:
  - {name: sway_max, file: table1_maxima.csv, abscissa: {column: phi_deg, unit: deg, model: phi},
     value_column: theta_deg, unit: deg, sd: 0.5 deg, model: theta}
  - {name: gap_max, file: table1_maxima.csv, abscissa: {column: phi_deg, unit: deg, model: phi},
     value_column: gap_mm, unit: mm, sd: 0.05 mm, model: gap}
