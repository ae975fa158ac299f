"""The study contract: what a study of the programme declares, and the run every study shares.

A study module measures one thing over a grid of points and answers its chapter's claims. It
declares, in one :class:`Study` value (its module's ``STUDY``):

- ``name``, ``columns`` (its table's columns, in order) and ``convention`` (its units);
- ``run_point(**point) -> dict``, one row of its table (a module-level function, which a
  process pool or a Dask cluster pickles);
- ``default_grid(quick=False)``, its points;
- ``summarize(table) -> str`` and ``claims(table) -> DataFrame`` (:mod:`studies.claims`);
- optionally ``scans(quick=False)``, the 1-D questions its answer lies in (a minimum, a
  threshold: :mod:`studies.search`), with the ``extra`` points run beside them and the
  refinement rounds of its quick mode.

:meth:`Study.run` is the rest: the sweep of the points through any executor, cached point by
point and resumable (:func:`studies.sweep.run_sweep`), or the adaptive search that refines
where the answer lies (:func:`studies.search.search`). ``qp study NAME`` runs a study by its
contract (:func:`studies.programme.run_study`). What a study's table looks like is drawn by
its figure (:mod:`paper_figures`): a study draws nothing.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import pandas as pd

from studies.search import search
from studies.sweep import run_sweep


@dataclasses.dataclass(frozen=True)
class Study:
    """One study of the programme (module docstring).

    Attributes
    ----------
    name : str
        The study's name (``qp study NAME``, its table's name and its cache's).
    run_point : callable
        ``run_point(**point) -> dict``, one row.
    columns : tuple of str
        The table's columns, in order.
    convention : str
        The unit convention its rows are in.
    default_grid : callable
        ``default_grid(quick=False) -> list[dict]``, the points (with scans: their coarse
        points and the extra ones).
    summarize, claims : callable
        ``summarize(table) -> str``; ``claims(table) -> DataFrame`` of its chapter's claims.
    scans : callable, optional
        ``scans(quick=False) -> list[Scan]``: run as a search that refines each scan where its
        answer lies, instead of the plain grid.
    extra : callable, optional
        ``extra(quick=False) -> list[dict]``, the points a search runs beside its scans.
    quick_rounds : int, optional
        The search's refinement rounds in quick mode (default: as many as it needs).
    workers : int, optional
        Processes when the caller names none (1 for a study that times its runs).
    """

    name: str
    run_point: Callable[..., dict]
    columns: tuple
    convention: str
    default_grid: Callable[..., list]
    summarize: Callable[[pd.DataFrame], str]
    claims: Callable[[pd.DataFrame], pd.DataFrame]
    scans: Callable[..., list] | None = None
    extra: Callable[..., list] | None = None
    quick_rounds: int | None = None
    workers: int | None = None

    def run(self, grid=None, *, quick=False, executor=None, cache_dir=None, workers=None,
            scheduler=None) -> pd.DataFrame:
        """The study's table: one row per point.

        Parameters
        ----------
        grid : sequence of dict, optional
            Exactly these points (a plain sweep); default: the study's own, searched where it
            has scans.
        quick : bool
            The small grid (and the quick search).
        executor, cache_dir, workers, scheduler
            Where the points run and where they are cached (:func:`studies.sweep.run_sweep`).
        """
        if executor is None and scheduler is None and workers is None:
            workers = self.workers
        options = {"columns": self.columns, "executor": executor, "cache_dir": cache_dir,
                   "workers": workers, "scheduler": scheduler}
        if grid is not None or self.scans is None:
            points = self.default_grid(quick=quick) if grid is None else list(grid)
            return run_sweep(self.name, self.run_point, points, **options)
        if quick and self.quick_rounds is not None:
            options["max_rounds"] = self.quick_rounds
        extra = self.extra(quick=quick) if self.extra is not None else ()
        return search(self.name, self.run_point, self.scans(quick=quick), extra=extra, **options)
