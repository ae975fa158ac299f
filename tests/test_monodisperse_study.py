"""The monodisperse study: the formed wave's speed and shape against independent measures."""

import numpy as np
import pytest

import sim
from quasiparticle.theory import nesterenko_speed
from quasiparticle.waves import continuum_shape, sampled_peaks, shape_collapse, wave_speed
from studies import monodisperse


@pytest.fixture(scope="module")
def rows():
    return monodisperse.run([{"n": 2.5}, {"n": 4.0}], workers=1).set_index("n")


def test_the_collapse_speed_agrees_with_peak_arrivals_on_a_dense_run(rows):
    hertz = rows.loc[2.5]
    assert hertz["status"] == "success" and hertz["energy_error"] < 1e-4
    assert hertz["V_fit"] == pytest.approx(hertz["V_peak"], rel=1e-4)
    # an independent measurement: DOP853's dense output, peak arrivals at two beads
    chain, state = sim.DISSERTATION_SI.scene("uniform", exponent=2.5, n_beads=200)
    run = sim.simulate(chain, state, method="DOP853", rtol=1e-10, stop=sim.PulseReaches(185))
    dense = wave_speed(run, 100, 175)["speed"]
    assert hertz["V_fit"] == pytest.approx(dense, rel=2e-4)


def test_the_continuum_holds_better_for_longer_waves(rows):
    assert abs(rows.loc[2.5, "V_rel_error"]) < 0.02
    assert abs(rows.loc[2.5, "V_rel_error"]) < abs(rows.loc[4.0, "V_rel_error"])
    for n in (2.5, 4.0):
        assert rows.loc[n, "L_fit"] == pytest.approx(rows.loc[n, "L_continuum"], rel=0.35)
        assert rows.loc[n, "misfit"] < 0.01
    assert rows.loc[2.5, "L_fit"] > rows.loc[4.0, "L_fit"]   # waves shorten as n grows


def test_the_claims_of_two_exponents_come_from_their_rows(rows):
    claims = monodisperse.claims(rows.reset_index()).set_index("claim")
    count, rate = claims.loc["C5.1", "value"]
    assert count == rows.loc[2.5, "rebounding"] and rate == rows.loc[2.5, "rebound_rate"]
    # the count is its threshold's: more beads above a lower one
    assert claims.loc["C5.1", "low"].iloc[0] <= count <= claims.loc["C5.1", "high"].iloc[0]
    # two exponents: no trend of the misfit, the wavelengths or the speed error
    assert (claims.loc[["C5.2", "C5.3", "C5.4"], "verdict"] == "not measured").all()


def test_the_rebound_speeds_decay_exponentially_and_faster_for_larger_n(rows):
    for n in (2.5, 4.0):
        assert rows.loc[n, "rebound_r2"] > 0.999 and rows.loc[n, "rebound_rate"] > 0
    assert rows.loc[4.0, "rebound_rate"] > 2 * rows.loc[2.5, "rebound_rate"]
    assert rows.loc[2.5, "rebounding_1pc"] <= rows.loc[2.5, "rebounding"] \
        <= rows.loc[2.5, "rebounding_001pc"]
    # an exact exponential is read back exactly
    v = -0.11 * np.exp(-0.7 * np.arange(40))
    decay = monodisperse.rebound_decay(v, 0.11)
    assert decay["rebound_rate"] == pytest.approx(0.7, rel=1e-9) and decay["rebound_r2"] > 1 - 1e-9



def test_the_formed_wave_samples_are_the_study_run_and_near_the_continuum(rows):
    samples = monodisperse.formed_wave_samples(2.5, 200)
    t, v, x, chain = samples["t"], samples["v"], samples["x"], samples["chain"]
    assert samples["energy_error"] < 1e-4 and v.shape == (t.size, x.size) and x[0] == 100
    peak_t, peak_v = sampled_peaks(t, v)
    ok = np.isfinite(peak_t)
    speed = shape_collapse(t, v, x, 2.5, np.polyfit(peak_t[ok], x[ok], 1)[0])["speed"]
    d = float(chain.diameters[0])
    # the study's run (which only adds a snapshot), and the continuum's speed within 2%
    assert speed * d == pytest.approx(rows.loc[2.5, "V_fit"], rel=1e-5)
    v_c = nesterenko_speed(2.5, float(chain.prefactors[0]), float(chain.masses[0]), d,
                           float(np.median(peak_v[ok])))
    assert speed * d == pytest.approx(v_c, rel=0.02)


def test_the_formation_run_carries_the_pulse_to_its_bead_and_the_struck_end_rebounds():
    n_beads = 60
    run = monodisperse.formation_run(2.5, n_beads)
    assert run.status.value == "success" and abs(run.energy_error_max) < 1e-6
    v = run.final_state.v
    assert np.argmax(v) >= n_beads - monodisperse.FORMATION_MARGIN - 1
    # the struck end moves back, ever slower along the chain (fragmentation)
    assert (np.diff(-v[:6]) < 0).all() and v[0] < -monodisperse.REBOUND * 0.11
    assert monodisperse.rebounding_beads(v, 0.11) == int(np.sum(v[:30] < -1.1e-4))

def test_shape_collapse_recovers_a_synthetic_wave():
    x = np.arange(20, 40, dtype=float)
    t = np.linspace(0, 40, 400)
    v = continuum_shape(x[None, :] - 1.3 * t[:, None], 0.7, 0.4, 5.0, 3.0)
    fit = shape_collapse(t, v, x, 3.0, speed_guess=1.2)
    assert fit["speed"] == pytest.approx(1.3, rel=1e-7)
    assert fit["wavelength"] == pytest.approx(np.pi / 0.4, rel=1e-7)
    with pytest.raises(ValueError, match="n must be > 2"):
        shape_collapse(t, v, x, 2.0, speed_guess=1.2)
    with pytest.raises(ValueError, match="v must have shape"):
        shape_collapse(t, v[:, :5], x, 3.0, speed_guess=1.2)
