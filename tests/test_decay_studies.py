"""Energy decay along a chain: the fit, the minima, and the dimer study's physics."""

import numpy as np
import pytest

from quasiparticle.waves import energy_decay
from studies import dimer


def test_energy_decay_recovers_a_known_rate_with_its_error():
    rng = np.random.default_rng(0)
    x = np.linspace(30, 180, 120)
    e = 2.0 * np.exp(-0.01 * x) * np.exp(rng.normal(scale=0.01, size=x.size))
    fit = energy_decay(x, e)
    assert fit["gamma"] == pytest.approx(0.01, abs=3 * fit["gamma_err"])
    assert 0 < fit["gamma_err"] < 1e-3 and fit["E0"] == pytest.approx(2.0, rel=0.05)
    with pytest.raises(ValueError, match="positive"):
        energy_decay(x, -e)


def test_a_uniform_dimer_does_not_decay_and_a_near_uniform_one_does():
    rows = dimer.run([{"n_a": 2.5, "n_b": 2.5}, {"n_a": 2.5, "n_b": 2.55}], workers=1)
    uniform, near = rows.iloc[0], rows.iloc[1]
    assert (rows["status"] == "success").all() and (rows["energy_error"] < 1e-5).all()
    assert abs(uniform["gamma"]) < 1e-6 and uniform["points"] > 100
    assert near["gamma"] > 1e-3 and near["gamma"] > 10 * near["gamma_err"]
    assert near["E_last"] < near["E_first"]


def test_disorder_decays_and_the_law_fit_recovers_known_coefficients():
    from studies import disorder

    rows = disorder.run([{"n_mean": 2.5, "eps": 0.08, "seed": 1, "n_beads": 300}], workers=1)
    row = rows.iloc[0]
    assert row["status"] == "success" and row["gamma"] > 3 * row["gamma_err"] > 0
    assert row["E_last"] < row["E_first"]
    # the law fit on synthetic rows: log gamma = 1.5 log eps - 0.4 n + 0.2, plus noise
    rng = np.random.default_rng(2)
    n, e = np.meshgrid([2.5, 3.0, 3.5], [0.02, 0.04, 0.08, 0.16])
    n, e = n.ravel(), e.ravel()
    gamma = np.exp(1.5 * np.log(e) - 0.4 * n + 0.2 + rng.normal(scale=0.01, size=n.size))
    import pandas as pd

    fit = disorder.fit_law(pd.DataFrame({"n_mean": n, "eps": e, "gamma": gamma,
                                         "status": "success"}))
    for key, value in (("alpha", 1.5), ("B", -0.4), ("C", 0.2)):
        assert fit[key] == pytest.approx(value, abs=4 * fit[f"{key}_err"] + 1e-3)
    with pytest.raises(ValueError, match="fit_law needs"):
        disorder.fit_law(rows)


def test_fit_decay_stops_where_the_trail_overtakes_the_pulse_and_ignores_drop_outs():
    from studies.decay import fit_decay

    rng = np.random.default_rng(3)
    x = np.linspace(30, 900, 300)
    gamma = 0.01
    pulse = np.exp(-gamma * x) * np.exp(0.03 * rng.standard_normal(x.size))
    floor = np.exp(-gamma * 300) * np.exp(0.5 * rng.standard_normal(x.size))
    e = np.where(x < 300, pulse, floor)
    e[::9] *= 0.5   # snapshots whose pulse was cut in two
    fit = fit_decay(x, e)
    assert fit["x_overtake"] == pytest.approx(300, abs=25)
    assert fit["gamma"] == pytest.approx(gamma, rel=0.03)
    assert abs(fit["gamma_late"]) < 2e-3   # the floor beyond does not decay
    clean = fit_decay(x, np.exp(-gamma * x))
    assert np.isnan(clean["x_overtake"]) and clean["gamma"] == pytest.approx(gamma, rel=1e-9)
    assert np.isnan(clean["gamma_late"])


@pytest.mark.parametrize("x, e, match", [([1.0, 2.0], [1.0, 0.5], "at least 3"),
                                         ([1.0, 2.0, 3.0], [1.0, 0.0, 0.5], "> 0"),
                                         ([1.0, 2.0, 3.0], [1.0, 0.5], "matching")])
def test_fit_decay_refuses_what_it_cannot_fit(x, e, match):
    from studies.decay import fit_decay

    with pytest.raises(ValueError, match=match):
        fit_decay(x, e)


def test_a_clean_slow_decay_is_not_split_and_a_fit_cut_short_is_flagged():
    from studies import disorder
    from studies.decay import fit_decay, fit_quality

    # a decay of 6e-7 per bead with snapshot scatter and one drop-out early on: the trail
    # cannot have overtaken a pulse that lost 0.05% of its energy
    rng = np.random.default_rng(4)
    x = np.linspace(31, 975, 300)
    e = np.exp(-6e-7 * x + 1e-4 * rng.standard_normal(x.size))
    e[8] *= 1 - 1.2e-3
    fit = fit_decay(x, e)
    assert np.isnan(fit["x_overtake"]) and fit["points"] > 250
    assert fit_quality(fit["points"], 900.0, np.nan) == (True, "")
    ok, why = fit_quality(9, 27.0, 58.3)
    assert not ok and "only 9 positions" in why and "bead 58" in why
    # the reproducer: a clean chain (eps 0.002) whose fit was cut at bead 58
    row = disorder.run_point(n_mean=3.5, eps=0.002, seed=1)
    assert row["fit_ok"] and np.isnan(row["x_overtake"]) and row["points"] > 200
    assert 0 < row["gamma"] < 5e-6
