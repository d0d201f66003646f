#!/usr/bin/env python3
"""Writes the PMHS validation cases of the passive neck (issue 23, item 5) and their reference
mappings for `mjm compare`:
  cases/headneck/pmhs_stemper2004_rear_1p8ms.yaml, pmhs_stemper2004_rear_2p6ms.yaml,
  pmhs_kang2018_lateral.yaml, pmhs_kang2018_twist.yaml
  cases/headneck/reference/pmhs_*.yaml
Each case is the validation case cases/headneck/nbdl_15g_neck_muscles.yaml (and, as
cases/headneck/pmhs_anatomical_*.yaml, the anatomical neck's anatomical_nbdl_15g.yaml) with only
what the cadaver test changes: the muscles' excitation off (PMHS have no tone and no reflexes; the
muscles keep their passive parallel element and fibre damping), gravity and the tone before the
pulse dropped where the validation case has them (the passive neck carries no head), T1 driven by the test's
measured pulse instead of the NBDL sled, the end time, and for the twist test the head clamped.
Nothing else is edited: one parameter set (tests/app/test_headneck_pmhs.cpp checks it line by
line). The data are read in place from shared:reference/pmhs_headneck/ (SAFER HBM validation
catalogue, Apache-2.0, digitised from Stemper et al. 2004 and Kang et al. 2018; see its
README). Axes: the data are SAE J211 (x anterior, y right, z down); the model's are x anterior,
y left, z up, so y and z components are negated (x components, rotations about x included,
keep their sign). Rerun after changing the validation case:
  python3 scripts/make_headneck_case.py && python3 scripts/make_headneck_pmhs_cases.py"""
import argparse, csv, os, re, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from headneck_muscles import TONE_SOLVED  # noqa: E402

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
shared = os.environ.get('MJM_DATA_DIR') or os.path.join(root, '..', 'shared')
hn = os.path.join(root, 'cases/headneck')
# the validation case of each neck, and the prefix of its PMHS cases: the synthetic neck and the
# BodyParts3D one (scripts/make_headneck_anatomical_case.py); the reference mappings are shared
BASES = [('nbdl_15g_neck_muscles.yaml', ''), ('anatomical_nbdl_15g.yaml', 'anatomical_'),
         ('anatomical_digitised_nbdl_15g.yaml', 'anatomical_digitised_')]
PMHS = 'shared:reference/pmhs_headneck/'
# --base CASE --out DIR: the PMHS cases of one anatomical validation case elsewhere (a variant,
# e.g. make_headneck_anatomical_case.py --posture rig), written to DIR as pmhs_PREFIXtest.yaml;
# nothing in cases/ is written (the reference mappings are the committed ones)
ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
ap.add_argument('--base', help='a validation case elsewhere (its PMHS cases only)')
ap.add_argument('--prefix', default='variant_', help="with --base: the cases' name prefix")
ap.add_argument('--out', help='with --base: the folder the cases go to')
ARGS = ap.parse_args()
if ARGS.base:
    BASES = [(os.path.abspath(ARGS.base), ARGS.prefix)]
OUT = os.path.abspath(ARGS.out or os.path.dirname(ARGS.base)) if ARGS.base else hn


def last_time_ms(rel):
    """The last sample time of a shared CSV's t_s column, in whole ms (the comparison window)."""
    with open(os.path.join(shared, 'reference/pmhs_headneck', rel)) as f:
        rows = list(csv.DictReader(f))
    return int(float(rows[-1]['t_s']) * 1000 + 1e-9)


def replace_once(text, pattern, repl, what):
    new, n = re.subn(pattern, repl, text, count=1, flags=re.S)
    if n != 1:
        raise SystemExit('make_headneck_pmhs_cases.py: cannot find %s' % what)
    return new


def variant(name, header, t_end, t1_motion, head_fixed=False, wrenches=False, tolerance=None):
    for base, prefix in BASES:
        one_variant(base, prefix + name, header, t_end, t1_motion, head_fixed, wrenches, tolerance)


def one_variant(BASE, name, header, t_end, t1_motion, head_fixed, wrenches, tolerance):
    with open(os.path.join(hn, BASE)) as f:
        text = f.read()
    text = replace_once(text, r'name: headneck_\w+\n', 'name: headneck_%s\n' % name, 'the name')
    text = replace_once(text, r'  t_end: [^\n]+\n', '  t_end: %s\n' % t_end, 't_end')
    tol = ''
    if tolerance and not re.search(r'\n  rtol: %s\n' % re.escape(tolerance), text):
        # numerics, not the model: the test's own converged tolerance (scripts/tolerance_study.py)
        text = replace_once(text, r'  rtol: [^\n]+\n', '  rtol: %s\n' % tolerance, 'rtol')
        text = replace_once(text, r'  atol: [^\n]+\n', '  atol: %s    # scripts/tolerance_study.py: '
                            'converged to 1 %% for this test\n' % tolerance, 'atol')
        tol = ' and the integration tolerance'
    if wrenches:
        text = replace_once(text, r'output:\n  dt: 1 ms\n', 'output:\n  dt: 1 ms\n  wrenches: true\n',
                            'the output block')
    text = replace_once(text, r'(  - name: T1\n    type: prescribed\n(?:    (?:position|orientation): [^\n]*\n)*    motion:\n).*?(?=    geometry:\n|  - name: C7\n)',
                        lambda m: m.group(1) + t1_motion, "T1's motion")
    if head_fixed:  # the head clamped: a fixed body with the same pose (its mass is then moot)
        text = replace_once(text, r'  - name: head\n', '  - name: head\n    type: fixed\n', 'the head')
    # gravity and the tone before the pulse dropped (the anatomical case has them): cadavers have
    # no tone, and the passive neck finds no equilibrium under the head's weight
    # (docs/validation-headneck.md); their rigs held the heads, which is not modelled
    text, dropped = re.subn(r'\n(gravity|initial_equilibrium): [^\n]+(?=\n)', '', text)
    text = text.replace('# ' + TONE_SOLVED, '# PMHS: no tone')
    text, n = re.subn(r'    excitation: [^\n]+\n', '    excitation: 0                 # PMHS: no tone, no reflexes\n', text)
    if n == 0:
        raise SystemExit('make_headneck_pmhs_cases.py: no muscle excitation in ' + BASE)
    out = os.path.join(OUT, 'pmhs_%s.yaml' % name)
    with open(out, 'w') as f:
        f.write('\n'.join('# ' + l if l else '#' for l in header.split('\n')) + '\n' +
                '# GENERATED by scripts/make_headneck_pmhs_cases.py from %s: the muscles passive\n'
                '# (%d muscle excitations set to 0%s), T1 driven by the test, t_end%s; nothing else changed.\n'
                % (BASE, n, ', gravity and the tone dropped' if dropped else '', tol) + text)
    print('wrote', os.path.relpath(out, root))


def table(axis, kind, rel, column, sign, unit='g'):
    scale = '' if sign > 0 else ', scale: -1'
    return ('      %s: {%s: {type: table, file: %s%s, time_column: t_s, time_unit: s, value_column: %s, '
            'value_unit: %s%s}}\n' % (axis, kind, PMHS, rel, column, unit, scale))


def channel(name, rel, unit, model, mean, lower=None, upper=None, margin=None, subjects=None,
            window_ms=None):
    w = window_ms if window_ms is not None else last_time_ms(rel)
    lines = ['  - name: %s' % name,
             '    file: %s%s' % (PMHS, rel),
             '    time_column: t_s',
             '    time_unit: s',
             '    mean_column: %s' % mean]
    if lower:
        lines += ['    lower_column: %s' % lower, '    upper_column: %s' % upper]
    if margin:
        lines.append('    corridor_margin: %s' % margin)
    if subjects:
        lines.append('    subject_prefix: %s' % subjects)
    lines += ['    unit: %s' % unit, '    window: [0 ms, %d ms]' % w, '    model: %s' % model]
    return '\n'.join(lines)


def reference(name, description, channels):
    if ARGS.base:   # a variant: the committed mappings serve it
        return
    out = os.path.join(hn, 'reference', 'pmhs_%s.yaml' % name)
    with open(out, 'w') as f:
        f.write('# GENERATED by scripts/make_headneck_pmhs_cases.py: the channels of\n'
                '# cases/headneck/pmhs_%s.yaml against %s (J211 data, model axes x\n'
                '# anterior, y left, z up: y and z components negated).\n' % (name, PMHS) +
                'description: %s\nchannels:\n' % description + '\n'.join(channels) + '\n')
    print('wrote cases/headneck/reference/pmhs_%s.yaml' % name)


def diagnose_file(name, description, channels, window_end_ms=None):
    """The same channels as `mjm diagnose` measured data (docs/diagnose.md): each corridor's
    mid-line as the value and its half-width (plus the margin, where given) as one SD (the
    catalogue does not say how the corridors were built: for a mean +- 1 SD corridor this is
    exact, for an envelope the SD is overstated and the diagnosis conservative). channels:
    (name, file, unit, model, lower column, upper column, margin or None), or for one curve
    (name, file, unit, model, None, value column, its SD with unit)."""
    if ARGS.base:
        return
    out = os.path.join(hn, 'reference', 'pmhs_%s_diagnose.yaml' % name)
    lines = []
    for (cname, rel, unit, model, lower, upper, margin) in channels:
        if lower is None:
            columns = 'value_column: %s, sd: %s,' % (upper, margin)
        else:
            columns = 'lower_column: %s, upper_column: %s,%s' % (
                lower, upper, ' corridor_margin: %s,' % margin if margin else '')
        lines.append('  - {name: %s, file: %s%s,\n'
                     '     time_column: t_s, time_unit: s, %s\n'
                     '     unit: %s, window: [1 ms, %d ms], model: %s}'
                     % (cname, PMHS, rel, columns, unit, window_end_ms or last_time_ms(rel),
                        model))
    with open(out, 'w') as f:
        f.write('# GENERATED by scripts/make_headneck_pmhs_cases.py: the channels of\n'
                '# reference/pmhs_%s.yaml as measured data for `mjm diagnose`: a corridor\'s\n'
                '# mid-line the value, its half-width one SD (how the catalogue built the corridors\n'
                '# is not stated: for mean +- 1 SD exact, for an envelope conservative); a single\n'
                '# curve with the SD its description states. E.g.\n'
                '#   mjm diagnose cases/headneck/pmhs_anatomical_%s.yaml \\\n'
                '#       --measured cases/headneck/reference/pmhs_%s_diagnose.yaml\n'
                % (name, name, name) +
                'description: %s\nchannels:\n' % description + '\n'.join(lines) + '\n')
    print('wrote cases/headneck/reference/pmhs_%s_diagnose.yaml' % name)


# Stemper et al. 2004: T1 accelerated forward (+x in both frames); the head-T1 angle and the
# segmental angles positive in extension (the model's rotations about y are positive in
# flexion: scale -1); corridors as bounds, their mid-line is not a measured mean.
for speed, label in (('1p8ms', '1.8'), ('2p6ms', '2.6')):
    folder = 'stemper2004_pmhs_rear_%s/' % speed
    variant('stemper2004_rear_%s' % speed,
            'Stemper et al. (2004) PMHS rear impact at %s m/s: isolated head-neck, T1 driven forward\n'
            'by the measured pulse (%st1_pulse.csv, as given: ΔV %s m/s).'
            % (label, PMHS + folder, '1.83' if speed == '1p8ms' else '2.39, not the title\'s 2.58'),
            '0.14 s', table('x', 'acceleration', folder + 't1_pulse.csv', 'ax_t1_g', +1))
    chans = [channel('head_t1_angle', folder + 'head_t1_angle.csv', 'deg',
                     '{column: head, twist: y, minus: T1, scale: -1}', 'mid_deg', 'lower_deg', 'upper_deg'),
             channel('head_t1_retraction', folder + 'head_t1_retraction.csv', 'm',
                     '{column: head.x, minus: T1.x, zero_start: true}', 'mid_m', 'lower_m', 'upper_m')]
    for upper, lower in (('C2', 'C3'), ('C3', 'C4'), ('C4', 'C5'), ('C5', 'C6'), ('C6', 'C7')):
        seg = 'seg_C%s%s_angle' % (upper[1], lower[1])
        chans.append(channel(seg, folder + seg + '.csv', 'deg',
                             '{column: %s, twist: y, minus: %s, scale: -1}' % (upper, lower),
                             'mid_deg', 'lower_deg', 'upper_deg'))
    reference('stemper2004_rear_%s' % speed,
              'Stemper et al. 2004 PMHS rear impact %s m/s, corridors (head-T1 angle and segmental '
              'angles positive in extension)' % label, chans)
    diag = [('head_t1_angle', folder + 'head_t1_angle.csv', 'deg',
             '{column: head, twist: y, minus: T1, scale: -1}', 'lower_deg', 'upper_deg', None),
            ('head_t1_retraction', folder + 'head_t1_retraction.csv', 'm',
             '{column: head.x, minus: T1.x, zero_start: true}', 'lower_m', 'upper_m', None)]
    for upper, lower in (('C2', 'C3'), ('C3', 'C4'), ('C4', 'C5'), ('C5', 'C6'), ('C6', 'C7')):
        seg = 'seg_C%s%s_angle' % (upper[1], lower[1])
        diag.append((seg, folder + seg + '.csv', 'deg',
                     '{column: %s, twist: y, minus: %s, scale: -1}' % (upper, lower),
                     'lower_deg', 'upper_deg', None))
    diagnose_file('stemper2004_rear_%s' % speed,
                  'Stemper et al. 2004 PMHS rear impact %s m/s, corridors as mid-line +- 1 SD' % label,
                  diag)

# Kang et al. 2018 lateral: T1 accelerated toward the right (+y J211 = -y here); two
# specimens, their range widened by 10 % of the peak (issue 23: within the two specimens'
# range, +-10 %). Lateral bending is a rotation about x: the same sign in both frames.
folder = 'kang2018_pmhs_lateral/'
variant('kang2018_lateral',
        'Kang et al. (2018) PMHS lateral impact at 14 km/h: isolated head-neck, T1 driven toward\n'
        'the right (J211 +y, the model\'s -y) by the measured pulse (%st1_pulse.csv).\n'
        'The rig\'s pretension is not modelled (its details are in the paper, not in the data).'
        % (PMHS + folder), '0.2 s', table('y', 'acceleration', folder + 't1_pulse.csv', 'ay_t1_g', -1),
        # at the anatomical case's 1e-5 a facet force (C7-T1 left) moved by 1.4 % of its peak
        # from the 1e-7 run's, at 1e-6 by 0.05 % (docs/performance.md, session 28)
        tolerance='1e-6')
reference('kang2018_lateral', 'Kang et al. 2018 PMHS lateral impact 14 km/h, two specimens', [
    channel('head_lateral_bending', folder + 'head_rotx.csv', 'deg', '{column: head, twist: x}',
            'mean2_deg', 'min2_deg', 'max2_deg', '10 %', 'pmhs'),
    channel('head_y_accel', folder + 'head_ay.csv', 'g', '{column: head.ay, scale: -1}',
            'mean2_g', 'min2_g', 'max2_g', '10 %', 'pmhs')])
diagnose_file('kang2018_lateral',
              'Kang et al. 2018 PMHS lateral impact 14 km/h, the two specimens\' range widened by 10 % '
              'of the peak as mid-line +- 1 SD', [
                  ('head_lateral_bending', folder + 'head_rotx.csv', 'deg', '{column: head, twist: x}',
                   'min2_deg', 'max2_deg', '10 %'),
                  ('head_y_accel', folder + 'head_ay.csv', 'g', '{column: head.ay, scale: -1}',
                   'min2_g', 'max2_g', '10 %')])

# Kang et al. 2018 twist: the head clamped, T1 turned about z by the measured sled angular
# velocity (J211 z down: negated). The torsion moment is the one the neck puts on T1 about z:
# it opposes the model's negative rotation, so it is positive as the measured Mz (the rig's).
folder = 'kang2018_pmhs_twist/'
variant('kang2018_twist',
        'Kang et al. (2018) PMHS axial twist: head clamped, T1 (the sled) turned about z by the\n'
        'measured sled angular velocity (%stwist_test_time_history.csv).' % (PMHS + folder),
        '0.2 s', table('rz', 'velocity', folder + 'twist_test_time_history.csv', 'sled_wz_degps', -1,
                       'deg/s'), head_fixed=True, wrenches=True)
reference('kang2018_twist', 'Kang et al. 2018 PMHS axial twist, one specimen', [
    channel('t1_rotation', folder + 'rotz_curve.csv', 'deg', '{column: T1, twist: z, scale: -1}',
            'rotz_deg'),
    channel('torsion_moment', folder + 'mz_curve.csv', 'N*m',
            '{column: T1.t_tissue_z, plus: [T1.t_damping_z, T1.t_contact_z]}', 'mz_Nm')])
# For the diagnosis the raw record's calculated moment (20 kHz; the digitised mz_curve.csv steps
# back in time on its steep rises), over the comparison's window. One specimen, no spread: its SD
# taken as 10 % of the moment's peak, the tolerance issue 23 gives the lateral tests' two-specimen
# range (stated in the file; the diagnosis scales with it).
with open(os.path.join(shared, 'reference/pmhs_headneck', folder,
                       'twist_test_time_history.csv')) as f:
    MZ_PEAK = max(abs(float(r['calculated_mz_Nm'])) for r in csv.DictReader(f)
                  if 0 <= float(r['t_s']) <= 0.2)
diagnose_file('kang2018_twist',
              'Kang et al. 2018 PMHS axial twist, one specimen, the torsion moment with an SD of 10 %% '
              'of its peak (%.2f N*m)' % MZ_PEAK, [
                  ('torsion_moment', folder + 'twist_test_time_history.csv', 'N*m',
                   '{column: T1.t_tissue_z, plus: [T1.t_damping_z, T1.t_contact_z]}', None,
                   'calculated_mz_Nm', '%.3g N*m' % (0.1 * MZ_PEAK))], window_end_ms=199)
