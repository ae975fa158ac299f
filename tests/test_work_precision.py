"""The work-precision study on tiny chains: rows, measurement protocol, table and chart.

Wall times are never compared: they vary from run to run on a shared machine.
"""

import concurrent.futures
import dataclasses
import math
import re

import numpy as np
import pandas as pd
import pytest

import sim
from qp_cli.cli import main as qp_main
from studies import work_precision as wp

N = 40  # a tiny Hertz chain: reference, baseline and a point take a fraction of a second


def test_run_point_returns_a_sane_row():
    row = wp.run_point(scene="hertz", n_beads=N, method="DOP853", rtol=1e-10)
    assert set(row) == set(wp.COLUMNS)
    assert (row["scene"], row["N"], row["method"], row["rtol"]) == ("hertz", N, "DOP853", 1e-10)
    assert row["dt"] is None and row["per_bead"] is None and not row["baseline"]
    assert row["status"] == "success"
    assert row["wall_time"] > 0 and row["steps"] > 0 and row["fev"] >= row["steps"]
    assert 0 <= row["energy_error"] < 1e-8
    assert 0 <= row["arrival_error"] < 1e-8
    assert 0 <= row["velocity_error"] < 1e-6
    assert row["speedup"] > 0 and math.isfinite(row["speedup"])


def test_errors_grow_as_the_tolerance_loosens():
    tight = wp.run_point(scene="hertz", n_beads=N, method="DOP853", rtol=1e-10)
    loose = wp.run_point(scene="hertz", n_beads=N, method="DOP853", rtol=1e-5)
    for column in ("energy_error", "arrival_error", "velocity_error"):
        assert loose[column] > 10 * tight[column]
    assert loose["steps"] < tight["steps"]


def test_the_reference_against_itself_has_no_error():
    # the probe reads the same dense output at t_ref that cut the reference run there
    row = wp.run_point(scene="hertz", n_beads=N, **wp.REFERENCE)
    assert row["arrival_error"] < 1e-10   # the floor of the quintic Hermite crossing
    assert row["velocity_error"] < 1e-12


def test_arrival_is_where_the_stop_bead_reaches_the_reference_level():
    ctx = wp.scene_context("hertz", N)
    row = wp.run_point(scene="hertz", n_beads=N, method="pefrl", per_bead=10)
    assert row["dt"] == pytest.approx(ctx.tau / 10, rel=1e-14)
    setup = wp.build_scene("hertz", N)
    run = sim.simulate(setup.chain, setup.state, (1 + wp.MARGIN) * ctx.t_ref, method="pefrl",
                       dt=row["dt"], energy_tol=wp.ENERGY_TOL)
    # the dense output of the same run puts the stop bead at the level at that time (to the
    # difference of the probe's cubic in v and a and the dense output's quintic, on the
    # curved foot of the front, at ten steps per bead) ...
    speed = abs(run.velocities(row["t_arrival"])[setup.stop_bead])
    assert speed == pytest.approx(ctx.level, rel=1e-5)
    assert abs(run.velocities(row["t_arrival"] * (1 - 1e-4))[setup.stop_bead]) < ctx.level
    # ... the level is a fixed fraction of the chain's peak speed at the stop rule's arrival,
    # which the reference's stop bead reaches before it
    assert ctx.level == pytest.approx(wp.ARRIVAL_FRACTION * np.max(np.abs(ctx.v_ref)), rel=1e-15)
    assert 0.9 * ctx.t_ref < ctx.t_arrival < ctx.t_ref
    assert row["arrival_error"] == pytest.approx(
        abs(row["t_arrival"] - ctx.t_arrival) / ctx.t_arrival, rel=1e-12)


def test_the_baseline_row_has_speedup_one():
    row = wp.run_point(scene="hertz", n_beads=N, **wp.BASELINE)
    assert row["baseline"] and row["speedup"] == 1.0 and row["status"] == "success"
    assert row == wp.scene_context("hertz", N).baseline


def test_dt_in_seconds_gives_per_bead():
    ctx = wp.scene_context("hertz", N)
    row = wp.run_point(scene="hertz", n_beads=N, method="verlet", dt=ctx.tau / 20)
    assert row["per_bead"] == pytest.approx(20)
    assert row["rtol"] is None and row["energy_error"] < 1e-2


def test_refined_steps_cost_more_and_err_less_at_the_struck_end():
    # the Hertz striker's first touch and the struck end's fragmentation are the hard
    # crossings: sub-steps there lower the energy error of the same step
    plain = wp.run_point(scene="hertz", n_beads=N, method="blanes_moan", per_bead=10)
    refined = wp.run_point(scene="hertz", n_beads=N, method="blanes_moan", per_bead=10,
                           contact_substeps=4)
    assert (plain["contact_substeps"], refined["contact_substeps"]) == (1, 4)
    assert refined["steps"] == plain["steps"] and refined["fev"] > plain["fev"]
    assert refined["energy_error"] < plain["energy_error"] / 10
    assert "x4 at contacts" in wp.setting(refined) and "at contacts" not in wp.setting(plain)


@pytest.mark.parametrize("point, match", [
    ({"scene": "hertz", "method": "DOP853", "dt": 1e-6}, "takes rtol"),
    ({"scene": "hertz", "method": "verlet", "rtol": 1e-8}, "exactly one of dt"),
    ({"scene": "hertz", "method": "verlet", "dt": 1e-6, "per_bead": 10}, "exactly one of dt"),
    ({"scene": "hertz", "method": "Euler", "rtol": 1e-8}, "method must be one of"),
    ({"scene": "granite", "method": "DOP853", "rtol": 1e-8}, "scene must be one of"),
    ({"scene": "hertz", "method": "DOP853", "rtol": 1e-8, "atol": 1.0}, "unknown grid keys"),
    ({"scene": "hertz", "method": "DOP853", "rtol": 1e-8, "contact_substeps": 4}, "takes rtol"),
    ({"scene": "hertz", "method": "pefrl", "per_bead": 10, "contact_substeps": 0},
     "contact_substeps must be a positive integer"),
])
def test_bad_points_are_rejected(point, match):
    with pytest.raises(ValueError, match=match):
        wp.run(grid=[point], quick=True)


TINY_GRID = [
    {"scene": "hertz", "n_beads": N, "method": "DOP853", "rtol": 1e-8},
    {"scene": "hertz", "n_beads": N, "method": "RK45", "rtol": 1e-6},
    {"scene": "hertz", "n_beads": N, "method": "blanes_moan", "per_bead": 10},
]


def test_run_gives_one_row_per_grid_point():
    table = wp.run(grid=TINY_GRID, quick=True)
    assert isinstance(table, pd.DataFrame)
    assert list(table.columns) == list(wp.COLUMNS)
    assert len(table) == len(TINY_GRID)
    assert list(table["method"]) == [p["method"] for p in TINY_GRID]
    assert (table["speedup"] > 0).all() and (table["status"] == "success").all()
    ref = table.attrs["references"]["hertz"]
    assert ref["method"] == "DOP853" and ref["rtol"] == 1e-12 and ref["energy_error"] < 1e-10
    assert ref["stop_bead"] == N - 10


def test_run_maps_over_an_executor():
    with concurrent.futures.ThreadPoolExecutor(max_workers=1) as pool:
        table = wp.run(grid=TINY_GRID[:2], quick=True, executor=pool, cache_dir="unused")
    assert len(table) == 2 and table["energy_error"].notna().all()


def test_default_grid_covers_every_method_and_the_baseline():
    grid = wp.default_grid(quick=True)
    for scene in wp.SCENES:
        points = [p for p in grid if p["scene"] == scene]
        assert {p["method"] for p in points} == set(sim.METHODS) | {wp.BASELINE["method"]}
        assert sum(p["method"] == wp.BASELINE["method"] for p in points) == 1
        assert {p["n_beads"] for p in points} == {wp.QUICK_N_BEADS[scene]}
        refined = {p["method"] for p in points if p.get("contact_substeps", 1) > 1}
        assert refined == set(sim.FIXED_STEP_METHODS)
    assert len(grid) < len(wp.default_grid())


def test_best_against_baseline_holds_every_error_to_the_baseline():
    rows = pd.DataFrame({
        "method": ["dissertation", "DOP853", "pefrl", "verlet"], "status": ["success"] * 4,
        "energy_error": [1e-8, 5e-9, 2e-8, 1e-9], "arrival_error": [1e-9, 5e-10, 1e-10, 1e-9],
        "velocity_error": [1e-7, 5e-8, 1e-8, 1e-6], "wall_time": [10.0, 2.0, 0.5, 1.0],
        "baseline": [True, False, False, False]})
    # pefrl is fastest but has the worse energy error, verlet the worse velocity error
    assert wp.best_against_baseline(rows)["method"] == "DOP853"
    assert wp.best_against_baseline(rows, ("energy_error",))["method"] == "verlet"
    assert wp.best_against_baseline(rows.iloc[[0, 2, 3]])["method"] == "dissertation"


def test_an_error_the_reference_cannot_resolve_is_not_held():
    ctx = wp.scene_context("hertz", N)
    # on a tiny Hertz chain the looser reference agrees with the tight one far below the
    # baseline's velocity error: it is held, and the energy error always is. The baseline's
    # arrival error (rtol 1e-10) sits at the reference's own floor (4e-11 against 6e-11 on
    # one machine, 4e-10 on another): whether it is held moves with rounding, so it is left
    assert ctx.floor["velocity_error"] < ctx.baseline["velocity_error"] / wp.RESOLVED
    assert {"energy_error", "velocity_error"} <= set(ctx.held)
    chaotic = dataclasses.replace(ctx, floor={"arrival_error": 0.0, "velocity_error": 1.0})
    assert chaotic.held == ("energy_error", "arrival_error")


def test_sampled_crossing_finds_the_level_between_samples():
    # v = sin t crosses 1/2 at pi/6; cubic Hermite between samples 0.1 apart is good to h**4
    t = np.arange(0.0, 1.0, 0.1)
    assert wp.sampled_crossing(t, np.sin(t), np.cos(t), 0.5) == pytest.approx(np.pi / 6, abs=1e-5)
    assert math.isnan(wp.sampled_crossing(t, np.sin(t), np.cos(t), 2.0))


def test_the_baseline_is_the_dissertation_solver_measured_like_the_runs():
    ctx = wp.scene_context("hertz", N)
    base = ctx.baseline
    assert base["method"] == "dissertation" and base["rtol"] == 1e-10
    assert len(ctx.samples) == wp.BASELINE_SAMPLES + 1 and ctx.t_ref in ctx.samples
    # the reference read on the baseline's grid lands where it does on its own steps, to the
    # interpolation between samples; the baseline's own errors are those of rtol 1e-10
    assert abs(ctx.t_arrival_sampled - ctx.t_arrival) / ctx.t_arrival < 1e-5
    assert 0 < base["energy_error"] < 1e-7
    assert 0 <= base["arrival_error"] < 1e-7
    assert 0 < base["velocity_error"] < 1e-5


@pytest.mark.slow   # the whole `qp bench --quick` command, end to end
def test_main_quick_writes_a_chart(tmp_path, capsys):
    out = tmp_path / "figures"
    assert qp_main(["bench", "--quick", "--out", str(out), "--scenes", "hertz", "--beads", str(N),
                    "--methods", "DOP853", "RK45", "pefrl"]) == 0
    printed = capsys.readouterr().out
    # which errors are held moves with rounding (above): the line names them either way
    assert re.search(r"fastest run with energy(, arrival)? and velocity errors no worse than "
                     r"the baseline:", printed)
    assert "(by energy error alone:" in printed
    assert "reference DOP853 rtol 1e-12" in printed
    png = out / "work_precision_hertz.png"
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(data) > 10_000
    table = pd.read_csv(out / "work_precision.csv")
    assert set(table["method"]) == {"dissertation", "DOP853", "RK45", "pefrl"}
    assert np.isfinite(table["velocity_error"]).all()


@pytest.mark.slow   # the whole `qp bench --quick` command, end to end
def test_the_whole_grid_leaves_its_table_for_the_figures(tmp_path, monkeypatch):
    # every scene, a tiny grid each: qp bench writes the table `qp figures` reads
    grid = [dict(p, scene=s) for s in wp.SCENES for p in TINY_GRID[:1]]
    for p in grid:
        p["n_beads"] = wp.QUICK_N_BEADS[p["scene"]] if p["scene"] != "hertz" else N
    monkeypatch.setattr(wp, "default_grid", lambda **kwargs: grid)
    tables = tmp_path / "tables"
    assert qp_main(["bench", "--quick", "--out", str(tmp_path / "out"), "--tables",
                    str(tables)]) == 0
    table = pd.read_parquet(tables / "work_precision_quick.parquet")
    assert set(table["scene"]) == set(wp.SCENES)
