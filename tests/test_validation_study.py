"""The validation study: the energy drift it samples, the convergence orders it reuses and the
seed spread of γ it reads from the disorder table."""

import numpy as np
import pandas as pd
import pytest

from studies import convergence, validation

#: A short struck chain: every run below takes well under a second.
N_BEADS = 60


def _drift(row) -> np.ndarray:
    return np.array([row[c] for c in validation.DRIFT_COLUMNS], dtype=float)


@pytest.fixture(scope="module")
def rows():
    return {m: validation.run_point(method=m, n_beads=N_BEADS)
            for m in ("blanes_moan", "pefrl", "verlet", "RK45")}


def test_a_row_has_the_study_columns_and_its_setting(rows):
    for method, row in rows.items():
        assert tuple(row) == validation.COLUMNS, method
    assert rows["RK45"]["rtol"] == validation.RTOL and np.isnan(rows["RK45"]["dt"])
    assert rows["pefrl"]["dt"] == pytest.approx(rows["pefrl"]["transit"] / validation.PER_BEAD)
    assert rows["pefrl"]["t_end"] == pytest.approx((N_BEADS - validation.END_MARGIN)
                                                   * rows["pefrl"]["transit"])


def test_a_symplectic_schemes_drift_stays_bounded_while_an_adaptive_ones_grows(rows):
    # a symplectic scheme conserves a modified energy: its error, small, shows no secular
    # growth over the run, while an adaptive scheme's errors add up
    quarter = len(validation.FRACTIONS) // 4
    for method in ("blanes_moan", "pefrl"):
        drift = _drift(rows[method])
        assert drift.max() < 1e-5, method
        assert drift[-quarter:].max() < 1.5 * drift[:quarter].max(), method
    adaptive = _drift(rows["RK45"])
    assert adaptive[-quarter:].max() > 2 * adaptive[:quarter].max()


def test_every_drift_of_a_successful_row_is_finite_and_a_fixed_steps_within_its_worst(rows):
    for method, row in rows.items():
        assert row["status"] == "success", method
        drift = _drift(row)
        assert np.all(np.isfinite(drift)) and np.all(drift >= 0), method
    # a fixed-step scheme lands a step on every sampled time, and the engine's largest error
    # is over every step end: no sample can exceed it (beyond rounding)
    for method in ("blanes_moan", "pefrl", "verlet"):
        row = rows[method]
        assert _drift(row).max() <= row["energy_error"] * (1 + 1e-6) + 1e-12, method


def test_the_convergence_part_reports_velocity_verlets_second_order_on_the_smooth_case():
    orders = validation.convergence_orders(quick=True)
    verlet = orders[(orders["case"] == "smooth") & (orders["method"] == "verlet")]
    assert len(verlet) == len(convergence.QUICK_STEPS["smooth"])
    low, high = convergence.EXPECTED["smooth"](2)
    assert (verlet["nominal"] == 2).all() and verlet["within"].all()
    assert low < verlet["observed"].iloc[0] < high
    # the fitted power law has the observed order as its slope, and dt is T / k
    slope = np.polyfit(np.log(verlet["k"]), np.log(verlet["fitted"]), 1)[0]
    assert -slope == pytest.approx(verlet["observed"].iloc[0])
    t_end = convergence.build_case("smooth").t_end
    np.testing.assert_allclose(verlet["dt"] * verlet["k"], t_end)


def test_the_seed_spread_counts_only_trusted_points_with_two_seeds():
    disorder = pd.DataFrame([
        {"n_mean": 2.5, "eps": 0.04, "seed": 1, "gamma": 0.009, "fit_ok": True, "status": "success"},
        {"n_mean": 2.5, "eps": 0.04, "seed": 2, "gamma": 0.011, "fit_ok": True, "status": "success"},
        {"n_mean": 2.5, "eps": 0.04, "seed": 3, "gamma": 0.5, "fit_ok": False, "status": "success"},
        {"n_mean": 3.0, "eps": 0.04, "seed": 1, "gamma": 0.002, "fit_ok": True, "status": "success"},
        {"n_mean": 3.0, "eps": 0.04, "seed": 2, "gamma": np.nan, "fit_ok": None,
         "status": "exception"},
    ])
    spread = validation.seed_spread(disorder)
    assert tuple(spread.columns) == validation.SPREAD_COLUMNS
    assert list(spread["seed"]) == [1, 2] and (spread["n_mean"] == 2.5).all()
    np.testing.assert_allclose(spread["ratio"], [0.9, 1.1])
    np.testing.assert_allclose(spread["cv"], np.std([0.009, 0.011], ddof=1) / 0.01)


def test_an_unknown_method_or_a_setting_of_the_other_kind_is_refused():
    with pytest.raises(ValueError, match="method must be one of"):
        validation.run_point(method="euler", n_beads=N_BEADS)
    with pytest.raises(ValueError, match="takes per_bead"):
        validation.run_point(method="verlet", n_beads=N_BEADS, rtol=1e-8)
