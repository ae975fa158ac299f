"""Study tables on disk: parquet and CSV, with a small metadata record beside them."""

from __future__ import annotations

import datetime
import json
from pathlib import Path

import pandas as pd

from sim.storage import atomic_files, package_version, to_plain


def write_table(table: pd.DataFrame, folder, name: str, *, convention: str,
                parameters: dict | None = None) -> dict:
    """Write ``name.parquet``, ``name.csv`` and ``name.meta.json`` into ``folder``, atomically.

    Parameters
    ----------
    table : pandas.DataFrame
        The study's tidy table.
    folder : path
        Where to write (created).
    name : str
        File stem.
    convention : str
        The unit convention of the table (docs/model.md §2: part of the physics).
    parameters : dict, optional
        What produced the table (grid, options).

    Returns
    -------
    dict
        The paths written (``parquet``, ``csv``, ``meta``).
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = {"parquet": folder / f"{name}.parquet", "csv": folder / f"{name}.csv",
             "meta": folder / f"{name}.meta.json"}
    flat = table.copy()
    for column in flat.columns:   # lists (e.g. per-step errors) as JSON text in both formats
        if flat[column].map(lambda x: isinstance(x, (list, tuple, dict))).any():
            flat[column] = flat[column].map(lambda x: json.dumps(to_plain(x)))
    flat.attrs = {}
    meta = {"name": name, "rows": len(table), "columns": list(table.columns),
            "convention": convention, "parameters": to_plain(parameters or {}),
            "attrs": to_plain(dict(table.attrs)), "version": package_version(),
            "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")}
    # all three written first, then renamed into place, the meta last: a failed write leaves
    # the previous table whole, and a reader never sees a half-written file
    with atomic_files(paths["parquet"], paths["csv"], paths["meta"]) as (parquet, csv, meta_file):
        flat.to_parquet(parquet, index=False)
        flat.to_csv(csv, index=False)
        meta_file.write_text(json.dumps(meta, indent=2, default=repr))
    return paths


def read_table(folder, name: str) -> tuple[pd.DataFrame, dict]:
    """The table written by :func:`write_table` and its metadata."""
    folder = Path(folder)
    table = pd.read_parquet(folder / f"{name}.parquet")
    meta = json.loads((folder / f"{name}.meta.json").read_text())
    return table, meta
