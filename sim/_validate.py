"""Argument checks shared by the public constructors.

Every check names the argument and says what was expected, so that a user reading the
message knows the fix without opening the source.
"""

from __future__ import annotations

import functools
import numbers
import os

import numpy as np

#: Memory a run takes per bead at the least (bytes): measured peaks of keep="none" runs of 2e6
#: beads were 230 (Blanes-Moan), 480 (DOP853) and 1470 (BDF).
RUN_BYTES_PER_BEAD = 230


def _show(value, limit=60) -> str:
    """``repr(value)``, shortened when long (a 400-digit integer, a long list)."""
    text = repr(value)
    if len(text) > limit:
        text = f"{text[:limit // 2]}...{text[-10:]} ({len(text)} characters)"
    return text


def as_real_array(name, value):
    """Return ``value`` as a new float ndarray of any shape, checking that it holds reals.

    Raises ValueError naming ``name`` for ragged nesting, strings, booleans, complex numbers,
    None and other non-real entries, and integers too large for a float (``10**400``), instead
    of numpy's bare TypeError or OverflowError.
    """
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError, OverflowError) as exc:  # ragged nesting, odd sequences
        raise ValueError(f"{name} must be a real number or a regular (not ragged) array of real "
                         f"numbers; got {_show(value)}") from exc
    if raw.dtype.kind == "O":
        for index, x in np.ndenumerate(raw):
            where = f"entry {index[0] if len(index) == 1 else index} is " if raw.ndim else "got "
            if isinstance(x, bool | np.bool_) or not isinstance(x, numbers.Real):
                raise ValueError(f"{name} must hold real numbers; {where}{_show(x)}")
            try:
                float(x)
            except OverflowError as exc:
                raise ValueError(f"{name} must hold finite real numbers; {where}{_show(x)}, "
                                 f"too large for a float") from exc
    elif raw.dtype.kind not in "iuf":
        kinds = {"b": "booleans", "c": "complex numbers", "U": "strings", "S": "bytes"}
        what = kinds.get(raw.dtype.kind, f"dtype {raw.dtype}")
        raise ValueError(f"{name} must hold real numbers, not {what}; got {_show(value)}")
    return raw.astype(float)  # always a copy


def as_array(name, value, length, *, positive=False, nonnegative=False, greater=None):
    """Return ``value`` as a read-only float array of ``length`` entries.

    A scalar is broadcast to ``length``. Raises ValueError naming ``name`` when an entry is
    not a real number (:func:`as_real_array`), the length is wrong, an entry is NaN or
    infinite, or an entry violates the requested bound.
    """
    arr = as_real_array(name, value)
    if arr.ndim == 0:
        arr = np.full(length, float(arr))
    if arr.ndim != 1 or arr.shape[0] != length:
        raise ValueError(
            f"{name} must be a scalar or have {length} entries; got shape {np.shape(arr)}"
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
        raise ValueError(f"{name} must be a real number; got {_show(value)}")
    try:
        x = float(value)
    except OverflowError as exc:  # an int (or Fraction) beyond the float range: 10**400
        raise ValueError(f"{name} must be a finite real number; got {_show(value)}, "
                         f"too large for a float") from exc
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
        raise ValueError(f"{name} must be an integer; got {_show(value)}")
    i = int(value)
    if not low <= i < high:
        raise ValueError(f"{name} must satisfy {low} <= {name} < {high}; got {i}")
    return i


@functools.cache
def physical_memory() -> float:
    """This machine's physical memory in bytes (``inf`` where the system does not say)."""
    try:
        return float(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return float("inf")


def check_bead_count(n_beads: int) -> int:
    """``n_beads``, or MemoryError when no run of that many beads fits in this machine."""
    need = n_beads * RUN_BYTES_PER_BEAD
    if need > physical_memory():
        need = float(need) if need < 1e300 else float("inf")   # 10**400 beads: no float holds it
        raise MemoryError(f"a chain of {_show(n_beads)} beads needs at least {need / 1e9:.3g} GB to "
                          f"simulate ({RUN_BYTES_PER_BEAD} bytes a bead), more than this "
                          f"machine's {physical_memory() / 1e9:.3g} GB: use fewer beads")
    return n_beads
