"""Kept runs and analyses: lossless round trips, labelled exports, clear errors for bad files."""

import json
import math
import zipfile

import networkx as nx
import numpy as np
import pandas as pd
import pytest

import quasiparticle as qp
import sim
from sim import storage
from sim.run import RUN_FORMAT_VERSION, RUN_KIND


@pytest.fixture(scope="module")
def traversal(tmp_path_factory):
    """A 1000-bead Hertz traversal, kept and read back."""
    chain = sim.Chain.uniform(1000, 2.5)
    run = sim.simulate(chain, sim.striker(chain, 1.0), stop=sim.PulseReaches(900))
    path = run.save(tmp_path_factory.mktemp("runs") / "traversal")
    return run, path, sim.load_run(path)


def test_a_run_kept_with_the_reason_in_words_reads_back_with_the_reason(traversal, tmp_path):
    # before the reason was an enum, a pulse rule's file kept "pulse reached bead 900"
    _, path, _ = traversal
    meta, arrays = storage.read_archive(path, RUN_KIND, RUN_FORMAT_VERSION)
    assert meta["stop_reason"] == "pulse reached"
    meta["stop_reason"] = "pulse reached bead 900"
    older = storage.write_archive(tmp_path / "older", RUN_KIND, RUN_FORMAT_VERSION, meta, arrays)
    assert sim.load_run(older).stop_reason is sim.StopReason.PULSE_REACHED


def test_a_kept_run_reads_back_identically(traversal):
    run, path, back = traversal
    assert path.suffix == ".npz"
    times = np.linspace(0.0, run.t_end, 100)
    np.testing.assert_array_equal(back.velocities(times), run.velocities(times))
    np.testing.assert_array_equal(back.compressions(times), run.compressions(times))
    np.testing.assert_array_equal(back.step_times, run.step_times)
    np.testing.assert_array_equal(back.final_state.v, run.final_state.v)
    assert (back.status, back.message, back.stop_reason, back.stats) == \
        (run.status, run.message, run.stop_reason, run.stats)
    assert back.stop_reason is sim.StopReason.PULSE_REACHED
    assert (back.energy_error, back.energy_error_max, back.t_end, back.method, back.rtol) == \
        (run.energy_error, run.energy_error_max, run.t_end, run.method, run.rtol)
    np.testing.assert_array_equal(back.chain.masses, run.chain.masses)


def _same_graph(a, b):
    def same(x, y):
        return x == y or (isinstance(x, float) and math.isnan(x) and math.isnan(y))

    assert set(a.nodes) == set(b.nodes) and set(a.edges) == set(b.edges)
    for node in a.nodes:
        assert a.nodes[node].keys() == b.nodes[node].keys()
        assert all(same(a.nodes[node][k], b.nodes[node][k]) for k in a.nodes[node])
    for edge in a.edges:
        assert all(same(a.edges[edge][k], b.edges[edge][k]) for k in a.edges[edge])


def test_an_analysis_of_a_kept_run_is_the_analysis_of_the_run(traversal):
    run, _, back = traversal
    live, offline = qp.analyze(run), qp.analyze(back)
    for name in ("timeline", "clusters", "pulses"):
        pd.testing.assert_frame_equal(getattr(offline, name), getattr(live, name))
    _same_graph(offline.genealogy, live.genealogy)


def test_a_kept_analysis_reads_back_identically(tmp_path):
    chain, state = sim.DISSERTATION_SI.scene("interface", n1=3.0, n2=2.5, at=50, n_beads=150)
    analysis = qp.Analysis()
    sim.simulate(chain, state, stop=sim.PulseReaches(120), observers=[analysis])
    folder = analysis.save(tmp_path / "interface")
    back = qp.load_analysis(folder)
    for name in ("timeline", "clusters", "pulses"):
        pd.testing.assert_frame_equal(getattr(back, name), getattr(analysis, name))
    assert back.genealogy.number_of_edges() >= 1
    _same_graph(back.genealogy, analysis.genealogy)
    again = qp.load_analysis(back.save(tmp_path / "again"))
    pd.testing.assert_frame_equal(again.timeline, analysis.timeline)


def test_a_run_without_dense_output_keeps_its_final_state(tmp_path):
    chain = sim.Chain.uniform(40, 2.5)
    run = sim.simulate(chain, sim.striker(chain, 1.0), 30.0, method="blanes_moan", dt=0.02,
                       keep="none", energy_tol=1e-4)
    back = sim.load_run(run.save(tmp_path / "final.npz"))
    assert not back.dense
    np.testing.assert_array_equal(back.final_state.u, run.final_state.u)
    np.testing.assert_array_equal(back.final_state.v, run.final_state.v)
    assert back.stats.window_mean == run.stats.window_mean and back.dt == run.dt


@pytest.mark.parametrize("store", ["netcdf", "zarr"])
def test_the_labelled_export_writes_and_reads_back_equal(traversal, tmp_path, store):
    import xarray as xr
    run = traversal[0]
    times = np.linspace(0.0, run.t_end, 25)
    ds = run.to_xarray(times=times, beads=np.arange(100, 160))
    assert ds.velocity.dims == ("time", "bead") and ds.compression.dims == ("time", "contact")
    assert ds.sizes == {"time": 25, "bead": 60, "contact": 59}
    np.testing.assert_array_equal(ds.velocity.values, run.velocities(times)[100:160].T)
    np.testing.assert_array_equal(ds.compression.values, run.compressions(times)[100:159].T)
    assert ds.attrs["method"] == "DOP853" and ds.attrs["package_version"]
    if store == "netcdf":
        ds.to_netcdf(tmp_path / "run.nc", engine="scipy")
        back = xr.open_dataset(tmp_path / "run.nc", engine="scipy")
    else:
        pytest.importorskip("zarr")
        ds.to_zarr(tmp_path / "run.zarr", consolidated=False)
        back = xr.open_zarr(tmp_path / "run.zarr", consolidated=False)
    xr.testing.assert_equal(back.load(), ds)
    assert back.attrs["status"] == "success"


def test_the_export_defaults_to_every_stored_step_and_bead(traversal):
    run = traversal[0]
    ds = run.to_xarray()
    assert ds.sizes == {"time": len(run.step_times), "bead": 1000, "contact": 999}
    with pytest.raises(ValueError, match="beads must be a 1D array of bead indices"):
        run.to_xarray(beads=[5, 1000])


def _si_export():
    """The export of a struck 30-bead chain in the dissertation's SI convention."""
    chain = sim.DISSERTATION_SI.chain("uniform", n_beads=30, exponent=2.5)
    return sim.simulate(chain, sim.DISSERTATION_SI.striker(chain),
                        stop=sim.PulseReaches(20)).to_xarray()


SI_EXPORT_UNITS = {"velocity": "m s-1", "displacement": "m", "compression": "m", "mass": "kg",
                   "exponent": "1", "precompression": "m", "time": "s",
                   "prefactor": None}   # J m-n: no one unit for every exponent


def test_the_export_writes_cf_units_in_si_and_names_any_other_unit_system(traversal):
    ds = _si_export()
    assert {name: ds[name].attrs.get("units") for name in SI_EXPORT_UNITS} == SI_EXPORT_UNITS
    assert ds.prefactor.attrs["quantity"] == "energy / length**exponent"
    assert (ds.attrs["time_units"], ds.attrs["length_units"]) == ("s", "m")
    assert ds.attrs["unit_system"] == ds.attrs["units_label"] == "SI (dissertation convention)"
    assert ds.velocity.attrs["unit_system"] == "SI (dissertation convention)"

    scaled = traversal[0].to_xarray(times=[0.0, 1.0], beads=[0, 1, 2])   # units "user"
    assert {var.attrs["units"] for var in scaled.data_vars.values()} == {"1"}
    assert scaled.time.attrs["units"] == "1" and scaled.velocity.attrs["quantity"] == "length/time"
    assert scaled.attrs["unit_system"] == scaled.velocity.attrs["unit_system"] == "user"
    assert (scaled.attrs["time_units"], scaled.attrs["length_units"]) == ("1", "1")


def test_cf_xarray_and_pint_read_the_exported_units():
    from cf_xarray.units import units as ureg  # the test extra has them, as users do
    ds = _si_export()
    read = {name: ureg.Unit(ds[name].attrs["units"]) for name in SI_EXPORT_UNITS
            if SI_EXPORT_UNITS[name] is not None}
    assert read["velocity"] == ureg.Unit("m/s") and read["time"] == ureg.Unit("s")
    assert read["mass"] == ureg.Unit("kg") and read["exponent"].dimensionless


def test_a_truncated_run_file_is_a_clear_error(traversal, tmp_path):
    data = traversal[1].read_bytes()
    cut = tmp_path / "cut.npz"
    cut.write_bytes(data[: len(data) // 2])
    with pytest.raises(ValueError, match="not a complete granular-quasiparticles run file"):
        sim.load_run(cut)
    with pytest.raises(ValueError, match="is not a file"):
        sim.load_run(tmp_path)


def test_a_missing_run_file_is_file_not_found_naming_its_path(tmp_path):
    absent = tmp_path / "missing.npz"
    with pytest.raises(FileNotFoundError, match="No such granular-quasiparticles run file") as info:
        sim.load_run(absent)
    assert info.value.filename == str(absent) and str(absent) in str(info.value)
    with pytest.raises(FileNotFoundError) as info:
        qp.load_analysis(tmp_path / "no_analysis")
    assert info.value.filename == str(tmp_path / "no_analysis")


def test_a_run_file_of_a_newer_format_asks_for_an_upgrade(traversal, tmp_path):
    newer = tmp_path / "newer.npz"
    with zipfile.ZipFile(traversal[1]) as source, zipfile.ZipFile(newer, "w") as target:
        for item in source.infolist():
            data = source.read(item)
            if item.filename == "__meta__.npy":
                meta = json.loads(str(np.load(source.open(item))))
                meta["version"] = RUN_FORMAT_VERSION + 1
                with target.open(item.filename, "w") as out:
                    np.save(out, np.array(json.dumps(meta)))
                continue
            target.writestr(item, data)
    with pytest.raises(ValueError, match=f"format version {RUN_FORMAT_VERSION + 1} .* upgrade"):
        sim.load_run(newer)


def test_a_damaged_or_newer_analysis_is_a_clear_error(tmp_path):
    chain = sim.Chain.uniform(30, 2.5)
    run = sim.simulate(chain, sim.striker(chain, 1.0), stop=sim.PulseReaches(25))
    folder = qp.analyze(run).save(tmp_path / "a")
    table = folder / "timeline.parquet"
    good = table.read_bytes()
    table.write_bytes(good[: len(good) // 2])
    with pytest.raises(ValueError, match=r"timeline\.parquet is missing, truncated or damaged"):
        qp.load_analysis(folder)
    table.write_bytes(good)
    meta = json.loads((folder / "meta.json").read_text())
    (folder / "meta.json").write_text(json.dumps({**meta, "version": meta["version"] + 1}))
    with pytest.raises(ValueError, match="upgrade it"):
        qp.load_analysis(folder)
    (folder / "meta.json").unlink()
    with pytest.raises(ValueError, match="holds no complete analysis"):
        qp.load_analysis(folder)
    with pytest.raises(ValueError, match="does not exist; create it first"):
        qp.analyze(run).save(tmp_path / "no" / "such" / "folder")
    assert isinstance(qp.load_analysis(qp.analyze(run).save(tmp_path / "b")).genealogy,
                      nx.DiGraph)
