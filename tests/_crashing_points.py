"""Point functions that kill or stall their worker (module level, so pools and Dask can
pickle them)."""

import faulthandler
import os
import signal
import time


def crash_once(*, x, marker=None):
    """One row; kills its own process with SIGSEGV the first time it runs at a ``marker``
    (a file, created just before: the next run finds it and succeeds)."""
    if marker is not None and not os.path.exists(marker):
        open(marker, "w").close()
        faulthandler.disable()   # no traceback dump: just die
        os.kill(os.getpid(), signal.SIGSEGV)
    return {"x": x, "square": float(x * x)}


def sleepy(*, x, delay=0.0):
    """One row, after ``delay`` seconds."""
    time.sleep(delay)
    return {"x": x, "square": float(x * x)}


def fails_while(*, x, cause):
    """One row; raises while the file ``cause`` exists."""
    if os.path.exists(cause):
        raise RuntimeError(f"{cause} is there")
    return {"x": x, "square": float(x * x)}
