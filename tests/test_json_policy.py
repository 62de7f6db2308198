"""One JSON policy (lssa.json_format), used by every writer: NaN and infinities spelt out, never null.

The README promises it ("--format json ... spells out "NaN", "inf" and "-inf" (never null)"). The
policy is tested on hand-made values; that every writer uses it is checked on the source (every
``json.dump``/``json.dumps`` call in src/ is the policy's own or gets its ``jsonable`` output, no
other ``jsonable`` is defined, pandas' ``to_json`` (which writes null) is never called) and on the
writers' outputs.
"""

import ast
import json
import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from lssa.cli import cli
from lssa.json_format import dumps, jsonable

SRC = Path(__file__).resolve().parents[1] / "src" / "lssa"


def _hashed(call, parents) -> bool:
    """Whether `call` is inside ``hashlib.<algorithm>(...)``: a cache key, never written out."""
    node = parents.get(call)
    while node is not None:
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            if isinstance(node.func.value, ast.Name) and node.func.value.id == "hashlib":
                return True
        node = parents.get(node)
    return False


def _no_null(data) -> bool:
    if data is None:
        return False
    if isinstance(data, dict):
        return all(_no_null(v) for v in data.values())
    if isinstance(data, list):
        return all(_no_null(v) for v in data)
    return True


def test_non_finite_numbers_are_spelt_out():
    value = {
        "nan": math.nan,
        "inf": math.inf,
        "-inf": -math.inf,
        "numpy": np.array([1.5, np.nan, -np.inf]),
        "float32": np.float32("nan"),
        "int": np.int64(3),
        "bool": np.bool_(True),
        "nested": [{"x": (np.float64(np.inf),)}],
        "none": None,
        "path": Path("a/b.csv"),
    }
    text = dumps(value)
    data = json.loads(text)  # strict JSON: no bare NaN/Infinity tokens
    assert "null" not in text.replace('"none": null', "")
    assert data["nan"] == "NaN" and data["inf"] == "inf" and data["-inf"] == "-inf"
    assert data["numpy"] == [1.5, "NaN", "-inf"] and data["float32"] == "NaN"
    assert data["int"] == 3 and data["bool"] is True and data["nested"] == [{"x": ["inf"]}]
    assert data["none"] is None and data["path"] == str(Path("a/b.csv"))
    # a finite float is written at full precision (round trip)
    assert json.loads(dumps(0.1 + 0.2)) == 0.1 + 0.2
    with pytest.raises(ValueError):  # what the policy prevents: the stdlib's bare NaN refused
        json.dumps(math.nan, allow_nan=False)


def _calls(tree):
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            yield node


def test_every_json_writer_goes_through_the_policy():
    offenders = []
    for path in sorted(SRC.rglob("*.py")):
        name = path.relative_to(SRC).as_posix()
        source = path.read_text(encoding="utf-8")
        tree = ast.parse(source)
        parents = {child: node for node in ast.walk(tree) for child in ast.iter_child_nodes(node)}
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef) and node.name == "jsonable" and name != "json_format.py":
                offenders.append(f"{name}:{node.lineno} defines its own jsonable")
        for call in _calls(tree):
            func = call.func
            owner = func.value.id if isinstance(func.value, ast.Name) else None
            if func.attr == "to_json":
                offenders.append(f"{name}:{call.lineno} calls .to_json (pandas writes NaN as null)")
            if owner == "json" and func.attr in ("dump", "dumps") and name != "json_format.py":
                first = call.args[0] if call.args else None
                through = (
                    isinstance(first, ast.Call)
                    and isinstance(first.func, ast.Name)
                    and first.func.id == "jsonable"
                )
                if not (through or _hashed(call, parents)):
                    offenders.append(
                        f"{name}:{call.lineno} json.{func.attr} without lssa.json_format "
                        "(write lssa.json_format.dumps(value), or json.dumps(jsonable(value), ...))"
                    )
    assert not offenders, offenders


def test_every_jsonable_in_use_is_the_policy():
    """Modules that take `jsonable` from elsewhere (report/html re-exports it for the report's writer)
    hand on the policy's own function."""
    import lssa.report.html as html

    assert html.jsonable is jsonable


def test_material_fit_to_dict_keeps_a_non_finite_standard_error(tmp_path):
    """fit-material's JSON: an infinite standard error (an unidentifiable parameter) is "inf", not null."""
    import sys

    sys.path.insert(0, str(Path(__file__).parent / "materials"))
    from fit_stub import fit_stub

    fit = fit_stub(standard_errors={"mu": math.inf})
    assert json.loads(dumps(fit.to_dict()))["standard errors"] == {"mu": "inf"}


def test_cli_json_spells_out_a_non_finite_value(tmp_path):
    """fit-stiffness through 4 points with a cubic: no degrees of freedom left, the standard errors are
    not finite (0/0), and its JSON says so with strings, never null."""
    data_file = tmp_path / "s.csv"
    data_file.write_text("extension [mm],force [N]\n1,1\n2,2\n3,3\n4,4\n", encoding="utf-8")
    result = CliRunner().invoke(cli, ["fit-stiffness", str(data_file), "--format", "json"])
    assert result.exit_code == 0, result.output
    assert "null" not in result.stdout
    data = json.loads(result.stdout)
    assert _no_null(data)
    assert any(v in ("NaN", "inf") for row in data["coefficients"] for v in row.values()), data
