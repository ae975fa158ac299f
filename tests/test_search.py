"""Adaptive search: minima narrower than the coarse grid and crossings, located to the stated
resolution; every point an ordinary cached row."""

import numpy as np
import pandas as pd
import pytest
from _sweep_points import DIPS, dips, noisy_dips, plateau

from studies.search import Crossing, Extrema, Scan, crossings, local_extrema, search

RESOLUTION = 0.002


def test_the_search_locates_minima_narrower_than_its_coarse_grid(tmp_path):
    scan = Scan(fixed={}, axis="x", coarse=np.round(np.arange(0.0, 1.0001, 0.05), 3),
                goal=Extrema("minimum", RESOLUTION))
    table = search("dips", dips, [scan], workers=1, cache_dir=tmp_path)
    found = local_extrema(table["x"], table["y"], table["y_err"])
    assert len(found) == len(DIPS)
    for m, (centre, _, _) in zip(found, DIPS, strict=True):
        assert m["low"] < centre < m["high"]
        assert m["high"] - m["low"] <= 2 * RESOLUTION * (1 + 1e-9)
    assert table.attrs["search"][0]["resolved"]
    assert set(table["stage"]) == {"coarse", "refined"}
    # far fewer points than a grid at the resolution (500)
    assert len(table) < 150
    # started again, every point comes from the cache and the table is the same
    again = search("dips", dips, [scan], workers=1, cache_dir=tmp_path)
    assert again.attrs["counts"]["run"] == 0
    pd.testing.assert_frame_equal(again, table)


def test_with_noise_and_failing_points_the_other_minima_are_still_resolved():
    scan = Scan(fixed={}, axis="x", coarse=np.round(np.arange(0.0, 1.0001, 0.05), 3),
                goal=Extrema("minimum", RESOLUTION))
    table = search("noisy_dips", noisy_dips, [scan], workers=1)
    assert (table["x"] == 0.3).sum() == 1 and table.loc[table["x"] == 0.3, "status"].iloc[0] \
        == "exception"
    failed = table[table["status"] == "exception"]
    assert len(failed) == len(set(failed["x"]))   # no failed point is asked for twice
    ok = table[table["status"] != "exception"]
    found = local_extrema(ok["x"], ok["y"], ok["y_err"])
    # the first dip lies where every point fails: it is not seen; the other two are found
    # and resolved, the failures around the first do not hold them up
    for centre, _, _ in DIPS[1:]:
        m = next(m for m in found if m["low"] <= centre <= m["high"])
        assert m["high"] - m["low"] <= 2 * RESOLUTION * (1 + 1e-9), centre


def test_a_minimum_whose_bottom_noise_keeps_wide_is_bracketed_whole_and_not_called_resolved():
    scan = Scan(fixed={}, axis="x", coarse=np.round(np.arange(0.0, 1.0001, 0.05), 3),
                goal=Extrema("minimum", RESOLUTION))
    table = search("plateau", plateau, [scan], workers=1)
    found = local_extrema(table["x"], table["y"], table["y_err"])
    assert len(found) == 1
    assert found[0]["low"] <= 0.42 and found[0]["high"] >= 0.58   # the flat bottom, whole
    assert not table.attrs["search"][0]["resolved"]
    assert len(table) < 80   # refinement stops once noise sets the bracket


def test_the_search_brackets_a_crossing_to_its_resolution(tmp_path):
    scan = Scan(fixed={}, axis="x", coarse=np.linspace(0.0, 1.0, 6), column="above",
                goal=Crossing(0.0, RESOLUTION))
    table = search("dips", dips, [scan], workers=1)
    found = crossings(table["x"], table["above"], 0.0)
    assert len(found) == 1 and found[0]["rising"]
    assert found[0]["low"] < 0.6180 < found[0]["high"]
    assert found[0]["high"] - found[0]["low"] <= RESOLUTION
    assert abs(found[0]["x"] - 0.6180) < RESOLUTION / 2


def test_noise_on_a_flat_stretch_rarely_makes_a_minimum_and_a_deep_dip_always_does():
    rng = np.random.default_rng(3)
    x = np.linspace(0, 1, 41)
    err = np.full(x.size, 0.01)
    dip = 0.08 * np.exp(-(((x - 0.5) / 0.04) ** 2))   # eight errors deep
    false, found = 0, 0
    for _ in range(100):
        false += len(local_extrema(x, 1 + err * rng.standard_normal(x.size), err))
        minima = local_extrema(x, 1 + err * rng.standard_normal(x.size) - dip, err)
        found += any(m["low"] < 0.5 < m["high"] for m in minima)
    assert false <= 5           # over 100 stretches of 41 noisy points
    assert found >= 95


def test_a_crossing_is_read_between_opposite_signs_and_a_touch_is_none():
    assert crossings([0, 1, 2], [1.0, 0.0, 1.0], 0.0) == []
    found = crossings([0, 1, 2], [-1.0, 0.0, 1.0], 0.0)
    assert len(found) == 1 and found[0]["x"] == 1.0 and found[0]["rising"]
    assert crossings([0, 1, 2, 3], [1.0, 0.5, -0.5, -1.0], 0.0)[0]["x"] == pytest.approx(1.5)


@pytest.mark.parametrize("bad, message", [
    ({"coarse": [0.0, 1.0]}, "at least 3"),
    ({"coarse": [0.0, 0.5, float("nan")]}, "finite"),
])
def test_a_scan_refuses_what_it_cannot_search(bad, message):
    options = {"fixed": {}, "axis": "x", "coarse": [0.0, 0.5, 1.0],
               "goal": Extrema("minimum", 0.01), **bad}
    with pytest.raises(ValueError, match=message):
        Scan(**options)


def test_goals_refuse_bad_resolutions():
    with pytest.raises(ValueError, match="resolution"):
        Extrema("minimum", 0.0)
    with pytest.raises(ValueError, match="kind"):
        Extrema("lowest", 0.1)
    with pytest.raises(ValueError, match="level"):
        Crossing(float("nan"), 0.1)
