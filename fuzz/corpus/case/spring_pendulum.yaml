# A point-like bob hanging from the ground on a linear spring-dashpot, released from a
# displaced, stretched position: it swings and bounces, and damping bleeds the energy away.
# Runs in well under a second. Every value may carry a unit; bare numbers are SI.
mjm: 1                              # case-format version
name: spring_pendulum
description: Elastic pendulum (spring-dashpot from a fixed pivot), released at rest.
gravity: [0, 0, "-9.80665 m/s^2"]   # [m/s^2], world frame, z up

settings:
  t_end: 5 s                        # simulated time
  integrator: rk4                   # symplectic_euler | rk4 | dopri5
  dt: 0.5 ms                        # fixed step (initial step for dopri5)
  stability: refuse                 # refuse (default) or warn when dt > critical step

output:
  dt: 10 ms                         # sampling of bodies.csv / tissues.csv, independent of dt

bodies:
  - name: ground
    type: fixed                     # free | fixed | prescribed
  - name: bob
    type: free
    mass: 1 kg
    inertia: [1e-3, 1e-3, 1e-3]     # [kg m^2] about the centre of mass, body axes
    com: [0, 0, 0]                  # centre of mass in the body frame (default origin)
    position: "0.3 0 -0.6 m"        # initial origin position in world: string "x y z unit"
    orientation: {axis: [0, 0, 1], angle: 0 deg}

tissues:
  - name: spring
    type: spring_dashpot            # T = k (L - L0) + c dL/dt along the line
    body1: ground
    point1: [0, 0, 0]               # attachment in body1's frame
    body2: bob
    point2: [0, 0, 0]
    stiffness: 0.2 N/mm             # = 200 N/m
    damping: 0.8 N*s/m
    rest_length: 500 mm             # default: the initial distance (unstretched start)
