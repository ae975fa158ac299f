"""``python -m qp``: the ``qp`` command."""

import sys

from qp.cli import main

if __name__ == "__main__":
    sys.exit(main())
