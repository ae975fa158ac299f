"""The distribution's metadata: one version everywhere, type-hint markers, the license."""

import argparse
import importlib.util
import inspect
import re
import tomllib
from importlib import metadata
from pathlib import Path

import quasiparticle
import sim
from sim import _version, storage

ROOT = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def test_the_version_is_pyprojects_and_the_same_everywhere():
    installed = metadata.version(PROJECT["name"])
    assert installed == PROJECT["version"]
    assert sim.__version__ == quasiparticle.__version__ == storage.package_version() == installed


def test_a_distribution_that_is_not_installed_has_a_clear_version(monkeypatch):
    def absent(name):
        raise metadata.PackageNotFoundError(name)

    monkeypatch.setattr(metadata, "version", absent)
    assert _version.installed_version() == storage.package_version() == "0+unknown"


PACKAGES = {"sim", "quasiparticle", "studies", "paper_figures", "qp_cli"}


def test_every_package_declares_its_type_hints():
    assert all((ROOT / name / "py.typed").is_file() for name in PACKAGES)


def test_qp_is_the_analysis_and_the_command_alone():
    """No package ``qp`` shadows ``import quasiparticle as qp``: the command line's package is
    ``qp_cli``, and the ``qp`` command runs it."""
    assert importlib.util.find_spec("qp") is None
    import quasiparticle as qp

    assert qp.Analysis is quasiparticle.Analysis
    scripts = metadata.entry_points(group="console_scripts", name="qp")
    assert [script.value for script in scripts] == ["qp_cli.cli:main"]
    assert importlib.util.find_spec("qp_cli.__main__") is not None   # python -m qp_cli


def _default_paths(parser, command=""):
    """``(command, option, default)`` for every path-like default of ``parser``'s commands."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from _default_paths(sub, f"{command} {name}".strip())
        elif action.dest in ("out", "tables", "save", "plot") and isinstance(action.default, str):
            yield command, action.option_strings[0], action.default


def test_no_default_output_is_named_like_a_package_or_written_in_one():
    """A command run from the repository's root writes beside the packages, never into a folder
    that Python would import as one of them."""
    from paper_figures.context import FigureContext
    from qp_cli.cli import build_parser
    from studies.programme import run_study

    defaults = list(_default_paths(build_parser()))
    assert {command for command, _, _ in defaults} >= {"demo", "bench", "stability", "study",
                                                       "cache info", "claims", "figures"}
    defaults += [("FigureContext", "tables", str(FigureContext.tables)),
                 ("run_study", "out", inspect.signature(run_study).parameters["out"].default)]
    clashing = [f"{command} {option} {default}" for command, option, default in defaults
                if Path(default).parts[0] in PACKAGES | {"qp"}]
    assert not clashing, clashing


def test_the_license_is_an_spdx_expression():
    assert PROJECT["license"] == "BSD-3-Clause"
    assert not any(c.startswith("License ::") for c in PROJECT["classifiers"])
    assert metadata.metadata(PROJECT["name"])["License-Expression"] == "BSD-3-Clause"


def test_no_other_file_writes_the_version():
    citation = (ROOT / "CITATION.cff").read_text()
    assert not re.search(r"^version:", citation, flags=re.MULTILINE)   # pyproject's alone
    assert PROJECT["version"] not in (ROOT / "docs" / "conf.py").read_text()
    # the changelog's newest released section is the version reported
    released = re.findall(r"^## \[(\d[^\]]*)\]", (ROOT / "CHANGELOG.md").read_text(),
                          flags=re.MULTILINE)
    assert released and released[0] == PROJECT["version"]
