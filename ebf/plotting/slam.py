"""Plot helpers for Chapter 4 (evidential grid maps, Fig. 4.9 and 4.12). Needs matplotlib.

Every number drawn comes from :mod:`ebf.slam.gridmap` (the cells' masses, :func:`map_to_rgb`,
:func:`pignistic_occupancy`); the helpers check the map (valid cells of the grid's shape), the
path (finite points) and the axes before drawing.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from numpy.typing import ArrayLike

from ..errors import EBFError, ShapeError
from ..slam.gridmap import EMPTY, FREE, OCC, THETA, GridSpec, check_cells, map_to_rgb, pignistic_occupancy
from ..validation import as_finite_array

__all__ = ["plot_map_components", "plot_rgb_map", "plot_occupancy"]

_TITLES = {OCC: "m({o})", FREE: "m({¬o})", THETA: "m(Θ)", EMPTY: "m(∅)"}


def _checked_map(m: Any, grid: Any) -> np.ndarray:
    if not isinstance(grid, GridSpec):
        raise EBFError(f"grid must be an ebf.slam.GridSpec, got {type(grid).__name__}")
    cells = check_cells(m, "the map")
    if cells.shape != tuple(grid.shape) + (4,):
        raise ShapeError(f"a map of this grid has shape {tuple(grid.shape) + (4,)}, got {cells.shape}")
    return cells


def _checked_path(path: Any) -> np.ndarray | None:
    if path is None:
        return None
    p = as_finite_array(path, "path")
    if p.ndim != 2 or p.shape[1] < 2:
        raise ShapeError(f"a path is an array (T, 2) or (T, 3) of positions/poses, got shape {p.shape}")
    return p


def _checked_axes(ax: Any, name: str = "ax") -> Axes:
    if not isinstance(ax, Axes):
        raise EBFError(f"{name} must be a matplotlib Axes, got {type(ax).__name__}")
    return ax


def _plain(ax: Axes, title: str) -> None:
    ax.set_title(str(title), fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])


def plot_map_components(axes: Sequence[Axes], m: ArrayLike, grid: GridSpec, path: ArrayLike | None = None,
                        label: str = "") -> list[Axes]:
    """Fig. 4.9: four images of a map (m on {o}, {¬o}, Θ, ∅; darker = more mass), the path on the first.

    Parameters
    ----------
    axes : sequence of four matplotlib Axes
        One panel per mass.
    m : array_like (H, W, 4)
        The map, valid cells (:func:`ebf.slam.check_cells`) of ``grid.shape``.
    grid : GridSpec
        Places the images (``extent``).
    path : array_like (T, 2) or (T, 3), optional
        Positions (x, y, ...) drawn as a red line on the first panel.
    label : str
        Prefix of the panel titles.

    Returns
    -------
    list of Axes
        The four panels.

    Raises
    ------
    ShapeError, MassError
        An invalid map, a map of another shape than the grid, a path that is not finite (T, ≥2),
        or not four Axes.
    EBFError
        An ``axes`` entry that is not an Axes, or a ``grid`` that is not a GridSpec.
    """
    cells = _checked_map(m, grid)
    p = _checked_path(path)
    panels = list(axes) if not isinstance(axes, Axes) else [axes]
    if len(panels) != 4:
        raise ShapeError(f"plot_map_components draws four panels (m on {{o}}, {{¬o}}, Θ, ∅); got {len(panels)} axes")
    for i, ax in enumerate(panels):
        _checked_axes(ax, f"axes[{i}]")
    for ax, comp in zip(panels, (OCC, FREE, THETA, EMPTY)):
        ax.imshow(cells[..., comp], origin="lower", extent=grid.extent, cmap="gray_r", vmin=0, vmax=1,
                  interpolation="nearest")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"{label} {_TITLES[comp]}".strip(), fontsize=8)
    if p is not None:
        panels[0].plot(p[:, 0], p[:, 1], "r-", lw=0.6)
    return panels


def plot_rgb_map(ax: Axes, m: ArrayLike, grid: GridSpec, title: str = "", path: ArrayLike | None = None) -> Axes:
    """Fig. 4.12 (a)–(c): red = m({o}), green = m({¬o}), blue = m(Θ), black = m(∅).

    Parameters
    ----------
    ax : matplotlib Axes
        Where to draw.
    m : array_like (H, W, 4)
        The map, valid cells of ``grid.shape``.
    grid : GridSpec
        Places the image.
    title : str
        Panel title.
    path : array_like (T, 2) or (T, 3), optional
        Positions drawn as a white line.

    Returns
    -------
    Axes
        ``ax``.

    Raises
    ------
    ShapeError, MassError
        An invalid map or path.
    EBFError
        ``ax`` is not an Axes, or ``grid`` not a GridSpec.
    """
    ax = _checked_axes(ax)
    cells = _checked_map(m, grid)
    p = _checked_path(path)
    ax.imshow(map_to_rgb(cells), origin="lower", extent=grid.extent, interpolation="nearest")
    if p is not None:
        ax.plot(p[:, 0], p[:, 1], "w-", lw=0.5)
    _plain(ax, title)
    return ax


def plot_occupancy(ax: Axes, m: ArrayLike, grid: GridSpec, title: str = "") -> Axes:
    """Fig. 4.12 (d): the pignistic occupancy BetP(o) of each cell (Eq. 2.83), darker = more likely occupied.

    Parameters
    ----------
    ax : matplotlib Axes
        Where to draw.
    m : array_like (H, W, 4)
        The map, valid cells of ``grid.shape``.
    grid : GridSpec
        Places the image.
    title : str
        Panel title.

    Returns
    -------
    Axes
        ``ax``.

    Raises
    ------
    ShapeError, MassError
        An invalid map.
    EBFError
        ``ax`` is not an Axes, or ``grid`` not a GridSpec.
    """
    ax = _checked_axes(ax)
    cells = _checked_map(m, grid)
    ax.imshow(pignistic_occupancy(cells), origin="lower", extent=grid.extent, cmap="gray_r", vmin=0, vmax=1,
              interpolation="nearest")
    _plain(ax, title)
    return ax
