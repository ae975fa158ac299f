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


#: Narrow dips (centre, depth, half width) of :func:`dips`, and where it has its maxima.
DIPS = ((0.2137, 0.9, 0.004), (0.4821, 0.5, 0.01), (0.8113, 0.99, 0.006))


def dips(*, x):
    """A smooth profile with narrow Lorentzian dips at known places: one row."""
    y = 1.0 + 0.1 * x - sum(d / (1 + ((x - c) / w) ** 2) for c, d, w in DIPS)
    return {"x": x, "y": float(y), "y_err": 0.0, "above": float(np.tanh((x - 0.6180) / 0.003))}


def noisy_dips(*, x):
    """:func:`dips` measured with a known error (a deterministic draw per x), failing at
    x = 0.3 and everywhere strictly between 0.2 and 0.25 (around the first dip): one row."""
    if x == 0.3 or 0.2 < x < 0.25:
        raise RuntimeError("this point fails")
    err = 2e-3
    draw = np.random.default_rng(round(x * 1e6)).standard_normal()
    return {"x": x, "y": dips(x=x)["y"] + err * draw, "y_err": err}


def plateau(*, x):
    """A minimum whose bottom is flat over [0.4, 0.6] within its errors: one row."""
    err = 1e-3
    draw = np.random.default_rng(round(x * 1e6)).standard_normal()
    y = max(abs(x - 0.5) - 0.1, 0.0) + err * draw
    return {"x": x, "y": y, "y_err": err}
