"""The exponent-interface study: physics of the reflection, the pivot fit, the table files."""

import dataclasses
import json
import re

import numpy as np
import pandas as pd
import pytest

import sim
from qp_cli.cli import main as qp_main
from studies import interface
from studies.claims import CLAIMS
from studies.tables import read_table, write_table


@pytest.fixture(scope="module")
def rows():
    points = [{"n1": 3.0, "n2": 2.5, "events": True}, {"n1": 3.0, "n2": 3.5, "events": True},
              {"n1": 3.0, "n2": 3.0}]
    return interface.run(points, workers=1).set_index(["n1", "n2"])


def test_a_decreasing_exponent_reflects_and_an_increasing_one_hardly(rows):
    down, up, same = rows.loc[(3.0, 2.5)], rows.loc[(3.0, 3.5)], rows.loc[(3.0, 3.0)]
    assert (rows["status"] == "success").all() and (rows["energy_error"] < 1e-4).all()
    assert down["E_refl_frac"] > 0.3                 # significant reflection (docs/model.md 7.3)
    assert 0 < up["E_refl_frac"] < 0.01              # small, delayed reflection (7.2)
    assert same["E_refl_frac"] < 1e-6                # a uniform chain reflects nothing
    # reflected and transmitted pulses carry (almost) all the incoming energy, never more
    for r in (down, up):
        assert 0.95 < r["E_refl_frac"] + r["E_trans_frac"] <= 1.0 + 1e-3
    assert down["v_refl"] < 0 < down["v_in"] and down["t_refl"] > down["t_in"]
    assert (rows["convention"] == interface.CONVENTION).all()


def test_the_pivot_fit_recovers_a_known_pivot():
    n = np.arange(2.2, 4.01, 0.2)
    n1, n2 = (a.ravel() for a in np.meshgrid(n, n))
    xi = (n1 - 1.7) / (n2 - 1.7)
    table = pd.DataFrame({"n1": n1, "n2": n2, "E_refl_frac": np.tanh(np.log(xi)) ** 2,
                          "status": "success"})
    fit = interface.fit_pivot(table, bootstrap=20)
    assert fit["p"] == pytest.approx(1.7, abs=0.02) and fit["p_err"] < 0.05
    # the percentile interval of scipy.stats.bootstrap, around the fitted p
    assert fit["p_low"] <= fit["p"] <= fit["p_high"] and fit["p_high"] - fit["p_low"] < 0.1
    assert fit["resamples"] == 20 and fit["confidence"] == interface.CONFIDENCE
    with pytest.raises(ValueError, match="at least 10"):
        interface.fit_pivot(table.head(3))


def test_the_claims_of_the_two_interfaces_come_from_their_rows(rows):
    claims = interface.claims(rows.reset_index()).set_index("claim")
    up, down = rows.loc[(3.0, 3.5)], rows.loc[(3.0, 2.5)]
    reflected, secondary = claims.loc["C6.1", "value"]
    assert reflected == pytest.approx(abs(up["v_refl"] / up["v_in"]), rel=1e-12)
    assert secondary == pytest.approx(up["peak_trans_2"], rel=1e-12)
    assert claims.loc["C6.2", "value"] == pytest.approx(down["E_refl_frac"], rel=1e-12)
    assert "not measured" not in set(claims.loc[["C6.1", "C6.2", "C6.9"], "verdict"])
    # 3.0 -> 2.5 splits into a multipulse train inside the chain (C6.2)
    assert claims.loc["C6.2", "verdict"] == "reproduced" and down["n_trans"] >= 2
    # three points: neither the pivot nor the slope along the diagonals
    assert claims.loc["C6.3", "verdict"] == claims.loc["C6.4", "verdict"] == "not measured"


def test_the_train_is_measured_inside_the_chain_before_any_pulse_reaches_its_end(rows):
    down = rows.loc[(3.0, 2.5)]
    # an independent run: when the transmitted front reaches the chain's last beads
    chain, state = sim.DISSERTATION_SI.scene("interface", n1=3.0, n2=2.5, at=50, n_beads=150)
    end = sim.simulate(chain, state, method="DOP853", rtol=1e-9, keep="none",
                       stop=sim.PulseReaches(150 - interface.END_BEADS, fraction=1e-3))
    assert not down["end_reached"] and down["t_trans"] < end.t_end
    # the reflected pulse's moment comes after the train has left: its own moment is needed
    assert down["t_refl"] > end.t_end > down["t_trans"]
    assert not rows["end_reached"].astype(bool).any()


def test_a_decreasing_interface_lets_its_parts_go_at_once_an_increasing_one_holds_them(rows):
    down, up = rows.loc[(3.0, 2.5)], rows.loc[(3.0, 3.5)]
    assert max(down["refl_delay"], down["second_delay"]) <= interface.PROMPT
    # the frozen gaps hold the secondary pulses: released after t4 and t5 of the sequence
    transit = sim.DISSERTATION_SI.transit(3.0)
    assert up["second_delay"] > (up["t_strike"] - up["t_open"]) / transit
    assert up["refl_delay"] > (up["t_reflect"] - up["t_open"]) / transit > 10 * interface.PROMPT
    claims = interface.claims(rows.reset_index()).set_index("claim")
    assert claims.loc["C6.8", "verdict"] == "reproduced"


def test_a_chain_too_short_for_the_train_flags_the_row_and_the_claim_ignores_it():
    at = 50
    row = interface.run_point(n1=3.0, n2=2.5, at=at, n_beads=at + interface.TRAIN_DISTANCE + 2)
    assert row["status"] == "success" and row["end_reached"]
    claims = interface.claims(pd.DataFrame([row])).set_index("claim")
    assert claims.loc["C6.2", "verdict"] == "not measured"


def test_the_increasing_interface_runs_the_dissertations_gap_sequence(rows):
    up = rows.loc[(3.0, 3.5)]
    times = [up[k] for k in ("t_open", "t_settled", "t_collide", "t_part", "t_strike",
                             "t_reflect")]
    assert np.all(np.isfinite(times)) and np.all(np.diff(times) > 0)
    # beads 49 and 50 meet head on, alone, and exchange their velocities (equal masses)
    assert up["v_left_before"] > 0 > up["v_right_before"] and up["isolated"] == 1.0
    assert up["exchange_error"] < 1e-6
    # bead 50 flies freely to bead 51 with the velocity bead 49 had: the striker
    assert up["striker_velocity"] == pytest.approx(up["v_left_before"], rel=1e-6)
    # a decreasing interface has no such sequence: contact 49 does not open again
    assert not np.isfinite(rows.loc[(3.0, 2.5), "t_part"])


@pytest.mark.parametrize("change", [{"exchange_error": 0.1}, {"isolated": 0.0},
                                    {"t_strike": np.nan}, {"striker_velocity": -1e-3},
                                    {"v_right_before": 1e-3}])
def test_the_sequence_claim_flips_when_a_step_fails(rows, change):
    table = rows.reset_index()
    assert interface.claims(table).set_index("claim").loc["C6.9", "verdict"] == "reproduced"
    up = (table["n1"] == 3.0) & (table["n2"] == 3.5)
    for column, value in change.items():
        table.loc[up, column] = value
    assert interface.claims(table).set_index("claim").loc["C6.9", "verdict"] == "refuted"


@pytest.mark.parametrize("params, match", [({"n1": 2.0, "n2": 3.0}, "n1 must be > 2"),
                                            ({"n1": 3.0, "n2": 3.0, "at": 149}, "room")])
def test_bad_interface_points_say_what_to_do(params, match):
    with pytest.raises(ValueError, match=match):
        interface.run_point(**params)


def test_tables_round_trip_with_their_metadata(tmp_path):
    table = pd.DataFrame({"a": [1.0, np.nan], "steps": [[1, 2], [3]]})
    table.attrs["counts"] = {"run": 2}
    paths = write_table(table, tmp_path, "t", convention="SI", parameters={"grid": [1, 2]})
    back, meta = read_table(tmp_path, "t")
    assert back["a"].iloc[0] == 1.0 and np.isnan(back["a"].iloc[1])
    assert json.loads(back["steps"].iloc[0]) == [1, 2]
    assert meta["convention"] == "SI" and meta["rows"] == 2 and meta["attrs"]["counts"]["run"] == 2
    assert pd.read_csv(paths["csv"]).shape == (2, 2)


def test_qp_study_writes_the_table_and_prints_the_summary(tmp_path, monkeypatch, capsys, rows):
    # the command's plumbing, on the points computed above (the sweep itself is tested apart)
    monkeypatch.setattr(interface, "STUDY", dataclasses.replace(
        interface.STUDY, default_grid=lambda quick=False: [{"n1": 3.0, "n2": 2.5},
                                                           {"n1": 3.0, "n2": 3.0}]))
    assert qp_main(["study", "interface", "--quick", "--out", str(tmp_path), "--workers", "1"]) == 0
    out = capsys.readouterr().out
    assert "reflected energy fraction" in out and "2 points (2 run, 0 cached" in out
    assert re.search(r"C6.3 +not measured", out)   # two points: no pivot fit, said so
    claims, _ = read_table(tmp_path, "interface_quick_claims")
    assert set(claims["claim"]) == {c for c, claim in CLAIMS.items() if claim.study == "interface"}
    table, meta = read_table(tmp_path, "interface_quick")
    assert len(table) == 2 and meta["convention"] == interface.CONVENTION
    assert table.set_index(["n1", "n2"]).loc[(3.0, 2.5), "E_refl_frac"] == pytest.approx(
        rows.loc[(3.0, 2.5), "E_refl_frac"], rel=1e-12)
    # started again, it resumes from the cache
    qp_main(["study", "interface", "--quick", "--out", str(tmp_path), "--workers", "1"])
    assert "2 points (0 run, 2 cached" in capsys.readouterr().out


def test_a_heavier_right_side_reflects_and_reads_back_a_heavier_mass():
    from studies import combined

    row = combined.run([{"dn": 0.0, "mass_ratio": 2.0}], workers=1).iloc[0]
    assert row["status"] == "success" and row["E_refl_frac"] > 0.05
    # a pure mass interface: light -> heavy reflects; the mass read back lies between
    assert 1.0 < row["m_eff"] < 2.0 and row["n2"] == row["n1"] == combined.N1


def test_the_balance_is_where_reflection_sets_in():
    from studies import combined

    ratios = 2.0 ** np.arange(-3, 4)
    x = np.log2(ratios)
    # E_refl rises linearly from zero at the lightest ratio, log2(m2/m1) = -3
    rows = [{"dn": 0.2, "mass_ratio": r, "status": "success", "E_refl_frac": 0.004 * (v + 3)}
            for r, v in zip(ratios, x, strict=True)]
    rows += [{"dn": -0.5, "mass_ratio": r, "status": "success", "E_refl_frac": 0.2}
             for r in ratios]
    found = combined.balance(pd.DataFrame(rows)).set_index("dn")
    expected = -3 + combined.ONSET / 0.004   # where the line reaches the onset share
    assert found.loc[0.2, "mass_ratio"] == pytest.approx(2**expected, rel=1e-9)
    assert found.loc[0.2, "m_qp"] == pytest.approx(2**-expected, rel=1e-9)
    assert found.loc[-0.5, "below_grid"] and found.loc[-0.5, "mass_ratio"] == 0.125


def test_the_survival_threshold_is_where_the_reflection_sinks_into_the_background():
    from studies import perturbation

    rows = []
    for sigma, signal, background in ((0.0, 0.5, 0.0), (0.1, 0.45, 0.1), (0.2, 0.35, 0.2),
                                      (0.4, 0.3, 0.4)):
        for seed, wobble in enumerate((-0.01, 0.0, 0.01)):
            rows.append({"dn": -0.5, "sigma": sigma, "seed": seed, "background": False,
                         "E_refl_frac": signal + wobble, "status": "success"})
            if sigma > 0:
                rows.append({"dn": -0.5, "sigma": sigma, "seed": seed, "background": True,
                             "E_refl_frac": background + wobble, "status": "success"})
    found = perturbation.thresholds(pd.DataFrame(rows))
    # stands out at 0.2 (0.35 against 0.2), not at 0.4: between the two
    assert found["sigma_max"].iloc[0] == pytest.approx(0.3) and found["sigma_err"].iloc[0] == \
        pytest.approx(0.1)


def test_noise_perturbs_the_exponents_reproducibly():
    a = interface.run_point(n1=3.0, n2=3.0, noise=0.05, seed=3, method="blanes_moan")
    b = interface.run_point(n1=3.0, n2=3.0, noise=0.05, seed=3, method="blanes_moan")
    assert a["E_refl_frac"] == b["E_refl_frac"] > 0     # noise alone reflects
    with pytest.raises(ValueError, match="noise must be"):
        interface.run_point(n1=3.0, n2=3.0, noise=-0.1)


def test_a_named_interface_scene_runs_to_its_stop_bead_and_its_detectors_find_the_cluster():
    found = interface.scene_run_with_events("interface-down")
    run, scene = found["run"], found["scene"]
    assert run.status == sim.Status.SUCCESS and run.stop_reason == sim.StopReason.PULSE_REACHED
    assert abs(run.energy_error_max) < 1e-8
    # the stop rule fired on its crossing: the stop bead at half the fastest bead's speed
    v = np.abs(run.velocities(run.t_end))
    assert v[scene.stop.bead] == pytest.approx(0.5 * v.max(), rel=1e-6)
    assert set(found["timeline"]["source"]) == {"gaps", "contact_clusters", "collective_clusters"}
    # 3.0 -> 2.5: beads just behind the interface move as one for longer than their contact time
    clusters = found["clusters"]
    collective = clusters[clusters["kind"] == "collective"]
    big = collective.sort_values("max_mass").iloc[-1]
    assert scene.interface - 1 <= big["first"] <= scene.interface + 1 < big["last"]
    end = big["t_death"] if np.isfinite(big["t_death"]) else run.t_end
    assert end - big["t_birth"] >= big["contact_time"] > 0
    assert found["genealogy"].number_of_nodes() == len(clusters)
    with pytest.raises(ValueError, match="name must be one of"):
        interface.scene_run_with_events("hertz")
