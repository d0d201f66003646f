#!/usr/bin/env python3
"""The anatomical neck on its bones as BodyParts3D gives them against its digitised twin (every
bone through the simulated digitiser and CGAL's reconstruction, scripts/
make_headneck_anatomical_case.py): each of the five tests run with both, compared with its
reference by mjm compare, one markdown row per channel (peak, its time, ISO/TS 18571 rating,
share of the window inside the corridor where the reference has one).

    python3 scripts/headneck_digitised_compare.py OUT [--mjm build/bin/mjm]

Runs go to OUT/<case>/; the reconstructions are kept by mjm's surface store (MJM_SURFACE_CACHE).
"""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_headneck_anatomical_case import CHAIN, DIGITISED_EDGE, FILES  # noqa: E402

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), '..')
hn = os.path.join(root, 'cases', 'headneck')
# (test, source-bone case, reference)
TESTS = [('NBDL 15 g', 'anatomical_nbdl_15g', 'nbdl_15g'),
         ('Stemper 1.8 m/s', 'pmhs_anatomical_stemper2004_rear_1p8ms', 'pmhs_stemper2004_rear_1p8ms'),
         ('Stemper 2.6 m/s', 'pmhs_anatomical_stemper2004_rear_2p6ms', 'pmhs_stemper2004_rear_2p6ms'),
         ('Kang lateral', 'pmhs_anatomical_kang2018_lateral', 'pmhs_kang2018_lateral'),
         ('Kang twist', 'pmhs_anatomical_kang2018_twist', 'pmhs_kang2018_twist')]


def twin(case):
    return case.replace('anatomical_', 'anatomical_digitised_', 1)


def run(mjm, case, ref, out):
    d = os.path.join(out, case)
    subprocess.run([mjm, 'run', os.path.join(hn, case + '.yaml'), '-o', d, '-q', '--overwrite'],
                   check=True, stdout=subprocess.DEVNULL)
    subprocess.run([mjm, 'compare', d, '--reference', os.path.join(hn, 'reference', ref + '.yaml')],
                   check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(d, 'compare', 'compare.json')) as f:
        channels = json.load(f)['channels']
    with open(os.path.join(d, 'summary.json')) as f:
        wall = json.load(f).get('wall_s')
    return channels, wall


def cell(c):
    if 'peak_sim' not in c:
        return '—'
    s = '%.4g at %g ms' % (c['peak_sim'], c['peak_sim_t_ms'])
    iso = c.get('iso_18571', {}).get('rating')
    if iso is not None:
        s += ', ISO %.2f' % iso
    if c.get('in_corridor') is not None:
        s += ', %.0f %% in' % (100 * c['in_corridor'])
    return s


def bones(mjm, out):
    """Each bone through the same chain by the command line (the case's digitiser settings and
    seed, its edge): the reconstruction against its source, both ways."""
    shared = os.environ.get('MJM_DATA_DIR') or os.path.join(root, '..', 'shared')
    d = os.path.join(out, 'bones')
    os.makedirs(d, exist_ok=True)
    edge = DIGITISED_EDGE.replace(' ', '')
    print('| bone | triangles (source) | mean distance, rec. to source / source to rec. [mm] | 95th percentile [mm] | largest [mm] | volume | centre of mass moved [mm] | principal moments at one mass |')
    print('|---|---|---|---|---|---|---|---|')

    def props(mesh):
        return json.loads(subprocess.run([mjm, 'mesh', 'props', mesh, '--unit', 'mm', '--density', '1000kg/m^3',
                                          '--json'], check=True, capture_output=True, text=True).stdout)
    for body, f in FILES:
        src = os.path.join(shared, 'bones', 'bodyparts3d_neck', f + '.stl')
        cloud, rec = os.path.join(d, body + '.xyz'), os.path.join(d, body + '.stl')
        subprocess.run([mjm, 'mesh', 'digitise', src, '--unit', 'mm', '--points', '30000', '--noise',
                        '0.05mm', '--seed', str(1 + CHAIN.index(body)), '-o', cloud],
                       check=True, stdout=subprocess.DEVNULL)
        subprocess.run([mjm, 'mesh', 'reconstruct', cloud, '--unit', 'mm', '--edge', edge, '-o', rec,
                        '-q', '--json'], check=True, stdout=subprocess.DEVNULL)
        with open(rec + '.json') as fj:
            q = json.load(fj)
        c = json.loads(subprocess.run([mjm, 'mesh', 'compare', rec, src, '--unit', 'mm', '--json'],
                                      check=True, capture_output=True, text=True).stdout)
        a, b = c['a_to_b_m'], c['b_to_a_m']
        q_src = json.loads(subprocess.run([mjm, 'mesh', 'check', src, '--unit', 'mm', '--json'],
                                          check=True, capture_output=True, text=True).stdout)
        pr, ps = props(rec), props(src)
        moved = 1e3 * sum((x - y) ** 2 for x, y in zip(pr['com_m'], ps['com_m'])) ** 0.5
        # the principal moments of the same mass (the case's geometry.mass): relative change
        moments = ', '.join('%+.1f %%' % (100 * (r / pr['mass_kg'] / (t / ps['mass_kg']) - 1))
                            for r, t in zip(pr['principal_moments_kg_m2'], ps['principal_moments_kg_m2']))
        print('| %s | %d (%d) | %.3f / %.3f | %.2f / %.2f | %.2f / %.2f | %+.1f %% | %.2f | %s |' % (
            body, q.get('triangles', 0), q_src.get('triangles', 0), 1e3 * a['mean'], 1e3 * b['mean'],
            1e3 * a['p95'], 1e3 * b['p95'], 1e3 * a['max'], 1e3 * b['max'],
            100 * (c['volume_m3'][0] / c['volume_m3'][1] - 1), moved, moments))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('out')
    ap.add_argument('--mjm', default=os.path.join(root, 'build', 'bin', 'mjm'))
    ap.add_argument('--bones-only', action='store_true', help='only the reconstructions against their sources')
    a = ap.parse_args()
    bones(a.mjm, a.out)
    if a.bones_only:
        return
    print()
    print('| test | channel | source bones | digitised bones |')
    print('|---|---|---|---|')
    walls = []
    for test, case, ref in TESTS:
        src, wall_src = run(a.mjm, case, ref, a.out)
        dig, wall_dig = run(a.mjm, twin(case), ref, a.out)
        walls.append('%s %.1f / %.1f s' % (test, wall_src, wall_dig))
        for name in src:
            if 'peak_sim' in src[name]:
                print('| %s | %s | %s | %s |' % (test, name, cell(src[name]), cell(dig.get(name, {}))))
    print('\nwall time of the runs, source / digitised: ' + '; '.join(walls))


if __name__ == '__main__':
    main()
