"""lssa.report has no import cycle between its modules: not at module level and not inside
functions either (issue 26; DESIGN.md's report/ layout: blocks, context, document, render, build,
fmt, sections/). Imports under ``if TYPE_CHECKING:`` never run and are not counted; an import of a
submodule counts as an edge to that module only (not to the packages above it, which Python
imports first but which a cycle check of the modules' own dependencies leaves out)."""

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
REPORT = SRC / "lssa" / "report"


def _module(path: Path) -> str:
    parts = path.relative_to(SRC).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_module(name: str) -> bool:
    path = SRC.joinpath(*name.split("."))
    return path.with_suffix(".py").is_file() or (path / "__init__.py").is_file()


def _type_checking(node: ast.AST) -> bool:
    test = getattr(node, "test", None)
    return isinstance(node, ast.If) and (
        (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING")
        or (isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")
    )


def _imports(path: Path) -> set[str]:
    """The lssa.report modules `path` imports anywhere but under TYPE_CHECKING."""
    name = _module(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()

    def visit(node: ast.AST) -> None:
        if _type_checking(node):
            for child in node.orelse:
                visit(child)
            return
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            for alias in node.names:  # `from . import figures`: the submodule itself
                sub = f"{target}.{alias.name}"
                found.add(sub if _is_module(sub) else target)
        elif isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(ast.parse(path.read_text(encoding="utf-8")))
    return {t for t in found if t.startswith("lssa.report") and t != name}


def _graph() -> dict[str, set[str]]:
    return {_module(p): _imports(p) for p in sorted(REPORT.rglob("*.py"))}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """One cycle through each strongly connected component of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    out: list[list[str]] = []

    def strong(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph.get(v, ()):
            if w not in index:
                strong(w)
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
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            strong(v)
    return out


def test_the_checker_finds_a_cycle_through_a_function_level_import():
    # a -> b at module level, b -> a inside a function: one cycle; c alone is none
    assert _cycles({"a": {"b"}, "b": {"a"}, "c": set()}) == [["a", "b"]]
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": set()}) == []


def test_the_checker_reads_imports_inside_functions(tmp_path, monkeypatch):
    package = tmp_path / "lssa" / "report"
    package.mkdir(parents=True)
    (tmp_path / "lssa" / "__init__.py").write_text("")
    (package / "__init__.py").write_text("")
    (package / "a.py").write_text("from .b import x\n")
    (package / "b.py").write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .c import y\n"
        "def f():\n    from . import a\n"
    )
    (package / "c.py").write_text("from .b import z\n")
    monkeypatch.setattr(__import__(__name__), "SRC", tmp_path)
    graph = {_module(p): _imports(p) for p in sorted(package.rglob("*.py"))}
    assert graph["lssa.report.b"] == {"lssa.report.a"}  # the TYPE_CHECKING import is not counted
    assert _cycles(graph) == [["lssa.report.a", "lssa.report.b"]]


def test_no_import_cycle_inside_report():
    graph = _graph()
    assert "lssa.report.sections.fem.findings" in graph  # the walk sees the sub-packages
    assert _cycles(graph) == []
