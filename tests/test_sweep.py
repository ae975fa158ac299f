"""Sweeps: every point once, cached atomically, resumable after a kill, on any executor."""

import concurrent.futures
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pandas as pd
import pytest
from _sweep_points import square

from studies.sweep import EXCEPTION, point_key, run_sweep

POINTS = [{"x": x} for x in range(6)]


def test_a_sweep_gives_one_row_per_point_in_order_and_records_failures(tmp_path):
    table = run_sweep("squares", square, POINTS, workers=1, cache_dir=tmp_path)
    assert list(table["x"]) == list(range(6))
    failed = table[table["status"] == EXCEPTION]
    assert list(failed["x"]) == [3] and "ZeroDivisionError" in failed["error"].iloc[0]
    ok = table[table["x"] != 3]
    assert (ok["square"] == ok["x"] ** 2).all()
    assert table.attrs["counts"] == {"run": 6, "cached": 0, "failed": 1}
    again = run_sweep("squares", square, POINTS, workers=1, cache_dir=tmp_path)
    assert again.attrs["counts"] == {"run": 0, "cached": 6, "failed": 1}
    pd.testing.assert_frame_equal(again, table)


def test_the_cache_key_covers_the_study_and_every_parameter():
    assert point_key("a", {"x": 1}) != point_key("b", {"x": 1})
    assert point_key("a", {"x": 1}) != point_key("a", {"x": 1, "y": 2})
    assert point_key("a", {"x": 1, "y": 2}) == point_key("a", {"y": 2, "x": 1})
    assert point_key("a", {"x": 1}, "rev1") != point_key("a", {"x": 1}, "rev2")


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
    assert not list((tmp_path / "squares").glob("*.json.tmp"))   # nothing half-written counts
    table = run_sweep("squares", square, points, workers=1, cache_dir=tmp_path)
    assert sorted(table["x"]) == list(range(8)) and table["x"].is_unique
    assert table.attrs["counts"]["cached"] == len(cached)
    calls = [int(x) for x in log.read_text().split()]
    # each point ran once, except the one killed mid-run, which ran again
    assert sorted(set(calls)) == list(range(8)) and len(calls) <= 8 + 1


def test_a_process_pool_and_a_dask_cluster_give_the_same_table(tmp_path):
    distributed = pytest.importorskip("distributed")
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        local = run_sweep("squares", square, POINTS, executor=pool)
    # a scheduler and a worker on loopback TCP, the worker threads in this process
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False,
                                  protocol="tcp", host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        remote = run_sweep("squares", square, POINTS, scheduler=cluster.scheduler_address)
    pd.testing.assert_frame_equal(local, remote)
    assert list(remote["x"]) == list(range(6))


@pytest.mark.parametrize("options, match", [
    ({"workers": 0}, "workers must be a positive integer"),
    ({"scheduler": "tcp://127.0.0.1:1", "executor": concurrent.futures.ThreadPoolExecutor()},
     "not both"),
])
def test_bad_sweep_options_say_what_to_do(options, match):
    with pytest.raises(ValueError, match=match):
        run_sweep("squares", square, POINTS, **options)
