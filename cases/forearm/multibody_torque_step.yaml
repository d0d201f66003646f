# Seed 000's forearm as a 6-DOF multibody model (issue 6, layer B): humerus fixed; ulna, the
# mechanism's wrist link and the radius free, with seed 001's Table 1 segment masses; the
# joints of the PR-H-R-S mechanism as tissue elements, no kinematic constraints:
#   humero-ulnar bushing: the surrogate's springs c_s (along the ulna, y) and c_theta (sway,
#     about z), penalty-stiff in the other four directions;
#   H at the distal ulna: universal penalty joint (ulna y perpendicular to wrist-link x);
#   R2 at the virtual centre C: revolute penalty joint about z (wrist link - radius);
#   S humero-radial: spherical penalty joint.
# From full supination, a 0.02 N m pronation torque (smooth step over 2 ms) on the wrist link
# about the ulna's axis; no control spring. Compare with merged_torque_step.yaml, where ulna
# and radius are one segment: it pronates about 15 times more slowly (seed 001's point).
# Inertia tensors: seed 001 Table 1's principal moments and axes (taken as columns) turned into
# these body axes (x = x_anat, y = z_anat along the bone towards the elbow, z = -y_anat).
mjm: 1
name: forearm_multibody_torque_step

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
  - name: ulna                        # frame at the humero-ulnar joint (the elbow)
    mass: 0.970 kg
    com: [5.0 mm, -95.1 mm, -7.5 mm]
    inertia: [4.19523e-3, 7.00938e-4, 4.36261e-3, -2.38701e-4, 1.85564e-5, 1.96454e-4]
  - name: wrist_link                  # frame at the distal ulna D, r1 = 269 mm down the ulna
    mass: 20 gram
    com: [-12.5 mm, 0, 0]
    inertia: [1.04167e-7, 1.04167e-6, 1.04167e-6]
    position: [0, -269 mm, 0]
  - name: radius                      # frame at the virtual centre C
    mass: 0.205 kg
    com: [11.6 mm, 80.9 mm, -3.3 mm]
    inertia: [3.53586e-4, 6.76549e-5, 3.32612e-4, -3.76248e-5, -8.08853e-6, -1.58317e-5]
    position: [-25 mm, -269 mm, 0]

tissues:
  - name: humero_ulnar
    type: bushing
    body1: humerus
    frame1: {position: [0, 0, 0]}
    body2: ulna
    # x, y (c_s = 0.0375 N/mm), z; rx, ry, rz (c_theta = 11.75 N mm/rad)
    stiffness: ["1e6 N/m", "37.5 N/m", "1e6 N/m", "1000 N*m/rad", "1000 N*m/rad", "0.01175 N*m/rad"]
    damping: ["20 N*s/m", "0.5 N*s/m", "20 N*s/m", "0.05 N*m*s/rad", "0.05 N*m*s/rad", "1e-4 N*m*s/rad"]
  - name: H
    type: joint
    kind: universal
    body1: ulna
    point1: [0, -269 mm, 0]
    axis1: [0, 1, 0]
    body2: wrist_link
    point2: [0, 0, 0]
    axis2: [1, 0, 0]
    stiffness: 1e6 N/m
    rotational_stiffness: 1000 N*m/rad
    damping: 20 N*s/m
    rotational_damping: 0.01 N*m*s/rad
  - name: R2
    type: joint
    kind: revolute
    body1: wrist_link
    point1: [-25 mm, 0, 0]
    axis1: [0, 0, 1]
    body2: radius
    point2: [0, 0, 0]
    axis2: [0, 0, 1]
    stiffness: 1e6 N/m
    rotational_stiffness: 1000 N*m/rad
    damping: 20 N*s/m
    rotational_damping: 0.01 N*m*s/rad
  - name: S
    type: joint
    kind: spherical
    body1: radius
    point1: [0, 269 mm, 0]
    body2: humerus
    point2: [-25 mm, 0, 0]
    stiffness: 1e6 N/m
    damping: 20 N*s/m

loads:
  - name: pronation_torque
    type: torque
    body: wrist_link
    direction: [0, 1, 0]
    magnitude: {type: smooth_step, start: 0 s, end: 2 ms, to: 0.02 N*m}
