"""Plot helpers for Chapter 4 (evidential grid maps, Fig. 4.9 and 4.12). Needs matplotlib."""

from __future__ import annotations

from ..slam.gridmap import EMPTY, FREE, OCC, THETA, GridSpec, map_to_rgb, pignistic_occupancy

__all__ = ["plot_map_components", "plot_rgb_map", "plot_occupancy"]

_TITLES = {OCC: "m({o})", FREE: "m({¬o})", THETA: "m(Θ)", EMPTY: "m(∅)"}


def plot_map_components(axes, m, grid: GridSpec, path=None, label: str = ""):
    """Fig. 4.9: four images (m on {o}, {¬o}, Θ, ∅; darker = more mass), the path on the first."""
    for ax, comp in zip(axes, (OCC, FREE, THETA, EMPTY)):
        ax.imshow(m[..., comp], origin="lower", extent=grid.extent, cmap="gray_r", vmin=0, vmax=1,
                  interpolation="nearest")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"{label} {_TITLES[comp]}".strip(), fontsize=8)
    if path is not None:
        axes[0].plot(path[:, 0], path[:, 1], "r-", lw=0.6)


def plot_rgb_map(ax, m, grid: GridSpec, title: str = "", path=None):
    """Fig. 4.12 (a)–(c): red = m({o}), green = m({¬o}), blue = m(Θ), black = m(∅)."""
    ax.imshow(map_to_rgb(m), origin="lower", extent=grid.extent, interpolation="nearest")
    if path is not None:
        ax.plot(path[:, 0], path[:, 1], "w-", lw=0.5)
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])


def plot_occupancy(ax, m, grid: GridSpec, title: str = ""):
    """Fig. 4.12 (d): pignistic occupancy, darker = more likely occupied."""
    ax.imshow(pignistic_occupancy(m), origin="lower", extent=grid.extent, cmap="gray_r", vmin=0, vmax=1,
              interpolation="nearest")
    ax.set_title(title, fontsize=9)
    ax.set_xticks([])
    ax.set_yticks([])
