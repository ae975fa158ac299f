"""The amplitude study: a uniform chain's wave speed obeys its exact scaling in the striker speed."""

import pandas as pd
import pytest

from studies import amplitude


def test_the_wave_speed_law_has_the_exponent_of_the_exact_scaling():
    # a uniform chain has no length scale of its own: struck at v0, every motion is the one at
    # v0 = 1 scaled, so V grows exactly as v_max^((n-2)/n), which the fit must recover
    rows = pd.DataFrame([amplitude.run_point(kind="wave", v0=v0) for v0 in (0.01, 0.1, 1.0)])
    law = amplitude.fit_speed_law(rows)
    assert law["ok"] and law["points"] == 3
    assert law["k"] == pytest.approx(law["expected"], abs=2e-3)
    assert law["low"] <= law["k"] <= law["high"]
    assert "wave speed ~ v_max^k" in amplitude.summarize(rows)


def test_the_law_is_not_fitted_on_fewer_than_three_speeds():
    rows = pd.DataFrame([amplitude.run_point(kind="wave", v0=v0) for v0 in (0.1, 1.0)])
    law = amplitude.fit_speed_law(rows)
    assert not law["ok"] and "needs 3" in law["note"]
