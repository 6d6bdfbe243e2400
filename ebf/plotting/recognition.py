"""Plot helpers for Chapter 5 (active evidential recognition); they draw, they do not compute.

* :func:`plot_construction_example` — Fig. 5.5: P*, the sample, and the constructions on the 7
  non-empty subsets of {a, b, c} (through :func:`ebf.plotting.plot_masses`).
* :func:`plot_curves` — accuracy / entropy curves with optional error bands and a chance line
  (Fig. 5.6, 5.11, 5.13); the legend can go beside the axes so that it covers no curve.
* :func:`plot_feature_patches` — Fig. 5.8: image patches of selected sensory prototypes (feature clusters).
* :func:`gain_map` / :func:`plot_recognition_step` — Fig. 5.10a–f: the image with the expected
  information gain of every action spread by a Gaussian at its prototype position, the fixation
  path and the current patch; :func:`plot_pignistic_history` — Fig. 5.10g.
* :func:`plot_histograms` — Fig. 5.9: a class's action × feature histogram as an image.
* :func:`recognition_stepper` — an ipywidgets slider that steps through a recognition run.

Every function validates its input and raises an :class:`ebf.EBFError` subclass on bad input.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..errors import EBFError, ShapeError, SubsetError
from ..validation import as_finite_array, check_count, check_index, check_real, check_rng

__all__ = ["plot_construction_example", "plot_curves", "plot_feature_patches", "gain_map", "plot_recognition_step",
           "plot_pignistic_history", "plot_histograms", "recognition_stepper"]


def _plt() -> Any:
    import matplotlib.pyplot as plt
    return plt


def _image(image: Any, name: str = "image") -> np.ndarray:
    im = as_finite_array(image, name, ndim=2)
    if 0 in im.shape:
        raise ShapeError(f"{name} must not be empty, got shape {im.shape}")
    return im


def _positions(positions: Any, name: str = "positions") -> np.ndarray:
    pos = as_finite_array(positions, name, ndim=2)
    if pos.shape[1] != 2:
        raise ShapeError(f"{name} must have shape (A, 2) of (row, col), got {pos.shape}")
    return pos


def plot_construction_example(true_p: Sequence[float], counts: Sequence[int], constructions: Mapping[str, Any],
                              frame: Any, *, ncols: int = 3) -> Any:
    """Fig. 5.5: panels (a) P*, (b) the counts, then one bar chart per construction on the non-empty subsets.

    Parameters
    ----------
    true_p : sequence of float
        The true distribution P* on the frame (frame order).
    counts : sequence of int
        The observed counts, one per element.
    constructions : mapping str -> MassFunction
        The mass functions to draw (e.g. ML, IDM, BelMax), all on ``frame``.
    frame : Frame or str
        The frame.
    ncols : int
        Panels per row.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ShapeError, MassError, FrameMismatchError
        Counts or P* of the wrong length, masses on another frame.
    """
    from ..errors import FrameMismatchError
    from ..mass import MassFunction, as_frame
    from .belief import plot_masses, subsets_by_size

    frame = as_frame(frame)
    ncols = check_count(ncols, "ncols", 1)
    c = as_finite_array(counts, "counts", shape=(frame.n,))
    P = MassFunction.bayesian(frame, list(as_finite_array(true_p, "true_p", shape=(frame.n,))))
    if not isinstance(constructions, Mapping):
        raise ShapeError("constructions must be a mapping name -> MassFunction")
    for name, m in constructions.items():
        if not isinstance(m, MassFunction) or m.frame != frame:
            raise FrameMismatchError(f"construction {name!r} must be a MassFunction on {frame}")
    plt = _plt()
    panels = 2 + len(constructions)
    nrows = -(-panels // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 2.8 * nrows), squeeze=False)
    axes = axes.ravel()
    subsets = [m for m in subsets_by_size(frame, include_empty=False)]
    plot_masses({"P*": P}, axes[0], subsets=subsets, title="(a) P*")
    axes[1].bar([str(x) for x in frame], c, color="0.4")
    axes[1].set_title(f"(b) sample n = {tuple(int(v) for v in c)}")
    letters = "cdefghijklmnopqrstuvwxyz"
    for i, (name, m) in enumerate(constructions.items()):
        ax = axes[2 + i]
        plot_masses({name: m}, ax, subsets=subsets, title=f"({letters[i % len(letters)]}) {name}")
        ax.set_ylim(0, 1)
        if ax.get_legend():
            ax.get_legend().remove()
    for ax in axes[panels:]:
        ax.axis("off")
    fig.tight_layout()
    return fig


def plot_curves(x: Sequence[float] | np.ndarray, curves: Mapping[str, Sequence[float]], ax: Any = None, *,
                chance: float | None = None, logx: bool = False, errors: Mapping[str, Sequence[float]] | None = None,
                xlabel: str = "", ylabel: str = "", title: str = "", styles: Mapping[str, str] | None = None,
                legend: str = "best") -> Any:
    """Lines y(x) per label, optionally ± error bands, a dashed chance level and a log x axis.

    Parameters
    ----------
    x : array (n,)
        The abscissae.
    curves : mapping label -> array (n,)
        One line per label.
    ax : matplotlib Axes, optional
        Where to draw (default a new figure).
    chance : float, optional
        Draw a dashed horizontal line at this level.
    logx : bool
        Logarithmic x axis (x must then be > 0).
    errors : mapping label -> array (n,), optional
        Half-widths of a shaded band around the curve of that label (e.g. one standard error).
    xlabel, ylabel, title : str
        Labels.
    styles : mapping label -> str, optional
        Matplotlib line styles ("--", ":", ...).
    legend : {"best", "outside", "none"}
        Where the legend goes; "outside" puts it to the right of the axes, where it covers no curve.

    Returns
    -------
    matplotlib Axes

    Raises
    ------
    ShapeError
        A curve or error band of another length than ``x``, non-finite values.
    OptionError
        An unknown ``legend``.
    EBFError
        ``logx`` with x ≤ 0.
    """
    from ..validation import check_option

    xs = as_finite_array(x, "x", ndim=1)
    check_option(legend, ("best", "outside", "none"), "legend")
    if not isinstance(curves, Mapping) or not curves:
        raise ShapeError("curves must be a non-empty mapping label -> values")
    ys = {str(k): as_finite_array(v, f"curve {k!r}", shape=xs.shape) for k, v in curves.items()}
    es = {str(k): as_finite_array(v, f"error band {k!r}", shape=xs.shape) for k, v in (errors or {}).items()}
    if logx and (xs <= 0).any():
        raise EBFError("a logarithmic x axis needs x > 0")
    if chance is not None:
        chance = check_real(chance, "chance")
    plt = _plt()
    if ax is None:
        _, ax = plt.subplots(figsize=(8.0 if legend == "outside" else 6.5, 4))
    for label, y in ys.items():
        style = (styles or {}).get(label, "-")
        line, = ax.plot(xs, y, style, label=label, lw=1.6)
        if label in es:
            ax.fill_between(xs, y - es[label], y + es[label], color=line.get_color(), alpha=0.2, lw=0)
    if chance is not None:
        ax.axhline(chance, ls="--", color="k", lw=1, label="chance")
    if logx:
        ax.set_xscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if legend == "outside":
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    elif legend == "best":
        ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return ax


def plot_feature_patches(images: np.ndarray, grid_positions: np.ndarray, grid_features: np.ndarray,
                         features: Sequence[int], rng: np.random.Generator, *, per_feature: int = 8, patch: int = 32,
                         axes: Any = None) -> Any:
    """Fig. 5.8: for each selected sensory prototype (feature cluster), random image patches that fall into it.

    Parameters
    ----------
    images : array (N, H, W)
        The images.
    grid_positions : int array (P, 2)
        Patch centres (row, col).
    grid_features : int array (N, P)
        The feature prototype of every image at every position.
    features : sequence of int
        The prototypes to show, one row each.
    rng : numpy.random.Generator
        Chooses the patches among all of the prototype's occurrences.
    per_feature : int
        Patches per row.
    patch : int
        Patch side in pixels.
    axes : array of Axes (len(features), per_feature), optional
        Where to draw (default a new figure).

    Returns
    -------
    numpy.ndarray of Axes
        The grid of axes; a row whose prototype never occurs is left blank and says so.

    Raises
    ------
    ShapeError, SubsetError
        Inconsistent shapes, patches outside the images, unknown features.
    """
    check_rng(rng)
    im = np.asarray(images)
    if im.ndim != 3 or 0 in im.shape or im.dtype == bool or im.dtype.kind not in "iuf":
        raise ShapeError(f"images must be a numeric array (N, H, W), got {im.dtype} {im.shape}")
    N, H, W = im.shape
    pos = np.asarray(grid_positions)
    gf = np.asarray(grid_features)
    if pos.dtype.kind not in "iu" or pos.ndim != 2 or pos.shape[1] != 2:
        raise ShapeError(f"grid_positions must be integers of shape (P, 2), got {pos.dtype} {pos.shape}")
    if gf.dtype.kind not in "iu" or gf.shape != (N, pos.shape[0]):
        raise ShapeError(f"grid_features must be integers of shape ({N}, {pos.shape[0]}), got {gf.dtype} {gf.shape}")
    per_feature = check_count(per_feature, "per_feature", 1)
    patch = check_count(patch, "patch", 2)
    half = patch // 2
    if pos.size and ((pos - half).min() < 0 or (pos[:, 0] + half).max() > H or (pos[:, 1] + half).max() > W):
        raise SubsetError(f"patches of side {patch} around grid_positions must lie inside the {H} × {W} images")
    feats = np.asarray(features)
    if feats.ndim != 1 or feats.size == 0 or feats.dtype == bool or feats.dtype.kind not in "iu" or (feats < 0).any():
        raise ShapeError("features must be a non-empty 1-d sequence of feature indices (integers >= 0)")
    plt = _plt()
    if axes is None:
        _, axes = plt.subplots(feats.size, per_feature, figsize=(1.1 * per_feature, 1.15 * feats.size), squeeze=False)
    axes = np.asarray(axes).reshape(feats.size, per_feature)
    vmax = 255 if im.max() > 1 else 1
    for r, z in enumerate(feats):
        img_i, pos_i = np.nonzero(gf == z)
        pick = rng.choice(img_i.size, size=min(per_feature, img_i.size), replace=False) if img_i.size else []
        for c in range(per_feature):
            ax = axes[r, c]
            ax.set_xticks([])
            ax.set_yticks([])
            if c < len(pick):
                i, p = img_i[pick[c]], pos_i[pick[c]]
                y, x = pos[p]
                ax.imshow(im[i, y - half:y + half, x - half:x + half], cmap="gray", vmin=0, vmax=vmax)
            else:
                ax.axis("off")
        axes[r, 0].set_ylabel(f"z = {int(z)}\n({img_i.size})", fontsize=7, rotation=0, ha="right", va="center")
        if img_i.size == 0:
            axes[r, 0].text(0, 0.5, f"z = {int(z)}: never observed", transform=axes[r, 0].transAxes, fontsize=7)
    return axes


def gain_map(shape: tuple[int, int], positions: np.ndarray, gains: Sequence[float] | np.ndarray,
             sigma: float = 8.0) -> np.ndarray:
    """The gains of the actions interpolated over the image: Σ_u g(u) N(· ; position_u, σ²) / Σ_u N(·) (Fig. 5.10).

    Parameters
    ----------
    shape : (int, int)
        (H, W) of the image.
    positions : array (A, 2)
        (row, col) of every action prototype.
    gains : array (A,)
        The expected information gain of every action.
    sigma : float
        Width of the Gaussian in pixels (> 0).

    Returns
    -------
    numpy.ndarray
        Shape (H, W); a weighted mean of the gains, so within [min gain, max gain].

    Raises
    ------
    ShapeError
        Mismatched shapes or non-finite values.
    """
    if not isinstance(shape, (tuple, list)) or len(shape) != 2:
        raise ShapeError(f"shape must be (H, W), got {shape!r}")
    H, W = check_count(shape[0], "H", 1), check_count(shape[1], "W", 1)
    pos = _positions(positions)
    g = as_finite_array(gains, "gains", shape=(pos.shape[0],))
    sigma = check_real(sigma, "sigma", low=0, low_open=True)
    if pos.shape[0] == 0:
        return np.zeros((H, W))
    if H * W * pos.shape[0] > 50_000_000:
        raise ShapeError(f"a {H} × {W} map of {pos.shape[0]} actions is too large to draw")
    Y, X = np.mgrid[0:H, 0:W]
    d2 = (Y[..., None] - pos[:, 0]) ** 2 + (X[..., None] - pos[:, 1]) ** 2
    logw = -d2 / (2 * sigma ** 2)
    w = np.exp(logw - logw.max(axis=-1, keepdims=True))  # the nearest action has weight 1: never 0/0
    return (w * g).sum(-1) / w.sum(-1)


def _run(run: Any) -> Any:
    from ..recognition.active import RecognitionRun

    if not isinstance(run, RecognitionRun):
        raise EBFError(f"run must be a RecognitionRun (from ebf.recognition.recognize), got {type(run).__name__}")
    return run


def plot_recognition_step(image: np.ndarray, positions: np.ndarray, run: Any, step: int, ax: Any = None, *,
                          patch: int = 32, vmax: float | None = None, title: str | None = None) -> Any:
    """Fig. 5.10a–f: the image, the gain map before action ``step`` (0-based), the path so far and the patch.

    Parameters
    ----------
    image : array (H, W)
        The image (grey levels in [0, 1] or [0, 255]).
    positions : array (A, 2)
        (row, col) of every action prototype.
    run : RecognitionRun
        From :func:`ebf.recognition.recognize`.
    step : int
        0-based step, at most the number of actions performed.
    ax : matplotlib Axes, optional
        Where to draw.
    patch : int
        Patch side in pixels.
    vmax : float, optional
        Upper end of the gain colour scale (default the step's largest gain).
    title : str, optional
        Panel title (default "t = step + 1").

    Returns
    -------
    matplotlib Axes

    Raises
    ------
    ShapeError, SubsetError, EBFError
        Malformed image/positions, a step out of range, actions beyond the positions.
    """
    from matplotlib.patches import Rectangle

    im = _image(image)
    pos = _positions(positions)
    run = _run(run)
    step = int(check_index(step, max(len(run.actions), 1), "step"))
    check_index(run.actions, pos.shape[0], "the run's actions")
    patch = check_count(patch, "patch", 1)
    plt = _plt()
    if ax is None:
        _, ax = plt.subplots(figsize=(3.5, 3.5))
    ax.imshow(im, cmap="gray", vmin=0, vmax=255 if im.max() > 1 else 1)
    if step < len(run.gains):
        g = gain_map(im.shape, pos, run.gains[step])
        top = check_real(vmax, "vmax") if vmax is not None else max(float(np.max(run.gains[step])), 1e-9)
        ax.imshow(g, cmap="jet", alpha=0.45, vmin=0, vmax=top)
    path = pos[run.actions[: step + 1]]
    ax.plot(pos[:, 1], pos[:, 0], ".", color="w", ms=3)
    if len(path):
        ax.plot(path[:, 1], path[:, 0], "-", color="w", lw=1.5)
        r, c = path[-1]
        ax.add_patch(Rectangle((c - patch / 2, r - patch / 2), patch, patch, fill=False, ec="w", lw=2))
    ax.set_title(title if title is not None else f"t = {step + 1}")
    ax.axis("off")
    return ax


def plot_pignistic_history(pignistic: np.ndarray, class_names: Sequence[str], true_class: int | None = None,
                           ax: Any = None) -> Any:
    """Fig. 5.10g: BetP of every class over the actions; the true class drawn thick.

    Parameters
    ----------
    pignistic : array (T + 1, |Θ|)
        BetP before the first and after every action (``RecognitionRun.pignistic``).
    class_names : sequence of str
        One name per class.
    true_class : int, optional
        Index of the true class (drawn thick).
    ax : matplotlib Axes, optional
        Where to draw.

    Returns
    -------
    matplotlib Axes

    Raises
    ------
    ShapeError, SubsetError
        Wrong shapes, non-finite values, ``true_class`` out of range.
    """
    P = as_finite_array(pignistic, "pignistic", ndim=2)
    if P.shape[1] == 0 or len(class_names) != P.shape[1]:
        raise ShapeError(f"need one class name per column of pignistic ({P.shape[1]}), got {len(class_names)}")
    if true_class is not None:
        true_class = int(check_index(true_class, P.shape[1], "true_class"))
    plt = _plt()
    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 3.5))
    t = np.arange(P.shape[0])
    for c in range(P.shape[1]):
        thick = c == true_class
        ax.plot(t, P[:, c], lw=2.8 if thick else 1.0, label=str(class_names[c]) + (" (true)" if thick else ""))
    ax.set_xlabel("actions performed")
    ax.set_ylabel("BetP")
    ax.set_ylim(0, 1)
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    return ax


def plot_histograms(counts: np.ndarray, class_names: Sequence[str], classes: Sequence[int],
                    titles: Sequence[str] | None = None, axes: Any = None) -> Any:
    """Fig. 5.9: counts[x] as images (actions vertically, sensory prototypes horizontally).

    Parameters
    ----------
    counts : array (|Θ|, |Θ_u|, |Θ_z|)
        The histograms (:func:`ebf.recognition.sensorimotor_histograms`).
    class_names : sequence of str
        One name per class.
    classes : sequence of int
        The classes to show.
    titles : sequence of str, optional
        One title per shown class.
    axes : sequence of Axes, optional
        Where to draw (default a new row of panels).

    Returns
    -------
    The axes.

    Raises
    ------
    ShapeError, SubsetError
        Wrong shapes, classes out of range.
    """
    c = as_finite_array(counts, "counts", ndim=3)
    if len(class_names) != c.shape[0]:
        raise ShapeError(f"need one class name per class ({c.shape[0]}), got {len(class_names)}")
    cls = check_index(np.atleast_1d(np.asarray(classes)), c.shape[0], "classes")
    if cls.ndim != 1 or cls.size == 0:
        raise ShapeError("classes must be a non-empty 1-d sequence of class indices")
    if titles is not None and len(titles) != cls.size:
        raise ShapeError(f"need one title per shown class ({cls.size}), got {len(titles)}")
    plt = _plt()
    if axes is None:
        _, axes = plt.subplots(1, cls.size, figsize=(3.6 * cls.size, 2.4))
    for i, (ax, x) in enumerate(zip(np.atleast_1d(axes), cls)):
        ax.imshow(c[x], aspect="auto", cmap="viridis", interpolation="nearest")
        ax.set_title(titles[i] if titles else str(class_names[x]), fontsize=9)
        ax.set_xlabel("feature z")
        ax.set_ylabel("action u")
    return axes


def recognition_stepper(image: np.ndarray, positions: np.ndarray, run: Any, class_names: Sequence[str],
                        true_class: int | None = None, *, patch: int = 32) -> Any:
    """An ipywidgets control (slider, ``continuous_update=False``) stepping through a recognition run.

    Parameters
    ----------
    image : array (H, W)
        The image.
    positions : array (A, 2)
        (row, col) of every action prototype.
    run : RecognitionRun
        From :func:`ebf.recognition.recognize`.
    class_names : sequence of str
        One name per class.
    true_class : int, optional
        The true class (drawn thick).
    patch : int
        Patch side in pixels.

    Returns
    -------
    ipywidgets.VBox
        The slider and its output area (already displayed).

    Raises
    ------
    ShapeError, SubsetError, EBFError
        As :func:`plot_recognition_step` and :func:`plot_pignistic_history`.
    """
    import ipywidgets as widgets
    from IPython.display import display

    _image(image)
    _positions(positions)
    run = _run(run)
    if len(class_names) != np.asarray(run.pignistic).shape[1]:
        raise ShapeError(f"need one class name per class ({np.asarray(run.pignistic).shape[1]}), got {len(class_names)}")
    plt = _plt()
    out = widgets.Output()
    slider = widgets.IntSlider(value=0, min=0, max=max(len(run.actions) - 1, 0), description="action",
                               continuous_update=False)

    def draw(change: Any = None) -> None:
        k = slider.value
        with out:
            out.clear_output(wait=True)
            fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6), gridspec_kw={"width_ratios": [1, 1.6]})
            plot_recognition_step(image, positions, run, k, a, patch=patch)
            plot_pignistic_history(run.pignistic[: k + 2], class_names, true_class, b)
            b.set_xlim(0, len(run.pignistic) - 1)
            fig.tight_layout()
            plt.show()

    slider.observe(draw, names="value")
    draw()
    box = widgets.VBox([slider, out])
    display(box)
    return box
