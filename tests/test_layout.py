"""The package's layers import only downward (DESIGN.md: files -> units -> models -> fits, FE -> report -> CLI)."""

import ast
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
