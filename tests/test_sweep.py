"""Sweeps: every point once, cached atomically and by code revision, resumable after a kill,
on any executor; a point that raises, kills its worker or overruns its time is recorded."""

import concurrent.futures
import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from _crashing_points import crash_once, fails_while, sleepy
from _sweep_points import dips, square

from qp_cli.cli import main as qp
from studies import sweep
from studies.search import Extrema, Scan, search
from studies.sweep import CRASHED, EXCEPTION, TIMEOUT, Cache, LocalPool, point_key, run_sweep
from studies.tables import read_table, write_table

POINTS = [{"x": x} for x in range(6)]


def counts(**given):
    """A sweep's counts: those given, every other zero."""
    return dict.fromkeys(("run", "cached", "stale", "failed", "crashed", "timeout"), 0) | given


def test_a_sweep_gives_one_row_per_point_in_order_and_records_failures(tmp_path):
    table = run_sweep("squares", square, POINTS, workers=1, cache_dir=tmp_path)
    assert list(table["x"]) == list(range(6))
    failed = table[table["status"] == EXCEPTION]
    assert list(failed["x"]) == [3] and "ZeroDivisionError" in failed["error"].iloc[0]
    ok = table[table["x"] != 3]
    assert (ok["square"] == ok["x"] ** 2).all()
    assert table.attrs["counts"] == counts(run=6, failed=1)
    again = run_sweep("squares", square, POINTS, workers=1, cache_dir=tmp_path)
    # the failed point is tried again (and fails again); the others come from the cache
    assert again.attrs["counts"] == counts(run=1, cached=5, failed=1)
    pd.testing.assert_frame_equal(again, table)


def test_the_cache_key_covers_the_study_and_every_parameter():
    assert point_key("a", {"x": 1}) != point_key("b", {"x": 1})
    assert point_key("a", {"x": 1}) != point_key("a", {"x": 1, "y": 2})
    assert point_key("a", {"x": 1, "y": 2}) == point_key("a", {"y": 2, "x": 1})
    assert point_key("a", {"x": np.int64(1)}) == point_key("a", {"x": 1})


@pytest.fixture
def source_copy(tmp_path, monkeypatch):
    """A copy of the packages' source that :func:`studies.sweep.code_revision` hashes instead."""
    copies = [shutil.copytree(folder, tmp_path / "src" / folder.name,
                              ignore=shutil.ignore_patterns("__pycache__"))
              for folder in sweep._package_folders()]
    monkeypatch.setattr(sweep, "_package_folders", lambda: [Path(c) for c in copies])
    sweep.code_revision.cache_clear()
    yield tmp_path / "src"
    sweep.code_revision.cache_clear()


def test_a_change_to_any_source_file_makes_every_cached_point_stale(tmp_path, source_copy):
    points = [{"x": x} for x in (0, 1, 2, 4, 5)]
    cache = tmp_path / "cache"
    first = run_sweep("squares", square, points, workers=1, cache_dir=cache)
    assert first.attrs["counts"] == counts(run=5)
    sweep.code_revision.cache_clear()   # a new process, the same code: nothing to measure
    assert run_sweep("squares", square, points, workers=1,
                     cache_dir=cache).attrs["counts"] == counts(cached=5)
    with open(source_copy / "sim" / "materials.py", "a") as f:
        f.write("\n# a changed material\n")
    sweep.code_revision.cache_clear()
    again = run_sweep("squares", square, points, workers=1, cache_dir=cache)
    assert again.attrs["counts"] == counts(run=5, stale=5)
    pd.testing.assert_frame_equal(again, first)
    records = list((cache / "squares").glob("*.json"))
    assert len(records) == 5   # overwritten, not left beside the new ones
    assert {json.loads(p.read_text())["revision"] for p in records} == {sweep.code_revision()}
    assert set(json.loads(records[0].read_text())["versions"]) >= {"numpy", "scipy", "numba"}


def test_a_point_function_outside_the_packages_is_part_of_the_key(tmp_path, monkeypatch):
    """A script's own point function: editing its module makes its cached points stale."""
    import importlib
    import sys

    module = tmp_path / "my_points.py"
    module.write_text("def cube(*, x):\n    return {'x': x, 'cube': x ** 3}\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    mine = importlib.import_module("my_points")
    points = [{"x": x} for x in (1, 2, 3)]
    assert run_sweep("cubes", mine.cube, points, workers=1,
                     cache_dir=tmp_path / "cache").attrs["counts"] == counts(run=3)
    assert run_sweep("cubes", mine.cube, points, workers=1,
                     cache_dir=tmp_path / "cache").attrs["counts"] == counts(cached=3)
    module.write_text("def cube(*, x):\n    return {'x': x, 'cube': x * x * x}\n")
    mine = importlib.reload(mine)
    again = run_sweep("cubes", mine.cube, points, workers=1, cache_dir=tmp_path / "cache")
    assert again.attrs["counts"] == counts(run=3, stale=3)
    assert sweep.point_source(square) is not None   # tests/ lies outside the packages too
    from studies.monodisperse import run_point
    assert sweep.point_source(run_point) is None
    sys.modules.pop("my_points", None)


def test_a_point_that_kills_its_worker_is_recorded_and_retried_by_the_next_sweep(tmp_path):
    points = [{"x": x, "marker": str(tmp_path / "crashed") if x == 2 else None} for x in range(6)]
    with LocalPool(workers=2) as pool:
        table = run_sweep("crash", crash_once, points, executor=pool, cache_dir=tmp_path)
    crashed = table.iloc[2]
    assert crashed["status"] == CRASHED and "SIGSEGV" in crashed["error"]
    ok = table.drop(index=2)
    assert ok["status"].isna().all() and (ok["square"] == ok["x"] ** 2).all()
    assert table.attrs["counts"] == counts(run=6, failed=1, crashed=1)
    again = run_sweep("crash", crash_once, points, workers=2, cache_dir=tmp_path)
    assert again.attrs["counts"] == counts(run=1, cached=5)
    assert list(again["square"]) == [float(x * x) for x in range(6)]


def test_a_point_past_its_time_limit_is_stopped_and_recorded(tmp_path):
    # the sleeper would take 600 s: stopped, the sweep ends far sooner on any machine
    points = [{"x": 0, "delay": 600.0}] + [{"x": x} for x in range(1, 5)]
    started = time.perf_counter()
    with LocalPool(workers=2, timeout=2) as pool:
        table = run_sweep("sleepy", sleepy, points, executor=pool, cache_dir=tmp_path)
    assert time.perf_counter() - started < 300
    assert table["status"].iloc[0] == TIMEOUT and "--timeout" in table["error"].iloc[0]
    assert list(table["square"].iloc[1:]) == [1.0, 4.0, 9.0, 16.0]
    assert table.attrs["counts"] == counts(run=5, failed=1, timeout=1)


def test_a_failed_point_is_retried_unless_the_cache_keeps_failures(tmp_path):
    cause = tmp_path / "cause"
    cause.touch()
    points = [{"x": x, "cause": str(cause)} for x in range(3)]
    cache = tmp_path / "cache"
    failed = run_sweep("fails", fails_while, points, workers=1, cache_dir=cache)
    assert (failed["status"] == EXCEPTION).all()
    cause.unlink()
    kept = run_sweep("fails", fails_while, points, workers=1, cache_dir=Cache(cache, keep_failed=True))
    assert kept.attrs["counts"] == counts(cached=3, failed=3)
    pd.testing.assert_frame_equal(kept, failed)
    retried = run_sweep("fails", fails_while, points, workers=1, cache_dir=cache)
    assert retried.attrs["counts"] == counts(run=3)
    assert list(retried["square"]) == [0.0, 1.0, 4.0]


def test_a_broken_plain_executor_records_the_points_it_lost_as_crashed(tmp_path):
    points = [{"x": x, "marker": str(tmp_path / "crashed") if x == 2 else None} for x in range(5)]
    with concurrent.futures.ProcessPoolExecutor(max_workers=1) as pool:
        table = run_sweep("crash", crash_once, points, executor=pool, cache_dir=tmp_path)
    assert list(table["x"]) == list(range(5))
    assert list(table["square"].iloc[:2]) == [0.0, 1.0]   # finished before the break: kept
    lost = table.iloc[2:]
    assert (lost["status"] == CRASHED).all() and lost["error"].str.contains("default pool").all()
    again = run_sweep("crash", crash_once, points, workers=2, cache_dir=tmp_path)
    assert again.attrs["counts"] == counts(run=3, cached=2)


def test_a_search_shares_one_local_pool_across_its_rounds():
    scan = Scan(fixed={}, axis="x", coarse=np.round(np.arange(0.0, 1.0001, 0.05), 3),
                goal=Extrema("minimum", 0.002))
    with LocalPool(workers=2) as pool:
        pooled = search("dips", dips, [scan], executor=pool)
    assert pooled.attrs["search"][0]["resolved"] and pooled["round"].max() > 1
    pd.testing.assert_frame_equal(pooled, search("dips", dips, [scan], workers=1))


def test_cache_info_and_clear_count_the_records(tmp_path, capsys):
    cache = tmp_path / "cache"
    run_sweep("squares", square, POINTS, workers=1, cache_dir=cache)
    run_sweep("other", square, POINTS[:2], workers=1, cache_dir=cache)
    old = cache / "squares" / f"{point_key('squares', {'x': 0})}.json"
    old.write_text(json.dumps(json.loads(old.read_text()) | {"revision": "older code"}))
    info = sweep.cache_info(cache).set_index("study")
    assert info.loc["squares", ["records", "current", "stale", "failed"]].tolist() == [6, 5, 1, 1]
    assert info.loc["other", ["records", "current", "stale", "failed"]].tolist() == [2, 2, 0, 0]
    assert (info["bytes"] > 0).all()
    assert sweep.clear_cache(cache, stale_only=True) == 1
    assert sweep.clear_cache(cache, study="other") == 2
    assert list(sweep.cache_info(cache)["study"]) == ["squares"]
    assert qp(["cache", "info", "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "squares" in text and "other" not in text
    assert qp(["cache", "clear", "--out", str(tmp_path), "--study", "squares"]) == 0
    assert "removed 5 records" in capsys.readouterr().out
    assert sweep.cache_info(cache).empty and sweep.clear_cache(tmp_path / "nowhere") == 0


def test_qp_study_refuses_a_timeout_on_dask(capsys):
    assert qp(["study", "interface", "--timeout", "5", "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert capsys.readouterr().err.startswith("qp study: error: timeout applies to the local "
                                              "pool only")


def test_a_table_is_written_whole_or_not_at_all(tmp_path, monkeypatch):
    first = pd.DataFrame({"x": [1, 2], "errors": [[0.1, 0.2], [0.3]]})
    paths = write_table(first, tmp_path, "t", convention="SI")
    table, meta = read_table(tmp_path, "t")
    assert list(table["x"]) == [1, 2] and meta["rows"] == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in paths.values())

    def full_disk(*args, **kwargs):
        raise OSError("no space left on device")

    monkeypatch.setattr(pd.DataFrame, "to_csv", full_disk)   # after the parquet, before the meta
    with pytest.raises(OSError, match="no space"):
        write_table(pd.DataFrame({"x": [7, 8, 9]}), tmp_path, "t", convention="SI")
    table, meta = read_table(tmp_path, "t")
    assert list(table["x"]) == [1, 2] and meta["rows"] == 2
    assert len(paths["csv"].read_text().splitlines()) == 3
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in paths.values())


def test_a_killed_sweep_resumes_without_losing_or_duplicating_a_row(tmp_path):
    log = tmp_path / "calls.log"
    points = [{"x": x, "log": str(log), "delay": 0.3} for x in range(8)]
    script = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {str(Path(__file__).parent)!r})
        from studies.sweep import run_sweep
        from _sweep_points import square
        run_sweep("squares", square, {points!r}, workers=1, cache_dir={str(tmp_path)!r})
    """)
    process = subprocess.Popen([sys.executable, "-c", script])
    deadline = time.time() + 60
    while time.time() < deadline and (not log.exists() or len(log.read_text().split()) < 4):
        time.sleep(0.05)
    os.kill(process.pid, signal.SIGKILL)   # mid-point: the fourth point has started
    process.wait()
    cached = list((tmp_path / "squares").glob("*.json"))
    assert 2 <= len(cached) < 8
    assert not list((tmp_path / "squares").glob("*.tmp"))   # nothing half-written counts
    table = run_sweep("squares", square, points, workers=1, cache_dir=tmp_path)
    assert sorted(table["x"]) == list(range(8)) and table["x"].is_unique
    failure = tmp_path / "squares" / f"{point_key('squares', points[3])}.json"
    # every record is used but the failure (x = 3) if it was written: that is tried again
    assert table.attrs["counts"]["cached"] == len(cached) - (failure in cached)
    calls = [int(x) for x in log.read_text().split()]
    # each point ran once, except the one killed mid-run, which ran again (and the failure)
    assert sorted(set(calls)) == list(range(8)) and len(calls) <= 8 + 1 + (failure in cached)


def test_a_local_pool_a_process_pool_and_a_dask_cluster_give_the_same_table():
    distributed = pytest.importorskip("distributed")
    with LocalPool(workers=2) as pool:
        pebbled = run_sweep("squares", square, POINTS, executor=pool)
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        local = run_sweep("squares", square, POINTS, executor=pool)
    # a scheduler and a worker on loopback TCP, the worker threads in this process
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        remote = run_sweep("squares", square, POINTS, scheduler=cluster.scheduler_address)
    pd.testing.assert_frame_equal(local, remote)
    pd.testing.assert_frame_equal(local, pebbled)
    assert list(remote["x"]) == list(range(6))


@pytest.mark.slow
def test_on_dask_a_point_that_kills_its_worker_is_recorded_as_crashed(tmp_path):
    distributed = pytest.importorskip("distributed")
    import dask

    points = [{"x": x, "marker": str(tmp_path / "crashed") if x == 2 else None} for x in range(5)]
    # read by the scheduler when it starts: no retry of a point whose worker died, and one
    # task at a time on the worker's thread (a dying worker takes only its own point along)
    config = {"distributed.scheduler.allowed-failures": 0,
              "distributed.scheduler.worker-saturation": 1.0}
    with dask.config.set(config), distributed.LocalCluster(
            n_workers=1, threads_per_worker=1, processes=True, protocol="tcp",
            host="127.0.0.1", dashboard_address=None) as cluster:
        table = run_sweep("crash", crash_once, points, scheduler=cluster.scheduler_address)
    assert table["status"].iloc[2] == CRASHED and "lost its worker 1 time" in table["error"].iloc[2]
    assert list(table.drop(index=2)["square"]) == [0.0, 1.0, 9.0, 16.0]


@pytest.mark.slow
def test_an_unreachable_scheduler_says_what_to_do_without_a_long_hang():
    started = time.perf_counter()
    with pytest.raises(ConnectionError, match=r"tcp://127\.0\.0\.1:1.*--scheduler"):
        run_sweep("squares", square, POINTS, scheduler="tcp://127.0.0.1:1")
    assert time.perf_counter() - started < 60   # the sweep waits CONNECT_TIMEOUT (5 s) for it


@pytest.mark.parametrize("options, match", [
    ({"workers": 0}, "workers must be a positive integer"),
    ({"scheduler": "tcp://127.0.0.1:1", "executor": concurrent.futures.ThreadPoolExecutor()},
     "not both"),
])
def test_bad_sweep_options_say_what_to_do(options, match):
    with pytest.raises(ValueError, match=match):
        run_sweep("squares", square, POINTS, **options)


@pytest.mark.parametrize("timeout", [0, -1.0, float("nan"), "5", True])
def test_a_bad_time_limit_says_what_to_do(timeout):
    with pytest.raises(ValueError, match="positive number of seconds"):
        LocalPool(workers=1, timeout=timeout)
