"""Versioned archives: named arrays and a metadata record in one ``.npz`` file.

A kept run (:meth:`sim.Run.save`) is such an archive. Every archive states its kind and its
format version; reading one of another kind, of a newer version, or one that is truncated or
damaged is a ``ValueError`` that says which and what to do, never a bare ``zipfile`` or
``pickle`` error. Arrays are stored as they are (no pickling), so a round trip is lossless.
"""

from __future__ import annotations

import json
import os
import zipfile
from importlib import metadata
from pathlib import Path

import numpy as np

_META = "__meta__"


def package_version() -> str:
    """The installed version of this package (written into every archive)."""
    try:
        return metadata.version("granular-quasiparticles")
    except metadata.PackageNotFoundError:
        return "unknown"


def write_archive(path, kind: str, version: int, meta: dict, arrays: dict) -> Path:
    """Write ``arrays`` and ``meta`` (JSON-ready) to ``path`` as a ``kind`` archive.

    The file is written beside its target and renamed into place, so an interrupted write
    leaves no partial archive under ``path``.

    Returns
    -------
    Path
        The path written (``.npz`` appended when missing).
    """
    path = Path(path)
    if path.suffix != ".npz":
        path = path.with_name(path.name + ".npz")
    if not path.parent.is_dir():
        raise ValueError(f"path {path}: folder {path.parent} does not exist; create it first")
    record = {"kind": kind, "version": version, "package_version": package_version(), **meta}
    temporary = path.with_name(f".{path.name}.tmp")
    try:
        with open(temporary, "wb") as out:
            np.savez(out, **{_META: np.array(json.dumps(record))}, **arrays)
        os.replace(temporary, path)
    finally:
        temporary.unlink(missing_ok=True)
    return path


def read_archive(path, kind: str, version: int) -> tuple[dict, dict]:
    """The metadata record and the arrays of a ``kind`` archive written by :func:`write_archive`.

    Raises
    ------
    ValueError
        When the file is missing, truncated or damaged, of another kind, or of a format
        version newer than ``version`` (the newest this installation reads).
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"path {path} is not a file")
    try:
        with np.load(path, allow_pickle=False) as archive:
            record = json.loads(str(archive[_META]))
            arrays = {name: archive[name] for name in archive.files if name != _META}
    except (zipfile.BadZipFile, EOFError, OSError, KeyError, ValueError) as err:
        raise ValueError(f"{path} is not a complete {kind} file (truncated or damaged: "
                         f"{type(err).__name__}: {err}); write it again") from err
    check_format(record, path, kind, version)
    return record, arrays


def check_format(record: dict, where, kind: str, version: int) -> None:
    """ValueError unless the metadata ``record`` read from ``where`` is a ``kind`` of a format
    version up to ``version`` (the newest this installation reads)."""
    if record.get("kind") != kind:
        raise ValueError(f"{where} holds a {record.get('kind')!r}, not a {kind!r}")
    if not isinstance(record.get("version"), int) or record["version"] > version:
        raise ValueError(f"{where} is a {kind} of format version {record.get('version')} "
                         f"(written by granular-quasiparticles {record.get('package_version')}); "
                         f"this installation reads up to version {version}: upgrade it")
