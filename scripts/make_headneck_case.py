#!/usr/bin/env python3
"""Writes cases/headneck/nbdl_15g.yaml: head, C1..C7 and T1 with the intervertebral joints'
flexion-extension laws taken from Panjabi et al. (2001) per level (loading branches to +-1 N m,
the neutral zone as a soft segment through the origin); its Kelvin-Voigt variant, the two
calibration files, seed 002's demonstration, and both cases with the neck muscles
(nbdl_15g_neck_muscles.yaml, nbdl_15g_kelvin_voigt_neck_muscles.yaml). Rerun after changing the
data or the parameters below:  python3 scripts/make_headneck_case.py
  python3 scripts/make_headneck_case.py --muscles BASE.yaml OUT.yaml EXCITATION
also writes a muscle variant of BASE with another excitation (a time function of the case
format, e.g. '{type: smooth_step, start: 50 ms, end: 70 ms, to: 0.5}')."""
import csv, os, re, sys
from headneck_muscles import MUSCLE_EXCITATION, Neck, neck_muscles, osim_neck_muscles

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
# the shared data folder, read in place (README "Data"): what 'shared:' means in the cases
shared = os.environ.get('MJM_DATA_DIR') or os.path.join(root, '..', 'shared')
data = {}
with open(os.path.join(shared, 'reference/cervical/panjabi2001_flexion_extension.csv')) as f:
    for row in csv.DictReader(f):
        data.setdefault(row['level'], []).append((float(row['rotation_deg']), float(row['moment_Nm'])))

night = {}
with open(os.path.join(shared, 'reference/cervical/nightingale2007_moment_rotation.csv')) as f:
    for row in csv.DictReader(f):
        night.setdefault((row['segment'], row['direction'], row['curve']), []).append(
            (float(row['moment_Nm']), float(row['rotation_deg'])))

def interp(xs, ys, x):
    pts = sorted(zip(xs, ys))
    if not pts[0][0] - 0.1 <= x <= pts[-1][0] + 0.1:   # digitised ends differ by < 0.1 N m
        raise ValueError('outside the data: %g' % x)
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if x <= x1 or (x1, y1) == pts[-1]:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0)

def table(level):
    """Panjabi et al. (2001)'s loading branches to +-1 N m, the neutral zone as a soft segment
    through the origin: [(rotation deg, moment N m)]."""
    pts = sorted(data[level])
    ext = [p for p in pts if p[1] < -0.1]            # extension loading branch
    flex = [p for p in pts if p[1] > 0.1]            # flexion loading branch
    nz = [p for p in pts if abs(p[1]) <= 0.1]        # the two ends of the neutral zone
    lo, hi = min(r for r, _ in nz), max(r for r, _ in nz)
    out = ext + [(lo, -0.02), (0.0, 0.0), (hi, 0.02)] + flex
    return out

# Beyond +-1 N m the whole segment follows the rotation increments of Nightingale et al.
# (2007)'s average curve of the nearest tested segment, to +-3.5 N m (O-C2 shared between C0C1
# and C1C2 in proportion of their Panjabi rotations at 1 N m; C7T1 takes C6C7's data).
night_of = {'C0C1': 'OC2', 'C1C2': 'OC2', 'C2C3': 'C45', 'C3C4': 'C45', 'C4C5': 'C45',
            'C5C6': 'C45', 'C6C7': 'C67'}

def target(level):
    t = table(level)
    seg = night_of[level]
    out = list(t)
    for direction, sgn in (('flex', 1), ('ext', -1)):
        curve = night[(seg, direction, 'average')]
        ms, rs = [m * sgn for m, _ in curve], [r * sgn for _, r in curve]
        end = t[-1] if sgn > 0 else t[0]               # Panjabi's last point (deg, N m)
        share = 1.0
        if seg == 'OC2':
            both = [table(l)[-1 if sgn > 0 else 0][0] for l in ('C0C1', 'C1C2')]
            share = end[0] / sum(both)
        r_end = interp(ms, rs, abs(end[1]))
        for m, r in zip(ms, rs):
            if m > abs(end[1]) + 0.3:
                out.append((end[0] + sgn * share * (r - r_end), sgn * m))
    return sorted(out)

def corridor(seg, direction):
    """Nightingale et al. (2007)'s corridor at the average curve's moments: [(M, lo, hi)]."""
    avg = night[(seg, direction, 'average')]
    bounds = []
    for c in ('lower', 'upper'):
        pts = night[(seg, direction, c)]
        bounds.append([interp([m for m, _ in pts], [r for _, r in pts], m) for m, _ in avg])
    return [(m, min(a, b), max(a, b)) for (m, _), a, b in zip(avg, *bounds) if abs(m) > 0.3]

# levels from T1 up: joint centre (x forward, z up) [mm], lower and upper body
levels = [('C7T1', 'C6C7', 'T1', 'C7', (0, 10)),
          ('C6C7', 'C6C7', 'C7', 'C6', (2, 28)),
          ('C5C6', 'C5C6', 'C6', 'C5', (5, 46)),
          ('C4C5', 'C4C5', 'C5', 'C4', (7, 64)),
          ('C3C4', 'C3C4', 'C4', 'C3', (8, 82)),
          ('C2C3', 'C2C3', 'C3', 'C2', (8, 100)),
          ('C1C2', 'C1C2', 'C2', 'C1', (7, 118)),
          ('C0C1', 'C0C1', 'C1', 'head', (6, 135))]
# OpenSim neck model masses (../shared/reference/README.md); the head: Beier et al. (1980)
masses = {'C7': 0.523, 'C6': 0.454, 'C5': 0.384, 'C4': 0.379, 'C3': 0.376, 'C2': 0.526,
          'C1': 0.418}
body_pos = {}
for i, (_, _, lower, upper, (x, z)) in enumerate(levels):
    nxt = levels[i + 1][4] if i + 1 < len(levels) else None
    if upper != 'head':
        body_pos[upper] = ((x + nxt[0]) / 2, (z + nxt[1]) / 2)   # between its two joints
head_cg = (6 + 20, 135 + 35)   # 20 mm anterior and 35 mm above the occipital condyles (assumed)
body_pos['head'] = head_cg
body_pos['T1'] = (0, 0)

L = []
w = L.append
w('# Head-neck frontal impact, NBDL 15 g volunteers (issue 7). GENERATED by')
w('# scripts/make_headneck_case.py from shared:reference/cervical/panjabi2001_flexion_extension.csv;')
w('# edit the script, not this file. x forward, z up, y to the left; rotations about y positive')
w('# in flexion. T1 is driven by the measured mean T1 x and z acceleration and y rotation')
w('# (shared:reference/nbdl_15g_frontal/, Ewing & Thomas 1972); the head body frame is at')
w('# its centre of gravity, so bodies.csv reports the head CG. Compare with')
w('#   mjm compare OUT --reference cases/headneck/reference/nbdl_15g.yaml')
w('mjm: 1')
w('name: headneck_nbdl_15g')
w('settings:')
w('  t_end: 0.25 s')
w('  integrator: dopri5')
w('  dt: 0.05 ms')
w('  rtol: 1e-6')
w('  atol: 1e-6')  # [per state unit]: converged (docs/validation-headneck.md, "Speed")
w('  dt_max: 0.5 ms')
w('output:')
w('  dt: 1 ms')
w('bodies:')
w('  - name: T1')
w('    type: prescribed')
w('    motion:')
for axis, fname, col_unit in (('x', 't1_xaccel.csv', 'g'), ('z', 't1_zaccel.csv', 'g')):
    w('      %s: {acceleration: {type: table, file: shared:reference/nbdl_15g_frontal/%s, time_column: time_ms, '
      'time_unit: ms, value_column: mean, value_unit: %s}}' % (axis, fname, col_unit))
w('      ry: {position: {type: table, file: shared:reference/nbdl_15g_frontal/t1_yrotdisp.csv, time_column: time_ms, '
  'time_unit: ms, value_column: mean, value_unit: deg}}')
for name in ['C7', 'C6', 'C5', 'C4', 'C3', 'C2', 'C1']:
    x, z = body_pos[name]
    w('  - name: %s' % name)
    w('    mass: %g kg                   # OpenSim neck model' % masses[name])
    w('    inertia: [2.0e-4, 2.0e-4, 3.0e-4]   # estimate: m (22 mm)^2, not measured')
    w('    position: [%g mm, 0, %g mm]' % (x, z))
w('  - name: head')
w('    mass: 4.2 kg                      # within Beier et al. (1980) 3.66-5.76 kg')
w('    inertia: [0.0205, 0.0233, 0.0154] # mid-range of Beier et al. (1980) principal moments')
w('    position: [%g mm, 0, %g mm]       # head CG (assumed offset from the condyles)' % head_cg)
w('tissues:')
for name, src, lower, upper, (x, z) in levels:
    lx, lz = body_pos[lower]
    w('  - name: %s' % name)
    w('    type: nonlinear_bushing')
    w('    body1: %s' % lower)
    w('    frame1: {position: [%g mm, 0, %g mm]}   # the joint centre, in %s' % (x - lx, z - lz, lower))
    w('    body2: %s' % upper)
    w('    axes:')
    w('      x: {type: linear, stiffness: 100 N/mm}   # shear (assumed, order of Moroney et al. 1988)')
    w('      y: {type: linear, stiffness: 100 N/mm}')
    w('      z: {type: linear, stiffness: 1000 N/mm}  # axial (assumed)')
    w('      rx: {type: linear, stiffness: 20 N*m/rad}')
    w('      rz: {type: linear, stiffness: 20 N*m/rad}')
    w('      # flexion-extension: calibrated (mjm calibrate calibration_VARIANT.yaml) so that this')
    w('      # bushing with the ligaments across it follows Panjabi et al. (2001) %s to +-1 N m and' % src)
    w('      # Nightingale et al. (2007) %s beyond, to +-3.5 N m; linear beyond the table' % night_of[src])
    w('      ry: {type: table, file: calibrated/VARIANT/%s_ry.csv, x_column: rotation_deg, f_column: moment_Nm, x_unit: deg, f_unit: N*m}' % name)
    # rotational damping: seed 002's ligament damping 3.50 kN s/m at a 17 mm lever arm
    w('    damping: ["200 N*s/m", "200 N*s/m", "200 N*s/m", "1 N*m*s/rad", "1 N*m*s/rad", "1 N*m*s/rad"]')
# Ligament groups per level, tension-only, slack at the initial (neutral) pose. Attachment
# geometry relative to the joint centre [mm], assumed from typical adult cervical dimensions:
# (name, x, y, half-height above and below the joint)
groups = [('ALL', 8, 0, 5), ('PLL', -8, 0, 5), ('LF', -20, 0, 8), ('ISL', -35, 0, 8),
          ('CLl', -15, 20, 3), ('CLr', -15, -20, 3)]

def calibrated_slack(fname):
    """The ligament slack lengths mjm calibrate --update wrote into a case (kept on regeneration)."""
    out, name = {}, None
    path = os.path.join(root, 'cases/headneck', fname)
    if os.path.exists(path):
        for line in open(path):
            if line.startswith('  - name: '):
                name = line.split(':', 1)[1].strip()
            elif line.startswith('    slack_length: '):
                out[name] = line.split(':', 1)[1].strip()
    return out

def ligaments(variant):
    slack = calibrated_slack('nbdl_15g.yaml' if variant == 'mattucci' else 'nbdl_15g_kelvin_voigt.yaml')
    out = []
    for name, src, lower, upper, (x, z) in levels:
        lx, lz = body_pos[lower]
        ux, uz = body_pos[upper]
        for g, dx, dy, h in groups:
            out.append('  - name: %s_%s' % (name, g))
            out.append('    type: ligament')
            out.append('    path:')
            out.append('      - {body: %s, point: [%g mm, %g mm, %g mm]}' % (lower, x + dx - lx, dy, z - h - lz))
            out.append('      - {body: %s, point: [%g mm, %g mm, %g mm]}' % (upper, x + dx - ux, dy, z + h - uz))
            if variant == 'mattucci':
                out.append('    law: {type: mattucci, ligament: %s, failure: false}' % ('CL' if g.startswith('CL') else g))
            else:
                # seed 002: 100 lbf/in and 20 lbf s/in, exactly 17.5 kN/m and 3.50 kN s/m
                out.append('    law: {type: linear, stiffness: 17.5 kN/m}')
                out.append('    damping: 3.50 kN*s/m')
            # taut at the neutral pose (2 h) until mjm calibrate --update writes the calibrated slack
            out.append('    slack_length: %s' % slack.get('%s_%s' % (name, g), '%g mm' % (2 * h)))
    return out

def seed002_demo():
    """Seed 002's demonstration: the torso (T1) driven along x by a half-sine acceleration pulse
    from 0.15 to 0.20 s in a 0.5 s run; head 5.068615 kg, neck 1.316 kg (7 vertebrae of
    0.188 kg); Kelvin-Voigt ligaments. The seed gives no amplitude: 15 g here (a smoke test,
    Delta v = 2 A T / pi = 4.7 m/s)."""
    text = '\n'.join(L[L.index('mjm: 1'):])
    text = text.replace('name: headneck_nbdl_15g', 'name: headneck_seed002_demo')
    text = text.replace('  t_end: 0.25 s', '  t_end: 0.5 s')
    i = text.index('    motion:')
    j = text.index('  - name: C7')
    text = (text[:i] + '    motion:\n      x: {acceleration: {type: half_sine, amplitude: -15 g, start: 0.15 s, duration: 0.05 s}}\n'
            + text[j:])
    for name, m in masses.items():
        text = text.replace('    mass: %g kg                   # OpenSim neck model' % m,
                            '    mass: 0.188 kg                # seed 002: neck 1.316 kg / 7')
    text = text.replace('    mass: 4.2 kg                      # within Beier et al. (1980) 3.66-5.76 kg',
                        '    mass: 5.068615 kg                 # seed 002')
    head = ('# Seed 002 demonstration (Lifemod frontal impact): half-sine torso pulse, the seed\'s head\n'
            '# and neck masses, Kelvin-Voigt ligaments 17.5 kN/m and 3.50 kN s/m. GENERATED by\n'
            '# scripts/make_headneck_case.py; kept as a regression of the head motion\n'
            '# (cases/regression/headneck_seed002.golden).\n')
    with open(os.path.join(root, 'cases/regression/headneck_seed002.yaml'), 'w') as f:
        f.write(head + text.replace('calibrated/VARIANT/', '../headneck/calibrated/kelvin_voigt/')
                .replace('calibration_VARIANT', 'calibration_kelvin_voigt') + '\n' + '\n'.join(ligaments('kelvin_voigt')) + '\n')
    print('wrote cases/regression/headneck_seed002.yaml')

def calibration(variant, case):
    """cases/headneck/calibration_VARIANT.yaml: targets per level and the Nightingale corridors."""
    out = ['# Calibration of the %s intervertebral bushings of %s (issue 7). GENERATED by' % (variant, case),
           '# scripts/make_headneck_case.py from shared:reference/cervical/ (Panjabi et al. 2001 per level',
           '# to +-1 N m; beyond, Nightingale et al. 2007 average increments to +-3.5 N m). Run',
           '#   mjm calibrate cases/headneck/calibration_%s.yaml -o out/cal --update' % variant,
           '# to rewrite cases/headneck/calibrated/%s/*.csv and the ligament slack lengths in the case' % variant,
           '# (then rerun the script: it keeps them and copies the Kelvin-Voigt ones into the seed 002',
           '# demonstration), or with --check to test the case as it is.',
           'mjm_calibration: 1',
           'case: %s' % case,
           'joints:']
    for name, src, lower, upper, _ in levels:
        # C0C1 and C1C2 carry the lower-cervical ligament layout as a stand-in for their own lax
        # membranes; their range of motion needs the larger slack
        upper_max = ', max: 15 mm' if name in ('C0C1', 'C1C2') else ''
        out += ['  - tissue: %s' % name,
                '    axis: ry',
                '    fixed: %s' % lower,
                '    loaded: %s' % upper,
                '    tolerance: 0.25 deg',
                '    # the least ligament slack for which the ligaments carry at most half the',
                '    # segment moment at the target\'s ends (assumed; the bushing, disc and facets, the rest)',
                '    slack:',
                '      - {tissues: [%s], side: positive, share: 0.5%s}' % (', '.join(
                    '%s_%s' % (name, g) for g in ('PLL', 'LF', 'ISL', 'CLl', 'CLr')), upper_max),
                '      - {tissues: [%s_ALL], side: negative, share: 0.5%s}' % (name, upper_max),
                '    target:   # Panjabi %s, Nightingale %s beyond 1 N m' % (src, night_of[src])]
        out += ['      - ["%.4f deg", "%.4f N*m"]' % p for p in target(src)]
    out.append('checks:   # whole segments against Nightingale et al. (2007) corridors')
    for seg, fixed, loaded, free in (('C45', 'C5', 'C4', []), ('C67', 'C7', 'C6', []),
                                     ('OC2', 'C2', 'head', ['C1'])):
        for direction in ('flex', 'ext'):
            out += ['  - name: Nightingale 2007 %s %s' % (seg, 'flexion' if direction == 'flex' else 'extension'),
                    '    axis: ry',
                    '    fixed: %s' % fixed,
                    '    loaded: %s' % loaded]
            if free:
                out.append('    free: [%s]' % ', '.join(free))
            if seg == 'OC2' and direction == 'ext':
                out += ['    # Panjabi\'s C0C1 + C1C2 extension at 1 N m (-31.9 deg) lies outside this corridor',
                        '    # (-25.0 to -12.7 deg): the two data sets disagree and the joints follow Panjabi.',
                        '    required: false']
            if seg == 'C45' and direction == 'ext':
                out += ['    # Panjabi\'s own C4C5 curve lies 0.08 deg outside this corridor at -0.5 N m',
                        '    # (-4.41 against -4.33 deg), and the joint follows Panjabi',
                        '    tolerance: 0.2 deg']
            out.append('    corridor:   # [moment, lower, upper rotation]')
            out += ['      - ["%.3f N*m", "%.3f deg", "%.3f deg"]' % c for c in corridor(seg, direction)]
    with open(os.path.join(root, 'cases/headneck', 'calibration_%s.yaml' % variant), 'w') as f:
        f.write('\n'.join(out) + '\n')
    # a first law (the target itself) where none was calibrated yet, so that the case reads
    d = os.path.join(root, 'cases/headneck/calibrated', variant)
    os.makedirs(d, exist_ok=True)
    for name, src, _, _, _ in levels:
        fn = os.path.join(d, name + '_ry.csv')
        if not os.path.exists(fn):
            with open(fn, 'w') as f:
                f.write('# uncalibrated: the target itself\nrotation_deg,moment_Nm\n')
                f.write(''.join('%.4f,%.4f\n' % p for p in target(src)))
    print('wrote cases/headneck/calibration_%s.yaml' % variant)

seed002_demo()

for variant, fname in (('mattucci', 'nbdl_15g.yaml'), ('kelvin_voigt', 'nbdl_15g_kelvin_voigt.yaml')):
    text = '\n'.join(L).replace('name: headneck_nbdl_15g', 'name: headneck_nbdl_15g' + ('' if variant == 'mattucci' else '_kelvin_voigt'))
    head = ('# Ligaments: Mattucci & Cronin (2015) characteristic-average curves (no failure).'
            if variant == 'mattucci' else
            '# Ligaments: seed 002 Kelvin-Voigt, 100 lbf/in = 17.5 kN/m, 20 lbf s/in = 3.50 kN s/m.')
    ligs = ligaments(variant)   # before the file is truncated: it keeps the calibrated slack
    with open(os.path.join(root, 'cases/headneck', fname), 'w') as f:
        f.write(head + '\n' + text.replace('calibrated/VARIANT/', 'calibrated/%s/' % variant)
                .replace('calibration_VARIANT', 'calibration_' + variant) + '\n' +
                '\n'.join(ligs) + '\n')
    print('wrote cases/headneck/' + fname)
    calibration(variant, fname)



NECK = Neck(dict([(u, j) for _, _, _, u, j in levels] + [('T1', levels[0][4])]),
            {b: (p[0], 0, p[1]) for b, p in body_pos.items()})


def muscle_variant(base_file, out_file, excitation=MUSCLE_EXCITATION):
    with open(os.path.join(root, 'cases/headneck', base_file)) as f:
        base = f.read()
    name = os.path.splitext(os.path.basename(out_file))[0]
    text = ('# Variant of %s (GENERATED by scripts/make_headneck_case.py) with neck muscles:\n'
            '# seed 002\'s list (semispinalis capitis and cervicis, sternocleidomastoid, longus colli;\n'
            '# with splenius capitis and cervicis and scalenus anterior) from the OpenSim head-neck\n'
            '# model of Mortensen et al. (2018) as curved muscles, and the trapezius and levator\n'
            '# scapulae of seed 004 Table C. Excitation: %s.\n' % (base_file, excitation) +
            re.sub(r'name: headneck_\w+\n', 'name: headneck_%s\n' % name, base, count=1).rstrip('\n') + '\n' +
            '\n'.join(neck_muscles(NECK, excitation)) + '\n' +
            '\n'.join(osim_neck_muscles(NECK, excitation)) + '\n')
    if not os.path.isabs(out_file):
        out_file = os.path.join('cases/headneck', out_file)
    else:  # elsewhere: the case's relative file names made absolute
        hn = os.path.abspath(os.path.join(root, 'cases/headneck'))
        text = re.sub(r'file: (?!/|shared:)', 'file: ' + hn + '/', text)
    with open(os.path.join(root, out_file), 'w') as f:
        f.write(text)
    print('wrote ' + out_file)


if len(sys.argv) > 1:
    # python3 scripts/make_headneck_case.py --muscles BASE.yaml OUT.yaml 'EXCITATION': one muscle
    # variant with another excitation (the sensitivity table of docs/validation-headneck.md); the
    # generated case files above are rewritten as always (unchanged)
    if len(sys.argv) != 5 or sys.argv[1] != '--muscles':
        sys.exit('usage: make_headneck_case.py [--muscles BASE.yaml OUT.yaml EXCITATION]')
    muscle_variant(sys.argv[2], os.path.abspath(sys.argv[3]), sys.argv[4])
    sys.exit(0)
muscle_variant('nbdl_15g.yaml', 'nbdl_15g_neck_muscles.yaml')
muscle_variant('nbdl_15g_kelvin_voigt.yaml', 'nbdl_15g_kelvin_voigt_neck_muscles.yaml')
