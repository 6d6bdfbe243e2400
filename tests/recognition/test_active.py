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
    data = ebf.recognition.RecognitionData(labels=labels, grid_features=grid_features, grid_actions=grid_actions,
                                           action_features=grid_features.copy(), n_features=Z, codebook=np.zeros((Z, 2)))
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


def test_evaluate_needs_the_typed_record():
    with pytest.raises(ebf.EBFError, match="RecognitionData"):
        ebf.recognition.evaluate({"labels": np.zeros(3, int)}, "idm", 10, np.zeros(3, int), np.random.default_rng(0))


def test_recognition_data_validates_its_fields():
    ok = dict(labels=np.array([0, 1]), grid_features=np.array([[0, 1], [2, 0]]), grid_actions=np.array([0, 1]),
              action_features=np.array([[0, 1], [2, 0]]), n_features=3)
    d = ebf.recognition.RecognitionData(**ok)
    assert (d.n_classes, d.n_actions, d.n_features, d.n_images) == (2, 2, 3, 2)
    assert d.class_names == ("0", "1")
    with pytest.raises(ebf.SubsetError):  # a feature index >= n_features
        ebf.recognition.RecognitionData(**{**ok, "n_features": 2})
    with pytest.raises(ebf.ShapeError):
        ebf.recognition.RecognitionData(**{**ok, "grid_actions": np.array([0, 1, 1])})
    with pytest.raises(ebf.SubsetError):  # more classes in labels than names
        ebf.recognition.RecognitionData(**{**ok, "class_names": ("a",)})
    with pytest.raises(AttributeError):  # frozen
        d.n_features = 5


def test_fixed_order_strategy_follows_the_given_order():
    rng, pl = _problem(7, C=4, A=6, Z=5)
    feats = rng.integers(0, 5, size=(5, 6))
    order = [3, 0, 5, 1]
    cur = ebf.recognition.recognition_curves(pl, feats, strategy="fixed", order=order)
    assert cur["actions"].tolist() == [order] * 5  # T = len(order) actions, the same for every item
    logP = np.log(pl)
    for i in range(5):
        run = ebf.recognition.recognize(pl, feats[i], strategy="fixed", order=order, threshold=1.1)
        assert run.actions.tolist() == order
        assert np.allclose(cur["pignistic"][i], run.pignistic, atol=1e-12)
        # the belief after t fixed actions is the GBT of the product of their likelihoods (Eq. 5.2–5.4)
        L = logP[:, order, feats[i, order]].sum(axis=1)
        assert np.allclose(run.pignistic[-1], ebf.recognition.gbt_pignistic(L), atol=1e-12)
        stop = ebf.recognition.recognize(pl, feats[i], strategy="fixed", order=order, threshold=0.6)
        dec, used = ebf.recognition.classify(pl, feats[i:i + 1], strategy="fixed", order=order, threshold=0.6,
                                             rng=np.random.default_rng(0))
        assert used[0] == stop.actions.size and dec[0] == stop.decision
    # default order: 0, 1, ..., |Θ_u| − 1
    run = ebf.recognition.recognize(pl, feats[0], strategy="fixed", threshold=1.1)
    assert run.actions.tolist() == list(range(6))


@pytest.mark.parametrize("fn", ["recognize", "recognition_curves", "classify"])
def test_unknown_strategy_and_bad_orders_are_rejected(fn):
    rng, pl = _problem(8)
    feats = rng.integers(0, pl.shape[2], size=(2, pl.shape[1]))
    call = getattr(ebf.recognition, fn)
    arg = feats[0] if fn == "recognize" else feats
    with pytest.raises(ebf.OptionError, match="strategy"):
        call(pl, arg, strategy="greedy", rng=np.random.default_rng(0))
    with pytest.raises(ebf.SubsetError, match="repeat"):
        call(pl, arg, strategy="fixed", order=[1, 1], rng=np.random.default_rng(0))
    with pytest.raises(ebf.SubsetError):
        call(pl, arg, strategy="fixed", order=[0, pl.shape[1]], rng=np.random.default_rng(0))


def test_total_conflict_is_the_same_error_for_every_back_end():
    """Issue 11: inference="closed_form" raised a bare EBFError where "exact" raised TotalConflictError."""
    pl = np.array([[[1.0, 0.0]], [[1.0, 0.0]]])  # feature 1 is impossible under both classes
    for inference in ("closed_form", "exact"):
        with pytest.raises(ebf.TotalConflictError):
            ebf.recognition.recognize(pl, [1], inference=inference)
    with pytest.raises(ebf.TotalConflictError):
        ebf.recognition.recognition_curves(pl, [[1]], strategy="fixed")


def test_paired_difference():
    m, se = ebf.paired_difference([1, 1, 0, 1], [0, 1, 0, 0])
    d = np.array([1, 0, 0, 1.0])
    assert m == pytest.approx(d.mean()) and se == pytest.approx(d.std(ddof=1) / 2)
    m, se = ebf.paired_difference(np.array([True, False]), np.array([True, False]))
    assert m == 0 and se == 0
    with pytest.raises(ebf.ShapeError):
        ebf.paired_difference([1.0], [0.0])


def test_evaluate_through_run_repetitions_equals_serial():
    """Fig. 5.11's runs through ebf.run_repetitions: thread pool and process pool give the serial results."""
    from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

    rng = np.random.default_rng(11)
    C, A, Z, per, P = 3, 5, 6, 6, 12
    labels = np.repeat(np.arange(C), per)
    gf = (rng.integers(0, 3, size=(labels.size, P)) + labels[:, None]) % Z
    ga = np.arange(P) % A
    data = ebf.recognition.RecognitionData(labels=labels, grid_features=gf, grid_actions=ga, action_features=gf[:, :A],
                                           n_features=Z)
    folds = ebf.recognition.stratified_folds(labels, 3, np.random.default_rng(1))

    def runs():  # fresh generators each time: a run's Generator is its seed, and running it advances it
        return [(data, m, sc, folds, np.random.default_rng(sc)) for m in ("idm", "ml") for sc in (10, 100)]

    serial = [ebf.recognition.evaluate(*r) for r in runs()]
    with ThreadPoolExecutor(2) as pool:
        threaded = ebf.run_repetitions(ebf.recognition.evaluate, runs(), pool)
    with ProcessPoolExecutor(2) as pool:
        processes = ebf.run_repetitions(ebf.recognition.evaluate, runs(), pool)
    assert not all(np.array_equal(serial[0], s) for s in serial[1:])  # the runs differ: the check can fail
    for a, b, c in zip(serial, threaded, processes):
        assert np.array_equal(a, b) and np.array_equal(a, c)


def test_evaluate_curves_agree_with_recognition_curves_per_fold():
    rng = np.random.default_rng(12)
    C, A, Z, per, P = 3, 5, 6, 6, 12
    labels = np.repeat(np.arange(C), per)
    gf = (rng.integers(0, 3, size=(labels.size, P)) + labels[:, None]) % Z
    data = ebf.recognition.RecognitionData(labels=labels, grid_features=gf, grid_actions=np.arange(P) % A,
                                           action_features=gf[:, :A], n_features=Z)
    folds = ebf.recognition.stratified_folds(labels, 2, np.random.default_rng(1))
    for strategy in ebf.recognition.STRATEGIES:
        out = ebf.recognition.evaluate_curves(data, "idm", 200, folds, np.random.default_rng(3), strategy=strategy,
                                              max_actions=4, order=[4, 3, 2, 1])
        assert out["entropy"].shape == (labels.size, 5) and out["correct"].shape == (labels.size, 5)
        assert np.allclose(out["entropy"][:, 0], np.log2(C))  # vacuous start
        # by hand for fold 0 (the models from the first child stream, the runs from the second)
        model_rng, run_rng = np.random.default_rng(3).spawn(2)
        train, test = np.flatnonzero(folds != 0), np.flatnonzero(folds == 0)
        counts = ebf.recognition.sensorimotor_histograms(labels, gf, np.arange(P) % A, 200, model_rng, n_classes=C,
                                                         n_actions=A, n_features=Z, images=train)
        pl = ebf.recognition.sensorimotor_model(counts, "idm")
        cur = ebf.recognition.recognition_curves(pl, gf[test, :A], strategy=strategy, rng=run_rng, max_actions=4,
                                                 order=[4, 3, 2, 1])
        assert np.allclose(out["entropy"][test], cur["entropy"])
        assert np.array_equal(out["correct"][test], cur["decision"] == labels[test, None])


def test_evaluate_curves_strategies_with_one_seed_share_their_models():
    """After all actions the belief does not depend on the order (Sect. 5.5.5) — if the models are the same."""
    rng = np.random.default_rng(13)
    C, A, Z, per, P = 3, 4, 5, 6, 10
    labels = np.repeat(np.arange(C), per)
    gf = (rng.integers(0, 3, size=(labels.size, P)) + labels[:, None]) % Z
    data = ebf.recognition.RecognitionData(labels=labels, grid_features=gf, grid_actions=np.arange(P) % A,
                                           action_features=gf[:, :A], n_features=Z)
    folds = ebf.recognition.stratified_folds(labels, 3, np.random.default_rng(1))
    ends = [ebf.recognition.evaluate_curves(data, "idm", 100, folds, np.random.default_rng(5), strategy=s)["entropy"][:, -1]
            for s in ebf.recognition.STRATEGIES]
    assert np.allclose(ends[0], ends[1], atol=1e-12) and np.allclose(ends[0], ends[2], atol=1e-12)
