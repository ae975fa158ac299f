"""The ``qp`` command line on small scenes, and how it refuses bad arguments."""

import dataclasses
import math
import time

import numpy as np
import pandas as pd
import pytest

import sim
from qp_cli.cli import build_parser, main


def test_demo_prints_a_summary_and_writes_a_png(tmp_path, capsys):
    out = tmp_path / "demo.png"
    assert main(["demo", "--beads", "60", "--at", "20", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "reflected energy" in text and "energy error" in text
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
    import matplotlib.image

    image = matplotlib.image.imread(out)
    assert image.shape[0] > 300 and np.std(image[..., :3]) > 0.05  # not a blank canvas


def test_wave_reports_peak_ratio_and_speed_near_the_continuum(capsys):
    assert main(["wave", "--beads", "70", "--first", "20", "--last", "45", "--rtol", "1e-9"]) == 0
    lines = capsys.readouterr().out.splitlines()
    values = {line.split("  ")[1].strip(): line.split()[-2] for line in lines if "m/s" in line[-4:]}
    speed = float(values["wave speed, beads 20 -> 45"])
    theory = float(values["continuum (Nesterenko) speed at that peak"])
    assert speed == pytest.approx(theory, rel=0.03)


def test_compare_lists_every_requested_method(capsys):
    assert main(["compare", "--beads", "30", "--rtol", "1e-7", "--methods", "DOP853", "VODE"]) == 0
    text = capsys.readouterr().out
    assert "DOP853" in text and "VODE" in text and "energy_error" in text


def test_events_prints_the_gap_sequence_and_writes_csv_and_png(tmp_path, capsys):
    out, png = tmp_path / "events.csv", tmp_path / "events.png"
    assert main(["events", "hertz", "--beads", "40", "--rtol", "1e-9", "--out", str(out),
                 "--plot", str(png)]) == 0
    text = capsys.readouterr().out
    assert "gap events on contacts" in text
    import pandas as pd

    table = pd.read_csv(out)
    assert {"t", "kind", "contact", "bead", "cluster"} <= set(table.columns)
    assert (table["kind"] == "gap_open").any()
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_events_keeps_the_run_and_its_analysis(tmp_path, capsys):
    """What qp events --save keeps reads back: the run's dense output and the same tables."""
    import quasiparticle as qp

    folder = tmp_path / "kept"
    assert main(["events", "hertz", "--beads", "40", "--rtol", "1e-9", "--save",
                 str(folder)]) == 0
    assert f"kept the run in {folder / 'run.npz'}" in capsys.readouterr().out
    run, kept = sim.load_run(folder / "run.npz"), qp.load_analysis(folder / "analysis")
    assert run.n_stored_steps > 10 and run.chain.n_beads == 40
    pd.testing.assert_frame_equal(qp.analyze(run).timeline, kept.timeline)
    (tmp_path / "file").write_text("")
    with pytest.raises(SystemExit) as stop:
        main(["events", "hertz", "--save", str(tmp_path / "file" / "kept")])
    assert stop.value.code == 2 and "is a file, not a folder" in capsys.readouterr().err


def test_events_reads_the_impurity_mass_from_the_reflection(capsys):
    """The impurity scene's two beads move as one: the table qp events prints
    (quasiparticle.reflection_mass, masses over the bead mass) reads back about their mass."""
    assert main(["events", "impurity"]) == 0
    lines = capsys.readouterr().out.splitlines()
    header = next(i for i, line in enumerate(lines) if line.split()[:2] == ["bead", "v_in"])
    row = dict(zip(lines[header].split(), map(float, lines[header + 1].split()), strict=True))
    assert row["bead"] == 45 and row["cluster_mass"] == 2.0
    assert row["effective_mass"] == pytest.approx(2.0, rel=0.05)
    assert row["effective_over_cluster"] == pytest.approx(1.0, rel=0.05)


def test_cost_runs_on_a_small_chain(capsys):
    assert main(["cost", "--beads", "40", "--repeat", "1", "--rtol", "1e-8"]) == 0
    assert "ratio" in capsys.readouterr().out


def refused(argv, capsys):
    """Run ``qp argv``: it must exit with code 2 and one line on stderr, which is returned."""
    try:
        code = main(argv)
    except SystemExit as stop:   # argparse's own checks
        code = stop.code
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"qp {argv[0]}: error: "), lines[0]
    return lines[0]


@pytest.mark.parametrize(("argv", "says"), [
    (["wave", "--beads", "-5"], "argument --beads: must be a positive integer; got '-5'"),
    (["wave", "--rtol", "5"], "argument --rtol: must be a relative tolerance between 0 and 1"),
    (["wave", "--beads", "100"], "need --first < --last < --beads; got 50, 120, 100"),
    (["demo", "--beads", "10"], "--beads must exceed --at + 15 = 65"),
    (["demo", "--at", "0"], "argument --at: must be a positive integer"),
    (["events", "hertz", "--contacts", "5", "500"], "0 <= FIRST <= LAST < 99"),
    (["events", "interface-down", "--beads", "10"], "--beads 10 does not fit the scene interface-down"),
    (["compare", "--methods", "Euler"], "argument --methods: invalid choice: 'Euler'"),
    (["study", "impurity", "--workers", "0"], "argument --workers: must be a positive integer"),
    (["study", "nowhere"], "argument NAME: invalid choice: 'nowhere'"),
    (["bench", "--repeat", "0"], "argument --repeat: must be a positive integer"),
    (["stability", "--energy-bound", "-1"], "argument --energy-bound: must be a positive number"),
    (["stability", "--workers", "0"], "argument --workers: must be a positive integer"),
    (["kernel", "--beads", "2"], "n_beads must be an integer >= 3"),
    (["window", "--lengths", "5"], "lengths must be chain lengths above 60 beads"),
    (["figures", "--workers", "0"], "argument --workers: must be a positive integer"),
])
def test_a_bad_argument_is_one_line_and_exit_code_2_before_any_run(argv, says, capsys, monkeypatch):
    def never(*args, **kwargs):
        raise AssertionError("simulated despite a bad argument")

    monkeypatch.setattr(sim, "simulate", never)
    assert says in refused(argv, capsys)


@pytest.mark.parametrize("argv", [["cost", "--beads", "40", "--rtol", "1e-20"],
                                  ["bench", "--quick", "--beads", "1"]])
def test_an_input_the_library_refuses_is_one_line_and_exit_code_2(argv, capsys):
    line = refused(argv, capsys)
    assert "rtol >= " in line or "n_beads >= 2" in line


def test_an_unexpected_error_keeps_its_traceback(monkeypatch):
    from studies import detector_cost

    def broken(*args):
        raise RuntimeError("a bug")

    monkeypatch.setattr(detector_cost, "measure", broken)
    with pytest.raises(RuntimeError, match="a bug"):
        main(["cost"])


@pytest.mark.parametrize("where", ["missing/events.csv", "file/events.csv", "."])
def test_an_output_file_is_checked_before_the_run(where, tmp_path, capsys, monkeypatch):
    (tmp_path / "file").write_text("")
    monkeypatch.chdir(tmp_path)
    for option in ("--out", "--plot"):
        line = refused(["events", "hertz", option, where], capsys)
        assert f"argument {option}: " in line
        assert ("is a folder" if where == "." else "does not exist; create it") in line


@pytest.mark.parametrize("command", [["study", "interface", "--quick"], ["bench", "--quick"],
                                     ["stability", "--quick"], ["figures", "--quick"], ["claims"]])
def test_an_output_folder_under_a_file_is_refused_before_the_run(command, tmp_path, capsys):
    (tmp_path / "file").write_text("")
    option = "--tables" if command == ["claims"] else "--out"
    line = refused([*command, option, str(tmp_path / "file" / "out")], capsys)
    assert f"argument {option}: " in line and "is a file, not a folder" in line
    assert not (tmp_path / "file" / "out").exists()


@pytest.mark.slow
def test_an_unreachable_scheduler_is_one_line_within_seconds(tmp_path, capsys):
    started = time.perf_counter()
    line = refused(["study", "interface", "--quick", "--out", str(tmp_path), "--scheduler",
                    "tcp://127.0.0.1:1"], capsys)
    assert time.perf_counter() - started < 60   # the sweep waits CONNECT_TIMEOUT (5 s) for it
    assert "tcp://127.0.0.1:1" in line and "dask scheduler" in line and "drop --scheduler" in line


def test_a_study_with_a_failed_point_exits_1_and_lists_it(tmp_path, monkeypatch, capsys):
    from studies import lammps_check

    def flaky(*, engine, method, n_beads):
        if method == "blanes_moan":
            raise RuntimeError("this point fails")
        return dict.fromkeys(lammps_check.COLUMNS, math.nan) | {
            "engine": engine, "method": method, "n_beads": n_beads, "message": "",
            "status": "skipped" if engine == "lammps" else "success"}

    # in-process: it runs with workers=1
    monkeypatch.setattr(lammps_check, "STUDY", dataclasses.replace(lammps_check.STUDY,
                                                                   run_point=flaky))
    assert main(["study", "lammps_check", "--quick", "--out", str(tmp_path)]) == 1
    captured = capsys.readouterr()
    assert "4 points (4 run, 0 cached, 1 failed" in captured.out   # the tables are still written
    assert (tmp_path / "lammps_check_quick.parquet").exists()
    assert captured.err.splitlines()[-2:] == [
        "qp study lammps_check: 1 of 4 points failed (parameters: status: error):",
        "  engine=toolkit, method=blanes_moan, n_beads=100: exception: RuntimeError: this point fails"]


def test_failed_points_are_listed_up_to_ten():
    from studies.programme import describe_failures, failed_points

    table = pd.DataFrame({"x": range(14), "y": 1.0, "status": ["success", "inaccurate"] + ["max_steps"] * 12,
                          "error": None})
    failed = failed_points(table)
    lines = describe_failures(failed, ["x"]).splitlines()
    assert len(failed) == 12 and len(lines) == 11
    assert lines[0] == "  x=2: max_steps" and lines[-1] == "  ... and 2 more"


def test_version(capsys):
    from importlib.metadata import version

    with pytest.raises(SystemExit) as stop:
        main(["--version"])
    assert stop.value.code == 0
    assert capsys.readouterr().out == f"qp {version('granular-quasiparticles')}\n"


@pytest.mark.parametrize("command", sorted(build_parser().commands))
def test_every_command_names_itself_in_its_help(command, capsys):
    with pytest.raises(SystemExit) as stop:
        main([command, "--help"])
    assert stop.value.code == 0
    assert capsys.readouterr().out.startswith(f"usage: qp {command}")


def test_every_command_counts_its_processes_with_workers(capsys):
    parser = build_parser()
    for name, command in parser.commands.items():
        assert "--jobs" not in command.format_help(), name
    assert "--workers" in parser.commands["stability"].format_help()
    assert parser.parse_args(["stability"]).workers == 1
    assert parser.parse_args(["stability", "--workers", "3"]).workers == 3
    # the old name still works, unlisted, and says which to use
    assert parser.parse_args(["stability", "--jobs", "2"]).workers == 2
    assert "qp stability: warning: --jobs is deprecated; use --workers" in capsys.readouterr().err


def test_the_study_help_says_what_each_study_does(capsys):
    from studies.programme import STUDIES

    with pytest.raises(SystemExit):
        main(["study", "--help"])
    listed = capsys.readouterr().out.split("\nstudies:\n")[1].splitlines()
    names = {line.split()[0] for line in listed if line.startswith("  ") and line[2] != " "}
    assert names == set(STUDIES)
    assert ("  interface     Exponent interfaces: the reflected energy over (n1, n2), and its "
            "collapse.") in listed
