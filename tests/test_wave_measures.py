"""Per-bead energy measures of quasiparticle.waves on known answers."""

import numpy as np
import pytest

import sim
from quasiparticle.waves import bead_energies, energy_transfer, leading_pulse_track, sampled_peaks
from studies.stability import energy


def test_bead_energies_add_up_to_the_chain_energy():
    chain = sim.Chain.disordered(2.5, 0.3, seed=4, n_beads=30, mass_sigma=0.5)
    rng = np.random.default_rng(0)
    state = sim.State(1e-2 * np.cumsum(rng.standard_normal(30)), rng.standard_normal(30))
    per_bead = bead_energies(chain, state)
    assert per_bead.shape == (30,) and np.all(per_bead >= 0)
    assert per_bead.sum() == pytest.approx(energy(chain, state), rel=1e-12)


def test_energy_transfer_is_the_ratio_of_peak_kinetic_energies():
    t = np.linspace(0, 10, 2001)
    v = np.stack([np.exp(-(t - 3) ** 2), 2 * np.exp(-(t - 5) ** 2), np.exp(-(t - 7) ** 2)], axis=1)
    masses = np.array([1.0, 1.0, 8.0])
    assert energy_transfer(v, masses) == pytest.approx([4.0, 2.0], rel=1e-9)
    with pytest.raises(ValueError, match="shape"):
        energy_transfer(v, masses[:2])


def test_sampled_peaks_find_a_parabola_vertex_between_samples():
    t = np.linspace(0, 1, 11)
    v = (1 - (t - 0.437) ** 2)[:, None]
    times, values = sampled_peaks(t, v)
    assert times[0] == pytest.approx(0.437, abs=1e-12) and values[0] == pytest.approx(1.0)


def test_the_track_of_a_solitary_wave_moves_at_one_speed_and_keeps_its_energy():
    # a monodisperse Hertz chain: the formed wave neither decays nor leaves a tail behind it
    chain = sim.Chain.uniform(120, 2.5)
    times = np.linspace(10.0, 100.0, 30)
    probe = sim.Probe(times=times)
    sim.simulate(chain, sim.striker(chain, 1.0), times[-1], rtol=1e-10, observers=[probe],
                 keep="none")
    track = leading_pulse_track(chain, probe.snapshots, 20, 100, 10)
    kept = (track["x"] >= 20) & (track["x"] <= 100)
    assert kept.all() and len(track["t"]) >= 15
    speed = np.polyfit(track["t"], track["x"], 1)[0]
    np.testing.assert_allclose(np.diff(track["x"]) / np.diff(track["t"]), speed, rtol=0.05)
    e_in = 0.5 * chain.masses[0]
    assert np.ptp(track["e"]) < 0.02 * e_in and 0.9 * e_in < track["e"].min() < e_in
    assert track["tail"].max() < 0.01
