"""Numba's on-disk cache of the kernels, kept consistent across the modules they span, and a
notice when a kernel has to be compiled.

Numba revalidates a cached function by the time stamp of its own source file only: a kernel
whose callee lives in another module (:func:`sim.window.advance` calls the splitting steps of
:mod:`sim.compiled`, which call :mod:`sim.power`) would load its old machine code after that
callee changed. Before the kernels load, :func:`refresh` removes the package's cache files
when the sources of the kernel modules differ from those the cache was written from (a hash
kept beside the cache files).

The first run of a kind (its force law, and which parts of the step loop it uses) after an
install or an edit of a kernel module compiles its kernels, for a few seconds, once; later
runs load them from the cache in a fraction of a second. :func:`compile_notice` says so on
standard error when, and only when, that compilation starts.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import sys
from pathlib import Path

from numba.core import event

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


class _Notice(event.Listener):
    """Prints ``message`` when a compilation starts outside any other (the first of a tree:
    its callees compile inside it), once."""

    def __init__(self, message):
        self.message, self.depth, self.said = message, 0, False

    def on_start(self, ev):
        if self.depth == 0 and not self.said:
            print(self.message, file=sys.stderr, flush=True)
            self.said = True
        self.depth += 1

    def on_end(self, ev):
        self.depth -= 1


@contextlib.contextmanager
def compile_notice(what: str):
    """Within the block, a kernel that numba has to compile (neither in memory nor in its
    cache) says so on standard error before it starts: ``sim: compiling {what} ...``.

    For the kernels whose compilation takes seconds (:func:`sim.window.advance`, about 5-10 s
    on 2 cores); a kernel loaded from the cache prints nothing.
    """
    message = f"sim: compiling {what}: once, some seconds (later runs load it from numba's cache)"
    with event.install_listener("numba:compile", _Notice(message)):
        yield
