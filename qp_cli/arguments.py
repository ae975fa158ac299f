"""Argument types of the command lines: one-line errors, and checks that name the fix.

A bad argument ends a command with one line on stderr, ``PROG: error: MESSAGE``, and exit code
2 (:class:`Parser`); the ``type`` functions here check single arguments, and output paths are
checked before any computation. Every command of ``qp`` (:mod:`qp_cli.cli`) uses them.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, ``PROG: error: MESSAGE`` (exit code 2)."""

    def error(self, message):
        """Print ``message`` as one line on stderr and exit with code 2 (no usage text)."""
        self.exit(2, f"{self.prog}: error: {message}\n")


def _checked(kind, text, ok, what):
    try:
        value = kind(text)
    except ValueError:
        value = None
    if value is None or not ok(value):
        raise argparse.ArgumentTypeError(f"must be {what}; got {text!r}")
    return value


def positive_int(text) -> int:
    """``text`` as an integer >= 1 (an argparse ``type``)."""
    return _checked(int, text, lambda v: v >= 1, "a positive integer")


def nonnegative_int(text) -> int:
    """``text`` as an integer >= 0 (an argparse ``type``)."""
    return _checked(int, text, lambda v: v >= 0, "an integer >= 0")


def positive_float(text) -> float:
    """``text`` as a finite number > 0 (an argparse ``type``)."""
    return _checked(float, text, lambda v: 0 < v < math.inf, "a positive number")


def tolerance(text) -> float:
    """``text`` as a relative tolerance, a number strictly between 0 and 1 (an argparse ``type``)."""
    return _checked(float, text, lambda v: 0 < v < 1, "a relative tolerance between 0 and 1, such as 1e-9")


def _writable(folder: Path, text, not_a_folder: str) -> str:
    """``text``, once ``folder`` is a folder one may write in (else ``not_a_folder``, the error)."""
    if not folder.is_dir():
        raise argparse.ArgumentTypeError(not_a_folder)
    if not os.access(folder, os.W_OK | os.X_OK):
        raise argparse.ArgumentTypeError(f"cannot write to {text}: the folder {folder} is not writable; "
                                         f"give a path in a folder you may write to")
    return text


def output_file(text) -> str:
    """``text`` as the path of a file to write (an argparse ``type``): its folder must exist and
    be writable."""
    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{text} is a folder: give the path of a file")
    return _writable(path.parent, text, f"cannot write to {text}: the folder {path.parent} does not "
                                        f"exist; create it or give a path in an existing folder")


def output_folder(text) -> str:
    """``text`` as a folder to write into, created if need be (an argparse ``type``): the
    nearest part of it that exists must be a writable folder."""
    existing = Path(text).absolute()
    while not existing.exists():
        existing = existing.parent
    return _writable(existing, text, f"cannot write into {text}: {existing} is a file, not a "
                                     f"folder; give another folder")


class DeprecatedAlias(argparse.Action):
    """An option's old name: stores into the new option's ``dest`` and says on stderr, once
    per use, that the old name is deprecated and which to use (list it with
    ``help=argparse.SUPPRESS``)."""

    def __call__(self, parser, namespace, values, option_string=None):
        new = "--" + self.dest.replace("_", "-")
        print(f"{parser.prog}: warning: {option_string} is deprecated; use {new}", file=sys.stderr)
        setattr(namespace, self.dest, values)


def add_quick_and_out(parser: argparse.ArgumentParser, quick: str, out: str, where: str) -> None:
    """The two options of every command that computes a study: ``--quick`` (what it makes
    smaller, ``quick``) and ``--out`` (the folder it writes to, default ``out``: ``where``)."""
    parser.add_argument("--quick", action="store_true", help=quick)
    parser.add_argument("--out", type=output_folder, default=out, help=where)
