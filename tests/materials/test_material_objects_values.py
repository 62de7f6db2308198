"""The material object, its data and its fit results (materials/data.py, material.py, results.py)
against numbers worked out by hand, the exact messages of bad input, and round trips.

Closed forms used (incompressible, nominal stress P [MPa]):
neo-Hookean W = μ/2 (I1 - 3): uniaxial P = μ(λ - λ⁻²), W(λ) = μ/2 (λ² + 2/λ - 3), μ0 = μ;
Mooney-Rivlin 2: uniaxial P = 2(λ - λ⁻²)(C10 + C01/λ), μ0 = 2(C10 + C01).
"""

from __future__ import annotations

import pickle

import matplotlib
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from fit_stub import fit_stub as _fit  # noqa: E402

from lssa.errors import InputError  # noqa: E402
from lssa.materials import TPU85A, Material, get_model  # noqa: E402
from lssa.materials.data import LoadCaseData, _fit_mask, as_data  # noqa: E402
from lssa.materials.material import as_material  # noqa: E402
from lssa.materials.results import ModelComparison, _range_text  # noqa: E402


def _raises(exc_type=InputError, **kwargs):
    return pytest.raises(exc_type, **kwargs)


# data.py --------------------------------------------------------------------------------------
def test_data_are_read_only_float_arrays():
    d = LoadCaseData("ux", [1, 2], [0, 3])
    assert d.loadcase == "uniaxial"
    assert d.stretch.dtype == float and d.stress.dtype == float
    np.testing.assert_array_equal(d.stretch, [1.0, 2.0])
    np.testing.assert_array_equal(d.stress, [0.0, 3.0])
    for a in (d.stretch, d.stress):
        assert not a.flags.writeable
        with pytest.raises(ValueError):
            a[0] = 5.0
    one = LoadCaseData("uniaxial", 1.5, 0.2)  # a scalar is one point
    assert one.stretch.shape == (1,) and one.stress.shape == (1,)
    assert d.weight == 1.0 and d.strain_range is None and d.source == "" and d.lines is None


def test_unknown_load_case_names_the_source_or_nothing():
    with _raises() as info:
        LoadCaseData("torsion", [1.1], [0.1], source="t.csv")
    assert (
        str(info.value) == "t.csv: unknown load case 'torsion'; expected one of uniaxial, equibiaxial, planar"
    )
    assert info.value.where == "t.csv"
    with _raises() as info:
        LoadCaseData("torsion", [1.1], [0.1])
    assert str(info.value) == "unknown load case 'torsion'; expected one of uniaxial, equibiaxial, planar"
    assert info.value.where is None


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(stretch=["a"], stress=[1.0]), "uniaxial data: stretch must be numbers"),
        (dict(stretch=[1.5], stress=[None, {}]), "uniaxial data: stress must be numbers"),
        (
            dict(stretch=[[1.5, 2.0]], stress=[0.1, 0.2]),
            "uniaxial data: stretch must be one-dimensional, got shape (1, 2)",
        ),
        (
            dict(stretch=[1.5, 2.0], stress=np.ones((2, 1))),
            "uniaxial data: stress must be one-dimensional, got shape (2, 1)",
        ),
        (dict(stretch=[1.5, 2.0], stress=[0.1, 0.2, 0.3]), "uniaxial data: 2 stretches but 3 stresses"),
        (dict(stretch=[], stress=[]), "uniaxial data: no data points"),
        (
            dict(stretch=[1.5], stress=[0.1], weight=0.0),
            "uniaxial data: weight must be a positive number, got 0.0",
        ),
        (
            dict(stretch=[1.5], stress=[0.1], weight=-2),
            "uniaxial data: weight must be a positive number, got -2",
        ),
        (
            dict(stretch=[1.5], stress=[0.1], weight=float("nan")),
            "uniaxial data: weight must be a positive number, got nan",
        ),
        (
            dict(stretch=[1.5], stress=[0.1], weight=float("inf")),
            "uniaxial data: weight must be a positive number, got inf",
        ),
        (
            dict(stretch=[1.5, float("nan")], stress=[0.1, 0.2]),
            "uniaxial data, point 2: stretch is nan (not a number)",
        ),
        (
            dict(stretch=[1.5, 2.0], stress=[0.1, float("inf")]),
            "uniaxial data, point 2: stress is inf (not a number)",
        ),
        (dict(stretch=[1.5, 0.0], stress=[0.1, 0.0]), "uniaxial data, point 2: stretch must be > 0, got 0"),
        (dict(stretch=[-0.5], stress=[-0.1]), "uniaxial data, point 1: stretch must be > 0, got -0.5"),
        (
            dict(stretch=[1.0, 1.5], stress=[0.0, -0.25]),
            "uniaxial data, point 2: stress -0.25 MPa at stretch 1.5 has the wrong sign for uniaxial tension",
        ),
        (
            dict(stretch=[0.8], stress=[0.125]),
            "uniaxial data, point 1: stress 0.125 MPa at stretch 0.8 has the wrong sign for uniaxial compression",
        ),
    ],
)
def test_bad_data_messages(kwargs, message):
    with _raises() as info:
        LoadCaseData("uniaxial", **kwargs)
    assert str(info.value) == message
    assert info.value.__cause__ is None


def test_not_numbers_hides_numpy_context():
    with _raises() as info:
        LoadCaseData("uniaxial", ["x"], [0.0])
    assert info.value.__suppress_context__


def test_messages_name_the_file_line():
    # line numbers of the file when given; the point number past their end
    with _raises() as info:
        LoadCaseData("planar", [1.5, 0.0], [0.1, 0.0], source="p.csv", lines=[10, 11])
    assert str(info.value) == "p.csv, line 11: stretch must be > 0, got 0"
    with _raises() as info:
        LoadCaseData("planar", [1.5, 0.0], [0.1, 0.0], lines=[10])
    assert str(info.value) == "planar data, point 2: stretch must be > 0, got 0"
    with _raises() as info:
        LoadCaseData("planar", [1.5, 0.0], [0.1, 0.0], lines=(7, 9))
    assert str(info.value) == "planar data, line 9: stretch must be > 0, got 0"
    with _raises() as info:
        LoadCaseData("equibiaxial", [1.5], [-1.0], source="b.csv", lines=(4,))
    assert (
        str(info.value)
        == "b.csv, line 4: stress -1 MPa at stretch 1.5 has the wrong sign for equibiaxial tension"
    )
    with _raises() as info:
        LoadCaseData("equibiaxial", [1.5], [0.1], source="b.csv", weight=0)
    assert str(info.value) == "b.csv: weight must be a positive number, got 0"


def test_lines_become_ints_and_stress_zero_at_stretch_one_is_fine():
    d = LoadCaseData("uniaxial", [1.0, 1.5], [0.0, 0.3], lines=[3.0, np.int64(4)])
    assert d.lines == (3, 4) and all(type(x) is int for x in d.lines)
    # compression with negative stress, tension with positive, rest with zero: all accepted
    LoadCaseData("uniaxial", [0.5, 1.0, 2.0], [-0.1, 0.0, 0.1])
    LoadCaseData("uniaxial", [1.0], [5.0])  # (λ - 1) P = 0 at λ = 1


@pytest.mark.parametrize(
    "rng, message",
    [
        ("ab", "strain range must be two numbers (low, high), got 'ab'"),
        ((0.1, 0.2, 0.3), "strain range must be two numbers (low, high), got (0.1, 0.2, 0.3)"),
        (5, "strain range must be two numbers (low, high), got 5"),
        ((0.5, 0.2), "strain range must be low < high with low > -1, got 0.5:0.2"),
        ((0.5, 0.5), "strain range must be low < high with low > -1, got 0.5:0.5"),
        ((-1.0, 0.5), "strain range must be low < high with low > -1, got -1:0.5"),
        ((float("nan"), 0.5), "strain range must be low < high with low > -1, got nan:0.5"),
        ((0.0, float("inf")), "strain range must be low < high with low > -1, got 0:inf"),
        ((float("-inf"), 0.5), "strain range must be low < high with low > -1, got -inf:0.5"),
    ],
)
def test_bad_strain_range_messages(rng, message):
    with _raises() as info:
        LoadCaseData("uniaxial", [1.5], [0.1], strain_range=rng, source="u.csv")
    assert str(info.value) == "u.csv: " + message
    assert info.value.__cause__ is None


def test_strain_range_kept_as_floats():
    d = LoadCaseData("uniaxial", [1.5], [0.1], strain_range=[0, 1])
    assert d.strain_range == (0.0, 1.0) and isinstance(d.strain_range, tuple)
    assert all(type(x) is float for x in d.strain_range)
    assert LoadCaseData("uniaxial", [1.5], [0.1], strain_range=(-0.99, 0.5)).strain_range == (-0.99, 0.5)


def test_mask_closed_range_by_hand():
    # strains 0, 0.25, 0.5, 0.75, 1 (exact in binary); [0.25, 0.75] keeps the middle three, ends included
    lam = np.array([1.0, 1.25, 1.5, 1.75, 2.0])
    d = LoadCaseData("uniaxial", lam, lam - 1.0)
    all_ = d.mask()
    assert all_.dtype == bool and all_.tolist() == [True] * 5
    assert d.mask((0.25, 0.75)).tolist() == [False, True, True, True, False]
    assert d.mask((0.5, 2.0)).tolist() == [False, False, True, True, True]
    # its own range wins over the one given
    own = LoadCaseData("uniaxial", lam, lam - 1.0, strain_range=(0.0, 0.25))
    assert own.mask().tolist() == [True, True, False, False, False]
    assert own.mask((0.5, 1.0)).tolist() == [True, True, False, False, False]


def test_mask_rounding_allowance_is_1e_12():
    # points 5e-13 outside a bound are kept (rounding of λ - 1), 5e-12 outside are not
    lam = np.array([1.25 - 5e-13, 1.25 - 5e-12, 1.75 + 5e-13, 1.75 + 5e-12, 1.5])
    d = LoadCaseData("uniaxial", lam, lam - 1.0)
    assert d.mask((0.25, 0.75)).tolist() == [True, False, True, False, True]


def test_fit_mask_per_load_case():
    lam = np.array([1.0, 1.5, 2.0])
    u = LoadCaseData("uniaxial", lam, lam - 1.0)
    assert _fit_mask(u, {"uniaxial": (0.0, 0.5)}).tolist() == [True, True, False]
    assert _fit_mask(u, {"planar": (0.0, 0.5)}).tolist() == [True, True, True]
    assert _fit_mask(u, (0.5, 1.0)).tolist() == [False, True, True]
    assert _fit_mask(u, None).tolist() == [True, True, True]


def test_as_data_forms():
    lam = np.array([1.0, 1.5, 2.0])
    d = LoadCaseData("uniaxial", lam, lam - 1.0)
    assert as_data(d) == (d,)
    assert as_data([d]) == (d,)
    assert as_data(x for x in [d, d]) == (d, d)
    out = as_data({"planar": (lam, 2 * (lam - 1.0)), "uniaxial": d})
    assert len(out) == 2 and out[1] is d
    assert out[0].loadcase == "planar"
    np.testing.assert_array_equal(out[0].stretch, lam)
    np.testing.assert_array_equal(out[0].stress, 2 * (lam - 1.0))
    assert out[0].weight == 1.0  # a third row (say, weights) is not read
    third = as_data({"uniaxial": np.vstack([lam, lam - 1.0, [5.0, 5.0, 5.0]])})[0]
    assert third.weight == 1.0 and third.stretch.shape == (3,)


def test_as_data_dict_of_bad_pairs_is_an_input_error():
    # a bug until issue 13: numpy's ValueError (ragged) or a TypeError (one array) escaped
    with _raises() as info:
        as_data({"uniaxial": ([1.0, 2.0], [0.0, 1.0, 2.0])})
    assert str(info.value) == "uniaxial data: 2 stretches but 3 stresses"
    for bad in (([1.0, 2.0],), 5):
        with _raises() as info:
            as_data({"planar": bad})
        assert str(info.value) == "planar data: data must be a pair (stretch, stress)"
        assert info.value.__cause__ is None and info.value.__suppress_context__
    with _raises() as info:
        as_data({"uniaxial": (["a"], [0.0])})
    assert str(info.value) == "uniaxial data: stretch must be numbers"
    (d,) = as_data({"ux": ([1, 2], [0, 1])})
    assert d.loadcase == "uniaxial" and d.stretch.dtype == float and d.stress.tolist() == [0.0, 1.0]


@pytest.mark.parametrize("bad", [[], [1, 2], 5, "uniaxial", [LoadCaseData("uniaxial", [1.5], [0.1]), (1, 2)]])
def test_as_data_refuses_other_things(bad):
    with _raises() as info:
        as_data(bad)
    assert str(info.value) == "data must be LoadCaseData, a list of them, or {loadcase: (stretch, stress)}"


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.2, 5.0), min_size=1, max_size=12), st.floats(-0.7, 3.0), st.floats(0.0, 3.0))
def test_mask_is_the_closed_strain_interval(stretches, lo, width):
    lam = np.asarray(stretches)
    d = LoadCaseData("uniaxial", lam, lam - 1.0)
    hi = lo + width + 1e-3
    expected = [(lo - 1e-12 <= x - 1.0 <= hi + 1e-12) for x in stretches]
    assert d.mask((lo, hi)).tolist() == expected


# material.py ----------------------------------------------------------------------------------
def test_neo_hookean_material_by_hand():
    m = Material("neo_hookean", mu=2.0)
    # P = μ(λ - λ⁻²) = 2 (2 - 0.25) = 3.5 MPa; W = μ/2 (λ² + 2/λ - 3) = 1 (4 + 1 - 3) = 2 MPa
    assert float(m.stress("uniaxial", 2.0)) == pytest.approx(3.5, rel=1e-14)
    assert float(m.energy("uniaxial", 2.0)) == pytest.approx(2.0, rel=1e-14)
    assert m.initial_shear_modulus() == pytest.approx(2.0, rel=1e-14)
    assert type(m.initial_shear_modulus()) is float


def test_mooney_rivlin_material_by_hand():
    m = Material("mooney_rivlin_2", C10=0.5, C01=0.25)
    lam = np.array([1.5, 2.0])
    expected = 2 * (lam - lam**-2) * (0.5 + 0.25 / lam)  # 2(λ - λ⁻²)(C10 + C01/λ)
    np.testing.assert_allclose(m.stress("uniaxial", lam), expected, rtol=1e-13)
    assert m.initial_shear_modulus() == pytest.approx(1.5, rel=1e-14)  # 2 (0.5 + 0.25)


def test_what_a_material_holds():
    m = Material("mooney_rivlin_2", {"C10": 0.5}, C01=0.25, source="table 1")
    assert m.model == "mooney_rivlin_2"
    assert m.strain_energy is get_model("mooney_rivlin_2")
    assert dict(m.parameters) == {"C10": 0.5, "C01": 0.25}
    assert list(m.parameters) == ["C10", "C01"]
    assert m.parameter_names == ("C10", "C01")
    assert m.source == "table 1"
    assert m.parameter_unit("C10") == "MPa"
    assert Material("ogden_1", mu1=1.0, alpha1=2.0).parameter_unit("alpha1") == "-"
    assert Material("neo_hookean", mu=1).source == ""
    assert Material("neo_hookean", mu=1, source=3).source == "3"


def test_material_messages():
    with _raises() as info:
        Material(Material("neo_hookean", mu=1.0))
    assert str(info.value) == "Material(model, ...) takes a model name or model, not a Material"
    with _raises() as info:
        Material("neo_hookean", [1.0])
    assert str(info.value) == "neo_hookean: parameters = [1.0]: must be a mapping of constants"
    with _raises() as info:
        Material("mooney_rivlin_2", {"C10": 1.0, "C01": 0.0}, C01=1.0, C10=2.0)
    assert str(info.value) == "mooney_rivlin_2: C01, C10 given twice"
    with _raises() as info:
        Material("neo_hookean", {"mu": 1.0}, mu=2.0)
    assert str(info.value) == "neo_hookean: mu given twice"
    with pytest.raises(AttributeError) as info:
        Material("neo_hookean", mu=1.0).mu = 2.0
    assert str(info.value) == "Material is immutable; use .replace(mu=...)"


def test_replace_and_equality():
    a = Material("mooney_rivlin_2", C10=0.5, C01=0.25, source="s")
    b = a.replace(C01=0.5)
    assert dict(b.parameters) == {"C10": 0.5, "C01": 0.5} and b.source == "s"
    c = a.replace(source="t")
    assert c.source == "t" and c == a
    # "yeoh" is another name of yeoh_3: the same material
    y = Material("yeoh", C10=1.0, C20=0.1, C30=0.01)
    y3 = Material("yeoh_3", C10=1.0, C20=0.1, C30=0.01)
    assert y == y3 and hash(y) == hash(y3)
    y1 = Material("yeoh_1", C10=1.0)
    assert y1 != Material("neo_hookean", mu=2.0)  # the same stresses, another model
    assert a.__eq__(1) is NotImplemented and (a == 1) is False
    assert hash(a) != hash(b) and hash(y1) != hash(Material("neo_hookean", mu=2.0))


def test_repr_and_pickle_keep_everything():
    m = Material("mooney_rivlin_2", C10=0.5, C01=0.25, source="table 1")
    assert repr(m) == "Material('mooney_rivlin_2', C10=0.5, C01=0.25)"
    again = pickle.loads(pickle.dumps(m))
    assert again == m and again.source == "table 1" and again.model == "mooney_rivlin_2"


@settings(max_examples=30, deadline=None)
@given(st.floats(-5, 5, allow_nan=False), st.floats(-5, 5, allow_nan=False), st.text(max_size=5))
def test_replace_round_trips(c10, c01, source):
    m = Material("mooney_rivlin_2", C10=c10, C01=c01, source=source)
    assert m.replace() == m and m.replace().source == source
    assert eval(repr(m), {"Material": Material}) == m
    assert m.initial_shear_modulus() == pytest.approx(2 * (c10 + c01), abs=1e-12)


def test_stability_methods_of_a_stable_and_an_unstable_material():
    nh = Material("neo_hookean", mu=1.0)  # Drucker-stable at every stretch
    assert nh.stable_ranges("uniaxial") == [(0.1, 10.0)]  # the default range 0.1-10
    assert nh.stable_ranges("planar", (0.5, 2.0)) == [(0.5, 2.0)]
    report = nh.stable_ranges()
    assert report.stable_everywhere and report.stretch_range == (0.1, 10.0)
    assert nh.stable_ranges(stretch_range=(0.5, 3.0)).stretch_range == (0.5, 3.0)
    assert nh.drucker_stable("uniaxial", [0.5, 2.0]).tolist() == [True, True]
    # Table 1's MR5: equibiaxial unstable above ≈ 1.275 (Abaqus), so at 1.5 and not at 1.1
    assert TPU85A.drucker_stable("equibiaxial", [1.1, 1.5]).tolist() == [True, False]
    at = TPU85A.drucker_stable_at(np.array([[1.1, 1.1, 1 / 1.21], [1.5, 1.5, 1 / 2.25]]))
    assert at.tolist() == [True, False]


def test_fit_start_and_starts():
    lam = np.linspace(1.05, 2.5, 25)
    truth = Material("ogden_1", mu1=0.5, alpha1=2.5)
    data = {"uniaxial": (lam, truth.stress("uniaxial", lam))}
    # the constants are the one start (the model's own are 12)
    fitted, result = Material("ogden_1", mu1=0.6, alpha1=2.0).fit(data)
    assert result.starts == 1 and result.converged
    assert fitted.parameters["alpha1"] == pytest.approx(2.5, rel=1e-6)
    # `starts` given: the model's own first starts, not the constants
    _, several = Material("ogden_1", mu1=9.0, alpha1=-7.0).fit(data, starts=3)
    assert several.starts == 3
    # `x0` given: that start
    fitted, result = Material("ogden_1", mu1=9.0, alpha1=-7.0).fit(data, x0={"mu1": 0.6, "alpha1": 2.0})
    assert (
        result.starts == 1 and result.converged and fitted.parameters["mu1"] == pytest.approx(0.5, rel=1e-6)
    )
    # a linear model needs no start
    nh, r = Material("neo_hookean", mu=5.0).fit({"uniaxial": (lam, 0.8 * (lam - lam**-2))})
    assert nh.parameters["mu"] == pytest.approx(0.8, rel=1e-12) and Material.from_fit(r) == nh


def test_exports_equal_the_function_style_api():
    from lssa.materials import export, to_abaqus, to_ansys, to_felupe

    m = Material("mooney_rivlin_2", C10=0.5, C01=0.25)
    p = {"C10": 0.5, "C01": 0.25}
    assert m.to_ansys() == to_ansys("mooney_rivlin_2", p)
    assert m.to_ansys(material=2, name="X") == to_ansys("mooney_rivlin_2", p, material=2, name="X")
    assert m.to_abaqus(name="TPU") == to_abaqus("mooney_rivlin_2", p, name="TPU")
    assert m.export("ansys") == to_ansys("mooney_rivlin_2", p)
    assert type(m.to_felupe()) is type(to_felupe("mooney_rivlin_2", p))
    assert export("mooney_rivlin_2", p, "abaqus") == m.export("abaqus")


def test_to_frame_one_row_per_constant():
    f = Material("ogden_1", mu1=0.5, alpha1=2.5).to_frame()
    assert f.index.name == "ogden_1" and list(f.index) == ["mu1", "alpha1"]
    assert f["value"].tolist() == [0.5, 2.5] and f["unit"].tolist() == ["MPa", "-"]


def test_plot_stable_material():
    m = Material("neo_hookean", mu=1.0)
    ax = m.plot()
    lines = ax.get_lines()
    assert [ln.get_label() for ln in lines] == ["uniaxial", "equibiaxial", "planar"]
    assert [ln.get_color() for ln in lines] == ["C0", "C1", "C2"]
    assert all(ln.get_linestyle() == "-" for ln in lines)
    lam = np.linspace(1.0, 3.0, 200)
    np.testing.assert_allclose(lines[0].get_xdata(), lam)
    np.testing.assert_allclose(lines[0].get_ydata(), lam - lam**-2, rtol=1e-12)  # μ(λ - λ⁻²), μ = 1
    assert ax.get_xlabel() == "stretch λ [-]" and ax.get_ylabel() == "nominal stress [MPa]"
    assert ax.get_title() == "neo_hookean"
    legend = ax.get_legend()
    assert [t.get_text() for t in legend.get_texts()] == ["uniaxial", "equibiaxial", "planar"]
    assert legend.get_texts()[0].get_fontsize() == 8
    _, given_ax = plt.subplots()
    assert m.plot(given_ax, loadcases=("planar",), stretch=(0.5, 2.0)) is given_ax
    (line,) = given_ax.get_lines()
    assert line.get_label() == "planar" and line.get_xdata()[0] == 0.5 and line.get_xdata()[-1] == 2.0
    plt.close("all")


def test_plot_dashes_the_unstable_part():
    # Table 1's MR5 equibiaxial: stable to ≈ 1.275, unstable beyond, on the stretches 1-2
    ax = TPU85A.plot(loadcases=("uniaxial", "equibiaxial"), stretch=(1.0, 2.0))
    lines = ax.get_lines()
    assert [ln.get_label() for ln in lines] == ["uniaxial", "equibiaxial", "equibiaxial (Drucker-unstable)"]
    assert [ln.get_linestyle() for ln in lines] == ["-", "-", "--"]
    assert [ln.get_color() for ln in lines] == ["C0", "C1", "C1"]
    lam = lines[1].get_xdata()
    solid, dashed = np.asarray(lines[1].get_ydata()), np.asarray(lines[2].get_ydata())
    assert np.all(np.isnan(solid[lam > 1.28])) and not np.any(np.isnan(solid[lam < 1.27]))
    assert np.all(np.isnan(dashed[lam < 1.27])) and not np.any(np.isnan(dashed[lam > 1.28]))
    np.testing.assert_allclose(dashed[lam > 1.28], TPU85A.stress("equibiaxial", lam[lam > 1.28]))
    np.testing.assert_array_equal(lines[2].get_xdata(), lam)
    # a new figure the size of every other plot(ax=None) of a material fit
    fit_ax = _fit(data=[_d("uniaxial", [1.5, 2.0])]).plot()
    np.testing.assert_array_equal(ax.figure.get_size_inches(), fit_ax.figure.get_size_inches())
    plt.close("all")


def test_as_material_forms_and_messages():
    m = Material("neo_hookean", mu=1.0)
    assert as_material(m) is m
    assert as_material(("neo_hookean", {"mu": 1.0})) == m
    assert as_material("neo_hookean", {"mu": 1.0}) == m
    with _raises() as info:
        as_material(m, {"mu": 2.0})
    assert str(info.value) == "a Material already holds its constants"
    # only a tuple is a (name, constants) pair: a two-letter name or a list is not
    with _raises(match="unknown model 'xy'"):
        as_material("xy")
    with _raises(match="unknown model \\['neo_hookean'"):
        as_material(["neo_hookean", {"mu": 1.0}])
    with _raises() as info:
        as_material("neo_hookean")
    assert str(info.value) == "neo_hookean: parameters missing mu; expected mu"


# results.py -----------------------------------------------------------------------------------
def _d(lc, lam, **kwargs):
    lam = np.asarray(lam, float)
    return LoadCaseData(lc, lam, np.sign(lam - 1.0) * 0.1, **kwargs)


def test_range_text_by_hand():
    rng = (0.1, 10.0)
    assert _range_text(3.57, 10.0, rng) == "above 3.57"
    assert _range_text(0.1, 0.6148, rng) == "below 0.6148"
    assert _range_text(1.23456, 6.54321, rng) == "1.235-6.543"
    # to_dict keeps a non-finite standard error a float; the JSON writer spells it "inf" (lssa.json_format)
    assert _fit(standard_errors={"mu": float("inf")}).to_dict()["standard errors"] == {"mu": float("inf")}


def test_stable_on_data_tpu():
    # Table 1's MR5 (Abaqus): uniaxial stable from ≈ 0.615, equibiaxial stable up to ≈ 1.275
    mr5 = dict(TPU85A.parameters)
    ok = _fit("mooney_rivlin_5", mr5, data=[_d("equibiaxial", [1.1, 1.2]), _d("uniaxial", [0.7, 2.0])])
    assert ok.stable_on_data and ok.status == "ok" and ok.trustworthy
    assert not _fit("mooney_rivlin_5", mr5, data=[_d("equibiaxial", [1.1, 1.4])]).stable_on_data
    # stretch 1 to the data counts too: data at 1.3-1.4 is checked from 1
    assert not _fit("mooney_rivlin_5", mr5, data=[_d("equibiaxial", [1.3, 1.4])]).stable_on_data
    assert not _fit("mooney_rivlin_5", mr5, data=[_d("uniaxial", [0.5, 0.6])]).stable_on_data
    # only the fitted points: a strain range leaving out 1.4
    cut = _d("equibiaxial", [1.1, 1.4], strain_range=(0.0, 0.25))
    assert _fit("mooney_rivlin_5", mr5, data=[cut]).stable_on_data
    data = [_d("equibiaxial", [1.1, 1.4])]
    assert _fit("mooney_rivlin_5", mr5, data=data, strain_range=(0.0, 0.25)).stable_on_data
    assert _fit("mooney_rivlin_5", mr5, data=data, strain_range={"equibiaxial": (0.0, 0.25)}).stable_on_data
    assert not _fit("mooney_rivlin_5", mr5, data=data, strain_range={"uniaxial": (0.0, 0.25)}).stable_on_data
    bad = _fit("mooney_rivlin_5", mr5, data=data)
    assert bad.status == "unstable" and not bad.trustworthy
    # stretches beyond 0.1-10 are checked over 0.1-10 only (neo-Hookean: stable there)
    assert _fit(data=[_d("uniaxial", [0.05, 12.0])]).stable_on_data


def test_status_order_and_warnings():
    # not converged before not identifiable before degenerate before unstable
    ogden = {"mu1": 1.0, "alpha1": 2.0, "mu2": 0.0, "alpha2": 3.0}
    degenerate = "term 2 has negligible mu*alpha (0 * 3); its exponent is not determined by the data"
    f = _fit("ogden_2", ogden, converged=False, identifiable=False, unidentified="rank 3 of 4")
    assert f.status == "NOT CONVERGED" and f.success is False and not f.trustworthy
    assert f.warnings == [
        "ogden_2: the fit did NOT converge (best point found is shown)",
        "ogden_2: not identifiable from these data: rank 3 of 4",
        f"ogden_2: degenerate: {degenerate}",
    ]
    f = _fit("ogden_2", ogden, converged=np.bool_(True), identifiable=False, unidentified="rank 3 of 4")
    assert f.status == "not identifiable" and f.success is True
    f = _fit("ogden_2", ogden)
    assert f.degenerate == [degenerate] and f.status == "degenerate"
    assert f.warnings == [f"ogden_2: degenerate: {degenerate}"]
    nh = _fit()
    assert nh.status == "ok" and nh.warnings == [] and nh.degenerate == [] and nh.unstable_beyond_data == []


def test_unstable_warnings_of_table1():
    mr5 = dict(TPU85A.parameters)
    f = _fit("mooney_rivlin_5", mr5, data=[_d("equibiaxial", [1.1, 1.4])])
    r = TPU85A.stable_ranges()
    u0 = r.ranges["uniaxial"][0][0]
    e0, e1 = r.ranges["equibiaxial"][0]
    (p0, p1), (p2, p3), (p4, _) = r.ranges["planar"]
    assert u0 == pytest.approx(0.615, abs=0.005) and e1 == pytest.approx(1.275, abs=0.005)
    beyond = [
        f"uniaxial below {u0:.4g}",
        f"equibiaxial below {e0:.4g}, above {e1:.4g}",
        f"planar {p1:.4g}-{p2:.4g}, {p3:.4g}-{p4:.4g}",
    ]
    assert f.unstable_beyond_data == beyond
    assert f.warnings == [
        "mooney_rivlin_5: Drucker-unstable within the data",
        "mooney_rivlin_5: unstable beyond the data: " + "; ".join(beyond),
    ]
    # not converged: its instability within the data is not a separate line
    g = _fit("mooney_rivlin_5", mr5, data=[_d("equibiaxial", [1.1, 1.4])], converged=False)
    assert g.warnings[0] == "mooney_rivlin_5: the fit did NOT converge (best point found is shown)"
    assert len(g.warnings) == 2 and g.warnings[1].startswith("mooney_rivlin_5: unstable beyond")


def test_fit_result_material_stress_and_stability():
    f = _fit(parameters={"mu": 2.0})
    assert f.model_object is get_model("neo_hookean")
    assert float(f.stress("uniaxial", 2.0)) == pytest.approx(3.5, rel=1e-14)  # 2 (2 - 1/4)
    m = Material.from_fit(f)
    assert m == Material("neo_hookean", mu=2.0) and m.source == "fit (ok)"
    assert Material.from_fit(_fit(converged=False)).source == "fit (NOT CONVERGED)"
    assert f.stability.model == "neo_hookean" and f.stability.stretch_range == (0.1, 10.0)
    assert f.stability is f.stability  # computed once


def test_to_dict_by_hand():
    f = _fit(
        parameters={"mu": 2.0},
        standard_errors={"mu": float("inf")},
        rms={"uniaxial": 0.25},
        r2=0.75,
        objective=1.5,
        identifiable=False,
        unidentified="rank 0 of 1",
        starts=3,
        starts_at_best=2,
        message="m",
        data=[_d("uniaxial", [1.5, 2.0])],
    )
    d = f.to_dict()
    assert d == {
        "parameters": {"mu": 2.0},
        "standard errors": {"mu": float("inf")},  # JSON writes "inf" (lssa.json_format)
        "rms [MPa]": {"uniaxial": 0.25},
        "r2": 0.75,
        "error": "relative",
        "objective": 1.5,
        "converged": True,
        "status": "not identifiable",
        "identifiable": False,
        "unidentified": "rank 0 of 1",
        # the one criterion (lssa.identifiability), case (b): no finite standard error; the scale
        # of a modulus is the initial shear modulus, μ for neo-Hookean
        "identifiability": {
            "mu": {
                "verdict": "not identifiable",
                "reason": "no finite standard error: the data do not determine it",
                "value": 2.0,
                "standard error": float("inf"),
                "scale": 2.0,
            }
        },
        "degenerate": [],
        "warnings": ["neo_hookean: not identifiable from these data: rank 0 of 1"],
        "message": "m",
        "starts": 3,
        "starts at best": 2,
        "stable": {
            "on data": True,
            "everywhere": True,
            "stretch range": [0.1, 10.0],
            "ranges": {"uniaxial": [[0.1, 10.0]], "equibiaxial": [[0.1, 10.0]], "planar": [[0.1, 10.0]]},
            "outside the model's domain": {"uniaxial": [], "equibiaxial": [], "planar": []},
        },
    }
    assert _fit(standard_errors={"mu": 0.125}).to_dict()["standard errors"] == {"mu": 0.125}


def test_to_frame_and_str_by_hand():
    f = _fit(
        "mooney_rivlin_2",
        {"C10": 0.5, "C01": -0.125},
        standard_errors={"C10": 0.0123, "C01": 0.5},
        rms={"uniaxial": 0.012345678, "planar": 2.0},
        r2=0.99,
        objective=0.123456789,
        message="done",
    )
    frame = f.to_frame()
    assert frame.index.name == "mooney_rivlin_2 [MPa]" and list(frame.index) == ["C10", "C01"]
    assert frame["value"].tolist() == [0.5, -0.125] and frame["standard error"].tolist() == [0.0123, 0.5]
    assert str(f).splitlines() == [
        f"mooney_rivlin_2: {f.status}, relative error, objective 0.123457",
        "  C10       =  0.5  ± 0.0123",
        "  C01       = -0.125  ± 0.5",
        "  rms uniaxial     0.01235 MPa",
        "  rms planar       2 MPa",
        "  r2 = 0.990000; done",
    ]


def test_fit_plots():
    f = _fit(parameters={"mu": 1.0}, data=[_d("uniaxial", [1.5, 2.0]), _d("planar", [1.5, 2.0])])
    ax = f.plot()
    assert ax.get_lines()
    axes = f.plot_loadcases()
    assert len(axes) == 2 and [a.get_title() for a in axes] == ["uniaxial", "planar"]
    _, given_ax = plt.subplots()
    assert f.plot(given_ax) is given_ax
    plt.close("all")


def test_comparison_ranking_by_hand():
    mr5 = dict(TPU85A.parameters)
    ogden = {"mu1": 1.0, "alpha1": 2.0, "mu2": 0.0, "alpha2": 3.0}
    unstable_data = [_d("equibiaxial", [1.1, 1.4])]
    fits = {
        "a": _fit(objective=5.0),
        "b": _fit(objective=1.0),
        "c": _fit(objective=0.1, converged=False),
        "d": _fit(objective=0.2, identifiable=False),
        "e": _fit("ogden_2", ogden, objective=0.3),
        "f": _fit("mooney_rivlin_5", mr5, objective=0.4, data=unstable_data),
        "g": _fit("mooney_rivlin_5", mr5, objective=0.05, data=unstable_data, converged=False),
    }
    cmp = ModelComparison(fits)
    # ok by objective (b, a), then unstable (f), degenerate (e), not identifiable (d), not converged:
    # of those, the stable one (c) before the unstable (g) whatever their objectives
    assert cmp.ranking() == ["b", "a", "f", "e", "d", "c", "g"]
    assert cmp.by_error() == ["g", "c", "d", "e", "f", "b", "a"]
    frame = cmp.to_frame()
    assert list(frame.index) == ["b", "a", "f", "e", "d", "c", "g"]
    assert frame["rank"].tolist() == [1, 2, 3, 4, 5, 6, 7]
    assert frame["status"].tolist() == [
        "ok",
        "ok",
        "unstable",
        "degenerate",
        "not identifiable",
        "NOT CONVERGED",
        "NOT CONVERGED",
    ]
    assert frame["objective"].tolist() == [1.0, 5.0, 0.4, 0.3, 0.2, 0.1, 0.05]
    assert frame["r2"].tolist() == [0.99] * 7
    assert frame["rms uniaxial [MPa]"].tolist() == [0.01] * 7
    assert frame.loc["a", "stable uniaxial"] == "0.1-10"
    assert frame.loc["f", "stable equibiaxial"] == TPU85A.stable_ranges().summary("equibiaxial")


def test_comparison_plots_use_the_first_fits_load_cases():
    data = [_d("uniaxial", [1.5, 2.0]), _d("equibiaxial", [1.2, 1.3]), _d("planar", [1.5])]
    cmp = ModelComparison({"neo_hookean": _fit(data=data), "x": _fit(parameters={"mu": 2.0}, data=data)})
    axes = cmp.plot_loadcases()
    assert [a.get_title() for a in axes] == ["uniaxial", "equibiaxial", "planar"]
    assert cmp.plot().get_lines()
    given_axes = list(plt.subplots(1, 3)[1])
    assert cmp.plot_loadcases(given_axes) == given_axes
    assert [a.get_title() for a in given_axes] == ["uniaxial", "equibiaxial", "planar"]
    plt.close("all")


def test_fit_plot_options_reach_the_figure():
    data = [_d("uniaxial", [1.5, 2.0]), _d("planar", [1.5, 2.0])]
    f = _fit(parameters={"mu": 1.0}, data=data)
    ax = f.plot(color="red", label="mine", data=False)
    assert [ln.get_label() for ln in ax.get_lines()] == ["mine, uniaxial", "mine, planar"]
    assert all(ln.get_color() == "red" for ln in ax.get_lines())
    ax = f.plot()
    labels = [ln.get_label() for ln in ax.get_lines()]
    assert labels == ["uniaxial data", "neo_hookean, uniaxial", "planar data", "neo_hookean, planar"]
    assert ax.get_title() == "neo_hookean"
    a1, a2 = plt.subplots(1, 2)[1]
    assert f.plot_loadcases([a1, a2], color="red", label="mine", data=False) == [a1, a2]
    assert [ln.get_label() for ln in a1.get_lines()] == ["mine"] and a1.get_lines()[0].get_color() == "red"
    assert [ln.get_label() for ln in a2.get_lines()] == ["mine"]
    b1, b2 = plt.subplots(1, 2)[1]
    f.plot_loadcases([b1, b2])
    assert [ln.get_label() for ln in b1.get_lines()] == ["uniaxial data", "neo_hookean"]
    assert b1.get_lines()[0].get_color() == "k"
    plt.close("all")
