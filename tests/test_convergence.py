"""Observed orders of the fixed-step schemes against what each case must show."""

import numpy as np
import pytest

import sim
from studies import convergence as cv


def test_every_scheme_shows_its_expected_order():
    table = cv.run(quick=True)
    assert len(table) == len(cv.CASES) * len(sim.FIXED_STEP_METHODS)
    assert table["within"].all(), cv.format_table(table)
    smooth = table[table["case"] == "smooth"]
    assert np.allclose(smooth["observed"], smooth["nominal"], atol=0.25)
    assert "OUTSIDE" not in cv.format_table(table)


def test_unknown_case_or_method_is_refused():
    with pytest.raises(ValueError, match="case must be one of"):
        cv.build_case("granite")
    with pytest.raises(ValueError, match="method must be one of"):
        cv.run_point(case="smooth", method="DOP853")
