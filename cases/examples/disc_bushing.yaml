# C4-C5 intervertebral joint as a nonlinear 6-DOF bushing. The flexion-extension axis (ry)
# carries the measured average moment-rotation curve of Nightingale et al. (2007) for C4-C5
# (shared:reference/cervical/nightingale2007_moment_rotation.csv, flexion and extension
# averages, moment as a monotone cubic of rotation); the other axes are linear. A flexion
# moment pulse loads C4 on a fixed C5. Run the laxity test on it with
#   mjm laxity cases/examples/disc_bushing.yaml --body C4 --direction "0 1 0" --max "3.5 N*m" --steps 7 -o out/disc
# and compare out/disc/laxity.csv with the Nightingale corridor.
mjm: 1
name: disc_bushing

settings:
  t_end: 0.5 s
  integrator: dopri5
  dt: 0.1 ms
  rtol: 1e-7
  atol: 1e-10

output:
  dt: 2 ms

bodies:
  - name: C5
    type: fixed
  - name: C4
    mass: 0.379 kg                  # OpenSim neck model (../shared/reference/README.md)
    com: "0 0 10 mm"
    inertia: [2.0e-4, 2.0e-4, 3.0e-4]

tissues:
  - name: C4C5
    type: nonlinear_bushing
    body1: C5
    body2: C4                       # frames at the joint centre (body origins), coincident
    axes:
      x: {type: linear, stiffness: 200 N/mm}
      y: {type: linear, stiffness: 200 N/mm}
      z: {type: linear, stiffness: 200 N/mm}
      rx: {type: linear, stiffness: 20 N*m/rad}
      rz: {type: linear, stiffness: 20 N*m/rad}
      ry:                           # flexion (+) / extension (-), Nightingale 2007 C4-C5 average
        type: table
        points:                     # [rotation, moment]
        - ["-8.5705 deg", "-3.5032 N*m"]
        - ["-8.023 deg", "-3.0072 N*m"]
        - ["-7.3885 deg", "-2.4841 N*m"]
        - ["-6.6084 deg", "-1.9969 N*m"]
        - ["-5.7121 deg", "-1.4916 N*m"]
        - ["-4.5251 deg", "-0.9951 N*m"]
        - ["-2.9601 deg", "-0.4982 N*m"]
        - ["0 deg", "0 N*m"]
        - ["3.9487 deg", "0.5081 N*m"]
        - ["5.6299 deg", "1.0141 N*m"]
        - ["6.4681 deg", "1.5103 N*m"]
        - ["7.248 deg", "2.0245 N*m"]
        - ["7.8248 deg", "2.4935 N*m"]
        - ["8.2559 deg", "3.0074 N*m"]
        - ["8.7452 deg", "3.5124 N*m"]
    damping: ["50 N*s/m", "50 N*s/m", "50 N*s/m", "0.05 N*m*s/rad", "0.05 N*m*s/rad", "0.05 N*m*s/rad"]

loads:
  - name: flexion_moment
    type: torque
    body: C4
    direction: [0, 1, 0]
    magnitude: {type: half_sine, amplitude: 2 N*m, start: 50 ms, duration: 200 ms}
