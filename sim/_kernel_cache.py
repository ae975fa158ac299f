"""Numba's on-disk cache of the kernels, kept consistent across the modules they span.

Numba revalidates a cached function by the time stamp of its own source file only: a kernel
whose callee lives in another module (:func:`sim.window.advance` calls the splitting steps of
:mod:`sim.compiled`, which call :mod:`sim.power`) would load its old machine code after that
callee changed. Before the kernels load, :func:`refresh` removes the package's cache files
when the sources of the kernel modules differ from those the cache was written from (a hash
kept beside the cache files).
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

#: The modules whose compiled functions call one another.
KERNEL_MODULES = ("compiled.py", "power.py", "window.py")


def refresh(folder: Path = Path(__file__).parent) -> bool:
    """Remove the cached kernels of ``folder`` if its kernel modules changed; whether it did.

    A folder that cannot be written (a read-only install, where numba keeps its cache in the
    user's cache folder instead, keyed by each file) is left alone.
    """
    digest = hashlib.sha256(b"".join((folder / name).read_bytes()
                                     for name in KERNEL_MODULES)).hexdigest()
    cache = folder / "__pycache__"
    stamp = cache / "kernels.sha256"
    try:
        if stamp.read_text() == digest:
            return False
    except OSError:
        pass
    try:
        cache.mkdir(exist_ok=True)
        for path in list(cache.glob("*.nbi")) + list(cache.glob("*.nbc")):
            path.unlink(missing_ok=True)
        partial = stamp.with_suffix(f".{os.getpid()}.tmp")
        partial.write_text(digest)
        partial.replace(stamp)
    except OSError:
        return False
    return True
