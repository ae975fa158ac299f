"""The dimer map: a uniform chain does not decay, the grid is the product it claims, and the
minima are read where the points dip."""

import numpy as np
import pandas as pd
import pytest

from studies import dimer, dimer_map


def test_a_uniform_chain_on_the_map_does_not_decay():
    # dn = 0 is a uniform chain of n_a: its solitary wave travels unchanged, so the fitted
    # decay rate must be consistent with zero (within two standard errors, and below the
    # dimer study's "no measurable decay")
    row = dimer_map.run_point(n_a=2.5, dn=0.0)
    assert row["status"] == "success" and row["fit_ok"]
    assert row["n_b"] == row["n_a"] == 2.5 and row["dn"] == 0.0
    assert abs(row["gamma"]) <= 2 * row["gamma_err"]
    assert row["gamma"] + 2 * row["gamma_err"] < dimer.QUIET_GAMMA
    assert row["energy_error"] < 1e-5


@pytest.mark.parametrize("quick", [False, True])
def test_the_grid_is_the_product_of_n_a_and_dn_with_n_b_kept_valid(quick):
    grid = dimer_map.default_grid(quick=quick)
    pairs = [(p["n_a"], p["dn"]) for p in grid]
    assert len(set(pairs)) == len(pairs)   # no point twice
    if quick:
        steps = {a: dimer_map.QUICK_DN + dimer_map.QUICK_EXTRA.get(a, ())
                 for a in dimer_map.QUICK_N_A}
    else:
        steps = dict.fromkeys(dimer_map.N_A, dimer_map.DN)
    expected = {(a, d) for a, ds in steps.items() for d in ds
                if round(a + d, 4) >= dimer_map.MIN_EXPONENT}
    assert set(pairs) == expected
    assert all(round(a + d, 4) >= dimer_map.MIN_EXPONENT for a, d in pairs)
    assert len({a for a, _ in pairs}) >= 3
    assert all(sum(a == v for v, _ in pairs) >= 3 for a in {a for a, _ in pairs})
    if not quick:
        # n_a = 2.5 starts where n_b = 2.05; the stiffer exponents reach dn = -0.5
        assert min(d for a, d in pairs if a == 2.5) == pytest.approx(-0.45)
        assert min(d for a, d in pairs if a == 3.5) == pytest.approx(-0.5)
        assert (2.5, -0.5) not in set(pairs)


def test_a_point_below_the_valid_exponents_is_refused_with_its_reason():
    reason = r"n_b = n_a \+ dn = 2\.5 \+ \(-0\.5\) = 2 lies below 2\.05"
    with pytest.raises(ValueError, match=reason):
        dimer_map.run_point(n_a=2.5, dn=-0.5)
    # through the study's sweep it is recorded as failed with that reason, not measured
    table = dimer_map.run([{"n_a": 2.5, "dn": -0.5}], workers=1)
    assert list(table["status"]) == ["exception"]
    assert "lies below 2.05" in table["error"].iloc[0]
    assert "did not succeed" in dimer_map.summarize(table)


def _synthetic(dips, *, n_a_values=(2.5, 3.0), untrusted=()):
    """A map's table of gamma(dn) = 1e-3 * (1 + 30 dn^2), with a dip to 1e-6 at ``dips[n_a]``
    (none where absent), 1% errors, the uniform chain at dn = 0 (gamma 0) and the points
    ``untrusted`` ((n_a, dn)) with a fit cut short."""
    rows = []
    for n_a in n_a_values:
        for dn in np.round(np.arange(-0.5, 0.5001, 0.05), 4) + 0.0:
            gamma = 0.0 if dn == 0 else 1e-3 * (1 + 30 * dn**2)
            if n_a in dips and np.isclose(dn, dips[n_a]):
                gamma = 1e-6
            rows.append({"n_a": n_a, "n_b": n_a + dn, "dn": dn, "gamma": gamma,
                         "gamma_err": max(0.01 * gamma, 1e-8),
                         "fit_ok": (n_a, float(dn)) not in untrusted, "status": "success",
                         "energy_error": 1e-7})
    return pd.DataFrame(rows)


def test_map_minima_finds_a_known_dip_at_its_dn_with_the_grid_bracket():
    table = _synthetic({2.5: -0.3, 3.0: 0.2})
    found = dimer_map.map_minima(table)
    assert list(found.columns) == list(dimer_map.MINIMA_COLUMNS)
    hits = found[found["found"]]
    assert list(hits["n_a"]) == [2.5, 3.0]
    assert list(hits["dn_min"]) == pytest.approx([-0.3, 0.2])
    assert list(hits["dn_low"]) == pytest.approx([-0.35, 0.15])
    assert list(hits["dn_high"]) == pytest.approx([-0.25, 0.25])
    assert list(hits["step"]) == pytest.approx([0.05, 0.05])
    assert list(hits["n_b_min"]) == pytest.approx([2.2, 3.2])
    assert list(hits["gamma_min"]) == pytest.approx([1e-6, 1e-6])
    # a grid of 0.05 cannot resolve a minimum to the dimer study's resolution, and says so
    assert not hits["resolved"].any() and hits["note"].str.contains("bracket").all()
    assert "minimum at dn = +0.200" in dimer_map.summarize(table)


def test_map_minima_says_where_the_grid_shows_none_and_where_a_fit_is_missing():
    # no dip at n_a = 3.0: a row that says so; the uniform chain's gamma = 0 is no minimum
    table = _synthetic({2.5: 0.2}, untrusted={(2.5, 0.25)})
    found = dimer_map.map_minima(table)
    none = found[found["n_a"] == 3.0]
    assert len(none) == 1 and not none["found"].iloc[0]
    assert np.isnan(none["dn_min"].iloc[0]) and "no local minimum" in none["note"].iloc[0]
    # the fit cut short beside the dip is left out, and the minimum's note names it
    hit = found[found["found"]].iloc[0]
    assert hit["dn_min"] == pytest.approx(0.2) and hit["dn_high"] == pytest.approx(0.3)
    assert "no trusted fit at dn = +0.250" in hit["note"]
