"""Sphinx configuration of the granular-quasiparticles documentation.

Build from the repository root (warnings are errors)::

    .venv/bin/python -m sphinx -W --keep-going -b html docs docs/_build/html

The API reference is generated from the numpydoc docstrings (``autosummary``, recursive over
:mod:`sim`, :mod:`quasiparticle`, :mod:`studies` and :mod:`qp_cli`, with
``_templates/autosummary/module.rst``); the gallery runs ``examples/plot_*.py``
(sphinx-gallery); ``model.md`` is read by MyST.
"""

from __future__ import annotations

import ast
import importlib
import os
import pkgutil
import sys
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")
# the sweeps' progress bars (tqdm, on stderr) would land in the gallery's captured output
os.environ.setdefault("TQDM_DISABLE", "1")
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

project = "granular-quasiparticles"
author = "the granular-quasiparticles authors"
copyright = "2026, the granular-quasiparticles authors"
# the one version, pyproject.toml's, as the installed distribution reports it (sim._version)
release = importlib.import_module("sim").__version__
version = ".".join(release.split(".")[:2])

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
templates_path = ["_templates"]
# examples/ holds the gallery's sources; sphinx-gallery turns them into auto_examples/
exclude_patterns = ["_build", "examples", "Thumbs.db", ".DS_Store"]

# -- autodoc, autosummary, numpydoc -----------------------------------------------------------
autosummary_generate = True
autosummary_imported_members = False
autodoc_default_options = {"member-order": "bysource"}
autodoc_typehints = "none"            # the numpydoc sections give the types
numpydoc_show_class_members = False   # autodoc documents the members in place
numpydoc_xref_param_type = False

# -- MyST (docs/model.md, index.md) -----------------------------------------------------------
myst_heading_anchors = 3
# $...$ and $$...$$ math (docs/model.md), and amsmath environments such as align
myst_enable_extensions = ["dollarmath", "amsmath"]

# -- sphinx-gallery -----------------------------------------------------------------------------
sphinx_gallery_conf = {
    "examples_dirs": "examples",
    "gallery_dirs": "auto_examples",
    "backreferences_dir": "gen_modules/backreferences",
    "doc_module": ("sim", "quasiparticle", "studies"),
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "download_all_examples": False,
}

# -- HTML ---------------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = "granular-quasiparticles"
html_theme_options = {"show_toc_level": 2, "navigation_with_keys": False}


# -- the packages' exported names ---------------------------------------------------------------
# sim and quasiparticle re-export their public API (sim.Chain is sim.chain.Chain). Each name
# is documented once, in the module that defines it; the package's page lists the exported
# names with links there, and a reference to sim.Chain (or to Chain inside sim) is pointed
# at sim.chain.Chain.

def _exports(package):
    """The defining paths (``module.name``) of the names ``package`` lists in ``__all__``."""
    module = importlib.import_module(package)
    paths = []
    for name in module.__all__:
        obj = getattr(module, name)
        home = getattr(obj, "__module__", None) if isinstance(obj, type) or callable(obj) \
            else _imported_from(module, name)
        paths.append(f"{home}.{name}")
    return paths


def _imported_from(module, name):
    """The module ``module``'s source imports ``name`` from (data have no ``__module__``)."""
    for node in ast.walk(ast.parse(Path(module.__file__).read_text())):
        if isinstance(node, ast.ImportFrom) and any(a.name == name for a in node.names):
            return node.module
    return module.__name__


def _shadowed(package):
    """Submodules of ``package`` hidden behind an exported name of the same spelling
    (``sim.simulate`` is the function). autosummary would document the name instead of the
    module, so these modules get a page of their own (:func:`_write_shadowed_pages`)."""
    module = importlib.import_module(package)
    return [f"{package}.{info.name}" for info in pkgutil.iter_modules(module.__path__)
            if not info.name.startswith("_") and info.name in module.__all__]


api_exports = {package: _exports(package) for package in ("sim", "quasiparticle")}
api_aliases = {f"{package}.{path.rsplit('.', 1)[1]}": path
               for package, paths in api_exports.items() for path in paths}
api_shadowed = {package: _shadowed(package) for package in api_exports}
autosummary_context = {"api_exports": api_exports, "api_shadowed": api_shadowed}


def _canonical(name):
    """``module.name[.attribute]`` for an exported ``package.name[.attribute]``, else None."""
    for alias, path in api_aliases.items():
        if name and (name == alias or name.startswith(alias + ".")):
            return path + name[len(alias):]
    return None


def _exported_names_transform():
    """A post-transform that runs before Sphinx resolves references. A reference that does
    not name a documented object (other than a module) as written or inside its module is
    tried as an exported name (``sim.Chain``; ``Chain`` inside :mod:`sim`; ``Run`` inside any
    module of :mod:`sim`) and pointed at the defining module. Running first, it makes
    ``:func:`sim.simulate``` the function, not the module of that name; ``:mod:`` references
    are left alone."""
    from sphinx import addnodes
    from sphinx.transforms.post_transforms import SphinxPostTransform

    class ExportedNames(SphinxPostTransform):
        default_priority = 5   # ReferencesResolver runs at 10

        def run(self, **kwargs):
            objects = self.env.get_domain("py").objects
            for node in self.document.findall(addnodes.pending_xref):
                if node.get("refdomain") != "py" or node.get("reftype") == "mod":
                    continue
                target, context = node.get("reftarget", ""), node.get("py:module") or ""
                package = context.partition(".")[0]
                names = [target, f"{context}.{target}" if context else None,
                         f"{package}.{target}" if package in api_exports else None]
                for name in filter(None, names):
                    if name in objects and objects[name].objtype != "module":
                        break                      # it resolves as written
                    canonical = _canonical(name)
                    if canonical in objects:
                        node["reftarget"] = canonical
                        break

    return ExportedNames


def _write_shadowed_pages(app):
    """The page of each shadowed module (:func:`_shadowed`), beside autosummary's pages."""
    folder = Path(app.srcdir) / "generated"
    folder.mkdir(exist_ok=True)
    for name in (m for modules in api_shadowed.values() for m in modules):
        text = (f"{name}\n{'=' * len(name)}\n\n.. automodule:: {name}\n   :members:\n"
                f"   :undoc-members:\n   :show-inheritance:\n   :member-order: bysource\n")
        page = folder / f"{name}.rst"
        if not page.exists() or page.read_text() != text:
            page.write_text(text)


# -- long values --------------------------------------------------------------------------------
# A module constant is shown with its value; a long one (the claims dict, a coefficient
# matrix) by its type and size instead, the source has the rest.

def _short_description(describe, limit=80):
    def short(obj, *args, **kwargs):
        text = describe(obj, *args, **kwargs)
        if len(text) <= limit:
            return text
        shape = getattr(obj, "shape", None)
        if shape is not None:
            return f"<{type(obj).__name__}, shape {tuple(shape)}>"
        try:
            return f"<{type(obj).__name__} of {len(obj)}>"
        except TypeError:
            return f"<{type(obj).__name__}>"

    short.wrapped = describe
    return short


def _shorten_values():
    # Sphinx >= 9's autodoc looks object_description up in sphinx.util.inspect at each call;
    # the class-based autodoc (Sphinx < 9, and its legacy mode) imported it by name
    for name in ("sphinx.util.inspect", "sphinx.ext.autodoc",
                 "sphinx.ext.autodoc._legacy_class_based._documenters"):
        try:
            module = importlib.import_module(name)
        except ImportError:
            continue
        describe = getattr(module, "object_description", None)
        if describe is not None and not hasattr(describe, "wrapped"):
            module.object_description = _short_description(describe)


def setup(app):
    _shorten_values()
    app.connect("builder-inited", _write_shadowed_pages)
    app.add_post_transform(_exported_names_transform())
