"""The fixed-step symplectic schemes: orders, energy behaviour, dense output, arguments."""

import numpy as np
import pytest

import sim


@pytest.fixture(scope="module")
def smooth_scene():
    """A precompressed 6-bead chain whose contacts never open: a smooth right-hand side."""
    chain = sim.Chain.uniform(6, 2.5).precompressed(1.0)
    state = sim.State(np.zeros(6), 0.05 * np.random.default_rng(1).standard_normal(6))
    ref = sim.simulate(chain, state, t_end=10.0, rtol=1e-13, atol=1e-16)
    assert ref.compressions(np.linspace(0, 10.0, 500)).min() > 0.1
    return chain, state, ref


@pytest.mark.parametrize("method, order", [("verlet", 2), ("pefrl", 4), ("blanes_moan", 4)])
def test_convergence_order_on_a_smooth_scene(method, order, smooth_scene):
    chain, state, ref = smooth_scene
    ks = (100, 200, 400)
    errors = []
    for k in ks:
        run = sim.simulate(chain, state, t_end=10.0, method=method, dt=10.0 / k, energy_tol=1.0)
        assert run.stats.n_steps == k and run.t_end == 10.0
        errors.append(np.max(np.abs(run.final_state.v - ref.final_state.v)))
    slope = -np.polyfit(np.log(ks), np.log(errors), 1)[0]
    assert slope == pytest.approx(order, abs=0.15)
    assert sim.FIXED_STEP_METHODS[method].order == order


@pytest.mark.parametrize("method, evaluations", [("verlet", 1), ("pefrl", 4), ("blanes_moan", 6)])
def test_force_evaluations_per_step(method, evaluations, hertz20):
    chain, state = hertz20
    run = sim.simulate(chain, state, t_end=5.0, method=method, dt=0.01, energy_tol=1.0,
                       window=False)   # a window that changes re-evaluates its new contacts
    first_kick = 1 if method != "pefrl" else 0   # kick-first schemes evaluate once at the start
    assert run.stats.n_fev == evaluations * run.stats.n_steps + first_kick


@pytest.mark.parametrize("method", ["verlet", "pefrl", "blanes_moan"])
def test_energy_error_stays_bounded_and_shrinks_with_the_step(method, hertz20):
    """Symplectic: no drift on a long run; halving dt cuts the error by ~2**order."""
    chain, state = hertz20
    coarse = sim.simulate(chain, state, t_end=60.0, method=method, dt=0.02, energy_tol=1.0)
    fine = sim.simulate(chain, state, t_end=60.0, method=method, dt=0.01, energy_tol=1.0)
    assert abs(fine.energy_error_max) < abs(coarse.energy_error_max) / 3
    assert abs(fine.energy_error_max) < 1e-3


def test_fixed_step_runs_share_the_dense_output_contract(hertz20):
    chain, state = hertz20
    run = sim.simulate(chain, state, t_end=7.25, method="blanes_moan", dt=0.01)
    times = run.step_times
    np.testing.assert_array_equal(run.velocities(times[1:]), run.step_velocities()[:, 1:])
    ref = sim.simulate(chain, state, t_end=7.25, rtol=1e-12)
    np.testing.assert_allclose(run.final_state.v, ref.final_state.v, atol=1e-5)
    mid = 0.5 * (times[1:] + times[:-1])
    np.testing.assert_allclose(run.velocities(mid), ref.velocities(mid), atol=1e-5)


def test_fixed_step_arguments_are_checked(hertz20):
    chain, state = hertz20
    with pytest.raises(ValueError, match="give dt"):
        sim.simulate(chain, state, t_end=1.0, method="verlet")
    with pytest.raises(ValueError, match="dt must be > 0"):
        sim.simulate(chain, state, t_end=1.0, method="verlet", dt=-0.1)
    with pytest.raises(ValueError, match="contact_substeps must be an integer"):
        sim.simulate(chain, state, t_end=1.0, method="verlet", dt=0.1, contact_substeps=0)
    with pytest.raises(ValueError, match="are for the fixed-step schemes"):
        sim.simulate(chain, state, t_end=1.0, method="DOP853", dt=0.1)
    with pytest.raises(ValueError, match="first_step and max_step"):
        sim.simulate(chain, state, t_end=1.0, method="pefrl", dt=0.1, max_step=0.1)


@pytest.mark.slow
@pytest.mark.parametrize("method, low, high", [("verlet", 1.8, 2.2), ("pefrl", 1.4, 3.2),
                                                ("blanes_moan", 1.4, 3.2)])
def test_observed_order_on_a_striker_scene_drops_to_about_two(method, low, high, hertz20):
    """Contact onset is not smooth (F ~ overlap**1.5): the 4th-order schemes fall to about
    second order on a real scene, as documented in sim.symplectic."""
    chain, state = hertz20
    ref = sim.simulate(chain, state, t_end=20.0, rtol=1e-13, atol=1e-16)
    ks = (1000, 2000, 4000)
    errors = [np.max(np.abs(sim.simulate(chain, state, t_end=20.0, method=method,
                                         dt=20.0 / k, energy_tol=1.0).final_state.v
                            - ref.final_state.v)) for k in ks]
    slope = -np.polyfit(np.log(ks), np.log(errors), 1)[0]
    assert low < slope < high


def test_contact_substeps_refine_only_steps_where_a_contact_opens(hertz20):
    """The retaken steps are few (the struck end's fragmentation) and they cut the error."""
    chain, state = hertz20
    ref = sim.simulate(chain, state, t_end=20.0, rtol=1e-13, atol=1e-16)
    plain = sim.simulate(chain, state, t_end=20.0, method="blanes_moan", dt=0.005)
    refined = sim.simulate(chain, state, t_end=20.0, method="blanes_moan", dt=0.005,
                           contact_substeps=16)
    error = [np.abs(r.final_state.v - ref.final_state.v).max() for r in (plain, refined)]
    assert error[1] < error[0] / 3
    assert refined.stats.n_fev < 1.2 * plain.stats.n_fev


def test_refining_the_fast_openings_and_closings_cuts_the_energy_error_for_few_evaluations():
    """The striker's first touch (from zero overlap) and the struck end's fragmentation are
    the steps that cost a fixed-step scheme its energy accuracy (docs/model.md §8)."""
    chain = sim.Chain.uniform(60, 2.5)
    state = sim.striker(chain, 1.0)
    plain, refined = (sim.simulate(chain, state, t_end=40.0, method="blanes_moan", dt=0.04,
                                   keep="none", contact_substeps=k) for k in (1, 4))
    assert abs(refined.energy_error_max) < abs(plain.energy_error_max) / 10
    assert refined.stats.n_fev < 1.15 * plain.stats.n_fev


def test_a_crossing_counts_from_a_zero_overlap_and_only_above_the_hard_rate():
    from sim.compiled import Kernel
    from sim.model import ChainODE

    system = ChainODE(sim.Chain.uniform(3, 2.5))
    kernel = Kernel(system.chain)
    old = system.pack(np.zeros(3), np.zeros(3))
    new = old.copy()
    new[2] = 1e-3   # contact 0 closes from exactly touching
    assert kernel.crossed(old, new)
    assert not kernel.crossed(old, new, min_change=1e-2)   # too slow to matter
    assert not kernel.crossed(new, new)


def test_a_step_is_retaken_around_each_crossing_out_to_the_nearest_free_beads():
    """Six beads: contact 1 closes, bead 3 sits between two wide gaps, contact 4 opens. The
    parts reach from the crossing to the free bead 3 (not past it) or to the window's edge."""
    from sim.compiled import crossing_segments
    from sim.model import ChainODE

    system = ChainODE(sim.Chain.uniform(6, 2.5))
    old, new = np.zeros(13), np.zeros(13)   # beads at rest; the overlap of contact p is z[2p+2]
    old[2:11:2] = (0.01, -0.001, -3.0, -3.0, 0.001)
    new[2:11:2] = (0.01, 0.002, -3.0, -3.0, -0.002)   # contact 1 closes, contact 4 opens
    segments = np.empty((6, 2), dtype=np.int64)
    walls = np.zeros(8)
    count = crossing_segments(old, new, 0, 6, system.delta, np.zeros(6), walls, 0.05, segments)
    assert segments[:count].tolist() == [[0, 3], [4, 6]]
    # a bead under an external force is not free (its velocity changes in the step)
    count = crossing_segments(old, new, 0, 6, system.delta, np.eye(6)[3], walls, 0.05, segments)
    assert segments[:count].tolist() == [[0, 6]]
    # nor is one whose gap would close within the stages' reach
    fast = new.copy()
    fast[2 * 3 + 1] = 40.0     # bead 3 runs at 40: a gap of 3 is crossed within 0.1
    count = crossing_segments(old, fast, 0, 6, system.delta, np.zeros(6), walls, 0.05, segments)
    assert segments[:count].tolist() == [[0, 6]]
