"""Point functions for the sweep tests (module level, so processes and Dask can pickle them)."""

import time

import numpy as np


def square(*, x, log=None, delay=0.0):
    """One row; appends ``x`` to ``log`` (a file) when it starts, to count the calls."""
    if log is not None:
        with open(log, "a") as f:
            f.write(f"{x}\n")
    time.sleep(delay)
    if x == 3:
        raise ZeroDivisionError("three is not allowed")
    return {"x": x, "square": float(np.float64(x) ** 2)}
