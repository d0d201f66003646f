# An elbow-like hinge: the forearm swings about the humerus on a 6-DOF bushing that is stiff
# in all directions but flexion (rz). A biceps-like Hill muscle (Table C parameters of seed 004)
# wraps over a cylinder at the elbow, a Blankevoort collateral ligament runs over a via point,
# and a Winters & Stark joint-limit torque stops extension. The muscle is excited by a smooth
# step; gravity pulls the forearm down. Shows every tissue type except the nonlinear bushing
# (see cases/examples/disc_bushing.yaml).
mjm: 1
name: elbow_tissues
gravity: [0, "-9.80665 m/s^2", 0]

settings:
  t_end: 1.5 s
  integrator: dopri5
  dt: 0.1 ms
  rtol: 1e-7
  atol: 1e-9
  dt_max: 2 ms

output:
  dt: 5 ms

bodies:
  - name: humerus
    type: fixed
  - name: forearm                  # body frame at the elbow centre, x along the forearm
    mass: 1.2 kg
    com: "0.12 0 0 m"
    inertia: [1.0e-3, 6.5e-3, 6.5e-3]
    orientation: {axis: [0, 0, 1], angle: -30 deg}

tissues:
  - name: elbow
    type: bushing                   # hinge about z: soft in rz only
    body1: humerus
    body2: forearm
    stiffness: ["200 N/mm", "200 N/mm", "200 N/mm", "50 N*m/rad", "50 N*m/rad", "0.05 N*m/rad"]
    damping: ["50 N*s/m", "50 N*s/m", "50 N*s/m", "0.05 N*m*s/rad", "0.05 N*m*s/rad", "0.02 N*m*s/rad"]

  - name: extension_stop
    type: joint_limit               # tau = k_lower exp(-rate_lower (th - lower)) - k_upper exp(-rate_upper (upper - th))
    body1: humerus
    body2: forearm
    axis: [0, 0, 1]                 # in frame1 (here the humerus frame)
    lower: -45 deg                  # relative to the initial pose
    upper: 120 deg
    k_lower: 0.5 N*m
    rate_lower: 8                   # [1/rad]
    k_upper: 0.5 N*m
    rate_upper: 8
    damping: 0.05 N*m*s/rad

  - name: biceps
    type: muscle
    path:
      - {body: humerus, point: "0.02 0.25 0 m"}
      - {body: forearm, point: "0.04 0.01 0 m"}
    wrap:
      - {type: cylinder, body: humerus, center: [0, 0, 0], axis: [0, 0, 1], radius: 12 mm, segment: 0}
    parameters: {file: ../data/yamaguchi1990_table_c.csv, muscle: long head of biceps brachii}
    pe_area: 0                      # Table C's PCSA column is doubtful (see the CSV); no parallel element
    tendon_slack: 0.16 m            # shorter than Table C's 18 cm so the muscle works near l_opt here
    excitation: {type: smooth_step, start: 0.2 s, end: 0.4 s, from: 0, to: 0.6}
    initial_activation: 0.01

  - name: collateral
    type: ligament
    path:
      - {body: humerus, point: "0 -0.02 0.02 m"}
      - {body: forearm, point: "0.01 -0.015 0.02 m"}   # a via point on the forearm
      - {body: forearm, point: "0.05 -0.01 0.015 m"}
    law: {type: blankevoort, stiffness: 2000 N, transition_strain: 0.03}
    reference_strain: 0.02           # 2 % strain at the initial pose; slack length computed
    damping: 5 N*s/m
