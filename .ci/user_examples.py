"""What a user runs first, run as a user runs it: the README's Python blocks, then the gallery.

Under the quick start's install alone (``pip install -e .``, no test extra: plain Python, no
pytest), in a temporary folder that takes whatever they write:

- every ```python block of README.md, in order, in one namespace (as tests/test_readme.py
  runs them);
- every docs/examples/plot_*.py, each in a namespace of its own, with matplotlib's Agg backend.

One line per block or example with its wall time (what they print is kept back, but for the
warnings); the first failure prints what it printed and its traceback, and ends the script
with exit code 1 and the failing block's name. The engine's own warnings
(sim.run's AccuracyWarning, StepSizeWarning, BudgetWarning) are failures, as in the test suite.

    .venv/bin/python .ci/user_examples.py
"""

import contextlib
import io
import os
import re
import sys
import tempfile
import time
import traceback
import warnings
from pathlib import Path

os.environ["MPLBACKEND"] = "Agg"   # before anything imports matplotlib

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt

from sim.run import AccuracyWarning, BudgetWarning, StepSizeWarning

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
EXAMPLES = ROOT / "docs" / "examples"


def python_blocks(text):
    """``(first line, code)`` of every ```python block of ``text``, lines counted from 1."""
    return [(text.count("\n", 0, m.start(1)) + 1, m.group(1))
            for m in re.finditer(r"^```python\n(.*?)^```", text, flags=re.S | re.M)]


def run(name, code, filename, namespace):
    """Execute ``code`` in ``namespace``; its wall time, or end the script at a failure."""
    started = time.perf_counter()
    printed, errors = io.StringIO(), io.StringIO()
    try:
        with warnings.catch_warnings(), contextlib.redirect_stdout(printed), \
                contextlib.redirect_stderr(errors):
            for category in (AccuracyWarning, StepSizeWarning, BudgetWarning):
                warnings.simplefilter("error", category)
            exec(compile(code, filename, "exec"), namespace)
    except (Exception, SystemExit):   # an example that exits has failed too
        print(printed.getvalue(), end="")
        print(errors.getvalue(), end="", file=sys.stderr)
        traceback.print_exc()
        sys.stderr.flush()
        print(f"FAILED: {name} ({time.perf_counter() - started:.1f} s)", flush=True)
        sys.exit(1)
    finally:
        plt.close("all")
    seconds = time.perf_counter() - started
    print(f"{seconds:8.1f} s  {name}", flush=True)
    # of what went to stderr (progress bars, mostly), the warnings are shown
    for line in re.split(r"[\r\n]+", errors.getvalue()):
        if "Warning" in line:
            print(f"          {line.strip()}", flush=True)
    return seconds


def main():
    started = time.perf_counter()
    blocks = python_blocks(README.read_text())
    examples = sorted(EXAMPLES.glob("plot_*.py"))
    if not blocks or not examples:
        print(f"FAILED: found {len(blocks)} README blocks and {len(examples)} examples")
        return 1
    with tempfile.TemporaryDirectory(prefix="user_examples_") as folder:
        os.chdir(folder)   # whatever the blocks and examples write lands here
        namespace = {"__name__": "__readme__"}
        for line, code in blocks:
            # padded to its place in the file: a traceback names the README's own line
            run(f"README.md:{line}", "\n" * (line - 1) + code, str(README), namespace)
        for path in examples:
            run(str(path.relative_to(ROOT)), path.read_text(), str(path),
                {"__name__": "__main__", "__file__": str(path)})
        os.chdir(ROOT)
    print(f"{time.perf_counter() - started:8.1f} s  all {len(blocks)} README blocks and "
          f"{len(examples)} examples")
    return 0


if __name__ == "__main__":
    sys.exit(main())
