# A bone whose mass properties come from its surface: the synthetic ulna mesh
# (cases/geometry/ulna.stl, coordinates in mm) with a uniform density gives the mass, centre
# of mass and inertia tensor by the divergence theorem. The ulna hangs from the humerus on a
# stiff bushing at its proximal end and swings under gravity.
mjm: 1
name: bone_from_mesh
gravity: [0, 0, "-9.80665 m/s^2"]

settings:
  t_end: 1 s
  integrator: dopri5
  dt: 0.1 ms
  rtol: 1e-7
  atol: 1e-9

output:
  dt: 5 ms

bodies:
  - name: humerus
    type: fixed
  - name: ulna
    geometry:
      mesh: ../geometry/ulna.stl
      unit: mm                      # the file's coordinates are millimetres
      density: 1850 kg/m^3          # whole-bone average (illustrative); sets mass, com, inertia
    # the mesh runs along its +z from the distal end (z = 0) to the olecranon (z = 269 mm);
    # tilted 20 deg about x with the olecranon at the world origin: p = -R (0, 0, 269 mm)
    position: "0 92.0 -252.8 mm"
    orientation: {axis: [1, 0, 0], angle: 20 deg}

tissues:
  - name: elbow
    type: bushing
    body1: humerus
    body2: ulna
    frame1: {position: [0, 0, 0]}  # at the olecranon (frame2 coincides at the start)
    stiffness: ["100 N/mm", "100 N/mm", "100 N/mm", "20 N*m/rad", "0.5 N*m/rad", "20 N*m/rad"]
    damping: ["20 N*s/m", "20 N*s/m", "20 N*s/m", "0.01 N*m*s/rad", "0.002 N*m*s/rad", "0.01 N*m*s/rad"]
