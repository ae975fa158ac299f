"""What the study modules share: sweeps over many points, progress, figures.

A sweep runs a study's ``run_point(**params)`` for every point of a grid through any
:class:`concurrent.futures.Executor`: a local process pool by default, or a Dask cluster
given its scheduler's address (``dask.distributed``). With a cache folder, every finished
point is written at once, atomically (a temporary file renamed into place), under a hash of
its full parameter set, the study's name, the package version and the source of the study's
module (a changed study recomputes its points): a sweep killed at any
moment and started again runs only the points it had not finished, and never writes a row
twice. A point whose ``run_point`` raises is recorded with its error (and cached: it fails
the same way again) without stopping the sweep.
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import hashlib
import inspect
import json
import os
import tempfile
from importlib import metadata
from pathlib import Path

import numpy as np
import pandas as pd

#: The status of a point whose ``run_point`` raised (its ``error`` column says what).
EXCEPTION = "exception"


def progress(iterable, total, desc):
    """A ``tqdm`` progress bar over ``iterable``."""
    from tqdm.auto import tqdm

    return tqdm(iterable, total=total, desc=desc, leave=False)


def save_figure(fig, path):
    """Write ``fig`` as a PNG at ``path`` (creating its folder), close it, return the Path."""
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def package_version() -> str:
    """The installed version of this package (part of every cache key)."""
    try:
        return metadata.version("granular-quasiparticles")
    except metadata.PackageNotFoundError:
        return "unknown"


def to_plain(value):
    """``value`` as JSON-ready Python data (NumPy scalars and arrays included)."""
    if isinstance(value, dict):
        return {str(k): to_plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [to_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return to_plain(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    return value


def point_key(study: str, params: dict, revision: str = "") -> str:
    """The cache key of one point: a hash of the study, its parameters, the package version
    and ``revision`` (the hash of the point function's source, so that a changed study does
    not reuse rows measured by its old code)."""
    text = json.dumps({"study": study, "params": to_plain(params), "version": package_version(),
                       "revision": revision}, sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def source_revision(func) -> str:
    """A hash of the source of the module that defines ``func`` ("" if it has none)."""
    try:
        text = inspect.getsource(inspect.getmodule(func))
    except (OSError, TypeError):
        return ""
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _write_atomically(path: Path, record: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "w") as out:
            json.dump(to_plain(record), out, allow_nan=True)
            out.flush()
            os.fsync(out.fileno())
        os.replace(temporary, path)   # atomic: a reader sees the whole file or none
    except BaseException:
        if os.path.exists(temporary):
            os.unlink(temporary)
        raise


def _read(path: Path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None   # absent (or, after a crash of the machine, unreadable): run it again


def _call(run_point, params):
    """``(row, None)`` or ``(None, error text)``: a failed point must not stop the sweep."""
    try:
        return dict(run_point(**params)), None
    except Exception as err:   # any failure of a point is recorded, not raised
        return None, f"{type(err).__name__}: {err}"


def _failed_row(params, error):
    return {**params, "status": EXCEPTION, "error": error}


def _check_pool_options(executor, scheduler, workers):
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or workers < 1):
        raise ValueError(f"workers must be a positive integer; got {workers!r}")
    if executor is not None and scheduler is not None:
        raise ValueError("give executor or scheduler, not both")


@contextlib.contextmanager
def open_executor(executor=None, scheduler=None, workers=None):
    """The executor a sweep runs on, closed afterwards if this opened it.

    ``executor`` itself when given; else a Dask cluster's executor for the ``scheduler``
    address; else ``None`` (this process) for ``workers == 1``; else a process pool of
    ``workers`` processes (all cores by default). Several sweeps in a row (the rounds of an
    adaptive search, :mod:`studies.search`) share it.
    """
    _check_pool_options(executor, scheduler, workers)
    if executor is not None:
        yield executor
    elif scheduler is not None:
        from distributed import Client

        with Client(scheduler) as client:
            yield client.get_executor()
    elif workers == 1:
        yield None
    else:
        pool = concurrent.futures.ProcessPoolExecutor(max_workers=workers)
        try:
            yield pool
        finally:
            pool.shutdown(wait=True, cancel_futures=True)


def run_sweep(study: str, run_point, points, *, executor=None, cache_dir=None, scheduler=None,
              workers=None, columns=(), desc=None) -> pd.DataFrame:
    """Run ``run_point(**p)`` for every point ``p``; one row each, in the order of ``points``.

    Parameters
    ----------
    study : str
        The study's name (part of the cache key and the progress bar).
    run_point : callable
        A module-level function (process pools and Dask pickle it) returning one row (dict).
    points : sequence of dict
        The parameter sets.
    executor : concurrent.futures.Executor, optional
        Where to run the points. Default: a process pool of ``workers`` processes (all cores),
        or this process when ``workers == 1`` (:func:`open_executor`).
    cache_dir : path, optional
        Folder of the point cache (``cache_dir/study/<key>.json``); without it nothing is
        cached.
    scheduler : str, optional
        Address of a Dask scheduler (``"tcp://host:8786"``): the points run on that cluster.
    workers : int, optional
        Processes of the default pool.
    columns : sequence of str
        The study's columns, which come first in this order (any others follow).
    desc : str, optional
        The progress bar's label (default ``study``).

    Returns
    -------
    pandas.DataFrame
        One row per point. A point whose ``run_point`` raised has ``status == "exception"``
        and its ``error``; ``table.attrs["counts"]`` holds the points run, cached and failed.
    """
    _check_pool_options(executor, scheduler, workers)
    points = [dict(p) for p in points]
    folder = None if cache_dir is None else Path(cache_dir) / study
    revision = source_revision(run_point)
    paths = [None if folder is None else folder / f"{point_key(study, p, revision)}.json"
             for p in points]
    rows: list = [None] * len(points)
    counts = {"run": 0, "cached": 0, "failed": 0}
    for k, path in enumerate(paths):
        record = None if path is None else _read(path)
        if record is not None:
            rows[k] = record["row"] if record.get("error") is None else _failed_row(
                points[k], record["error"])
            counts["cached"] += 1
            counts["failed"] += record.get("error") is not None
    todo = [k for k in range(len(points)) if rows[k] is None]

    from tqdm.auto import tqdm

    bar = tqdm(total=len(points), initial=counts["cached"], desc=desc or study, leave=False)

    def finish(k, row, error):
        rows[k] = row if error is None else _failed_row(points[k], error)
        counts["run"] += 1
        counts["failed"] += error is not None
        if paths[k] is not None:
            _write_atomically(paths[k], {"study": study, "params": points[k], "row": row,
                                         "error": error, "version": package_version()})
        bar.update(1)
        bar.set_postfix(done=counts["run"], failed=counts["failed"], cached=counts["cached"])

    try:
        with open_executor(executor, scheduler, workers if todo else 1) as pool:
            if pool is None:
                for k in todo:
                    finish(k, *_call(run_point, points[k]))
            else:
                futures = {pool.submit(_call, run_point, points[k]): k for k in todo}
                for future in concurrent.futures.as_completed(futures):
                    finish(futures[future], *future.result())
    finally:
        bar.close()
    table = pd.DataFrame(rows)
    table = table.reindex(columns=[c for c in columns if c in table]
                          + [c for c in table if c not in columns])
    table.attrs["counts"] = counts
    return table
