#!/usr/bin/env python3
"""Where a head-neck run bends: each level's flexion (+) or extension (-) [deg] from the start,
at the head-T1 peak and at any times asked for, beside the in-vitro rotations at the largest
moments measured -- Panjabi et al. 2001 (1 N*m, every level C0-C1 ... C6-C7) and Nightingale et
al. 2007 (3.5 N*m, O-C2, C4-C5, C6-C7; the average curve) -- read in place from
shared:reference/cervical/. An angle is the difference of the two bodies' rotations about the
world y axis, 2 atan2(q_y, q_w) unwrapped, as `mjm compare`'s `{twist: y, minus: ...}` (the
Stemper segmental channels). Then each level's ligaments (LEVEL_ALL, _PLL, _LF, _ISL, _CLl, _CLr in tissues.csv): the largest
deflection over the run against the Mattucci & Cronin (2015) failure deflection d_fail
(shared:reference/cervical/mattucci2015_ligaments.csv) and, from summary.json's events, when it
first passed it ("past failure" with `failure: false`, "failed" with `failure: true`).
With --case CASE (the case OUT was run from): each level's muscle moment capacity at the run's
first sample, the sum over the muscles whose path crosses the level of F_max times the moment
arm about the disc centre (the nonlinear bushing's frame1) about y, extensors and flexors apart,
and their sum (all fully excited, as the NBDL case's fitted rise takes them) -- the force-length
factor left out.
Usage, after `mjm run CASE -o OUT`:
  python3 scripts/headneck_level_angles.py OUT [--at-ms 100 150] [--case CASE]
The case's bodies must be T1, C7 ... C1 and head (both neck cases are). Rotations about y are
positive in flexion in the model's axes (x forward, z up)."""
import argparse, csv, json, math, os

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
shared = os.environ.get('MJM_DATA_DIR') or os.path.join(root, '..', 'shared')
CHAIN = ['T1', 'C7', 'C6', 'C5', 'C4', 'C3', 'C2', 'C1', 'head']
# the level between CHAIN[k] (below) and CHAIN[k+1] (above), as the data name it
LEVELS = ['C7T1', 'C6C7', 'C5C6', 'C4C5', 'C3C4', 'C2C3', 'C1C2', 'C0C1']
NIGHTINGALE = {'C6C7': 'C67', 'C4C5': 'C45'}  # O-C2 spans two levels: printed for C0-C2


def twist_y(rows, body):
    """The body's rotation about world y [deg] at every sample, unwrapped."""
    out, prev = [], None
    for r in rows:
        a = 2 * math.atan2(float(r[body + '.qy']), float(r[body + '.qw']))
        if prev is not None:
            a = prev + math.remainder(a - prev, 2 * math.pi)
        out.append(a)
        prev = a
    return [math.degrees(a) for a in out]


def largest(path, key, where):
    """(moment [N*m], rotation [deg]) at the largest |moment| of each group of a CSV."""
    best = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            if not where(r):
                continue
            k, m = key(r), float(r['moment_Nm'])
            if k not in best or abs(m) > abs(best[k][0]):
                best[k] = (m, float(r['rotation_deg']))
    return best


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('out', help='a run folder with bodies.csv')
    ap.add_argument('--at-ms', type=float, nargs='*', default=[])
    ap.add_argument('--case', help='the case the run is of: the muscles\' moment capacity')
    a = ap.parse_args()
    with open(os.path.join(a.out, 'bodies.csv')) as f:
        rows = list(csv.DictReader(f))
    t_ms = [1e3 * float(r['t']) for r in rows]
    tw = {b: twist_y(rows, b) for b in CHAIN}
    rel = lambda lo, up, i: (tw[up][i] - tw[lo][i]) - (tw[up][0] - tw[lo][0])
    peak = max(range(len(rows)), key=lambda i: rel('T1', 'head', i))
    samples = [peak] + [min(range(len(rows)), key=lambda i: abs(t_ms[i] - t)) for t in a.at_ms]
    cerv = os.path.join(shared, 'reference', 'cervical')
    panjabi = {}
    for sign in (1, -1):
        for lv, v in largest(os.path.join(cerv, 'panjabi2001_flexion_extension.csv'),
                             lambda r: r['level'],
                             lambda r: sign * float(r['moment_Nm']) > 0).items():
            panjabi[(lv, sign)] = v
    night = {}
    for sign, d in ((1, 'flex'), (-1, 'ext')):
        for seg, v in largest(os.path.join(cerv, 'nightingale2007_moment_rotation.csv'),
                              lambda r: r['segment'],
                              lambda r: r['direction'] == d and r['curve'] == 'average').items():
            night[(seg, sign)] = v
    head = ['level'] + ['t = %.0f ms%s' % (t_ms[i], ' (head-T1 peak)' if k == 0 else '')
                        for k, i in enumerate(samples)]
    head += ['Panjabi 2001 at +-1 N*m (flex / ext)', 'Nightingale 2007 at +-3.5 N*m (flex / ext)']
    print('| ' + ' | '.join(head) + ' |')
    print('|---' * len(head) + '|')
    fmt = lambda v: '%.1f' % v[1] if v else '-'
    for k in reversed(range(len(LEVELS))):
        lv = LEVELS[k]
        cells = [lv] + ['%.1f' % rel(CHAIN[k], CHAIN[k + 1], i) for i in samples]
        cells.append('%s / %s' % (fmt(panjabi.get((lv, 1))), fmt(panjabi.get((lv, -1)))))
        seg = NIGHTINGALE.get(lv, 'OC2' if lv == 'C1C2' else None)
        cells.append('%s / %s%s' % (fmt(night.get((seg, 1))), fmt(night.get((seg, -1))),
                                    ' (O-C2)' if seg == 'OC2' else '') if seg else '-')
        print('| ' + ' | '.join(cells) + ' |')
    print('| head-T1 | ' + ' | '.join('%.1f' % rel('T1', 'head', i) for i in samples) + ' | | |')
    ligaments(a.out, cerv)
    if a.case:
        muscle_capacity(a.case, rows[0])


def muscle_capacity(case_path, first):
    """Each level's muscles: sum of F_max x moment arm about the disc centre, about y [N*m]."""
    import yaml  # only here: the other tables need nothing beyond the standard library
    with open(case_path) as f:
        case = yaml.safe_load(f)

    def si(v):  # "12 mm" -> 0.012, "204 N" -> 204
        q = str(v).split()
        return float(q[0]) * (1e-3 if len(q) > 1 and q[1] == 'mm' else 1.0)

    def world(body, point):  # body-frame point -> world, at the first sample
        w, x, y, z = (float(first[body + '.q' + c]) for c in 'wxyz')
        R = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
             [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
             [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
        p = [si(c) for c in point]
        return [float(first[body + '.' + 'xyz'[i]]) + sum(R[i][j] * p[j] for j in range(3))
                for i in range(3)]

    tissues = case['tissues']
    discs = {t['name']: t for t in tissues if t.get('type') == 'nonlinear_bushing'}
    print()
    print('| level | muscles\' extension capacity [N*m] | flexion capacity [N*m] | '
          'net, all fully excited [N*m] |')
    print('|---|---|---|---|')
    for k in reversed(range(len(LEVELS))):
        disc = discs.get(LEVELS[k])
        if not disc:
            continue
        c = world(disc['body1'], disc['frame1']['position'])
        ext = flex = 0.0
        for t in tissues:
            if t.get('type') != 'muscle':
                continue
            pts = [(CHAIN.index(q['body']), world(q['body'], q['point'])) for q in t['path']]
            for (ia, pa), (ib, pb) in zip(pts, pts[1:]):
                if ia <= k < ib:  # this segment crosses the level: the pull on the upper point
                    d = [pa[i] - pb[i] for i in range(3)]
                    n = math.sqrt(sum(v * v for v in d))
                    r = [pb[i] - c[i] for i in range(3)]
                    m = si(t['max_force']) * (r[2] * d[0] - r[0] * d[2]) / n
                    ext, flex = (ext + m, flex) if m < 0 else (ext, flex + m)
        print('| %s | %.1f | %.1f | %.1f |' % (LEVELS[k], ext, flex, ext + flex))


def ligaments(out, cerv):
    """Each level's ligaments: largest deflection / d_fail [mm], and when d_fail was passed."""
    tissues_csv = os.path.join(out, 'tissues.csv')
    if not os.path.exists(tissues_csv):
        return
    with open(tissues_csv) as f:
        rows = list(csv.DictReader(f))
    events = {}
    summary = os.path.join(out, 'summary.json')
    if os.path.exists(summary):
        with open(summary) as f:
            events = {e['element']: e['t'] for e in json.load(f).get('events', [])}
    with open(os.path.join(cerv, 'mattucci2015_ligaments.csv')) as f:
        d_fail = {r['ligament']: float(r['d_fail_mm']) for r in csv.DictReader(f)}
    print()
    print('| level | ligaments: largest deflection / d_fail [mm] (first past d_fail) |')
    print('|---|---|')
    for lv in LEVELS:
        cells = []
        for k in ('ALL', 'PLL', 'LF', 'ISL', 'CLl', 'CLr'):
            name = '%s_%s' % (lv, k)
            if name + '.deflection' not in rows[0]:
                continue
            dmax = 1e3 * max(float(r[name + '.deflection']) for r in rows)
            past = ' (%.0f ms)' % (1e3 * events[name]) if name in events else ''
            cells.append('%s %.1f/%.2f%s' % (k, dmax, d_fail[k[:2] if k.startswith('CL') else k],
                                              past))
        if cells:
            print('| %s | %s |' % (lv, ', '.join(cells)))


if __name__ == '__main__':
    main()
