"""An automated look at a drawn figure: what a reviewer would reject at a glance.

:func:`look_problems` draws a figure and lists what is wrong with it, in words:

- a figure that is not one column or the text width wide (:mod:`paper_figures.style`);
- text smaller than :data:`paper_figures.style.MIN_FONT` points;
- two texts that overlap (their extents on the canvas, as matplotlib draws them);
- text cut by the figure's edge;
- an axis with tick labels but no label (a colour bar's too);
- a title that reports an error instead of saying what is shown;
- notation outside the house notation: a symbol spelt out ("gamma", "eps", "n_mean"), a sub-
  or superscript outside mathtext ("v_in", "m^n"), or a code name ("blanes_moan").

``qp figures`` records the problems of each figure in its index, and the test suite renders
every figure in quick mode and requires none.
"""

from __future__ import annotations

import itertools
import re

from matplotlib.text import Text

from paper_figures.style import MIN_FONT, WIDTHS

#: Words of a title that reports a failure rather than a result.
ERROR_WORDS = re.compile(r"error|exception|traceback|failed|cannot|could not|nan\b", re.I)
#: Symbols spelt out, and code names, that a figure's text must not use (mathtext and the
#: house names of :mod:`paper_figures.style` instead).
SPELT_OUT = re.compile(r"(?<![\\\w])(gamma|eps|epsilon|sigma|alpha|n_mean|n_imp|fit_pivot|"
                       r"blanes_moan|pefrl|verlet)(?!\w)")
#: Mathtext spans, whose sub- and superscripts are the house notation.
MATHTEXT = re.compile(r"(?<!\\)\$.*?(?<!\\)\$")
#: Overlaps and overhangs smaller than this (pixels at 100 dpi) are rounding, not problems.
TOLERANCE = 1.0


def _shown_tick_labels(axis):
    """The tick labels of ``axis`` that are drawn: non-empty, visible, within the view."""
    low, high = sorted(axis.get_view_interval())
    labels = []
    for locations, texts in ((axis.get_majorticklocs(), axis.get_majorticklabels()),
                             (axis.get_minorticklocs(), axis.get_minorticklabels())):
        for location, text in zip(locations, texts, strict=False):
            inside = low - 1e-9 * abs(high - low) <= location <= high + 1e-9 * abs(high - low)
            if inside and text.get_visible() and text.get_text().strip():
                labels.append(text)
    return labels


def _texts(fig):
    """Every text the figure draws: tick labels in view, and every other visible text."""
    ticks, shown = set(), []
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            ticks.update(map(id, axis.get_majorticklabels() + axis.get_minorticklabels()))
            if ax.get_visible() and ax.axison:
                shown += _shown_tick_labels(axis)
    for text in fig.findobj(Text):
        if id(text) in ticks or not text.get_visible() or not text.get_text().strip():
            continue
        if text.axes is not None and not text.axes.get_visible():
            continue
        shown.append(text)
    return shown


def _name(text) -> str:
    words = text.get_text().strip().replace("\n", " ")
    return repr(words if len(words) <= 40 else words[:37] + "...")


def notation_problem(words: str) -> str | None:
    """What in ``words`` (one text of a figure) breaks the house notation, or None."""
    plain = MATHTEXT.sub(" ", words)
    spelt = SPELT_OUT.search(plain)
    if spelt:
        return f"spells out {spelt.group(1)!r}"
    if re.search(r"\w[_^][\w({]", plain):
        return "has a sub- or superscript outside mathtext"
    return None


def _axis_has_ticks_but_no_label(ax, axis) -> bool:
    return bool(_shown_tick_labels(axis)) and not axis.get_label().get_text().strip()


def look_problems(fig) -> list[str]:
    """What is wrong with how ``fig`` looks, one sentence per problem (empty: nothing).

    The figure is drawn on its canvas first, so that every extent is the one printed.
    """
    problems = []
    width = fig.get_size_inches()[0]
    if not any(abs(width - w) < 0.01 for w in WIDTHS):
        problems.append(f"the figure is {width:.2f} in wide, not one of {WIDTHS} in")
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    edge = fig.bbox
    texts = _texts(fig)
    boxes = []
    for text in texts:
        if text.get_fontsize() < MIN_FONT - 1e-9:
            problems.append(f"text {_name(text)} is {text.get_fontsize():.1f} pt, below "
                            f"{MIN_FONT:g} pt")
        notation = notation_problem(text.get_text())
        if notation:
            problems.append(f"text {_name(text)} {notation}")
        box = text.get_window_extent(renderer)
        boxes.append(box)
        scale = fig.dpi / 100.0 * TOLERANCE
        if (box.x0 < edge.x0 - scale or box.y0 < edge.y0 - scale or box.x1 > edge.x1 + scale
                or box.y1 > edge.y1 + scale):
            problems.append(f"text {_name(text)} is cut by the figure's edge")
    tolerance = fig.dpi / 100.0 * TOLERANCE
    for (a, box_a), (b, box_b) in itertools.combinations(zip(texts, boxes, strict=True), 2):
        overlap_x = min(box_a.x1, box_b.x1) - max(box_a.x0, box_b.x0)
        overlap_y = min(box_a.y1, box_b.y1) - max(box_a.y0, box_b.y0)
        if overlap_x > tolerance and overlap_y > tolerance:
            problems.append(f"texts {_name(a)} and {_name(b)} overlap")
    for k, ax in enumerate(fig.axes):
        if not (ax.get_visible() and ax.axison):
            continue
        for letter, axis in (("x", ax.xaxis), ("y", ax.yaxis)):
            if _axis_has_ticks_but_no_label(ax, axis):
                problems.append(f"axes {k} ({ax.get_title() or ax.get_label() or 'untitled'}): "
                                f"the {letter} axis has tick labels but no label")
        for loc in ("left", "center", "right"):
            if ERROR_WORDS.search(ax.get_title(loc=loc)):
                problems.append(f"axes {k}: the title {ax.get_title(loc=loc)!r} reports an error")
    if ERROR_WORDS.search(fig.get_suptitle()):
        problems.append(f"the figure's title {fig.get_suptitle()!r} reports an error")
    return list(dict.fromkeys(problems))


def assert_looks_right(fig, name: str = "figure") -> None:
    """Raise ``AssertionError`` listing :func:`look_problems` of ``fig``, if any."""
    problems = look_problems(fig)
    if problems:
        raise AssertionError(f"{name}: " + "; ".join(problems))

