"""The event-driven active window and probes: the same answer as the full chain, for less."""

import numpy as np
import pytest

import sim
from sim.auto import AUTO_SUBSTEPS


def traversal(scene_name, per_bead=20, **options):
    """A scene's fixed-step run with and without the window, and a tight reference."""
    s = sim.scene(scene_name)
    ref = sim.simulate(s.chain, s.state, method="DOP853", rtol=1e-11, stop=s.stop, keep="none")
    dt = ref.t_end / s.stop.bead / per_bead
    runs = {window: sim.simulate(s.chain, s.state, ref.t_end, method="blanes_moan", dt=dt,
                                 keep="none", window=window, energy_tol=1e-3, **options)
            for window in (True, False)}
    return s, ref, runs


@pytest.mark.parametrize("scene_name, per_bead", [("interface-down", 20), ("interface-up", 20),
                                                  ("impurity", 90)])
def test_window_agrees_with_the_full_chain_far_below_the_scheme_error(scene_name, per_bead):
    s, ref, runs = traversal(scene_name, per_bead)
    v0 = np.max(np.abs(s.state.v))
    win, full = runs[True].final_state, runs[False].final_state
    scheme_error = np.max(np.abs(full.v - ref.final_state.v)) / v0
    difference = np.max(np.abs(win.v - full.v)) / v0
    assert difference < 1e-3 * scheme_error
    assert np.max(np.abs(win.u - full.u)) < 1e-6 * np.max(np.abs(full.u))
    assert runs[True].stats.window_mean < 0.5 * s.chain.n_beads
    assert runs[False].stats.window_mean == s.chain.n_beads
    assert abs(runs[True].energy_error_max - runs[False].energy_error_max) < 1e-9


def test_window_on_a_disordered_chain():
    chain = sim.DISSERTATION_SI.chain("disordered", n_mean=2.5, epsilon=0.04, seed=1, n_beads=120)
    state = sim.DISSERTATION_SI.striker(chain)
    ref = sim.simulate(chain, state, method="DOP853", rtol=1e-11, stop=sim.PulseReaches(110),
                       keep="none")
    dt = ref.t_end / 110 / 20
    runs = {w: sim.simulate(chain, state, ref.t_end, method="blanes_moan", dt=dt, keep="none",
                            window=w, energy_tol=1e-3) for w in (True, False)}
    v0 = np.max(np.abs(state.v))
    scheme_error = np.max(np.abs(runs[False].final_state.v - ref.final_state.v)) / v0
    difference = np.max(np.abs(runs[True].final_state.v - runs[False].final_state.v)) / v0
    assert difference < 1e-2 * scheme_error
    assert runs[True].stats.window_mean < runs[False].stats.window_mean


def test_window_on_a_hertz_traversal_is_a_few_beads_and_independent_of_n():
    widths = {}
    for n in (150, 1500):
        chain, state = sim.DISSERTATION_SI.scene("uniform", exponent=2.5, n_beads=n)
        probe = sim.Probe(beads=[n - 20])
        t_per_bead = 1.8e-5   # s, the steel Hertz pulse at 0.11 m/s
        run = sim.simulate(chain, state, (n - 10) * t_per_bead, method="blanes_moan",
                           dt=t_per_bead / 10, keep="none", observers=[probe], energy_tol=1e-4)
        assert run.status is sim.Status.SUCCESS and run.energy_error_max < 1e-5
        assert probe.crossing(n - 20, 0.05) > 0   # the pulse got there
        widths[n] = run.stats.window_mean
        assert run.stats.window_widest < 20
    assert widths[1500] == pytest.approx(widths[150], rel=0.05)


def test_coasting_beads_collide_exactly_as_in_the_full_chain():
    # the pulse leaves at the free end (beads fly off, coasting) and reflects off a wall
    for chain in (sim.Chain.uniform(40, 2.5),
                  sim.Chain.uniform(40, 2.5).with_walls(right=sim.Wall(2.5, 1.0))):
        state = sim.striker(chain, 1.0)
        runs = {w: sim.simulate(chain, state, 120.0, method="blanes_moan", dt=0.02, keep="none",
                                window=w, energy_tol=1e-3) for w in (True, False)}
        a, b = runs[True].final_state, runs[False].final_state
        assert np.max(np.abs(a.v - b.v)) < 1e-7
        assert np.max(np.abs(a.u - b.u)) < 1e-6
        assert runs[True].stats.window_mean < 40


def test_per_step_observers_see_the_same_run_as_the_fast_path():
    chain = sim.Chain.uniform(60, 2.5)
    state = sim.striker(chain, 1.0)
    fast, slow = sim.Probe(beads=[10, 40]), sim.Probe(beads=[10, 40])
    seen = []
    run_fast = sim.simulate(chain, state, 50.0, method="pefrl", dt=0.05, keep="none",
                            observers=[fast], energy_tol=1e-3)
    run_slow = sim.simulate(chain, state, 50.0, method="pefrl", dt=0.05, energy_tol=1e-3,
                            observers=[slow, lambda step: seen.append(step.t)])
    assert len(seen) == run_slow.stats.n_steps == run_fast.stats.n_steps
    step_ends = np.isin(slow.t, fast.t)
    assert step_ends.sum() == fast.t.size
    np.testing.assert_allclose(slow.v[step_ends], fast.v, rtol=0, atol=1e-12)
    np.testing.assert_allclose(slow.a[step_ends], fast.a, rtol=0, atol=1e-9)
    np.testing.assert_allclose(run_fast.final_state.v, run_slow.final_state.v, atol=1e-12)
    # a snapshot lands a step on its time; the dense output of the other run agrees there
    at = sim.Probe(times=[20.0])
    sim.simulate(chain, state, 50.0, method="pefrl", dt=0.05, keep="none", observers=[at],
                 energy_tol=1e-3)
    np.testing.assert_allclose(run_slow.velocities(20.0), at.snapshots[20.0].v, atol=1e-6)


def test_probe_crossing_on_an_adaptive_run_matches_the_stop_rule():
    chain = sim.Chain.uniform(40, 2.5)
    state = sim.striker(chain, 1.0)
    level = 0.3
    probe = sim.Probe(beads=[30])
    run = sim.simulate(chain, state, 60.0, method="DOP853", rtol=1e-10, observers=[probe])
    t_cross = probe.crossing(30, level)
    assert abs(run.velocities(t_cross)[30]) == pytest.approx(level, rel=1e-7)
    assert np.isnan(probe.crossing(30, 10.0))
    with pytest.raises(ValueError, match="not probed"):
        probe.crossing(5, level)


def test_probe_crossing_on_known_samples_converges_at_sixth_order():
    # v = sin t crosses 1/2 at pi/6, placed mid-interval so that halving h is all that changes
    errors = []
    for h in (0.2, 0.1):
        probe = sim.Probe(beads=[0])
        probe.prepare(sim.Chain.uniform(2, 2.5), None)
        t = np.pi / 6 + (np.arange(-2, 3) + 0.5) * h
        probe.record(t, np.sin(t), np.cos(t), -np.sin(t))
        errors.append(abs(probe.crossing(0, 0.5) - np.pi / 6))
    assert errors[1] < 1e-8 and 2**5.5 < errors[0] / errors[1] < 2**6.5


def test_probe_interpolation_converges_and_gives_the_derivative():
    errors = []
    for h in (0.2, 0.1):
        probe = sim.Probe(beads=[0])
        probe.prepare(sim.Chain.uniform(2, 2.5), None)
        t = np.arange(0.0, 2.0 + h / 2, h)
        probe.record(t, np.sin(t), np.cos(t), -np.sin(t))
        at = np.array([0.33, 1.01, 1.77])
        v, a = probe.interpolate(0, at)
        errors.append((np.abs(v - np.sin(at)).max(), np.abs(a - np.cos(at)).max()))
    (v_coarse, a_coarse), (v_fine, a_fine) = errors
    assert v_fine < 1e-9 and v_coarse / v_fine > 2**4
    assert a_fine < 1e-7 and a_coarse / a_fine > 2**3
    with pytest.raises(ValueError, match="within the sampled run"):
        probe.interpolate(0, [3.0])


def test_a_blow_up_stops_the_run_as_unstable_and_keeps_it():
    chain = sim.Chain.uniform(20, 5.0)
    state = sim.striker(chain, 1.0)
    with pytest.raises(sim.SimulationError, match="blew up") as err, \
            pytest.warns(sim.StepSizeWarning, match="fewer than 8"):
        sim.simulate(chain, state, 50.0, method="verlet", dt=3.0, keep="none")
    run = err.value.run
    assert run.status is sim.Status.UNSTABLE and run.energy_error_max > 1
    assert run.t_end < 50.0 and run.final_state.v.shape == (20,)


@pytest.mark.parametrize("options, match", [
    ({"method": "DOP853", "window": True}, "fixed-step schemes"),
    ({"method": "verlet", "dt": 0.1, "window": "yes"}, "window must be"),
])
def test_bad_window_requests_say_what_to_do(options, match):
    chain = sim.Chain.uniform(10, 2.5)
    with pytest.raises(ValueError, match=match):
        sim.simulate(chain, sim.striker(chain, 1.0), 5.0, **options)


def test_window_needs_a_chain_without_external_forces():
    chain = sim.Chain.uniform(10, 2.5)
    loaded = sim.Chain(masses=chain.masses, exponents=chain.exponents, prefactors=chain.prefactors,
                       external_force=np.full(10, 0.01))
    with pytest.raises(ValueError, match="external forces"):
        sim.simulate(loaded, sim.striker(loaded, 1.0), 5.0, method="verlet", dt=0.1,
                     window=True)
    run = sim.simulate(loaded, sim.striker(loaded, 1.0), 5.0, method="verlet", dt=0.01,
                       energy_tol=1e-2)
    assert run.stats.window_mean == 10   # "auto" falls back to the whole chain


@pytest.mark.parametrize("beads, times, match", [
    ([1.5], (), "integer bead"), ([100], (), "must lie in"), ([1], (-1.0,), "times"),
])
def test_bad_probes_say_what_to_do(beads, times, match):
    chain = sim.Chain.uniform(10, 2.5)
    with pytest.raises(ValueError, match=match):
        sim.simulate(chain, sim.striker(chain, 1.0), 5.0, method="verlet", dt=0.1,
                     observers=[sim.Probe(beads=beads, times=times)])


@pytest.mark.parametrize("energy_tol", [1e-5, 1e-8])
def test_auto_meets_the_energy_target_and_says_what_it_picked(energy_tol):
    chain = sim.Chain.uniform(80, 2.5)
    state = sim.striker(chain, 1.0)
    probe = sim.Probe(beads=[60])
    run = sim.simulate(chain, state, 150.0, method="auto", energy_tol=energy_tol,
                       observers=[probe], keep="none")
    assert run.status is sim.Status.SUCCESS and abs(run.energy_error_max) <= energy_tol
    assert run.method == "blanes_moan" and run.stats.picked.startswith("blanes_moan, dt = ")
    assert f"{run.dt:.3g}" in run.stats.picked and probe.t[-1] == pytest.approx(150.0)
    assert f"{AUTO_SUBSTEPS} sub-steps where a contact opens or closes fast" in run.stats.picked
    # the run picked is the one the caller would get by asking for that scheme and step
    direct = sim.simulate(chain, state, 150.0, method="blanes_moan", dt=run.dt, keep="none",
                          energy_tol=energy_tol, contact_substeps=AUTO_SUBSTEPS)
    np.testing.assert_array_equal(direct.final_state.v, run.final_state.v)


def test_auto_refuses_a_step():
    chain = sim.Chain.uniform(10, 2.5)
    with pytest.raises(ValueError, match="energy_tol"):
        sim.simulate(chain, sim.striker(chain, 1.0), 5.0, method="auto", dt=0.1)


@pytest.mark.parametrize("chain", [
    sim.Chain.uniform(12, 2.5).precompressed(0.5),                     # external end forces
    sim.Chain.uniform(12, 2.5).with_walls(left=sim.Wall(2.5, 1.0), right=sim.Wall(3.0, 2.0)),
])
def test_the_compiled_loop_measures_the_energy_as_the_engine_does(chain):
    state = sim.State(np.zeros(12), 0.1 * np.random.default_rng(3).standard_normal(12))
    runs = [sim.simulate(chain, state, 40.0, method="pefrl", dt=0.05, keep=keep,
                         energy_tol=1.0) for keep in ("none", "dense")]
    assert runs[0].energy_error_max == pytest.approx(runs[1].energy_error_max, rel=1e-6)
    assert runs[0].energy_error == pytest.approx(runs[1].energy_error, rel=1e-6, abs=1e-15)


def test_a_probe_evaluates_only_its_beads_and_gets_the_engines_values():
    from sim.model import ChainODE

    rng = np.random.default_rng(5)
    chain = sim.Chain(masses=rng.uniform(0.5, 2, 9), exponents=rng.choice([1.5, 2.5, 3.7], 8),
                      prefactors=rng.uniform(0.5, 2, 8), precompression=rng.uniform(-0.1, 0.3, 8),
                      external_force=rng.normal(size=9), left_wall=sim.Wall(2.5, 1.3, 0.1),
                      right_wall=sim.Wall(3.0, 0.7, 0.05))
    system = ChainODE(chain)
    z = rng.normal(scale=0.2, size=system.size)
    acc, jerk, _ = system.step_end(z)
    beads = np.array([0, 3, 8])
    a_b, jerk_b = system.bead_motion(z, beads)
    np.testing.assert_allclose(a_b, acc[beads], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(jerk_b, jerk[beads], rtol=1e-12, atol=1e-14)
