"""studies.lammps_check: LAMMPS and this toolkit on the same steel chain."""

import pandas as pd
import pytest

from studies import lammps_check

N = 80


def test_without_lammps_its_rows_are_skipped_with_the_install_command(monkeypatch):
    def missing():
        raise ImportError("No module named 'lammps'")

    monkeypatch.setattr(lammps_check, "_open_lammps", missing)
    row = lammps_check.run_point(engine="lammps", method="verlet", n_beads=N)
    assert row["status"] == "skipped"
    assert lammps_check.INSTALL in row["message"]
    assert "skipped" in lammps_check.summarize(pd.DataFrame([row]))


def test_the_windowed_scheme_matches_the_tight_reference():
    fast = lammps_check.run_point(engine="toolkit", method="blanes_moan", n_beads=N)
    ref = lammps_check.run_point(engine="toolkit", method="DOP853", n_beads=N)
    assert fast["status"] == ref["status"] == "success"
    assert fast["v_ratio"] == pytest.approx(ref["v_ratio"], rel=1e-5)
    assert fast["speed"] == pytest.approx(ref["speed"], rel=1e-5)
    # the steel Hertz wave: 0.68 of the striker speed, some 456 m/s (qp wave)
    assert ref["v_ratio"] == pytest.approx(0.6816, abs=5e-4)


@pytest.mark.skipif(not lammps_check.lammps_available()[0],
                    reason=lammps_check.lammps_available()[1] or "LAMMPS available")
def test_lammps_and_the_toolkit_agree_with_the_same_scheme_and_step():
    theirs = lammps_check.run_point(engine="lammps", method="verlet", n_beads=N)
    ours = lammps_check.run_point(engine="toolkit", method="verlet", n_beads=N)
    assert theirs["status"] == ours["status"] == "success"
    # the same Hertz law, masses, step and scheme: the same wave to rounding
    assert theirs["v_ratio"] == pytest.approx(ours["v_ratio"], rel=1e-6)
    assert theirs["speed"] == pytest.approx(ours["speed"], rel=1e-6)


@pytest.mark.parametrize("params, match", [
    ({"engine": "lammps", "method": "DOP853"}, "engine, method"),
    ({"engine": "toolkit", "method": "verlet", "n_beads": 30}, "n_beads must be at least"),
])
def test_bad_parameters_are_refused(params, match):
    with pytest.raises(ValueError, match=match):
        lammps_check.run_point(**params)
