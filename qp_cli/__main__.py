"""``python -m qp_cli``: the ``qp`` command."""

import sys

from qp_cli.cli import main

if __name__ == "__main__":
    sys.exit(main())
