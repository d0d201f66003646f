# scripts/headneck_muscles.py's second copy of the Mortensen et al. 2018 model: the scaled copy's
# muscles (OSIM_MORE_SCALED, OSIM_SHARED_SCALED) are mapped back onto the frames of the first
# (OSIM_MUSCLES) by one factor per body and the path length's ratio. The four muscles both copies
# hold are the check: mapped back, each point lands on the first copy's (transcribed from the
# other file) and l_opt, l_ts on its lengths. A factor 1 % off moves a skull point by > 0.5 mm.
import math

import pytest

from conftest import script_module


def muscles_module():
    return script_module("headneck_muscles")


def largest_point_error(a, b):
    return max(math.dist(p, q) for (_, p), (_, q) in zip(a, b))


def test_the_shared_muscles_map_back_onto_the_first_copy():
    H = muscles_module()
    first = {m[0]: m for m in H.OSIM_MUSCLES}
    mapped = H.unscaled(H.OSIM_SHARED_SCALED)
    assert len(mapped) == 4
    for name, fmax, lopt, lts, pts in mapped:
        ref = first[name]
        assert fmax == ref[1], name
        assert [b for b, _ in pts] == [b for b, _ in ref[4]], name
        # the copies round to 5-6 digits: 3 um of points tens of mm from their body's origin
        assert largest_point_error(pts, ref[4]) < 3e-6, name
        assert lopt == pytest.approx(ref[2], rel=1e-3), name
        assert lts == pytest.approx(ref[3], rel=1e-3), name


def test_one_factor_per_body_and_the_path_ratio_are_what_the_match_needs():
    H = muscles_module()
    first = {m[0]: m for m in H.OSIM_MUSCLES}
    # the points alone, unscaled (factor 1), miss by millimetres: the check is not vacuous
    raw = [(b, p) for b, p in H.OSIM_SHARED_SCALED[1][4]]
    assert largest_point_error(raw, first['splenius_capitis_c6'][4]) > 1e-3
    # a skull factor 1 % off misses the splenius's skull point by more than 0.5 mm
    anchor = dict(H.SCALED_ANCHOR)
    H.SCALED_ANCHOR['skull'] = (anchor['skull'][0] * 1.01, anchor['skull'][1])
    try:
        off = H.unscaled([H.OSIM_SHARED_SCALED[1]])[0]
        assert largest_point_error(off[4], first['splenius_capitis_c6'][4]) > 5e-4
    finally:
        H.SCALED_ANCHOR.clear()
        H.SCALED_ANCHOR.update(anchor)


def test_the_groups_cover_the_added_muscles_once():
    H = muscles_module()
    grouped = sum(H.MORE_GROUPS.values(), ())
    assert sorted(grouped) == sorted(m[0] for m in H.OSIM_MORE_SCALED)
    assert len(set(grouped)) == len(grouped)
    assert [m[0] for m in H.more_muscles(['erector'])] == list(H.MORE_GROUPS['erector'])
    assert len(H.more_muscles(['all'])) == len(H.OSIM_MORE_SCALED)
    # no added muscle repeats one of the first copy's
    assert not set(grouped) & {m[0] for m in H.OSIM_MUSCLES}
