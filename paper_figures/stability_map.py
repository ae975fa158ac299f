"""Where every method fails: the stability map of the fast-engine study."""

from __future__ import annotations

from paper_figures.context import main_for
from studies import stability

NAME = "stability_map"
CAPTION = """Outcome of every method (rows: method and step or tolerance) on the hard cases (columns:
n → 2, n < 2, n = 5, precompression, mass ratios): ok, inaccurate (energy error above the bound) or failed."""


def draw(ctx) -> str:
    table = ctx.table("stability")
    stability.plot_map(table, ctx.out / f"{NAME}.png")
    counts = table["outcome"].value_counts()
    flagged = len(stability.inconsistent(table))
    return (f"{counts.get('ok', 0)} ok, {counts.get('inaccurate', 0)} inaccurate, "
            f"{counts.get('failed', 0)} failed cells; {flagged} failures returned unflagged")


if __name__ == "__main__":
    raise SystemExit(main_for(__name__))
