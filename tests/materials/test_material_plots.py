"""The figures of material fits (materials/plots.py): what a user sees on the axes.

Closed forms (neo-Hookean, W = μ/2 (I1 - 3), incompressible, nominal stress [MPa]):
uniaxial P = μ(λ - λ⁻²), equibiaxial P = μ(λ - λ⁻⁵), planar P = μ(λ - λ⁻³). The neo-Hookean
model is Drucker-stable at every stretch for μ > 0, so its curves are solid throughout; Table 1's
MR5 (TPU85A) is stable in equibiaxial tension only up to ≈ 1.275, so its curve there is dashed
beyond (the stability itself is taken from `Material.drucker_stable`, not from plots.py).
"""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from fit_stub import fit_stub as _fit  # noqa: E402

from lssa.errors import InputError  # noqa: E402
from lssa.materials import TPU85A  # noqa: E402
from lssa.materials.data import LoadCaseData  # noqa: E402
from lssa.materials.plots import axes_for, single_axes  # noqa: E402
from lssa.materials.results import ModelComparison  # noqa: E402

TAB20 = matplotlib.colormaps["tab20"].colors
LAB = "stretch [-]"
STRESS = "nominal stress [MPa]"


def _neo(lc, lam, mu=1.0):
    lam = np.asarray(lam, float)
    n = {"uniaxial": 2, "equibiaxial": 5, "planar": 3}[lc]
    return mu * (lam - lam**-n)


def _d(lc, lam, stress=None, **kwargs):
    lam = np.asarray(lam, float)
    stress = _neo(lc, lam) if stress is None else np.asarray(stress, float)
    return LoadCaseData(lc, lam, stress, **kwargs)


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


# single_axes / axes_for --------------------------------------------------------------------------
def test_plot_single_axes_new_given_and_refused():
    ax = single_axes(None)
    assert isinstance(ax, matplotlib.axes.Axes)
    np.testing.assert_array_equal(ax.figure.get_size_inches(), [6.0, 4.0])
    assert len(ax.figure.axes) == 1
    _, given = plt.subplots()
    assert single_axes(given) is given
    two = plt.subplots(1, 2)[1]
    for bad in (list(two), tuple(two), two):
        with pytest.raises(InputError) as info:
            single_axes(bad)
        assert str(info.value) == "plot(ax) takes one axes; plot_loadcases(axes) draws one per load case"


def test_plot_axes_for_new_side_by_side():
    out = axes_for(None, ["uniaxial", "planar", "uniaxial"])  # repeated load cases: one axes each
    assert list(out) == ["uniaxial", "planar"]
    a, b = out.values()
    assert a is not b and a.figure is b.figure and len(a.figure.axes) == 2
    np.testing.assert_array_equal(a.figure.get_size_inches(), [9.0, 4.0])  # 4.5 in a load case
    assert a.get_position().x0 < b.get_position().x0  # side by side, in order
    assert abs(a.get_position().y0 - b.get_position().y0) < 1e-12
    for lc, ax in out.items():
        assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_title()) == (LAB, STRESS, lc)
    one = axes_for(None, ["equibiaxial"])  # one load case: still a list of axes underneath
    (ax,) = one.values()
    assert isinstance(ax, matplotlib.axes.Axes)
    np.testing.assert_array_equal(ax.figure.get_size_inches(), [4.5, 4.0])


def test_plot_axes_for_given_axes():
    _, shared = plt.subplots()
    out = axes_for(shared, ["uniaxial", "planar"])
    assert list(out.values()) == [shared, shared]
    assert shared.get_title() == "planar"  # the last load case's title on the shared axes
    axs = list(plt.subplots(1, 3)[1])
    out = axes_for(axs, ["uniaxial", "planar"])  # more axes than load cases: the first ones
    assert out == {"uniaxial": axs[0], "planar": axs[1]} and axs[2].get_title() == ""
    out = axes_for(np.array(axs), ["uniaxial", "planar", "equibiaxial"])
    assert list(out.values()) == axs
    two = list(plt.subplots(1, 2)[1])
    with pytest.raises(InputError) as info:
        axes_for(two, ["uniaxial", "planar", "equibiaxial"])
    assert str(info.value) == "2 axes for 3 load cases"


# MaterialFit.plot / plot_loadcases ---------------------------------------------------------------
def test_plot_fit_one_axes_markers_and_closed_form():
    mu = 0.7
    data = [_d("uniaxial", [1.5, 2.0, 3.0]), _d("equibiaxial", [0.8, 1.4]), _d("planar", [1.2, 1.6])]
    f = _fit(parameters={"mu": mu}, data=data)
    ax = f.plot()
    lines = ax.get_lines()
    assert len(lines) == 6  # data and model for each load case; neo-Hookean is stable: no dashes
    assert [ln.get_label() for ln in lines] == [
        "uniaxial data",
        "neo_hookean, uniaxial",
        "equibiaxial data",
        "neo_hookean, equibiaxial",
        "planar data",
        "neo_hookean, planar",
    ]
    for i, (d, marker) in enumerate(zip(data, "os^")):
        pts, model = lines[2 * i], lines[2 * i + 1]
        np.testing.assert_array_equal(pts.get_xdata(), d.stretch)
        np.testing.assert_array_equal(pts.get_ydata(), d.stress)
        assert pts.get_marker() == marker and pts.get_linestyle() == "None"
        assert pts.get_markersize() == 4 and pts.get_markerfacecolor() == "none"
        assert pts.get_color() == model.get_color() == f"C{i}"  # one colour per load case
        # the model from stretch 1 (or the smallest below it) to the largest, 300 samples
        lam = np.linspace(min(d.stretch.min(), 1.0), d.stretch.max(), 300)
        np.testing.assert_allclose(model.get_xdata(), lam, rtol=0, atol=0)
        np.testing.assert_allclose(model.get_ydata(), _neo(d.loadcase, lam, mu), rtol=1e-12, atol=1e-15)
        assert model.get_linestyle() == "-" and model.get_marker() == "None"
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_title()) == (LAB, STRESS, "neo_hookean")
    legend = ax.get_legend()
    assert [t.get_text() for t in legend.get_texts()] == [ln.get_label() for ln in lines]
    assert (
        legend.get_texts()[0].get_fontsize()
        == matplotlib.font_manager.FontProperties(size="small").get_size()
    )


def test_plot_fit_strain_range_masks_data_and_model():
    data = [_d("uniaxial", [1.2, 1.5, 2.0, 3.0])]
    f = _fit(data=data, strain_range=(0.0, 1.0))  # strains 0-1: stretches 1.2-2.0 fitted
    ax = f.plot()
    pts, model = ax.get_lines()
    np.testing.assert_array_equal(pts.get_xdata(), [1.2, 1.5, 2.0])
    np.testing.assert_array_equal(pts.get_ydata(), _neo("uniaxial", [1.2, 1.5, 2.0]))
    assert model.get_xdata()[0] == 1.0 and model.get_xdata()[-1] == 2.0
    (a,) = f.plot_loadcases()
    pts, model = a.get_lines()
    np.testing.assert_array_equal(pts.get_xdata(), [1.2, 1.5, 2.0])
    assert model.get_xdata()[-1] == 2.0


def test_plot_fit_options_colour_label_no_data():
    data = [_d("uniaxial", [1.5, 2.0]), _d("planar", [1.5, 2.0])]
    f = _fit(data=data)
    ax = f.plot(color="red", label="mine")
    lines = ax.get_lines()
    assert [ln.get_label() for ln in lines] == [
        "uniaxial data",
        "mine, uniaxial",
        "planar data",
        "mine, planar",
    ]
    assert all(ln.get_color() == "red" for ln in lines)
    ax = f.plot(data=False)
    assert [ln.get_label() for ln in ax.get_lines()] == ["neo_hookean, uniaxial", "neo_hookean, planar"]
    assert [ln.get_color() for ln in ax.get_lines()] == ["C0", "C1"]


def test_plot_fit_loadcases_one_axes_each():
    data = [_d("uniaxial", [1.5, 2.0]), _d("planar", [0.9, 1.5])]
    f = _fit(parameters={"mu": 2.0}, data=data)
    axes = f.plot_loadcases()
    assert isinstance(axes, list) and len(axes) == 2 and axes[0].figure is axes[1].figure
    for a, d in zip(axes, data):
        assert (a.get_xlabel(), a.get_ylabel(), a.get_title()) == (LAB, STRESS, d.loadcase)
        pts, model = a.get_lines()
        assert pts.get_label() == f"{d.loadcase} data" and model.get_label() == "neo_hookean"
        assert pts.get_color() == "k"  # data black, the model in the axes' own colour cycle
        assert pts.get_marker() == {"uniaxial": "o", "planar": "^"}[d.loadcase]
        assert matplotlib.colors.to_hex(model.get_color()) == matplotlib.colors.to_hex("C0")
        assert model.get_linestyle() == "-"
        lam = np.linspace(min(d.stretch.min(), 1.0), d.stretch.max(), 300)
        np.testing.assert_allclose(model.get_ydata(), _neo(d.loadcase, lam, 2.0), rtol=1e-12, atol=1e-15)
        assert a.get_legend() is None
    # one given axes is shared by every load case: returned once
    _, shared = plt.subplots()
    assert f.plot_loadcases(shared) == [shared]
    assert len(shared.get_lines()) == 4
    with pytest.raises(InputError) as info:
        f.plot([shared, shared])
    assert str(info.value) == "plot(ax) takes one axes; plot_loadcases(axes) draws one per load case"


def _mr5_fit(**kwargs):
    return _fit(
        "mooney_rivlin_5",
        dict(TPU85A.parameters),
        data=[_d("equibiaxial", [1.1, 1.6], stress=[0.5, 1.0])],
        **kwargs,
    )


def test_plot_fit_dashed_where_unstable():
    lam = np.linspace(1.0, 1.6, 300)
    stable = TPU85A.drucker_stable("equibiaxial", lam)
    assert stable[0] and not stable[-1]  # MR5 equibiaxial: stable to ≈ 1.275 only
    P = TPU85A.stress("equibiaxial", lam)
    # the dashed piece: the unstable samples and one either side, so the pieces join
    edge = np.flatnonzero(~stable)[0]
    dashed_mask = ~stable
    dashed_mask[edge - 1] = True
    ax = _mr5_fit().plot()
    pts, solid, dashed = ax.get_lines()
    assert [ln.get_label() for ln in (solid, dashed)] == [
        "mooney_rivlin_5, equibiaxial",
        "mooney_rivlin_5, equibiaxial (unstable)",
    ]
    assert solid.get_linestyle() == "-" and dashed.get_linestyle() == "--"
    assert solid.get_color() == dashed.get_color() == pts.get_color() == "C0"
    np.testing.assert_array_equal(dashed.get_xdata(), lam)
    np.testing.assert_allclose(solid.get_ydata(), np.where(stable, P, np.nan), rtol=1e-12)
    np.testing.assert_allclose(dashed.get_ydata(), np.where(dashed_mask, P, np.nan), rtol=1e-12)
    (a,) = _mr5_fit().plot_loadcases(color="m")
    assert [ln.get_label() for ln in a.get_lines()[1:]] == ["mooney_rivlin_5", "mooney_rivlin_5 (unstable)"]
    assert [ln.get_color() for ln in a.get_lines()[1:]] == ["m", "m"]


def test_plot_fit_dashes_an_unstable_start_joined_on_its_right():
    # MR5 equibiaxial from 0.3 to 1.6: stable and unstable pieces meet (checked below); the dashed
    # piece is the unstable samples widened by one sample on each side
    lam = np.linspace(0.3, 1.6, 300)
    stable = TPU85A.drucker_stable("equibiaxial", lam)
    f = _fit("mooney_rivlin_5", dict(TPU85A.parameters), data=[_d("equibiaxial", [0.3, 1.6], stress=[0, 1])])
    ax = f.plot()
    dashed = ax.get_lines()[2]
    un = ~stable
    expected = un | np.r_[un[1:], False] | np.r_[False, un[:-1]]
    P = TPU85A.stress("equibiaxial", lam)
    with np.errstate(invalid="ignore"):
        np.testing.assert_allclose(dashed.get_ydata(), np.where(expected, P, np.nan), rtol=1e-12)
    runs = np.flatnonzero(np.diff(un.astype(int)))
    assert len(runs) >= 1  # stable and unstable pieces meet at least once


# ModelComparison.plot / plot_loadcases ------------------------------------------------------------
def _comparison(n, data):
    # fit i has μ = 1 + i/10 and objective i: ranked in the order of i
    return ModelComparison(
        {
            f"m{i:02d}": _fit(parameters={"mu": 1.0 + i / 10}, data=data, objective=float(i))
            for i in reversed(range(n))
        }
    )


def test_plot_comparison_one_axes():
    data = [_d("uniaxial", [1.5, 2.0]), _d("planar", [1.2, 1.8])]
    cmp = _comparison(3, data)
    ax = cmp.plot()
    lines = ax.get_lines()
    # the best fit's data first (per load case), then each model per load case
    labels = [ln.get_label() for ln in lines]
    assert labels == ["uniaxial data", "m00", "planar data", "m00", "m01", "m01", "m02", "m02"]
    pts = [lines[0], lines[2]]
    assert [p.get_marker() for p in pts] == ["o", "^"] and all(p.get_color() == "k" for p in pts)
    assert all(p.get_markersize() == 4 and p.get_markerfacecolor() == "none" for p in pts)
    np.testing.assert_array_equal(lines[2].get_xdata(), [1.2, 1.8])
    models = [ln for ln in lines if not ln.get_label().endswith("data")]
    for k, ln in enumerate(models):
        i = k // 2
        assert ln.get_color() == TAB20[2 * i]  # the dark shades of tab20, one model each
        assert ln.get_linestyle() == "-"
        lc = data[k % 2].loadcase
        lam = np.linspace(1.0, data[k % 2].stretch.max(), 300)
        np.testing.assert_allclose(ln.get_ydata(), _neo(lc, lam, 1.0 + i / 10), rtol=1e-12, atol=1e-15)
    assert (ax.get_xlabel(), ax.get_ylabel()) == (LAB, STRESS)
    legend = ax.get_legend()
    assert [t.get_text() for t in legend.get_texts()] == ["uniaxial data", "m00", "planar data", "m01", "m02"]
    assert legend._loc == 2  # upper left, outside to the right of the axes
    assert legend.borderaxespad == 0.0
    assert (
        legend.get_texts()[0].get_fontsize()
        == matplotlib.font_manager.FontProperties(size="small").get_size()
    )
    anchor = legend.get_bbox_to_anchor()
    np.testing.assert_allclose([anchor.x0, anchor.y0], ax.transAxes.transform((1.02, 1.0)))


def test_plot_comparison_loadcases_one_legend_on_the_last_axes():
    data = [_d("uniaxial", [1.5, 2.0]), _d("equibiaxial", [1.2, 1.4])]
    cmp = _comparison(2, data)
    axes = cmp.plot_loadcases()
    assert len(axes) == 2
    for a, d in zip(axes, data):
        assert (a.get_xlabel(), a.get_ylabel(), a.get_title()) == (LAB, STRESS, d.loadcase)
        pts, m0, m1 = a.get_lines()
        assert pts.get_label() == "data" and pts.get_marker() == "o" and pts.get_color() == "k"
        assert pts.get_markerfacecolor() == "none" and pts.get_markersize() == 4
        np.testing.assert_array_equal(pts.get_xdata(), d.stretch)
        assert [m0.get_label(), m1.get_label()] == ["m00", "m01"]
        assert [m0.get_color(), m1.get_color()] == [TAB20[0], TAB20[2]]
    assert axes[0].get_legend() is None
    legend = axes[1].get_legend()
    assert [t.get_text() for t in legend.get_texts()] == ["data", "m00", "m01"]
    assert legend._loc == 2
    # handles: the first of each label (the first axes' data markers)
    assert legend.legend_handles[0].get_marker() == "o"
    given = list(plt.subplots(1, 2)[1])
    assert cmp.plot_loadcases(given) == given


def test_plot_comparison_colours_and_styles_for_many_models():
    data = [_d("uniaxial", [1.5, 2.0])]
    n = 81
    ax = _comparison(n, data).plot()
    models = [ln for ln in ax.get_lines() if ln.get_label() != "uniaxial data"]
    assert [ln.get_label() for ln in models] == [f"m{i:02d}" for i in range(n)]
    for k, ln in enumerate(models):
        # 10 dark shades, then the 10 light ones, then the style changes every 20 models
        shade = k % 20
        expected = TAB20[2 * shade] if shade < 10 else TAB20[2 * (shade - 10) + 1]
        assert ln.get_color() == expected, k
        style = ["-", "-.", ":", (0, (5, 1))][(k // 20) % 4]
        if isinstance(style, tuple):
            ref = plt.Line2D([], [], linestyle=style, linewidth=ln.get_linewidth())
            assert ln._unscaled_dash_pattern == ref._unscaled_dash_pattern, k
        else:
            assert ln.get_linestyle() == style, k


def test_plot_comparison_dashes_unstable_model_and_labels_once():
    mr5 = _mr5_fit(objective=0.1)
    cmp = ModelComparison({"mr5": mr5})
    ax = cmp.plot()
    pts, solid, dashed = ax.get_lines()
    assert [solid.get_label(), dashed.get_label()] == ["mr5", "mr5 (unstable)"]
    assert solid.get_color() == dashed.get_color() == TAB20[0]
    assert dashed.get_linestyle() == "--"
    assert pts.get_marker() == "s"  # equibiaxial data


def test_plot_fit_default_draws_the_data():
    from lssa.materials.plots import plot_fit

    _, ax = plt.subplots()
    f = _fit(data=[_d("uniaxial", [1.5, 2.0])])
    assert plot_fit(f, ax, one=True) is ax
    assert [ln.get_label() for ln in ax.get_lines()] == ["uniaxial data", "neo_hookean, uniaxial"]


def test_plot_fit_dashes_the_compressive_start_only():
    # MR5 uniaxial: unstable below ≈ 0.615, stable above it up to 2 (Material.drucker_stable)
    lam = np.linspace(0.4, 2.0, 300)
    stable = TPU85A.drucker_stable("uniaxial", lam)
    assert not stable[0] and stable[-1] and stable[lam > 0.7].all()
    f = _fit("mooney_rivlin_5", dict(TPU85A.parameters), data=[_d("uniaxial", [0.4, 2.0], stress=[-1, 1])])
    _, solid, dashed = f.plot().get_lines()
    P = TPU85A.stress("uniaxial", lam)
    last = np.flatnonzero(~stable)[-1]
    dashed_mask = ~stable
    dashed_mask[last + 1] = True  # one sample into the stable part, so the pieces join; no more
    np.testing.assert_allclose(solid.get_ydata(), np.where(stable, P, np.nan), rtol=1e-12)
    np.testing.assert_allclose(dashed.get_ydata(), np.where(dashed_mask, P, np.nan), rtol=1e-12)
    assert np.isnan(dashed.get_ydata()[-1])


def test_plot_comparison_strain_range_and_legend_handles():
    data = [_d("uniaxial", [1.2, 1.5, 2.0, 3.0]), _d("planar", [1.2, 1.8])]
    fits = {
        f"m{i}": _fit(parameters={"mu": 1.0 + i}, data=data, objective=float(i), strain_range=(0.0, 1.0))
        for i in range(3)
    }
    ax = ModelComparison(fits).plot()
    lines = ax.get_lines()
    np.testing.assert_array_equal(lines[0].get_xdata(), [1.2, 1.5, 2.0])  # strains 0-1 only
    assert lines[1].get_xdata()[-1] == 2.0
    (a, b) = ModelComparison(fits).plot_loadcases()
    np.testing.assert_array_equal(a.get_lines()[0].get_xdata(), [1.2, 1.5, 2.0])
    # each legend entry's handle is a line of its own model, in its colour
    legend = ax.get_legend()
    texts = [t.get_text() for t in legend.get_texts()]
    assert texts == ["uniaxial data", "m0", "planar data", "m1", "m2"]
    colours = [matplotlib.colors.to_hex(h.get_color()) for h in legend.legend_handles]
    assert colours == [matplotlib.colors.to_hex(c) for c in ("k", TAB20[0], "k", TAB20[2], TAB20[4])]
    assert [h.get_marker() for h in legend.legend_handles[:3]] == ["o", "None", "^"]


def test_plot_comparison_unnamed_model_unstable_label():
    # a model named "" (a user's key): its dashed part is labelled "unstable", not " (unstable)"
    ax = ModelComparison({"": _mr5_fit()}).plot()
    solid, dashed = ax.get_lines()[1:]
    assert dashed.get_label() == "unstable" and dashed.get_linestyle() == "--"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["equibiaxial data", "unstable"]
