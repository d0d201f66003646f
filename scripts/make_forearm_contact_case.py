#!/usr/bin/env python3
"""Writes cases/forearm/contact_seed000.yaml: seed 000's forearm (issue 6, layer B) with the
radio-ulnar joints as articular contact between the synthetic bone meshes instead of penalty
joints, swept quasi-statically from full supination to full pronation (`static:`).

What changes against cases/forearm/multibody_torque_step.yaml:
  * distal radio-ulnar joint: the mechanism's H, wrist link and R2 are gone; the ulnar head
    (8 mm) rolls in the radius' sigmoid notch (18 mm, Omokawa et al. 2017) and the dorsal and
    palmar radio-ulnar ligaments of the triangular fibrocartilage run from the ulnar fovea (on
    the rotation axis, at D) to the notch's dorsal and palmar rims;
  * proximal radio-ulnar joint: the radial head (11 mm) against the ulna's radial notch
    (12 mm), held by the annular ligament, modelled as two bands from the notch's anterior and
    posterior margins to the head's centre on its spin axis (so that it lets the head spin, as
    the ring does);
  * the humero-radial joint S stays the mechanism's spherical penalty joint;
  * pronation: a prescribed handle turns about the humeral y axis from -90 to +90 deg and the
    control spring c_phi joins it to the radius (rotation about y only).
Seed 000 gives its springs up to a common factor (only c_theta/c_s shapes the path): here c_s,
c_theta and c_phi are scaled by SCALE = 1000, which puts the sway spring at 11.75 N m/rad, the
order of the elbow's varus-valgus stiffness (the forearm's own weight, about 1.8 N m, gives up
to 7.6 deg of laxity: about 14 N m/rad), so that newtons of ligament force mean something.
The bone meshes (cases/geometry/, mm along each bone's +z from distal) are scaled axially
(seed 001 Appendix A) so that the ulnar head lies r1 = 269 mm from the elbow and the radius'
capitulum centre r3 = 269 mm from the distal rotation centre C.

Rerun after changing a parameter:  python3 scripts/make_forearm_contact_case.py"""
import math, os

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')

R1 = R3 = 0.269    # seed 000 Table 1 [m]
R2 = R4 = 0.025
SCALE = 1000.0     # common factor on seed 000's springs
C_S = 0.0375e3 * SCALE     # [N/m]
C_THETA = 11.75e-3 * SCALE  # [N m/rad]
C_PHI = 1.0 * SCALE         # [N m/rad] (layer B's 1 N m/rad, scaled alike)
K_T, K_R = 1e7, 1e4         # penalty directions of the humero-ulnar bushing and S [N/m], [N m/rad]

# bone meshes (geometry/synthetic.cpp): ulnar head centre at z = 12 mm, olecranon (trochlear
# notch) centre at 250 mm; distal radius centre 14 mm, radial head centre 243 mm, its top at
# 248 mm, the capitulum's 12 mm above
S_U = R1 / (0.250 - 0.012)
S_R = R3 / (0.248 + 0.012 - 0.014)
Z_HEAD_U, Z_C_R, Z_RADIAL_HEAD = 0.012, 0.014, 0.243

# ligaments (assumed: no tensile data for these bands at hand; order of small wrist ligaments)
K_TFCC = 50e3       # each radio-ulnar ligament [N/m]
K_ANNULAR = 50e3    # each annular band [N/m]
PRESTRAIN = 0.02    # strain of every band at the initial pose (supination)
# cartilage: elastic foundation, E and nu of cartilage's drained response (assumed), layers
E_CART, NU_CART, H_CART = 5e6, 0.45, 0.002


def mm(v):
    return '[%s]' % ', '.join('%.6g mm' % (1e3 * x) for x in v)


def mesh_to_body(p, s, z0):
    # mesh (x, y, z) -> body (x, z, -y), z scaled about the level z0 that maps to body y = 0
    return (p[0], s * (p[2] - z0), -p[1])


L_RH = S_R * (Z_RADIAL_HEAD - Z_C_R)     # radial head centre's distance from C [m]
# The radius turns about the line from the capitulum centre S to the ulnar head D. Its shaft
# axis (C to S) is parallel to the ulna at supination, so the radial head centre, 19.6 mm
# below S, would lie 1.8 mm off that line and be driven into the radial notch: the mesh is
# tilted about C (by ALPHA about z) to put the head's centre on the line, as in the forearm.
X_RH = R2 * (1 - L_RH / R3)              # the line's offset from the shaft at the head [m]
ALPHA = -math.asin(X_RH / L_RH)
p_rh_R = (X_RH, L_RH * math.cos(ALPHA), 0.0)   # radial head centre, radius frame (at C)
y_rh_U = -R1 + p_rh_R[1]                 # the same level in the ulna frame (supination)
# mesh -> radius frame: Rz(ALPHA) Rx(-90 deg), as a quaternion
qz = (math.cos(ALPHA / 2), 0.0, 0.0, math.sin(ALPHA / 2))
qx = (math.cos(-math.pi / 4), math.sin(-math.pi / 4), 0.0, 0.0)
def qmul(p, q):
    w1, x1, y1, z1 = p
    w2, x2, y2, z2 = q
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


Q_R = qmul(qz, qx)
# annular bands: notch margins on the ulna at +-40 deg on the 12 mm notch circle about
# (-24.2 mm, 0) (mesh x, y; geometry/synthetic.cpp), at the radial head's level
annular = []
for sgn, label in ((1, 'anterior'), (-1, 'posterior')):
    a = math.radians(40) * sgn
    x, y = -0.0242 + 0.012 * math.cos(a), 0.012 * math.sin(a)
    annular.append((label, (x, y_rh_U, -y)))
# radio-ulnar ligaments: fovea at D (ulna), rims of the 18 mm notch about (35 mm, 0) at +-30 deg
tfcc = []
for sgn, label in ((1, 'palmar'), (-1, 'dorsal')):
    a = math.radians(30) * sgn
    x, y = 0.035 - 0.018 * math.cos(a), 0.018 * math.sin(a)
    tfcc.append((label, (x, 0.0, -y)))

text = f'''# GENERATED by scripts/make_forearm_contact_case.py — edit the script, not this file.
# Seed 000's forearm (issue 6, layer B) with the proximal and distal radio-ulnar joints as
# articular contact between the synthetic bone meshes instead of penalty joints; the radius
# turned quasi-statically from full supination (phi* = -90 deg) to full pronation (+90 deg)
# by a prescribed handle and the control spring; one equilibrium per 5 deg (static:).
# Run: mjm run cases/forearm/contact_seed000.yaml -o out/forearm_contact
mjm: 1
name: forearm_contact_seed000

settings:
  t_end: 1 s          # the sweep's virtual time: phi* = -90 deg + 180 deg * t
  integrator: dopri5  # (unused by a static analysis)
  dt: 1 us

static:
  steps: 36
  force_tol: 0.01 N       # mesh contact: a vertex changing its closest face moves ~mN
  torque_tol: 1e-3 N*m
  translation_tol: 1 um   # or: the Newton step below 1 um and 0.05 deg (the faceted surfaces
  rotation_tol: 0.05 deg  # leave a residual floor of ~0.01-1 N m about the spin axis)
  abscissa: {{label: "phi* [deg]", from: -90, to: 90}}

bodies:
  - name: humerus
    type: fixed
  - name: ulna                        # frame at the humero-ulnar joint (the elbow)
    mass: 0.970 kg
    com: [5.0 mm, -95.1 mm, -7.5 mm]
    inertia: [4.19523e-3, 7.00938e-4, 4.36261e-3, -2.38701e-4, 1.85564e-5, 1.96454e-4]
    geometry:
      mesh: ../geometry/ulna.stl
      unit: mm
      scale: [1, 1, {S_U:.6g}]         # axial, so that the ulnar head lies r1 = 269 mm distal
      orientation: {{axis: [1, 0, 0], angle: -90 deg}}   # mesh z -> y (proximal), mesh y -> -z
      position: [0, {-(R1 + S_U * Z_HEAD_U) * 1e3:.6g} mm, 0]
  - name: radius                      # frame at the distal rotation centre C
    mass: 0.205 kg
    com: [11.6 mm, 80.9 mm, -3.3 mm]
    inertia: [3.53586e-4, 6.76549e-5, 3.32612e-4, -3.76248e-5, -8.08853e-6, -1.58317e-5]
    position: [-25 mm, -269 mm, 0]
    geometry:
      mesh: ../geometry/radius.stl
      unit: mm
      scale: [1, 1, {S_R:.6g}]         # axial: capitulum centre r3 = 269 mm proximal of C
      orientation: {{quaternion: [{Q_R[0]:.9f}, {Q_R[1]:.9f}, {Q_R[2]:.9f}, {Q_R[3]:.9f}]}}   # Rz({math.degrees(ALPHA):.4f} deg) Rx(-90 deg)
      position: [0, {-S_R * Z_C_R * 1e3:.6g} mm, 0]
  - name: handle                      # turns the radius through the control spring
    type: prescribed
    position: [-25 mm, -269 mm, 0]
    motion:
      ry: {{position: {{type: ramp, start: 0 s, end: 1 s, from: 0 deg, to: 180 deg}}}}

tissues:
  - name: humero_ulnar
    type: bushing
    body1: humerus
    frame1: {{position: [0, 0, 0]}}
    body2: ulna
    # x, y (c_s), z; rx, ry, rz (c_theta): seed 000's springs x {SCALE:g}, penalty elsewhere
    stiffness: ["{K_T:g} N/m", "{C_S:g} N/m", "{K_T:g} N/m", "{K_R:g} N*m/rad", "{K_R:g} N*m/rad", "{C_THETA:g} N*m/rad"]
  - name: S
    type: joint
    kind: spherical
    body1: radius
    point1: [0, 269 mm, 0]
    body2: humerus
    point2: [-25 mm, 0, 0]
    stiffness: {K_T:g} N/m
  - name: control
    type: bushing
    body1: handle
    frame1: {{position: [0, 0, 0]}}
    body2: radius
    stiffness: [0, 0, 0, 0, "{C_PHI:g} N*m/rad", 0]   # c_phi (phi - phi*) about y
'''
for label, p in annular:
    text += f'''  - name: annular_{label}          # radial notch margin -> radial head centre
    type: ligament
    body1: ulna
    point1: {mm(p)}
    body2: radius
    point2: {mm(p_rh_R)}
    law: {{type: linear, stiffness: {K_ANNULAR:g} N/m}}
    reference_strain: {PRESTRAIN:g}
'''
for label, p in tfcc:
    text += f'''  - name: radioulnar_{label}       # ulnar fovea (D) -> sigmoid notch rim
    type: ligament
    body1: ulna
    point1: [0, -269 mm, 0]
    body2: radius
    point2: {mm(p)}
    law: {{type: linear, stiffness: {K_TFCC:g} N/m}}
    reference_strain: {PRESTRAIN:g}
'''
law = f'''law: elastic_foundation
    youngs_modulus: {E_CART / 1e6:g} MPa
    poisson: {NU_CART:g}
    thickness: {H_CART * 1e3:g} mm'''
text += f'''
contacts:
  - name: pruj                        # radial head in the radial notch
    body1: ulna
    body2: radius
    {law}
    region: {{min: [-60 mm, -80 mm, -40 mm], max: [30 mm, 20 mm, 40 mm]}}   # ulna frame
    moment_point: [-25 mm, {y_rh_U * 1e3:.6g} mm, 0]
  - name: druj                        # ulnar head in the sigmoid notch
    body1: ulna
    body2: radius
    {law}
    region: {{min: [-60 mm, -300 mm, -40 mm], max: [40 mm, -230 mm, 40 mm]}}
    moment_point: [0, -269 mm, 0]
'''
out = os.path.join(root, 'cases', 'forearm', 'contact_seed000.yaml')
with open(out, 'w') as f:
    f.write(text)
print('wrote', os.path.relpath(out, root))
