"""The README's Python blocks run as written: in order, in one namespace."""

import re
from pathlib import Path

import matplotlib

README = Path(__file__).resolve().parents[1] / "README.md"


def python_blocks(text):
    """``(first line, code)`` of every ```python block of ``text``, lines counted from 1."""
    return [(text.count("\n", 0, m.start(1)) + 1, m.group(1))
            for m in re.finditer(r"^```python\n(.*?)^```", text, flags=re.S | re.M)]


def test_every_python_block_of_the_readme_runs_in_order(tmp_path, monkeypatch):
    blocks = python_blocks(README.read_text())
    assert len(blocks) >= 3
    matplotlib.use("Agg")
    monkeypatch.chdir(tmp_path)   # whatever the blocks write lands here
    namespace = {"__name__": "__readme__"}
    for line, code in blocks:
        # padded to its place in the file: a traceback names the README's own line
        exec(compile("\n" * (line - 1) + code, str(README), "exec"), namespace)
