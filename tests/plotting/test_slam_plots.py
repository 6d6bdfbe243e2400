"""The Chapter 4 map plots (ebf.plotting.slam): they draw the masses they are given, and refuse bad maps."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import ebf  # noqa: E402
from ebf import plotting, slam  # noqa: E402

GRID = slam.GridSpec((3, 4), 0.5)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _map():
    rng = np.random.default_rng(0)
    return rng.dirichlet([1, 1, 1, 1], size=(3, 4))


def test_panels_show_the_masses():
    m = _map()
    fig, axs = plt.subplots(1, 4)
    panels = plotting.plot_map_components(axs, m, GRID, path=[[0.1, 0.2], [1.0, 1.2]], label="run")
    for ax, comp in zip(panels, (slam.OCC, slam.FREE, slam.THETA, slam.EMPTY)):
        np.testing.assert_array_equal(ax.images[0].get_array(), m[..., comp])
    assert panels[0].get_title() == "run m({o})" and len(panels[0].lines) == 1
    ax = plotting.plot_rgb_map(axs[0], m, GRID, "rgb")
    np.testing.assert_array_equal(ax.images[-1].get_array(), slam.map_to_rgb(m))
    ax = plotting.plot_occupancy(axs[1], m, GRID, "occ")
    np.testing.assert_allclose(ax.images[-1].get_array(), slam.pignistic_occupancy(m))


def test_bad_maps_paths_and_axes_are_refused():
    m = _map()
    fig, ax = plt.subplots()
    bad = m.copy()
    bad[0, 0] = [0, np.nan, 0, 1]
    with pytest.raises(ebf.MassError):
        plotting.plot_rgb_map(ax, bad, GRID)          # used to draw NaN as black
    with pytest.raises(ebf.MassError):
        plotting.plot_occupancy(ax, m * 2, GRID)      # cells summing to 2
    with pytest.raises(ebf.ShapeError, match="shape"):
        plotting.plot_occupancy(ax, m[:2], GRID)      # a map of another grid
    with pytest.raises(ebf.ShapeError):
        plotting.plot_rgb_map(ax, m, GRID, path=[[np.nan, 0.0]])
    with pytest.raises(ebf.EBFError, match="four panels"):
        plotting.plot_map_components([ax], m, GRID)
    with pytest.raises(ebf.EBFError, match="Axes"):
        plotting.plot_rgb_map(None, m, GRID)
