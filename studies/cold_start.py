"""The first fixed-step run on a fresh install: how long it takes, and which kernels it compiles.

A run's kernels are compiled by numba on their first call and kept in its on-disk cache, so the
first run after an install (or after an edit of a kernel module) pays for compiling them.
:func:`first_run` measures that in a fresh Python process whose numba cache is an empty folder:
the run's wall and processor time and, for every function compiled, the time spent compiling
it, its callees' compiling left out (a function's callees compile inside it). ``qp kernel
--cold`` prints it.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile

import pandas as pd

import sim

# The child process: one run with numba's compile events recorded. Each event's time less
# its nested events' is the function's own compiling.
_CHILD = """
import json, sys, time
from numba.core import event
import sim, sim.compiled
exponent, method, n_beads = float(sys.argv[1]), sys.argv[2], int(sys.argv[3])
chain = sim.Chain.uniform(n_beads, exponent, mass=2.05e-3,
                          prefactor=sim.hertz_prefactor(4e-3, 2.26e11, 0.3))
state = sim.striker(chain, 0.11)
started, cpu = time.perf_counter(), time.process_time()
with event.install_recorder("numba:compile") as recorder:
    run = sim.simulate(chain, state, stop=sim.PulseReaches(n_beads - 10), method=method, dt=1e-6)
wall, cpu = time.perf_counter() - started, time.process_time() - cpu
stack, own, total = [], {}, 0.0
for stamp, ev in recorder.buffer:
    if ev.is_start:
        stack.append([ev.data["dispatcher"].py_func.__qualname__, stamp, 0.0])
        continue
    name, start, nested = stack.pop()
    own[name] = own.get(name, 0.0) + stamp - start - nested
    if stack:
        stack[-1][2] += stamp - start
    else:
        total += stamp - start
laws = sorted({t.instance_class.__name__ for sig in sim.compiled.contact_forces.signatures
               for t in sig if hasattr(t, "instance_class")})
print(json.dumps({"status": run.status.value, "wall": wall, "cpu": cpu, "compile": total,
                  "laws": laws, "own": own}))
"""


def first_run(exponent: float = 2.5, method: str = "blanes_moan", n_beads: int = 200) -> dict:
    """The first fixed-step run of a struck chain in a fresh process with an empty numba cache.

    Parameters
    ----------
    exponent : float
        The contact exponent of every contact (2.5: Hertz; a multiple of 1/2; any other).
    method : str
        A fixed-step scheme of :data:`sim.FIXED_STEP_METHODS`.
    n_beads : int
        Beads of the steel chain (4 mm beads struck at 0.11 m/s, ``dt = 1 us``), run until the
        pulse reaches bead ``n_beads - 10``.

    Returns
    -------
    dict
        ``status`` of the run, ``wall`` and ``cpu`` (s) of the ``sim.simulate`` call,
        ``compile`` (s, summed over the outermost compilations), ``laws``, the force laws the
        force pass was compiled for (:mod:`sim.compiled`), and ``kernels``, a table of the
        functions compiled (``function, own_s``: compiling each, its callees left out), the
        longest first.
    """
    if method not in sim.FIXED_STEP_METHODS:
        raise ValueError(f"method must be a fixed-step scheme; got {method!r}")
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        out = subprocess.run([sys.executable, "-c", _CHILD, str(exponent), method, str(n_beads)],
                             env=env, capture_output=True, text=True, check=False)
    if out.returncode != 0:
        raise RuntimeError(f"the first run failed:\n{out.stderr[-2000:]}")
    result = json.loads(out.stdout.strip().splitlines()[-1])
    own = result.pop("own")
    result["kernels"] = (pd.DataFrame({"function": list(own), "own_s": list(own.values())})
                         .sort_values("own_s", ascending=False, ignore_index=True))
    return result
