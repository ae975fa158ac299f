"""The mass references (studies.mass) against what is known of them."""

import math

import numpy as np
import pandas as pd
import pytest

import sim
from studies import mass


def test_light_to_heavy_reflects_heavy_to_light_transmits_a_train():
    up = mass.run_point(kind="interface", mass_ratio=8.0, n_beads=100)
    down = mass.run_point(kind="interface", mass_ratio=1 / 8, n_beads=100)
    assert up["status"] == down["status"] == "success"
    # a bead hitting one 8 times heavier keeps ((8 - 1) / 9)**2 = 0.60 of its energy; a wave
    # spreads the collision over several beads, so it reflects less, but a large share
    assert 0.3 < up["E_refl_frac"] < 0.61
    assert up["E_refl_frac"] + up["E_trans_frac"] == pytest.approx(1.0, abs=0.05)
    # heavy -> light: nothing comes back, and the light side carries several pulses
    assert down["E_refl_frac"] < 1e-3
    assert down["n_trans"] >= 2
    assert down["E_trans_frac"] == pytest.approx(1.0, abs=0.05)


def test_a_uniform_taper_is_the_monodisperse_chain_and_a_shrinking_one_trades_force_for_speed():
    flat = mass.run_point(kind="tapered", q=0.0, n_beads=30)
    shrinking = mass.run_point(kind="tapered", q=0.03, n_beads=30)
    # q = 0: a steady solitary wave, the same peak at both probes
    assert flat["v_ratio"] == pytest.approx(1.0, abs=0.02)
    assert flat["force_ratio"] == pytest.approx(1.0, abs=0.03)
    assert shrinking["v_ratio"] > 1.2 and shrinking["force_ratio"] < 0.95


def test_colliding_solitary_waves_pass_through_each_other_almost_unchanged():
    row = mass.run_point(kind="colliding", n_beads=70)
    assert row["status"] == "success"
    assert row["v_ratio"] == pytest.approx(1.0, abs=0.02)
    assert 0.97 < row["E_primary_frac"] <= 1.0


def test_an_equal_mass_dimer_does_not_attenuate_and_a_mismatched_one_does():
    uniform = mass.run_point(kind="mass_dimer", eps=1.0, n_beads=100)
    mismatched = mass.run_point(kind="mass_dimer", eps=0.45, n_beads=100)
    assert abs(uniform["gamma"]) < 1e-3
    assert mismatched["gamma"] > 10 * max(abs(uniform["gamma"]), 1e-5)


def test_fit_power_recovers_a_known_exponent():
    rows = [{"kind": "mass_disorder", "status": "success", "sigma": s, "seed": k,
             "gamma": 0.1 * s**2 * (1 + 0.01 * (k - 1))} for s in (0.05, 0.1, 0.2) for k in range(3)]
    fit = mass.fit_power(pd.DataFrame(rows))
    assert fit["k"] == pytest.approx(2.0, abs=0.01)
    assert fit["c"] == pytest.approx(0.1, rel=0.05)
    with pytest.raises(ValueError, match="at least 3"):
        mass.fit_power(pd.DataFrame(rows[:3]))


def test_resonances_read_narrow_tail_minima_and_maxima_with_their_intervals():
    # a tail of known narrow minima (0.155, 0.3428) and a broad maximum (0.24), sampled finely
    # near the minima as the search leaves it
    eps = np.unique(np.r_[np.arange(0.1, 0.45, 0.025), np.arange(0.149, 0.1611, 0.002),
                          np.arange(0.3368, 0.3489, 0.002)])
    tail = 0.1 * np.exp(-(((eps - 0.24) / 0.08) ** 2)) * (np.abs(eps - 0.155) + 1e-4) \
        * (np.abs(eps - 0.3428) + 1e-4)
    let_through = 1 - 0.3 * np.exp(-(((eps - 0.24) / 0.08) ** 2))   # least between them
    table = pd.DataFrame({"kind": "mass_dimer", "status": "success", "eps": eps, "tail": tail,
                          "tail_log_err": 0.01, "gamma": 0.0, "v_ratio": let_through})
    found = mass.resonances(table)
    anti = found["anti_resonances"]
    assert len(anti) == 2
    assert all(a["eps_low"] < c < a["eps_high"] for a, c in zip(anti, (0.3428, 0.155), strict=True))
    assert all(a["resolved"] for a in anti) and anti[0]["eps"] > anti[1]["eps"]
    peak = found["resonances"][0]   # the strongest, between the two; coarse points only there
    assert 0.155 < peak["eps_low"] < peak["eps"] < peak["eps_high"] < 0.3428
    assert not peak["resolved"]


def test_a_mass_dimer_at_its_anti_resonance_leaves_no_tail_and_at_a_resonance_lets_least_through():
    quiet = mass.run_point(kind="mass_dimer", eps=0.3428, n_beads=150)
    off = mass.run_point(kind="mass_dimer", eps=0.30, n_beads=150)
    assert quiet["tail"] < 1e-6 < 1e-3 < off["tail"]
    # the uniform chain lets the whole peak through; the strongest resonance about 57% of it
    uniform = mass.run_point(kind="mass_dimer", eps=1.0, n_beads=100)
    resonant = mass.run_point(kind="mass_dimer", eps=0.575, n_beads=100)
    assert uniform["v_ratio"] == pytest.approx(1.0, abs=1e-3)
    assert 0.5 < resonant["v_ratio"] < 0.65 and quiet["v_ratio"] > 0.99


@pytest.mark.parametrize("params, match", [
    ({"kind": "sphere"}, "kind must be one of"),
    ({"kind": "mass_dimer", "eps": 1.5}, "eps must lie in"),
    ({"kind": "mass_disorder", "sigma": 1.0}, "sigma must lie in"),
    ({"kind": "interface", "mass_ratio": -2.0}, "mass_ratio must be"),
    ({"kind": "tapered", "q": 1.0}, "q must lie in"),
    ({"kind": "colliding", "n": 2.0}, "n must be > 2"),
])
def test_bad_parameters_are_refused_with_the_fix(params, match):
    with pytest.raises(ValueError, match=match):
        mass.run_point(**params)


def test_every_column_is_present_and_unused_parameters_are_nan():
    row = mass.run_point(kind="colliding", n_beads=70)
    assert list(row) == list(mass.COLUMNS)
    assert math.isnan(row["eps"]) and math.isnan(row["gamma"])


def test_the_reference_runs_conserve_energy_and_show_the_mass_effects():
    v0 = sim.DISSERTATION_SI.striker_velocity
    up, t_at = mass.mass_interface_run(8.0, at=30, n_beads=60)
    assert up.t_end == pytest.approx(mass.INTERFACE_DURATION["light_to_heavy"] * t_at, rel=1e-12)
    assert 0 < t_at and abs(up.energy_error_max) < 1e-6
    # light -> heavy: a strong pulse comes back on the struck side
    assert up.velocities(up.t_end)[:30].min() < -0.3 * v0
    # light beads inside heavy ones: thrown faster than the striker, the heavy walls never are
    container = mass.container_run(inside=(20, 40), mass_ratio=1 / 8, n_beads=60)
    v = np.abs(container.velocities(np.linspace(0.0, container.t_end, 200)))
    assert abs(container.energy_error_max) < 1e-6
    assert v[20:40].max() > 1.2 * v0 and v[40:].max() < v0 * (1 + 1e-9)
    # equal strikers at both ends: the motion stays mirrored (v_i = -v_(N-1-i)), and after
    # the collision each wave has passed into the other half
    colliding = mass.colliding_run(n_beads=60)
    v = colliding.velocities(colliding.t_end)
    assert abs(colliding.energy_error_max) < 1e-6
    assert np.abs(v + v[::-1]).max() < 1e-6 * v0 and v[:30].min() < -0.5 * v0
    with pytest.raises(ValueError, match="inside must be"):
        mass.container_run(inside=(40, 20), mass_ratio=0.5, n_beads=60)
