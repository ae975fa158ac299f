"""The kernels' cache is dropped when any kernel module changes (numba checks only each
function's own file)."""

import shutil

from sim import _kernel_cache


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
