"""The window-cost benchmark runs and reports consistent numbers (no speed is asserted)."""

import pytest

from qp_cli.cli import main as qp_main
from studies.window_cost import measure


def test_window_cost_rows_are_consistent():
    rows = measure(lengths=(100, 1000), repeat=1)
    assert [r["n_beads"] for r in rows] == [100, 1000]
    assert rows[0]["ratio"] == 1.0
    for r in rows:
        assert r["status"] == "success" and r["us_per_bead"] > 0 and r["ratio"] > 0
        # whole-chain runs: the pulse reaches bead N - 10
        assert r["crossed"] >= r["n_beads"] - 11
    # the window holds the pulse alone: its size does not grow with the chain, and a pulse
    # that crosses ten times as many beads takes about ten times the steps
    assert rows[1]["window_mean"] == pytest.approx(rows[0]["window_mean"], rel=0.2)
    assert rows[1]["steps"] == pytest.approx(990 / 90 * rows[0]["steps"], rel=0.02)
    # the energy error is made at the struck end: it does not grow with the chain (each chain's
    # step is its own pulse's time per bead over 20, which differ by some 10%)
    assert rows[1]["energy_error"] < 2 * rows[0]["energy_error"] < 1e-7


def test_window_cost_prints_its_verdict(capsys):
    assert qp_main(["window", "--lengths", "100", "200", "--repeat", "1"]) == 0
    assert "N = 200 over N = 100" in capsys.readouterr().out


@pytest.mark.parametrize("lengths, repeat, match", [((60,), 1, "above 60 beads"),
                                                    ((), 1, "above 60 beads"),
                                                    ((100,), 0, "positive integer")])
def test_bad_requests_say_what_to_do(lengths, repeat, match):
    with pytest.raises(ValueError, match=match):
        measure(lengths, repeat)
