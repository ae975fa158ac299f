"""Physical oracles: two-body collisions, walls, conservation laws, scaling, Newton's cradle."""

import numpy as np
import pytest
import scipy.optimize
from conftest import contact_time, two_body_velocities

import sim


def contact_end(run, contact=0):
    """Time at which ``contact`` opens in the last step of a run stopped at a steady state."""
    t = run.step_times
    return scipy.optimize.brentq(lambda s: run.compressions(s)[contact], t[-2], run.t_end,
                                 xtol=1e-15 * run.t_end, rtol=1e-15)


@pytest.mark.parametrize("n", [1.5, 2.0, 2.5, 3.0, 5.0])
@pytest.mark.parametrize("mass_ratio", [1 / 8, 1 / 2, 1.0, 3.0, 8.0, 1000.0])
def test_two_body_collision(n, mass_ratio):
    """Outgoing velocities match the elastic formula; contact time matches the Hertz integral."""
    a, v = 2.0, 1.0
    chain = sim.Chain(masses=[1.0, mass_ratio], exponents=n, prefactors=a)
    run = sim.simulate(chain, sim.striker(chain, v), rtol=1e-11, stop=sim.SteadyState())
    expected = two_body_velocities(1.0, mass_ratio, v)
    assert run.stop_reason is sim.StopReason.STEADY_STATE
    np.testing.assert_allclose(run.final_state.v, expected, rtol=0, atol=1e-8)
    assert contact_end(run) == pytest.approx(contact_time(1.0, mass_ratio, v, n, a), rel=1e-8)


@pytest.mark.parametrize("side", ["left", "right"])
def test_wall_reflects_bead_with_hertz_contact_time(side):
    """A bead hitting a fixed wall comes back at -v after the contact time with mu = m."""
    n, a, m, v = 2.5, 3.0, 2.0, 0.7
    # bead 0 and 1 far apart (a large gap) so only the wall acts
    chain = sim.Chain(masses=[m, m], exponents=2.5, prefactors=1.0, precompression=-100.0)
    chain = chain.with_walls(**{side: sim.Wall(n, a)})
    bead = 0 if side == "left" else 1
    velocity = np.zeros(2)
    velocity[bead] = -v if side == "left" else v
    tau = contact_time(m, np.inf, v, n, a)
    run = sim.simulate(chain, sim.State(np.zeros(2), velocity), t_end=1.5 * tau, rtol=1e-11)
    assert run.final_state.v[bead] == pytest.approx(-velocity[bead], rel=1e-9)
    # the wall contact closes while u moves into the wall and opens again after tau
    u = run.displacements(np.array([0.99 * tau, 1.01 * tau]))[bead]
    assert (u[0] * velocity[bead] > 0) and (u[1] * velocity[bead] < 0)


def test_energy_and_momentum_are_conserved(steel_interface):
    """Two strikers into a steel interface chain at rtol 1e-11: energy to 5e-9 at step ends and
    1e-8 on the dense output between them; momentum to 1e-12."""
    chain, _ = steel_interface
    state = sim.two_strikers(chain, 0.11, 0.05)
    run = sim.simulate(chain, state, t_end=3e-3, rtol=1e-11)
    p0 = np.sum(chain.masses * state.v)
    t = np.linspace(0, run.t_end, 25)
    p = chain.masses @ run.velocities(t)
    np.testing.assert_allclose(p, p0, rtol=0, atol=1e-12 * np.sum(chain.masses * np.abs(state.v)))
    energy = run.energy(t)
    np.testing.assert_allclose(energy, energy[0], rtol=1e-8)
    assert abs(run.energy_error_max) < 5e-9
    assert energy[0] == pytest.approx(0.5 * np.sum(chain.masses * state.v**2), rel=1e-14)


def test_energy_error_counts_only_the_energy_put_in():
    """A precompressed chain's static energy is not diluting the reported energy error."""
    chain = sim.Chain.uniform(15, 2.5).precompressed(2.0)
    state = sim.striker(chain, 0.3)
    run = sim.simulate(chain, state, t_end=20.0, rtol=1e-10)
    e_static = np.sum(chain.prefactors * chain.precompression**2.5)
    e_in = 0.5 * chain.masses[0] * 0.3**2
    measured = (run.energy(run.t_end) - run.energy(0.0)) / e_in
    assert run.energy_error == pytest.approx(measured, rel=1e-6, abs=1e-13)
    assert e_static > 10 * e_in  # the dilution a naive E(0) normalisation would cause
    assert abs(run.energy_error_max) < 1e-8


@pytest.mark.parametrize("n", [2.5, 4.0])
def test_exact_amplitude_scaling_of_a_monodisperse_chain(n):
    """v(t; v0) = v0 * v~(t / T(v0)), T = v0**(2/n - 1) for m = a = 1 (docs/model.md §2).

    Integrated in the caller's units (scales="none") so that the internal rescaling cannot
    make the two runs identical by construction.
    """
    chain = sim.Chain.uniform(25, n)
    t1 = np.linspace(0, 20.0, 60)
    slow = sim.simulate(chain, sim.striker(chain, 1.0), t_end=20.0, rtol=1e-11, atol=1e-14,
                        scales="none")
    time_scale = 2.0 ** (2 / n - 1)
    fast = sim.simulate(chain, sim.striker(chain, 2.0), t_end=20.0 * time_scale, rtol=1e-11,
                        atol=1e-14, scales="none")
    np.testing.assert_allclose(fast.velocities(t1 * time_scale) / 2.0, slow.velocities(t1),
                               rtol=0, atol=1e-8)
    assert fast.stats.n_steps != slow.stats.n_steps or fast.stats.n_fev != slow.stats.n_fev \
        or not np.array_equal(fast.step_times / time_scale, slow.step_times)


def linear_cradle_velocities():
    """Final velocities of three unit beads with one-sided linear springs (n = 2, k = 1).

    Phase 1, all in contact: normal modes 1 and sqrt(3). Contact 0 opens first (checked);
    phase 2: beads 1 and 2 oscillate at sqrt(2) until contact 1 opens; bead 0 flies freely.
    """
    s3 = np.sqrt(3.0)

    def u(t):
        return (t / 3 + 0.5 * np.sin(t) * np.array([1, 0, -1])
                + np.sin(s3 * t) / (6 * s3) * np.array([1, -2, 1]))

    def v(t):
        return (1 / 3 + 0.5 * np.cos(t) * np.array([1, 0, -1])
                + np.cos(s3 * t) / 6 * np.array([1, -2, 1]))

    def w0(t):
        x = u(t)
        return x[0] - x[1]

    t1 = scipy.optimize.brentq(w0, 2.0, 3.0, xtol=1e-15)
    x1, v1 = u(t1), v(t1)
    assert x1[1] - x1[2] > 0  # contact 1 still closed when contact 0 opens
    w, wdot = x1[1] - x1[2], v1[1] - v1[2]
    wdot_end = -np.sqrt(wdot**2 + 2 * w**2)  # energy of the relative oscillation at sqrt(2)
    centre = 0.5 * (v1[1] + v1[2])
    final = np.array([v1[0], centre + 0.5 * wdot_end, centre - 0.5 * wdot_end])
    assert final[0] <= final[1] <= final[2]  # no later collision
    return final


def test_three_bead_newton_cradle_linear_contacts():
    """n = 2 (one-sided linear springs): the piecewise-analytic cradle solution."""
    chain = sim.Chain.uniform(3, 2.0, prefactor=0.5)  # force 2 a delta = delta
    run = sim.simulate(chain, sim.striker(chain, 1.0), rtol=1e-11, stop=sim.SteadyState())
    np.testing.assert_allclose(run.final_state.v, linear_cradle_velocities(), atol=1e-8)


def test_three_bead_newton_cradle_hertz():
    """Hertz cradle: not a perfect cradle, but momentum and energy conserved, beads ordered."""
    chain = sim.Chain.uniform(3, 2.5)
    run = sim.simulate(chain, sim.striker(chain, 1.0), rtol=1e-11, stop=sim.SteadyState())
    v = run.final_state.v
    assert v.sum() == pytest.approx(1.0, abs=1e-10)
    assert 0.5 * np.sum(v**2) == pytest.approx(0.5, abs=1e-9)
    assert v[0] <= v[1] <= v[2] < 1.0
    assert v[0] < 0  # the striker rebounds: the well-known departure from the ideal cradle
