"""Cone geometry (ebf.slam.cones, Sect. 4.4.2, Fig. 4.7): the fast kernels against sonar_cones and
the argument checks of issue 11 (NaN poses and mounts, bad grids, ranges and tables).

The direct-scan oracle of sonar_cones lives in tests/slam/test_sonar.py; these tests add the
kernels' agreement and the refusals."""

import numpy as np
import pytest

import ebf

GRID = ebf.slam.GridSpec((40, 50), 0.2, origin=(-1.0, -2.0))
MODEL = ebf.slam.SonarModel(z_max=3.0)
MOUNTS = ebf.slam.eight_sonar_mounts()


def test_kernels_give_the_cones_of_sonar_cones():
    rng = np.random.default_rng(5)
    poses = np.column_stack([rng.uniform(-1, 9, 6), rng.uniform(-2, 6, 6), rng.uniform(-4, 4, 6)])
    cones = ebf.slam.sonar_cones(poses, MOUNTS, GRID, MODEL)
    axis = (poses[:, 2:3] + MOUNTS[None, :]).ravel()
    geom = ebf.slam.cone_geometry(np.repeat(poses[:, 0], 8), np.repeat(poses[:, 1], 8), axis,
                                  np.full(48, MODEL.z_max), GRID, MODEL)
    cells, mu, bearing, valid = ebf.slam.cone_rows(geom, cones.cells.shape[-1])
    np.testing.assert_array_equal(cells.reshape(cones.cells.shape), cones.cells)
    np.testing.assert_array_equal(mu.reshape(cones.mu.shape), cones.mu)
    np.testing.assert_array_equal(valid.reshape(cones.valid.shape), cones.valid)
    widths = ebf.slam.candidate_widths(GRID.resolution, MODEL.z_max, MODEL.half_angle)
    assert np.all(np.diff(widths) >= 0) and widths[-1] >= geom.n_in.max()
    # one pose given as a (3,) vector is one row
    one = ebf.slam.sonar_cones(poses[0], MOUNTS, GRID, MODEL)
    np.testing.assert_array_equal(one.cells[0], cones.cells[0][:, :one.cells.shape[-1]])


@pytest.mark.parametrize("poses", [[[np.nan, 0.0, 0.0]], [[0.0, 0.0, np.inf]], np.zeros((2, 2)), [[1e300, 0.0, 0.0]]])
def test_bad_poses_are_refused(poses):
    with pytest.raises(ebf.ShapeError):
        ebf.slam.sonar_cones(poses, MOUNTS, GRID, MODEL)


@pytest.mark.parametrize("mounts", [[np.nan], [0.0, np.inf], [], "north"])
def test_bad_mounts_are_refused(mounts):
    with pytest.raises(ebf.ShapeError):
        ebf.slam.checked_mounts(mounts, MODEL)
    with pytest.raises(ebf.ShapeError):
        ebf.slam.sonar_cones([[0.0, 0.0, 0.0]], mounts, GRID, MODEL)


def test_bad_grids_models_ranges_and_kernel_arguments_are_refused():
    pose = [[0.5, 0.5, 0.0]]
    with pytest.raises(ebf.EBFError, match="GridSpec"):
        ebf.slam.sonar_cones(pose, MOUNTS, (40, 50), MODEL)
    with pytest.raises(ebf.EBFError, match="SonarModel"):
        ebf.slam.sonar_cones(pose, MOUNTS, GRID, None)
    for bad in (-1.0, np.nan, np.zeros(5)):
        with pytest.raises(ebf.ShapeError):
            ebf.slam.sonar_cones(pose, MOUNTS, GRID, MODEL, max_range=bad)
    with pytest.raises(ebf.EBFError, match="limited"):
        ebf.slam.candidate_widths(1e-4, 5.0, 0.3)   # 50 000 cells of range: tables would not fit
    with pytest.raises(ebf.EBFError):
        ebf.slam.candidate_widths(0.1, 5.0, 4.0)    # half angle above π
    n = np.zeros(3)
    with pytest.raises(ebf.ShapeError, match="lengths"):
        ebf.slam.cone_geometry(n, n[:2], n, n + 1, GRID, MODEL)
    with pytest.raises(ebf.ShapeError, match=">= 0"):
        ebf.slam.cone_geometry(n, n, n, n - 1, GRID, MODEL)
    geom = ebf.slam.cone_geometry(n, n, n, n + 1, GRID, MODEL)
    with pytest.raises(ebf.ShapeError, match="consistent"):
        ebf.slam.cone_rows(geom._replace(order=geom.order + 10 ** 6), 3)
    with pytest.raises(ebf.EBFError, match="width"):
        ebf.slam.cone_rows(geom, 0)
    with pytest.raises(ebf.ShapeError):
        ebf.slam.GridSpec((3, 4), 0.5).cell_of([[np.nan, 0.0]])
