"""What the study modules share for running many points."""

from __future__ import annotations


def progress(iterable, total, desc):
    """``tqdm`` progress if it is installed, else the iterable unchanged."""
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return iterable
    return tqdm(iterable, total=total, desc=desc, leave=False)


def save_figure(fig, path):
    """Write ``fig`` as a PNG at ``path`` (creating its folder), close it, return the Path."""
    from pathlib import Path

    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
