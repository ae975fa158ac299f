"""What a figure script gets: where to write, quick or full, and the study tables.

Study tables are read from the tables folder when a study has already written them (``qp
study NAME --out DIR`` writes ``DIR/NAME.parquet``) and computed otherwise (then written
there, so the next figure that needs the same table reads it). In quick mode the quick grids
are used (``NAME_quick``).
"""

from __future__ import annotations

import dataclasses
import importlib
from pathlib import Path

import matplotlib

matplotlib.use("Agg")   # figures are only written to files

import matplotlib.pyplot as plt
import pandas as pd

from paper_figures.style import DPI, TEXT, figure_size
from studies.programme import STUDIES
from studies.tables import read_table, write_table

#: The studies a figure can ask for beyond the programme's: speed and stability, the
#: quasi-particle statistics, the dimer map and the engine's validation.
EXTRA_STUDIES = {"work_precision": "studies.work_precision", "stability": "studies.stability",
                 "clusters": "studies.clusters", "dimer_map": "studies.dimer_map",
                 "validation": "studies.validation"}


@dataclasses.dataclass
class FigureContext:
    """The settings of one ``qp figures`` run.

    Attributes
    ----------
    out : Path
        Folder of the figures, each a PDF and a PNG (created).
    quick : bool
        Use the quick study grids and short runs (the whole set in minutes).
    tables : Path
        Folder of the study tables (read if present, else computed and written there).
    workers : int or None
        Processes of the local pool a computed study uses (default: all cores).
    """

    out: Path
    quick: bool = False
    tables: Path = Path("studies_out")
    workers: int | None = None

    def __post_init__(self):
        self.out = Path(self.out)
        self.tables = Path(self.tables)
        self.out.mkdir(parents=True, exist_ok=True)

    def has_table(self, study: str, quick: bool | None = None) -> bool:
        """Whether the table of ``study`` is on disk already (``quick`` default: ``self.quick``)."""
        return (self.tables / f"{self._name(study, quick)}.parquet").exists()

    def table(self, study: str, quick: bool | None = None) -> pd.DataFrame:
        """The table of ``study`` (a name of ``qp study``, or "work_precision", "stability").

        ``quick`` (default ``self.quick``) picks the quick grid. The table's ``attrs`` (what
        the study attached, e.g. its references) come back with it.
        """
        modules = {**STUDIES, **EXTRA_STUDIES}
        if study not in modules:
            raise ValueError(f"study must be one of {sorted(modules)}; got {study!r}")
        quick = self.quick if quick is None else quick
        name = self._name(study, quick)
        if not self.has_table(study, quick):
            module = importlib.import_module(modules[study])
            kwargs = {"workers": self.workers} if study in STUDIES else {}
            table = module.run(quick=quick, cache_dir=self.tables / "cache", **kwargs)
            write_table(table, self.tables, name, convention=module.CONVENTION,
                        parameters={"quick": quick, "from": "qp figures"})
        table, meta = read_table(self.tables, name)
        table.attrs = meta.get("attrs", {})
        return table

    def _name(self, study, quick):
        return f"{study}_quick" if (self.quick if quick is None else quick) else study

    def save(self, fig, name: str) -> Path:
        """Write ``fig`` as ``out/name.pdf`` and ``out/name.png``, close it, return the PNG's
        path."""
        return save_figure(fig, self.out / name)


def subplots(axes=None, nrows=1, ncols=1, *, width=TEXT, aspect=0.62, **kwargs):
    """``(figure, axes)`` for a figure's ``plot``: the figure of the ``axes`` given, or new
    ones from ``plt.subplots(nrows, ncols, **kwargs)`` in the house style,
    ``width`` wide (:data:`paper_figures.style.COLUMN` or :data:`~paper_figures.style.TEXT`)
    and ``aspect`` times as high."""
    if axes is not None:
        first = axes.flat[0] if hasattr(axes, "flat") else axes
        return first.figure, axes
    return plt.subplots(nrows, ncols, figsize=figure_size(width, aspect), **kwargs)


def save_figure(fig, path) -> Path:
    """Write ``fig`` as a PDF (vector) and a PNG (:data:`paper_figures.style.DPI`) at ``path``
    with those suffixes (creating its folder), close it, return the PNG's path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    png = path.with_suffix(".png")
    fig.savefig(path.with_suffix(".pdf"))
    fig.savefig(png, dpi=DPI)
    plt.close(fig)
    return png
