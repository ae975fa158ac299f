"""The kernels' cache is dropped when any kernel module changes (numba checks only each
function's own file)."""

import shutil

import numba
import pytest

from sim import _kernel_cache
from studies.cold_start import first_run


def test_a_changed_kernel_module_drops_every_cached_kernel(tmp_path):
    package = tmp_path / "pkg"
    package.mkdir()
    for name in _kernel_cache.KERNEL_MODULES:
        shutil.copy(_kernel_cache.Path(_kernel_cache.__file__).parent / name, package / name)
    cache = package / "__pycache__"
    cache.mkdir()
    assert _kernel_cache.refresh(package)            # no stamp yet: a fresh cache
    (cache / "window.advance-1.py311.nbi").write_bytes(b"index")
    (cache / "window.advance-1.py311.1.nbc").write_bytes(b"code")
    assert not _kernel_cache.refresh(package)        # nothing changed: kept
    assert len(list(cache.glob("*.nb?"))) == 2
    with open(package / "power.py", "a") as source:  # a callee in another module changes
        source.write("\n# changed\n")
    assert _kernel_cache.refresh(package)
    assert not list(cache.glob("*.nb?"))
    assert not _kernel_cache.refresh(package)


def test_a_kernel_that_compiles_says_so_once_and_a_compiled_one_says_nothing(capsys):
    kernel = numba.njit(lambda x: 2.0 * x)
    with _kernel_cache.compile_notice("the doubling kernel"):
        assert kernel(1.5) == 3.0
        assert kernel(2) == 4   # a second signature in the same block: no second line
    err = capsys.readouterr().err
    assert err.count("sim: compiling the doubling kernel") == 1, err
    with _kernel_cache.compile_notice("the doubling kernel"):
        assert kernel(0.5) == 1.0   # compiled already: silent
    assert capsys.readouterr().err == ""


@pytest.mark.slow
def test_a_first_hertz_run_compiles_the_hertz_law_alone():
    """On an empty cache a Hertz chain's fixed-step run compiles its own law's loops and no
    other, and a composition that starts with a kick no lone drift."""
    first = first_run(2.5, "blanes_moan", n_beads=60)
    assert first["status"] == "success"
    assert first["laws"] == ["HertzLaw"]
    functions = set(first["kernels"]["function"])
    assert {"advance", "splitting_step", "_kick_drift_pass"} <= functions
    assert "_drift" not in functions
