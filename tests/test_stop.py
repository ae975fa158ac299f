"""Tests of the stop rules (sim.stop): SteadyState and PulseReaches.

The expectations are physical: a steady state (docs/model.md §3) exists only without external
forces, because a constant force re-closes every gap; a pulse "reaches" a bead when that
bead's speed rises through the threshold, located on the dense output.
"""

import numpy as np
import pytest
import scipy.optimize

import sim


@pytest.fixture
def striker20():
    """A 20-bead monodisperse Hertz chain (m = a = 1) and a unit striker at bead 0."""
    chain = sim.Chain.uniform(20, 2.5)
    return chain, sim.striker(chain, 1.0)


# ------------------------------------------------------------------------- SteadyState
def test_steady_state_rejects_external_force():
    """A constant force on a bead rules out a steady state: ValueError naming external_force."""
    chain = sim.Chain.uniform(2, 2.5, external_force=[0.05, 0.0])
    with pytest.raises(ValueError, match="external_force") as info:
        sim.simulate(chain, sim.striker(chain, 1.0), stop=sim.SteadyState())
    assert "t_end" in str(info.value)
    # a precompressed chain carries end forces too
    pre = sim.Chain.uniform(5, 2.5).precompressed(0.1)
    with pytest.raises(ValueError, match="external_force"):
        sim.simulate(pre, sim.striker(pre, 1.0), stop=sim.SteadyState())


def test_external_force_recloses_the_gap():
    """Why: after the equal-mass collision bead 0 is nearly at rest and bead 1 drifts away, so
    the beads separate (where the old rule stopped), but the force F = 0.05 on bead 0 keeps
    accelerating it: in free flight the gap closes at the root of
    gap + (v0 - v1) tau + F tau^2 / (2 m) = 0, and the beads collide again there."""
    force = 0.05
    chain = sim.Chain.uniform(2, 2.5, external_force=[force, 0.0])
    run = sim.simulate(chain, sim.striker(chain, 1.0), t_end=60.0, rtol=1e-10)
    t0 = 20.0
    assert run.compressions(t0)[0] < 0                   # separated after the first collision
    u, v = run.displacements(t0), run.velocities(t0)
    gap, closing = u[1] - u[0], v[0] - v[1]
    tau = (-closing + np.sqrt(closing**2 + 2 * force * gap)) / force
    ts = np.linspace(t0, 60.0, 4001)
    k = next(k for k, t in enumerate(ts) if run.compressions(t)[0] > 0)  # in contact again
    t_meet = scipy.optimize.brentq(lambda t: run.compressions(t)[0], ts[k - 1], ts[k])
    assert t_meet == pytest.approx(t0 + tau, rel=1e-6)


def test_steady_state_without_force_still_stops(striker20):
    """Zero external force (given explicitly) is fine: the rule stops with separating beads."""
    chain = sim.Chain.uniform(20, 2.5, external_force=0.0)
    run = sim.simulate(chain, sim.striker(chain, 1.0), stop=sim.SteadyState())
    assert run.stop_reason is sim.StopReason.STEADY_STATE
    assert np.all(run.compressions(run.t_end) <= 0)


# ------------------------------------------------------------------------ PulseReaches
def test_pulse_reaches_striker_does_not_stop_at_first_step(striker20):
    """PulseReaches(0) on a striker run: bead 0 starts AT the threshold (it is the fastest),
    which is not a crossing from below; it then falls behind the pulse and, in a free chain,
    only rebounds slowly, so the run goes on to t_end."""
    chain, state = striker20
    run = sim.simulate(chain, state, t_end=40.0, stop=sim.PulseReaches(0))
    assert run.stats.n_steps > 1
    assert run.stop_reason is sim.StopReason.T_END and run.message == "reached t_end"
    assert run.t_end == 40.0


def test_pulse_reaches_waits_for_a_new_crossing_from_below():
    """Bead 0 above the threshold at t = 0 re-arms the rule once it drops below; with a wall at
    the right end the pulse stalls against the wall (the chain's fastest speed collapses), and
    the rule fires when bead 0's rebound speed rises to half the fastest speed."""
    chain = sim.Chain.uniform(20, 2.5).with_walls(right=True)
    run = sim.simulate(chain, sim.striker(chain, 1.0), t_end=80.0, stop=sim.PulseReaches(0))
    assert run.stop_reason is sim.StopReason.PULSE_REACHED and run.message == "pulse reached bead 0"
    free = sim.Chain.uniform(20, 2.5)
    arrival = sim.simulate(free, sim.striker(free, 1.0), stop=sim.PulseReaches(-1)).t_end
    assert run.t_end > arrival                            # the pulse is at the wall by then
    v = np.abs(run.final_state.v)
    assert v[0] == pytest.approx(0.5 * v.max(), rel=1e-9)
    earlier = np.abs(run.velocities(0.999 * run.t_end))
    assert earlier[0] < 0.5 * earlier.max()


def test_pulse_reaches_stops_where_the_bead_crosses_half_the_peak(striker20):
    """PulseReaches(12): |v_12| = 0.5 max|v| at the stop, below it at 0.999 t_end."""
    chain, state = striker20
    run = sim.simulate(chain, state, stop=sim.PulseReaches(12))
    assert run.stop_reason is sim.StopReason.PULSE_REACHED and run.message == "pulse reached bead 12"
    v = np.abs(run.final_state.v)
    assert v[12] == pytest.approx(0.5 * v.max(), rel=1e-9)
    earlier = np.abs(run.velocities(0.999 * run.t_end))
    assert earlier[12] < 0.5 * earlier.max()


def test_pulse_reaches_negative_bead_counts_from_the_end(striker20):
    """bead = -1 is the last bead: the same stop time as bead = N - 1."""
    chain, state = striker20
    last = sim.simulate(chain, state, stop=sim.PulseReaches(-1))
    explicit = sim.simulate(chain, state, stop=sim.PulseReaches(19))
    assert last.t_end == explicit.t_end
    v = np.abs(last.final_state.v)
    assert v[19] == pytest.approx(0.5 * v.max(), rel=1e-9)


@pytest.mark.parametrize("bead", [5.0, True, False, "3", None, 2.5])
def test_pulse_reaches_bead_must_be_an_integer(bead):
    """A non-integer bead index is rejected at construction, naming bead."""
    with pytest.raises(ValueError, match=r"^bead must be an integer"):
        sim.PulseReaches(bead)


@pytest.mark.parametrize("bead", [20, 21, -21, -100])
def test_pulse_reaches_bead_must_be_in_the_chain(striker20, bead):
    """An index outside the 20-bead chain (either sign) is rejected before integrating."""
    chain, state = striker20
    with pytest.raises(ValueError, match=r"^bead must satisfy -20 <= bead < 20"):
        sim.simulate(chain, state, stop=sim.PulseReaches(bead))


def test_pulse_reaches_accepts_numpy_integers(striker20):
    chain, state = striker20
    run = sim.simulate(chain, state, stop=sim.PulseReaches(np.int64(12)))
    assert run.stop_reason is sim.StopReason.PULSE_REACHED and run.message == "pulse reached bead 12"


def test_a_stop_rule_that_never_fires_ends_in_max_steps_not_an_overflow():
    chain = sim.Chain.uniform(3, 2.5)
    # beads flying apart never meet: the pulse never reaches bead 2 as the rule means it
    state = sim.State(np.zeros(3), np.array([-1.0, 0.0, 1.0]))
    run = sim.simulate(chain, state, method="DOP853", stop=lambda step: False, max_steps=2000,
                       raise_on_failure=False, keep="none")
    assert run.status is sim.Status.MAX_STEPS and np.all(np.isfinite(run.final_state.u))
    assert sim.Status.MAX_STEPS.remedy in run.message
    assert run.stop_reason is sim.StopReason.FAILURE


def test_a_rule_of_its_own_says_in_words_why_the_run_ended():
    class Halfway(sim.StopRule):
        description = "halfway there"

        def check(self, step):
            return step.t if step.t > 5.0 else None

    class Older(Halfway):
        reason = "in words, as rules said it before the reasons were an enum"

    chain = sim.Chain.uniform(10, 2.5)
    for rule, words in ((Halfway(), "halfway there"), (Older(), Older.reason)):
        run = sim.simulate(chain, sim.striker(chain, 1.0), t_end=20.0, stop=rule)
        assert run.stop_reason is sim.StopReason.STOP_RULE and run.message == words
        assert 5.0 < run.t_end < 20.0
