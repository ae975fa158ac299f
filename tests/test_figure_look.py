"""The automated look: each rule catches what it names, and every figure passes it in quick mode."""

import matplotlib.pyplot as plt
import pytest

from paper_figures import FIGURE_CLAIMS, FIGURES
from paper_figures.build import build, write_index
from paper_figures.context import FigureContext, subplots
from paper_figures.look import look_problems, notation_problem
from paper_figures.style import COLUMN, TEXT
from studies.claims import CLAIMS


@pytest.fixture
def clean():
    """A labelled one-panel figure, one column wide: nothing to find."""
    fig, ax = subplots(None, 1, 1, width=COLUMN, aspect=0.7)
    ax.plot([0, 1], [0, 1], marker="o")
    ax.set(xlabel="bead index", ylabel=r"$v/v_0$", title="a clean panel")
    yield fig, ax
    plt.close(fig)


def test_a_clean_figure_has_no_problems(clean):
    assert look_problems(clean[0]) == []


def test_overlapping_texts_are_found(clean):
    fig, ax = clean
    ax.text(0.5, 0.5, "first label", transform=ax.transAxes)
    ax.text(0.52, 0.5, "second label", transform=ax.transAxes)
    assert any("overlap" in p and "first label" in p for p in look_problems(fig))


def test_text_cut_by_the_edge_is_found(clean):
    fig, ax = clean
    ax.text(1.3, 0.5, "beyond the edge", transform=ax.transAxes)
    assert any("cut by the figure's edge" in p for p in look_problems(fig))


def test_an_axis_without_a_label_is_found(clean):
    fig, ax = clean
    ax.set_ylabel("")
    assert any("y axis has tick labels but no label" in p for p in look_problems(fig))


def test_a_colour_bar_without_a_label_is_found(clean):
    fig, ax = clean
    image = ax.imshow([[0, 1], [1, 0]])
    fig.colorbar(image, ax=ax)
    assert any("no label" in p for p in look_problems(fig))


def test_an_error_as_a_title_is_found(clean):
    fig, ax = clean
    ax.set_title("fit failed: RuntimeError")
    assert any("reports an error" in p for p in look_problems(fig))


def test_small_fonts_and_a_width_off_the_page_are_found(clean):
    fig, ax = clean
    ax.text(0.1, 0.9, "tiny", fontsize=5, transform=ax.transAxes)
    fig.set_size_inches(5.0, 3.0)
    problems = look_problems(fig)
    assert any("5.0 pt" in p for p in problems)
    assert any("5.00 in wide" in p for p in problems)


def test_the_page_widths_are_the_only_widths():
    with pytest.raises(ValueError, match="width must be COLUMN"):
        subplots(None, 1, 1, width=5.0)
    fig, _ = subplots(None, 1, 2, width=TEXT, aspect=0.4)
    assert tuple(fig.get_size_inches()) == pytest.approx((6.5, 2.6))
    plt.close(fig)


def test_every_claimed_figure_names_claims_that_exist():
    for name, claims in FIGURE_CLAIMS.items():
        assert name in FIGURES
        assert claims and all(c in CLAIMS for c in claims), name


@pytest.mark.slow
def test_every_figure_in_quick_mode_passes_the_look_and_writes_pdf_and_png(tmp_path):
    ctx = FigureContext(tmp_path / "out", quick=True, tables=tmp_path / "tables")
    records = build(ctx, FIGURES, progress=False)
    failed = {r["name"]: r["key"] for r in records if not r["ok"]}
    assert not failed
    flawed = {r["name"]: r["look"] for r in records if r["look"]}
    assert not flawed
    for name in FIGURES:
        assert (ctx.out / f"{name}.pdf").stat().st_size > 5_000, name
        assert (ctx.out / f"{name}.png").stat().st_size > 20_000, name
    index = write_index(records, ctx).read_text()
    for name, claims in FIGURE_CLAIMS.items():
        record = next(r for r in records if r["name"] == name)
        assert {row["claim"] for row in record["claims"]} == set(claims), name
        assert all(f"<td>{claim}</td>" in index for claim in claims), name


@pytest.mark.parametrize("words, found", [
    ("gamma per bead", "spells out 'gamma'"), (r"$\gamma$ per bead", None),
    ("v_in", "sub- or superscript"), (r"$v_{\mathrm{in}}$", None), ("N/m^n", "sub- or superscript"),
    ("blanes_moan", "spells out 'blanes_moan'"), ("Blanes–Moan", None),
    (r"$\varepsilon = 0.04$", None), ("eps = 0.04", "spells out 'eps'"),
])
def test_notation_outside_the_house_notation_is_found(words, found):
    problem = notation_problem(words)
    assert (problem is None) if found is None else (found in problem)
