# Hip-like ball-and-socket contact, kept as a regression of the contact forces: the femoral head
# (a reconstructed 20 mm sphere mesh, cases/geometry/ball_r20.stl) is driven into an
# acetabular cup of 20.5 mm inner radius (cases/geometry/cup_r20.stl) by 0.8 mm, swayed
# sideways and flexed ±20° while cartilage layers on both surfaces (1.5 mm and 1.2 mm,
# nonlinear elastic foundation, friction 0.02) carry the load. Everything is prescribed, so the
# outputs depend only on the contact geometry and law.
#   mjm regress cases/regression/hip_contact.yaml --golden cases/regression/hip_contact.golden
mjm: 1
name: hip_contact

settings:
  t_end: 1 s
  integrator: symplectic_euler      # all bodies are driven: one contact evaluation per step
  dt: 10 ms

output:
  dt: 10 ms

bodies:
  - name: pelvis
    type: fixed
    geometry: {mesh: ../geometry/cup_r20.stl}
  - name: femur
    type: prescribed
    geometry: {mesh: ../geometry/ball_r20.stl}
    motion:
      z: {position: {type: smooth_step, start: 0 s, end: 0.3 s, to: -0.8 mm}}
      x: {position: {type: sine, amplitude: 0.15 mm, frequency: 2 Hz}}
      rx: {position: {type: sine, amplitude: 20 deg, frequency: 1 Hz}}

contacts:
  - name: hip
    body1: femur
    body2: pelvis
    law: elastic_foundation_nonlinear   # p = -K ln(1 - delta/h)
    youngs_modulus: 8 MPa
    poisson: 0.45
    thickness1: 1.5 mm                  # femoral head cartilage
    thickness2: 1.2 mm                  # acetabular cartilage
    dissipation: 0.5 s/m
    friction: 0.02
    slip_velocity: 1 mm/s
    moment_point: [0, 0, 0]             # the head centre, in the femur's frame
