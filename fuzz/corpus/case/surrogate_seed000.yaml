# Seed 000's PR-H-R-S surrogate of forearm pronation–supination with its Table 1 parameters:
# the ulna sways (theta) and slides (s) at the humero-ulnar joint against two virtual springs
# as the radius turns from full supination (-90 deg) to full pronation (+90 deg). Each point is
# a static equilibrium (Newton–Raphson on the gradient of the total spring energy). The gap
# model s-bar = -s + l0 sin(theta) + gap0 has two free parameters; l0 = -17.4 mm (the trochlear
# edge on the side the ulna sways away from) makes the gap reach Table 1's 0.6 mm at
# pronation. Run: mjm run cases/forearm/surrogate_seed000.yaml -o out/forearm_surrogate
mjm: 1
name: forearm_surrogate_seed000

surrogate:
  model: forearm_pr_h_r_s
  r1: 269 mm                 # ulna (Table 1: r1 = r3)
  r2: 25 mm                  # wrist offset (r2 = r4)
  r3: 269 mm                 # radius
  r4: 25 mm                  # elbow offset
  c_s: 0.0375 N/mm           # axial humero-ulnar spring
  c_theta: 11.75 N*mm        # sway spring, per radian
  l0: -17.4 mm
  gap0: 0 mm
  sweep: {from: -90 deg, to: 90 deg, step: 5 deg}
  reference: {theta_max: 7.6 deg, gap_max: 0.6 mm}   # Table 1
