"""The kernel-floor benchmark runs and reports consistent numbers (no speed is asserted)."""

import pytest

from studies.kernel_floor import measure


def test_kernel_floor_rows_are_consistent():
    rows = measure(n_beads=2000, repeat=2)
    assert [r["method"] for r in rows] == ["verlet", "pefrl", "blanes_moan"]
    # kick-first schemes add one evaluation at the start of the timed 20 steps
    assert [r["force_evaluations_per_step"] for r in rows] == pytest.approx([1.05, 4, 6.05])
    # timings only as far as they are facts of the row, not of the machine's noise (which
    # of two timed floors is lower, or how medians of ratios compare, is the benchmark's)
    for r in rows:
        assert r["ns_per_bead_step"] > 0 and r["floor_ns_per_bead_step"] > 0
        assert r["ratio_to_floor"] > 0 and r["ratio_to_force_pass_floor"] > 0
