"""The ``qp`` command line (:mod:`qp.cli`), the top of the layers: ``sim`` (the engine) <
``quasiparticle`` (the analysis) < ``studies`` < ``paper_figures`` < ``qp``."""
