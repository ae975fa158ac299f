"""The clusters study: the quasi-particles a defect makes, counted in fixed bins."""

import math

import numpy as np
import pandas as pd
import pytest

from quasiparticle.clusters import CLUSTER_COLUMNS
from studies import clusters, impurity

#: Short interface chains (the interface at bead 30 of 90): the same lives, a third the time.
SHORT = {"at": 30, "n_beads": 90}


def _lives(rows):
    """A cluster-life table of ``(birth_first, birth_last, n_beads, t_birth, t_death)`` rows."""
    table = pd.DataFrame(rows, columns=["birth_first", "birth_last", "n_beads", "t_birth",
                                        "t_death"])
    return table.reindex(columns=list(CLUSTER_COLUMNS)).assign(**table)


def test_each_life_falls_in_one_size_and_one_lifetime_bin():
    # sizes 2, 3, 9 and lifetimes 0.05, 1 (a lower edge belongs to its bin), 40 (alive at
    # the end: its lifetime runs to t_end) transit times of 2 s
    lives = _lives([(50, 51, 2, 0.0, 0.1), (50, 52, 3, 1.0, 3.0), (49, 57, 9, 20.0, math.nan)])
    row = clusters.statistics(lives, t_end=100.0, transit=2.0)
    sizes = [row[c] for c in clusters.SIZE_COLUMNS]
    lifetimes = [row[c] for c in clusters.LIFE_COLUMNS]
    assert sizes == [1, 1, 0, 0, 0, 0, 1]
    assert lifetimes == [1, 0, 0, 1, 0, 0, 1]
    assert row["n_lives"] == 3 and row["n_alive"] == 1
    assert (row["median_size"], row["max_size"], row["median_life"]) == (3.0, 9.0, 1.0)
    empty = clusters.statistics(lives.iloc[:0], t_end=100.0, transit=2.0)
    assert empty["n_lives"] == 0 and math.isnan(empty["median_life"])


def test_only_lives_born_within_the_window_of_the_defect_count():
    near = clusters.NEAR
    lives = _lives([(40 - near - 2, 40 - near - 1, 2, 0, 1), (40 - near - 1, 40 - near, 2, 0, 1),
                    (42 + near, 43 + near, 2, 0, 1), (43 + near, 44 + near, 2, 0, 1)])
    kept = clusters.near_lives(lives, 40, 42)
    assert kept["birth_first"].tolist() == [40 - near - 1, 42 + near]


def test_the_histograms_of_a_sweep_sum_to_its_lives(tmp_path):
    # 3.0 -> 2.2 makes the most lives (some 30, of 2 to 5 beads) through the study's sweep
    table = clusters.run(grid=[{"kind": "interface", "n_in": 3.0, "n_out": 2.2, **SHORT}],
                         workers=1, cache_dir=tmp_path)
    assert list(table.columns[:len(clusters.COLUMNS)]) == list(clusters.COLUMNS)
    row = table.iloc[0]
    assert row["status"] == "success" and row["n_lives"] >= 10
    assert sum(row[c] for c in clusters.SIZE_COLUMNS) == row["n_lives"]
    assert sum(row[c] for c in clusters.LIFE_COLUMNS) == row["n_lives"]
    assert row["energy_error"] < 1e-6


def test_a_decreasing_exponent_makes_a_quasi_particle_heavier_than_one_bead():
    # docs/model.md §7.3: 3.0 -> 2.5 moves the transmitted energy as a block of beads, which
    # the uniform chain (the solitary wave passing bead 30) does not make
    down = clusters.run_point(kind="interface", n_in=3.0, n_out=2.5, **SHORT)
    uniform = clusters.run_point(kind="interface", n_in=3.0, n_out=3.0, **SHORT)
    assert down["n_lives"] >= 1 and down["max_size"] >= 2
    assert sum(down[c] for c in clusters.SIZE_COLUMNS) == down["n_lives"]
    assert uniform["status"] == "success" and uniform["n_lives"] == 0


def test_an_impurity_scene_is_the_run_of_the_impurity_study():
    # the same run: its heaviest life near the impurity is the impurity study's cluster
    row = clusters.run_point(kind="impurity", n_in=4.0, n_out=2.5, s=1)
    reference = impurity.run_point(n=4.0, n_imp=2.5, s=1)
    assert row["n_lives"] >= 1
    assert row["max_size"] == pytest.approx(reference["m_cluster"])
    assert np.isclose(row["step"], -1.5) and row["s"] == 1


def test_run_point_refuses_what_is_no_scene():
    with pytest.raises(ValueError, match="kind must be one of"):
        clusters.run_point(kind="dimer", n_in=3.0, n_out=2.5)
    with pytest.raises(ValueError, match="an interface has none"):
        clusters.run_point(kind="interface", n_in=3.0, n_out=2.5, s=1)
    with pytest.raises(ValueError, match="positive integer"):
        clusters.run_point(kind="impurity", n_in=4.0, n_out=2.5)
    with pytest.raises(ValueError, match="must be > 2"):
        clusters.run_point(kind="interface", n_in=3.0, n_out=2.0)
