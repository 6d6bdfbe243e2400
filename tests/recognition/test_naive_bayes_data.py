"""The synthetic naive-Bayes data of Sect. 5.4.6 (Eq. 5.43) and the Fig. 5.6 experiment driver."""

import numpy as np
import pytest

import ebf
from data_generators import naive_bayes as nb


def test_models_are_normalized_and_low_entropy():
    prior, lik = nb.random_models(50, np.random.default_rng(0))
    assert prior.shape == (50, 2) and lik.shape == (50, 10, 2, 10)
    assert np.allclose(prior.sum(-1), 1) and np.allclose(lik.sum(-1), 1)
    H = -(lik * np.log(lik)).sum(-1)
    assert np.all(H < 0.8 * np.log(10) + 1e-6)  # the acceptance criterion of Sect. 5.4.6
    again = nb.random_models(50, np.random.default_rng(0))
    assert np.array_equal(again[1], lik)  # seeded


def test_nested_counts_and_their_frequencies():
    rng = np.random.default_rng(1)
    p = np.array([[0.5, 0.3, 0.2, 0.0], [0.1, 0.1, 0.1, 0.7]])
    shown = [0, 5, 50, 20_000]
    c = nb.sample_counts(p, shown, rng)
    assert c.shape == (2, 4, 4)
    assert np.all(c.sum(-1) == np.array(shown)[None])
    assert np.all(np.diff(c, axis=1) >= 0)  # nested: later counts extend earlier ones
    f = c[:, -1] / 20_000
    sigma = np.sqrt(p * (1 - p) / 20_000)
    assert np.all(np.abs(f - p) <= 5 * sigma + 1e-12)
    assert np.all(c[:, :, 3][0] == 0)  # impossible values never drawn
    with pytest.raises(ebf.ShapeError):
        nb.sample_counts(p, [5, 3], rng)


def test_items_follow_the_joint():
    rng = np.random.default_rng(2)
    prior, lik = nb.random_models(2, rng)
    T = 40_000
    x, z = nb.sample_items(prior, lik, T, rng)
    assert x.shape == (2, T) and z.shape == (2, T, 10)
    for r in range(2):
        f = (x[r] == 0).mean()
        assert abs(f - prior[r, 0]) <= 5 * np.sqrt(prior[r, 0] * (1 - prior[r, 0]) / T)
        sel = z[r, x[r] == 1, 3]  # feature 3 given class 1
        freq = np.bincount(sel, minlength=10) / sel.size
        p = lik[r, 3, 1]
        assert np.all(np.abs(freq - p) <= 5 * np.sqrt(p * (1 - p) / sel.size) + 1e-12)


def test_accuracy_curves_chance_at_zero_and_learning_with_samples():
    rng = np.random.default_rng(3)
    methods = [("ML", "ml", None), ("IDM", "idm", None), ("MCD*", "mcd_approx", 0.5)]
    res = nb.accuracy_curves(methods, [0, 50], 200, rng, items_per_model=10, chunk=100, workers=1)
    n = 200 * 10
    for label, (acc, se) in res.items():
        # no samples: every method is at chance (ties broken at random), within 5 binomial sigmas
        assert abs(acc[0] - 0.5) <= 5 * np.sqrt(0.25 / n), label
    assert res["IDM"][0][1] > 0.9  # 50 samples per distribution make the problem easy


def test_accuracy_curves_identical_serially_and_on_thread_and_process_pools():
    from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

    methods = [("ML", "ml", None), ("BelMax*", "belmax_ordered", 0.5)]
    args = (methods, [0, 3, 20], 60)
    serial = nb.accuracy_curves(*args, np.random.default_rng(4), items_per_model=5, chunk=20, workers=1)
    with ThreadPoolExecutor(2) as pool:
        threaded = nb.accuracy_curves(*args, np.random.default_rng(4), items_per_model=5, chunk=20, executor=pool)
    with ProcessPoolExecutor(2) as pool:
        processes = nb.accuracy_curves(*args, np.random.default_rng(4), items_per_model=5, chunk=20, executor=pool)
    other = nb.accuracy_curves(*args, np.random.default_rng(5), items_per_model=5, chunk=20, workers=1)
    for label in serial:
        for res in (threaded, processes):
            assert np.array_equal(serial[label][0], res[label][0]) and np.array_equal(serial[label][1], res[label][1])
    assert any(not np.array_equal(serial[k][0], other[k][0]) for k in serial)  # another seed gives other numbers
    # the runs are accuracy_hits calls: their concatenation is what the curves average
    hits = nb.accuracy_hits(methods, [0, 3, 20], 20, np.random.default_rng(4).spawn(3)[0], 5)
    assert hits["ML"].shape == (3, 100)
