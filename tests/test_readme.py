"""The README's Python blocks run as written: in order, in one namespace."""

import importlib.util
from pathlib import Path

import matplotlib

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
# the blocks as .ci/user_examples.py finds them, under the quick start's install
_spec = importlib.util.spec_from_file_location("user_examples", ROOT / ".ci" / "user_examples.py")
_user_examples = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_user_examples)
python_blocks = _user_examples.python_blocks


def test_every_python_block_of_the_readme_runs_in_order(tmp_path, monkeypatch):
    blocks = python_blocks(README.read_text())
    assert len(blocks) >= 3
    matplotlib.use("Agg")
    monkeypatch.chdir(tmp_path)   # whatever the blocks write lands here
    namespace = {"__name__": "__readme__"}
    for line, code in blocks:
        # padded to its place in the file: a traceback names the README's own line
        exec(compile("\n" * (line - 1) + code, str(README), "exec"), namespace)
