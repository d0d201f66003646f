#!/usr/bin/env python3
"""Where a head-neck run's rotation goes: each level's flexion (+) or extension (-) at the head's
peak rotation and its extremes over the run, from the discs' relative rotation about y (each
nonlinear bushing's `ry` in tissues.csv, body2 relative to body1 in the disc frame), and each
ligament's largest deflection against its Mattucci & Cronin (2015) failure deflection d_fail
(`../shared/reference/cervical/mattucci2015_ligaments.csv`, read in place), with the time
summary.json's events give for the crossing.
Usage, from the project root: python3 scripts/headneck_segments.py RUN_DIR [--peak-sign +1|-1]
(RUN_DIR: an `mjm run -o` folder of a head-neck case; --peak-sign -1 for extension, as in the
rear impacts)."""
import argparse, csv, json, math, os

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
MATTUCCI = os.path.join(root, '..', 'shared', 'reference', 'cervical', 'mattucci2015_ligaments.csv')
LEVELS = ['C0C1', 'C1C2', 'C2C3', 'C3C4', 'C4C5', 'C5C6', 'C6C7', 'C7T1']
KINDS = ['ALL', 'PLL', 'LF', 'ISL', 'CLl', 'CLr']


def twist_y(qw, qy):
    return math.degrees(2 * math.atan2(qy, qw))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('run')
    ap.add_argument('--peak-sign', type=float, default=1.0)
    a = ap.parse_args()
    with open(os.path.join(a.run, 'bodies.csv')) as f:
        bodies = list(csv.DictReader(f))
    with open(os.path.join(a.run, 'tissues.csv')) as f:
        tissues = list(csv.DictReader(f))
    with open(os.path.join(a.run, 'summary.json')) as f:
        events = {e['element']: e['t'] for e in json.load(f)['events']}
    d_fail = {}
    with open(MATTUCCI) as f:
        for r in csv.DictReader(f):
            d_fail[r['ligament']] = float(r['d_fail_mm'])
    rot = [a.peak_sign * twist_y(float(r['head.qw']), float(r['head.qy'])) for r in bodies]
    i = max(range(len(rot)), key=lambda k: rot[k])
    t_peak = float(bodies[i]['t'])
    print('head rotation peak %.1f deg at %.0f ms (twist about y from its quaternion)' %
          (a.peak_sign * rot[i], 1e3 * t_peak))
    print('| level | at the peak [deg] | largest flexion [deg] | largest extension [deg] | '
          'ligaments: largest deflection / d_fail (time past d_fail) |')
    print('|---|---|---|---|---|')
    for lev in reversed(LEVELS):
        col = lev + '.ry'
        if col not in tissues[0]:
            continue
        ry = [math.degrees(float(r[col])) for r in tissues]
        ligs = []
        for k in KINDS:
            name = '%s_%s' % (lev, k)
            if name + '.deflection' not in tissues[0]:
                continue
            dmax = max(float(r[name + '.deflection']) for r in tissues) * 1e3
            kind = k[:2] if k.startswith('CL') else k
            past = ' (%.0f ms)' % (1e3 * events[name]) if name in events else ''
            ligs.append('%s %.1f/%.2f mm%s' % (k, dmax, d_fail[kind], past))
        print('| %s | %.1f | %.1f | %.1f | %s |' % (lev, ry[i], max(ry), min(ry), ', '.join(ligs)))


if __name__ == '__main__':
    main()
