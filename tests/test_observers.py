"""The observer contract of sim.observers: what the driver calls, and the save requests the
compiled loop serves by themselves."""

import warnings

import numpy as np
import pytest

import sim
from sim.observers import Observer, SaveRequest, Saving, as_observer


@pytest.fixture(scope="module")
def scene():
    chain = sim.Chain.uniform(30, 2.5)
    return chain, sim.striker(chain, 1.0)


class Samples:
    """A save request of its own (not a Probe): bead 20 at every step end, the chain at 10."""

    def __init__(self):
        self.calls, self.t, self.v, self.snapshots = [], [], [], {}

    def prepare(self, chain, state):
        self.calls.append("prepare")

    @property
    def save_request(self):
        return SaveRequest(np.array([20]), (10.0,))

    def record(self, t, v, a, jerk):
        self.t.append(np.atleast_1d(t))
        self.v.append(np.asarray(v).reshape(-1, 1))

    def snapshot(self, t, u, v):
        self.snapshots[t] = v.copy()

    def update(self, step):
        raise AssertionError("a save request is served inside the compiled loop")

    def conclude(self):
        self.calls.append("conclude")


def test_the_compiled_loop_serves_any_save_request_as_it_serves_a_probe(scene):
    chain, state = scene
    mine, probe = Samples(), sim.Probe(beads=[20], times=[10.0])
    assert isinstance(mine, Saving) and isinstance(probe, Saving)
    sim.simulate(chain, state, 30.0, method="blanes_moan", dt=0.02, keep="none",
                 observers=[mine, probe])
    assert mine.calls == ["prepare", "conclude"]
    np.testing.assert_array_equal(np.concatenate(mine.t), probe.t)
    np.testing.assert_array_equal(np.concatenate(mine.v), probe.v)
    np.testing.assert_array_equal(mine.snapshots[10.0], probe.snapshots[10.0].v)


def test_a_function_and_an_update_only_object_become_observers(scene):
    chain, state = scene
    seen = []

    class Counter:
        def update(self, step):
            seen.append(step.t)

    class Prepared(Counter):
        def prepare(self, chain, state):
            seen.append("prepared")

    times = []
    run = sim.simulate(chain, state, 5.0, rtol=1e-8, observers=[Counter(), lambda s: times.append(s.t)])
    assert seen == times and len(times) == run.stats.n_steps
    # an observer with prepare but no conclude is still prepared
    seen.clear()
    sim.simulate(chain, state, 5.0, rtol=1e-8, observers=[Prepared()])
    assert seen[0] == "prepared" and len(seen) > 1
    assert isinstance(as_observer(Counter()), Observer)
    with pytest.raises(ValueError, match=r"observers\[0\] must have update\(step\) or be callable"):
        sim.simulate(chain, state, 5.0, observers=[42])


def test_the_engine_warnings_point_at_the_callers_line(scene):
    """A warning names the line that called sim.simulate, not a line of the engine."""
    chain, state = scene
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sim.simulate(chain, state, 2.0, method="verlet", dt=0.5, keep="none",
                     raise_on_failure=False)   # too long a step, and inaccurate
        sim.simulate(chain, state, 20.0, rtol=1e-3, energy_tol=1e-12, keep="none")
    kinds = {w.category for w in caught}
    assert {sim.StepSizeWarning, sim.AccuracyWarning} <= kinds
    assert all(w.filename == __file__ for w in caught
               if w.category in (sim.StepSizeWarning, sim.AccuracyWarning))
