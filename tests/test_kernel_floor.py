"""The kernel-floor benchmark runs and reports consistent numbers (no speed is asserted)."""

import pytest

from studies.kernel_floor import measure


def test_kernel_floor_rows_are_consistent():
    rows = measure(n_beads=2000, repeat=2)
    assert [r["method"] for r in rows] == ["verlet", "pefrl", "blanes_moan"]
    # kick-first schemes add one evaluation at the start of the timed 20 steps
    assert [r["force_evaluations_per_step"] for r in rows] == pytest.approx([1.05, 4, 6.05])
    for r in rows:
        assert r["ns_per_bead_step"] > 0 and r["floor_ns_per_bead_step"] > 0
        ratio = r["ns_per_bead_step"] / r["floor_ns_per_bead_step"]
        assert ratio == pytest.approx(r["ratio_to_floor"], rel=0.5)   # medians of ratios
        # the force pass alone is part of a contact evaluation: the stricter floor is lower
        assert r["ratio_to_force_pass_floor"] > r["ratio_to_floor"] > 0
