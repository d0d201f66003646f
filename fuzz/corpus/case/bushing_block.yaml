# A 2 kg block held to the ground by a 6-DOF linear bushing whose frame is turned 30 deg
# about z; a smooth-step force pushes it along world x and a half-sine torque twists it.
# The bushing's local stiffness k becomes K = T k T^T in world (seed 002 eq. 8), so the push
# along x deflects the block along both x and y.
mjm: 1
name: bushing_block
description: Block on a rotated 6-DOF bushing under a step force and a torque pulse.

settings:
  t_end: 1 s
  integrator: dopri5                # adaptive Dormand-Prince 5(4)
  dt: 0.1 ms                        # initial step
  rtol: 1e-8
  atol: 1e-10

output:
  dt: 2 ms

bodies:
  - name: ground
    type: fixed
  - name: block
    mass: 2 kg                      # type defaults to free
    com: "0 0 10 mm"                # centre of mass 10 mm above the body origin
    # box 100 x 60 x 20 mm: I = m/12 (b^2 + c^2) per axis
    inertia: [6.667e-4, 1.733e-3, 2.267e-3]

tissues:
  - name: pad
    type: bushing
    body1: ground
    frame1:                         # bushing frame on body1 (frame2 defaults to coincide)
      position: [0, 0, 0]
      orientation: {axis: [0, 0, 1], angle: 30 deg}
    body2: block
    # diagonal stiffness in the bushing frame: x y z [N/m], rx ry rz [N*m/rad]
    stiffness: ["20 N/mm", "5 N/mm", "50 N/mm", "30 N*m/rad", "30 N*m/rad", "10 N*m/rad"]
    damping: ["20 N*s/m", "20 N*s/m", "20 N*s/m", "0.05 N*m*s/rad", "0.05 N*m*s/rad", "0.05 N*m*s/rad"]
    # a full 6x6 matrix is also accepted: stiffness: {matrix: [[...6], ... 6 rows]}

loads:
  - name: push
    type: force
    body: block
    point: "0 0 10 mm"              # in the body frame
    direction: [1, 0, 0]
    frame: world                    # world | body
    magnitude: {type: smooth_step, start: 0.1 s, end: 0.2 s, from: 0 N, to: 20 N}
  - name: twist
    type: torque
    body: block
    direction: [0, 0, 1]
    magnitude: {type: half_sine, amplitude: 0.5 N*m, start: 0.5 s, duration: 50 ms}
