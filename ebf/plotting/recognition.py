"""Plot helpers for Chapter 5 (active evidential recognition); they draw, they do not compute.

* :func:`plot_construction_example` — Fig. 5.5: P*, the sample, and the constructions on the 7
  non-empty subsets of {a, b, c} (through :func:`ebf.plotting.plot_masses`).
* :func:`plot_curves` — accuracy / entropy curves with a chance line (Fig. 5.6, 5.11, 5.13).
* :func:`gain_map` / :func:`plot_recognition_step` — Fig. 5.10a–f: the image with the expected
  information gain of every action spread by a Gaussian at its prototype position, the fixation
  path and the current patch; :func:`plot_pignistic_history` — Fig. 5.10g.
* :func:`plot_histograms` — Fig. 5.9: a class's action × feature histogram as an image.
* :func:`recognition_stepper` — an ipywidgets slider that steps through a recognition run.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

__all__ = ["plot_construction_example", "plot_curves", "gain_map", "plot_recognition_step",
           "plot_pignistic_history", "plot_histograms", "recognition_stepper"]


def _plt():
    import matplotlib.pyplot as plt
    return plt


def plot_construction_example(true_p, counts, constructions: Mapping, frame, *, ncols: int = 3):
    """Fig. 5.5: panels (a) P*, (b) the counts, then one bar chart per construction on the non-empty subsets."""
    from .belief import plot_masses, subsets_by_size
    from ..mass import MassFunction

    plt = _plt()
    panels = 2 + len(constructions)
    nrows = -(-panels // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 2.8 * nrows), squeeze=False)
    axes = axes.ravel()
    subsets = [m for m in subsets_by_size(frame, include_empty=False)]
    plot_masses({"P*": MassFunction.bayesian(frame, list(true_p))}, axes[0], subsets=subsets, title="(a) P*")
    axes[1].bar([str(x) for x in frame], counts, color="0.4")
    axes[1].set_title(f"(b) sample n = {tuple(int(c) for c in counts)}")
    letters = "cdefghijklmnop"
    for i, (name, m) in enumerate(constructions.items()):
        ax = axes[2 + i]
        plot_masses({name: m}, ax, subsets=subsets, title=f"({letters[i]}) {name}")
        ax.set_ylim(0, 1)
        ax.get_legend().remove() if ax.get_legend() else None
    for ax in axes[panels:]:
        ax.axis("off")
    fig.tight_layout()
    return fig


def plot_curves(x, curves: Mapping[str, Sequence[float]], ax=None, *, chance: float | None = None, logx: bool = False,
                errors: Mapping[str, Sequence[float]] | None = None, xlabel: str = "", ylabel: str = "", title: str = "",
                styles: Mapping[str, str] | None = None):
    """Lines y(x) per label (optionally ± error bands), a dashed chance level, optional log x axis."""
    plt = _plt()
    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 4))
    for label, y in curves.items():
        style = (styles or {}).get(label, "-")
        line, = ax.plot(x, y, style, label=label, lw=1.6)
        if errors and label in errors:
            e = np.asarray(errors[label])
            ax.fill_between(x, np.asarray(y) - e, np.asarray(y) + e, color=line.get_color(), alpha=0.2, lw=0)
    if chance is not None:
        ax.axhline(chance, ls="--", color="k", lw=1, label="chance")
    if logx:
        ax.set_xscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return ax


def gain_map(shape, positions, gains, sigma: float = 8.0) -> np.ndarray:
    """The gains of the actions interpolated over the image: Σ_u g(u) N(· ; position_u, σ²) / Σ_u N(·) (Fig. 5.10)."""
    H, W = shape
    Y, X = np.mgrid[0:H, 0:W]
    pos = np.asarray(positions, dtype=float)
    w = np.exp(-((Y[..., None] - pos[:, 0]) ** 2 + (X[..., None] - pos[:, 1]) ** 2) / (2 * sigma ** 2))
    return (w * np.asarray(gains)).sum(-1) / (w.sum(-1) + 1e-12)


def plot_recognition_step(image, positions, run, step: int, ax=None, *, patch: int = 32, vmax: float | None = None,
                          title: str | None = None):
    """Fig. 5.10a–f: the image, the gain map before action ``step`` (0-based), the path so far and the patch."""
    from matplotlib.patches import Rectangle

    plt = _plt()
    if ax is None:
        _, ax = plt.subplots(figsize=(3.5, 3.5))
    ax.imshow(image, cmap="gray", vmin=0, vmax=255 if np.asarray(image).max() > 1 else 1)
    if step < len(run.gains):
        g = gain_map(np.asarray(image).shape, positions, run.gains[step])
        ax.imshow(g, cmap="jet", alpha=0.45, vmin=0, vmax=vmax if vmax is not None else max(run.gains[step].max(), 1e-9))
    pos = np.asarray(positions)
    path = pos[run.actions[: step + 1]]
    ax.plot(pos[:, 1], pos[:, 0], ".", color="w", ms=3)
    if len(path):
        ax.plot(path[:, 1], path[:, 0], "-", color="w", lw=1.5)
        r, c = path[-1]
        ax.add_patch(Rectangle((c - patch / 2, r - patch / 2), patch, patch, fill=False, ec="w", lw=2))
    ax.set_title(title if title is not None else f"t = {step + 1}")
    ax.axis("off")
    return ax


def plot_pignistic_history(pignistic, class_names, true_class: int | None = None, ax=None):
    """Fig. 5.10g: BetP of every class over the actions; the true class drawn thick."""
    plt = _plt()
    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 3.5))
    P = np.asarray(pignistic)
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


def plot_histograms(counts, class_names, classes: Sequence[int], titles: Sequence[str] | None = None, axes=None):
    """Fig. 5.9: counts[x] as images (actions vertically, sensory prototypes horizontally)."""
    plt = _plt()
    if axes is None:
        _, axes = plt.subplots(1, len(classes), figsize=(3.6 * len(classes), 2.4))
    for i, (ax, x) in enumerate(zip(np.atleast_1d(axes), classes)):
        ax.imshow(np.asarray(counts)[x], aspect="auto", cmap="viridis", interpolation="nearest")
        ax.set_title(titles[i] if titles else str(class_names[x]), fontsize=9)
        ax.set_xlabel("feature z")
        ax.set_ylabel("action u")
    return axes


def recognition_stepper(image, positions, run, class_names, true_class: int | None = None, *, patch: int = 32):
    """An ipywidgets control (slider, ``continuous_update=False``) stepping through a recognition run."""
    import ipywidgets as widgets
    from IPython.display import display

    plt = _plt()
    out = widgets.Output()
    slider = widgets.IntSlider(value=0, min=0, max=max(len(run.actions) - 1, 0), description="action",
                               continuous_update=False)

    def draw(change=None):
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
