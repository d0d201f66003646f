# Mesh contact (work in progress, issue 5): a 20 mm ball dropped 1 mm onto a fixed 40 mm ball
# with a 2 mm elastic-foundation cartilage layer. FCL finds the crossing triangles, mjm the
# penetration of every vertex and the pressures; contacts.csv has the force, centre of pressure,
# area, pressures and penetration over time.
mjm: 1
name: ball_contact
gravity: [0, 0, "-9.80665 m/s^2"]

settings:
  t_end: 0.3 s
  integrator: dopri5
  dt: 0.1 ms
  rtol: 1e-6
  atol: 1e-9
  dt_max: 1 ms

output:
  dt: 2 ms

bodies:
  - name: base
    type: fixed
    geometry: {mesh: ../geometry/ball_r40.stl}
  - name: ball
    geometry: {mesh: ../geometry/ball_r20.stl, density: 1850 kg/m^3}
    position: "0 0 61 mm"           # 1 mm gap above the base ball

contacts:
  - name: cartilage
    body1: ball
    body2: base
    law: elastic_foundation         # p = K delta / h, K = (1-nu) E / ((1+nu)(1-2nu))
    youngs_modulus: 5 MPa
    poisson: 0.45
    thickness: 2 mm                 # combined layer thickness
    dissipation: 2 s/m              # p (1 + alpha d(delta)/dt)
