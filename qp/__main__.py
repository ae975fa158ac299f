"""``python -m qp``: the ``qp`` command."""

import sys

from qp.cli import main

sys.exit(main())
