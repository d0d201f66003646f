# The baseline of the seed 000 real-data diagnosis: seed 000's surrogate forearm with the ulna's
# sway at the humero-ulnar joint held rigid (c_theta 10^4 times Table 1's), so that the ulna
# only slides as the radius turns -- the classical picture of a forearm whose ulna does not move
# sideways. Everything else as cases/forearm/surrogate_seed000.yaml (Table 1).
# Run: mjm diagnose cases/forearm/diagnose/surrogate_rigid_sway.yaml \
#        --measured cases/forearm/diagnose/table1_maxima.yaml -o out/diagnose_seed000
mjm: 1
name: forearm_surrogate_rigid_sway

surrogate:
  model: forearm_pr_h_r_s
  r1: 269 mm                 # ulna (Table 1: r1 = r3)
  r2: 25 mm                  # wrist offset (r2 = r4)
  r3: 269 mm                 # radius
  r4: 25 mm                  # elbow offset
  c_s: 0.0375 N/mm           # axial humero-ulnar spring
  c_theta: 117.5 N*m         # sway held rigid: 10^4 x Table 1's 11.75 N mm
  l0: -17.4 mm
  gap0: 0 mm
  sweep: {from: -90 deg, to: 90 deg, step: 5 deg}
  reference: {theta_max: 7.6 deg, gap_max: 0.6 mm}   # Table 1
