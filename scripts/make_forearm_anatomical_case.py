#!/usr/bin/env python3
"""Writes cases/forearm/anatomical_seed000.yaml: seed 000's forearm question asked again on real
bones (issue 22, part 2) -- the BodyParts3D right radius and ulna (../shared/bones/
bodyparts3d_forearm_right/, read in place), digitised and reconstructed when the case is compiled.

Every landmark is found on the source meshes by the rules below (mm, BodyParts3D's body frame:
+z superior, -x the subject's right, -y anterior); the case carries the resulting numbers, so
rerun this script whenever a rule changes:  python3 scripts/make_forearm_anatomical_case.py

  a0      rough long axis of the forearm: centroid of both bones' vertices in the top 12 % of their
          height minus that of the bottom 12 %
  H       radial head centre: least-squares circle through the radial head's circumference (radius
          vertices 2-11 mm below its top along a0 whose normals are within 17 deg of square to a0),
          in the plane square to the head's axis (the centroid of its top 10 mm minus that of the
          neck, 20-30 mm below the top)
  S       capitulum centre (the humero-radial joint): least-squares sphere through the radial head's
          fovea (vertices within 5 mm of the top, normals within 37 deg of the head's axis, within
          8 mm of the axis)
  Dc      ulnar head centre: least-squares circle through the ulnar head's seat (ulna vertices 5-16
          mm above the ulna's distal end along a0 whose normals face the radius), square to a0
  F       ulnar fovea: where the line from Dc along -a0 leaves the ulna (ray cast)
  E       trochlear notch centre (the humero-ulnar joint): circle through the olecranon's tip, the
          notch's floor and the coronoid's tip in the sagittal plane, refined three times by a
          least-squares circle through the notch's vertices within 2 mm of it whose normals point to
          its centre; medio-lateral position the mean of those vertices
  radial notch margins (annular ligament): ulna vertices within 4 mm of the radius and within 8 mm
          of H along a0; the most anterior and most posterior
  sigmoid notch rims (radio-ulnar ligaments): radius vertices within 4 mm of the ulna in the
          distal 25 mm; the most palmar and most dorsal, at the level of F
  central band (interosseous membrane): on the radius' interosseous crest (its vertex nearest the
          ulna) at 60.5 % of the radius' length from its distal end, to the ulna's crest (its vertex
          nearest the radius) at 36 % of the ulna's length, the middles of the attachments measured
          in 32 forearms (Shen & Su 2019, Chin J Hand Surg 35:136: radius 55-66 %, ulna 30-42 %)

Frames: world = humerus = the ulna's frame at the start, origin E, y along the classical pronation
axis F -> H (proximal), x medial (square to y, towards E from H), z = x × y (anterior), as in
contact_seed000.yaml. The radius' frame is at H with the same axes at the start."""
import math, os, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from meshlib import add, centroid, cross, dot, mul, norm, normals, read_stl, sub, unit

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
shared = os.environ.get('MJM_DATA_DIR') or os.path.join(root, '..', 'shared')
BONES = os.path.join(shared, 'bones', 'bodyparts3d_forearm_right')


def solve(A, b):  # Gauss-Jordan with partial pivoting
    n = len(b)
    M = [list(A[i]) + [b[i]] for i in range(n)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(M[r][c]))
        M[c], M[p] = M[p], M[c]
        for r in range(n):
            if r != c:
                f = M[r][c] / M[c][c]
                for k in range(c, n + 1):
                    M[r][k] -= f * M[c][k]
    return [M[i][n] / M[i][i] for i in range(n)]


def lsq(rows, rhs):
    m = len(rows[0])
    A = [[sum(r[i] * r[j] for r in rows) for j in range(m)] for i in range(m)]
    b = [sum(r[i] * y for r, y in zip(rows, rhs)) for i in range(m)]
    return solve(A, b)


def sphere_fit(P):  # |p|^2 = 2 c.p + k
    x = lsq([[2 * p[0], 2 * p[1], 2 * p[2], 1] for p in P], [dot(p, p) for p in P])
    c = tuple(x[:3])
    return c, math.sqrt(x[3] + dot(c, c))


def circle_fit(P, e1, e2, o):  # in the plane (o; e1, e2): x^2 + y^2 = 2 a x + 2 b y + c
    Q = [(dot(sub(p, o), e1), dot(sub(p, o), e2)) for p in P]
    a, b, c = lsq([[2 * x, 2 * y, 1] for x, y in Q], [x * x + y * y for x, y in Q])
    return add(o, add(mul(e1, a), mul(e2, b))), math.sqrt(c + a * a + b * b)


def ray_hit(V, T, o, d):  # nearest crossing of o + t d, t > 0 (Moller-Trumbore)
    best = None
    for t in T:
        a, b, c = V[t[0]], V[t[1]], V[t[2]]
        e1, e2 = sub(b, a), sub(c, a)
        p = cross(d, e2)
        det = dot(e1, p)
        if abs(det) < 1e-12:
            continue
        s = sub(o, a)
        u = dot(s, p) / det
        q = cross(s, e1)
        v = dot(d, q) / det
        tt = dot(e2, q) / det
        if u >= 0 and v >= 0 and u + v <= 1 and tt > 1e-9 and (best is None or tt < best):
            best = tt
    return add(o, mul(d, best))


def near(P, Q, r):  # the points of P within r of a vertex of Q (the meshes' vertices are ~1.5 mm apart)
    cell = {}
    for q in Q:
        cell.setdefault(tuple(int(math.floor(c / r)) for c in q), []).append(q)
    out = []
    for p in P:
        k = tuple(int(math.floor(c / r)) for c in p)
        if any(norm(sub(p, q)) < r for dx in (-1, 0, 1) for dy in (-1, 0, 1) for dz in (-1, 0, 1)
               for q in cell.get((k[0] + dx, k[1] + dy, k[2] + dz), ())):
            out.append(p)
    return out


U, TU = read_stl(os.path.join(BONES, 'FMA23467.stl'))   # right ulna
R, TR = read_stl(os.path.join(BONES, 'FMA23464.stl'))   # right radius
NU, NR = normals(U, TU), normals(R, TR)
both = U + R
z0, z1 = min(p[2] for p in both), max(p[2] for p in both)
a0 = unit(sub(centroid([p for p in both if p[2] > z1 - 0.12 * (z1 - z0)]),
              centroid([p for p in both if p[2] < z0 + 0.12 * (z1 - z0)])))
lat = sub(centroid(R), centroid(U))
lat = unit(sub(lat, mul(a0, dot(lat, a0))))           # towards the radius
ant = cross(a0, lat)                                  # anterior for a right arm
u = lambda p: dot(p, a0)

# radius: head, capitulum
uR = [u(p) for p in R]
top = max(uR)
circ = [R[i] for i in range(len(R)) if top - 11 < uR[i] < top - 2 and abs(dot(NR[i], a0)) < 0.3]
aR = unit(sub(centroid([R[i] for i in range(len(R)) if uR[i] > top - 10]),
              centroid([R[i] for i in range(len(R)) if top - 30 < uR[i] < top - 20])))
e1 = unit(cross(aR, lat))
H, r_head = circle_fit(circ, e1, cross(aR, e1), centroid(circ))
H = add(H, mul(aR, dot(sub(centroid(circ), H), aR)))
off_axis = lambda p: norm(sub(sub(p, H), mul(aR, dot(sub(p, H), aR))))
fovea_r = [R[i] for i in range(len(R)) if uR[i] > top - 5 and dot(NR[i], aR) > 0.8 and off_axis(R[i]) < 8]
S, r_capitulum = sphere_fit(fovea_r)

# ulna: head, fovea, trochlear notch
uU = [u(p) for p in U]
bottom, topU = min(uU), max(uU)
seat = [U[i] for i in range(len(U)) if bottom + 5 < uU[i] < bottom + 16 and dot(NU[i], lat) > 0.3]
Dc, r_ulnar_head = circle_fit(seat, lat, ant, centroid(seat))
F = ray_hit(U, TU, Dc, mul(a0, -1))

prox = [i for i in range(len(U)) if uU[i] > topU - 35]
P2 = lambda p: (dot(p, ant), u(p))
cor = max(prox, key=lambda i: dot(U[i], ant))
ole = max([i for i in prox if uU[i] > topU - 6], key=lambda i: dot(U[i], ant))
floor = min([i for i in prox if uU[cor] < uU[i] < uU[ole] and dot(NU[i], ant) > 0.4],
            key=lambda i: dot(U[i], ant))
(ax_, ay_), (bx, by), (cx, cy) = P2(U[ole]), P2(U[floor]), P2(U[cor])
d = 2 * (ax_ * (by - cy) + bx * (cy - ay_) + cx * (ay_ - by))
c2 = (((ax_**2 + ay_**2) * (by - cy) + (bx**2 + by**2) * (cy - ay_) + (cx**2 + cy**2) * (ay_ - by)) / d,
      ((ax_**2 + ay_**2) * (cx - bx) + (bx**2 + by**2) * (ax_ - cx) + (cx**2 + cy**2) * (bx - ax_)) / d)
r_notch = math.hypot(ax_ - c2[0], ay_ - c2[1])
for _ in range(3):
    sel = []
    for i in prox:
        q = P2(U[i])
        dist = math.hypot(q[0] - c2[0], q[1] - c2[1])
        to_c = ((c2[0] - q[0]) / dist, (c2[1] - q[1]) / dist)
        if abs(dist - r_notch) < 2 and dot(NU[i], ant) * to_c[0] + dot(NU[i], a0) * to_c[1] > 0.6:
            sel.append(U[i])
    C, r_notch = circle_fit(sel, ant, a0, centroid(sel))
    c2 = P2(C)
E = add(C, mul(lat, dot(sub(centroid(sel), C), lat)))

# frames
y_W = unit(sub(H, F))
x_W = sub(E, H)
x_W = unit(sub(x_W, mul(y_W, dot(x_W, y_W))))
z_W = cross(x_W, y_W)
to_W = lambda p, o: tuple(1e-3 * dot(sub(p, o), e) for e in (x_W, y_W, z_W))  # [m]

# ligament attachments
notch_u = [p for p in near(U, R, 4.0) if abs(u(p) - u(H)) < 8]
annular = {'anterior': max(notch_u, key=lambda p: dot(p, ant)),
           'posterior': min(notch_u, key=lambda p: dot(p, ant))}
sig = [p for p in near(R, U, 4.0) if u(p) < bottom + 25]
rims = {'palmar': max(sig, key=lambda p: dot(p, ant)), 'dorsal': min(sig, key=lambda p: dot(p, ant))}
lo_R = min(uR)
crest_r = min([p for p in R if abs(u(p) - (lo_R + 0.605 * (top - lo_R))) < 4], key=lambda p: dot(p, lat))
crest_u = max([p for p in U if abs(u(p) - (bottom + 0.36 * (topU - bottom))) < 4], key=lambda p: dot(p, lat))


def rot_axis(p, c, n, a):  # p turned by a about the line (c, n)
    v = sub(p, c)
    par = mul(n, dot(v, n))
    perp = sub(v, par)
    return add(c, add(par, add(mul(perp, math.cos(a)), mul(cross(n, perp), math.sin(a)))))


# the central band's length when the radius turns about the classical axis (pronation +)
band = [(a, norm(sub(rot_axis(crest_r, H, y_W, math.radians(a)), crest_u))) for a in range(0, 181, 10)]
band_neutral = dict(band)[90]
band_angle = math.degrees(math.acos(abs(dot(unit(sub(crest_r, crest_u)), a0))))

# quaternion of R_WM (rows x_W, y_W, z_W)
m = [x_W, y_W, z_W]
tr = m[0][0] + m[1][1] + m[2][2]
qw = math.sqrt(max(0.0, 1 + tr)) / 2
qx = math.copysign(math.sqrt(max(0.0, 1 + m[0][0] - m[1][1] - m[2][2])) / 2, m[2][1] - m[1][2])
qy = math.copysign(math.sqrt(max(0.0, 1 - m[0][0] + m[1][1] - m[2][2])) / 2, m[0][2] - m[2][0])
qz = math.copysign(math.sqrt(max(0.0, 1 - m[0][0] - m[1][1] + m[2][2])) / 2, m[1][0] - m[0][1])


def mm(v):
    return '[%s]' % ', '.join('%.4f mm' % (1e3 * c) for c in v)


def placed(o):  # geometry.position for a body frame at o
    return mm(tuple(-c for c in to_W(o, (0, 0, 0))))


# The humero-radial joint S: the fovea's sphere centre, projected onto the line F -> H (it lies
# 1.3 mm off it, within the landmarks' uncertainty: 1.5-1.8 mm mesh edges, 0.6 mm rms circle fit),
# as the classical model has it. It carries compression along the axis and lets the head glide
# across the capitulum: the radial head is oval (its circumference's diameters are printed below),
# and an oval head spinning in the radial notch shifts the radius' axis sideways by half the
# difference of its diameters (Kapandji, The Physiology of the Joints, vol. 1: about 2 mm; 0.65 mm here) --
# which a joint fixed at S cannot do. Transverse stiffness K_GLIDE assumed (the capsule and the
# lateral collateral ligament; no measurement at hand). Variant _rigid_humeroradial: seed 000's
# spherical S, which shows what the glide does; _no_radioulnar: without the radio-ulnar
# ligaments, which shows what holds the distal joint and drives the ulna's sway.
S_axis = add(F, mul(y_W, dot(sub(S, F), y_W)))
K_GLIDE = 10e3  # [N/m] across the axis; 1e7 N/m (the penalty) along it
variants = ['', '_rigid_humeroradial', '_no_radioulnar']
H_W, F_W = to_W(H, E), to_W(F, E)
print('radial head r %.2f mm, capitulum r %.2f mm, ulnar head r %.2f mm, trochlear notch r %.2f mm'
      % (r_head, r_capitulum, r_ulnar_head, r_notch))
e2h = cross(aR, e1)
widths = [max(dot(p, d) for p in circ) - min(dot(p, d) for p in circ)
          for d in (add(mul(e1, math.cos(math.radians(a))), mul(e2h, math.sin(math.radians(a))))
                    for a in range(0, 180, 5))]
print('radial head circumference: widest %.1f mm, narrowest %.1f mm across' % (max(widths), min(widths)))
print('classical axis F->H %.1f mm long, %.2f deg off a0; E %.1f mm from it; S %.2f mm off it'
      % (norm(sub(H, F)), math.degrees(math.acos(dot(y_W, a0))), 1e3 * math.hypot(*to_W(E, F)[::2]),
         1e3 * math.hypot(to_W(S, E)[0] - H_W[0], to_W(S, E)[2] - H_W[2])))
print('central band: %.1f deg to the long axis (Skahen 1997: 21), length %s mm by pronation angle'
      % (band_angle, ' '.join('%.1f' % L for _, L in band)))

# seed 001 Table 1 segments as in contact_seed000.yaml (frames there: x medial, y proximal, z
# anterior, the ulna's origin at the elbow, the radius' at C = 25 mm lateral of the ulnar head,
# 269 mm distal of the elbow): the radial segment's COM lies (-13.4, -188.1, -3.3) mm from the elbow
com_radius_W = (-0.0134, -0.1881, -0.0033)
com_radius_R = sub(com_radius_W, H_W)

box = lambda c, h: '{min: %s, max: %s}' % (mm(sub(c, h)), mm(add(c, h)))
PRUJ_HALF, DRUJ_HALF = (0.030, 0.016, 0.030), (0.030, 0.025, 0.030)  # half-sizes [m]
pruj_box = box(to_W(H, E), PRUJ_HALF)
druj_box = box(to_W(F, E), DRUJ_HALF)
C_S, C_THETA, C_PHI = 37.5e3, 11.75, 1000.0   # contact_seed000.yaml: seed 000 x 1000
K_T, K_R = 1e7, 1e4
K_LIG, PRESTRAIN = 50e3, 0.02                  # contact_seed000.yaml (assumed)
K_CB = 138.24e3                                # Pan, Su & Guo 2009, Chin J Orthop 29:572
E_CART, NU_CART = 5e6, 0.45                    # Li et al. 1999, J Biomech Eng 121:657 (knee)
H_RADIAL_HEAD = 0.98e-3   # Yeung et al. 2015, J Hand Surg Am 40:2364 (dish mean; rim 0.76-1.73)
H_DISTAL_RADIUS = 0.6e-3  # Boyer-type cadaver study, J Hand Surg Am 2013;38:1477 (distal radius)

# The annular ligament as the ring it is: from the notch's anterior margin around the radial head
# to its posterior margin, wrapping a cylinder of the head on the radius (its circumference plus
# the cartilage) on either side of a point 2 mm outside the head opposite the notch, fixed in the
# ulna (the ring's far side); it lets the head spin and pushes an oval head into the notch.
notch_c = centroid(notch_u)
far = sub(H, notch_c)
far = unit(sub(far, mul(aR, dot(far, aR))))
ring_far = add(H, mul(far, r_head + 2.0))
r_ring = r_head + 1e3 * H_RADIAL_HEAD
aR_W = tuple(dot(aR, e) for e in (x_W, y_W, z_W))
cyl = '{type: cylinder, body: radius, center: [0, 0, 0], axis: [%.6f, %.6f, %.6f], radius: %.4f mm, segment: %%d}' % (aR_W + (r_ring,))
annular_text = f'''  - name: annular                     # radial notch: anterior margin -> around the head -> posterior margin
    type: ligament
    path: [{{body: ulna, point: {mm(to_W(annular['anterior'], E))}}},
           {{body: ulna, point: {mm(to_W(ring_far, E))}}},
           {{body: ulna, point: {mm(to_W(annular['posterior'], E))}}}]
    wrap: [{cyl % 0}, {cyl % 1}]
    law: {{type: linear, stiffness: {K_LIG:g} N/m}}
    reference_strain: {PRESTRAIN:g}
'''
ligs = []
for label, p in rims.items():
    ligs.append(('radioulnar_' + label, 'ulnar fovea F -> sigmoid notch %s rim' % label,
                 F_W, to_W(p, H), 'law: {type: linear, stiffness: %g N/m}\n    reference_strain: %g'
                 % (K_LIG, PRESTRAIN)))
ligs.append(('interosseous_central', 'ulnar crest at 36 %% -> radial crest at 60.5 %% of length',
             to_W(crest_u, E), to_W(crest_r, H),
             'law: {type: linear, stiffness: %g N/m}\n    slack_length: %.4f mm   # its length at neutral '
             'rotation about the classical axis: taut from there (Skahen 1997: most strained in neutral)'
             % (K_CB, band_neutral)))

lig_text = annular_text + ''.join(f'''  - name: {n}          # {what}
    type: ligament
    body1: ulna
    point1: {mm(p1)}
    body2: radius
    point2: {mm(p2)}
    {law}
''' for n, what, p1, p2, law in ligs)

geometry = lambda fma, origin: f'''    geometry:
      mesh: shared:bones/bodyparts3d_forearm_right/{fma}.stl
      unit: mm
      digitise: {{points: 30000, noise: 0.05 mm, seed: 1}}   # the FARO-arm chain of seed 002
      fine:   # the articular ends keep the finest edge (the contacts' regions, in this body's frame)
        - {box(to_W(H, origin), PRUJ_HALF)}
        - {box(to_W(F, origin), DRUJ_HALF)}
      orientation: {{quaternion: [{qw:.9f}, {qx:.9f}, {qy:.9f}, {qz:.9f}]}}   # BodyParts3D -> forearm axes
      position: {placed(origin)}'''

def S_text(S_W, S_R, suffix):
    if suffix == '_rigid_humeroradial':
        return f'''  - name: S                           # humero-radial: seed 000's spherical joint at S
    type: joint
    kind: spherical
    body1: radius
    point1: {mm(S_R)}
    body2: humerus
    point2: {mm(S_W)}
    stiffness: 1e+07 N/m
'''
    return f'''  - name: S                           # humero-radial at S: compression along the axis, a glide across it
    type: bushing
    body1: humerus
    frame1: {{position: {mm(S_W)}}}
    body2: radius
    stiffness: ["{K_GLIDE:g} N/m", "1e+07 N/m", "{K_GLIDE:g} N/m", 0, 0, 0]
'''


def case_text(suffix):
    S_W, S_R = to_W(S_axis, E), to_W(S_axis, H)
    ligaments = lig_text if suffix != '_no_radioulnar' else ''.join(
        '  - name: ' + b for b in lig_text.split('  - name: ') if b and not b.startswith('radioulnar_'))
    what = {'': '', '_rigid_humeroradial': '# Variant: the humero-radial joint a rigid spherical joint (seed 000 S), no glide.\n',
            '_no_radioulnar': '# Variant: without the dorsal and palmar radio-ulnar ligaments.\n'}[suffix]
    return f'''# GENERATED by scripts/make_forearm_anatomical_case.py -- edit the script, not this file.
# Seed 000's forearm on real bones (issue 22): the BodyParts3D right radius and ulna, digitised and
# reconstructed when the case is compiled, the radio-ulnar joints as elastic-foundation contact
# between their cartilage layers, the annular, radio-ulnar and interosseous ligaments at landmarks
# found on the meshes (the script says how), the humero-ulnar bushing and the humero-radial S of
# contact_seed000.yaml. The handle turns the radius from the assembled pose (full supination) to
# 180 deg of pronation and back, one equilibrium per 10 deg.
# Geometry: BodyParts3D, Copyright(C) The Database Center for Life Science licensed by CC
# Attribution-Share Alike 2.1 Japan (Mitsuhashi et al. 2009, Nucleic Acids Res 37:D782).
{what}# Run: mjm run cases/forearm/anatomical_seed000{suffix}.yaml -o out/forearm_anatomical{suffix}
mjm: 1
name: forearm_anatomical_seed000{suffix}

settings:
  t_end: 1 s          # virtual time: the handle's table below
  integrator: dopri5  # (unused by a static analysis)
  dt: 1 us

static:
  steps: 36
  force_tol: 0.01 N
  torque_tol: 1e-3 N*m
  translation_tol: 1 um
  rotation_tol: 0.05 deg
  abscissa: {{label: "sweep t [s] (0.5: full pronation)", from: 0, to: 1}}
  helical_axes:
    - name: radius          # the radius' finite helical axis in the ulna against the classical axis
      body: radius
      relative_to: ulna
      reference: {{from: {mm(H_W)}, to: {mm(F_W)}}}   # radial head centre H -> ulnar fovea F

bodies:
  - name: humerus
    type: fixed
  - name: ulna                        # frame at the trochlear notch's centre E
    mass: 0.970 kg                    # seed 001 Table 1 (as contact_seed000.yaml)
    com: [5.0 mm, -95.1 mm, -7.5 mm]
    inertia: [4.19523e-3, 7.00938e-4, 4.36261e-3, -2.38701e-4, 1.85564e-5, 1.96454e-4]
{geometry('FMA23467', E)}
  - name: radius                      # frame at the radial head's centre H
    mass: 0.205 kg                    # seed 001 Table 1
    com: {mm(com_radius_R)}
    inertia: [3.53586e-4, 6.76549e-5, 3.32612e-4, -3.76248e-5, -8.08853e-6, -1.58317e-5]
    position: {mm(H_W)}
{geometry('FMA23464', H)}
  - name: handle                      # turns the radius about the classical axis through c_phi
    type: prescribed
    position: {mm(H_W)}
    orientation: {{axis: [0, 0, 1], angle: 0 deg}}
    motion:
      ry: {{position: {{type: table, points: [[0 s, 0 deg], [0.5 s, 180 deg], [1 s, 0 deg]]}}}}

tissues:
  - name: humero_ulnar
    type: bushing
    body1: humerus
    frame1: {{position: [0, 0, 0]}}
    body2: ulna
    # x, y (c_s), z; rx, ry, rz (c_theta): contact_seed000.yaml's, seed 000's springs x 1000
    stiffness: ["{K_T:g} N/m", "{C_S:g} N/m", "{K_T:g} N/m", "{K_R:g} N*m/rad", "{K_R:g} N*m/rad", "{C_THETA:g} N*m/rad"]
{S_text(S_W, S_R, suffix)}  - name: control
    type: bushing
    body1: handle
    frame1: {{position: [0, 0, 0]}}
    body2: radius
    stiffness: [0, 0, 0, 0, "{C_PHI:g} N*m/rad", 0]   # c_phi (phi - phi*) about the classical axis
{ligaments}
contacts:
  - name: pruj                        # radial head in the radial notch
    body1: ulna
    body2: radius
    law: elastic_foundation
    youngs_modulus: {E_CART / 1e6:g} MPa             # cartilage, Li et al. 1999 (knee; none for the forearm)
    poisson: {NU_CART:g}
    surfaces: bone                    # BodyParts3D bones carry no cartilage: the layers lie outside
    thickness1: {H_RADIAL_HEAD * 1e3:g} mm                 # radial notch: as the radial head (no measurement)
    thickness2: {H_RADIAL_HEAD * 1e3:g} mm                 # radial head, Yeung et al. 2015
    region: {pruj_box}
    moment_point: {mm(H_W)}
  - name: druj                        # ulnar head in the sigmoid notch
    body1: ulna
    body2: radius
    law: elastic_foundation
    youngs_modulus: {E_CART / 1e6:g} MPa
    poisson: {NU_CART:g}
    surfaces: bone
    thickness1: {H_DISTAL_RADIUS * 1e3:g} mm                  # ulnar head: as the distal radius (no measurement)
    thickness2: {H_DISTAL_RADIUS * 1e3:g} mm                  # distal radius, J Hand Surg Am 2013;38:1477
    region: {druj_box}
    moment_point: {mm(F_W)}
'''
for suffix in variants:
    out = os.path.join(root, 'cases', 'forearm', 'anatomical_seed000%s.yaml' % suffix)
    open(out, 'w').write(case_text(suffix))
    print('wrote', os.path.relpath(out, root))
