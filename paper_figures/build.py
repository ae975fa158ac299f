"""Regenerate the figures (``qp figures``): draw them, then write their index.

:func:`build` runs every module of :data:`paper_figures.FIGURES` (with a progress bar), and
:func:`write_index` writes ``index.html`` in the output folder: each figure with its two-line
caption, the key number it yields, the claims it answers with their verdicts
(:data:`paper_figures.FIGURE_CLAIMS`, from the studies' tables) and what the automated look
(:func:`paper_figures.look.look_problems`) found wrong with it. A figure that fails is
recorded with its error; the others are still drawn.
"""

from __future__ import annotations

import html
import importlib
import time
import traceback
from pathlib import Path

from tqdm import tqdm

from paper_figures import FIGURE_CLAIMS, FIGURES
from paper_figures.context import FigureContext
from paper_figures.look import look_problems
from sim.storage import package_version
from studies.claims import CLAIMS
from studies.programme import STUDIES


def build(ctx: FigureContext, names=FIGURES, progress=True) -> list[dict]:
    """Draw the figures ``names`` into ``ctx.out``; one record per figure.

    Returns
    -------
    list of dict
        ``name``, ``caption``, ``key`` (the key number, or the error), ``ok``, ``look``
        (the problems the automated look found, a list of sentences), ``claims`` (the rows
        of :func:`answered_claims`), ``seconds``.
    """
    records, answers = [], {}   # each study's claims, answered once for all its figures
    bar = tqdm(names, desc="figures", unit="fig", disable=not progress)
    for name in bar:
        bar.set_postfix_str(name)
        module = importlib.import_module(f"paper_figures.{name}")
        started = time.perf_counter()
        look, claims = [], []
        try:
            data = module.compute(ctx)
            fig = module.plot(data)
            look = look_problems(fig)
            ctx.save(fig, module.NAME)
            if hasattr(module, "animate"):
                module.animate(data, ctx.out / f"{module.NAME}.gif")
            key, ok = module.key(data), True
            claims = answered_claims(ctx, FIGURE_CLAIMS.get(name, ()), answers)
        except Exception as error:   # one broken figure must not cost the others
            key, ok = f"failed: {type(error).__name__}: {error}", False
            traceback.print_exc()
        records.append({"name": module.NAME, "caption": module.CAPTION, "key": key, "ok": ok,
                        "look": look, "claims": claims, "seconds": time.perf_counter() - started})
    return records


def answered_claims(ctx: FigureContext, ids, answers=None) -> list[dict]:
    """The claims ``ids`` as their studies answer them from ``ctx``'s tables (computed there
    if missing), one row of :data:`studies.claims.COLUMNS` each; a quick table's rows say so
    in their note. ``answers`` (study name -> its claims table), if given, keeps each study's
    answers for the next call: the interface study's take seconds (a bootstrap)."""
    answers = {} if answers is None else answers
    wanted = {}
    for claim in ids:
        wanted.setdefault(CLAIMS[claim][0], []).append(claim)
    rows = []
    for study, claims in wanted.items():
        if study not in answers:
            answers[study] = importlib.import_module(STUDIES[study]).STUDY.claims(ctx.table(study))
        table = answers[study]
        for row in table[table["claim"].isin(claims)].to_dict("records"):
            if ctx.quick:
                row["note"] = f"quick grid; {row['note']}" if row["note"] else "quick grid"
            rows.append(row)
    return rows


def _claims_html(rows) -> str:
    """The claims a figure answers, as a small table."""
    if not rows:
        return ""
    lines = ["<table class='claims'><tr><th>claim</th><th>verdict</th><th>measured</th>"
             "<th>claimed</th><th>statement</th></tr>"]
    for r in rows:
        value = "" if r["value"] != r["value"] else f"{r['value']:.4g}"
        if value and r["low"] == r["low"]:
            value += f" [{r['low']:.4g}, {r['high']:.4g}]"
        measured = f"{html.escape(r['quantity'])}: {value}" if value else html.escape(r["quantity"])
        note = f"<br><i>{html.escape(r['note'])}</i>" if r["note"] else ""
        verdict = r["verdict"].replace(" ", "-")
        lines.append(f"<tr><td>{r['claim']}</td><td class='{verdict}'>{r['verdict']}</td>"
                     f"<td>{measured}{note}</td><td>{html.escape(r['expected'])}</td>"
                     f"<td>{html.escape(r['statement'])}</td></tr>")
    return "".join(lines) + "</table>"


def write_index(records: list[dict], ctx: FigureContext) -> Path:
    """``index.html``: every figure with its caption, key number, the claims it answers and
    what the automated look found, on one page."""
    mode = "quick grids" if ctx.quick else "full grids"
    parts = ["<!doctype html><html><head><meta charset='utf-8'><title>Figures</title>",
             "<style>body{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em}"
             "figure{margin:2em 0;border-bottom:1px solid #ddd;padding-bottom:1em}"
             "img{max-width:100%}.key{font-weight:bold}.failed{color:#b00}"
             ".claims{border-collapse:collapse;font-size:90%;margin-top:.5em}"
             ".claims td,.claims th{border:1px solid #ccc;padding:2px 6px;vertical-align:top}"
             ".reproduced{color:#0072B2}.differs{color:#E69F00}.refuted{color:#D55E00}"
             ".not-measured{color:#777}.look{color:#b00}</style></head><body>",
             f"<h1>Figures of the study programme</h1><p>{html.escape(mode)}, version "
             f"{html.escape(package_version())}, {time.strftime('%Y-%m-%d %H:%M')}.</p>"]
    for r in records:
        caption = "<br>".join(html.escape(line) for line in r["caption"].strip().splitlines())
        key_class = "key" if r["ok"] else "key failed"
        image = (f"<a href='{r['name']}.pdf'><img src='{r['name']}.png' alt='{r['name']}'></a>"
                 if r["ok"] else "")
        look = "".join(f"<br><span class='look'>look: {html.escape(p)}</span>"
                       for p in r.get("look", ()))
        parts.append(f"<figure id='{r['name']}'>{image}<figcaption><b>{r['name']}</b>: "
                     f"{caption}<br><span class='{key_class}'>{html.escape(str(r['key']))}"
                     f"</span> ({r['seconds']:.0f} s){look}{_claims_html(r.get('claims', ()))}"
                     f"</figcaption></figure>")
    parts.append("</body></html>")
    path = ctx.out / "index.html"
    path.write_text("\n".join(parts))
    return path
