"""The recognition loop (Sect. 5.3, 5.5.4) and its batched evaluation; the sensorimotor model."""

import numpy as np
import pytest

import ebf



def _problem(seed=0, C=4, A=6, Z=5):
    rng = np.random.default_rng(seed)
    counts = rng.integers(0, 8, size=(C, A, Z))
    pl = ebf.recognition.sensorimotor_model(counts, "idm")
    return rng, pl


def test_closed_form_and_exact_backends_agree_step_by_step():
    rng, pl = _problem()
    feats = rng.integers(0, pl.shape[2], pl.shape[1])
    a = ebf.recognition.recognize(pl, feats, threshold=1.1)
    b = ebf.recognition.recognize(pl, feats, threshold=1.1, inference="exact")
    assert a.actions.tolist() == b.actions.tolist()
    assert sorted(a.actions.tolist()) == list(range(pl.shape[1]))  # every action once, no repeats
    assert np.allclose(a.pignistic, b.pignistic, atol=1e-12)
    assert np.allclose(a.gains, b.gains, atol=1e-12)
    # the chosen action has the largest gain among the remaining ones (Eq. 5.6)
    for t, u in enumerate(a.actions):
        remaining = np.setdiff1d(np.arange(pl.shape[1]), a.actions[:t])
        assert a.gains[t, u] == pytest.approx(a.gains[t, remaining].max())
        assert np.all(a.gains[t, a.actions[:t]] == 0)


def test_threshold_stops_the_run():
    rng, pl = _problem(1)
    feats = rng.integers(0, pl.shape[2], pl.shape[1])
    full = ebf.recognition.recognize(pl, feats, threshold=1.1)
    thr = float(np.sort(full.pignistic.max(axis=1))[len(full.pignistic) // 2])  # reached somewhere mid-run
    run = ebf.recognition.recognize(pl, feats, threshold=thr)
    assert run.reached_threshold and run.pignistic[-1].max() >= thr
    assert np.all(run.pignistic[:-1].max(axis=1) < thr)
    assert run.actions.tolist() == full.actions[: run.actions.size].tolist()


def test_sampled_backend_tracks_the_exact_one():
    rng, pl = _problem(2, C=3, A=4, Z=4)
    feats = rng.integers(0, 4, 4)
    ex = ebf.recognition.recognize(pl, feats, strategy="random", rng=np.random.default_rng(9), threshold=1.1, inference="exact")
    mc = ebf.recognition.recognize(pl, feats, strategy="random", rng=np.random.default_rng(9), threshold=1.1, inference="sampled",
                     samples=20_000, ig_samples=2000, record_gains=False)
    assert ex.actions.tolist() == mc.actions.tolist()
    # This checks the wiring of the loop; the convergence of one update is tested with an exact
    # delta-method sigma in test_inference.py. Here each BetP is a self-normalized IS average of
    # values in [0, 1]: per step sd <= 0.5 / (sqrt(K) (1 - conflict)) ~ 0.01 with K = 20 000 and
    # 1 - conflict >= 0.35 (the updates of this problem); observed errors are ~0.002.
    assert np.abs(ex.pignistic - mc.pignistic).max() < 0.03


def test_prior_is_used_by_the_exact_backend():
    rng, pl = _problem(3, C=3, A=3, Z=4)
    F = ebf.Frame(range(3))
    prior = ebf.MassFunction(F, {(0,): 0.7, (0, 1, 2): 0.3})
    run = ebf.recognition.recognize(pl, [0, 1, 2], inference="exact", prior=prior, threshold=1.1)
    assert run.pignistic[0, 0] == pytest.approx(0.7 + 0.1)
    with pytest.raises(ebf.EBFError, match="vacuous prior"):
        ebf.recognition.recognize(pl, [0, 1, 2], prior=prior)


def test_batched_evaluation_matches_single_runs():
    rng, pl = _problem(4, C=4, A=7, Z=6)
    feats = rng.integers(0, 6, size=(9, 7))
    curves = ebf.recognition.recognition_curves(pl, feats, strategy="information_gain", chunk=4)
    dec, used = ebf.recognition.classify(pl, feats, strategy="information_gain", threshold=0.9, rng=np.random.default_rng(0), chunk=4)
    for i in range(9):
        run = ebf.recognition.recognize(pl, feats[i], threshold=1.1)
        assert curves["actions"][i].tolist() == run.actions.tolist()
        assert np.allclose(curves["pignistic"][i], run.pignistic, atol=1e-12)
        stop = ebf.recognition.recognize(pl, feats[i], threshold=0.9)
        assert used[i] == stop.actions.size and dec[i] == stop.decision
    # random order: the final belief does not depend on the order (Sect. 5.5.5)
    rc = ebf.recognition.recognition_curves(pl, feats, strategy="random", rng=np.random.default_rng(1))
    assert np.allclose(rc["pignistic"][:, -1], curves["pignistic"][:, -1], atol=1e-12)
    assert np.allclose(rc["entropy"][:, 0], np.log2(4))  # vacuous start: uniform BetP


def test_histograms_and_model():
    rng = np.random.default_rng(5)
    labels = np.repeat(np.arange(3), 4)
    pos_feat = rng.integers(0, 7, size=(12, 20))
    pos_act = rng.integers(0, 5, size=20)
    counts = ebf.recognition.sensorimotor_histograms(labels, pos_feat, pos_act, 500, rng, n_classes=3, n_actions=5, n_features=7,
                                       images=np.arange(0, 12, 2))
    assert counts.shape == (3, 5, 7) and np.all(counts.sum(axis=(1, 2)) == 500)
    # only features seen in the training images of a class can be counted
    for x in range(3):
        train = [i for i in range(0, 12, 2) if labels[i] == x]
        seen = np.zeros((5, 7), bool)
        for i in train:
            seen[pos_act, pos_feat[i]] = True
        assert np.all(counts[x][~seen] == 0)
    for method in ebf.recognition.METHODS:
        pl = ebf.recognition.sensorimotor_model(counts, method)
        assert pl.shape == counts.shape and np.all((pl >= 0) & (pl <= 1))
    nm = ebf.recognition.sensorimotor_model(counts, "idm", motor=False)
    assert np.all(nm == nm[:, :1, :])
    assert np.allclose(nm[:, 0], ebf.recognition.singleton_plausibilities("idm", counts.sum(axis=1)))
    with pytest.raises(ebf.EBFError, match="method"):
        ebf.recognition.sensorimotor_model(counts, "bayes")


def test_nearest_neighbour():
    tr = np.array([[0.0, 0], [10, 10], [0, 10]])
    assert ebf.recognition.nearest_neighbour(tr, [7, 8, 9], [[1, 1], [9, 9], [1, 8]]).tolist() == [7, 8, 9]


def test_cross_validated_evaluation():
    """A data set whose feature at action 0 is the class itself: recognition is perfect after one action."""
    rng = np.random.default_rng(6)
    C, A, Z, per = 3, 4, 5, 6
    labels = np.repeat(np.arange(C), per)
    grid_actions = np.array([0, 1, 2, 3])
    grid_features = np.zeros((labels.size, 4), dtype=np.int64)  # actions 1-3 see the same feature for every class
    grid_features[:, 0] = labels  # action 0 reveals the class
    data = {"labels": labels, "grid_features": grid_features, "grid_actions": grid_actions,
            "action_features": grid_features.copy(), "codebook": np.zeros((Z, 2))}
    folds = ebf.recognition.stratified_folds(labels, 3, rng)
    assert np.all(np.bincount(folds) == C * per // 3)
    for c in range(C):  # every class is spread evenly over the folds
        assert np.all(np.bincount(folds[labels == c]) == per // 3)
    correct = ebf.recognition.evaluate(data, "idm", 2000, folds, rng, threshold=1.1)
    assert correct.all()
    tr, done = ebf.recognition.evaluate(data, "laplace", 2000, folds, rng, on="train", threshold=1.1)
    assert done.sum() >= C * per // 3 and tr[done].all()  # a fold's worth of training images per fold
    part, ev = ebf.recognition.evaluate(data, "idm", 2000, folds, rng, items=np.flatnonzero(folds == 1), strategy="information_gain")
    assert ev.sum() == np.sum(folds == 1) and part[ev].all()
