"""What the study modules share for running many points."""

from __future__ import annotations


def progress(iterable, total, desc):
    """``tqdm`` progress if it is installed, else the iterable unchanged."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return iterable
    return tqdm(iterable, total=total, desc=desc, leave=False)
