"""paper_figures: a figure script in quick mode writes a real PNG, and the index shows it."""

import matplotlib.image
import numpy as np
import pytest

from paper_figures import FIGURES
from paper_figures.build import build, write_index
from paper_figures.context import FigureContext


def _looks_like_a_figure(path):
    assert path.exists() and path.stat().st_size > 20_000
    image = matplotlib.image.imread(path)
    height, width = image.shape[:2]
    assert width >= 600 and height >= 300
    # not blank: a good share of the pixels is not background
    grey = image[..., :3].mean(axis=2)
    assert np.mean(grey < 0.9) > 0.02


def test_one_figure_in_quick_mode_writes_its_png_and_index_entry(tmp_path):
    ctx = FigureContext(tmp_path / "out", quick=True, tables=tmp_path / "tables")
    records = build(ctx, ["force_law"], progress=False)
    assert [r["ok"] for r in records] == [True]
    _looks_like_a_figure(ctx.out / "force_law.png")
    assert "N" in records[0]["key"]   # the key number comes with its unit
    index = write_index(records, ctx).read_text()
    assert "force_law.png" in index and records[0]["caption"].splitlines()[0][:40] in index


def test_a_failing_figure_is_reported_and_does_not_stop_the_others(tmp_path, monkeypatch):
    import paper_figures.force_law as force_law

    ctx = FigureContext(tmp_path / "out", quick=True, tables=tmp_path / "tables")
    monkeypatch.setattr(force_law, "compute", lambda ctx: 1 / 0)
    records = build(ctx, ["force_law"], progress=False)
    assert records[0]["ok"] is False and "ZeroDivisionError" in records[0]["key"]
    assert "failed" in write_index(records, ctx).read_text()


def test_every_registered_figure_has_its_name_caption_and_compute_plot_key():
    import importlib

    for name in FIGURES:
        module = importlib.import_module(f"paper_figures.{name}")
        assert module.NAME == name
        assert len(module.CAPTION.strip().splitlines()) == 2, name
        assert all(callable(getattr(module, f, None)) for f in ("compute", "plot", "key")), name
        assert not hasattr(module, "draw"), f"{name}: draw is compute, plot and key"


def test_a_figure_draws_on_the_axes_it_is_given(tmp_path):
    import matplotlib.pyplot as plt

    import paper_figures.force_law as force_law

    data = force_law.compute(FigureContext(tmp_path, quick=True, tables=tmp_path))
    fig, axes = plt.subplots(1, 2)
    try:
        assert force_law.plot(data, axes) is fig
        assert all(len(ax.lines) == len(force_law.EXPONENTS) + (ax is axes[1]) for ax in axes)
    finally:
        plt.close(fig)


def test_an_unknown_study_table_is_refused_with_the_choices(tmp_path):
    ctx = FigureContext(tmp_path, quick=True, tables=tmp_path)
    with pytest.raises(ValueError, match="study must be one of"):
        ctx.table("nonsense")


@pytest.mark.parametrize("si", [False, True])
def test_timeline_events_sit_on_their_space_time_diagram_in_any_unit_system(si):
    # the map and the event markers take their times from the same axis: an event at time t
    # is drawn at the height where the map shows time t, in user units as in seconds
    import matplotlib.pyplot as plt

    import quasiparticle as qp
    import sim

    if si:
        chain, state = sim.DISSERTATION_SI.scene("interface", n1=3.0, n2=2.5, at=15, n_beads=40)
    else:
        chain = sim.Chain.interface(3.0, 2.5, at=15, n_beads=40)
        state = sim.striker(chain, 1.0)
    gaps = qp.GapEvents()
    run = sim.simulate(chain, state, stop=sim.PulseReaches(30), observers=[gaps])
    fig, ax = plt.subplots()
    try:
        qp.plot_timeline(run, gaps.events, ax=ax, kinds=("gap_open",))
        mesh = next(c for c in ax.collections if hasattr(c, "get_coordinates"))
        heights = mesh.get_coordinates()[:, 0, 1]   # the map's rows: the sampled times
        drawn = next(c for c in ax.collections if c is not mesh).get_offsets()[:, 1]
        axis = sim.time_axis(chain.units, run.t_end)
        np.testing.assert_allclose(drawn, axis(gaps.events.query("kind == 'gap_open'")["t"]))
        assert heights.min() <= drawn.min() and drawn.max() <= heights.max()
        np.testing.assert_allclose(heights.max(), axis(run.t_end), rtol=1e-2)
        assert ax.get_ylabel() == ("time (ms)" if si else "time (user units)")
    finally:
        plt.close(fig)
