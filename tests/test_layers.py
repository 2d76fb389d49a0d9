"""The package's layers: data flows one way, and no module imports one above it.

Every module of ``ttb`` is parsed with :mod:`ast` (function bodies included, so imports hidden
inside functions count too). The layer order is declared once, below; a module may import from
its own layer or a lower one, never from a higher one, and the module graph has no cycle.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "ttb"

#: Lowest first. A prefix names a module or a whole package; the longest prefix wins.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("ttb._version", "ttb.errors"),
    ("ttb.params",),
    ("ttb.wavelets",),
    ("ttb.model", "ttb.trains"),
    ("ttb.crossing", "ttb.crossing_model"),
    ("ttb.solvers.newmark", "ttb.solvers.options", "ttb.solvers.guards", "ttb.solvers._linalg"),
    ("ttb.solvers._kernel", "ttb.solvers._factor", "ttb.solvers.coupled", "ttb.solvers._numpy_loop",
     "ttb.solvers.monolithic"),
    ("ttb.solvers.iteration", "ttb.solvers.stability", "ttb.solvers.modal"),
    ("ttb.solvers.wdomain.padding", "ttb.solvers.wdomain._simd"),
    ("ttb.solvers._kernel_batch", "ttb.solvers.batch"),
    ("ttb.solvers.wdomain._kernel",),
    ("ttb.solvers.wdomain.along_b",),
    ("ttb.solvers.wdomain.moving_mass",),
    ("ttb.solvers.wdomain.solve",),
    ("ttb.solvers.wdomain",),
    ("ttb.solvers", "ttb.solvers.modal_interaction"),
    ("ttb.simulate",),
    ("ttb.analysis.energy",),
    ("ttb.sweep",),
    ("ttb.analysis",),
    ("ttb.data",),
    ("ttb.analysis.labelled",),
    ("ttb.plot",),
    ("ttb.tables",),
    ("ttb.explorer",),
    ("ttb.cli",),
    ("ttb.__main__", "ttb"),
)


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(ROOT.rglob("*.py")):
        rel = path.relative_to(ROOT.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def layer_of(module: str) -> int:
    best, rank = -1, None
    for i, names in enumerate(LAYERS):
        for name in names:
            if (module == name or module.startswith(name + ".")) and len(name) > best:
                best, rank = len(name), i
    if rank is None:
        raise AssertionError(f"module {module} is in no layer: add it to LAYERS")
    return rank


def _package_init_rank(module: str) -> bool:
    """``ttb.x/__init__`` re-exports its own submodules: it sits on top of its package."""
    path = MODULES[module]
    return path.name == "__init__.py"


def imports_of(module: str) -> set[str]:
    """Every ``ttb`` module that ``module`` imports, at any depth of its body."""
    path = MODULES[module]
    return imports_in(path.read_text(), module, path.name == "__init__.py")


def imports_in(source: str, module: str, is_package: bool = False) -> set[str]:
    """The ``ttb`` modules imported anywhere in ``source`` (the text of ``module``)."""
    tree = ast.parse(source)
    pkg = module if is_package else module.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = pkg.split(".")
                base = base[: len(base) - (node.level - 1)]
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            subs = [f"{mod}.{a.name}" for a in node.names]
            # ``from pkg import submodule`` depends on the submodule, not the package face
            names = subs if all(n in MODULES for n in subs) else [mod] + subs
        else:
            continue
        for name in names:
            if not (name == "ttb" or name.startswith("ttb.")):
                continue
            # the longest prefix that is a module
            parts = name.split(".")
            while parts and ".".join(parts) not in MODULES:
                parts.pop()
            if parts:
                target = ".".join(parts)
                if target != module:
                    found.add(target)
    return found


def test_every_module_has_a_layer():
    for m in MODULES:
        layer_of(m)


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_upward_import(module):
    here = layer_of(module)
    up = []
    for target in sorted(imports_of(module)):
        if _package_init_rank(module) and target.startswith(module + "."):
            continue  # a package's face re-exports its own submodules
        if module == "ttb":
            continue
        if layer_of(target) > here:
            up.append(f"{target} (layer {layer_of(target)})")
    assert not up, f"{module} (layer {here}) imports from above: {', '.join(up)}"


def test_no_cycles():
    graph = {m: {t for t in imports_of(m) if not (_package_init_rank(m)
                                                 and t.startswith(m + "."))}
             for m in MODULES if m != "ttb"}
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> None:
        state[m] = 1
        stack.append(m)
        for t in graph.get(m, ()):
            if t == "ttb":
                continue
            if state.get(t) == 1:
                cyc = stack[stack.index(t):] + [t]
                raise AssertionError("import cycle: " + " -> ".join(cyc))
            if state.get(t) is None:
                visit(t)
        stack.pop()
        state[m] = 2

    for m in sorted(graph):
        if state.get(m) is None:
            visit(m)


def test_the_checker_sees_hidden_and_relative_imports():
    """Imports inside functions and relative imports are found (the test is not blind)."""
    src = ("import numpy\n"
           "def f():\n    from ttb.cli import main\n    return main\n"
           "class A:\n    def g(self):\n        from .simulate import simulate\n")
    found = imports_in(src, "ttb.params")
    assert found == {"ttb.cli", "ttb.simulate"}
    assert all(layer_of(t) > layer_of("ttb.params") for t in found)
