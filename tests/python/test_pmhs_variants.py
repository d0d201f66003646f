# scripts/headneck_pmhs_table.py's variant laws against their closed forms: each level's
# calibrated table (read here on its own) scaled by Voo et al. 1998's 1.50/1.03, shifted by the
# excess 0.47 N m/deg times the rotation, and extended 30 deg beyond its ends at FACTOR times the
# end slopes; and the substitutions that point a case at the rewritten files.
import os
import re

import pytest

from conftest import SOURCE, script_module

LEVELS = ("C0C1", "C1C2", "C2C3", "C3C4", "C4C5", "C5C6", "C6C7", "C7T1")


def table_script():
    return script_module("headneck_pmhs_table")


def points(path):
    with open(path) as f:
        return [tuple(map(float, l.split(","))) for l in f if l[0] in "-0123456789"]


def flat(pts):
    return [v for p in pts for v in p]


def calibrated(level, axis):
    return points(os.path.join(SOURCE, "cases", "headneck", "calibrated", "anatomical",
                               "%s_%s.csv" % (level, axis)))


def written(subs, level, axis):
    """The file a substitution points LEVEL's AXIS law at."""
    name = "%s_%s.csv" % (level, axis)
    [path] = [r[len("file: "):] for p, r in subs if re.search(p, "file: calibrated/anatomical/" + name)]
    return points(path)


def test_dynamic_laws_scale_every_moment_by_voos_ratio(tmp_path):
    t = table_script()
    subs = t.dynamic_laws(str(tmp_path), ("rx", "ry", "rz"))
    for level in LEVELS:
        for axis in ("rx", "ry", "rz"):
            got, want = written(subs, level, axis), calibrated(level, axis)
            assert [x for x, _ in got] == pytest.approx([x for x, _ in want], abs=1e-4)
            assert [m for _, m in got] == pytest.approx([m * 1.50 / 1.03 for _, m in want], rel=1e-5, abs=1e-9)
    # the flexion slope beyond the table: Voo's dynamic 1.50 N m/deg in place of 1.03
    [slope] = [(p, r) for p, r in subs if "slope_above" in p]
    assert re.sub(slope[0], slope[1], "slope_above: 1.03 N*m/deg}") == "slope_above: 1.50 N*m/deg}"
    assert not any("slope_above" in p for p, _ in t.dynamic_laws(str(tmp_path), ("rx",)))


def test_dynamic_excess_adds_a_linear_stiffness_from_neutral(tmp_path):
    t = table_script()
    subs = t.dynamic_excess(str(tmp_path), ("ry",))
    for level in LEVELS:
        got, want = written(subs, level, "ry"), calibrated(level, "ry")
        assert [m for _, m in got] == pytest.approx([m + 0.47 * x for x, m in want], rel=1e-5, abs=1e-5)


@pytest.mark.parametrize("factor", [3, 10])
def test_beyond_panjabi_extends_each_end_30_degrees_at_factor_times_its_slope(tmp_path, factor):
    t = table_script()
    subs = t.beyond_panjabi(str(tmp_path), "rz", factor)
    for level in LEVELS:
        got, want = written(subs, level, "rz"), calibrated(level, "rz")
        assert flat(got[1:-1]) == pytest.approx(flat(want), rel=1e-5, abs=1e-5)
        (x0, m0), (x1, m1), (xa, ma), (xb, mb) = want[0], want[1], want[-2], want[-1]
        assert got[0] == pytest.approx((x0 - 30, m0 - factor * (m1 - m0) / (x1 - x0) * 30), rel=1e-5)
        assert got[-1] == pytest.approx((xb + 30, mb + factor * (mb - ma) / (xb - xa) * 30), rel=1e-5)
