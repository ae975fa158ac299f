"""The ``qp`` command line: the top parser and the dispatch to the commands' modules.

The command line sits above every other package: it parses, calls functions that return data
(runs, tables, the studies' reports, the figures) and prints or writes them. The commands live
by what they do:

- :mod:`qp_cli.runs`: ``demo``, ``wave``, ``events``, ``cost``, ``compare`` (one scene each);
- :mod:`qp_cli.engine`: ``bench``, ``kernel``, ``window``, ``stability``, ``convergence`` (the
  engine's speed, accuracy and failures);
- :mod:`qp_cli.programme`: ``study``, ``cache``, ``claims``, ``figures`` (the study programme).

A bad argument ends the command with one line on stderr, ``qp COMMAND: error: MESSAGE``, and
exit code 2: argparse's checks (:mod:`qp_cli.arguments`), the checks that need several arguments,
and the ``ValueError`` with which the library refuses an input. Output paths are checked
before any computation.
"""

from __future__ import annotations

import sys

import numpy as np

from qp_cli import engine, programme, runs
from qp_cli.arguments import Parser


def build_parser() -> Parser:
    """The ``qp`` parser with every command."""
    from sim.storage import package_version

    parser = Parser(prog="qp", description="Granular chains, event by event.")
    parser.add_argument("--version", action="version", version=f"qp {package_version()}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for module in (runs, engine, programme):
        module.register(sub)
    for command in sub.choices.values():   # so that a command's stray argument is its error
        command.set_defaults(command_parser=command)
    parser.commands = dict(sub.choices)   #: name -> the command's parser
    return parser


def main(argv=None) -> int:
    """Run the ``qp`` command of ``argv`` (default: the process's arguments); its exit code.

    2 for a bad argument (argparse exits with it; a ``ValueError`` of the library, whose
    message names the input and the fix, is printed as one line), 1 for a command that ran
    and found a failure; any other exception propagates with its traceback.
    """
    import matplotlib

    matplotlib.use("Agg")  # the command line only writes files
    argv = sys.argv[1:] if argv is None else list(argv)
    prog = "qp"
    try:
        args, stray = build_parser().parse_known_args(argv)
        prog = f"qp {args.command}"
        if stray:
            args.command_parser.error(f"unrecognized arguments: {' '.join(stray)}")
        np.set_printoptions(precision=4)
        return args.func(args)
    except ValueError as err:   # a refused input: its message says which and how to fix it
        print(f"{prog}: error: {' '.join(str(err).split())}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
