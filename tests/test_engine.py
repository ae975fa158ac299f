"""The engine's contracts: methods agree, dense output, convergence order, status, observers."""

import itertools
import warnings

import numpy as np
import pytest

import sim


@pytest.fixture(scope="module")
def interface_reference():
    chain, state = sim.DISSERTATION_SI.scene("interface", n1=3.0, n2=2.5, at=10, n_beads=30)
    return chain, state, sim.simulate(chain, state, t_end=2e-3, rtol=1e-13)


@pytest.mark.parametrize("method", sorted(sim.ADAPTIVE_METHODS))
def test_all_methods_agree_on_one_scene(method, interface_reference):
    """Every scheme at rtol 1e-9 lands within 2e-7 striker speeds of a tight DOP853 run."""
    chain, state, ref = interface_reference
    run = sim.simulate(chain, state, t_end=2e-3, method=method, rtol=1e-9)
    assert run.t_end == 2e-3 and run.status is sim.Status.SUCCESS
    np.testing.assert_allclose(run.final_state.v / 0.11, ref.final_state.v / 0.11, rtol=0,
                               atol=2e-7)
    assert abs(run.energy_error_max) < 1e-6
    assert run.stats.n_steps > 0 and run.stats.n_fev > run.stats.n_steps
    if method in ("Radau", "BDF", "VODE"):  # LSODA may stay in its non-stiff Adams mode
        assert run.stats.n_jev > 0


@pytest.mark.parametrize("method", sorted(sim.ADAPTIVE_METHODS))
def test_dense_output_matches_step_end_points_and_is_continuous(method, hertz20):
    """At every step end the dense output returns the step's own values, bit for bit."""
    chain, state = hertz20
    seen = []
    run = sim.simulate(chain, state, t_end=15.0, method=method, rtol=1e-8,
                       observers=[lambda step: seen.append((step.t, step.velocities(),
                                                            step.compressions()))])
    times = run.step_times
    assert times[0] == 0.0 and times[-1] <= run.t_end
    np.testing.assert_array_equal(run.velocities(times[1:]), run.step_velocities()[:, 1:])
    for (t, v, c), t_step in zip(seen[:-1], times[1:], strict=False):
        assert t == t_step
        np.testing.assert_array_equal(run.velocities(t), v)   # live == stored
        np.testing.assert_array_equal(run.compressions(t), c)
    steps = list(run.steps())
    for before, after in itertools.pairwise(steps):
        np.testing.assert_array_equal(before.velocities(before.t), after.velocities(after.t_old))
    np.testing.assert_array_equal(run.velocities(run.t_end), run.final_state.v)


def test_dense_output_is_accurate_between_steps(hertz20):
    """Mid-step values of the quintic Hermite interpolant agree with a tight run to 5e-8.

    DOP853's 8th-order steps are long; the O(h^6) interpolant is then ~20x less accurate
    than the step ends (1.4e-9 here), which is what this bound allows.
    """
    chain, state = hertz20
    run = sim.simulate(chain, state, t_end=15.0, rtol=1e-10)
    ref = sim.simulate(chain, state, t_end=15.0, rtol=1e-13)
    t = run.step_times
    mid = 0.5 * (t[1:] + t[:-1])
    np.testing.assert_allclose(run.velocities(mid), ref.velocities(mid), rtol=0, atol=5e-8)
    np.testing.assert_allclose(run.compressions(mid), ref.compressions(mid), rtol=0, atol=5e-8)


@pytest.mark.parametrize("method, order, ks", [("RK45", 5, (80, 160, 320)),
                                                ("DOP853", 8, (40, 80, 160))])
def test_convergence_order_of_explicit_methods(method, order, ks):
    """Fixed steps on a gap-free (smooth) precompressed chain: error ~ h**order."""
    chain = sim.Chain.uniform(6, 2.5).precompressed(1.0)
    state = sim.State(np.zeros(6), 0.05 * np.random.default_rng(1).standard_normal(6))
    t_end = 10.0
    ref = sim.simulate(chain, state, t_end=t_end, rtol=1e-13, atol=1e-16)
    assert ref.compressions(np.linspace(0, t_end, 500)).min() > 0.1  # no contact opens
    errors = []
    for k in ks:
        h = t_end / k
        # a huge atol accepts every step, so the step size stays h
        run = sim.simulate(chain, state, t_end=t_end, method=method, rtol=0.5, atol=1e8,
                           first_step=h, max_step=h, energy_tol=1.0)
        assert run.stats.n_rejected == 0
        errors.append(np.max(np.abs(run.final_state.v - ref.final_state.v)))
    slope = -np.polyfit(np.log(ks), np.log(errors), 1)[0]
    assert slope == pytest.approx(order, abs=0.6)


def test_keep_none_gives_the_same_final_state_without_dense_output(hertz20):
    chain, state = hertz20
    dense = sim.simulate(chain, state, t_end=12.0)
    lean = sim.simulate(chain, state, t_end=12.0, keep="none")
    np.testing.assert_array_equal(lean.final_state.v, dense.final_state.v)
    assert lean.stats.n_steps == dense.stats.n_steps
    assert lean.energy_error == dense.energy_error
    with pytest.raises(ValueError, match="keep='dense'"):
        lean.velocities(1.0)


def test_pulse_reaches_stops_at_the_crossing(hertz20):
    chain, state = hertz20
    run = sim.simulate(chain, state, stop=sim.PulseReaches(12, fraction=0.5))
    v = np.abs(run.final_state.v)
    assert run.stop_reason is sim.StopReason.PULSE_REACHED and run.message == "pulse reached bead 12"
    assert v[12] == pytest.approx(0.5 * v.max(), rel=1e-9)
    earlier = np.abs(run.velocities(0.999 * run.t_end))
    assert earlier[12] < 0.5 * earlier.max()


def test_steady_state_means_no_overlap_and_separating_beads(hertz20):
    chain, state = hertz20
    run = sim.simulate(chain, state, stop=sim.SteadyState())
    assert run.stop_reason is sim.StopReason.STEADY_STATE
    assert np.all(run.compressions(run.t_end) <= 0)
    v = run.final_state.v
    assert np.all(np.diff(v) > -1e-5 * np.abs(v).max())
    # the striker end fragments: several beads rebound or stay behind the solitary wave
    assert v[0] < v[-1]


def test_t_end_is_honoured_even_when_vode_steps_past_it(hertz20):
    chain, state = hertz20
    run = sim.simulate(chain, state, t_end=7.3, method="VODE", rtol=1e-8)
    ref = sim.simulate(chain, state, t_end=7.3, rtol=1e-12)
    assert run.t_end == 7.3
    np.testing.assert_allclose(run.final_state.v, ref.final_state.v, atol=1e-5)
    np.testing.assert_array_equal(run.final_state.v, run.velocities(7.3))


def test_max_steps_raises_with_the_partial_run_attached(hertz20):
    chain, state = hertz20
    with pytest.raises(sim.SimulationError, match="raise max_steps") as info:
        sim.simulate(chain, state, t_end=1e3, max_steps=25)
    run = info.value.run
    assert run.status is sim.Status.MAX_STEPS and run.stats.n_steps == 25
    assert 0 < run.t_end < 1e3
    assert run.velocities(0.5 * run.t_end).shape == (20,)  # data so far stays reachable


def test_failed_step_is_reported_not_returned(hertz20):
    """Absurdly large forced steps: the solver gives up and says how to fix it."""
    chain, state = hertz20
    run = sim.simulate(chain, state, t_end=1e4, method="RK45", rtol=0.5, atol=1e8,
                       first_step=50.0, max_step=50.0, raise_on_failure=False)
    # the solver gives up, or the energy check stops the run as soon as it blows up
    assert run.status in (sim.Status.STEP_FAILED, sim.Status.UNSTABLE) and run.status.failed
    assert run.status.remedy in run.message and run.stats.n_steps < 100


def test_inaccurate_run_warns_and_says_so(hertz20):
    chain, state = hertz20
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        run = sim.simulate(chain, state, t_end=20.0, method="RK45", rtol=1e-2, energy_tol=1e-8)
    assert run.status is sim.Status.INACCURATE and not run.status.failed
    assert abs(run.energy_error_max) > 1e-8
    assert any(issubclass(w.category, sim.AccuracyWarning) for w in caught)
    assert "tighten rtol" in run.message


def test_observers_get_read_only_steps_and_lifecycle_calls(hertz20):
    chain, state = hertz20

    class Recorder:
        def __init__(self):
            self.calls = []

        def prepare(self, chain, state):
            self.calls.append("prepare")

        def update(self, step):
            self.calls.append(step.index)
            with pytest.raises(ValueError):
                step.new.v[0] = 1.0

        def conclude(self):
            self.calls.append("conclude")

    rec = Recorder()
    run = sim.simulate(chain, state, t_end=5.0, observers=[rec])
    assert rec.calls[0] == "prepare" and rec.calls[-1] == "conclude"
    assert rec.calls[1:-1] == list(range(1, run.stats.n_steps + 1))


@pytest.mark.parametrize("method", sorted(sim.ADAPTIVE_METHODS))
def test_every_method_runs_to_a_stop_rule_without_t_end(method, hertz20):
    chain, state = hertz20
    run = sim.simulate(chain, state, method=method, rtol=1e-8, stop=sim.PulseReaches(15))
    v = np.abs(run.final_state.v)
    assert run.status is sim.Status.SUCCESS and v[15] == pytest.approx(0.5 * v.max(), rel=1e-6)
