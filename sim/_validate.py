"""Argument checks shared by the public constructors.

Every check names the argument and says what was expected, so that a user reading the
message knows the fix without opening the source.
"""

from __future__ import annotations

import numbers

import numpy as np


def as_array(name, value, length, *, positive=False, nonnegative=False, greater=None):
    """Return ``value`` as a read-only float array of ``length`` entries.

    A scalar is broadcast to ``length``. Raises ValueError naming ``name`` when the length
    is wrong, an entry is NaN or infinite, or an entry violates the requested bound.
    """
    arr = np.array(value, dtype=float, copy=True)
    if arr.ndim == 0:
        arr = np.full(length, float(arr))
    if arr.ndim != 1 or arr.shape[0] != length:
        raise ValueError(
            f"{name} must be a scalar or have {length} entries; got shape {np.shape(value)}"
        )
    bad = ~np.isfinite(arr)
    if bad.any():
        raise ValueError(f"{name} must be finite; entry {int(np.argmax(bad))} is {arr[bad][0]}")
    if positive and (arr <= 0).any():
        i = int(np.argmax(arr <= 0))
        raise ValueError(f"{name} must be > 0; entry {i} is {arr[i]}")
    if nonnegative and (arr < 0).any():
        i = int(np.argmax(arr < 0))
        raise ValueError(f"{name} must be >= 0; entry {i} is {arr[i]}")
    if greater is not None and (arr <= greater).any():
        i = int(np.argmax(arr <= greater))
        raise ValueError(f"{name} must be > {greater}; entry {i} is {arr[i]}")
    arr.flags.writeable = False
    return arr


def as_float(name, value, *, positive=False, nonnegative=False):
    """Return ``value`` as a finite float, raising ValueError naming ``name`` otherwise."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a real number; got {value!r}")
    x = float(value)
    if not np.isfinite(x):
        raise ValueError(f"{name} must be finite; got {x}")
    if positive and x <= 0:
        raise ValueError(f"{name} must be > 0; got {x}")
    if nonnegative and x < 0:
        raise ValueError(f"{name} must be >= 0; got {x}")
    return x


def as_index(name, value, low, high):
    """Return ``value`` as an int with ``low <= value < high``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer; got {value!r}")
    i = int(value)
    if not low <= i < high:
        raise ValueError(f"{name} must satisfy {low} <= {name} < {high}; got {i}")
    return i
