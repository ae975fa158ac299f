"""The ``qp`` command line (:mod:`qp_cli.cli`), the top of the layers: ``sim`` (the engine) <
``quasiparticle`` (the analysis) < ``studies`` < ``paper_figures`` < ``qp_cli``.

The package is named ``qp_cli``, not ``qp``, so that ``import quasiparticle as qp`` is the
only ``qp`` a script sees; the command it installs is still ``qp``."""
