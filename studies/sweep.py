"""What the study modules share: sweeps over many points, cached and resumable, with progress.

A sweep runs a study's ``run_point(**params)`` for every point of a grid: on a local pool of
processes that survives its points (:class:`LocalPool`, the default), on a Dask cluster
given its scheduler's address (``dask.distributed``), in this process (``workers == 1``) or
on any :class:`concurrent.futures.Executor`. A point whose ``run_point`` raises, kills its
worker (a segfault, the OOM killer) or overruns its time limit is recorded with its status
and error without stopping the sweep.

With a cache folder (:class:`Cache`), every finished point, failures included, is written
at once, atomically (a temporary file renamed into place), under a hash of the study's name
and its full parameter set: a sweep killed at any moment and started again runs only the
points it had not finished, and never writes a row twice. Each record holds the revision of
the code that measured it (:func:`code_revision`: the source of the packages, the versions
of NumPy, SciPy and Numba, and for a point function defined outside the packages its
module's source, :func:`point_source`); a record of another revision is stale and measured
again, over the old one. A failed point is retried by the next sweep unless the cache keeps failures.
:func:`cache_info` and :func:`clear_cache` (``qp cache``) inspect and prune the cache. The
studies that time their runs map their points without a cache (:func:`map_points`).
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import dataclasses
import functools
import hashlib
import importlib.util
import inspect
import json
import os
import signal
import sys
from importlib import metadata
from pathlib import Path

import pandas as pd
import pebble

from sim.storage import atomic_files, package_version, to_plain

#: The status of a point whose ``run_point`` raised (its ``error`` column says what).
EXCEPTION = "exception"
#: The status of a point whose worker died while running it (a segfault, the OOM killer).
CRASHED = "crashed"
#: The status of a point stopped at the local pool's per-point time limit.
TIMEOUT = "timeout"
#: The packages whose source is part of :func:`code_revision`.
SOURCE_PACKAGES = ("sim", "quasiparticle", "studies")
#: The libraries whose versions are part of :func:`code_revision`.
LIBRARIES = ("numpy", "scipy", "numba")
#: Seconds to wait for a Dask scheduler to answer.
CONNECT_TIMEOUT = 5


def progress(iterable, total, desc):
    """A ``tqdm`` progress bar over ``iterable``."""
    from tqdm.auto import tqdm

    return tqdm(iterable, total=total, desc=desc, leave=False)


def subset(name: str, given, allowed) -> tuple:
    """``given`` (names, a subset of ``allowed``) as a tuple, or all of ``allowed`` for None;
    ValueError naming ``name`` and the choices for one that is not allowed."""
    chosen = tuple(allowed) if given is None else tuple(given)
    for value in chosen:
        if value not in allowed:
            raise ValueError(f"{name} must be among {sorted(allowed)}; got {value!r}")
    return chosen


def map_points(run_point, points, desc, executor=None) -> list[dict]:
    """``run_point(**p)`` for every point ``p``, in order, with a progress bar: in this process,
    or through ``executor.map`` (no cache; the studies that time their runs use it).

    ``run_point`` must be a module-level function when an ``executor`` pickles it.
    """
    call = functools.partial(_call_unguarded, run_point)
    mapped = map(call, points) if executor is None else executor.map(call, points)
    return list(progress(mapped, len(points), desc))


def _call_unguarded(run_point, params: dict) -> dict:
    return run_point(**params)


def point_key(study: str, params: dict) -> str:
    """The name of one point's cache record: a hash of the study and its parameters.

    The code's revision is not part of it: a record measured by other code is found under
    the same name, recognised as stale and overwritten (no orphans pile up).
    """
    text = json.dumps({"study": study, "params": to_plain(params)}, sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _package_folders() -> list[Path]:
    """The folders of the installed :data:`SOURCE_PACKAGES`."""
    return [Path(location) for name in SOURCE_PACKAGES
            for location in importlib.util.find_spec(name).submodule_search_locations]


@functools.lru_cache(maxsize=1)
def versions() -> dict:
    """The versions of this package and of :data:`LIBRARIES` (stored with every record)."""
    found = {"granular-quasiparticles": package_version()}
    for name in LIBRARIES:
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            found[name] = "absent"
    return found


@functools.lru_cache(maxsize=1)
def code_revision() -> str:
    """A hash of the code that measures a point: every ``*.py`` file of the
    :data:`SOURCE_PACKAGES` (its path and bytes, in order of path) and the :func:`versions`.

    Computed once per process: a sweep's records all carry the revision it started with.
    """
    files = sorted((path.relative_to(folder.parent).as_posix(), path)
                   for folder in _package_folders() for path in folder.rglob("*.py"))
    digest = hashlib.sha256()
    for name, path in files:
        data = path.read_bytes()
        digest.update(f"{name}\0{len(data)}\0".encode())   # lengths: no two file sets collide
        digest.update(data)
    digest.update(json.dumps(versions(), sort_keys=True).encode())
    return digest.hexdigest()


@dataclasses.dataclass(frozen=True)
class Cache:
    """The point cache of sweeps: ``folder/study/<point_key>.json``.

    Parameters
    ----------
    folder : path
        The cache's folder.
    keep_failed : bool
        Return a cached failure (exception, crash, timeout) as it was, instead of running the
        point again (the default: its cause may be gone).
    """

    folder: Path
    keep_failed: bool = False

    def __post_init__(self):
        object.__setattr__(self, "folder", Path(self.folder))


def _read(path: Path):
    try:
        with open(path) as f:
            record = json.load(f)
    except (OSError, ValueError):
        return None   # absent (or, after a crash of the machine, unreadable): run it again
    return record if isinstance(record, dict) else None


def point_source(run_point) -> str | None:
    """A hash of the module defining ``run_point`` when it lies outside the
    :data:`SOURCE_PACKAGES` (a test's or a script's), which :func:`code_revision` does not
    cover; ``None`` for the packages' own."""
    module = inspect.getmodule(run_point)
    path = getattr(module, "__file__", None)
    if path is None:
        return None
    path = Path(path).resolve()
    if any(path.is_relative_to(folder.resolve()) for folder in _package_folders()):
        return None
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _is_current(record, source=None) -> bool:
    """A record of this code (and, for a point function outside the packages, of its
    module ``source``)."""
    return (record is not None and record.get("revision") == code_revision()
            and (source is None or record.get("point_source") == source))


def _call(run_point, params):
    """``(row, None, None)`` or ``(None, error text, EXCEPTION)``: a failed point must not
    stop the sweep."""
    try:
        return dict(run_point(**params)), None, None
    except Exception as err:   # any failure of a point is recorded, not raised
        return None, f"{type(err).__name__}: {err}", EXCEPTION


def _failed_row(params, status, error):
    return {**params, "status": status, "error": error}


def _check_pool_options(executor, scheduler, workers):
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or workers < 1):
        raise ValueError(f"workers must be a positive integer; got {workers!r}")
    if executor is not None and scheduler is not None:
        raise ValueError("give executor or scheduler, not both")


class LocalPool(concurrent.futures.Executor):
    """A local pool of worker processes that survives its points (``pebble.ProcessPool``).

    A point whose worker dies (a segfault, the OOM killer) is recorded as ``"crashed"`` and
    one that runs longer than ``timeout`` seconds is stopped and recorded as ``"timeout"``;
    either way the worker is replaced and the sweep goes on. Use it as a context manager;
    several sweeps in a row (the rounds of :func:`studies.search.search`) may share it.

    Parameters
    ----------
    workers : int, optional
        Processes (default: all cores).
    timeout : float, optional
        Seconds a point may run (from its start in a worker); default: no limit.
    """

    def __init__(self, workers=None, timeout=None):
        _check_pool_options(None, None, workers)
        if timeout is not None and (isinstance(timeout, bool) or not isinstance(timeout, (int, float))
                                    or not timeout > 0):
            raise ValueError(f"timeout must be a positive number of seconds; got {timeout!r}")
        self.workers = workers or os.cpu_count() or 1
        self.timeout = timeout
        self._pool = pebble.ProcessPool(max_workers=self.workers)

    def submit(self, fn, /, *args, **kwargs):
        """Run ``fn(*args, **kwargs)`` in a worker: a future (``pebble.ProcessFuture``)."""
        return self._pool.schedule(fn, args=args, kwargs=kwargs, timeout=self.timeout)

    def shutdown(self, wait=True, *, cancel_futures=False):
        """Stop taking points; ``cancel_futures`` also stops the running ones."""
        if cancel_futures:
            self._pool.stop()
        else:
            self._pool.close()
        if wait:
            self._pool.join()

    def __exit__(self, exc_type, exc, traceback):
        self.shutdown(wait=True, cancel_futures=exc_type is not None)   # interrupted: stop now
        return False


@contextlib.contextmanager
def open_executor(executor=None, scheduler=None, workers=None):
    """The executor a sweep runs on, closed afterwards if this opened it.

    ``executor`` itself when given; else a Dask ``Client`` of the ``scheduler`` address
    (raising :class:`ConnectionError` if none answers within :data:`CONNECT_TIMEOUT`
    seconds); else ``None`` (this process, with no isolation: a point that crashes takes the
    sweep with it) for ``workers == 1``; else a :class:`LocalPool` of ``workers`` processes
    (all cores by default). Several sweeps in a row (the rounds of an adaptive search,
    :mod:`studies.search`) share it.
    """
    _check_pool_options(executor, scheduler, workers)
    if executor is not None:
        yield executor
    elif scheduler is not None:
        from distributed import Client

        try:
            client = Client(scheduler, timeout=CONNECT_TIMEOUT)
        except OSError as err:   # refused or timed out
            raise ConnectionError(
                f"no Dask scheduler answered at {scheduler} within {CONNECT_TIMEOUT} s: start "
                f"one there (`dask scheduler`, then `dask worker {scheduler}`) or drop "
                f"--scheduler (scheduler=) to run on the local pool") from err
        with client:
            yield client
    elif workers == 1:
        yield None
    else:
        with LocalPool(workers) as pool:
            yield pool


def _died(exitcode) -> str:
    if exitcode is not None and exitcode < 0:
        with contextlib.suppress(ValueError):
            return f"worker died with signal {signal.Signals(-exitcode).name} (exit code {exitcode})"
    return f"worker died with exit code {exitcode}"


def _local_outcome(future, timeout):
    try:
        return future.result()
    except pebble.ProcessExpired as err:
        return None, _died(err.exitcode), CRASHED
    except TimeoutError:   # pebble's: the point's own TimeoutError comes back as an error text
        return None, (f"stopped after {timeout:g} s, the per-point time limit (raise it with "
                      f"--timeout SECONDS or LocalPool(timeout=...))"), TIMEOUT


def _dask_outcome(future):
    from distributed import KilledWorker

    try:
        return future.result()
    except KilledWorker as err:
        lost = err.allowed_failures + 1
        return None, (f"lost its worker {lost} {'time' if lost == 1 else 'times'}: every worker "
                      f"that ran it died (a segfault or the OOM killer?), and the scheduler gives "
                      f"up after distributed.scheduler.allowed-failures = {err.allowed_failures} "
                      f"retries"), CRASHED


def _broken(err) -> str:
    return (f"the executor broke before this point finished ({type(err).__name__}: {err}); "
            f"run on the default pool (no executor=) to record a point that kills its worker "
            f"alone")


def _is_dask_client(pool) -> bool:
    distributed = sys.modules.get("distributed")   # not imported: pool cannot be a Client
    return distributed is not None and isinstance(pool, distributed.Client)


def _outcomes(pool, run_point, points, todo):
    """``(k, row, error, status)`` for every point ``k`` of ``todo``, as each finishes."""
    if pool is None:
        for k in todo:
            yield k, *_call(run_point, points[k])
    elif isinstance(pool, LocalPool):
        futures = {pool.submit(_call, run_point, points[k]): k for k in todo}
        for future in concurrent.futures.as_completed(futures):
            yield futures[future], *_local_outcome(future, pool.timeout)
    elif _is_dask_client(pool):
        from distributed import as_completed

        # submitted through the client: a task whose worker dies is rescheduled, a bounded
        # number of times (allowed-failures), then fails with KilledWorker
        futures = {pool.submit(_call, run_point, points[k], pure=False): k for k in todo}
        for future in as_completed(futures):
            yield futures[future], *_dask_outcome(future)
    else:
        futures = {}
        for k in todo:
            try:
                futures[pool.submit(_call, run_point, points[k])] = k
            except concurrent.futures.BrokenExecutor as err:
                yield k, None, _broken(err), CRASHED
        for future in concurrent.futures.as_completed(futures):
            try:
                outcome = future.result()
            except concurrent.futures.BrokenExecutor as err:
                outcome = None, _broken(err), CRASHED
            yield futures[future], *outcome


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
    executor : LocalPool, distributed.Client or concurrent.futures.Executor, optional
        Where to run the points (:func:`open_executor`). Default: a :class:`LocalPool` of
        ``workers`` processes (all cores), or this process, without isolation, when
        ``workers == 1``. On another executor a point that breaks it (a worker died) is
        recorded as crashed, as are the points it had not finished.
    cache_dir : path or Cache, optional
        The point cache (``cache_dir/study/<key>.json``; a path is ``Cache(path)``): without
        it nothing is cached.
    scheduler : str, optional
        Address of a Dask scheduler (``"tcp://host:8786"``): the points run on that cluster.
        A point that kills its worker there is retried on another, up to the scheduler's
        ``distributed.scheduler.allowed-failures`` times, then recorded as crashed. Dask
        cannot stop a running task: the per-point time limit is the local pool's only.
    workers : int, optional
        Processes of the default pool.
    columns : sequence of str
        The study's columns, which come first in this order (any others follow).
    desc : str, optional
        The progress bar's label (default ``study``).

    Returns
    -------
    pandas.DataFrame
        One row per point. A failed point has its parameters, ``status`` (``"exception"``:
        ``run_point`` raised; ``"crashed"``: its worker died; ``"timeout"``: stopped at the
        time limit) and ``error``. ``table.attrs["counts"]`` holds the points run and
        cached, the stale records measured again, the failed rows and, among them, the
        crashed and timed-out ones.
    """
    _check_pool_options(executor, scheduler, workers)
    points = [dict(p) for p in points]
    cache = cache_dir if cache_dir is None or isinstance(cache_dir, Cache) else Cache(cache_dir)
    folder = None if cache is None else cache.folder / study
    paths = [None if folder is None else folder / f"{point_key(study, p)}.json" for p in points]
    source = point_source(run_point)
    rows: list = [None] * len(points)
    failures: list = [None] * len(points)   # the status of each failed row
    counts = {"run": 0, "cached": 0, "stale": 0}
    for k, path in enumerate(paths):
        record = None if path is None else _read(path)
        if record is None:
            continue
        if not _is_current(record, source):
            counts["stale"] += 1
        elif record.get("error") is None:
            rows[k] = record["row"]
            counts["cached"] += 1
        elif cache.keep_failed:
            failures[k] = record.get("status") or EXCEPTION
            rows[k] = _failed_row(points[k], failures[k], record["error"])
            counts["cached"] += 1
    todo = [k for k in range(len(points)) if rows[k] is None]

    from tqdm.auto import tqdm

    bar = tqdm(total=len(points), initial=counts["cached"], desc=desc or study, leave=False)

    def finish(k, row, error, status):
        rows[k] = row if error is None else _failed_row(points[k], status, error)
        failures[k] = status
        counts["run"] += 1
        if paths[k] is not None:
            record = {"study": study, "params": points[k], "row": row, "error": error,
                      "status": status, "revision": code_revision(), "versions": versions(),
                      "point_source": source}
            with atomic_files(paths[k]) as (temporary,):
                temporary.write_text(json.dumps(to_plain(record), allow_nan=True))
        bar.update(1)
        bar.set_postfix(done=counts["run"], failed=sum(s is not None for s in failures),
                        cached=counts["cached"])

    try:
        with open_executor(executor, scheduler, workers if todo else 1) as pool:
            for outcome in _outcomes(pool, run_point, points, todo):
                finish(*outcome)
    finally:
        bar.close()
    counts["failed"] = sum(s is not None for s in failures)
    for status in (CRASHED, TIMEOUT):
        counts[status] = failures.count(status)
    table = pd.DataFrame(rows)
    table = table.reindex(columns=[c for c in columns if c in table]
                          + [c for c in table if c not in columns])
    table.attrs["counts"] = counts
    return table


def _study_folders(folder, study=None) -> list[Path]:
    folder = Path(folder)
    if study is not None:
        return [folder / study] if (folder / study).is_dir() else []
    return sorted(p for p in folder.iterdir() if p.is_dir()) if folder.is_dir() else []


def cache_info(folder) -> pd.DataFrame:
    """What the point cache at ``folder`` holds: one row per study.

    Returns
    -------
    pandas.DataFrame
        ``study``, ``records``, ``current`` (of this code's revision), ``stale`` (of another
        revision, or unreadable: a sweep measures them again), ``failed`` (current records
        of a failed point, which a sweep retries unless its cache keeps failures) and
        ``bytes``.
    """
    rows = []
    for study in _study_folders(folder):
        records = list(study.glob("*.json"))
        read = [_read(path) for path in records]
        current = [r for r in read if _is_current(r)]
        rows.append({"study": study.name, "records": len(records), "current": len(current),
                     "stale": len(records) - len(current),
                     "failed": sum(r.get("error") is not None for r in current),
                     "bytes": sum(path.stat().st_size for path in records)})
    return pd.DataFrame(rows, columns=["study", "records", "current", "stale", "failed", "bytes"])


def clear_cache(folder, study=None, stale_only=False) -> int:
    """Remove point records from the cache at ``folder``: the number removed.

    Parameters
    ----------
    folder : path
        The cache's folder.
    study : str, optional
        Only this study's records (default: every study's).
    stale_only : bool
        Only the records that a sweep would measure again anyway (another code revision, or
        unreadable).
    """
    removed = 0
    for study_folder in _study_folders(folder, study):
        for path in study_folder.glob("*.json"):
            if not stale_only or not _is_current(_read(path)):
                path.unlink(missing_ok=True)
                removed += 1
        with contextlib.suppress(OSError):   # not empty: it holds current records
            study_folder.rmdir()
    return removed
