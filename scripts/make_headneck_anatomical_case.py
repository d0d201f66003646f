#!/usr/bin/env python3
"""Writes cases/headneck/anatomical_nbdl_15g.yaml: the head-neck model on real bones (issue 23,
parts 1 and 2) -- the BodyParts3D C1-C7, T1 and occipital bone (../shared/bones/bodyparts3d_neck/,
read in place) as the data set gives them (not through the digitiser: below), placed as assembled, with
the facet joints as elastic-foundation contact and the ligaments at landmarks of the meshes.
Everything else is the validation case's (nbdl_15g_neck_muscles.yaml) but the integration
tolerances (1e-5, scripts/tolerance_study.py): the T1 drive, the disc bushings' shear, axial and
lateral laws and damping, the Mattucci ligament law, the neck muscles
(scripts/headneck_muscles.py, placed by this neck's joints) and their excitation. Rerun after
changing a rule:  python3 scripts/make_headneck_anatomical_case.py
(--uncovertebral: print a variant's uncovertebral contacts instead, for headneck_pmhs_table.py;
--more-muscles GROUP,... --out FILE: a variant with the OpenSim model's other cervical muscles)

Axes (model = world at the neutral pose): x = -y of the meshes (forward), y = x of the meshes
(the subject's left), z = z (up); origin the centre of T1's vertebral body. Landmarks, each found
on the source meshes (mm; "lateral" = y from the bone's midline, the middle of its y extent;
"midline" = within 2.5 mm of it):
  endplates    vertebral body = midline +-8 mm vertices in front of the canal; its superior
               (inferior) endplate = those whose normal is within 45 deg of +z (-z); centre =
               their centroid, normal = their mean normal
  body centre  the midpoint of the two endplate centres (C2-T1): the body frame's origin. C1:
               the centroid of its vertices. Head: the centre of gravity (below)
  disc centre  the midpoint of the lower body's superior and the upper body's inferior endplate
               centre: the disc bushing's origin, its z the mean of the two endplate normals
               (tilted in the sagittal plane), y lateral
  canal        the widest gap along x between midline vertices (C1: between the anterior and
               posterior arches): in front of it the body (or the anterior arch), behind it the
               lamina and the spinous process
  facet        an articulation = the vertices of both bones within 3 mm of the other bone, on
               one side (C2-T1: lateral > 12 mm; C1-C2: the lateral atlanto-axial joints,
               lateral > 8 mm, and the median one, the dens against the anterior arch; C0-C1:
               the condyles); its centre the centroid of the lower bone's patch, its normal that
               patch's mean normal; its contact region the patches' bounding box grown by GROW,
               faded over FADE inside it
  C0-C1, C1-C2 joint centres: the midpoint of the left and right facet centres
  ALL          the most anterior midline body vertex within 4 mm of the endplate facing the disc
  PLL          the most posterior midline body vertex within 4 mm of that endplate
  LF           the highest (lower bone) / lowest (upper bone) midline lamina vertex within 6 mm
               behind the canal
  ISL          the highest / lowest midline vertex more than 8 mm behind the canal
  CL           one fibre per facet, from 2.5 mm inside the lower articular process to 2.5 mm
               inside the upper one along the facet normal through the facet centre
  head CG      the midpoint of the nasion-inion line (Vital & Senegas 1986, Surg Radiol Anat
               8:169: the head's centre of gravity lies there; nasion = the top of the nasal
               bones at the midline, inion = the occipital's most posterior midline vertex)

Where the assembled bones come closer than the two cartilage layers at an articulation (the data
set's C6-C7 facets overlap by up to 0.64 mm, the dens by 0.57 mm), the upper bone and everything above it
are moved apart by translations, step by step along the normal at the closest point, until every articulation's closest approach is
the layers plus CLEARANCE (printed; no rotation).

Not through the digitiser: mjm mesh reconstruct now repairs the self-intersections a digitised C7
or C6 has at its thin laminae (docs/user-guide.md), but a reconstruction deviates from its source
by up to 0.9 mm, the size of the facets' neutral gaps, which this script finds on the source
meshes; nine reconstructions would also cost about 55 s at every compile. The bones are used as
BodyParts3D gives them (closed, 2-manifold, no self-intersections)."""
import argparse, math, os, shutil, subprocess, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from meshlib import Mesh, add, centroid, mass_properties, matvec, mul, norm, read_stl, rot_y, sub, unit
from panjabi2001_lateral_axial import AXIAL_ROTATION, LATERAL_BENDING, symmetric_target
from headneck_muscles import (MORE_GROUPS, MUSCLE_EXCITATION, TONE_SOLVED, Neck, more_muscles,
                              neck_muscles, osim_neck_muscles)
import headneck_rig_posture as rig_posture

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
shared = os.environ.get('MJM_DATA_DIR') or os.path.join(root, '..', 'shared')
BONES = os.path.join(shared, 'bones', 'bodyparts3d_neck')
FILES = [('T1', 'FMA9165'), ('C7', 'FMA12525'), ('C6', 'FMA12524'), ('C5', 'FMA12523'),
         ('C4', 'FMA12522'), ('C3', 'FMA12521'), ('C2', 'FMA12520'), ('C1', 'FMA12519'),
         ('head', 'skull/FMA52735')]
CHAIN = [b for b, _ in FILES]
LEVELS = [('C7T1', 'T1', 'C7'), ('C6C7', 'C7', 'C6'), ('C5C6', 'C6', 'C5'), ('C4C5', 'C5', 'C4'),
          ('C3C4', 'C4', 'C3'), ('C2C3', 'C3', 'C2'), ('C1C2', 'C2', 'C1'), ('C0C1', 'C1', 'head')]

# OpenSim neck model masses (../shared/reference/README.md), as the validation case
MASS = {'C7': 0.523, 'C6': 0.454, 'C5': 0.384, 'C4': 0.379, 'C3': 0.376, 'C2': 0.526, 'C1': 0.418}
HEAD_MASS = 4.2                      # [kg] the validation case's, within Beier et al. 1979's 3.66-5.76
HEAD_GYRATION = (68.9, 71.8, 58.5)   # [mm] mean radii of gyration, Beier et al. 1980 (X', Y', Z')
# Facet cartilage (no cervical modulus at hand: the forearm case's, Li et al. 1999, J Biomech Eng
# 121:657, knee); thickness 0.4 mm per layer: assumed, the order of the cryomicrotomy measurements of
# Yoganandan et al. 2003 (Spine 28:2317), whose values are not at hand
E_CART, NU_CART, H_CART = 5.0, 0.45, 0.4     # [MPa], [-], [mm]
# The layers' law: Blankevoort et al. (1991, J Biomech Eng 113:263)'s nonlinear foundation,
# p = -K ln(1 - d/h), which rises without bound as the layers close (past d/h = 0.99 along its
# tangent). The linear foundation (until session 34) let the bones pass through each other: in
# the twist test C4-C5 and C5-C6's layers closed by 0.90-1.21 mm of their 0.8 mm at 20-29 MPa.
FACET_LAW = 'elastic_foundation_nonlinear'
CLEARANCE = 0.1                              # [mm] the least gap left between the layers
REACH = 3.0                                  # [mm] an articulation's vertices
GROW = 6.0                                   # [mm] the contact regions beyond the articulations
# [mm] the regions' fade (docs/case-format.md, region.fade): a regularisation, not anatomy. A
# hard box drops or adds a penetrated vertex's whole force as the bones slide across its faces,
# and the adaptive steps then shrink to the jump: the Kang lateral and twist runs stalled at
# 90-130 ms (sessions 20-25), a vertex 1.35 mm deep crossing C4-C5's lateral bound. Within 1 mm
# inside a box's faces (the meshes' median edge is 1.1-1.3 mm) the force goes in and out
# continuously; the boxes stay the bounds (the uncovertebral lips stay out).
FADE = 1.0
# [-] the least share of a lateral bending or axial rotation target the disc bushing carries
# (calibration min_share): removing the posterior elements decreased the cervical motion
# segments' stiffnesses by at most 50 % in every mode (Moroney et al. 1988, J Biomech
# 21:769-779), so the disc alone carries at least about half the segment's moment
DISC_SHARE = 0.5
# The neck muscles' parallel element (session 33): Thelen 2003's (J Biomech Eng 125:70, eq. 3),
# F_PE = F_max (exp(4 eps/eps0) - 1)/(exp(4) - 1), at his young adults' eps0 = 0.6 (OpenSim's
# Thelen2003Muscle default too), for the volunteers and the cadavers alike (one parameter set;
# his older adults' 0.5, the specimens' ages, is a variant: docs/validation-headneck.md). Seed
# 003's element on F_max / 35 N/cm^2, which the synthetic neck keeps, carries 2-2.6 times less
# at 20-60 % strain (0.027 against 0.052 F_max at 20 %) and about as much at 80 %.
PASSIVE_STRAIN = 0.6
# Past a disc's calibrated flexion table (Panjabi 2001 and Nightingale 2007 end at 3.5 N m, 6-9
# deg) its law continues with the measured flexion stiffness of whole mid-lower cervical
# intervertebral joints: 1.03 +- 0.11 N m/deg quasi-static, 0.80-1.35 over 5 specimens, to
# 11-15 deg (Voo, Pintar, Yoganandan & Liu 1998, J Biomech Eng 120:693-696), instead of the
# table's end slope (no data). The disc takes it alone because past their failure deflection
# the Mattucci ligaments hold their force with no stiffness. C2-C3 to C7-T1; the upper cervical
# joints are another anatomy and keep their end slopes.
VOO_FLEXION_STIFFNESS = '1.03'                 # [N m/deg]
VOO_LEVELS = ('C2C3', 'C3C4', 'C4C5', 'C5C6', 'C6C7', 'C7T1')


def to_model(p, o):
    return (-(p[1] - o[1]), p[0] - o[0], p[2] - o[2])


def load(paths=None):
    """The bones in model axes about T1's body centre, and that centre in the meshes' frame;
    `paths` {bone: binary STL in the data set's frame, mm}, by default the data set's meshes."""
    paths = paths or {b: os.path.join(BONES, f + '.stl') for b, f in FILES}
    raw = {b: read_stl(paths[b]) for b, _ in FILES}
    V, T = raw['T1']
    c = body_centre(Mesh([to_model(v, (0.0, 0.0, 0.0)) for v in V], T))
    origin = (c[1], -c[0], c[2])   # to_model inverted
    return {b: Mesh([to_model(v, origin) for v in V], T) for b, (V, T) in raw.items()}, origin


def lateral_mid(m):
    ys = [v[1] for v in m.V]
    return (min(ys) + max(ys)) / 2


def midline(m, half=2.5):
    yc = lateral_mid(m)
    return [i for i, v in enumerate(m.V) if abs(v[1] - yc) < half]


def canal(m):
    """(x of the canal's front wall, x of its back wall): the widest gap in x between midline
    vertices."""
    xs = sorted(m.V[i][0] for i in midline(m))
    gaps = [(b - a, a, b) for a, b in zip(xs, xs[1:])]
    _, back, front = max(gaps)
    return front, back


def body_vertices(m):
    front, _ = canal(m)
    yc = lateral_mid(m)
    return [i for i, v in enumerate(m.V) if abs(v[1] - yc) < 8 and v[0] >= front - 0.5]


def endplate(m, sign):
    ids = [i for i in body_vertices(m) if sign * m.N[i][2] > math.cos(math.radians(45))]
    return centroid([m.V[i] for i in ids]), unit(centroid([m.N[i] for i in ids]))


def body_centre(m):
    return mul(add(endplate(m, 1)[0], endplate(m, -1)[0]), 0.5)


def near(A, B, reach=REACH):
    """The indices of A's vertices within reach of B."""
    return [i for i, v in enumerate(A.V) if B.closest(v, reach)]


def articulations(level, L, U):
    """{name: (lower patch, upper patch)} as vertex index lists, per articulation of a level."""
    yc = lateral_mid(L)
    lo, up = near(L, U), near(U, L)
    def pick(rule):
        return ([i for i in lo if rule(L.V[i])], [i for i in up if rule(U.V[i])])
    if level == 'C0C1':
        return {'left': pick(lambda v: v[1] > yc), 'right': pick(lambda v: v[1] < yc)}
    if level == 'C1C2':
        ant = centroid([L.V[i] for i in body_vertices(L)])[0] - 12   # the lateral masses lie forward
        return {'left': pick(lambda v: v[1] - yc > 8 and v[0] > ant),
                'right': pick(lambda v: v[1] - yc < -8 and v[0] > ant),
                'dens': pick(lambda v: abs(v[1] - yc) <= 8 and v[2] > min(w[2] for w in U.V) - 1)}
    return {'left': pick(lambda v: v[1] - yc > 12), 'right': pick(lambda v: v[1] - yc < -12)}


def closest_approach(L, U, patches):
    """The least signed gap over an articulation's vertices (both ways) and the direction in
    which moving U opens it."""
    best = (1e9, None)
    lp, up = patches
    for i in up:
        r = L.closest(U.V[i], REACH + 2)
        if r and r[0] < best[0]:
            best = (r[0], L.FN[r[2]])
    for i in lp:
        r = U.closest(L.V[i], REACH + 2)
        if r and r[0] < best[0]:
            best = (r[0], mul(U.FN[r[2]], -1))
    return best


def separate(M):
    """Moves each bone (and those above) so that no articulation is closer than the layers."""
    shift = {b: (0.0, 0.0, 0.0) for b in CHAIN}
    need = 2 * H_CART + CLEARANCE
    report = []
    for level, lo, upb in LEVELS:
        arts = articulations(level, M[lo], M[upb])
        before = min(closest_approach(M[lo], M[upb], p)[0] for p in arts.values())
        total = (0.0, 0.0, 0.0)
        for _ in range(60):
            worst = min((closest_approach(M[lo], M[upb], p) for p in arts.values()), key=lambda g: g[0])
            if worst[0] >= need - 1e-3:
                break
            d = mul(worst[1], need - worst[0] + 0.01)
            total = add(total, d)
            for b in CHAIN[CHAIN.index(upb):]:
                M[b] = M[b].moved(d)
                shift[b] = add(shift[b], d)
        after = min(closest_approach(M[lo], M[upb], p)[0] for p in arts.values())
        report.append((level, before, after, total))
    return shift, report


def grown_box(pts):
    """The points' bounding box grown by GROW: ([min x, y, z], [max x, y, z])."""
    return ([min(p[k] for p in pts) - GROW for k in range(3)],
            [max(p[k] for p in pts) + GROW for k in range(3)])


def contact_lines(header, lo, up, box, centre, rel):
    """A cartilage contact between lo and up (the facets' law and layers) in the region `box`,
    faded over FADE, moments about `centre`; `header` is the name line's text after '- name: '."""
    return ['  - name: %s' % header,
            '    body1: %s' % lo,
            '    body2: %s' % up,
            '    law: %s    # Blankevoort et al. 1991: the layers close, the bones do not meet' % FACET_LAW,
            '    youngs_modulus: %g MPa          # cartilage, Li et al. 1999 (knee; none for the spine at hand)' % E_CART,
            '    poisson: %g' % NU_CART,
            '    surfaces: bone                  # BodyParts3D bones carry no cartilage: the layers lie outside',
            '    thickness1: %g mm                 # assumed (Yoganandan et al. 2003 measured it; values not at hand)' % H_CART,
            '    thickness2: %g mm' % H_CART,
            '    region: {min: %s, max: %s, fade: %g mm}' % (rel(lo, box[0]), rel(lo, box[1]), FADE),
            '    moment_point: %s          # the joint centre' % rel(lo, centre)]


def facet_frames(level, L, U, arts):
    out = {}
    for name, (lp, up) in arts.items():
        c = centroid([L.V[i] for i in lp])
        n = unit(centroid([L.N[i] for i in lp]))
        lo, hi = grown_box([L.V[i] for i in lp] + [U.V[i] for i in up])
        # the box stops at the side's own bound: it must not reach the uncovertebral region
        # (the vertebral bodies' lateral lips, as close as 0.15 mm in the data set) or the dens
        yc, bound = lateral_mid(L), (8 if level == 'C1C2' else 12)
        if level != 'C0C1':
            if name == 'left': lo[1] = max(lo[1], yc + bound)
            elif name == 'right': hi[1] = min(hi[1], yc - bound)
            else: lo[1], hi[1] = max(lo[1], yc - bound), min(hi[1], yc + bound)
        out[name] = {'centre': c, 'normal': n, 'box': (tuple(lo), tuple(hi)), 'n': (len(lp), len(up))}
    return out


def midline_landmarks(m, facing):
    """ALL, PLL, LF, ISL attachments of a vertebra at its endplate facing `facing` (+1: the disc
    above, -1: below), in model coordinates."""
    mid = midline(m)
    front, back = canal(m)
    body = [i for i in mid if m.V[i][0] >= front - 0.5]
    post = [i for i in mid if m.V[i][0] <= back + 0.5]
    z_end = max(m.V[i][2] for i in body) if facing > 0 else min(m.V[i][2] for i in body)
    near_end = [i for i in body if abs(m.V[i][2] - z_end) <= 4]
    ALL = max((m.V[i] for i in near_end), key=lambda v: v[0])
    PLL = min((m.V[i] for i in near_end), key=lambda v: v[0])
    lam = [m.V[i] for i in post if m.V[i][0] >= back - 6]
    sp = [m.V[i] for i in post if m.V[i][0] <= back - 8]
    key = (lambda v: v[2]) if facing > 0 else (lambda v: -v[2])
    return {'ALL': ALL, 'PLL': PLL, 'LF': max(lam, key=key), 'ISL': max(sp, key=key)}


NASAL = ('FMA53647', 'FMA53648')   # right and left nasal bones


def head_cg(M, origin, nasal_tops=None, placed=None):
    """(nasion, inion, their midpoint) in model coordinates; `nasal_tops` the nasal bones' top
    points in the data set's frame (by default their meshes' highest vertices); `placed` (R, t)
    the head's placement (build's `posed`), applied to the nasion as to the occipital."""
    if nasal_tops is None:
        nasal_tops = [max(read_stl(os.path.join(BONES, 'skull', f + '.stl'))[0], key=lambda v: v[2])
                      for f in NASAL]
    nasion = mul(add(*[to_model(p, origin) for p in nasal_tops]), 0.5)
    if placed:
        nasion = add(matvec(placed[0], nasion), placed[1])
    occ = M['head']
    inion = min((occ.V[i] for i in midline(occ)), key=lambda v: v[0])
    return nasion, inion, mul(add(nasion, inion), 0.5)


def mm(p):
    return '[%.4f mm, %.4f mm, %.4f mm]' % tuple(p)


def tilt(n):
    """The rotation about y [deg] that takes +z onto n's sagittal projection."""
    return math.degrees(math.atan2(n[0], n[2]))


def build(paths=None, nasal_tops=None, posed=None):
    """Every landmark, frame, gap and mass property of the case, found on the bones `paths` (by
    default the data set's meshes; the digitised twin: their reconstructions, below); `posed`
    {bone: (R, t)} places each bone by x -> R x + t in model coordinates before anything is found
    on it (the rigs' posture, below)."""
    M, origin = load(paths)
    if posed:   # each bone placed rigidly first (the rigs' posture, --posture rig)
        M = {b: M[b].transformed(*posed[b]) for b in CHAIN}
    # the head's centre of gravity on the bones as placed, then moved with the head (before
    # session 33 the inion was taken after the move and the move added again: 2 mm too high)
    nasion, inion, cg = head_cg(M, origin, nasal_tops, posed['head'] if posed else None)
    shift, report = separate(M)
    cg = add(cg, shift['head'])
    mp = {b: mass_properties(M[b].V, M[b].T) for b in CHAIN}   # after the shift: world, mm
    # body frames (world at the neutral pose, axes parallel to it)
    O = {}
    for b in CHAIN[:-1]:
        O[b] = body_centre(M[b]) if b not in ('C1', 'C2') else mp[b][1]
    O['head'] = cg
    joints, facets, ligs = {}, {}, []
    for level, lo, up in LEVELS:
        L, U = M[lo], M[up]
        arts = articulations(level, L, U)
        facets[level] = facet_frames(level, L, U, arts)
        if level in ('C0C1', 'C1C2'):
            c = mul(add(facets[level]['left']['centre'], facets[level]['right']['centre']), 0.5)
            joints[level] = (c, 0.0)
        else:
            (cl, nl), (cu, nu) = endplate(L, 1), endplate(U, -1)
            joints[level] = (mul(add(cl, cu), 0.5), tilt(unit(sub(nl, nu))))
        if level not in ('C0C1', 'C1C2'):
            a, b = midline_landmarks(L, 1), midline_landmarks(U, -1)
            for g in ('ALL', 'PLL', 'LF', 'ISL'):
                ligs.append((level, g, lo, a[g], up, b[g], g))
        for side in ('left', 'right'):
            f = facets[level][side]
            ligs.append((level, 'CL' + side[0], lo, sub(f['centre'], mul(f['normal'], 2.5)),
                         up, add(f['centre'], mul(f['normal'], 2.5 + 2 * H_CART + CLEARANCE)), 'CL'))
    return locals()


# The digitised twin (anatomical_digitised_nbdl_15g.yaml, issue 23 item 1): every bone through
# the surface pipeline as the case compiles — seed 002's FARO-arm chain simulated on the source
# surface (30 000 points, 0.05 mm noise, as the anatomical forearm; one seed per bone) and the
# cloud reconstructed by CGAL at one edge, the source meshes' own mean edge (1.45-1.67 mm,
# mjm mesh check): the default curvature-following edge, 0.5-0.7 mm here, gave 8 x the
# triangles, 30 x the contact cost and the same NBDL response to 0.1 deg
# (docs/validation-headneck.md, "The neck through the digitiser"). The vertebrae's centres of mass
# and inertias are the reconstructions' (geometry.mass: a uniform solid of the cited mass); its
# landmarks, frames and gaps are the source meshes'. With --twin-landmarks reconstructed (a
# variant, not committed) they are found on reconstructions instead, as for a subject with only
# digitised clouds: the same chain run by the command line (digitised_bones), the rules above
# applied to its surfaces, the nasion the digitised nasal bones' highest points (the head's
# centre of gravity needs it), the calibrated disc laws the source case's. Measured: landmarks
# up to 5.8 mm and disc tilts up to 7.8 deg from the source's, the same rear impact, and a tone
# under gravity that the solver balances for some reconstructions of the same clouds only
# (docs/validation-headneck.md, "Landmarks on the reconstructions").
DIGITISE = '{points: 30000, noise: 0.05 mm, seed: %d}'
DIGITISED_EDGE = '1.5 mm'
NASAL_SEEDS = (10, 11)   # the nasal bones' digitiser seeds (the bones' are 1-9, CHAIN order)


def mjm_run(mjm, *args):
    subprocess.run([mjm] + list(args), check=True, stdout=subprocess.DEVNULL)


def digitise(mjm, mesh, seed, cloud):
    """The case's digitiser settings (DIGITISE) by the command line."""
    mjm_run(mjm, 'mesh', 'digitise', mesh, '--unit', 'mm', '--points', '30000', '--noise', '0.05mm',
            '--seed', str(seed), '-o', cloud)


def read_xyz(path):
    return [tuple(float(c) for c in line.split()[:3]) for line in open(path) if line.strip() and line[0] != '#']


def cloud_top(P, radius=1.0, neighbours=8):
    """The highest point of a digitised cloud that has `neighbours` others within `radius` [mm]
    (the digitiser's outliers lie alone, up to 3 mm off the surface)."""
    cell = {}
    for i, p in enumerate(P):
        cell.setdefault(tuple(int(math.floor(c / radius)) for c in p), []).append(i)
    def dense(p):
        k = tuple(int(math.floor(c / radius)) for c in p)
        n = 0
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for j in cell.get((k[0] + dx, k[1] + dy, k[2] + dz), ()):
                        n += norm(sub(P[j], p)) <= radius
        return n - 1 >= neighbours
    return next(p for p in sorted(P, key=lambda v: -v[2]) if dense(p))


def digitised_bones(mjm, work):
    """Each bone digitised and reconstructed as the twin's case compiles it, by the command line
    ({bone: reconstructed STL}), and the digitised nasal bones' tops: what a subject with only
    digitised clouds has. Derived files: they go to `work`, never into the repository."""
    if not os.path.isfile(mjm):
        raise SystemExit('make_headneck_anatomical_case.py: the twin is found on reconstructions '
                         'made by %s: build mjm first, or give --mjm PATH' % mjm)
    os.makedirs(work, exist_ok=True)
    paths = {}
    for b, f in FILES:
        cloud, rec = os.path.join(work, b + '.xyz'), os.path.join(work, b + '.stl')
        digitise(mjm, os.path.join(BONES, f + '.stl'), 1 + CHAIN.index(b), cloud)
        mjm_run(mjm, 'mesh', 'reconstruct', cloud, '--unit', 'mm', '--edge', DIGITISED_EDGE.replace(' ', ''),
                '-o', rec, '-q')
        paths[b] = rec
    tops = []
    for f, seed in zip(NASAL, NASAL_SEEDS):
        cloud = os.path.join(work, f + '.xyz')
        digitise(mjm, os.path.join(BONES, 'skull', f + '.stl'), seed, cloud)
        tops.append(cloud_top(read_xyz(cloud)))
    return paths, tops


def landmark_differences(g, t):
    """How far each kind of landmark found on the reconstructions (t) lies from the one found on
    the source meshes (g), in mm: {kind: (mean, largest, where)}."""
    rows = {}
    def put(kind, where, a, b):
        rows.setdefault(kind, []).append((norm(sub(a, b)), where))
    for b in CHAIN:
        put('body frame origin', b, g['O'][b], t['O'][b])
        put('bone moved apart by', b, g['shift'][b], t['shift'][b])
    for level, _, _ in LEVELS:
        put('joint (disc) centre', level, g['joints'][level][0], t['joints'][level][0])
        for side in g['facets'][level]:
            put('facet centre', level + ' ' + side, g['facets'][level][side]['centre'],
                t['facets'][level][side]['centre'])
    for a, b in zip(g['ligs'], t['ligs']):
        assert a[:2] == b[:2]
        put('ligament attachment', '%s %s' % a[:2], a[3], b[3])
        put('ligament attachment', '%s %s' % a[:2], a[5], b[5])
    tilt_d = [(abs(g['joints'][lv][1] - t['joints'][lv][1]), lv) for lv, _, _ in LEVELS]
    out = {k: (sum(d for d, _ in v) / len(v), max(v)[0], max(v)[1]) for k, v in rows.items()}
    out['disc tilt [deg]'] = (sum(d for d, _ in tilt_d) / len(tilt_d), max(tilt_d)[0], max(tilt_d)[1])
    return out


IDENTITY = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
TO_MODEL = ((0.0, -1.0, 0.0), (1.0, 0.0, 0.0), (0.0, 0.0, 1.0))   # to_model's rotation (rows)


def matmul(A, B):
    return tuple(tuple(sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)) for i in range(3))


def quaternion(R):
    """[w, x, y, z] of a rotation matrix (rows), w >= 0 (Shepperd's method: the largest
    diagonal term first)."""
    t = R[0][0] + R[1][1] + R[2][2]
    if t > 0:
        w = math.sqrt(1 + t) / 2
        return (w, (R[2][1] - R[1][2]) / (4 * w), (R[0][2] - R[2][0]) / (4 * w), (R[1][0] - R[0][1]) / (4 * w))
    i = max(range(3), key=lambda k: R[k][k])
    j, k = (i + 1) % 3, (i + 2) % 3
    r = math.sqrt(1 + R[i][i] - R[j][j] - R[k][k])
    q = [0.0] * 4
    q[0] = (R[k][j] - R[j][k]) / (2 * r)
    q[1 + i], q[1 + j], q[1 + k] = r / 2, (R[j][i] + R[i][j]) / (2 * r), (R[k][i] + R[i][k]) / (2 * r)
    return tuple(-x for x in q) if q[0] < 0 else tuple(q)


def neck_joints(joints):
    """{body: (x, z) of the joint below it} for headneck_muscles.Neck."""
    joint = {b: (joints[lv][0][0], joints[lv][0][2]) for lv, _, b in LEVELS}
    joint['T1'] = joint['C7']
    return joint


class PlacedNeck(Neck):
    """The assembled neck's muscle attachments, each carried with its bone to the posed neck:
    a world point of the assembled neck on `body` goes to place[body](p), then into the posed
    body frame (origins O)."""
    def __init__(self, joint, origin, place, O):
        super().__init__(joint, origin)
        self.place, self.O = place, O

    def local(self, body, p):
        return sub(self.place[body](p), self.O[body])


# The PMHS rigs' posture (--posture rig; a variant, not the shipped cases): T1 turned forward
# to the rigs' 24.5 deg, every subaxial level extended alike until the condyles stand above T1,
# the upper two joints turned until the head is as assembled (scripts/headneck_rig_posture.py
# says why and solves it); the bones placed so before anything is found on them, so that
# the discs, ligaments, facets' gaps and muscles are at their neutral in that posture.
def rig_build():
    g0 = build()
    O0, joints0, shift0 = g0['O'], g0['joints'], g0['shift']
    bodies = {b: (0.0, 0.0, 0.0) if b == 'T1' else O0[b] for b in CHAIN}
    levels = {lv: (lo, sub(joints0[lv][0], O0[lo])) for lv, lo, _ in LEVELS}
    tilt_, a, b_, P = rig_posture.solve(bodies, levels, tilt(endplate(g0['M']['T1'], 1)[1]))
    posed, turn = {}, {}
    for b in CHAIN:
        th, o = P[b]
        R = rot_y(th)
        turn[b] = (R, bodies[b], tuple(o))
        posed[b] = (R, add(matvec(R, sub(shift0[b], bodies[b])), o))   # on the unmoved bones
    g = build(posed=posed)
    # an assembled neck's point p on bone b: R (p - O0) + o, then the posed neck's move apart
    g['place'] = {b: (lambda p, R=R, c=c, o=o, d=g['shift'][b]: add(add(matvec(R, sub(p, c)), o), d))
                  for b, (R, c, o) in turn.items()}
    g['assembled'], g['posture'] = g0, (tilt_, a, b_)
    return g


def case_text(g, digitised=False, more=()):
    """The case of build()'s g; `more`: groups of the Mortensen model's other cervical
    muscles added (headneck_muscles.MORE_GROUPS; the variant --more-muscles)."""
    M, O, mp, joints, facets, ligs = g['M'], g['O'], g['mp'], g['joints'], g['facets'], g['ligs']
    rel = lambda b, p: mm(sub(p, O[b]))
    L = []
    w = L.append
    w('# GENERATED by scripts/make_headneck_anatomical_case.py -- edit the script, not this file.')
    w('# The head-neck model on real bones (issue 23): BodyParts3D T1, C7..C1 and the occipital bone,')
    if digitised:
        w('# each digitised (a simulated FARO arm on the source surface) and reconstructed by CGAL as')
        w('# the case compiles (kept across runs: docs/user-guide.md), the facet joints as elastic-foundation')
    else:
        w('# read as the data set gives them, the facet joints as elastic-foundation')
    w('# contact, the ligaments at landmarks of the meshes (the script says how each was found); the')
    w('# T1 drive, disc laws, muscles and excitation of nbdl_15g_neck_muscles.yaml. x forward, z up,')
    w('# y to the left; the world origin at the centre of T1\'s vertebral body; the head frame at its')
    w('# centre of gravity. Compare with')
    w('#   mjm compare OUT --reference cases/headneck/reference/nbdl_15g.yaml')
    if digitised:
        w('# The twin of anatomical_nbdl_15g.yaml, which reads the bones as the data set gives them:')
        if 'differences' in g:   # --twin-landmarks reconstructed: a variant, not the committed twin
            w('# the vertebrae\'s centres of mass and inertias are the reconstructions\' (geometry.mass), and')
            w('# every landmark, frame and gap was found by the script on reconstructions of the same clouds')
            w('# (the nasion on the digitised nasal bones), not on the source meshes; the calibrated disc')
            w('# laws are the source case\'s. Landmarks against the source case\'s [mm, mean / largest]:')
            for kind, (mean, big, where) in sorted(g['differences'].items()):
                w('#   %s: %.2f / %.2f (%s)' % (kind, mean, big, where))
        else:
            w('# the vertebrae\'s centres of mass and inertias are the reconstructions\' (geometry.mass), the')
            w('# placement, landmarks and gaps the source meshes\', found by the script.')
    w('# Geometry: BodyParts3D, Copyright(C) The Database Center for Life Science licensed by CC')
    w('# Attribution-Share Alike 2.1 Japan (Mitsuhashi et al. 2009, Nucleic Acids Res 37:D782).')
    w('# Bones moved apart from the assembled pose where closer than the cartilage [mm]:')
    for level, before, after, d in g['report']:
        if norm(d) > 0:
            w('#   %s: closest %.2f -> %.2f, the upper bones by [%.2f, %.2f, %.2f]' % ((level, before, after) + d))
    # the head's weight carried before the pulse (issue 23 item 3, issue 24 item 2)
    w('# Gravity: the run starts from the static equilibrium nearest the pose given, the neck muscles\'')
    w('# constant tone solved with it (docs/case-format.md, initial_equilibrium.tone): the volunteers')
    w('# sat braced, their heads carried. The PMHS variants drop both: cadavers have no tone, and the')
    w('# passive neck finds no equilibrium under the head\'s weight (docs/validation-headneck.md).')
    if g.get('posture'):
        w('# VARIANT (not a shipped case), make_headneck_anatomical_case.py --posture rig: the bones in the')
        w('# PMHS rigs\' posture (scripts/headneck_rig_posture.py): T1 turned %.2f deg forward, each subaxial' % math.degrees(g['posture'][0]))
        w('# level %.2f deg and C1-C2, C0-C1 %.2f deg each (flexion positive), everything found on them' % tuple(math.degrees(x) for x in g['posture'][1:]))
        w('# there; the calibrated disc laws the assembled neck\'s.')
    w('mjm: 1')
    w('name: headneck_anatomical%s_nbdl_15g' % ('_digitised' if digitised else '_rig' if g.get('posture') else ''))
    w('gravity: [0, 0, -9.81]')
    # Converged where a Newton step moves no bone by 0.1 um and 0.001 deg (the calibration's
    # step tolerances), or at the default 1e-6 N and 1e-8 N m. The facets touch under the
    # head's weight (C4-C5 ... C6-C7, 2-14 N), and each vertex that touches is a kink of the
    # residual: with the head's centre of gravity placed right (session 33) a C6-C7 vertex lies
    # within 10 nm of touching at the equilibrium, the one-sided slopes differ from 1e-8 m on,
    # and Newton's steps (10-100 nm) crept from 5e-5 N to 4e-7 N and 1.2e-7 N m in 100
    # iterations, with central or hundredfold finer differences alike (tried); by the step, 4
    # iterations and 6e-5 N, 1.5e-6 of the head's weight. Sessions 28-32 converged to 1e-8 N
    # in 5 iterations (the old placement had no vertex that near).
    w('initial_equilibrium: {tone: {muscles: all, pose: solved}, translation_tol: 0.1 um, rotation_tol: 1e-3 deg}')
    # the settings, output and T1's drive as the validation case has them, line for line
    base = open(os.path.join(root, 'cases', 'headneck', 'nbdl_15g_neck_muscles.yaml')).read()
    L.extend(base[base.index('settings:\n'):base.index('  - name: C7\n')].rstrip('\n').split('\n'))
    # but the tolerances: the loosest of 1e-7 ... 1e-4 that changes no head, level or contact
    # history of this case and its four PMHS tests by 1 % of its peak from the 1e-7 run's
    # (python3 scripts/tolerance_study.py, docs/performance.md)
    for key, note in (('rtol', ''), ('atol', '    # scripts/tolerance_study.py: converged to 1 %')):
        i = L.index('  %s: 1e-6' % key)  # ValueError: the validation case's settings changed
        L[i] = '  %s: 1e-5%s' % (key, note)
    for b, f in FILES:
        if b != 'T1':
            w('  - name: %s' % b)
        if b == 'head':
            w('    mass: %g kg                      # the validation case\'s, within Beier et al. 1979' % HEAD_MASS)
            I = [HEAD_MASS * (k * 1e-3) ** 2 for k in HEAD_GYRATION]
            w('    inertia: [%.5g, %.5g, %.5g]   # m k^2, Beier et al. 1980 mean radii of gyration %g, %g, %g mm' % (tuple(I) + HEAD_GYRATION))
        elif b != 'T1' and digitised:
            pass  # geometry.mass below: the reconstructed bone as a uniform solid of the cited mass
        elif b != 'T1':
            vol, c, I = mp[b]
            k = MASS[b] / vol * 1e-6   # [kg/mm^3 -> kg m^2 per mm^5]
            w('    mass: %g kg                    # OpenSim neck model' % MASS[b])
            w('    com: %s        # the mesh\'s centroid' % rel(b, c))
            w('    inertia: [%.5g, %.5g, %.5g, %.5g, %.5g, %.5g]   # the mesh as a uniform solid of this mass' %
              (I[0][0] * k, I[1][1] * k, I[2][2] * k, I[0][1] * k, I[0][2] * k, I[1][2] * k))
        if b != 'T1':
            w('    position: %s' % mm(O[b]))
        w('    geometry:')
        w('      mesh: shared:bones/bodyparts3d_neck/%s.stl' % f)
        w('      unit: mm')
        if digitised:
            w('      digitise: %s   # seed 002\'s digitiser, simulated' % (DIGITISE % (1 + CHAIN.index(b))))
            w('      edge: %s                   # the source meshes\' mean edge (script: DIGITISED_EDGE)' % DIGITISED_EDGE)
            if b not in ('T1', 'head'):
                w('      mass: %g kg                 # OpenSim neck model; com and inertia: the reconstruction as a uniform solid' % MASS[b])
        # p_B = R p_file + t: the file origin's place in the body frame
        R, t = g['posed'][b] if g.get('posed') else (IDENTITY, (0.0, 0.0, 0.0))
        if R == IDENTITY:
            w('      orientation: {quaternion: [0.707106781, 0, 0, 0.707106781]}   # BodyParts3D -> model axes')
        else:
            w('      orientation: {quaternion: [%.9f, %.9f, %.9f, %.9f]}   # BodyParts3D -> model axes, then the rig\'s posture'
              % quaternion(matmul(R, TO_MODEL)))
        t = sub(add(add(matvec(R, to_model((0, 0, 0), g['origin'])), t), g['shift'][b]),
                O[b] if b != 'T1' else (0, 0, 0))
        w('      position: %s' % mm(t))
    w('tissues:')
    for level, lo, up in LEVELS:
        c, th = joints[level]
        w('  - name: %s' % level)
        w('    type: nonlinear_bushing')
        w('    body1: %s' % lo)
        w('    frame1: {position: %s, orientation: {axis: [0, 1, 0], angle: %.2f deg}}   # disc centre, z along the endplates' % (rel(lo, c), th))
        w('    body2: %s' % up)
        w('    axes:')
        w('      x: {type: linear, stiffness: 100 N/mm}   # shear (assumed, order of Moroney et al. 1988)')
        w('      y: {type: linear, stiffness: 100 N/mm}')
        w('      z: {type: linear, stiffness: 1000 N/mm}  # axial (assumed)')
        # lateral bending (rx) and axial rotation (rz), calibrated like flexion-extension
        for ax in ('rx', 'rz'):
            head = open(initial_law(level, ax)).readline()
            if 'calibration_anatomical.yaml' in head:
                w('      # %s: calibrated (calibration_anatomical.yaml): the segment follows, as closely as the disc at' % ax)
                w('      # least half the target allows (Moroney et al. 1988; errors: docs/validation-headneck.md), Panjabi et al. (2001)')
            else:
                w('      # %s: NOT yet calibrated: Panjabi et al. (2001)\'s segment curve itself; mjm calibrate redoes it' % ax)
            w('      # %s %s to +-1 N m, left and right averaged; linear beyond with the end slopes (no cited data)'
              % (lateral_source(level), 'lateral bending' if ax == 'rx' else 'axial rotation'))
            w('      %s: {type: table, file: calibrated/anatomical/%s_%s.csv, x_column: rotation_deg, f_column: moment_Nm, x_unit: deg, f_unit: N*m}'
              % (ax, level, ax))
        head = open(os.path.join(root, 'cases', 'headneck', 'calibrated', 'anatomical', level + '_ry.csv')).readline()
        if 'calibration_anatomical.yaml' in head:
            w('      # flexion-extension: calibrated (mjm calibrate calibration_anatomical.yaml) so that this')
            w('      # bushing with the ligaments and facets across it follows the validation case\'s targets')
            w('      # as closely as it can (each level\'s error: docs/validation-headneck.md)')
        else:
            w('      # flexion-extension: NOT yet calibrated on this neck: the synthetic neck\'s law (its')
            w('      # calibrated/mattucci table); mjm calibrate calibration_anatomical.yaml --update redoes it')
        if level in VOO_LEVELS:
            # past the calibrated table (Nightingale's 3.5 N m) in flexion: the mid-lower cervical
            # joints' measured stiffness, where the end slope had no data behind it
            w('      # past its last point in flexion: %s N*m/deg, the mean quasi-static flexion stiffness of' % VOO_FLEXION_STIFFNESS)
            w('      # mid-lower cervical intervertebral joints to 11-15 deg (Voo et al. 1998, J Biomech Eng')
            w('      # 120:693; 0.80-1.35, 5 specimens), which the segment keeps once its ligaments hold')
            w('      ry: {type: table, file: calibrated/anatomical/%s_ry.csv, x_column: rotation_deg, f_column: moment_Nm, x_unit: deg, f_unit: N*m, slope_above: %s N*m/deg}'
              % (level, VOO_FLEXION_STIFFNESS))
        else:
            w('      ry: {type: table, file: calibrated/anatomical/%s_ry.csv, x_column: rotation_deg, f_column: moment_Nm, x_unit: deg, f_unit: N*m}' % level)
        w('    damping: ["200 N*s/m", "200 N*s/m", "200 N*s/m", "1 N*m*s/rad", "1 N*m*s/rad", "1 N*m*s/rad"]')
    for level, grp, lo, p1, up, p2, law in ligs:
        w('  - name: %s_%s' % (level, grp))
        w('    type: ligament')
        w('    path:')
        w('      - {body: %s, point: %s}' % (lo, rel(lo, p1)))
        w('      - {body: %s, point: %s}' % (up, rel(up, p2)))
        w('    law: {type: mattucci, ligament: %s, failure: false}' % law)
        w('    reference_strain: 0                 # slack at the neutral pose')
    if g.get('posed'):   # the assembled neck's attachments, each turned with its bone
        g0 = g['assembled']
        neck = PlacedNeck(neck_joints(g0['joints']), g0['O'], g['place'], O)
    else:
        neck = Neck(neck_joints(joints), O)
    L.extend(neck_muscles(neck, MUSCLE_EXCITATION, TONE_SOLVED, PASSIVE_STRAIN))
    L.extend(osim_neck_muscles(neck, MUSCLE_EXCITATION, TONE_SOLVED, PASSIVE_STRAIN))
    if more:
        L.extend(osim_neck_muscles(neck, MUSCLE_EXCITATION, TONE_SOLVED, PASSIVE_STRAIN,
                                   more_muscles(more)))
    w('contacts:')
    for level, lo, up in LEVELS:
        c = joints[level][0]
        for side, f in facets[level].items():
            L.extend(contact_lines('%s_%s                # %d + %d vertices within %g mm'
                                   % ((level, side) + f['n'] + (REACH,)), lo, up, f['box'], c, rel))
    return '\n'.join(L) + '\n'


def uncovertebral_text(g):
    """A variant's contacts (not in the case): the uncovertebral joints of C2-C3 ... C7-T1 as
    contact like the facets -- on each side the vertebral bodies' vertices within REACH of the
    other bone, 3-12 mm from the midline (inside the facets' bound) and in front of the canal;
    the region their box grown by GROW within those lateral bounds, faded over FADE; the facets'
    cartilage (no cited layers for these clefts at hand). The data set's closest approach there
    is 0.51 mm at C3-C4 (left), inside the two layers: a small preload at the neutral pose."""
    M, O, joints = g['M'], g['O'], g['joints']
    rel = lambda b, p: mm(sub(p, O[b]))
    out = []
    for level, lo, up in LEVELS:
        if level in ('C0C1', 'C1C2'):
            continue
        L, U = M[lo], M[up]
        yc, (front, _) = lateral_mid(L), canal(L)
        lo_i, up_i = near(L, U), near(U, L)
        for side, sgn in (('left', 1), ('right', -1)):
            rule = lambda v: 3 < sgn * (v[1] - yc) <= 12 and v[0] >= front - 0.5
            blo, bhi = grown_box([L.V[i] for i in lo_i if rule(L.V[i])] +
                                 [U.V[i] for i in up_i if rule(U.V[i])])
            inner, outer = yc + sgn * 3, yc + sgn * 12
            blo[1], bhi[1] = max(blo[1], min(inner, outer)), min(bhi[1], max(inner, outer))
            out += contact_lines('%s_uncovertebral_%s' % (level, side), lo, up, (blo, bhi),
                                 joints[level][0], rel)
    return '\n'.join(out) + '\n'


def lateral_source(level):
    """The Panjabi et al. (2001) level whose lateral bending and axial rotation a level follows
    (C7-T1 takes C6-C7's, as in flexion-extension)."""
    return 'C6C7' if level == 'C7T1' else level


def lateral_target(level, axis):
    data = LATERAL_BENDING if axis == 'rx' else AXIAL_ROTATION
    return symmetric_target(data[lateral_source(level)])


def initial_law(level, axis):
    """calibrated/anatomical/LEVEL_AXIS.csv, written as the target itself where mjm calibrate has
    not written it yet (so that the case reads); returns its path."""
    fn = os.path.join(root, 'cases', 'headneck', 'calibrated', 'anatomical', '%s_%s.csv' % (level, axis))
    if not os.path.exists(fn):
        with open(fn, 'w') as f:
            f.write('# uncalibrated: the target itself (Panjabi et al. 2001 %s)\nrotation_deg,moment_Nm\n'
                    % lateral_source(level))
            f.write(''.join('%.4f,%.4f\n' % p for p in lateral_target(level, axis)))
    return fn


def calibration_text():
    """calibration_anatomical.yaml: the validation case's targets and checks (calibration_mattucci.
    yaml, made by scripts/make_headneck_case.py), for this case's bushings with its ligaments and
    facets in the loop; no slack rules: the ligaments keep their neutral lengths."""
    src = open(os.path.join(root, 'cases', 'headneck', 'calibration_mattucci.yaml')).read().split('\n')
    out, skip = [], False
    for line in src:
        if line.startswith('    slack:') or line.startswith("    # the least ligament slack") or \
                line.startswith("    # segment moment at the target"):
            skip = line.startswith('    slack:')
            continue
        if skip and line.startswith('      - {tissues:'):
            continue
        skip = False
        out.append(line)
    text = '\n'.join(out)
    head = text[:text.index('mjm_calibration: 1')]
    body = text[text.index('mjm_calibration: 1'):].replace('case: nbdl_15g.yaml', 'case: anatomical_nbdl_15g.yaml')
    # each level's equilibrium by Newton's method (relaxation: 86 CPU min on C6-C7 unfinished);
    # the levels it does not solve (C0-C1's condyles) are relaxed
    body = body.replace('joints:\n', 'solver: newton\njoints:\n', 1)
    # then lateral bending and axial rotation (the calibration runs in file order, each joint
    # with the laws calibrated before it). Their bushings keep at least DISC_SHARE of the
    # target: at five levels the facets and capsular fibres alone are stiffer than Panjabi's
    # whole segment in lateral bending to 1 N m, and without the floor the disc's law fell to
    # the slope floor (no stiffness beyond the table; measured, session 27)
    lat = []
    for axis, what in (('rx', 'lateral bending'), ('rz', 'axial rotation')):
        for level, lo, up in LEVELS:
            lat += ['  - tissue: %s' % level, '    axis: %s' % axis, '    fixed: %s' % lo,
                    '    loaded: %s' % up, '    tolerance: 0.25 deg',
                    '    min_share: %g   # the disc carries at least half (Moroney et al. 1988)' % DISC_SHARE,
                    '    target:   # Panjabi %s %s, left and right averaged' % (lateral_source(level), what)]
            lat += ['      - ["%.4f deg", "%.4f N*m"]' % p for p in lateral_target(level, axis)]
    i = body.index('checks:')
    body = body[:i] + '\n'.join(lat) + '\n' + body[i:]
    return ('# Calibration of the disc bushings of anatomical_nbdl_15g.yaml (issue 23). GENERATED by\n'
            '# scripts/make_headneck_anatomical_case.py from calibration_mattucci.yaml (the same targets\n'
            '# and checks: Panjabi et al. 2001 per level to +-1 N m, Nightingale et al. 2007 beyond) in\n'
            '# flexion-extension, Panjabi et al. 2001 in lateral bending and axial rotation (left and right\n'
            '# averaged: scripts/panjabi2001_lateral_axial.py), with\n'
            '# the segment\'s ligaments and facet contacts in the loop and no slack rules (the ligaments\n'
            '# keep their neutral lengths: with the rule of calibration_mattucci.yaml, C4-C5\'s ALL took\n'
            '# its 5 mm maximum and the extension was still too stiff, the facets carrying it). Each\n'
            '# level\'s equilibrium by Newton\'s method; a level it does not solve is relaxed. Run\n'
            '#   mjm calibrate cases/headneck/calibration_anatomical.yaml -o out/cal_anatomical --update\n'
            '# to rewrite cases/headneck/calibrated/anatomical/*.csv, or with --check to test the case.\n' + body)


def print_report(report, indent=''):
    """separate()'s report, a line per level."""
    for level, before, after, d in report:
        print('%s%s: closest approach %.3f -> %.3f mm, moved [%.3f, %.3f, %.3f] mm'
              % ((indent, level, before, after) + tuple(d)))


def copy_laws(folder):
    """A copy of the assembled neck's calibrated disc laws, which a case names, in FOLDER
    (a variant's case written there finds them as the committed case does)."""
    laws = os.path.join(folder, 'calibrated', 'anatomical')
    os.makedirs(laws, exist_ok=True)
    src = os.path.join(root, 'cases', 'headneck', 'calibrated', 'anatomical')
    for name in sorted(os.listdir(src)):
        shutil.copyfile(os.path.join(src, name), os.path.join(laws, name))


if __name__ == '__main__':
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--uncovertebral', action='store_true',
                    help="print a variant's uncovertebral contacts instead (nothing written)")
    ap.add_argument('--twin-landmarks', choices=('source', 'reconstructed'), default='source',
                    help="where the digitised twin's landmarks, frames and gaps are found: on the "
                         "source meshes (the committed twin) or on reconstructions of its clouds, "
                         "as for a subject with only clouds (a variant: docs/validation-headneck.md)")
    ap.add_argument('--mjm', default=os.path.join(root, 'build', 'bin', 'mjm'),
                    help='the mjm that digitises and reconstructs the twin\'s bones')
    ap.add_argument('--work', default=os.path.join(root, 'out', 'headneck_digitised_bones'),
                    help="where the twin's clouds and reconstructions go (derived files)")
    ap.add_argument('--posture', choices=('assembled', 'rig'), default='assembled',
                    help="the bones as the data set assembles them (the committed cases), or in the "
                         "PMHS rigs' posture (a variant written to --out only: "
                         "scripts/headneck_rig_posture.py)")
    ap.add_argument('--out', help='where --posture rig (default out/headneck_rig/anatomical_rig_nbdl_15g.yaml) '
                                  'or --more-muscles (out/headneck_more_muscles/anatomical_more_nbdl_15g.yaml) '
                                  'writes its case')
    ap.add_argument('--more-muscles', metavar='GROUP,...',
                    help="add groups of the rest of the Mortensen et al. 2018 model's cervical "
                         "muscles (%s, or all: headneck_muscles.MORE_GROUPS); a variant written "
                         "to --out with the disc laws it names" % ', '.join(MORE_GROUPS))
    a = ap.parse_args()
    if a.more_muscles:
        if a.posture == 'rig':
            ap.error('--more-muscles: the assembled posture only (not with --posture rig)')
        a.out = a.out or os.path.join(root, 'out', 'headneck_more_muscles', 'anatomical_more_nbdl_15g.yaml')
        groups = a.more_muscles.split(',')
        unknown = [x for x in groups if x != 'all' and x not in MORE_GROUPS]
        if unknown:
            ap.error('--more-muscles: no group %s (%s, all)' % (', '.join(unknown), ', '.join(MORE_GROUPS)))
        g = build()
        copy_laws(os.path.dirname(os.path.abspath(a.out)))
        open(a.out, 'w').write(case_text(g, more=groups))
        print('wrote', a.out, 'and beside it the disc laws it names')
        sys.exit(0)
    if a.posture == 'rig':
        a.out = a.out or os.path.join(root, 'out', 'headneck_rig', 'anatomical_rig_nbdl_15g.yaml')
        g = rig_build()
        print('the rigs\' posture: T1 turned %.2f deg, each subaxial level %.2f deg, C1-C2 and C0-C1 '
              '%.2f deg (flexion positive)' % tuple(math.degrees(x) for x in g['posture']))
        print_report(g['report'], '  ')
        # beside it: a copy of the assembled neck's calibrated disc laws, which the case names,
        # and its calibration, so that `mjm calibrate DIR/calibration_anatomical_rig.yaml --update`
        # recalibrates the discs in this posture without touching cases/
        folder = os.path.dirname(os.path.abspath(a.out))
        copy_laws(folder)
        open(a.out, 'w').write(case_text(g))
        cal = os.path.join(folder, 'calibration_anatomical_rig.yaml')
        open(cal, 'w').write(calibration_text().replace('\ncase: anatomical_nbdl_15g.yaml\n',
                                                         '\ncase: %s\n' % os.path.basename(a.out)))
        print('wrote', a.out, 'and beside it', os.path.basename(cal), 'and the disc laws it names')
        sys.exit(0)
    g = build()
    if a.uncovertebral:   # the variant's contacts to stdout, nothing written
        sys.stdout.write(uncovertebral_text(g))
        sys.exit(0)
    print_report(g['report'])
    out = os.path.join(root, 'cases', 'headneck', 'anatomical_nbdl_15g.yaml')
    open(out, 'w').write(case_text(g))
    print('wrote', os.path.relpath(out, root))
    t = g
    if a.twin_landmarks == 'reconstructed':
        paths, tops = digitised_bones(a.mjm, a.work)
        t = build(paths, tops)
        t['differences'] = landmark_differences(g, t)
        print('the twin, on the reconstructions:')
        print_report(t['report'], '  ')
        for kind, (mean, big, where) in sorted(t['differences'].items()):
            print('  %s against the source case: mean %.3f, largest %.3f (%s)' % (kind, mean, big, where))
    out = os.path.join(root, 'cases', 'headneck', 'anatomical_digitised_nbdl_15g.yaml')
    open(out, 'w').write(case_text(t, digitised=True))
    print('wrote', os.path.relpath(out, root))
    cal = os.path.join(root, 'cases', 'headneck', 'calibration_anatomical.yaml')
    open(cal, 'w').write(calibration_text())
    print('wrote', os.path.relpath(cal, root))
