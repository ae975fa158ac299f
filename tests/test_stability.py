"""The stability study on tiny chains: classification, the no-silent-failure guarantee, map.

Wall times are never compared: they vary from run to run on a shared machine.
"""

import concurrent.futures
import doctest
import math

import numpy as np
import pandas as pd
import pytest

import sim
from qp_cli.cli import main as qp_main
from studies import stability as st

N = 10  # ten beads: every cell below takes well under a second

#: cells with a known outcome on ten beads: ok, inaccurate (loose rtol), inaccurate (a blow-up
#: whose state stays finite), failed (non-finite state), and ok for a fixed-step scheme
TINY_GRID = [
    {"case": "hertz", "n_beads": N, "method": "DOP853", "rtol": 1e-8},
    {"case": "hertz", "n_beads": N, "method": "DOP853", "rtol": 1e-2},
    {"case": "n1.5", "n_beads": N, "method": "RK45", "rtol": 1e-4},
    {"case": "hertz", "n_beads": N, "method": "verlet", "dt_over_tc": 3.0},
    {"case": "n5", "n_beads": N, "method": "verlet", "dt_over_tc": 3.0},
    {"case": "precomp", "n_beads": N, "method": "pefrl", "dt_over_tc": 3.0},
    {"case": "mass1000", "n_beads": N, "method": "blanes_moan", "dt_over_tc": 0.03},
]
EXPECTED = ["ok", "inaccurate", "inaccurate", "failed", "failed", "failed", "ok"]


@pytest.fixture(scope="module")
def table():
    return st.run(grid=TINY_GRID)


def test_run_gives_one_classified_row_per_cell(table):
    assert isinstance(table, pd.DataFrame)
    assert list(table.columns) == list(st.COLUMNS)
    assert list(table["outcome"]) == EXPECTED
    assert list(table["method"]) == [p["method"] for p in TINY_GRID]
    assert (table["N"] == N).all() and table["consistent"].all()
    assert set(table.attrs["cases"]) == {"hertz", "n1.5", "n5", "precomp", "mass1000"}
    assert table.attrs["energy_bound"] == st.ENERGY_BOUND
    for info in table.attrs["cases"].values():
        assert info["reference"]["energy_error"] < 1e-9
        assert info["t_end"] == st.T_PER_BEAD * N
    fixed = table[table["method"].isin(list(sim.FIXED_STEP_METHODS))]
    assert np.allclose(fixed["dt"], fixed["dt_over_tc"] * fixed["t_c"], rtol=1e-14)
    assert table.loc[table["method"].isin(list(sim.ADAPTIVE_METHODS)), "dt"].isna().all()


@pytest.mark.parametrize("k", range(len(TINY_GRID)))
def test_every_cell_is_reported_by_its_status(table, k):
    row = table.iloc[k]
    bound = table.attrs["energy_bound"]
    if row["outcome"] == "failed":
        # reported by a failed status naming its remedy, or by an exception with a message
        if row["status"] == st.EXCEPTION:
            assert row["exception"] and row["message"]
        else:
            status = sim.Status(row["status"])
            assert status.failed and status is not sim.Status.INTERRUPTED
            assert row["message"] and status.remedy and status.remedy in row["message"]
    elif row["outcome"] == "inaccurate":
        assert row["status"] == sim.Status.INACCURATE.value
        assert row["energy_error"] > bound
        assert sim.Status.INACCURATE.remedy in row["message"]
    else:
        assert row["outcome"] == "ok"
        assert row["status"] == sim.Status.SUCCESS.value
        assert 0 <= row["energy_error"] <= bound
        assert row["velocity_error"] < 1e-2  # the final state agrees with the reference
        assert row["steps"] > 0 and row["wall_time"] > 0


def test_a_failed_cell_never_comes_from_a_successful_run(table):
    failed = table[table["outcome"] == "failed"]
    assert not failed.empty
    assert not (failed["status"] == sim.Status.SUCCESS.value).any()
    assert set(failed["status"]) <= {sim.Status.NON_FINITE.value, sim.Status.UNSTABLE.value}
    assert failed["velocity_error"].isna().all()  # the run stopped before t_end


def test_a_blow_up_with_a_finite_state_is_a_failure_and_labelled(table):
    row = table.iloc[3]
    assert row["status"] == "unstable" and row["energy_error"] > 1.0
    assert "blew up" in st.format_findings(table)


@pytest.mark.parametrize("status, energy_error, finite, expected", [
    (sim.Status.SUCCESS, 1e-6, True, "ok"),
    ("success", st.ENERGY_BOUND, True, "ok"),
    (sim.Status.SUCCESS, 2 * st.ENERGY_BOUND, True, "inaccurate"),
    (sim.Status.SUCCESS, math.nan, True, "inaccurate"),
    (sim.Status.SUCCESS, math.inf, True, "inaccurate"),
    (sim.Status.SUCCESS, 1e-6, False, "failed"),
    (sim.Status.INACCURATE, 1e-3, True, "inaccurate"),
    (sim.Status.STEP_FAILED, 1e-6, True, "failed"),
    (sim.Status.NON_FINITE, math.nan, True, "failed"),
    (sim.Status.MAX_STEPS, 1e-9, True, "failed"),
    (sim.Status.INTERRUPTED, 1e-9, True, "failed"),
    (st.EXCEPTION, math.nan, True, "failed"),
])
def test_classify(status, energy_error, finite, expected):
    assert st.classify(status, energy_error, finite) == expected


def test_classify_takes_the_bound():
    assert st.classify(sim.Status.SUCCESS, 1e-3, bound=1e-2) == "ok"
    assert st.classify(sim.Status.SUCCESS, 1e-3, bound=1e-4) == "inaccurate"


@pytest.mark.parametrize("status, outcome, message, expected", [
    (sim.Status.SUCCESS, "ok", "success", True),
    (sim.Status.SUCCESS, "inaccurate", "success", False),   # silently inaccurate
    (sim.Status.SUCCESS, "failed", "success", False),       # silently garbage
    (sim.Status.INACCURATE, "inaccurate", f"energy error: {sim.Status.INACCURATE.remedy}", True),
    (sim.Status.INACCURATE, "ok", f"energy error: {sim.Status.INACCURATE.remedy}", False),
    (sim.Status.NON_FINITE, "failed", f"NaN: {sim.Status.NON_FINITE.remedy}", True),
    (sim.Status.NON_FINITE, "failed", "NaN", False),          # no remedy named
    (sim.Status.MAX_STEPS, "failed", "", False),
    (st.EXCEPTION, "failed", "ValueError: bad", True),
    (st.EXCEPTION, "failed", "", False),
])
def test_consistent(status, outcome, message, expected):
    assert st.consistent(status, outcome, message) is expected


def test_the_step_budget_is_a_reported_failure():
    row = st.run_point(case="hertz", n_beads=N, method="DOP853", rtol=1e-8, max_steps=5)
    assert (row["status"], row["outcome"], row["steps"]) == ("max_steps", "failed", 5)
    assert sim.Status.MAX_STEPS.remedy in row["message"] and row["consistent"]


def test_an_exception_is_a_failed_cell(monkeypatch):
    def boom(*args, **kwargs):
        raise ZeroDivisionError("the solver divided by zero")

    monkeypatch.setattr(sim, "simulate", boom)
    row = st.run_point(case="n1.5", n_beads=N, method="Radau", rtol=1e-6)
    assert (row["status"], row["outcome"], row["exception"]) == ("exception", "failed",
                                                                 "ZeroDivisionError")
    assert row["message"] == "ZeroDivisionError: the solver divided by zero"
    assert row["consistent"] and math.isnan(row["energy_error"]) and math.isnan(row["steps"])
    assert "exception: n1.5 Radau rtol 1e-06" in st.format_findings(pd.DataFrame([row]))


def test_a_simulation_error_keeps_its_run(monkeypatch):
    case = st.build_case("n5", N)
    real = sim.simulate
    with pytest.warns(sim.StepSizeWarning):
        failed = real(case.chain, case.state, case.t_end, method="verlet", dt=3 * case.t_c,
                      keep="none", raise_on_failure=False)
    assert failed.status in (sim.Status.NON_FINITE, sim.Status.UNSTABLE)

    def raising(*args, **kwargs):
        raise sim.SimulationError(failed.message, failed)

    monkeypatch.setattr(sim, "simulate", raising)
    row = st.run_point(case="n5", n_beads=N, method="verlet", dt_over_tc=3.0)
    assert (row["status"], row["outcome"], row["exception"]) == (failed.status.value, "failed", "")
    assert row["steps"] == failed.stats.n_steps and row["consistent"]


def test_a_run_reporting_success_with_a_bad_energy_is_caught(monkeypatch):
    # the study's own check: a run claiming success whose energy is off must not pass as ok
    real = sim.simulate

    def lying(*args, **kwargs):
        run = real(*args, **kwargs)
        run.status, run.message = sim.Status.SUCCESS, "success"
        return run

    monkeypatch.setattr(sim, "simulate", lying)
    row = st.run_point(case="hertz", n_beads=N, method="DOP853", rtol=1e-2)
    assert row["status"] == "success" and row["outcome"] == "inaccurate"
    assert not row["consistent"]
    table = pd.DataFrame([row])
    assert len(st.inconsistent(table)) == 1
    assert "status disagrees with the evidence" in st.format_findings(table)


def test_the_energy_check_is_independent_of_the_engine():
    case = st.build_case("precomp", N)
    e0 = st.energy(case.chain, case.state)
    rest = st.energy(case.chain, sim.State(np.zeros(N), np.zeros(N)))
    assert e0 - rest == pytest.approx(0.5 * st.V0**2, rel=1e-12)  # the striker's energy
    run = sim.simulate(case.chain, case.state, case.t_end, rtol=1e-10, keep="none")
    own = abs(st.energy(case.chain, run.final_state) - e0) / (e0 - rest)
    assert own == pytest.approx(abs(run.energy_error), abs=1e-9)
    assert own <= abs(run.energy_error_max) + 1e-9


def test_contact_time_scales():
    # n = 2: half a period of two unit beads on a spring of stiffness n (n - 1) a = 2
    assert st.contact_time(0.5, 1.0, 2.0) == pytest.approx(np.pi * np.sqrt(0.5 / 2.0), rel=1e-12)
    assert st.build_case("hertz", N).t_c == pytest.approx(st.contact_time(0.5, 1.0, 2.5))
    assert st.build_case("mass1/8", N).t_c == pytest.approx(st.contact_time(1 / 16, 1.0, 2.5))
    assert st.build_case("mass1000", N).t_c == st.build_case("hertz", N).t_c
    pre = st.build_case("precomp", N)
    delta = (st.PRECOMPRESSION_FORCE / 2.5) ** (1 / 1.5)
    assert pre.chain.precompression == pytest.approx(np.full(N - 1, delta))
    assert pre.t_c == pytest.approx(np.pi * np.sqrt(0.5 / (3.75 * delta**0.5)), rel=1e-12)
    assert list(st.build_case("mass8", N).chain.masses) == [1.0] * (N // 2 + 1) + [8.0] * (N // 2 - 1)


def test_module_doctests():
    assert doctest.testmod(st).failed == 0


@pytest.mark.parametrize("point, match", [
    ({"case": "hertz", "method": "DOP853", "dt": 0.1}, "takes rtol"),
    ({"case": "hertz", "method": "verlet", "rtol": 1e-8}, "exactly one of dt"),
    ({"case": "hertz", "method": "verlet", "dt": 0.1, "dt_over_tc": 0.1}, "exactly one of dt"),
    ({"case": "hertz", "method": "Euler", "rtol": 1e-8}, "method must be one of"),
    ({"case": "granite", "method": "DOP853", "rtol": 1e-8}, "case must be one of"),
    ({"case": "hertz", "method": "DOP853", "rtol": 1e-8, "atol": 1.0}, "unknown grid keys"),
])
def test_bad_points_are_rejected(point, match):
    with pytest.raises(ValueError, match=match):
        st.run(grid=[point], quick=True)


def test_default_grid_covers_every_method_case_and_setting():
    grid = st.default_grid()
    assert {p["case"] for p in grid} == set(st.CASES)
    assert {p["method"] for p in grid} == set(sim.METHODS)
    assert {p["rtol"] for p in grid if "rtol" in p} == set(st.RTOLS)
    assert {p["dt_over_tc"] for p in grid if "dt_over_tc" in p} == set(st.DT_OVER_TC)
    assert len(grid) == len(st.CASES) * (len(sim.ADAPTIVE_METHODS) * len(st.RTOLS)
                                         + len(sim.FIXED_STEP_METHODS) * len(st.DT_OVER_TC))
    quick = st.default_grid(quick=True)
    assert len(quick) < len(grid) and {p["n_beads"] for p in quick} == {st.QUICK_N_BEADS}
    assert max(st.RTOLS) == 1e-2 and min(st.RTOLS) == 1e-10
    assert min(st.DT_OVER_TC) <= 0.01 and max(st.DT_OVER_TC) >= 3


# warnings.catch_warnings, which each study run uses, is not thread-safe: with threads the
# suite's "warnings are errors" filter could leak into a run, so the warning is off here
@pytest.mark.filterwarnings("ignore::sim.run.AccuracyWarning")
def test_run_maps_over_an_executor(table):
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        again = st.run(grid=TINY_GRID[:3], executor=pool, cache_dir="unused")
    assert list(again["outcome"]) == EXPECTED[:3]
    assert list(again["energy_error"]) == list(table["energy_error"].iloc[:3])


def test_the_text_map_has_methods_by_settings_and_cases(table):
    text = st.format_map(table)
    lines = text.splitlines()
    assert lines[0].split()[:2] == ["method", "setting"]
    assert lines[0].split()[2:] == ["hertz", "n1.5", "n5", "precomp", "mass1000"]
    dop = [line for line in lines if "rtol 1e-02" in line]
    assert len(dop) == 1 and dop[0].split()[:3] == ["DOP853", "rtol", "1e-02"]
    assert dop[0].split()[3] == "inacc" and dop[0].split()[4:] == ["-"] * 4
    assert any(line.split()[-3:] == ["-", "FAIL", "-"] for line in lines)
    assert "ok 2, inacc 2, FAIL 3" in lines[-1]


def test_main_writes_the_map(tmp_path, capsys):
    out = tmp_path / "figures"
    assert qp_main(["stability", "--quick", "--out", str(out), "--cases", "hertz", "n5", "--beads", str(N),
                    "--methods", "DOP853", "verlet"]) == 0
    printed = capsys.readouterr().out
    assert "no silent wrong answers" in printed
    assert "method" in printed and "FAIL" in printed and "ok" in printed
    data = (out / "stability_map.png").read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(data) > 10_000
    saved = pd.read_csv(out / "stability.csv")
    assert len(saved) == 2 * (len(st.QUICK_RTOLS) + len(st.QUICK_DT_OVER_TC))
    assert set(saved["outcome"]) <= set(st.OUTCOMES) and saved["consistent"].all()
    assert set(saved["case"]) == {"hertz", "n5"} and (saved["N"] == N).all()


def test_a_run_whose_state_overflowed_is_a_failed_cell_not_an_error():
    # Blanes-Moan at one contact time on n = 5 overflows to -inf before the blow-up check
    row = st.run_point(case="n5", method="blanes_moan", dt_over_tc=1.0)
    assert row["outcome"] == "failed" and row["consistent"]
    assert row["status"] in ("non_finite", "unstable") and row["energy_error"] == math.inf


def test_the_final_state_of_an_overflowed_run_says_how_the_run_ended():
    case = st.build_case("n5", st.N_BEADS)
    run = st.measure._quiet_simulate(case, "blanes_moan", None, case.t_c, st.ENERGY_BOUND, st.MAX_STEPS)
    assert run.status == sim.Status.NON_FINITE
    with pytest.raises(ValueError, match=f"not finite: the run ended {run.status.value}"):
        _ = run.final_state
