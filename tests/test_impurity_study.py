"""The impurity study against the two-body picture of docs/model.md §7.4."""

import math

import numpy as np
import pytest

from quasiparticle.waves import reflection_ratio
from studies import impurity


@pytest.fixture(scope="module")
def rows():
    points = [{"n": 4.0, "n_imp": 2.5, "s": 2}, {"n": 4.0, "n_imp": 4.0, "s": 1},
              {"n": 4.0, "n_imp": 3.75, "s": 1}]
    return impurity.run(points, workers=1)


def test_soft_impurity_beads_reflect_as_one_body_of_s_plus_one_masses(rows):
    soft = rows.iloc[0]
    assert soft["status"] == "success" and soft["energy_error"] < 1e-6
    assert soft["two_body"] == pytest.approx(0.5)
    assert soft["v_ratio"] == pytest.approx(soft["two_body"], rel=0.03)
    assert soft["m_eff"] == pytest.approx(3.0, rel=0.03)
    assert soft["m_cluster"] == pytest.approx(3.0)      # the three impurity beads, detected
    assert soft["v_out"] < 0 < soft["v_in"] and soft["dn"] == pytest.approx(-1.5)


def test_a_stiff_impurity_moves_as_one_a_slight_one_does_not(rows):
    stiff, slight = rows.iloc[0], rows.iloc[2]
    # dn = -1.5: the three beads' velocities indistinguishable; dn = -0.25: plainly apart
    assert stiff["asynchrony"] < impurity.SYNCHRONISED
    assert slight["asynchrony"] > impurity.ASYMMETRIC


def test_no_impurity_no_reflection(rows):
    same = rows.iloc[1]
    assert same["v_ratio"] == 0.0 and math.isnan(same["m_eff"])


@pytest.mark.parametrize("params, match", [({"n": 4.0, "n_imp": 1.9, "s": 1}, "n_imp must be"),
                                            ({"n": 4.0, "n_imp": 3.0, "s": 0}, "s must be"),
                                            ({"n": 4.0, "n_imp": 3.0, "s": 1, "at": 5}, "room")])
def test_bad_impurity_points_say_what_to_do(params, match):
    with pytest.raises(ValueError, match=match):
        impurity.run_point(**params)


def test_the_grid_keeps_exponents_above_two():
    grid = impurity.default_grid()
    assert {p["s"] for p in grid} == {1, 2, 3}
    for points in (grid, impurity.default_grid(quick=True)):
        assert all(p["n_imp"] > impurity.N_IMP_MIN for p in points)
        # both signs of dn reflect (C6.5): both are measured, with the uniform chain between
        assert {np.sign(round(p["n_imp"] - p["n"], 6)) for p in points} == {-1, 0, 1}


def test_amplitude_runs_the_impurity_at_each_striker_speed():
    from studies import amplitude

    rows = amplitude.run([{"kind": "impurity", "v0": 0.01}, {"kind": "impurity", "v0": 1.0}],
                         workers=1)
    assert list(rows["v0"]) == [0.01, 1.0] and (rows["status"] == "success").all()
    # a soft impurity reflects as one two-bead body at any amplitude
    assert np.allclose(rows["v_ratio"], rows["two_body"], rtol=0.03)
    with pytest.raises(ValueError, match="kind must be one of"):
        amplitude.run_point(kind="granite", v0=0.1)
    with pytest.raises(ValueError, match="velocity must be > 0"):
        impurity.run_point(n=4.0, n_imp=2.5, s=1, v0=-1.0)


def test_a_passage_run_reflects_a_soft_impurity_as_a_two_bead_body():
    at, n_beads = 20, 60
    run = impurity.passage_run(n=4.0, n_imp=2.5, s=1, at=at, n_beads=n_beads)
    assert run.status.value == "success" and abs(run.energy_error_max) < 1e-6
    assert np.argmax(run.final_state.v) >= n_beads - impurity.PASSAGE_MARGIN - 1
    r = reflection_ratio(run, at - impurity.PROBE_BACK)
    assert r["v_out"] < 0 < r["v_in"]
    assert abs(r["ratio"]) == pytest.approx(1 / 3, rel=0.03)   # s / (s + 2), s = 1
    with pytest.raises(ValueError, match="room"):
        impurity.passage_run(n=4.0, n_imp=2.5, s=1, at=55, n_beads=n_beads)
