"""Regenerate the figures (``qp figures``): draw them, then write their index.

:func:`build` runs every module of :data:`paper_figures.FIGURES` (with a progress bar), and
:func:`write_index` writes ``index.html`` in the output folder: each figure with its two-line
caption and the key number it yields. A figure that fails is recorded with its error; the
others are still drawn.
"""

from __future__ import annotations

import html
import importlib
import time
import traceback
from pathlib import Path

from tqdm import tqdm

from paper_figures import FIGURES
from paper_figures.context import FigureContext
from sim.storage import package_version


def build(ctx: FigureContext, names=FIGURES, progress=True) -> list[dict]:
    """Draw the figures ``names`` into ``ctx.out``; one record per figure.

    Returns
    -------
    list of dict
        ``name``, ``caption``, ``key`` (the key number, or the error), ``ok``, ``seconds``.
    """
    records = []
    bar = tqdm(names, desc="figures", unit="fig", disable=not progress)
    for name in bar:
        bar.set_postfix_str(name)
        module = importlib.import_module(f"paper_figures.{name}")
        started = time.perf_counter()
        try:
            data = module.compute(ctx)
            ctx.save(module.plot(data), module.NAME)
            if hasattr(module, "animate"):
                module.animate(data, ctx.out / f"{module.NAME}.gif")
            key, ok = module.key(data), True
        except Exception as error:   # one broken figure must not cost the others
            key, ok = f"failed: {type(error).__name__}: {error}", False
            traceback.print_exc()
        records.append({"name": module.NAME, "caption": module.CAPTION, "key": key, "ok": ok,
                        "seconds": time.perf_counter() - started})
    return records


def write_index(records: list[dict], ctx: FigureContext) -> Path:
    """``index.html``: every figure with its caption and key number, on one page."""
    mode = "quick grids" if ctx.quick else "full grids"
    parts = ["<!doctype html><html><head><meta charset='utf-8'><title>Figures</title>",
             "<style>body{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em}"
             "figure{margin:2em 0;border-bottom:1px solid #ddd;padding-bottom:1em}"
             "img{max-width:100%}.key{font-weight:bold}.failed{color:#b00}</style></head><body>",
             f"<h1>Figures of the study programme</h1><p>{html.escape(mode)}, version "
             f"{html.escape(package_version())}, {time.strftime('%Y-%m-%d %H:%M')}.</p>"]
    for r in records:
        caption = "<br>".join(html.escape(line) for line in r["caption"].strip().splitlines())
        key_class = "key" if r["ok"] else "key failed"
        image = f"<img src='{r['name']}.png' alt='{r['name']}'>" if r["ok"] else ""
        parts.append(f"<figure id='{r['name']}'>{image}<figcaption><b>{r['name']}</b>: "
                     f"{caption}<br><span class='{key_class}'>{html.escape(str(r['key']))}"
                     f"</span> ({r['seconds']:.0f} s)</figcaption></figure>")
    parts.append("</body></html>")
    path = ctx.out / "index.html"
    path.write_text("\n".join(parts))
    return path
