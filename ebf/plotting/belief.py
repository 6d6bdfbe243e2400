"""Plot and display helpers shared by the chapters of the book.

Nothing here computes a belief-function quantity of its own: every number drawn or
tabulated comes from the public ``ebf`` API (``m.bel``, ``m.to_dense``, ``ebf.pignistic``,
the uncertainty measures, ...). The helpers only decide *what to show and how*.

* :func:`draw_subsets` / :func:`plot_representations` — the picture of Fig. 2.1: the
  non-empty subsets of a small frame (a triangle for three elements, a Hasse diagram
  otherwise), with the sets that enter m(A), bel(A), pl(A) or q(A) highlighted
  (Eq. 2.6, 2.14, 2.17).
* :func:`plot_masses` — grouped bar charts of one or several mass functions (or any of
  their dense representations) over all subsets or over their focal sets.
* :func:`plot_belief_intervals` — the interval [bel(A), pl(A)] of each subset with
  BetP(A) inside it (Eq. 2.9, 2.16, 2.83).
* :func:`plot_grouped_bars` — the generic grouped bar chart underneath.
* :func:`html_table`, :func:`format_value` — small HTML tables (exact Fractions shown as
  fractions) that render in JupyterLab and in the HTML book without pandas.
* :func:`uncertainty_summary` — the measures of Sect. 2.8 of one mass function, collected.
* :class:`MassExplorer` / :func:`mass_explorer` — an ipywidgets explorer of a mass function
  on a small frame (sliders for the unnormalized weights of the non-empty subsets).

Matplotlib is needed (``pip install ebf[plot]``); ipywidgets only for the explorer. Every
plotting function takes an optional ``ax`` and returns what it drew on, so figures compose.
"""

from __future__ import annotations

import base64
import html as _html
import io
import math
from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import is_color_like
from matplotlib.figure import Figure
from matplotlib.patches import Polygon, Rectangle

from ..errors import EBFError, FrameMismatchError, FrameTooLargeError, MassError, OptionError, ShapeError, SubsetError
from ..frame import Frame
from ..mass import MassFunction, as_frame
from ..validation import as_finite_array, check_count, check_option, check_real

if TYPE_CHECKING:  # pragma: no cover
    from IPython.display import HTML

__all__ = [
    "REPRESENTATION_COLORS",
    "REPRESENTATIONS",
    "subset_label",
    "subsets_by_size",
    "contributing_sets",
    "draw_subsets",
    "plot_representations",
    "plot_grouped_bars",
    "plot_masses",
    "plot_belief_intervals",
    "format_value",
    "html_table",
    "uncertainty_summary",
    "figure_png",
    "mass_explorer",
]

#: one colour per representation, used consistently across the book
REPRESENTATION_COLORS = {
    "m": "#4c72b0",
    "b": "#8172b3",
    "bel": "#dd8452",
    "pl": "#55a868",
    "q": "#c44e52",
    "BetP": "#222222",
}
_GREY = "#e6e6e6"
_NAMES = {
    "m": "mass m(B) of the set itself",
    "b": "b: subsets B ⊆ A (∅ included)",
    "bel": "bel: non-empty subsets B ⊆ A",
    "pl": "pl: sets B with B ∩ A ≠ ∅",
    "q": "q: supersets B ⊇ A",
}
#: drawing every subset is for small frames only
MAX_DRAWN_BITS = 5
#: bar charts over all 2^n subsets
MAX_BAR_BITS = 6
#: listing all subsets (tables, orders)
MAX_LISTED_BITS = 10


# -- labels and orders ---------------------------------------------------------------------

#: the representations whose contributing sets :func:`contributing_sets` knows (Eq. 2.6, 2.10, 2.14, 2.17)
REPRESENTATIONS = ("m", "b", "bel", "pl", "q")


def _check_ax(ax: Any, name: str = "ax") -> Axes:
    if not isinstance(ax, Axes):
        raise EBFError(f"{name} must be a matplotlib Axes, got {type(ax).__name__}")
    return ax


def subset_label(frame: Frame | str, mask: int | str | Iterable, compact: bool = True) -> str:
    """A short printable name of a subset.

    Parameters
    ----------
    frame : Frame or str
        The frame (a string of one-character labels is read as a frame).
    mask : int, str or iterable of labels
        The subset (anything :meth:`Frame.mask` reads).
    compact : bool
        With one-character labels, write ``ab`` instead of ``{a, b}``.

    Returns
    -------
    str
        ``∅``, ``a``, ``ab`` (compact) or ``{red, green}`` (:meth:`Frame.format`).

    Raises
    ------
    FrameError, SubsetError
        A frame or subset that cannot be read.

    Examples
    --------
    >>> subset_label(Frame("abc"), 0b101)
    'ac'
    """
    frame = as_frame(frame)
    mask = frame.mask(mask)
    if mask == 0:
        return "∅"
    if compact and all(isinstance(x, str) and len(x) == 1 for x in frame.labels):
        return "".join(frame.members(mask))
    return frame.format(mask)


def subsets_by_size(frame: Frame | str, include_empty: bool = True) -> list[int]:
    """All masks of a small frame ordered by cardinality, then by mask (∅, a, b, c, ab, ac, ...).

    Parameters
    ----------
    frame : Frame or str
        At most ``MAX_LISTED_BITS`` = 10 elements.
    include_empty : bool
        Start with ∅ (mask 0).

    Returns
    -------
    list of int
        The masks.

    Raises
    ------
    FrameError
        A frame that cannot be read.
    FrameTooLargeError
        More than 10 elements.

    Examples
    --------
    >>> subsets_by_size("ab")
    [0, 1, 2, 3]
    """
    frame = as_frame(frame)
    if frame.n > MAX_LISTED_BITS:
        raise FrameTooLargeError(f"listing all 2^{frame.n} subsets for display is not useful; pass the subsets to show")
    masks = range(0 if include_empty else 1, 1 << frame.n)
    return sorted(masks, key=lambda x: (x.bit_count(), x))


def contributing_sets(frame: Frame | str, subset: int | str | Iterable, representation: str) -> list[int]:
    """The sets B whose mass enters f(A) for f = m, b, bel, pl or q (Eq. 2.6, 2.10, 2.14, 2.17).

    m(A): B = A; b(A): B ⊆ A; bel(A): ∅ ≠ B ⊆ A; pl(A): B ∩ A ≠ ∅; q(A): B ⊇ A.
    So f(A) is the sum of m(B) over the returned B (the tests check this against ebf).

    Parameters
    ----------
    frame : Frame or str
        At most 10 elements.
    subset : int, str or iterable of labels
        The set A.
    representation : {"m", "b", "bel", "pl", "q"}
        The function f.

    Returns
    -------
    list of int
        The masks B, ordered by size.

    Raises
    ------
    OptionError
        An unknown representation.
    FrameError, SubsetError, FrameTooLargeError
        A frame or subset that cannot be read, or a frame of more than 10 elements.

    Examples
    --------
    >>> contributing_sets("ab", "a", "pl")
    [1, 3]
    """
    frame = as_frame(frame)
    check_option(representation, REPRESENTATIONS, "representation")
    a = frame.mask(subset)
    tests = {
        "m": lambda b: b == a,
        "b": lambda b: b & ~a == 0,
        "bel": lambda b: b != 0 and b & ~a == 0,
        "pl": lambda b: b & a != 0,
        "q": lambda b: b & a == a,
    }
    return [b for b in subsets_by_size(frame) if tests[representation](b)]


def format_value(x: Any, digits: int = 4) -> str:
    """A value as table text: Fractions as ``3/10``, floats rounded to ``digits`` decimals.

    Parameters
    ----------
    x : object
        Booleans become ``yes``/``no``, NaN and None ``—``, infinities ``∞``/``−∞``; anything else
        is shown by ``str``.
    digits : int
        Decimals of a float (0 to 17).

    Returns
    -------
    str

    Raises
    ------
    EBFError
        ``digits`` not an integer in [0, 17].

    Examples
    --------
    >>> format_value(Fraction(3, 10)), format_value(0.123456, 3)
    ('3/10', '0.123')
    """
    digits = check_count(digits, "digits", 0)
    if digits > 17:
        raise EBFError(f"digits must be at most 17 (the precision of a float), got {digits}")
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if isinstance(x, Fraction):
        return str(x)
    if isinstance(x, (float, np.floating)):
        if math.isnan(x):
            return "—"
        if math.isinf(x):
            return "∞" if x > 0 else "−∞"
        return f"{float(x):.{digits}f}"
    if x is None:
        return "—"
    return str(x)


def html_table(header: Sequence[str], rows: Iterable[Sequence[Any]], caption: str | None = None,
               digits: int = 4) -> HTML:
    """An ``IPython.display.HTML`` table (values through :func:`format_value`).

    Shown by JupyterLab and kept by the HTML book; the raw markup is the object's ``.data``.

    Parameters
    ----------
    header : sequence of str
        Column names (escaped).
    rows : iterable of sequences
        One sequence of values per row, each as long as ``header``.
    caption : str, optional
        Table caption.
    digits : int
        Decimals of floats (:func:`format_value`).

    Returns
    -------
    IPython.display.HTML

    Raises
    ------
    ShapeError
        A row whose length differs from the header's, or a row that is not a sequence.
    EBFError
        A bad ``digits``.
    """
    from IPython.display import HTML

    format_value(0, digits)
    if isinstance(header, str):
        header = [header]
    head = "".join(f"<th>{_html.escape(str(h))}</th>" for h in header)
    body = []
    for row in rows:
        if isinstance(row, str) or not isinstance(row, Iterable):
            raise ShapeError(f"a table row must be a sequence of values, got {type(row).__name__}")
        row = list(row)
        if len(row) != len(header):
            raise ShapeError(f"a table row has {len(row)} cells but the header has {len(header)}")
        body.append("<tr>" + "".join(f"<td>{_html.escape(format_value(v, digits))}</td>" for v in row) + "</tr>")
    cap = f"<caption>{_html.escape(caption)}</caption>" if caption else ""
    return HTML(f'<table class="ebf-table">{cap}<thead><tr>{head}</tr></thead><tbody>{"".join(body)}</tbody></table>')


# -- Fig. 2.1: the subsets of a small frame ---------------------------------------------------

def _triangle_regions() -> dict[int, np.ndarray]:
    """A partition of a triangle into the 7 non-empty subsets of a 3-element frame.

    Corners are the singletons (a bottom left, b bottom right, c on top), the trapezoids
    along the edges are the pairs, the inner triangle is Θ. Adjacent regions differ by one
    element, as in Fig. 2.1.
    """
    V = np.array([[0.0, 0.0], [1.0, 0.0], [0.5, math.sqrt(3) / 2]])
    G = V.mean(axis=0)
    s, t = 0.36, 0.30  # inner triangle scale, corner size along the edges
    inner = G + s * (V - G)

    def edge_point(i: int, j: int) -> np.ndarray:  # on edge ij, near corner i
        return V[i] + t * (V[j] - V[i])

    regions: dict[int, np.ndarray] = {}
    for i in range(3):
        j, k = (i + 1) % 3, (i + 2) % 3
        regions[1 << i] = np.array([V[i], edge_point(i, j), inner[i], edge_point(i, k)])
    for i, j in ((0, 1), (1, 2), (0, 2)):
        regions[(1 << i) | (1 << j)] = np.array([edge_point(i, j), edge_point(j, i), inner[j], inner[i]])
    regions[0b111] = inner
    return regions


def _hasse_boxes(n: int, include_empty: bool) -> tuple[dict[int, np.ndarray], list[tuple[int, int]]]:
    """Box centres of a Hasse diagram (level = cardinality) and its covering edges."""
    centres: dict[int, np.ndarray] = {}
    for k in range(0 if include_empty else 1, n + 1):
        level = [x for x in range(1 << n) if x.bit_count() == k]  # ascending masks: a, b, ab, c, ...
        level.sort(key=lambda x: [i for i in range(n) if x >> i & 1])  # lexicographic: ab, ac, bc
        width = len(level)
        for j, x in enumerate(level):
            centres[x] = np.array([(j + 0.5) / width, k / max(n, 1)])
    edges = [(x, x | (1 << i)) for x in centres for i in range(n) if not x >> i & 1 and (x | (1 << i)) in centres]
    return centres, edges


def draw_subsets(ax: Axes, frame: Frame | str, highlight: Iterable[int] = (), *, masses: MassFunction | None = None,
                 target: int | str | Iterable | None = None, color: str = REPRESENTATION_COLORS["m"], layout: str = "auto",
                 include_empty: bool = False, title: str | None = None) -> dict[int, Any]:
    """Draw the subsets of a small frame as regions (three elements) or boxes (Hasse diagram).

    Parameters
    ----------
    ax : matplotlib Axes
    frame : Frame
        At most ``MAX_DRAWN_BITS`` = 5 elements.
    highlight : iterable of masks
        Sets filled with ``color``; the others are grey.
    masses : MassFunction, optional
        If given, every set with positive mass shows it under its name.
    target : subset, optional
        Outlined with a thick border (the A of Fig. 2.1).
    layout : {"auto", "triangle", "hasse"}
        ``auto`` is the triangle of Fig. 2.1 for three elements and a Hasse diagram otherwise.
    include_empty : bool
        Draw ∅ too (Hasse layout only; the triangle, like Fig. 2.1, leaves it out).

    color : matplotlib colour
        Fill of the highlighted sets.
    title : str, optional
        Panel title.

    Returns
    -------
    dict mask -> patch
        The patch of every drawn set (so callers and tests can inspect the colours).

    Raises
    ------
    FrameTooLargeError
        More than 5 elements.
    OptionError
        An unknown layout, or a colour matplotlib does not know.
    FrameMismatchError
        ``masses`` on another frame.
    MassError
        ``masses`` not a MassFunction.
    FrameError, SubsetError
        A frame or subset that cannot be read.
    EBFError
        ``ax`` not an Axes, or the triangle layout for a frame other than three elements.
    """
    _check_ax(ax)
    frame = as_frame(frame)
    if frame.n > MAX_DRAWN_BITS:
        raise FrameTooLargeError(f"drawing all subsets is for frames of at most {MAX_DRAWN_BITS} elements, got {frame.n}")
    if masses is not None and not isinstance(masses, MassFunction):
        raise MassError(f"masses must be an ebf.MassFunction, got {type(masses).__name__}")
    if masses is not None and masses.frame != frame:
        raise FrameMismatchError("the mass function is defined on another frame than the one drawn")
    check_option(layout, ("auto", "triangle", "hasse"), "layout")
    if not isinstance(color, str) or not is_color_like(color):
        raise OptionError(f"color must be a matplotlib colour name or hex string, got {color!r}")
    if layout == "auto":
        layout = "triangle" if frame.n == 3 and not include_empty else "hasse"
    if layout == "triangle" and (frame.n != 3 or include_empty):
        raise OptionError("the triangle layout (Fig. 2.1) is for three-element frames without ∅; use layout='hasse'")
    if isinstance(highlight, (int, np.integer)):
        highlight = [highlight]
    lit = {frame.mask(x) for x in highlight}
    tmask = None if target is None else frame.mask(target)
    patches: dict[int, Any] = {}

    def label_of(x: int) -> str:
        text = subset_label(frame, x)
        if masses is not None and masses[x] != 0:
            text += "\n" + format_value(masses[x], 3)
        return text

    if layout == "triangle":
        for x, poly in _triangle_regions().items():
            patch = Polygon(poly, closed=True, facecolor=color if x in lit else _GREY, edgecolor="white", linewidth=2)
            ax.add_patch(patch)
            patches[x] = patch
            cx, cy = poly.mean(axis=0)
            ax.text(cx, cy, label_of(x), ha="center", va="center", fontsize=9,
                    color="white" if x in lit else "black")
        if tmask is not None and tmask in patches:
            ax.add_patch(Polygon(_triangle_regions()[tmask], closed=True, fill=False, edgecolor="black", linewidth=2.5))
        ax.set_xlim(-0.05, 1.05)
        ax.set_ylim(-0.05, math.sqrt(3) / 2 + 0.05)
    else:
        centres, edges = _hasse_boxes(frame.n, include_empty)
        levels = frame.n + 1
        w = min(0.8 / max(sum(1 for x in centres if x.bit_count() == k) for k in range(levels)), 0.22)
        h = 0.55 / levels
        for x, y in edges:
            (x0, y0), (x1, y1) = centres[x], centres[y]
            ax.plot([x0, x1], [y0 + h / 2, y1 - h / 2], color="#bbbbbb", linewidth=0.8, zorder=1)
        for x, (cx, cy) in centres.items():
            patch = Rectangle((cx - w / 2, cy - h / 2), w, h, facecolor=color if x in lit else _GREY,
                              edgecolor="black" if x == tmask else "white", linewidth=2.5 if x == tmask else 1, zorder=2)
            ax.add_patch(patch)
            patches[x] = patch
            ax.text(cx, cy, label_of(x), ha="center", va="center", fontsize=8, zorder=3,
                    color="white" if x in lit else "black")
        lo = 0 if include_empty else 1 / max(frame.n, 1)
        ax.set_xlim(0, 1)
        ax.set_ylim(lo - h, 1 + h)
    ax.set_aspect("equal" if layout == "triangle" else "auto")
    ax.set_xticks([])
    ax.set_yticks([])
    for side in ax.spines.values():
        side.set_visible(False)
    if title:
        ax.set_title(str(title), fontsize=10)
    return patches


def plot_representations(m: MassFunction | Frame | str, subset: int | str | Iterable = "ab",
                         representations: Sequence[str] = ("m", "bel", "pl", "q"), *, layout: str = "auto",
                         figsize: tuple[float, float] | None = None) -> tuple[Figure, np.ndarray]:
    """Fig. 2.1: one panel per representation f, highlighting the sets whose mass makes up f(A).

    Parameters
    ----------
    m : MassFunction or Frame
        With a mass function the panels show the masses and the title the value f(A)
        (from ``m.bel(A)``, ``m.pl(A)``, ...); with a frame only the sets are drawn.
    subset : subset of the frame
        The set A (``{a, b}`` in Fig. 2.1).
    representations : sequence of "m", "b", "bel", "pl", "q"
        With "b" the Hasse layout also draws ∅ (b counts m(∅)); the three-element triangle,
        like Fig. 2.1, never does, so there b(A) = bel(A) + m(∅) shows one term undrawn.
    layout : {"auto", "triangle", "hasse"}
        As :func:`draw_subsets`.
    figsize : (float, float), optional
        Figure size in inches (default 2.9 per panel).

    Returns
    -------
    (Figure, array of Axes)

    Raises
    ------
    OptionError
        An unknown representation or layout.
    ShapeError
        No representations, or a bad ``figsize``.
    FrameError, SubsetError, FrameTooLargeError
        As :func:`draw_subsets`.
    """
    import matplotlib.pyplot as plt

    mf = m if isinstance(m, MassFunction) else None
    frame = mf.frame if mf is not None else as_frame(m)
    if frame.n > MAX_DRAWN_BITS:
        raise FrameTooLargeError(f"drawing all subsets is for frames of at most {MAX_DRAWN_BITS} elements, got {frame.n}")
    a = frame.mask(subset)
    representations = [representations] if isinstance(representations, str) else list(representations)
    if not representations:
        raise ShapeError("plot_representations needs at least one representation")
    for rep in representations:
        check_option(rep, REPRESENTATIONS, "representation")
    check_option(layout, ("auto", "triangle", "hasse"), "layout")
    if figsize is not None:
        figsize = tuple(as_finite_array(figsize, "figsize", shape=(2,)))
        if min(figsize) <= 0 or max(figsize) > 100:
            raise ShapeError(f"figsize must be two sizes in (0, 100] inches, got {figsize}")
    k = len(representations)
    include_empty = "b" in representations and layout != "triangle" and frame.n != 3
    fig, axes = plt.subplots(1, k, figsize=figsize or (2.9 * k, 2.9), squeeze=False)
    axes = axes[0]
    name = subset_label(frame, a, compact=False) if a else "∅"
    for ax, rep in zip(axes, representations):
        sets = contributing_sets(frame, a, rep)
        title = f"{rep}({name})"
        if mf is not None:
            value = mf[a] if rep == "m" else getattr(mf, rep)(a)
            title += f" = {format_value(value, 3)}"
        draw_subsets(ax, frame, sets, masses=mf, target=a, color=REPRESENTATION_COLORS[rep], layout=layout,
                     include_empty=include_empty, title=title)
        ax.set_xlabel(_NAMES[rep], fontsize=8)
    fig.tight_layout()
    return fig, axes


# -- bar charts -----------------------------------------------------------------------------------

def plot_grouped_bars(categories: Sequence[str], series: Mapping[str, Sequence[float]], ax: Axes | None = None, *,
                      colors: Mapping[str, str] | Sequence[str] | None = None, width: float = 0.8,
                      ylabel: str | None = None, title: str | None = None, legend: bool = True,
                      rotate: float = 0.0) -> Axes:
    """Grouped bars: one group per category, one bar per series (in the order given).

    Parameters
    ----------
    categories : sequence of str
        One group of bars per category (the x tick labels).
    series : mapping name -> sequence of float
        One bar per category for each series; values finite (Fractions are converted to float).
    ax : Axes, optional
        Where to draw (a new figure if omitted).
    colors : mapping name -> colour, or sequence of colours, optional
        Bar colours (a sequence is cycled).
    width : float
        Width of a group, in (0, 1].
    ylabel, title : str, optional
        Axis label and title.
    legend : bool
        Draw a legend when there are several series.
    rotate : float
        Rotation of the tick labels in degrees.

    Returns
    -------
    Axes
        It holds ``len(categories) * len(series)`` bar patches.

    Raises
    ------
    ShapeError
        No series, a series of the wrong length, non-finite values.
    OptionError
        A colour matplotlib does not know.
    EBFError
        ``ax`` not an Axes, or a bad ``width``/``rotate``.
    """
    import matplotlib.pyplot as plt

    if isinstance(categories, str) or not isinstance(categories, Iterable):
        raise ShapeError(f"categories must be a sequence of labels, got {type(categories).__name__}")
    categories = [str(c) for c in categories]
    if not isinstance(series, Mapping):
        raise ShapeError(f"series must be a mapping name -> values, got {type(series).__name__}")
    names = list(series)
    if not names:
        raise ShapeError("plot_grouped_bars needs at least one series")
    width = check_real(width, "width", low=0, high=1, low_open=True)
    rotate = check_real(rotate, "rotate")
    data = {}
    for name in names:
        vals = series[name]
        if isinstance(vals, str) or not isinstance(vals, Iterable):
            raise ShapeError(f"series {name!r} must be a sequence of numbers, got {type(vals).__name__}")
        vals = list(vals)
        try:
            vals = np.array([float(v) for v in vals], dtype=float) if all(isinstance(v, Fraction) for v in vals) \
                else as_finite_array(vals, f"series {name!r}")
        except (TypeError, ValueError) as err:
            if isinstance(err, EBFError):
                raise
            raise ShapeError(f"series {name!r} must hold real numbers ({err})") from None
        if vals.shape != (len(categories),):
            raise ShapeError(f"series {name!r} has {vals.size} values for {len(categories)} categories")
        data[name] = as_finite_array(vals, f"series {name!r}")
    color_list = list(colors.values()) if isinstance(colors, Mapping) else \
        ([] if colors is None else [colors] if isinstance(colors, str) else list(colors))
    for c in color_list:
        if c is not None and not is_color_like(c):
            raise OptionError(f"unknown colour {c!r}; use a matplotlib colour name or hex string")
    if colors is not None and not isinstance(colors, Mapping) and not color_list:
        raise ShapeError("colors must not be empty")
    if ax is None:
        _, ax = plt.subplots(figsize=(max(4.0, 0.45 * len(categories) * max(1, len(series)) ** 0.5 + 2), 3))
    _check_ax(ax)
    x = np.arange(len(categories))
    bw = width / len(names)
    for i, name in enumerate(names):
        vals = data[name]
        if isinstance(colors, Mapping):
            c = colors.get(name)
        elif colors is not None:
            c = color_list[i % len(color_list)]
        else:
            c = None
        ax.bar(x - width / 2 + (i + 0.5) * bw, vals, bw, label=str(name), color=c)
    ax.set_xticks(x)
    ax.set_xticklabels(categories, rotation=rotate, ha="right" if rotate else "center")
    if ylabel:
        ax.set_ylabel(str(ylabel))
    if title:
        ax.set_title(str(title))
    if legend and len(names) > 1:
        if len(names) > 3:  # many series: keep the legend clear of the bars
            ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
        else:
            ax.legend(fontsize=8)
    return ax


def _as_named(ms: Any) -> dict[str, MassFunction]:
    if isinstance(ms, MassFunction):
        return {"m": ms}
    if isinstance(ms, Mapping):
        out = {str(k): v for k, v in ms.items()}
    elif isinstance(ms, Iterable) and not isinstance(ms, str):
        out = {f"m{i + 1}": m for i, m in enumerate(ms)}
    else:
        out = {}
    if not out or not all(isinstance(m, MassFunction) for m in out.values()):
        raise MassError("expected a MassFunction, or a mapping name -> MassFunction / a sequence of them")
    frames = {m.frame for m in out.values()}
    if len(frames) != 1:
        raise FrameMismatchError("all mass functions in one chart must be defined on the same frame")
    return out


def _masks(frame: Frame, subsets: Any) -> list[int]:
    if isinstance(subsets, str) or not isinstance(subsets, Iterable):
        raise SubsetError(f"subsets must be one of the keywords or a sequence of subsets, got {subsets!r}")
    return [frame.mask(x) for x in subsets]


_BAR_OPTIONS = ("colors", "width", "ylabel", "title", "legend", "rotate")


def plot_masses(ms: MassFunction | Mapping[str, MassFunction] | Sequence[MassFunction], ax: Axes | None = None, *,
                subsets: str | Sequence = "all", representation: str = "m", include_empty: bool = True,
                **kwargs: Any) -> Axes:
    """Bar chart of one or several mass functions (or of their b, bel, pl, q) over subsets.

    Parameters
    ----------
    ms : MassFunction, mapping name -> MassFunction, or sequence of MassFunction
        All on one frame.
    subsets : "all", "focal" or a sequence of subsets
        ``all``: every subset (ordered by size, frames of at most 6 elements); ``focal``:
        the union of the focal sets of the functions shown.
    representation : "m", "b", "bel", "pl" or "q"
        Which dense vector (``m.to_dense(representation)``) to draw.
    include_empty : bool
        Keep ∅ in the "all" order (unnormalized functions put mass on it).
    **kwargs
        Passed to :func:`plot_grouped_bars` (colors, title, ylabel, rotate, ...).

    Returns
    -------
    Axes with ``len(subsets) * len(ms)`` bars.

    Raises
    ------
    MassError
        ``ms`` holds something else than mass functions.
    FrameMismatchError
        Mass functions on different frames.
    OptionError
        An unknown representation or keyword argument.
    FrameTooLargeError
        ``subsets="all"`` on more than 6 elements.
    SubsetError
        A subset that cannot be read.
    """
    named = _as_named(ms)
    frame = next(iter(named.values())).frame
    check_option(representation, REPRESENTATIONS, "representation")
    for key in kwargs:
        check_option(key, _BAR_OPTIONS, "keyword argument")
    if subsets == "all":
        if frame.n > MAX_BAR_BITS:
            raise FrameTooLargeError(f"a bar for each of the 2^{frame.n} subsets is unreadable; use subsets='focal'")
        masks = subsets_by_size(frame, include_empty)
    elif subsets == "focal":
        masks = sorted({int(x) for m in named.values() for x in m.masks}, key=lambda x: (x.bit_count(), x))
    else:
        masks = _masks(frame, subsets)
    if representation == "m":
        values = {k: [m[x] for x in masks] for k, m in named.items()}
    else:
        values = {k: [getattr(m, representation)(x) for x in masks] for k, m in named.items()}
    if len(named) == 1 and "colors" not in kwargs:
        kwargs["colors"] = [REPRESENTATION_COLORS.get(representation, None)]
    kwargs.setdefault("ylabel", representation if len(named) > 1 else f"{representation}(A)")
    return plot_grouped_bars([subset_label(frame, x) for x in masks], values, ax, **kwargs)


def plot_belief_intervals(ms: MassFunction | Mapping[str, MassFunction] | Sequence[MassFunction],
                          ax: Axes | None = None, *, subsets: str | Sequence = "nonempty", betp: bool = True,
                          title: str | None = None) -> Axes:
    """The interval [bel(A), pl(A)] of every subset, for one or several mass functions.

    A thick bar spans bel(A)…pl(A) (Eq. 2.6, 2.14); a dot marks BetP(A) = Σ_{a∈A} BetP(a)
    (Eq. 2.83), which always lies inside (Eq. 2.9, 2.16) for a normalized mass function.

    Parameters
    ----------
    ms : MassFunction, mapping name -> MassFunction, or sequence of MassFunction
        All on one frame.
    ax : Axes, optional
        Where to draw (a new figure if omitted).
    subsets : "nonempty", "all" or a sequence of subsets
        ``nonempty``/``all``: every non-empty subset / every subset (frames of at most 6 elements).
    betp : bool
        Mark BetP(A) (needs normalized mass functions, see :func:`ebf.pignistic`).
    title : str, optional
        Panel title.

    Returns
    -------
    Axes
        One bar and, with ``betp``, one dot per (subset, mass function).

    Raises
    ------
    MassError, FrameMismatchError, FrameTooLargeError, SubsetError
        As :func:`plot_masses`.
    EBFError
        ``ax`` not an Axes (and whatever :func:`ebf.pignistic` raises for ``betp``).
    """
    import matplotlib.pyplot as plt
    from ..decision import pignistic_vector

    named = _as_named(ms)
    frame = next(iter(named.values())).frame
    if subsets in ("nonempty", "all"):
        if frame.n > MAX_BAR_BITS:
            raise FrameTooLargeError(f"an interval for each of the 2^{frame.n} subsets is unreadable; list the subsets")
        masks = subsets_by_size(frame, include_empty=subsets == "all")
    else:
        masks = _masks(frame, subsets)
    bet_vectors = {name: pignistic_vector(m).astype(float) for name, m in named.items()} if betp else {}
    if ax is None:
        _, ax = plt.subplots(figsize=(max(4.0, 0.5 * len(masks) * len(named) ** 0.5 + 2), 3))
    _check_ax(ax)
    k = len(named)
    width = 0.8 / k
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (name, m) in enumerate(named.items()):
        lo = np.array([float(m.bel(x)) for x in masks])
        hi = np.array([float(m.pl(x)) for x in masks])
        pos = np.arange(len(masks)) - 0.4 + (i + 0.5) * width
        color = colors[i % len(colors)] if k > 1 else REPRESENTATION_COLORS["pl"]
        ax.bar(pos, hi - lo, width * 0.8, bottom=lo, color=color, alpha=0.6, label=f"{name}: [bel, pl]" if k > 1 else "[bel, pl]")
        # caps at both ends, so that a point interval (bel = pl) stays visible
        ax.hlines(np.concatenate((lo, hi)), np.tile(pos - width * 0.4, 2), np.tile(pos + width * 0.4, 2), color=color, linewidth=2)
        if betp:
            p = bet_vectors[name]
            bet = np.array([sum(p[j] for j in range(frame.n) if x >> j & 1) for x in masks])
            ax.plot(pos, bet, "o", color=REPRESENTATION_COLORS["BetP"], markersize=4,
                    label="BetP" if i == 0 else None)
    ax.set_xticks(np.arange(len(masks)))
    ax.set_xticklabels([subset_label(frame, x) for x in masks])
    ax.set_ylim(-0.02, 1.05)
    ax.set_ylabel("belief … plausibility")
    if title:
        ax.set_title(str(title))
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0), frameon=False)
    return ax


# -- summaries ---------------------------------------------------------------------------------------

def uncertainty_summary(m: MassFunction, base: float = 2) -> dict[str, float | None]:
    """The measures of Sect. 2.8 for one normalized mass function, in bits by default.

    Parameters
    ----------
    m : MassFunction
        Normalized (m(∅) = 0).
    base : float
        Base of the logarithms (2: bits, e: nats), finite, > 0 and ≠ 1.

    Returns
    -------
    dict
        ``GH`` (generalized Hartley, Eq. 2.87), ``H(BetP)`` (pignistic entropy, Eq. 2.89),
        ``AU`` (aggregate uncertainty, Eq. 2.88), ``H`` (Shannon entropy of m, Eq. 2.85 — only
        for a Bayesian m, None otherwise: it is not defined) and ``HL(Θ)`` = log |Θ| (Hartley's
        measure of Θ, Eq. 2.86, the largest value any of them can take).

    Raises
    ------
    MassError
        ``m`` is not a MassFunction (or is unnormalized, from the measures themselves).
    EBFError
        A bad ``base``.
    """
    from ..uncertainty import aggregate_uncertainty, generalized_hartley, hartley, pignistic_entropy, shannon_entropy

    if not isinstance(m, MassFunction):
        raise MassError(f"expected an ebf.MassFunction, got {type(m).__name__}")
    base = check_real(base, "base", low=0, low_open=True)
    if base == 1:
        raise EBFError("the base of a logarithm cannot be 1; use 2 (bits) or math.e (nats)")
    h: float | None = None
    if m.is_bayesian:
        h = shannon_entropy([m[1 << i] for i in range(m.frame.n)], base)
    return {
        "H": h,
        "GH": generalized_hartley(m, base),
        "H(BetP)": pignistic_entropy(m, base),
        "AU": aggregate_uncertainty(m, base),
        "HL(Θ)": hartley(m.frame.n, base),
    }


def figure_png(fig: Figure, dpi: int = 90) -> bytes:
    """The figure as PNG bytes (for an ``ipywidgets.Image`` or an inline ``<img>``).

    Parameters
    ----------
    fig : matplotlib Figure
        The figure to render (cropped to its content).
    dpi : int
        Resolution, 1 to 600.

    Returns
    -------
    bytes
        A PNG file.

    Raises
    ------
    EBFError
        ``fig`` is not a Figure, or a bad ``dpi``.
    """
    if not isinstance(fig, Figure):
        raise EBFError(f"fig must be a matplotlib Figure, got {type(fig).__name__}")
    dpi = check_count(dpi, "dpi", 1)
    if dpi > 600:
        raise EBFError(f"dpi must be at most 600, got {dpi}")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    return buf.getvalue()


# -- interactive explorer --------------------------------------------------------------------------

def _explorer_figure(m: MassFunction) -> Figure:
    """Two panels without pyplot (no inline duplicates): m over the subsets, and [bel, pl] with BetP."""
    fig = Figure(figsize=(8.0, 2.8))
    FigureCanvasAgg(fig)
    ax1, ax2 = fig.subplots(1, 2)
    plot_masses(m, ax1, include_empty=False, title="mass function m")
    ax1.set_ylim(0, 1.02)
    plot_belief_intervals(m, ax2, title="[bel(A), pl(A)] and BetP(A)")
    fig.tight_layout()
    return fig


def _summary_html(m: MassFunction) -> str:
    from ..decision import pignistic

    frame = m.frame
    masks = subsets_by_size(frame, include_empty=False)
    rows = [(subset_label(frame, x), m[x], m.bel(x), m.pl(x), m.q(x)) for x in masks]
    table = html_table(["A", "m(A)", "bel(A)", "pl(A)", "q(A)"], rows, digits=3).data
    bet = pignistic(m)
    bet_table = html_table(["x"] + [str(x) for x in frame.labels], [["BetP(x)"] + [bet[x] for x in frame.labels]], digits=3).data
    meas = uncertainty_summary(m)
    meas_table = html_table(list(meas), [list(meas.values())], caption="uncertainty in bits", digits=3).data
    style = "<style>.ebf-table td,.ebf-table th{padding:1px 8px;text-align:right}</style>"
    return style + f'<div style="display:flex;gap:24px;align-items:flex-start">{table}<div>{bet_table}<br>{meas_table}</div></div>'


def _import_widgets():
    try:
        import ipywidgets
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("the explorer needs ipywidgets: pip install ipywidgets") from exc
    return ipywidgets


def _explorer_class():
    widgets = _import_widgets()

    class _MassExplorer(widgets.VBox):
        """A VBox of sliders (one per non-empty subset) above a table and a figure."""

        def __init__(self, frame: Frame, weights: Mapping | None, step: float):
            self.frame = frame
            self.subsets = subsets_by_size(frame, include_empty=False)
            init = {frame.full: 1.0}
            if weights is not None:
                if not isinstance(weights, Mapping):
                    raise MassError(f"explorer weights must be a mapping subset -> weight, got {type(weights).__name__}")
                init = {frame.mask(k): check_real(v, "an explorer weight") for k, v in weights.items()}
                if any(v < 0 for v in init.values()):
                    raise MassError("explorer weights must be >= 0")
            top = max(1.0, max(init.values(), default=1.0))
            self.sliders = {
                x: widgets.FloatSlider(value=init.get(x, 0.0), min=0.0, max=top, step=step, description=subset_label(frame, x),
                                       continuous_update=False, readout_format=".2f",
                                       layout=widgets.Layout(width="260px"))
                for x in self.subsets
            }
            self.message = widgets.HTML()
            self.table = widgets.HTML()
            self.image = widgets.Image(format="png")
            for s in self.sliders.values():
                s.observe(self._on_change, names="value")
            grid = widgets.GridBox(list(self.sliders.values()),
                                   layout=widgets.Layout(grid_template_columns="repeat(3, 270px)"))
            intro = widgets.HTML("<b>Unnormalized weights</b> of the non-empty subsets; m(A) = weight(A) / total.")
            super().__init__([intro, grid, self.message, self.table, self.image])
            self.update()

        @property
        def weights(self) -> dict[int, float]:
            """The slider values, mask -> weight."""
            return {x: s.value for x, s in self.sliders.items()}

        @property
        def mass_function(self) -> MassFunction | None:
            """The normalized mass function of the current weights (None if they are all 0)."""
            w = {x: v for x, v in self.weights.items() if v > 0}
            if not w:
                return None
            return MassFunction(self.frame, w, normalize=True)

        def _on_change(self, change) -> None:
            self.update()

        def update(self) -> None:
            """Recompute the table and the figure from the sliders."""
            m = self.mass_function
            if m is None:
                self.message.value = "<span style='color:#c44e52'>All weights are 0: move a slider up.</span>"
                self.table.value = ""
                return
            self.message.value = ""
            self.table.value = _summary_html(m)
            fig = _explorer_figure(m)
            self.image.value = figure_png(fig)

        def static_html(self) -> str:
            """The current state as plain HTML (table and figure), for the HTML book."""
            m = self.mass_function
            if m is None:
                return "<p>All weights are 0.</p>"
            png = base64.b64encode(self.image.value).decode("ascii")
            return (_summary_html(m) + f'<img src="data:image/png;base64,{png}"/>'
                    + "<p><i>(a static snapshot of the interactive explorer; run the notebook to move the sliders)</i></p>")

        def _repr_mimebundle_(self, **kwargs):
            bundle = super()._repr_mimebundle_(**kwargs)
            if bundle is not None:
                # JupyterLab renders the widget; the HTML book (no widget state) falls back to this
                bundle["text/html"] = self.static_html()
            return bundle

    return _MassExplorer


_EXPLORER = None


def mass_explorer(frame: Frame | str = "abc", weights: Mapping | None = None, step: float = 0.05) -> "MassExplorer":
    """An ipywidgets explorer of a mass function on a small frame (Sect. 2.1, 2.7, 2.8).

    One slider per non-empty subset sets its *unnormalized* weight; the mass function is the
    normalized weights (``MassFunction(frame, weights, normalize=True)``). Below the sliders a
    table shows m, bel, pl and q of every subset, BetP and the uncertainty measures
    (:func:`uncertainty_summary`), and a figure shows m and the intervals [bel, pl] with BetP.
    Sliders use ``continuous_update=False`` (one update per release).

    Parameters
    ----------
    frame : Frame, default "abc"
        At most 4 elements (15 sliders).
    weights : mapping subset -> weight, optional
        Initial weights (default: all on Θ, the vacuous mass function).
    step : float
        Slider resolution.

    Returns
    -------
    MassExplorer
        An ``ipywidgets.VBox`` with ``.sliders`` (mask -> slider), ``.table`` (HTML),
        ``.image`` (PNG), ``.mass_function`` and ``.update()``.

    Raises
    ------
    FrameTooLargeError
        More than 4 elements.
    MassError
        Negative or non-numeric weights.
    EBFError
        A ``step`` that is not a finite number in (0, 1].
    FrameError, SubsetError
        A frame or a weight's subset that cannot be read.
    """
    global _EXPLORER
    step = check_real(step, "step", low=0, high=1, low_open=True)
    frame = as_frame(frame)
    if frame.n > 4:
        raise FrameTooLargeError(f"the explorer has one slider per non-empty subset; {2 ** frame.n - 1} is too many (at most 4 elements)")
    if _EXPLORER is None:
        _EXPLORER = _explorer_class()
    return _EXPLORER(frame, weights, step)


def __getattr__(name: str):
    # ``ebf.plotting.MassExplorer`` is created on first use so that importing this module
    # does not need ipywidgets
    global _EXPLORER
    if name == "MassExplorer":
        if _EXPLORER is None:
            _EXPLORER = _explorer_class()
        return _EXPLORER
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
