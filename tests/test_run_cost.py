"""The cost breakdown and the scaling benchmark report consistent numbers (no speed asserted)."""

import math

import numpy as np
import pytest

import sim
from qp_cli.cli import main as qp_main
from studies import run_cost, window_cost


@pytest.fixture(scope="module")
def hertz():
    return run_cost.breakdown("hertz", 100, repeat=1)


def test_the_breakdown_counts_the_work_of_the_run(hertz):
    r = hertz
    assert r["steps"] > 0 and 0 <= r["refined"] <= r["steps"]
    assert r["fev"] >= 6 * r["steps"]   # Blanes-Moan: six force evaluations a step
    # at least the plain steps' contacts, at most every evaluation over the whole window (the
    # retaken parts are no wider than the window)
    plain = 6 * r["steps"] * (r["window_mean"] - 1)
    assert plain < r["contact_evaluations"] <= r["fev"] * r["window_mean"]
    assert 0 < r["refined_bead_steps"] <= r["refined"] * 4 * r["window_widest"]
    assert 2 <= r["window_median"] <= r["window_p90"] <= r["window_widest"] <= 100
    # a Hertz chain never takes the generic power
    assert r["power_time"] == 0 and r["power_share"] == 0
    assert r["floor_ns_per_step"] > 0 and r["ratio_to_floor"] == pytest.approx(
        r["step_ns"] / r["floor_ns_per_step"])
    assert "no generic power" in run_cost.format_breakdown(r)


def test_a_disordered_chain_spends_part_of_its_time_in_the_power():
    r = run_cost.breakdown("disorder", 80, repeat=1)
    # a part of the kernel's time: the power is what a Hertz chain's bare step saves
    assert 0 < r["power_time"] < r["kernel_time"]
    assert r["power_share"] == pytest.approx(r["power_time"] / r["wall_time"])
    assert "generic power" in run_cost.format_breakdown(r)


def test_the_front_is_the_furthest_moving_bead():
    state = sim.State(np.zeros(5), np.array([0.0, 1.0, 0.5, 1e-5, 0.0]))
    assert run_cost.front(state, 1.0) == 2


def test_the_scaling_skips_what_the_budget_cannot_pay():
    rows = window_cost.measure((100, 200, 400), repeat=1, scene="interface", budget=1e-9)
    # the first length is always timed; the next is forecast from it and skipped
    assert rows[0]["status"] == "success" and rows[0]["crossed"] >= 85
    assert all(r["status"].startswith("skipped: forecast") for r in rows[1:])
    assert all(math.isnan(r["ratio"]) for r in rows[1:])
    assert "skipped" in window_cost.format_rows("interface", rows, 1)


def test_qp_bench_cost_prints_both_reports(capsys):
    assert qp_main(["bench", "--cost", "--scenes", "hertz", "--lengths", "100", "200", "--repeat", "1",
                       "--beads", "100"]) == 0
    out = capsys.readouterr().out
    assert "against its floor" in out and "cost per traversed bead, N = 200 over N = 100" in out
