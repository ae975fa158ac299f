"""The claims tables of the dimer, disorder and mass studies, and ``qp claims``.

Synthetic tables with the studies' columns whose answers are known: each verdict must follow
the data, and a table of failed points must answer "not measured" rather than raise.
"""

import importlib

import numpy as np
import pandas as pd
import pytest

from studies import dimer, disorder, mass
from studies.claims import CLAIMS, COLUMNS, VERDICTS, gather
from studies.programme import STUDIES
from studies.tables import write_table


def by_claim(claims):
    assert list(claims.columns) == list(COLUMNS) and claims["verdict"].isin(VERDICTS).all()
    return claims.groupby("claim")["verdict"].agg(list).to_dict()


def law_table(alpha, B, C, *, seeds=3, noise=0.02, gamma_at_max=None):
    """Disorder rows following log gamma = alpha log eps + B n + C, with noise."""
    rng = np.random.default_rng(5)
    rows = []
    for n in (2.4, 3.0, 3.5):
        for eps in (0.002, 0.014, 0.026, 0.04):
            for seed in range(seeds):
                gamma = np.exp(alpha * np.log(eps) + B * n + C + noise * rng.standard_normal())
                if gamma_at_max is not None and n == 2.4 and eps == 0.04:
                    gamma = gamma_at_max * (1 + 0.01 * seed)
                rows.append({"n_mean": n, "eps": eps, "seed": seed, "measure": "decay",
                             "gamma": gamma, "gamma_err": gamma / 100, "fit_ok": True,
                             "fit_note": "", "points": 300, "x_overtake": np.nan,
                             "status": "success"})
    return pd.DataFrame(rows)


def test_the_disorder_law_with_intervals_answers_c7_2_and_c7_3():
    claimed = disorder.CLAIMED_LAW
    table = law_table(claimed["alpha"], claimed["B"], claimed["C"])
    law = disorder.fit_law(table)
    assert law["alpha_low"] < claimed["alpha"] < law["alpha_high"]
    assert law["B_low"] < law["B"] < law["B_high"] and law["points"] == 36
    verdicts = by_claim(disorder.claims(table))
    # alpha, (B, C) jointly, the claimed law's predictions
    assert verdicts["C7.2"] == ["reproduced"] * 3
    # law against law at (2.4, 0.04), and the measured gamma there the range's largest
    assert verdicts["C7.3"] == ["reproduced", "reproduced"]
    rows = disorder.claims(table).query("claim == 'C7.3'")
    assert rows["value"].iloc[0] == pytest.approx(0.0150, rel=0.05)
    assert "disagrees with its own law" in rows["definition"].iloc[1] + rows["note"].iloc[0]
    steeper = by_claim(disorder.claims(law_table(1.5, claimed["B"], claimed["C"])))
    assert steeper["C7.2"][0] == "differs" and steeper["C7.3"][0] == "differs"
    # at alpha 1.5 the largest decay moves away from eps 0.04 when gamma there is the quoted one
    assert by_claim(disorder.claims(law_table(1.5, claimed["B"], claimed["C"],
                                              gamma_at_max=0.02)))["C7.3"][1] == "refuted"


def test_b_and_c_are_judged_jointly_and_the_cut_is_the_dissertations():
    claimed = disorder.CLAIMED_LAW
    table = law_table(claimed["alpha"], claimed["B"], claimed["C"])
    law = disorder.fit_law(table, cut=disorder.LOG_GAMMA_CUT)
    assert law["points"] < 36 and (law["log_gamma"] > disorder.LOG_GAMMA_CUT).all()
    # B and C of such a fit are anticorrelated
    assert law["cov"][1, 2] / np.sqrt(law["cov"][1, 1] * law["cov"][2, 2]) < -0.5
    # a C off by 0.3, inside C's own interval at this noise, is outside the joint region
    shifted = law_table(claimed["alpha"], claimed["B"], claimed["C"] + 0.3, noise=0.05)
    fit = disorder.fit_law(shifted, cut=disorder.LOG_GAMMA_CUT)
    assert fit["C_low"] - 0.3 < claimed["C"] < fit["C_high"] + 0.3
    joint = disorder.claims(shifted).query("claim == 'C7.2'").iloc[1]
    assert joint["verdict"] == "differs" and "n_mean" in joint["note"]
    assert joint["value"] > float(joint["expected"].split("<= ")[1].rstrip(")"))


def test_flagged_fits_and_stronger_disorder_stay_out_of_the_law():
    table = law_table(2.0, -3.5, 10.9)
    cut = table.index[:4]
    table.loc[cut, ["fit_ok", "gamma"]] = [False, 1.0]   # fits cut short, absurd gamma
    table.loc[cut, "fit_note"] = "only 9 positions fitted"
    beyond = pd.DataFrame([{"n_mean": 2.4, "eps": 0.16, "seed": 1, "measure": "decay",
                            "gamma": 0.01, "gamma_err": 1e-4, "fit_ok": True, "fit_note": "",
                            "status": "success"}])
    table = pd.concat([table, beyond], ignore_index=True)
    law = disorder.fit_law(table)
    assert law["points"] == 32 and law["flagged"] == 4
    assert law["alpha"] == pytest.approx(2.0, abs=0.05)
    assert len(disorder.flagged(table)) == 4
    broken = disorder.breakdown(table, law)
    row = broken[~broken["in_law"]].iloc[0]
    assert row["eps"] == 0.16 and not row["holds"] and row["ratio"] < 0.5


def dimer_table(centres, *, n_a=2.5, span=(2.51, 3.0)):
    """Dimer rows of a gamma with narrow dips at ``centres`` (n_b), sampled finely there."""
    n_b = np.unique(np.r_[np.arange(*span, 0.025),
                          *[np.arange(c - 0.006, c + 0.0061, 0.001) for c in centres]])
    gamma = 1e-3 * np.prod([np.minimum(1.0, ((n_b - c) / 0.02) ** 2) for c in centres], axis=0)
    return pd.DataFrame({"n_a": n_a, "n_b": n_b, "dn": n_b - n_a, "gamma": gamma + 1e-8,
                         "gamma_err": 1e-8 + gamma / 1000, "fit_ok": True, "status": "success"})


def test_dimer_minima_come_with_intervals_and_answer_c7_6():
    table = dimer_table((2.635, 2.747))
    found = dimer.minima(table)
    assert len(found) == 2 and found["resolved"].all() and (found["gamma_min"] >= 0).all()
    for (_, m), centre in zip(found.iterrows(), (2.635, 2.747), strict=True):
        assert m["dn_low"] <= centre - 2.5 <= m["dn_high"]
        assert m["dn_high"] - m["dn_low"] <= 2 * dimer.RESOLUTION
    first = "n_b of the first minimum at dn > 0, n_a = 2.5"
    verdicts = dimer.claims(table).set_index("quantity")["verdict"]
    assert verdicts[first] == "reproduced"
    assert dimer.claims(dimer_table((2.70,))).set_index("quantity").loc[first, "verdict"] == "differs"
    # coarse points only: the dip at 2.64 is seen but not resolved, so not judged
    coarse = table[np.isclose((table["n_b"] - 2.51) / 0.025, np.round((table["n_b"] - 2.51) / 0.025))]
    assert dimer.claims(coarse).set_index("quantity").loc[first, "verdict"] == "not measured"


def test_c7_6_judges_the_second_positive_minimum_of_n_a_4():
    second = "n_b of the second minimum at dn > 0, n_a = 4"
    table = dimer_table((4.4, 5.0), n_a=4.0, span=(4.01, 5.2))
    assert dimer.claims(table).set_index("quantity").loc[second, "verdict"] == "reproduced"
    # a third minimum in between: the second is no longer at 5.0, though one still is
    more = dimer.claims(dimer_table((4.4, 4.7, 5.0), n_a=4.0, span=(4.01, 5.2)))
    row = more.set_index("quantity").loc[second]
    assert row["verdict"] == "differs" and row["value"] == pytest.approx(4.7, abs=0.01)
    assert "nearest 5.0 is number 3" in row["note"]
    # the claim is 5.0 to one decimal: a minimum at 5.03 is it, one at 5.08 is not
    near = dimer.claims(dimer_table((4.4, 5.03), n_a=4.0, span=(4.01, 5.2)))
    assert near.set_index("quantity").loc[second, "verdict"] == "reproduced"
    off = dimer.claims(dimer_table((4.4, 5.08), n_a=4.0, span=(4.01, 5.2)))
    assert off.set_index("quantity").loc[second, "verdict"] == "differs"
    # one minimum only: there is no second
    one = dimer.claims(dimer_table((4.4,), n_a=4.0, span=(4.01, 5.2)))
    assert one.set_index("quantity").loc[second, "verdict"] == "refuted"


def test_a_negative_decay_rate_is_never_a_minimum_below_zero():
    table = dimer_table((2.7,))
    table.loc[table["gamma"].idxmin(), "gamma"] = -3e-8
    found = dimer.minima(table)
    assert len(found) == 1 and found["gamma_min"].iloc[0] == 0.0
    assert found["gamma_upper"].iloc[0] > 0


def test_mass_dimer_claims_count_the_quiet_anti_resonances():
    eps = np.unique(np.r_[np.arange(0.05, 0.95, 0.025),
                          *[np.arange(c - 0.006, c + 0.0061, 0.001) for c in (0.09, 0.155, 0.343)]])
    tail = 0.05 * np.prod([np.minimum(1.0, ((eps - c) / 0.01) ** 2) for c in (0.09, 0.155, 0.343)],
                          axis=0) + 1e-9
    # resonances between the dips, and a shallow minimum (0.6) that is no anti-resonance
    tail *= (1 + 2 * np.exp(-(((eps - 0.25) / 0.04) ** 2)) + 2 * np.exp(-(((eps - 0.12) / 0.02) ** 2))
             + 0.5 * np.exp(-(((eps - 0.7) / 0.05) ** 2)) + 0.5 * np.exp(-(((eps - 0.5) / 0.05) ** 2)))
    # the attenuation peaks between the anti-resonances, the strongest near 0.6: the peak
    # velocity let through is least there
    def attenuation(e, between=True):
        return (0.02 * np.exp(-(((e - 0.6) / 0.08) ** 2)) + 3e-3 * np.exp(-(((e - 0.24) / 0.03) ** 2))
                + between * 3e-4 * np.exp(-(((e - 0.12) / 0.01) ** 2)))

    table = pd.DataFrame({"kind": "mass_dimer", "eps": eps, "tail": tail, "tail_log_err": 0.01,
                          "gamma": 0.0, "v_ratio": 1 - 20 * attenuation(eps), "status": "success"})
    found = mass.resonances(table)
    anti = found["anti_resonances"]
    assert len(anti) == 3
    assert all(a["eps_low"] <= c <= a["eps_high"] and a["resolved"]
               for a, c in zip(anti, (0.343, 0.155, 0.09), strict=True))
    assert [round(m["eps"], 1) for m in found["other_minima"]] == [0.6]
    fine = np.linspace(0.2, 0.3, 100001)
    peaks = (0.6, fine[np.argmax(attenuation(fine))])
    strongest = found["resonances"][:2]   # strongest first; the third is the one at 0.12
    assert all(r["eps_low"] <= p <= r["eps_high"] for r, p in zip(strongest, peaks, strict=True))
    row = mass.claims(table).set_index("claim").loc["M.5"]
    assert row["verdict"] == "reproduced" and row["low"] <= 0.343 <= row["high"]
    # without a resonance between the two smallest anti-resonances the claim does not hold
    table["v_ratio"] = 1 - 20 * attenuation(eps, between=False)
    assert mass.claims(table).set_index("claim").loc["M.5", "verdict"] == "differs"


@pytest.mark.parametrize("name", sorted(STUDIES))
def test_every_study_answers_its_claims_even_when_every_point_failed(name):
    module = importlib.import_module(STUDIES[name])
    failed = pd.DataFrame([{**p, "status": "exception", "error": "RuntimeError: boom"}
                           for p in module.default_grid(quick=True)])
    claims = module.claims(failed)
    assert list(claims.columns) == list(COLUMNS) and len(claims) >= 1
    assert set(claims["verdict"]) == {"not measured"}
    assert {CLAIMS[c][0] for c in claims["claim"]} == {name}
    # every claim of the catalogue is answered by the study it names
    assert {c for c, claim in CLAIMS.items() if claim.study == name} <= set(claims["claim"])


def test_qp_claims_gathers_every_claim_and_prefers_the_full_tables(tmp_path):
    quick = pd.DataFrame([{c: None for c in COLUMNS} | {"claim": "C7.6", "study": "dimer",
                                                        "verdict": "differs", "note": ""}])
    full = quick.assign(verdict="reproduced")
    write_table(quick, tmp_path, "dimer_quick_claims", convention="x")
    gathered = gather(tmp_path).set_index("claim")
    assert set(gathered.index) == set(CLAIMS)
    assert gathered.loc["C7.6", "verdict"] == "differs" and "quick" in gathered.loc["C7.6", "note"]
    assert gathered.loc["C7.1", "verdict"] == "not measured"
    write_table(full, tmp_path, "dimer_claims", convention="x")
    assert gather(tmp_path).set_index("claim").loc["C7.6", "verdict"] == "reproduced"
