"""The layer rule: each package imports only the packages below it.

``sim`` (the engine) < ``quasiparticle`` (the analysis) < ``studies`` < ``paper_figures`` <
``qp_cli`` (the command line, the ``qp`` command). Every import counts, at the top of a module
or inside a function, and so does a module named in a string
(``importlib.import_module("studies.x")``), so a dependency cannot hide from the rule. Read
from the source (``ast``), nothing is imported.
"""

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
LAYERS = ("sim", "quasiparticle", "studies", "paper_figures", "qp_cli")
RANK = {name: rank for rank, name in enumerate(LAYERS)}
MODULE_NAME = re.compile(rf"({'|'.join(LAYERS)})(\.\w+)+")



def modules(package):
    return sorted((ROOT / package).rglob("*.py"))


def named_modules(path):
    """``(line, module)`` for every project module that ``path`` imports or names in a string."""
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        elif isinstance(node, ast.Constant) and isinstance(node.value, str) \
                and MODULE_NAME.fullmatch(node.value.split(":")[0]):
            names = [node.value.split(":")[0]]
        else:
            continue
        for name in names:
            if name.split(".")[0] in RANK:
                yield node.lineno, name


@pytest.mark.parametrize("package", LAYERS)
def test_a_package_uses_only_the_packages_below_it(package):
    above = [f"{path.relative_to(ROOT)}:{line}: {name}"
             for path in modules(package) for line, name in named_modules(path)
             if RANK[name.split(".")[0]] > RANK[package]]
    assert not above, f"{package} reaches up to: " + "; ".join(above)


def calls_simulate(path):
    """Whether the module calls ``sim.simulate`` (as ``sim.simulate`` or an imported name)."""
    tree = ast.parse(path.read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr == "simulate" \
                and isinstance(node.value, ast.Name) and node.value.id == "sim":
            return True
        if isinstance(node, ast.ImportFrom) and node.module in ("sim", "sim.simulate") \
                and any(alias.name == "simulate" for alias in node.names):
            return True
    return False


def test_no_figure_runs_a_simulation():
    simulating = sorted(path.stem for path in modules("paper_figures") if calls_simulate(path))
    assert not simulating, (f"figures that call sim.simulate: {simulating}; a figure reads a "
                            f"study's tables or calls a study's functions")


#: The modules below the figures that may draw: a run's own velocity map (:meth:`sim.Run.plot`)
#: and the analysis's plots.
DRAWING = ("sim/plotting.py", "quasiparticle/plots.py")


def matplotlib_imports(tree, *, in_functions=True):
    """The nodes of ``tree`` that import matplotlib or one of its modules (with
    ``in_functions=False``, those that run at import time: none inside a function)."""
    def nodes(node):
        yield node
        for child in ast.iter_child_nodes(node):
            if in_functions or not isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
                yield from nodes(child)

    return [node for node in nodes(tree) if isinstance(node, ast.Import | ast.ImportFrom)
            and any(name.split(".")[0] == "matplotlib" for name in (
                [a.name for a in node.names] if isinstance(node, ast.Import)
                else [node.module or ""]))]


def test_the_engine_and_the_studies_draw_nothing():
    """Only the figures, the command line and two modules below them touch matplotlib: the
    analysis's plots (:mod:`quasiparticle.plots`) and, in the engine, :mod:`sim.plotting`, the
    velocity map of :meth:`sim.Run.plot`. That one is the engine's because drawing a run's own
    data (its velocities on the dense output, in its chain's units) needs no analysis, and a
    run should show itself without one. Otherwise the engine and the studies compute, and what
    they draw is a figure's. The two import matplotlib inside their functions only, so that
    ``import sim`` and ``import quasiparticle`` never load it."""
    drawing = [f"{path.relative_to(ROOT)}:{node.lineno}"
               for package in ("sim", "quasiparticle", "studies") for path in modules(package)
               if path.relative_to(ROOT).as_posix() not in DRAWING
               for node in matplotlib_imports(ast.parse(path.read_text()))]
    assert not drawing, "matplotlib imported by: " + "; ".join(drawing)
    at_import = [f"{name}:{node.lineno}" for name in DRAWING
                 for node in matplotlib_imports(ast.parse((ROOT / name).read_text()),
                                                in_functions=False)]
    assert not at_import, "matplotlib imported at the top of: " + "; ".join(at_import)


def test_the_rule_sees_an_import_inside_a_function_and_a_module_named_in_a_string(tmp_path):
    module = tmp_path / "probe.py"
    module.write_text("def f():\n    from studies import bench\n\n"
                      "COMMANDS = {'figures': 'paper_figures.build:main'}\n")
    assert sorted(name for _, name in named_modules(module)) == ["paper_figures.build", "studies"]


def test_the_drawing_rule_tells_an_import_at_import_time_from_one_in_a_function():
    tree = ast.parse("import matplotlib\ndef f():\n    import matplotlib.pyplot as plt\n"
                     "class C:\n    from matplotlib import colors\n")
    assert [node.lineno for node in matplotlib_imports(tree)] == [1, 3, 5]
    assert [node.lineno for node in matplotlib_imports(tree, in_functions=False)] == [1, 5]


def test_no_figure_imports_another_figure():
    """Figures share what they measure through the studies; only the figures' common frame
    (:mod:`paper_figures.context`), their house style and its automated look, and the index
    that builds them all are shared."""
    shared = {"paper_figures", "paper_figures.context", "paper_figures.style",
              "paper_figures.look"}
    crossing = [f"{path.stem}:{line}: {name}" for path in modules("paper_figures")
                if path.stem not in ("build", "__init__")
                for line, name in named_modules(path)
                if name.startswith("paper_figures") and name not in shared]
    assert not crossing, "figures importing figures: " + "; ".join(crossing)


def test_no_module_imports_itself_through_others():
    """No import cycle among the project's modules, counting the imports inside functions
    (which would otherwise hide one). ``from package import module`` imports that module;
    any other ``from package import name`` imports the package's ``__init__``."""
    import networkx as nx

    paths = {".".join(p.relative_to(ROOT).with_suffix("").parts).removesuffix(".__init__"): p
             for package in LAYERS for p in modules(package)}
    graph = nx.DiGraph()
    for name, path in paths.items():
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                targets = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                submodules = [f"{node.module}.{a.name}" for a in node.names
                              if f"{node.module}.{a.name}" in paths]
                targets = submodules + ([node.module] if len(submodules) < len(node.names) else [])
            else:
                continue
            graph.add_edges_from((name, t) for t in targets if t in paths and t != name)
    cycles = sorted(nx.simple_cycles(graph), key=len)
    assert not cycles, "import cycles: " + "; ".join(" -> ".join(c + c[:1]) for c in cycles[:5])
