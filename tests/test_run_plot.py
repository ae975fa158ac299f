"""sim.Run.plot: a run's velocity space-time map, in the run's own units."""

import warnings

import matplotlib
import numpy as np
import pytest

import sim

matplotlib.use("Agg")
import matplotlib.pyplot as plt


@pytest.fixture
def hertz30():
    chain = sim.Chain.uniform(30, 2.5)
    return sim.simulate(chain, sim.striker(chain, 0.5), rtol=1e-9, stop=sim.PulseReaches(20))


@pytest.fixture
def figure():
    fig, ax = plt.subplots()
    yield fig, ax
    plt.close(fig)


def drawn(ax):
    """The velocity image of ``ax`` (its one QuadMesh), as (times, beads)."""
    (mesh,) = [c for c in ax.collections if isinstance(c, matplotlib.collections.QuadMesh)]
    return mesh


def test_the_map_is_the_run_s_velocities_in_its_units_on_labelled_axes(hertz30, figure):
    fig, ax = figure
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert hertz30.plot(ax=ax, n_times=50) is ax
        fig.canvas.draw()   # the colour bar's ticks and labels rendered too
    t = np.linspace(0.0, hertz30.t_end, 50)
    mesh = drawn(ax)
    np.testing.assert_array_equal(np.asarray(mesh.get_array()).reshape(50, 30),
                                  hertz30.velocities(t).T)
    assert (mesh.norm.vmin, mesh.norm.vmax) == (-0.5, 0.5)   # the striker's speed at the ends
    assert ax.get_xlabel() == "bead index" and ax.get_ylabel() == "time (user units)"
    (bar,) = [other for other in fig.axes if other is not ax]
    assert bar.get_ylabel().startswith("velocity (user units); log scale")


def test_an_si_run_is_drawn_in_seconds_and_metres_per_second(figure):
    fig, ax = figure
    chain, state = sim.DISSERTATION_SI.scene("uniform", exponent=2.5, n_beads=30)
    run = sim.simulate(chain, state, stop=sim.PulseReaches(20))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        run.plot(ax=ax)
        fig.canvas.draw()
    assert ax.get_ylabel() == sim.time_axis(chain.units, run.t_end).label
    assert ax.get_ylabel() in ("time (ms)", "time (µs)")
    assert fig.axes[1].get_ylabel().startswith("velocity (m/s)")
    assert drawn(ax).norm.vmax == pytest.approx(sim.DISSERTATION_SI.striker_velocity)


def test_without_axes_it_draws_on_the_current_ones(hertz30, figure):
    _, ax = figure
    assert hertz30.plot() is ax is plt.gca()


def test_a_kept_run_draws_the_same_map(hertz30, tmp_path, figure):
    fig, ax = figure
    back = sim.load_run(hertz30.save(tmp_path / "run.npz"))
    other = fig.add_subplot(2, 1, 2)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        hertz30.plot(ax=ax)
        back.plot(ax=other)
        fig.canvas.draw()
    np.testing.assert_array_equal(drawn(other).get_array(), drawn(ax).get_array())


def test_a_run_without_dense_output_or_too_few_times_is_refused(hertz30, figure):
    chain = sim.Chain.uniform(10, 2.5)
    bare = sim.simulate(chain, sim.striker(chain, 1.0), rtol=1e-8, t_end=5.0, keep="none")
    with pytest.raises(ValueError, match="dense output"):
        bare.plot()
    with pytest.raises(ValueError, match="n_times must be an integer >= 2"):
        hertz30.plot(n_times=1)
