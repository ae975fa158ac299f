"""Detectors: gap events, excited beads, clusters, pulses, timeline, effective masses."""

import numpy as np
import pandas as pd
import pytest
from conftest import contact_time

import quasiparticle as qp
import sim
from quasiparticle.clusters import _Tracker
from sim.dense import Step, StepRecord


@pytest.mark.parametrize("n", [2.5, 3.0, 5.0])
@pytest.mark.parametrize("mass_ratio", [1.0, 3.0])
def test_gap_events_of_a_two_body_collision_across_a_gap(n, mass_ratio):
    """Gap g closing at speed v: close at g/v, open at g/v + tau (analytic), to 1e-9."""
    g, v, a = 0.3, 0.7, 2.0
    chain = sim.Chain(masses=[1.0, mass_ratio], exponents=n, prefactors=a, precompression=-g)
    gaps = qp.GapEvents()
    sim.simulate(chain, sim.striker(chain, v), rtol=1e-11, stop=sim.SteadyState(),
                 observers=[gaps])
    events = gaps.events
    assert list(events["kind"]) == ["gap_close", "gap_open"]
    t_close, t_open = events["t"]
    assert t_close == pytest.approx(g / v, rel=1e-9)
    assert t_open == pytest.approx(g / v + contact_time(1.0, mass_ratio, v, n, a), rel=1e-9)
    # elastic: the relative velocity reverses
    np.testing.assert_allclose(events["velocity"], [v, -v], rtol=1e-8)
    assert list(events["first"]) == [0, 0] and list(events["last"]) == [1, 1]


def synthetic_step(w0, w1, wdot0, wdot1, wddot):
    """A one-contact Step whose compression is the polynomial with the given end data."""
    scales = sim.Scales(1.0, 1.0, 1.0, 2.5, 1.0)
    old = StepRecord(0.0, np.array([0.0, w0, 0.0]), np.array([wdot0, 0.0]),
                     np.array([wddot, 0.0]), np.zeros(2))
    new = StepRecord(1.0, np.array([w1 - w0, w1, 0.0]), np.array([wdot1, 0.0]),
                     np.array([wddot, 0.0]), np.zeros(2))
    return Step(1, old, new, scales, np.zeros(1))


def test_two_crossings_inside_one_step_are_both_found():
    """w(x) = 0.01 - x + x^2 dips below zero and back within one step: an end-point sign
    test sees nothing; the detector finds both roots exactly."""
    step = synthetic_step(0.01, 0.01, -1.0, 1.0, 2.0)
    x = np.linspace(0, 1, 11)
    np.testing.assert_allclose(step.compressions(x)[0], 0.01 - x + x**2, atol=1e-15)
    gaps = qp.GapEvents(tolerance=1e-6)
    chain = sim.Chain.uniform(2, 2.5)
    gaps.prepare(chain, sim.State.at_rest(chain))
    gaps.update(step)
    gaps.conclude()
    roots = sorted(np.roots([1.0, -1.0, 0.01]))
    events = gaps.events
    assert list(events["kind"]) == ["gap_open", "gap_close"]
    np.testing.assert_allclose(events["t"], roots, rtol=1e-13)


def test_touching_beads_at_rest_make_no_events_and_noise_inside_the_band_is_ignored():
    step = synthetic_step(0.0, 0.0, 0.0, 0.0, 0.0)
    gaps = qp.GapEvents()
    chain = sim.Chain.uniform(2, 2.5)
    gaps.prepare(chain, sim.State.at_rest(chain))
    gaps.update(step)
    # a wiggle of 1e-12 around zero stays inside the 1e-9 band
    gaps.update(synthetic_step(1e-12, -1e-12, -1e-12, -1e-12, 0.0))
    gaps.conclude()
    assert gaps.events.empty


@pytest.fixture(scope="module")
def hertz100():
    chain, state = sim.DISSERTATION_SI.scene("uniform", n_beads=100, exponent=2.5)
    analysis = qp.Analysis()
    run = sim.simulate(chain, state, rtol=1e-10, stop=sim.PulseReaches(90), observers=[analysis])
    return chain, run, analysis


def test_no_gap_events_ahead_of_the_pulse(hertz100):
    _, run, analysis = hertz100
    gaps = qp.select(analysis.timeline, kind=["gap_open", "gap_close"])
    assert len(gaps) > 0
    for t, contact in zip(gaps["t"], gaps["contact"], strict=True):
        front = np.flatnonzero(np.abs(run.velocities(t)) > 1e-6 * 0.11).max()
        assert contact < front  # every event lies behind the leading edge


def test_excited_bead_count_of_the_formed_wave_is_amplitude_independent(hertz100):
    """Exact scaling: the excited-bead count of a monodisperse wave does not depend on v0;
    for Hertz it spans a few beads, of the order of the continuum wavelength (5 beads)."""
    chain, run, analysis = hertz100
    excited = analysis["excitation"]
    t_mid = (qp.peak(run, 30)[0], qp.peak(run, 80)[0])
    width = excited.wave_width(*t_mid)
    slow = sim.simulate(chain, sim.striker(chain, 0.011), rtol=1e-10, stop=sim.PulseReaches(90),
                        observers=[other := qp.ExcitedBeads()])
    t_slow = (qp.peak(slow, 30)[0], qp.peak(slow, 80)[0])
    assert other.wave_width(*t_slow) == width
    assert 4 <= width <= 12
    assert width >= qp.nesterenko_wavelength(2.5)


def test_pulse_tracker_speed_matches_peak_arrival_and_continuum(hertz100):
    chain, run, analysis = hertz100
    tracker = analysis["pulses"]
    leading = tracker.table.groupby("pulse")["energy"].max().idxmax()
    speed = tracker.speed(leading, first_bead=30, last_bead=80)
    arrival = qp.wave_speed(run, 30, 80)["speed"]
    assert speed == pytest.approx(arrival, rel=5e-3)
    v_peak = qp.peak(run, 60)[1]
    theory = qp.nesterenko_speed(2.5, chain.prefactors[0], chain.masses[0], chain.diameters[0],
                                 v_peak)
    assert speed == pytest.approx(theory, rel=0.02)


def test_live_and_offline_detection_are_identical(steel_interface):
    chain, state = steel_interface
    live = qp.Analysis()
    run = sim.simulate(chain, state, t_end=4e-3, rtol=1e-9, observers=[live])
    offline = qp.analyze(run)
    pd.testing.assert_frame_equal(live.timeline, offline.timeline)
    pd.testing.assert_frame_equal(live.clusters, offline.clusters)
    pd.testing.assert_frame_equal(live.pulses, offline.pulses)
    assert sorted(live.genealogy.edges(data=True)) == sorted(offline.genealogy.edges(data=True))
    assert len(live.timeline) > 20


def test_cluster_identities_through_split_merge_and_death():
    class Sink:
        def __init__(self):
            self.events = []

        def _emit(self, t, kind, **values):
            self.events.append((t, kind, values["cluster"], values["other"]))

    sink = Sink()
    tracker = _Tracker(sink, "contact", np.ones(10), first_id=0)
    tracker.update(1.0, [(0, 3)])                 # birth of 0
    tracker.update(2.0, [(1, 4)])                 # moves on: still 0
    tracker.update(3.0, [(1, 2), (3, 6)])         # split: the heavier part keeps id 0
    tracker.update(4.0, [(1, 6)])                 # merge back into 0
    tracker.update(5.0, [(8, 9)])                 # 0 dies, 2 is born
    kinds = [(k, c, o) for _, k, c, o in sink.events]
    assert kinds == [("cluster_birth", 0, None), ("cluster_split", 1, 0),
                     ("cluster_merge", 0, 1), ("cluster_death", 0, None),
                     ("cluster_birth", 2, None)]
    graph = tracker.graph(t_end=5.0)
    assert sorted(graph.edges(data="kind")) == [(0, 1, "split"), (1, 0, "merge")]
    life = tracker.summary(0, t_end=5.0)
    assert (life["t_birth"], life["t_death"], life["max_beads"]) == (1.0, 5.0, 6)


def test_monodisperse_chain_has_no_collective_cluster(hertz100):
    _, _, analysis = hertz100
    assert analysis["collective_clusters"].clusters.empty


def test_impurity_beads_move_as_one_quasi_particle_of_the_two_body_mass():
    """n = 4 with one n_imp = 2.5 contact (s = 1): beads 50, 51 move as one body, and the
    reflection reads back an effective mass within 5% of their mass 2m."""
    scene = sim.scene("impurity")
    collective = qp.CollectiveClusters()
    run = sim.simulate(scene.chain, scene.state, rtol=1e-10, stop=scene.stop,
                       observers=[collective])
    clusters = collective.clusters
    first = clusters[clusters["first"] >= 50].sort_values("t_birth").iloc[0]
    m = scene.chain.masses[0]
    assert (first["first"], first["last"]) == (50, 51)
    assert first["mass"] == pytest.approx(2 * m)
    table = qp.reflection_mass(run, 45, cluster_mass=first["mass"])
    assert table["effective_over_cluster"].iloc[0] == pytest.approx(1.0, abs=0.05)


def test_timeline_schema_and_selection(steel_interface):
    chain, state = steel_interface
    run = sim.simulate(chain, state, t_end=4e-3, rtol=1e-9)
    timeline = qp.analyze(run).timeline
    assert list(timeline.columns) == list(qp.EVENT_COLUMNS)
    assert timeline["t"].is_monotonic_increasing
    assert list(timeline["kind"].cat.categories) == list(qp.EVENT_KINDS)
    for col in ("contact", "bead", "cluster", "first", "last"):
        assert str(timeline[col].dtype) == "Int64"
    gaps = qp.select(timeline, kind="gap_open", beads=(5, 15), window=(0, 2e-3))
    assert len(gaps) > 0
    assert set(gaps["kind"]) == {"gap_open"} and gaps["t"].max() <= 2e-3
    assert ((gaps["last"] >= 5) & (gaps["first"] <= 15)).all()
    with pytest.raises(ValueError, match="kind must be among"):
        qp.select(timeline, kind="gap")


def test_two_body_conserves_momentum_and_energy_and_inverts_to_the_effective_mass():
    rng = np.random.default_rng(3)
    m1, m2 = rng.uniform(0.1, 10, 50), rng.uniform(0.1, 10, 50)
    v1, v2 = rng.normal(size=50), rng.normal(size=50)
    w1, w2 = qp.two_body(m1, m2, v1, v2)
    np.testing.assert_allclose(m1 * w1 + m2 * w2, m1 * v1 + m2 * v2, atol=1e-12)
    np.testing.assert_allclose(m1 * w1**2 + m2 * w2**2, m1 * v1**2 + m2 * v2**2, rtol=1e-12)
    ratio, _ = qp.two_body(m1, m2, 1.0, 0.0)
    np.testing.assert_allclose(qp.effective_mass(m1, ratio), m2, rtol=1e-12)


def test_results_before_a_run_raise_a_clear_error():
    with pytest.raises(RuntimeError, match="observers"):
        _ = qp.GapEvents().events


def test_increasing_exponent_interface_gap_sequence():
    """Interface 3.0 -> 3.5 (docs/model.md §7.2): gaps open at the interface as the pulse passes;
    the beads fly freely; a gap closes and reopens on one contact with the same relative
    speed reversed (an elastic two-body exchange across the gap, all other contacts there
    open); more gaps close later."""
    scene = sim.scene("interface-up")
    gaps = qp.GapEvents()
    sim.simulate(scene.chain, scene.state, rtol=1e-10, stop=scene.stop, observers=[gaps])
    ev = qp.select(gaps.events, beads=(48, 51))
    ev = ev[(ev["contact"] >= 48) & (ev["contact"] <= 50)].reset_index(drop=True)
    first_close = ev.index[ev["kind"] == "gap_close"][0]
    assert set(ev.loc[:first_close - 1, "kind"]) == {"gap_open"}
    assert set(ev.loc[:first_close - 1, "contact"]) == {48, 49, 50}
    c = ev.loc[first_close, "contact"]
    reopen = ev[(ev.index > first_close) & (ev["contact"] == c)].iloc[0]
    assert reopen["kind"] == "gap_open"
    assert reopen["velocity"] == pytest.approx(-ev.loc[first_close, "velocity"], rel=1e-6)
    later = ev[(ev["t"] > reopen["t"]) & (ev["kind"] == "gap_close")]
    assert len(later) >= 2


def test_pulse_segmentation_cuts_the_radiated_tail_at_the_velocity_minimum():
    """A right-moving pulse (peak at bead 10) trailing a radiated tail (a bump at beads 3-5):
    the plain threshold would make one run of beads 2..12; the pulse ends at the minimum."""
    v = np.zeros(16)
    v[9:13] = [0.5, 1.0, 0.4, 0.05]
    v[6:9] = [0.04, 0.02, 0.1]       # minimum at bead 7, behind the peak
    v[2:6] = [0.01, 0.05, 0.06, 0.05]
    masses = np.ones(16)
    pulses = qp.segment_pulses(v, np.zeros(15), masses, np.full(15, 2.5), np.ones(15))
    lead = max(pulses, key=lambda p: p["energy"])
    assert (lead["first"], lead["last"], lead["peak"], lead["direction"]) == (7, 12, 10, 1)
    assert lead["energy"] == pytest.approx(0.5 * np.sum(v[7:13] ** 2))
    whole = qp.segment_pulses(v, np.zeros(15), masses, np.full(15, 2.5), np.ones(15),
                              bound_tails=False)
    assert [(p["first"], p["last"]) for p in whole] == [(2, 12)]
    # a left-moving copy is cut on its right-hand side
    mirrored = qp.segment_pulses(-v[::-1], np.zeros(15), masses, np.full(15, 2.5), np.ones(15))
    lead = max(mirrored, key=lambda p: p["energy"])
    assert (lead["first"], lead["last"], lead["direction"]) == (3, 8, -1)


def test_decreasing_exponent_interface_forms_a_collective_cluster_on_the_right():
    """Interface 3.0 -> 2.5 (docs/model.md §7.3): several beads right of the interface move
    together for a while, a quasi-particle heavier than one bead."""
    scene = sim.scene("interface-down")
    collective = qp.CollectiveClusters()
    sim.simulate(scene.chain, scene.state, rtol=1e-9, stop=scene.stop, observers=[collective])
    clusters = collective.clusters
    right = clusters[clusters["first"] >= 50]
    assert len(right) >= 1
    heaviest = right.sort_values("mass").iloc[-1]
    assert heaviest["first"] == 50 and heaviest["n_beads"] >= 2


def test_every_detector_keeps_what_it_found_in_one_results_object():
    chain = sim.Chain.interface(3.0, 2.5, at=15, n_beads=40)
    run = sim.simulate(chain, sim.striker(chain, 1.0), stop=sim.PulseReaches(30))
    fresh = qp.GapEvents()
    with pytest.raises(RuntimeError, match="no results yet"):
        _ = fresh.results
    analysis = qp.analyze(run)
    results = analysis.results
    pd.testing.assert_frame_equal(results.timeline, analysis.timeline)
    pd.testing.assert_frame_equal(results["clusters"], analysis.clusters)
    for detector in analysis.detectors:
        own = results[detector.name]
        assert set(own) == set(detector.result_names) and "events" in own
        pd.testing.assert_frame_equal(own.events, detector.events)
    clusters = results["collective_clusters"]
    assert set(clusters.genealogy.nodes) == set(clusters.clusters["cluster"])
    with pytest.raises(AttributeError, match="no result named 'nothing'"):
        _ = results.nothing
