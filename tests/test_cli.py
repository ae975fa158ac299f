"""The ``qp`` command line on small scenes."""

import numpy as np
import pytest

from quasiparticle.cli import main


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


def test_cost_runs_on_a_small_chain(capsys):
    assert main(["cost", "--beads", "40", "--repeat", "1", "--rtol", "1e-8"]) == 0
    assert "ratio" in capsys.readouterr().out
