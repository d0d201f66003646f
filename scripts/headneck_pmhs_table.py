#!/usr/bin/env python3
"""The PMHS validation table of docs/validation-headneck.md ("PMHS"): every channel of every
cadaver test (cases/headneck/pmhs_*.yaml, the validation case with the muscles passive) run,
compared with `mjm compare` and given a verdict, and the variants that show why a channel misses.
Verdict: inside = inside the corridor (or the two specimens' range widened by 10 % of the
peak) for at least 95 % of the window; partly = 50-95 %; outside = below 50 %; without bounds
(the twist test's single specimen) the ISO/TS 18571 rating and the peak. Usage, from the project root
after the build (about 5 s):
  python3 scripts/headneck_pmhs_table.py [--mjm build/bin/mjm] [--out out/pmhs_table]
With --neck anatomical, the same for the BodyParts3D neck (pmhs_anatomical_*.yaml: the rear
impacts take about 20 s each, the Kang runs 0.5 and 2.5 min; a run is stopped after --timeout,
600 s), the facets' share of each level's extension moment at the head's peak in the rear
impacts, and its variants (the uncovertebral joints as contact in the Kang tests; the discs'
lateral and axial laws 3 and 10 times stiffer beyond Panjabi's +-1 N m, where the case
extrapolates them; the discs' damping 5 times larger; the discs' laws at the dynamic stiffness
of Voo et al. 1998, also on the NBDL run; the neck built in the rigs' posture,
scripts/headneck_rig_posture.py; the OpenSim model's other cervical muscles added, --more-muscles
of make_headneck_anatomical_case.py). --only TEXT runs only the variants whose label holds TEXT."""
import argparse, csv, json, math, os, re, subprocess

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
hn = os.path.abspath(os.path.join(root, 'cases/headneck'))
TESTS = [('Stemper 2004 rear 1.8 m/s', 'stemper2004_rear_1p8ms'),
         ('Stemper 2004 rear 2.6 m/s', 'stemper2004_rear_2p6ms'),
         ('Kang 2018 lateral 14 km/h', 'kang2018_lateral'),
         ('Kang 2018 twist', 'kang2018_twist')]
# (label, test, [(pattern, replacement)]): what a miss depends on, every bushing level at once
VARIANTS = [('lateral bending stiffness x10 (rx 200 N m/rad)', 'kang2018_lateral',
             [(r'rx: \{type: linear, stiffness: 20 N\*m/rad\}', 'rx: {type: linear, stiffness: 200 N*m/rad}')]),
            ('axial rotation stiffness x10 (rz 200 N m/rad)', 'kang2018_twist',
             [(r'rz: \{type: linear, stiffness: 20 N\*m/rad\}', 'rz: {type: linear, stiffness: 200 N*m/rad}')]),
            ('shear stiffness x3 (x 300 N/mm)', 'stemper2004_rear_2p6ms',
             [(r'x: \{type: linear, stiffness: 100 N/mm\}', 'x: {type: linear, stiffness: 300 N/mm}')])]



LEVELS = ('C0C1', 'C1C2', 'C2C3', 'C3C4', 'C4C5', 'C5C6', 'C6C7', 'C7T1')


def rewrite_laws(out, tag, axis, transform):
    """Substitutions for a variant: every level's calibrated AXIS law, its (rotation [deg],
    moment [N m]) points passed through TRANSFORM, written to OUT/laws_TAG/."""
    d = os.path.abspath(os.path.join(out, 'laws_' + tag))
    os.makedirs(d, exist_ok=True)
    subs = []
    for level in LEVELS:
        name = '%s_%s.csv' % (level, axis)
        with open(os.path.join(hn, 'calibrated', 'anatomical', name)) as f:
            lines = f.read().split('\n')
        head = [l for l in lines if l.startswith('#')] + ['rotation_deg,moment_Nm']
        pts = [tuple(map(float, l.split(','))) for l in lines if l and l[0] in '-0123456789']
        with open(os.path.join(d, name), 'w') as f:
            f.write('\n'.join(head + ['%.6g,%.6g' % p for p in transform(pts)]) + '\n')
        subs.append((r'file: calibrated/anatomical/%s' % re.escape(name), 'file: ' + os.path.join(d, name)))
    return subs


def beyond_panjabi(out, axis, factor):
    """Every level's AXIS law with its slope beyond the table's ends (Panjabi et al. 2001's
    +-1 N m, where the case continues with the end slopes) times FACTOR: a point 30 deg beyond
    each end."""
    def extend(pts):
        (x0, m0), (x1, m1), (xa, ma), (xb, mb) = pts[0], pts[1], pts[-2], pts[-1]
        lo = (x0 - 30, m0 - factor * (m1 - m0) / (x1 - x0) * 30)
        hi = (xb + 30, mb + factor * (mb - ma) / (xb - xa) * 30)
        return [lo] + pts + [hi]
    return rewrite_laws(out, '%s_x%g' % (axis, factor), axis, extend)


# Voo et al. (1998, J Biomech Eng 120:693), mid-lower cervical intervertebral joints in flexion:
# dynamic stiffness 1.50 +- 0.17 N m/deg against 1.03 +- 0.11 quasi-static (5 specimens, one
# high-speed load each). The calibrated laws are quasi-static (Panjabi 2001, Nightingale 2007).
VOO_DYNAMIC_NMPDEG, VOO_QUASISTATIC_NMPDEG = 1.50, 1.03


def voo_laws(out, axes, tag, transform):
    """Every level's disc laws about AXES rewritten by TRANSFORM (OUT/laws_AXIS_TAG/), and, with
    ry among them, the flexion slope beyond the table Voo's dynamic 1.50 N m/deg instead of 1.03."""
    subs = []
    for axis in axes:
        subs += rewrite_laws(out, '%s_%s' % (axis, tag), axis, transform)
    if 'ry' in axes:
        subs.append((r'slope_above: 1\.03 N\*m/deg', 'slope_above: %.2f N*m/deg' % VOO_DYNAMIC_NMPDEG))
    return subs


def dynamic_laws(out, axes):
    """The disc laws at Voo's dynamic stiffness: moments times 1.50/1.03."""
    ratio = VOO_DYNAMIC_NMPDEG / VOO_QUASISTATIC_NMPDEG
    return voo_laws(out, axes, 'voo_dynamic', lambda pts: [(x, ratio * m) for x, m in pts])


def dynamic_excess(out, axes):
    """The disc laws plus Voo's dynamic excess as a linear stiffness from neutral, (1.50 - 1.03)
    N m/deg: a Maxwell branch whose relaxation is slow beside an impact's 100 ms acts as that
    spring (its relaxation time not at hand)."""
    k = VOO_DYNAMIC_NMPDEG - VOO_QUASISTATIC_NMPDEG  # [N m/deg]
    return voo_laws(out, axes, 'voo_excess', lambda pts: [(x, m + k * x) for x, m in pts])


def anatomical_variants(out, only=None):
    """The anatomical neck's variants: the uncovertebral joints as contact (the generator's
    --uncovertebral block inserted at the top of the contacts), in the lateral and twist tests;
    and the discs' lateral (axial) laws stiffer beyond Panjabi's +-1 N m, where the case
    extrapolates them (no data at hand there), in the lateral (twist) test. The generated cases
    (the uncovertebral block, the extra muscles', the rigs') are made only for the variants whose
    label holds `only` (all without it): each costs the generator's 12 s."""
    def wanted(label):
        return only is None or only in label
    uncovertebral = 'uncovertebral joints as contact (C2-C3 ... C7-T1)'
    block = subprocess.run(['python3', os.path.join(root, 'scripts', 'make_headneck_anatomical_case.py'),
                            '--uncovertebral'], check=True, capture_output=True,
                           text=True).stdout if wanted(uncovertebral) else ''
    subs = [(r'\ncontacts:\n', lambda m: '\ncontacts:\n' + block)]
    out_ = [(uncovertebral, 'kang2018_lateral', subs), (uncovertebral, 'kang2018_twist', subs)]
    for factor in (3, 10):
        out_.append(('lateral bending laws beyond +-1 N m %gx stiffer (every level)' % factor,
                     'kang2018_lateral', beyond_panjabi(out, 'rx', factor)))
        out_.append(('axial rotation laws beyond +-1 N m %gx stiffer (every level)' % factor,
                     'kang2018_twist', beyond_panjabi(out, 'rz', factor)))
    # the discs' damping (assumed: 200 N s/m, 1 N m s/rad, no cited value at hand) 5 times larger:
    # the rear impact's retraction is the head lagging T1 before the neck has turned, so the
    # force the neck passes on early is its rate-dependent part (session 35)
    damping = [(r'damping: \["200 N\*s/m", "200 N\*s/m", "200 N\*s/m", "1 N\*m\*s/rad", "1 N\*m\*s/rad", "1 N\*m\*s/rad"\]',
                'damping: ["1000 N*s/m", "1000 N*s/m", "1000 N*s/m", "5 N*m*s/rad", "5 N*m*s/rad", "5 N*m*s/rad"]')]
    for test in ('stemper2004_rear_1p8ms', 'stemper2004_rear_2p6ms', 'kang2018_lateral', 'kang2018_twist'):
        out_.append(("the discs' damping 5x (1000 N s/m, 5 N m s/rad; every level)", test, damping))
    # which half of it (session 36): the rotational coefficients alone, and the translational alone
    rotational = [(damping[0][0], 'damping: ["200 N*s/m", "200 N*s/m", "200 N*s/m", "5 N*m*s/rad", "5 N*m*s/rad", "5 N*m*s/rad"]')]
    translational = [(damping[0][0], 'damping: ["1000 N*s/m", "1000 N*s/m", "1000 N*s/m", "1 N*m*s/rad", "1 N*m*s/rad", "1 N*m*s/rad"]')]
    for test in ('stemper2004_rear_1p8ms', 'stemper2004_rear_2p6ms', 'kang2018_lateral', 'kang2018_twist', NBDL):
        out_.append(("the discs' rotational damping 5x alone (5 N m s/rad)", test, rotational))
    out_.append(("the discs' translational damping 5x alone (1000 N s/m)", 'stemper2004_rear_2p6ms', translational))
    # the discs at the dynamic stiffness Voo et al. (1998) measured, a cited rate effect: the
    # flexion-extension laws (what they tested), then all three rotations (extrapolated)
    flexion, rotations = dynamic_laws(out, ('ry',)), dynamic_laws(out, ('rx', 'ry', 'rz'))
    for test in ('stemper2004_rear_1p8ms', 'stemper2004_rear_2p6ms', 'kang2018_lateral', 'kang2018_twist'):
        out_.append(("the discs' flexion-extension laws x1.46, Voo 1998's dynamic/quasi-static", test, flexion))
    out_.append(("the discs' flexion-extension laws x1.46, Voo 1998's dynamic/quasi-static", NBDL, flexion))
    excess_ry, excess_all = dynamic_excess(out, ('ry',)), dynamic_excess(out, ('rx', 'ry', 'rz'))
    for test in ('stemper2004_rear_1p8ms', 'stemper2004_rear_2p6ms', 'kang2018_lateral', 'kang2018_twist', NBDL):
        out_.append(("the discs' flexion-extension laws + 0.47 N m/deg from neutral, Voo 1998's dynamic excess",
                     test, excess_ry))
    for test in ('kang2018_lateral', 'kang2018_twist'):
        out_.append(("the discs' three rotational laws + 0.47 N m/deg from neutral, Voo 1998's dynamic excess extrapolated",
                     test, excess_all))
    for test in ('kang2018_lateral', 'kang2018_twist'):
        out_.append(("the discs' three rotational laws x1.46 (Voo 1998, flexion, extrapolated)", test, rotations))
    # Voo's excess as a relaxing branch (a standard linear solid, the calibrated law its relaxed
    # spring): k_m = (1.50 - 1.03) N m/deg on the three rotations, relaxation times bracketing
    # an impact's (none cited); its damping at slow rates is k_m tau (session 36)
    k_m = (VOO_DYNAMIC_NMPDEG - VOO_QUASISTATIC_NMPDEG) * 180 / math.pi  # [N m/rad]
    for tau_ms in (10, 30, 100):
        branch = [(damping[0][0], lambda m, t=tau_ms: m.group(0) + '\n    relaxation: {stiffness: [0, 0, 0, '
                   '%.4g N*m/rad, %.4g N*m/rad, %.4g N*m/rad], time: %g ms}' % (k_m, k_m, k_m, t))]
        for test in ('stemper2004_rear_1p8ms', 'stemper2004_rear_2p6ms', 'kang2018_lateral', 'kang2018_twist', NBDL):
            out_.append(("the discs relaxing: Voo 1998's excess %.1f N m/rad on the rotations, tau %d ms"
                         % (k_m, tau_ms), test, branch))
    # the rest of the Mortensen et al. 2018 model's cervical muscles (session 37: erector spinae,
    # suboccipitals, longus capitis, longus colli's lower parts, scalenus medius and posterior;
    # scripts/headneck_muscles.py), passive in the PMHS tests; the NBDL run with all of them, and
    # with all but longus colli's lower parts (the largest set whose tone under gravity is found)
    for groups, tag in (('all', 'all'), ('erector,suboccipital,longus_capitis,scalenus', 'most')):
        folder = os.path.join(out, 'more_muscles_' + tag)
        base = os.path.join(folder, 'anatomical_more_nbdl_15g.yaml')
        label = ("the Mortensen model's other cervical muscles: %s" %
                 ('all 12 pairs' if tag == 'all' else "all but longus colli's two lower parts"))
        tests = [NBDL] + (['stemper2004_rear_1p8ms', 'stemper2004_rear_2p6ms', 'kang2018_lateral',
                           'kang2018_twist'] if tag == 'all' else [])
        if wanted(label):
            subprocess.run(['python3', os.path.join(root, 'scripts', 'make_headneck_anatomical_case.py'),
                            '--more-muscles', groups, '--out', base], check=True, stdout=subprocess.DEVNULL)
            if len(tests) > 1:
                subprocess.run(['python3', os.path.join(root, 'scripts', 'make_headneck_pmhs_cases.py'),
                                '--base', base, '--prefix', 'anatomical_more_'], check=True,
                               stdout=subprocess.DEVNULL)
        for test in tests:
            out_.append((label, test, [], base if test == NBDL else
                         os.path.join(folder, 'pmhs_anatomical_more_%s.yaml' % test)))
    # the rigs' posture (scripts/headneck_rig_posture.py): the neck built in it by the generator;
    # not the twist, whose rig turned T1 about an axis the data do not give
    rig = os.path.join(out, 'rig')
    label = "the rigs' posture (T1 at 24.5 deg, the condyles above it, the head level)"
    if wanted(label):
        subprocess.run(['python3', os.path.join(root, 'scripts', 'make_headneck_anatomical_case.py'), '--posture',
                        'rig', '--out', os.path.join(rig, 'anatomical_rig_nbdl_15g.yaml')], check=True,
                       stdout=subprocess.DEVNULL)
        subprocess.run(['python3', os.path.join(root, 'scripts', 'make_headneck_pmhs_cases.py'), '--base',
                        os.path.join(rig, 'anatomical_rig_nbdl_15g.yaml'), '--prefix', 'anatomical_rig_'],
                       check=True, stdout=subprocess.DEVNULL)
    for test in ('stemper2004_rear_1p8ms', 'stemper2004_rear_2p6ms', 'kang2018_lateral'):
        out_.append((label, test, [], os.path.join(rig, 'pmhs_anatomical_rig_%s.yaml' % test)))
    return out_


NBDL = 'nbdl_15g'  # the volunteers' test, run as a variant's fifth test
PREFIX = ''   # '' the synthetic neck, 'anatomical_' the BodyParts3D one (--neck)
TIMEOUT = 600  # [s] a run's wall time before it is reported as not finished


def run(mjm, out, test, subs=(), tag=None, source=None):
    """`source`: another case than cases/headneck/pmhs_PREFIXtest.yaml (a generated variant).
    TEST 'nbdl_15g' is the volunteers' run, PREFIXnbdl_15g.yaml against reference/nbdl_15g.yaml."""
    case_name = PREFIX + NBDL if test == NBDL else 'pmhs_%s%s' % (PREFIX, test)
    source = source or os.path.join(hn, case_name + '.yaml')
    with open(source) as f:
        text = f.read()
    folder = os.path.dirname(os.path.abspath(source))
    for pattern, repl in subs:
        text, n = re.subn(pattern, repl, text)
        if n == 0:
            raise SystemExit('no %r in %s' % (pattern, source))
    # the case written elsewhere: its relative file names made absolute
    text = re.sub(r'file: (?!/|shared:)', 'file: ' + folder + '/', text)
    case = os.path.join(out, '%s_%s.yaml' % (test, len(subs) if tag is None else tag))
    with open(case, 'w') as f:
        f.write(text)
    d = case[:-5]
    try:
        p = subprocess.run([mjm, 'run', case, '-o', d, '--overwrite'], stdout=subprocess.DEVNULL,
                           stderr=subprocess.PIPE, text=True, timeout=TIMEOUT)
        if p.returncode != 0:  # e.g. no static start: the case's one-line error
            return {'(run)': {'stopped': 'did not run (exit %d): %s' % (p.returncode, p.stderr.strip().split('\n')[-1])}}
    except subprocess.TimeoutExpired:  # how far it got: the last row of the partial output
        with open(os.path.join(d, 'bodies.csv.partial')) as f:
            last = f.read().strip().split('\n')[-1].split(',')[0]
        return {'(run)': {'stopped': 'did not finish in %d s: at %.0f ms' % (TIMEOUT, 1e3 * float(last))}}
    subprocess.run([mjm, 'compare', d, '--reference',
                    os.path.join(hn, 'reference', ('%s.yaml' if test == NBDL else 'pmhs_%s.yaml') % test)], check=True,
                   stdout=subprocess.DEVNULL)
    with open(os.path.join(d, 'compare', 'compare.json')) as f:
        return json.load(f)['channels']


def verdict(c):
    if 'in_corridor' not in c:
        return 'ISO %.2f' % c['iso_18571']['rating']
    f = c['in_corridor']
    return 'inside' if f >= 0.95 else 'partly' if f >= 0.5 else 'outside'


def row(label, name, c):
    if 'stopped' in c:
        return '| %s | every channel | %s | | | | **%s** |' % (
            label, c['stopped'], 'not run' if c['stopped'].startswith('did not run') else 'not run to the end')
    inside = '%.0f %%' % (100 * c['in_corridor']) if 'in_corridor' in c else '-'
    iso = c['iso_18571']
    return '| %s | %s | %.4g at %.0f ms | %.4g at %.0f ms | %s | %.2f (%s): %.2f %.2f %.2f %.2f | **%s** |' % (
        label, name, c['peak_sim'], c['peak_sim_t_ms'], c['peak_ref_mean'], c['peak_ref_t_ms'],
        inside, iso['rating'], iso['grade'], iso['corridor'], iso['phase'], iso['magnitude'],
        iso['slope'], verdict(c))


def facet_shares(out, test, t_ms):
    """Per level at t_ms: the facets' force (left + right) and moment about the joint centre,
    the disc bushing's moment, and the facets' share of the two moments."""
    d = os.path.join(out, '%s_0' % test)
    def row_at(name):
        with open(os.path.join(d, name)) as f:
            rows = list(csv.DictReader(f))
        return min(rows, key=lambda r: abs(float(r['t']) - t_ms / 1e3))
    c, t = row_at('contacts.csv'), row_at('tissues.csv')
    print('| level | facet force [N] | facet moment [N m] | disc moment [N m] | facet share |')
    print('|---|---|---|---|---|')
    for level in LEVELS:
        sides = [k[:-2] for k in c if k.startswith(level + '_') and k.endswith('.f')]
        f = sum(float(c[s_ + '.f']) for s_ in sides)
        mf = sum(float(c[s_ + '.my']) for s_ in sides)
        mb = float(t[level + '.my'])
        share = abs(mf) / (abs(mf) + abs(mb)) if abs(mf) + abs(mb) > 0 else 0
        print('| %s | %.0f | %.2f | %.2f | %.0f %% |' % (level, f, mf, mb, 100 * share))


def main():
    global PREFIX, TIMEOUT
    ap = argparse.ArgumentParser()
    ap.add_argument('--mjm', default=os.path.join(root, 'build/bin/mjm'))
    ap.add_argument('--out', default=os.path.join(root, 'out/pmhs_table'))
    ap.add_argument('--neck', choices=('synthetic', 'anatomical'), default='synthetic',
                    help='the neck of the cases: pmhs_*.yaml or pmhs_anatomical_*.yaml')
    ap.add_argument('--timeout', type=float, default=TIMEOUT,
                    help='wall seconds a run may take before it is reported as not finished')
    ap.add_argument('--only', metavar='TEXT',
                    help='run only the variants whose label contains TEXT, not the table itself')
    a = ap.parse_args()
    TIMEOUT = a.timeout
    PREFIX = 'anatomical_' if a.neck == 'anatomical' else ''
    a.out = os.path.join(a.out, a.neck) if a.neck != 'synthetic' else a.out
    os.makedirs(a.out, exist_ok=True)
    if not a.only:
        table(a)
    print('| variant (not shipped) | channel | model peak | reference peak | inside the corridor '
          '| ISO/TS 18571 rating (grade): corridor, phase, magnitude, slope | verdict |')
    print('|---|---|---|---|---|---|---|')
    for k, (label, test, subs, *case) in enumerate(anatomical_variants(a.out, a.only) if PREFIX else VARIANTS):
        if a.only and a.only not in label:
            continue
        for name, c in run(a.mjm, a.out, test, subs, 'v%d' % k, *case).items():
            if name != 't1_rotation':
                print(row('%s (%s)' % (label, test), name, c))


def table(a):
    """Every channel of every test with the shipped case, and the facets' shares."""
    print('| test | channel | model peak | reference peak (mid-line or mean) | inside the corridor '
          '| ISO/TS 18571 rating (grade): corridor, phase, magnitude, slope | verdict |')
    print('|---|---|---|---|---|---|---|')
    for label, test in TESTS:
        for name, c in run(a.mjm, a.out, test).items():
            print(row(label, name, c))
    print()
    if PREFIX:  # the facets' part in the extension at the head's peak (Stemper: 125 ms)
        for speed in ('1p8ms', '2p6ms'):
            print('Facets at 125 ms, Stemper 2004 rear %s:' % speed.replace('p', '.').replace('ms', ' m/s'))
            facet_shares(a.out, 'stemper2004_rear_' + speed, 125)
            print()


if __name__ == '__main__':
    main()
