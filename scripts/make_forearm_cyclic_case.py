#!/usr/bin/env python3
"""Writes cases/forearm/cyclic_seed003.yaml: seed 003's cyclic pronation-supination (issue 6,
layer C). Radius and hand rotate about the fixed ulna; supinator (two heads), biceps (two heads),
pronator teres (two heads) and pronator quadratus as Hill muscles with seed 003 Table 2's
cross-sections; a Winters & Stark passive limit torque; the excitation bursts are found by
`mjm run` from the `cyclic:` protocol.

Seed 003 takes its attachment coordinates from Seireg & Arvikar (1989), which we do not have.
The muscle geometry below is therefore an idealisation, chosen, not measured: every muscle
wraps a cylinder coaxial with the pronation-supination axis (its radius R_LEVER is the moment
arm while wrapped), coming from a via point on the fixed bone at 2 R_LEVER from the axis, and
unwraps PHI_UNWRAP before the end of its own direction (supinators at +35 deg, pronators at
-35 deg); beyond that its moment arm falls. This reproduces the pattern seed 003 discusses
(Winter & Kleweno 1993): supinators strongest in pronation, pronators strongest in supination.
Only the moment-arm curve matters for the rotation; the polar placement of each muscle around
the axis is anatomical in spirit only. Replace the geometry with measured coordinates when they
are available.

Rerun after changing a parameter:  python3 scripts/make_forearm_cyclic_case.py"""
import math, os

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')

SIGMA = 35e4          # specific tension [Pa] = 35 N/cm^2, the value most used (Buchanan 1995)
R_LEVER = 0.010       # wrap cylinder radius = moment arm while wrapped [m] (assumed)
R_VIA = 2 * R_LEVER   # via point's distance from the axis [m] (assumed)
PHI_UNWRAP = 35.0     # |angle| at which a muscle leaves its cylinder [deg] (assumed)
GAMMA = math.degrees(math.acos(R_LEVER / R_VIA))   # tangent half-angle seen from the via point

# name, seed 003 Table 2 area [m^2], action (+1 supinates, -1 pronates), origin on the fixed
# bone (body, point [m]), via point's polar angle [deg] and axial position x [m], insertion's
# axial position on the radius x [m]. Frame: x distal along the pronation-supination axis from
# the radial head centre, z up (thumb up in the neutral posture), y medial (palmar side).
MUSCLES = [
    ('supinator_humeral', 0.00006, +1, ('humerus', (-0.020, -0.005, 0.025)), -150, 0.035, 0.045),
    ('supinator_ulnar',   0.00011, +1, ('ulna',    (0.030, -0.010, -0.022)), -150, 0.040, 0.050),
    ('biceps_long',       0.00017, +1, ('humerus', (-0.030, 0.030, 0.300)),   90, 0.020, 0.030),
    ('biceps_short',      0.00017, +1, ('humerus', (-0.030, 0.050, 0.300)),   90, 0.020, 0.030),
    ('pronator_teres_humeral', 0.00008, -1, ('humerus', (-0.020, 0.045, -0.010)), 20, 0.100, 0.110),
    ('pronator_teres_ulnar',   0.00008, -1, ('ulna',    (0.010, 0.020, -0.020)),  20, 0.100, 0.110),
    ('pronator_quadratus',     0.00012, -1, ('ulna',    (0.230, 0.012, -0.025)), -60, 0.230, 0.235),
]


def polar(r, deg, x):
    a = math.radians(deg)
    return (x, r * math.cos(a), r * math.sin(a))


def fmt(p):
    return '[%s]' % ', '.join('%.6g mm' % (1e3 * v) for v in p)


def muscle(name, area, action, origin, beta_via, x_via, x_ins):
    # tangent point seen from the via point, on the side the muscle wraps; the insertion lies
    # PHI_UNWRAP further round, so the wrap ends (and the lever arm starts to fall) when the
    # radius has turned by PHI_UNWRAP in the muscle's own direction
    theta_t = beta_via - action * GAMMA
    theta_i = theta_t - action * PHI_UNWRAP
    via = polar(R_VIA, beta_via, x_via)
    ins = polar(R_LEVER * 1.05, theta_i, x_ins)
    body, p = origin
    return f"""  - name: {name}
    type: muscle                      # seed 003 Table 2: A = {area:g} m^2
    path:
      - {{body: {body}, point: {fmt(p)}}}
      - {{body: {body}, point: {fmt(via)}}}      # via point ({R_VIA * 1e3:g} mm from the axis, at {beta_via} deg)
      - {{body: radius, point: {fmt(ins)}}}      # insertion (at {theta_i:.1f} deg)
    wrap:
      - {{type: cylinder, body: radius, center: [0, 0, 0], axis: [1, 0, 0], radius: {R_LEVER * 1e3:g} mm, segment: 1}}
    max_force: {SIGMA * area:.4g} N          # 35 N/cm^2 x A
    optimal_length: initial           # seed 003: resting length = attachment distance, neutral posture
    tendon_slack: 0 m                 # seed 003's force elements span origin to insertion
    pe_area: {area:g} m^2               # seed 003's parallel element, k = 33400 N/m^2
    excitation: 0                     # set by the cyclic protocol
"""


# Seed 003 Table 1: the radius (with its muscles) and the hand bodies, merged into one rigid body
# rotating with the radius (the hand's joints are not moved in pronation-supination). Each
# segment's inertia about its own x-axis is taken about the pronation-supination axis: their
# centres' distances from that axis are not given (a lower bound on the rotational inertia).
SEGMENTS = [  # mass [kg], Ixx, Iyy, Izz [kg m^2]
    ('radius', 0.536, 0.0003, 0.00425, 0.00425),
    ('carpal and metacarpal bones II-V', 0.237, 0.000155, 0.000329, 0.000198),
    ('proximal phalanges II-V', 0.086, 0.55e-4, 0.66e-4, 0.17e-4),
    ('middle phalanges II-V', 0.057, 0.36e-4, 0.38e-4, 0.6e-5),
    ('distal phalanges II-V', 0.025, 0.16e-4, 0.15e-4, 0.2e-5),
    ('thumb metacarpal', 0.021, 0.11e-5, 0.35e-4, 0.35e-4),
    ('thumb proximal phalanx', 0.015, 0.8e-6, 0.2e-5, 0.2e-5),
    ('thumb distal phalanx', 0.01, 0.4e-6, 0.7e-6, 0.7e-6),
]
mass = sum(s[1] for s in SEGMENTS)
ixx = sum(s[2] for s in SEGMENTS)
# transverse inertia: own inertias plus the radius's centre at 116 mm and the hand's at 340 mm
# (assumed, Dempster-like proportions); it only sets the frequencies of the penalty joint
x_r, x_h = 0.116, 0.340
m_h = mass - SEGMENTS[0][1]
x_c = (SEGMENTS[0][1] * x_r + m_h * x_h) / mass
iyy = sum(s[3] for s in SEGMENTS) + SEGMENTS[0][1] * (x_r - x_c) ** 2 + m_h * (x_h - x_c) ** 2

segs = '\n'.join('#   %-34s %.3f kg, Ixx %.3g kg m^2' % (s[0], s[1], s[2]) for s in SEGMENTS)
text = f"""# GENERATED by scripts/make_forearm_cyclic_case.py -- edit that script, not this file.
#
# Seed 003 (Fritz & Geiss): cyclic pronation-supination in the medial, central and lateral parts
# of the range (issue 6, layer C). `mjm run` on this case tunes the muscles' excitation bursts
# so that each movement reverses at the ends of its 30 deg cycle, runs each position as a plain
# case (written to OUT/POSITION/case.yaml) and reports the movement durations beside seed 003
# Table 3. Supination is positive about +x (the pronation-supination axis, distal).
#
# Bodies: humerus and ulna fixed (the elbow held at 90 deg; seed 003 uses triceps activity to
# hold it), radius + hand rotating (seed 003 Table 1, merged):
{segs}
#   total {mass:.3f} kg; about the pronation-supination axis {ixx:.4g} kg m^2 (segment centres
#   taken on the axis: a lower bound)
# Gravity is left out: with the centre on the axis it only loads the radio-ulnar joint.
# Muscles: seed 003 Table 2 cross-sections; F_max = 35 N/cm^2 x A; geometry idealised and
# assumed (see the script's docstring): moment arm {R_LEVER * 1e3:g} mm while wrapped, falling once the
# radius has turned {PHI_UNWRAP:g} deg in the muscle's own direction.
mjm: 1
name: forearm_cyclic_seed003

settings:
  t_end: 2 s                          # replaced per position by the protocol
  integrator: dopri5                  # adaptive: the penalty joint is stiff, the motion slow
  dt: 50 us
  rtol: 1e-7
  atol: 1e-10

output:
  dt: 0.5 ms

bodies:
  - name: humerus
    type: fixed
  - name: ulna
    type: fixed
  - name: radius                      # radius + hand; frame at the radial head centre, x distal
    mass: {mass:.4g} kg
    com: [{x_c * 1e3:.4g} mm, 0, 0]
    inertia: [{ixx:.5g}, {iyy:.5g}, {iyy:.5g}]

tissues:
  # the radius turns about the ulna: a revolute penalty joint (seed 003: a universal joint at the
  # radial head and a cylindrical joint at the distal ulna, together one axis)
  - name: radio_ulnar
    type: joint
    kind: revolute
    body1: ulna
    point1: [0, 0, 0]
    axis1: [1, 0, 0]
    body2: radius
    point2: [0, 0, 0]
    axis2: [1, 0, 0]
    stiffness: 1e6 N/m
    rotational_stiffness: 100 N*m/rad
    damping: 20 N*s/m
    rotational_damping: 0.05 N*m*s/rad
  # passive limit torque, Winters & Stark (1985) form as seed 003 uses it; its parameters for the
  # forearm (Lemay & Crago 1996) are not in the seed: limits at the ends of the normal range,
  # 2 N m at the limit, e-fold per 0.1 rad, and light viscous damping (assumed)
  - name: pronation_limit
    type: joint_limit
    body1: ulna
    body2: radius
    axis: [1, 0, 0]
    lower: -75 deg
    upper: 85 deg
    k_lower: 2 N*m
    rate_lower: 10
    k_upper: 2 N*m
    rate_upper: 10
    damping: 0.005 N*m*s/rad
{''.join(muscle(*m) for m in MUSCLES)}
cyclic:
  angle: {{body1: ulna, body2: radius, axis: [1, 0, 0]}}   # radius about the ulna, supination +
  supinators: [{', '.join(m[0] for m in MUSCLES if m[2] > 0)}]
  pronators: [{', '.join(m[0] for m in MUSCLES if m[2] < 0)}]
  # one burst level for all agonists, fitted so that the central movements take seed 003
  # Table 3's experiment 2 mean (120 and 114 ms); the medial and lateral durations are then
  # predictions
  excitation: {{fit: central, duration: 117 ms}}
  ramp: 1 ms                          # rise and fall of each burst
  movements: 4                        # after the first movement from neutral
  positions:                          # seed 003: starts from neutral to the cycle's first end
    - {{name: medial, range: [-50 deg, -20 deg], first: pronation}}
    - {{name: central, range: [-15 deg, 15 deg], first: pronation}}
    - {{name: lateral, range: [35 deg, 65 deg], first: supination}}
  reference:                          # seed 003 Table 3 [ms]: supination, pronation
    - {{position: medial, experiment_2: [138, 137], experiment_3: [188, 169], seed_simulation: [287, 300]}}
    - {{position: central, experiment_2: [120, 114], experiment_3: [149, 140], seed_simulation: [254, 248]}}
    - {{position: lateral, experiment_2: [149, 135], experiment_3: [191, 171], seed_simulation: [281, 245]}}
"""
out = os.path.join(root, 'cases/forearm/cyclic_seed003.yaml')
with open(out, 'w') as f:
    f.write(text)
print('wrote', out)
