"""units.py: the pint-free fast path gives pint's own floats; errors say what is wrong, with a hint."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lssa import InputError, units
from lssa.units import FAST_UNITS, UNITS


def test_each_fast_factor_is_pints_own():
    # The table is pint's conversion factor of each unit to the internal unit, to the last bit.
    ureg = units.registry()
    for kind, table in FAST_UNITS.items():
        for unit, value in table.items():
            assert ureg.Quantity(1.0, unit).to(UNITS[kind]).magnitude == value, (kind, unit)
    for unit, value in units._WEIGHT.items():
        weight = (ureg.Quantity(1.0, unit) * ureg.Quantity(1.0, "m/s**2")).to("N").magnitude
        assert weight == value, unit


def _number_text(x: float, style: int) -> str:
    if style == 0:
        return repr(x)
    if style == 1:
        return f"{x:.3f}"
    if style == 2:
        return f"{x:e}"
    if style == 3:
        return str(int(x))
    return f"{x:.6g}"


numbers = st.floats(min_value=-1e9, max_value=1e9, allow_nan=False, allow_infinity=False)
kinds = st.sampled_from(sorted(k for k in FAST_UNITS if k != "mass"))


@settings(max_examples=600, deadline=None)
@given(
    x=numbers,
    style=st.integers(0, 4),
    kind=kinds,
    data=st.data(),
    space=st.sampled_from(["", " ", "  "]),
    sign=st.sampled_from(["", "+"]),
    pad=st.sampled_from(["", " "]),
)
def test_fast_path_equals_pint(x, style, kind, data, space, sign, pad):
    unit = data.draw(st.sampled_from(sorted(FAST_UNITS[kind])))
    number = _number_text(x, style)
    text = f"{pad}{sign if not number.startswith('-') else ''}{number}{space}{unit}{pad}"
    fast = units._fast(text, kind, None)
    slow = units._parse_pint(text, kind, UNITS[kind], None, None)
    if fast is not None:  # the fast path reads it: the very same float as pint
        assert fast == slow and math.copysign(1, fast) == math.copysign(1, slow), text
        assert units.parse(text, kind) == slow


@settings(max_examples=300, deadline=None)
@given(x=numbers, style=st.integers(0, 4), kind=kinds, data=st.data())
def test_bare_numbers_in_the_default_unit_equal_pint(x, style, kind, data):
    unit = data.draw(st.sampled_from(sorted(FAST_UNITS[kind])))
    text = _number_text(x, style)
    assert (
        units._fast(text, kind, unit) is not None
        or text.lstrip("-").startswith("0")
        and len(text.lstrip("-")) > 1
    )
    assert units.parse(text, kind, default_unit=unit) == units._parse_pint(
        text, kind, UNITS[kind], None, unit
    )


@settings(max_examples=200, deadline=None)
@given(
    x=st.floats(min_value=0, max_value=1e6, allow_nan=False),
    unit=st.sampled_from(sorted(units._WEIGHT)),
    space=st.sampled_from(["", " "]),
)
def test_hung_mass_fast_path_equals_pint(x, unit, space):
    text = f"{x!r}{space}{unit}"
    ureg = units.registry()
    expected = float(
        (ureg.Quantity(text) * ureg.Quantity(units.STANDARD_GRAVITY, "m/s**2")).to("N").magnitude
    )
    assert units.parse_load(text) == expected


@pytest.mark.parametrize(
    "text, kind, expected",
    [
        ("125 kPa", "pressure", 0.125),  # 125 kPa = 0.125 MPa (definition of the prefixes)
        ("1.25 bar", "pressure", 0.125),  # 1 bar = 100 kPa exactly
        ("18 psi", "pressure", 18 * 0.45359237 * 9.80665 / 25.4**2),  # psi = lbf/in², lb and in exact (1959)
        ("0.5 in", "length", 12.7),  # 1 in = 25.4 mm exactly
        ("10 deg", "angle", math.radians(10)),
        ("2 kN", "force", 2000.0),
        ("007 mm", "length", 0.0),  # pint reads a leading-zero integer as 0; the fast path leaves it to pint
        ("1.5 N/mm**2", "pressure", 1.5),  # through pint
    ],
)
def test_known_values(text, kind, expected):
    assert units.parse(text, kind) == pytest.approx(expected, rel=1e-15)


@pytest.mark.parametrize(
    "text, kind, message",
    [
        ("125 kpa", "pressure", "kpa: did you mean kPa?"),
        ("3 Mpa", "pressure", "Mpa: did you mean MPa?"),
        ("4 milimeter", "length", "milimeter: did you mean millimeter?"),
        ("2 KN", "force", "KN: did you mean kN?"),
        ("125 mm", "pressure", "expected a pressure (like kPa), got '125 mm' (a length)"),
        ("1 +", "pressure", "cannot read '1 +' as a quantity"),
        ("inf kPa", "pressure", "'inf kPa' is not a finite number"),
        ("1e400 kPa", "pressure", "is not a finite number"),
        ("125", "pressure", "'125' has no unit"),
    ],
)
def test_errors_say_what_and_hint(text, kind, message):
    import re

    with pytest.raises(InputError, match=re.escape(message)):
        units.parse(text, kind, where="--x")


def test_no_hint_for_a_word_that_is_no_unit():
    with pytest.raises(InputError) as info:
        units.parse("fast", "pressure")
    assert "did you mean" not in str(info.value)


def test_a_fault_is_not_called_a_wrong_unit(monkeypatch):
    # Only pint's DimensionalityError is "expected a pressure"; any other exception is a fault and propagates.
    import pint

    def broken(self, *args, **kwargs):
        raise RuntimeError("a bug")

    monkeypatch.setattr(pint.Quantity, "to", broken, raising=False)
    monkeypatch.setattr(type(units.registry().Quantity(1, "mm")), "to", broken)
    with pytest.raises(RuntimeError, match="a bug"):
        units.parse("3 N/mm**2", "pressure")


def test_common_units_do_not_import_pint():
    import subprocess
    import sys

    code = (
        "import sys, lssa.units as u; u.parse('125 kPa', 'pressure'); u.parse_load('3.5 kg'); "
        "u.parse('0:40'.split(':')[1], 'length', default_unit='mm'); print('pint' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


@pytest.mark.parametrize(
    "kind, unit, scale",
    [
        ("pressure", "kPa", 1000.0),
        ("mass", "kg", 1000.0),
        ("time", "ms", 1000.0),
        ("length", "m", 1e-3),
        ("mass", "g", 1e6),
    ],
)
def test_convert_and_to_internal_are_the_exact_decimal_scalings(kind, unit, scale):
    # convert / to_internal give the same floats as the hand-written "* 1000" / "/ 1000" they replace.
    import numpy as np

    x = np.random.default_rng(1).uniform(0.0, 300.0, 10_000)
    expected = x * scale if scale > 1 else x / (1.0 / scale)
    assert np.array_equal(units.convert(x, kind, unit), expected)
    back = x / scale if scale > 1 else x * (1.0 / scale)
    assert np.array_equal(units.to_internal(x, kind, unit), back)
    assert units.convert(units.to_internal(2.5, kind, unit), kind, unit) == pytest.approx(2.5)
    assert units.convert(1.0, "pressure", "psi") == pytest.approx(1 / 0.0068947572931683625)


def test_convert_does_not_import_pint():
    import subprocess
    import sys

    code = (
        "import sys, lssa.units as u; u.convert(0.125, 'pressure', 'kPa'); u.to_internal(3.5, 'mass', 'kg'); "
        "u.convert(1.0, 'time', 'ms'); print('pint' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


# -- the helpers that other modules used to write for themselves ------------------------------------


def test_is_bare_by_hand():
    # a number alone, as float() reads it; a bool is not a number here; a unit makes it not bare
    assert units.is_bare(1.5) and units.is_bare(3) and units.is_bare(" 125 ") and units.is_bare("1e3")
    assert not units.is_bare(True) and not units.is_bare("125 kPa") and not units.is_bare("kPa")


def test_split_number_by_hand():
    assert units.split_number("125 kPa") == ("125", "kPa")
    assert units.split_number(" -1.5e-3mm ") == ("-1.5e-3", "mm")
    assert units.split_number("40") == ("40", "")
    assert units.split_number("3.5 kg") == ("3.5", "kg")


def test_in_unit_by_hand():
    # 1 l = 1 dm³ exactly; 20 N·s/m = 0.02 N·s/mm; 1 kHz = 1000 Hz. "dm3" is read as dm³ (catalogues)
    assert units.in_unit("1.5 dm3/(s*bar)", "dm3/(s*bar)") == 1.5
    assert units.in_unit("1.5 l/(s*bar)", "dm3/(s*bar)") == pytest.approx(1.5, rel=1e-15)
    assert units.in_unit("20 N*s/m", "N*s/mm") == pytest.approx(0.02, rel=1e-15)
    assert units.in_unit("1 kHz", "Hz") == 1000.0
    # 1 dm³/(s·bar) in mm³/(s·MPa): 1e6 mm³ per 0.1 MPa = 1e7
    assert units.in_unit("1 dm3/(s*bar)", "mm3/(s*MPa)") == pytest.approx(1e7, rel=1e-15)
    with pytest.raises(InputError, match=r"'5 mm' is not in Hz"):
        units.in_unit("5 mm", "Hz", where="x")
    with pytest.raises(InputError, match="Bar: did you mean bar"):
        units.in_unit("1.5 dm3/(s*Bar)", "dm3/(s*bar)")


def test_is_unit_and_same_unit_by_hand():
    assert units.is_unit("kPa") and units.is_unit("N/mm²") and units.is_unit("µm") and units.is_unit("mm/mm")
    assert not units.is_unit("Load") and not units.is_unit("") and not units.is_unit("1 +")
    assert units.same_unit("kPa", "kilopascal") and units.same_unit("N/mm**2", "MPa")
    assert not units.same_unit("N", "kN") and not units.same_unit("mm", "banana")
    assert units.misspellings("12 kpa") == "; kpa: did you mean kPa?" and units.misspellings("12 kPa") == ""


# Files that still reach pint themselves, each waiting for the io reader's unification (issue 26,
# item 2) to call lssa.units.is_unit / same_unit (columns.is_unit, reader._units_agree) or to say
# "a unit lssa.units reads" in its docstring. The list may only shrink (the test below says when).
KNOWN_PINT: set[str] = set()


def _pint_users():
    import re
    from pathlib import Path

    src = Path(units.__file__).parent
    found = set()
    for path in src.rglob("*.py"):
        name = path.relative_to(src).as_posix()
        text = path.read_text(encoding="utf-8")
        if name != "units.py" and (re.search(r"\bpint\b", text) or re.search(r"\bregistry\(\)", text)):
            found.add(name)
    return found


def test_units_are_parsed_only_in_units_py():
    """pint (named, imported or its registry called) appears in units.py only (units.py: "here, and
    nowhere else")."""
    assert _pint_users() <= KNOWN_PINT, _pint_users() - KNOWN_PINT


def test_the_known_exceptions_are_still_exceptions():
    assert KNOWN_PINT <= _pint_users(), (
        f"no longer reach pint, remove from KNOWN_PINT: {KNOWN_PINT - _pint_users()}"
    )
