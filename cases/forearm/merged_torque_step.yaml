# The same forearm as multibody_torque_step.yaml but with ulna and radius merged into one rigid
# segment (seed 001 Table 1 masses combined about their common centre of mass, radius placed
# at supination) turning about the pronation axis through the humero-radial centre S and the
# distal ulna D, held by a revolute penalty joint. Under the same 0.02 N m torque step it
# pronates about 15 times more slowly: the merged segment turns the ulna's inertia too
# (1.35e-3 kg m^2 about the axis, against 9.0e-5 kg m^2 for the two-segment mechanism).
mjm: 1
name: forearm_merged_torque_step

settings:
  t_end: 50 ms
  integrator: dopri5
  dt: 10 us
  rtol: 1e-8
  atol: 1e-11
  dt_max: 0.1 ms

output:
  dt: 1 ms

bodies:
  - name: humerus
    type: fixed
  - name: forearm                      # frame at the elbow, humeral axes at supination
    mass: 1.175 kg
    com: [1.79 mm, -111.33 mm, -6.77 mm]
    inertia: [6.01551e-3, 8.28874e-4, 6.21623e-3, -5.65919e-4, 2.35463e-5, 2.46725e-4]

tissues:
  - name: pronation_axis
    type: joint
    kind: revolute
    body1: humerus
    point1: [0, -269 mm, 0]
    axis1: [-0.092539, 0.995709, 0]     # from D (0, -269, 0) mm towards S (-25, 0, 0) mm
    body2: forearm
    point2: [0, -269 mm, 0]
    axis2: [-0.092539, 0.995709, 0]
    stiffness: 1e6 N/m
    rotational_stiffness: 1000 N*m/rad
    damping: 20 N*s/m
    rotational_damping: 0.01 N*m*s/rad

loads:
  - name: pronation_torque
    type: torque
    body: forearm
    direction: [0, 1, 0]
    magnitude: {type: smooth_step, start: 0 s, end: 2 ms, to: 0.02 N*m}
