"""Smoke and consistency tests of ebf.plotting (Agg backend, no display).

Beyond "it runs": the sets a Fig. 2.1 panel highlights must add up to the value ebf computes,
the triangle's regions must tile the triangle, bars must have the heights of the values drawn,
and the explorer must recompute when a slider moves.
"""

from fractions import Fraction as Fr
import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import to_rgba  # noqa: E402
from matplotlib.patches import Polygon, Rectangle  # noqa: E402

import ebf  # noqa: E402
from ebf import Frame, MassFunction  # noqa: E402
from ebf import plotting  # noqa: E402

F = Frame("abc")
M = MassFunction(F, {"a": Fr(1, 5), "b": Fr(1, 10), "ab": Fr(3, 10), "bc": Fr(1, 10), "abc": Fr(3, 10)})


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _random_exact(frame, rng, empty=False):
    k = int(rng.integers(1, min(8, 1 << frame.n)))
    low = 0 if empty else 1
    masks = rng.choice(np.arange(low, 1 << frame.n), size=k, replace=False)
    weights = np.array([Fr(int(x)) for x in rng.integers(1, 10, size=k)], dtype=object)
    return MassFunction.from_arrays(frame, masks, weights, normalize=not empty) if not empty else \
        MassFunction.from_arrays(frame, masks, weights / weights.sum())


def _bars(ax):
    return [p for p in ax.patches if isinstance(p, Rectangle)]


# -- labels, orders, contributing sets --------------------------------------------------------

def test_subset_labels_and_size_order():
    assert [plotting.subset_label(F, x) for x in plotting.subsets_by_size(F)] == ["∅", "a", "b", "c", "ab", "ac", "bc", "abc"]
    assert plotting.subsets_by_size(F, include_empty=False)[0] == 1
    colours = Frame(["red", "green"])
    assert plotting.subset_label(colours, 3) == "{red, green}"
    assert plotting.subset_label(colours, 0) == "∅"


@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_contributing_sets_add_up_to_ebf_values(n):
    """The highlighted sets of a Fig. 2.1 panel sum to f(A), for every A and f (Eq. 2.6, 2.10, 2.14, 2.17)."""
    rng = np.random.default_rng(n)
    frame = Frame("abcd"[:n])
    for _ in range(5):
        m = _random_exact(frame, rng, empty=bool(rng.integers(0, 2)))
        for A in range(1 << frame.n):
            assert sum(m[B] for B in plotting.contributing_sets(frame, A, "m")) == m[A]
            for f in ("b", "bel", "pl", "q"):
                assert sum(m[B] for B in plotting.contributing_sets(frame, A, f)) == getattr(m, f)(A), (f, A)


def test_contributing_sets_of_fig_2_1():
    ab = F.mask("ab")
    labels = {f: {plotting.subset_label(F, x) for x in plotting.contributing_sets(F, ab, f)} for f in ("m", "bel", "pl", "q")}
    assert labels == {"m": {"ab"}, "bel": {"a", "b", "ab"}, "pl": {"a", "b", "ab", "ac", "bc", "abc"}, "q": {"ab", "abc"}}
    with pytest.raises(ebf.EBFError, match="unknown representation"):
        plotting.contributing_sets(F, ab, "w")


def test_format_value_and_html_table():
    assert plotting.format_value(Fr(3, 10)) == "3/10"
    assert plotting.format_value(0.123456, 3) == "0.123"
    assert plotting.format_value(float("nan")) == "—" and plotting.format_value(math.inf) == "∞"
    assert plotting.format_value(True) == "yes" and plotting.format_value(None) == "—"
    table = plotting.html_table(["A", "m(A)"], [("a", Fr(1, 5)), ("ab", 0.3)], caption="x < y")
    assert table.data.count("<tr>") == 3 and "1/5" in table.data and "0.3000" in table.data
    assert "x &lt; y" in table.data
    with pytest.raises(ebf.EBFError, match="row has 1 cells"):
        plotting.html_table(["A", "m(A)"], [("a",)])


# -- Fig. 2.1 -----------------------------------------------------------------------------------

def _polygon_area(xy):
    x, y = np.asarray(xy)[:, 0], np.asarray(xy)[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1)))


def test_triangle_layout_tiles_the_triangle():
    fig, ax = plt.subplots()
    patches = plotting.draw_subsets(ax, F, highlight=[F.mask("a"), F.mask("abc")], masses=M, target="ab")
    assert sorted(patches) == list(range(1, 8))  # the 7 non-empty subsets, no ∅
    areas = [_polygon_area(p.get_xy()) for p in patches.values()]  # a repeated closing vertex adds 0
    assert math.isclose(sum(areas), math.sqrt(3) / 4, rel_tol=1e-12)  # regions tile the unit triangle
    assert all(a > 0.02 for a in areas)
    lit = {x for x, p in patches.items() if p.get_facecolor() == to_rgba(plotting.REPRESENTATION_COLORS["m"])}
    assert lit == {F.mask("a"), F.mask("abc")}
    # the outline of the target is one extra polygon; masses of focal sets are written in their regions
    assert sum(isinstance(p, Polygon) for p in ax.patches) == 8
    texts = [t.get_text() for t in ax.texts]
    assert len(texts) == 7 and "ab\n3/10" in texts and "ac" in texts


def test_hasse_layout_sizes_and_errors():
    fig, ax = plt.subplots()
    patches = plotting.draw_subsets(ax, Frame("abcd"), highlight=[1, 3])
    assert len(patches) == 15 and len(ax.lines) == 4 * 8 - 4  # covering edges among non-empty sets
    fig, ax = plt.subplots()
    assert len(plotting.draw_subsets(ax, Frame("abcd"), include_empty=True)) == 16
    with pytest.raises(ebf.FrameTooLargeError):
        plotting.draw_subsets(ax, Frame("abcdef"))
    with pytest.raises(ebf.EBFError, match="triangle"):
        plotting.draw_subsets(ax, Frame("abcd"), layout="triangle")
    with pytest.raises(ebf.EBFError, match="another frame"):
        plotting.draw_subsets(ax, Frame("xyz"), masses=M)


def test_plot_representations_panels():
    fig, axes = plotting.plot_representations(M, "ab")
    assert len(axes) == 4
    assert [ax.get_title() for ax in axes] == ["m({a, b}) = 3/10", "bel({a, b}) = 3/5", "pl({a, b}) = 1", "q({a, b}) = 3/5"]
    for ax, rep, count in zip(axes, ("m", "bel", "pl", "q"), (1, 3, 6, 2)):
        color = to_rgba(plotting.REPRESENTATION_COLORS[rep])
        assert sum(p.get_facecolor() == color for p in ax.patches) == count, rep
    fig, axes = plotting.plot_representations(Frame("ab"), "a", representations=("b", "q"))
    assert [ax.get_title() for ax in axes] == ["b({a})", "q({a})"]


# -- bar charts ---------------------------------------------------------------------------------

def test_plot_masses_heights():
    ax = plotting.plot_masses(M)
    heights = [b.get_height() for b in _bars(ax)]
    assert len(heights) == 8 and heights == [float(M[x]) for x in plotting.subsets_by_size(F)]
    assert [t.get_text() for t in ax.get_xticklabels()][:2] == ["∅", "a"]

    fig, ax = plt.subplots()
    ms = {"m": M, "vacuous": MassFunction.vacuous(F), "dempster": ebf.dempster(M, M)}
    plotting.plot_masses(ms, ax, subsets="focal")
    focal = {int(x) for m in ms.values() for x in m.masks}
    assert len(_bars(ax)) == 3 * len(focal)

    fig, ax = plt.subplots()
    plotting.plot_masses(M, ax, representation="bel", include_empty=False)
    assert [b.get_height() for b in _bars(ax)] == [float(M.bel(x)) for x in plotting.subsets_by_size(F, False)]

    with pytest.raises(ebf.FrameTooLargeError):
        plotting.plot_masses(MassFunction.vacuous(Frame("abcdefg")))
    with pytest.raises(ebf.EBFError, match="same frame"):
        plotting.plot_masses({"x": M, "y": MassFunction.vacuous("ab")})
    with pytest.raises(ebf.EBFError, match="representation"):
        plotting.plot_masses(M, representation="w")


def test_plot_grouped_bars():
    ax = plotting.plot_grouped_bars(["u", "v"], {"s": [1, 2], "t": [3, 4], "r": [0, 1], "z": [2, 2]}, rotate=30)
    assert len(_bars(ax)) == 8 and ax.get_legend() is not None
    with pytest.raises(ebf.EBFError, match="2 categories"):
        plotting.plot_grouped_bars(["u", "v"], {"s": [1, 2, 3]})
    with pytest.raises(ebf.EBFError, match="at least one series"):
        plotting.plot_grouped_bars(["u"], {})


def test_plot_belief_intervals_match_bel_pl_betp():
    fig, ax = plt.subplots()
    plotting.plot_belief_intervals({"m": M, "vac": MassFunction.vacuous(F)}, ax)
    bars = _bars(ax)
    masks = plotting.subsets_by_size(F, include_empty=False)
    assert len(bars) == 2 * 7
    for bar, x in zip(bars[:7], masks):
        assert math.isclose(bar.get_y(), M.bel(x)) and math.isclose(bar.get_y() + bar.get_height(), M.pl(x))
    betp = ebf.pignistic(M)
    dots = ax.lines[0].get_ydata()
    assert np.allclose(dots, [float(sum(betp[lab] for lab in F.members(x))) for x in masks])
    fig, ax = plt.subplots()
    plotting.plot_belief_intervals(M, ax, subsets=["a", "bc"], betp=False)
    assert len(_bars(ax)) == 2 and not ax.lines


# -- summaries and the explorer -----------------------------------------------------------------

def test_uncertainty_summary():
    v = plotting.uncertainty_summary(MassFunction.vacuous(F))
    assert v["H"] is None and all(math.isclose(v[k], math.log2(3)) for k in ("GH", "H(BetP)", "AU", "HL(Θ)"))
    p = plotting.uncertainty_summary(MassFunction.bayesian(F, [Fr(1, 2), Fr(1, 4), Fr(1, 4)]))
    assert math.isclose(p["H"], 1.5) and math.isclose(p["AU"], 1.5) and p["GH"] == 0


def test_figure_png():
    fig, ax = plt.subplots()
    ax.plot([0, 1])
    assert plotting.figure_png(fig).startswith(b"\x89PNG")


def test_mass_explorer_updates():
    pytest.importorskip("ipywidgets")
    ex = plotting.mass_explorer(F, weights={"a": 2, "abc": 2})
    assert len(ex.sliders) == 7 and all(s.continuous_update is False for s in ex.sliders.values())
    assert ex.mass_function == MassFunction(F, {"a": 0.5, "abc": 0.5})
    assert bytes(ex.image.value).startswith(b"\x89PNG") and "<table" in ex.table.value
    before = ex.table.value
    ex.sliders[F.mask("bc")].value = 1.0          # observe() recomputes on every change
    assert ex.mass_function.isclose(MassFunction(F, {"a": 0.4, "bc": 0.2, "abc": 0.4}))
    assert ex.table.value != before and "0.400" in ex.table.value
    for s in ex.sliders.values():
        s.value = 0.0
    assert ex.mass_function is None and "All weights are 0" in ex.message.value
    bundle = plotting.mass_explorer("ab")._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle and "<img" in bundle["text/html"]
    assert isinstance(plotting.mass_explorer("ab"), plotting.MassExplorer)
    with pytest.raises(ebf.FrameTooLargeError):
        plotting.mass_explorer("abcde")
    with pytest.raises(ebf.EBFError, match=">= 0"):
        plotting.mass_explorer("ab", weights={"a": -1})


def test_bad_options_are_named_errors():
    """Issue 11: unknown representations/layouts are OptionError, mismatched frames FrameMismatchError,
    bad series ShapeError (all used to be the bare EBFError or a matplotlib/numpy exception)."""
    fig, ax = plt.subplots()
    with pytest.raises(ebf.OptionError):
        plotting.contributing_sets(F, "a", "mass")
    with pytest.raises(ebf.OptionError):
        plotting.draw_subsets(ax, F, layout="circle")
    with pytest.raises(ebf.OptionError):
        plotting.draw_subsets(ax, F, color="no-such-colour")
    with pytest.raises(ebf.OptionError):
        plotting.plot_masses(M, ax, bogus=1)                          # was a TypeError
    with pytest.raises(ebf.FrameMismatchError):
        plotting.plot_masses({"a": M, "b": MassFunction.vacuous(Frame("ab"))}, ax)
    with pytest.raises(ebf.ShapeError):
        plotting.plot_grouped_bars(["a"], {"s": [float("nan")]}, ax)  # was drawn silently
    with pytest.raises(ebf.ShapeError):
        plotting.html_table(["a", "b"], [[1]])
    with pytest.raises(ebf.EBFError, match="base"):
        plotting.uncertainty_summary(M, base=1)
