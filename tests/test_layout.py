"""The package's layers import only downward (DESIGN.md: files -> units -> models -> fits, FE -> report -> CLI)."""

import ast
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "lssa"

# What each layer may not import: a model never reads files, fits, reports or parses a command line.
FORBIDDEN = {
    "model": ("io", "identify", "report", "cli", "fem", "dynamics"),
    "materials": ("io", "identify", "report", "cli", "fem", "dynamics"),
    "io": ("identify", "report", "cli", "fem", "dynamics"),
    "identify": ("report", "cli"),
    "fem": ("report", "cli"),
    "dynamics": ("io", "identify", "report", "cli", "fem"),
    "design": ("report", "cli"),
    "report": ("cli",),
}


def _imports(path: Path, package: str):
    """Absolute lssa sub-packages that `path` imports (relative imports resolved)."""
    parts = package.split(".")
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = parts[: len(parts) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
                names = [target] if node.module else [f"{target}.{a.name}" for a in node.names]
            else:
                names = [node.module or ""]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            continue
        for name in names:
            if name.startswith("lssa."):
                yield name.split(".")[1]


@pytest.mark.parametrize("layer", sorted(FORBIDDEN))
def test_imports_go_downward(layer):
    offenders = []
    for path in sorted((SRC / layer).rglob("*.py")):
        package = ".".join(("lssa", *path.relative_to(SRC).parent.parts))
        offenders += [
            f"{path.relative_to(SRC)} imports lssa.{t}"
            for t in _imports(path, package)
            if t in FORBIDDEN[layer]
        ]
    assert not offenders


# -- no import cycle inside a package (DESIGN.md: "function-level imports included") -----------------

MODULES = {
    ".".join(("lssa", *p.relative_to(SRC).with_suffix("").parts)).removesuffix(".__init__"): p
    for p in SRC.rglob("*.py")
}
PACKAGES = sorted(m for m, p in MODULES.items() if p.name == "__init__.py")

# Cycles allowed for now: (package, its children in the cycle); the test after the next one fails
# when a listed cycle is gone, so the list only shrinks. Add one only with a reason. The materials
# cycle (material -> fitting -> results -> material, two of the imports inside functions) went with
# Material.from_fit; design.sweep <-> design.distributed went with run_chunks taking the sweep's
# task and writer as arguments.
KNOWN_CYCLES: set[tuple[str, frozenset]] = set()
# Packages being restructured by other work while this test was written, whose cycles it does not
# judge yet (expected to fail, not strictly: an XPASS says the exception can go). None now:
# lssa.report's cycle (html -> build -> sections -> *_section) went with its split into
# report/sections/ (issue 26, item 4).
RESTRUCTURING: dict[str, str] = {}


def _runtime_imports(path: Path):
    """(module or module.name imported, line) for every lssa import in `path`, wherever it is (a
    function's body too), except under ``if TYPE_CHECKING:`` (never run)."""
    name = ".".join(("lssa", *path.relative_to(SRC).with_suffix("").parts)).removesuffix(".__init__")
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    tree = ast.parse(path.read_text(encoding="utf-8"))
    typing_only = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            typing_only |= {id(n) for statement in node.body for n in ast.walk(statement)}
    for node in ast.walk(tree):
        if id(node) in typing_only:
            continue
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                module = ".".join(base + ([node.module] if node.module else []))
            else:
                module = node.module or ""
            if not module.startswith("lssa"):
                continue
            # 'from . import x' of submodules imports them, not the package's own names
            if not (node.module is None and all(f"{module}.{a.name}" in MODULES for a in node.names)):
                yield module, node.lineno
            for alias in node.names:
                yield f"{module}.{alias.name}", node.lineno
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("lssa"):
                    yield alias.name, node.lineno


def _child(package: str, target: str) -> str | None:
    """The child of `package` (its own __init__, a module or a sub-package) that `target` is in."""
    if target == package:
        return package
    if not target.startswith(package + "."):
        return None
    child = f"{package}.{target[len(package) + 1 :].split('.')[0]}"
    return child if child in MODULES else package  # else a name defined in the package's __init__


def _cycles(package: str) -> dict[frozenset, list[str]]:
    """The import cycles among `package`'s children: each strongly connected set, with its imports."""
    edges: dict[str, dict[str, list[str]]] = {}
    for module, path in MODULES.items():
        source = _child(package, module)
        if source is None:
            continue
        for target, line in _runtime_imports(path):
            child = _child(package, target)
            if child is not None and child != source:
                edges.setdefault(source, {}).setdefault(child, []).append(f"{module}:{line}")
    # Tarjan's strongly connected components
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found = {}

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in edges.get(v, {}):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                members = frozenset(component)
                found[members] = [
                    f"{a} -> {b} ({', '.join(where[:2])})"
                    for a in sorted(members)
                    for b, where in edges.get(a, {}).items()
                    if b in members
                ]

    for v in sorted(edges):
        if v not in index:
            visit(v)
    return found


@pytest.mark.parametrize(
    "package",
    [
        pytest.param(p, marks=pytest.mark.xfail(reason=RESTRUCTURING[p])) if p in RESTRUCTURING else p
        for p in PACKAGES
    ],
)
def test_no_import_cycle_inside_a_package(package):
    known = {members for p, members in KNOWN_CYCLES if p == package}
    cycles = {members: how for members, how in _cycles(package).items() if members not in known}
    assert not cycles, "\n".join(line for how in cycles.values() for line in how)


def test_the_known_cycles_are_still_there():
    gone = [(p, sorted(m)) for p, m in KNOWN_CYCLES if m not in _cycles(p)]
    assert not gone, f"no longer a cycle, remove from KNOWN_CYCLES: {gone}"


def test_the_cycle_check_finds_a_function_level_cycle(tmp_path, monkeypatch):
    """The check on a made-up package: a imports b at module level, b imports a inside a function."""
    package = tmp_path / "lssa" / "demo"
    package.mkdir(parents=True)
    (package / "__init__.py").write_text("", encoding="utf-8")
    (package / "a.py").write_text("from .b import g\n\ndef f():\n    return g()\n", encoding="utf-8")
    (package / "b.py").write_text("def g():\n    from .a import f\n\n    return f\n", encoding="utf-8")
    (package / "c.py").write_text(
        "from typing import TYPE_CHECKING\n\nif TYPE_CHECKING:\n    from .a import f\n", encoding="utf-8"
    )
    (package / "d.py").write_text("from . import a, c\n", encoding="utf-8")
    monkeypatch.setattr(sys.modules[__name__], "SRC", tmp_path / "lssa")
    monkeypatch.setattr(
        sys.modules[__name__],
        "MODULES",
        {
            ".".join(("lssa", *p.relative_to(tmp_path / "lssa").with_suffix("").parts)).removesuffix(
                ".__init__"
            ): p
            for p in (tmp_path / "lssa").rglob("*.py")
        },
    )
    assert set(_cycles("lssa.demo")) == {frozenset({"lssa.demo.a", "lssa.demo.b"})}


def test_no_module_shares_its_name_with_a_name_its_package_exports():
    # A submodule named like a function its package exports replaces that function on the package
    # when it is first imported after the package bound the name (Python sets the package's
    # attribute to the module): lssa.materials.export and lssa.report.design_report were each "the
    # module or the function, by import order". So: every exported name of every package, read, then
    # every submodule imported, and the name read again: the same object.
    import importlib
    import pkgutil

    import lssa

    packages = [lssa] + [
        importlib.import_module(info.name)
        for info in pkgutil.walk_packages(lssa.__path__, "lssa.")
        if info.ispkg
    ]
    clashes = []
    for package in packages:
        subs = {sub.name for sub in pkgutil.iter_modules(package.__path__)}
        names = [name for name in getattr(package, "__all__", ()) if name in subs]
        before = {name: getattr(package, name) for name in names}
        for name in names:
            importlib.import_module(f"{package.__name__}.{name}")
        clashes += [f"{package.__name__}.{n}" for n in names if getattr(package, n) is not before[n]]
    assert not clashes, f"a module named like a name its package exports: {clashes}"
