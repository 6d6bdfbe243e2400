"""The synthetic sensorimotor recognition data set (Sect. 5.5 stand-in)."""

import dataclasses

import numpy as np
import pytest

import ebf

from data_generators import sensorimotor as S


@pytest.fixture(scope="module")
def small():
    return S.generate(3, seed=7, codebook_samples=3000, kmeans_iter=8)


def test_render_is_seeded_and_in_range():
    a = S.render_image(3, np.random.default_rng(5))
    b = S.render_image(3, np.random.default_rng(5))
    assert a.shape == (128, 128) and np.array_equal(a, b)
    assert a.min() >= 0 and a.max() <= 1
    assert not np.array_equal(a, S.render_image(4, np.random.default_rng(5)))
    with pytest.raises(ebf.SubsetError):
        S.render_image(10, np.random.default_rng(0))


def test_descriptor_is_the_cell_mean_of_the_filter_energies():
    rng = np.random.default_rng(1)
    img = S.render_image(0, rng)[None]
    bank = S.filter_bank(128)
    B = S._block_energies(img, bank, 4)
    d = S.descriptors_at(B, np.array([[48, 64]]), patch=32, block=4)[0, 0]
    # direct: per-pixel energy by FFT, mean over the 16x16 cell at rows 32..47, cols 48..63 (cell 0)
    x = img[0] - img[0].mean()
    r = np.fft.ifft2(np.fft.fft2(x)[None] * bank)
    e = np.abs(r) ** 2
    cell = e[:, 32:48, 48:64].mean(axis=(1, 2))
    assert np.allclose(d[:8], np.log1p(50 * cell), rtol=1e-4)
    assert np.isclose(d[8], img[0, 32:48, 48:64].mean(), rtol=1e-5)
    with pytest.raises(ebf.SubsetError):
        S.descriptors_at(B, np.array([[47, 64]]))


def test_generated_data_set_is_consistent(small):
    ds = small
    assert isinstance(ds, ebf.recognition.RecognitionData)
    N, P, A = ds.n_images, ds.grid_positions.shape[0], ds.n_actions
    assert N == 30 and A == 50 and ds.codebook.shape == (100, 36) and ds.n_features == 100 and ds.n_classes == 10
    assert ds.class_names == S.CLASS_NAMES
    assert ds.grid_features.shape == (N, P) and ds.action_features.shape == (N, A)
    assert ds.grid_features.max() < 100 and ds.grid_actions.max() < A
    # action features are the grid features at the action positions
    for a, pos in enumerate(ds.action_positions):
        g = np.flatnonzero((ds.grid_positions == pos).all(axis=1))[0]
        assert np.array_equal(ds.action_features[:, a], ds.grid_features[:, g])
        assert ds.grid_actions[g] == a  # a prototype's own position maps to it
    # every grid position goes to its nearest action prototype
    d2 = ((ds.grid_positions[:, None] - ds.action_positions[None]) ** 2).sum(-1)
    assert np.all(d2[np.arange(P), ds.grid_actions] == d2.min(axis=1))
    assert np.all(np.bincount(ds.labels) == 3)


def test_seeded_and_image_streams_do_not_depend_on_the_set_size(small):
    again = S.generate(3, seed=7, codebook_samples=3000, kmeans_iter=8)
    for f in dataclasses.fields(small):
        a, b = getattr(small, f.name), getattr(again, f.name)
        assert np.array_equal(a, b) if isinstance(a, np.ndarray) else a == b, f.name
    bigger = S.generate(4, seed=7, codebook_samples=3000, kmeans_iter=8, keep_images=True)
    # image i of class c is the same whatever the number of images per class
    assert np.array_equal(bigger.images[4 * 2 + 1], small.images[3 * 2 + 1])


def test_cli_round_trip(tmp_path):
    out = tmp_path / "d.npz"
    S.main(["--out", str(out), "--images-per-class", "2", "--no-images", "--codebook-samples", "2000"])
    ds = S.load(str(out))
    assert isinstance(ds, ebf.recognition.RecognitionData)
    assert ds.n_images == 20 and ds.images is None and ds.n_features == 100 and ds.class_names == S.CLASS_NAMES
    assert ds.seed == 2014 and ds.patch == 32
    S.save(ds, str(tmp_path / "e.npz"))
    again = S.load(str(tmp_path / "e.npz"))
    assert np.array_equal(again.codebook, ds.codebook) and np.array_equal(again.grid_features, ds.grid_features)
