"""Fuzz Chapter 5: learning (Sect. 5.4), GBT closed forms and inference (Sect. 5.3.1), information gain
(Sect. 5.3.2), the recognition loop and its evaluation (Sect. 5.5), the plots, and the two data generators.

Valid random inputs must satisfy the defining identities — masses sum to 1, bel ≤ pl, BetP sums to 1,
the closed forms agree with a brute-force GBT over all subsets (Eq. 2.70, 2.83), the closed-form gain
agrees with the exact one (Eq. 5.5, 5.9), the Bayesian learners are normalized; likelihoods of 0, 1
and 1e-300 among them. Random invalid inputs (NaN, inf, negative, wrong shapes and dtypes, strings,
bools, out-of-range indices, K = 0) must be refused with an ``ebf.EBFError`` subclass — never another
exception, never NaN.
"""

from __future__ import annotations

import itertools
import math
import os
import tempfile

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import given, settings, strategies as st  # noqa: E402

import ebf  # noqa: E402
from conftest import FUZZ_EXAMPLES, assert_no_nan, call_rejecting, fuzz  # noqa: E402
from data_generators import naive_bayes, sensorimotor  # noqa: E402

R = "ebf.recognition."
COVERS = {
    *(R + n for n in (
        "ml_estimate", "laplace", "idm", "goodman_intervals", "lower_probabilities", "belmax", "belmax_ordered",
        "isopignistic_consonant", "possibility_of", "mcd", "mcd_approx", "singleton_plausibilities",
        "update_exact", "update_sampled", "importance_sampling_combination", "importance_sampling_posteriors",
        "gbt_log_normalizer", "gbt_log_pignistic", "gbt_pignistic", "gbt_pignistic_entropy", "gbt_decision",
        "log_likelihoods", "as_log_likelihoods",
        "feature_plausibility", "feature_distribution", "feature_distribution_exact", "feature_distribution_sampled",
        "expected_gain", "expected_gain_sampled", "gbt_expected_gain", "choose_action", "ranking_agreement",
        "RecognitionData", "sensorimotor_model", "sensorimotor_histograms", "RecognitionRun", "recognize",
        "recognition_curves", "classify", "nearest_neighbour", "stratified_folds", "evaluate", "evaluate_curves")),
    "ebf.paired_difference",
    *("ebf.plotting." + n for n in ebf.plotting.recognition.__all__),
    *("data_generators.naive_bayes." + n for n in naive_bayes.__all__),
    *("data_generators.sensorimotor." + n for n in sensorimotor.__all__ if n != "CLASS_NAMES"),
}

#: invalid array entries and whole-argument garbage
BAD_VALUES = [np.nan, np.inf, -np.inf, -1.0, -1e-300, 2.0]
GARBAGE = ["abc", None, True, [[1, 2], [3]], {"a": 1}, np.array(["x", "y"]), np.zeros((0,)), 1 + 2j]

likelihood = st.sampled_from([0.0, 1.0, 1e-300, 1e-12, 0.5]) | st.floats(0, 1, allow_nan=False)
small_counts = st.lists(st.integers(0, 30), min_size=2, max_size=4)


def _rejects(fn, *args, **kwargs):
    ok, out = call_rejecting(fn, *args, **kwargs)
    assert not ok, f"{getattr(fn, '__name__', fn)} accepted invalid input and returned {out!r}"


def _brute_gbt(L: np.ndarray) -> tuple[np.ndarray, float]:
    """BetP and log η⁻¹ of the GBT of likelihoods L over all subsets, in log space (Eq. 2.70, 2.83)."""
    n = L.size
    with np.errstate(divide="ignore"):
        lL, l1m = np.log(L), np.log1p(-L)
    logs, sets = [], []
    for r in range(1, n + 1):
        for A in itertools.combinations(range(n), r):
            inside = np.zeros(n, bool)
            inside[list(A)] = True
            logs.append(lL[inside].sum() + l1m[~inside].sum())
            sets.append(inside)
    logs = np.array(logs)
    top = logs.max()
    w = np.exp(logs - top)
    betp = sum(wi * s / s.sum() for wi, s in zip(w, sets))
    return betp / w.sum(), float(top + np.log(w.sum()))


# --------------------------------------------------------------------------------------------
# learning (Sect. 5.4)
# --------------------------------------------------------------------------------------------

@fuzz
@given(counts=small_counts, alpha=st.sampled_from([0.05, 0.5, 0.9]))
def test_constructions_are_normalized_and_agree_with_their_singleton_plausibilities(counts, alpha):
    F = ebf.Frame(range(len(counts)))
    n = np.array(counts)
    built = {"laplace": ebf.recognition.laplace(F, n), "idm": ebf.recognition.idm(F, n),
             "belmax_ordered": ebf.recognition.belmax_ordered(F, n, alpha=alpha),
             "mcd_approx": ebf.recognition.mcd_approx(F, n, alpha=alpha)}
    if n.sum() > 0:
        built["ml"] = ebf.recognition.ml_estimate(F, n)
    for method, m in built.items():
        masses = m.masses.astype(float)
        assert math.isclose(masses.sum(), 1, abs_tol=1e-9) and (masses >= -1e-12).all(), method
        pl = ebf.recognition.singleton_plausibilities(method, n, alpha=alpha)
        assert np.allclose(pl, [float(m.pl(frozenset([x]))) for x in F], atol=1e-9), method
        for x in F:
            assert float(m.bel(frozenset([x]))) <= float(m.pl(frozenset([x]))) + 1e-12
    lo, up = ebf.recognition.goodman_intervals(n, alpha)
    assert np.all((0 <= lo) & (lo <= up) & (up <= 1))
    if n.sum() > 0:
        f = n / n.sum()
        assert np.all((lo <= f + 1e-12) & (f <= up + 1e-12))
    P = ebf.recognition.lower_probabilities(lo, up)
    assert P.shape == (2 ** len(counts),) and P[0] == 0 and np.all((P >= 0) & (P <= 1))
    if len(counts) <= 3:  # the exact LPs
        bm = ebf.recognition.belmax(F, n, alpha=alpha)
        assert math.isclose(bm.masses.astype(float).sum(), 1, abs_tol=1e-9)
        for mask in range(1, 2 ** len(counts)):  # bel ≤ P⁻ (constraint 5.31)
            assert float(bm.bel(mask)) <= P[mask] + 1e-7
        mc = ebf.recognition.mcd(F, n, alpha=alpha)
        sets = sorted((int(k) for k in mc.masks), key=lambda k: bin(k).count("1"))
        assert all(a & b == a for a, b in zip(sets, sets[1:]))  # consonant: nested focal sets (Eq. 5.40)
        assert all(float(mc.pl(frozenset([x]))) <= float(built["mcd_approx"].pl(frozenset([x]))) + 1e-7 for x in F)


@fuzz
@given(p=st.lists(st.floats(1e-300, 1, allow_nan=False), min_size=1, max_size=6), shuffle=st.randoms())
def test_isopignistic_consonant_has_the_given_pignistic_transform(p, shuffle):
    P = np.array(p) / np.sum(p)
    F = ebf.Frame(range(P.size))
    poss = ebf.recognition.possibility_of(P)
    assert poss.max() == 1.0 and np.all((poss >= 0) & (poss <= 1))
    m = ebf.recognition.isopignistic_consonant(F, P)
    assert 0 not in m.masks.tolist()
    assert np.allclose(ebf.pignistic_vector(m).astype(float), P, atol=1e-9)
    keys = list(range(P.size))
    shuffle.shuffle(keys)
    by_key = ebf.recognition.isopignistic_consonant(F, {k: P[k] for k in keys})  # a mapping is read by its keys
    assert np.allclose(ebf.pignistic_vector(by_key).astype(float), P, atol=1e-9)


@fuzz
@given(bad=st.sampled_from(BAD_VALUES + GARBAGE), where=st.integers(0, 2))
def test_learning_rejects_invalid_counts(bad, where):
    F = ebf.Frame("abc")
    counts = [3, 1, 2]
    if isinstance(bad, float):
        counts[where] = bad
        arg = counts
    else:
        arg = bad
    for fn in (ebf.recognition.ml_estimate, ebf.recognition.laplace, ebf.recognition.idm, ebf.recognition.belmax,
               ebf.recognition.belmax_ordered, ebf.recognition.mcd, ebf.recognition.mcd_approx):
        if isinstance(bad, float) and bad == 2.0:
            continue  # a count of 2 is valid
        _rejects(fn, F, arg)
    if not (isinstance(bad, float) and bad == 2.0):
        _rejects(ebf.recognition.goodman_intervals, arg)
        _rejects(ebf.recognition.singleton_plausibilities, "idm", arg)
    _rejects(ebf.recognition.singleton_plausibilities, "bayes", [1, 2])
    _rejects(ebf.recognition.goodman_intervals, [1, 2], alpha=bad if isinstance(bad, float) else 1.5)
    _rejects(ebf.recognition.laplace, F, [1, 2, 3], s=-1.0)
    if not isinstance(bad, dict):  # {"a": 1} is a valid distribution
        _rejects(ebf.recognition.isopignistic_consonant, F, [0.5, 0.5, bad] if isinstance(bad, float) and bad != 2.0 else bad)
    _rejects(ebf.recognition.possibility_of, [0.2, 0.2])
    _rejects(ebf.recognition.lower_probabilities, [0.5, 0.1], [0.2, 0.3])
    _rejects(ebf.recognition.ml_estimate, F, [0, 0, 0])


# --------------------------------------------------------------------------------------------
# GBT closed forms and inference (Sect. 5.3.1)
# --------------------------------------------------------------------------------------------

@fuzz
@given(L=st.lists(likelihood, min_size=1, max_size=6), batch=st.integers(1, 3))
def test_gbt_closed_forms_equal_the_brute_force_gbt(L, batch):
    L = np.array(L)
    if not (L > 0).any():
        L[0] = 1e-300
    with np.errstate(divide="ignore"):
        a = np.log(L)
    betp, logN = _brute_gbt(L)
    A = np.broadcast_to(a, (batch, a.size))
    assert np.allclose(ebf.recognition.gbt_log_normalizer(A), logN, rtol=1e-9, atol=1e-9)
    p = ebf.recognition.gbt_pignistic(A)
    assert_no_nan(p)
    assert np.allclose(p.sum(-1), 1) and np.allclose(p, betp, atol=1e-9)
    H = ebf.recognition.gbt_pignistic_entropy(A)
    with np.errstate(divide="ignore", invalid="ignore"):
        Hb = -np.sum(np.where(betp > 0, betp * np.log2(betp), 0.0))
    assert np.allclose(H, Hb, atol=1e-8) and np.all(H >= 0) and np.all(H <= np.log2(L.size) + 1e-12)
    assert np.all(ebf.recognition.gbt_decision(A) == np.argmax(L))
    assert np.array_equal(ebf.recognition.log_likelihoods(L), a)
    assert np.array_equal(ebf.recognition.as_log_likelihoods(a), a)


@fuzz
@given(bad=st.sampled_from([np.nan, 0.5, np.inf, "x", True, None, 1 + 1j]))
def test_gbt_closed_forms_reject_invalid_log_likelihoods(bad):
    arg = [0.0, -1.0, bad] if isinstance(bad, float) else bad
    for fn in (ebf.recognition.gbt_log_normalizer, ebf.recognition.gbt_log_pignistic, ebf.recognition.gbt_pignistic,
               ebf.recognition.gbt_pignistic_entropy, ebf.recognition.as_log_likelihoods):
        _rejects(fn, arg)
    if not (isinstance(bad, float) and bad in (0.5, np.inf)):
        _rejects(ebf.recognition.gbt_decision, arg)
    _rejects(ebf.recognition.gbt_pignistic, [-np.inf, -np.inf])  # total conflict
    with pytest.raises(ebf.TotalConflictError):
        ebf.recognition.gbt_pignistic([-np.inf, -np.inf])
    _rejects(ebf.recognition.log_likelihoods, [0.5, 1.5 if not isinstance(bad, float) or 0 <= bad <= 1 else bad])
    _rejects(ebf.recognition.gbt_pignistic_entropy, [0.0, -1.0], base=1)


def _belief(data, n: int) -> ebf.MassFunction:
    k = data.draw(st.integers(1, min(4, 2 ** n - 1)))
    masks = data.draw(st.lists(st.integers(1, 2 ** n - 1), min_size=k, max_size=k, unique=True))
    w = np.array(data.draw(st.lists(st.floats(1e-3, 1), min_size=k, max_size=k)))
    return ebf.MassFunction.from_arrays(ebf.Frame(range(n)), masks, w / w.sum())


@fuzz
@given(data=st.data(), n=st.integers(1, 4))
def test_exact_and_sampled_updates_are_normalized_belief_functions(data, n):
    prior = _belief(data, n)
    lik = np.array(data.draw(st.lists(likelihood, min_size=n, max_size=n)))
    rng = np.random.default_rng(data.draw(st.integers(0, 2 ** 31)))
    ok, post = call_rejecting(ebf.recognition.update_exact, prior, lik)
    if not ok:
        assert isinstance(post, (ebf.TotalConflictError, ebf.AccuracyError))
        return
    for m in (post, *[r for okk, r in [call_rejecting(ebf.recognition.update_sampled, prior, lik, K, rng)
                                        for K in (1, 50)] if okk]):
        masses = m.masses.astype(float)
        assert_no_nan(masses)
        assert math.isclose(masses.sum(), 1, abs_tol=1e-9)
        for x in range(n):
            assert float(m.bel(frozenset([x]))) <= float(m.pl(frozenset([x]))) + 1e-12
    X = ebf.sample_focal_sets(prior, 20, rng)
    okc, res = call_rejecting(ebf.recognition.importance_sampling_combination, X, lik, rng)
    if okc:
        comp, w = res
        assert comp.shape[1] == n and w.max() == 1.0 and (w > 0).all()
        assert comp.any(axis=1).all()  # compatible samples are never empty
    comp, logw, obs = ebf.recognition.importance_sampling_posteriors(X, lik[None, :], rng)
    assert comp.shape == (obs.size, n) and np.all(np.isfinite(logw)) and np.all(logw <= 1e-12)
    _rejects(ebf.recognition.update_sampled, prior, lik, 0, rng)
    _rejects(ebf.recognition.update_sampled, prior, lik, 10, None)
    _rejects(ebf.recognition.update_exact, prior, [np.nan] * n)
    _rejects(ebf.recognition.importance_sampling_combination, X, lik, rng, weights=-np.ones(20))
    _rejects(ebf.recognition.importance_sampling_posteriors, X.astype(float), lik[None, :], rng)
    _rejects(ebf.recognition.importance_sampling_posteriors, X, lik[None, :] + 2, rng)


# --------------------------------------------------------------------------------------------
# information gain (Sect. 5.3.2)
# --------------------------------------------------------------------------------------------

@settings(fuzz, max_examples=max(8, FUZZ_EXAMPLES // 2))
@given(data=st.data(), n=st.integers(1, 3), Z=st.integers(1, 3), A=st.integers(1, 3))
def test_information_gain_closed_form_equals_the_exact_gain(data, n, Z, A):
    pl = np.array(data.draw(st.lists(st.floats(0.01, 1), min_size=n * A * Z, max_size=n * A * Z))).reshape(n, A, Z)
    vac = ebf.MassFunction.vacuous(ebf.Frame(range(n)), exact=False)
    closed = ebf.recognition.gbt_expected_gain(np.zeros(n), pl)
    exact = np.array([ebf.recognition.expected_gain(vac, pl[:, u, :]) for u in range(A)])
    assert np.allclose(closed, exact, atol=1e-9)
    belief = _belief(data, n)
    for u in range(A):
        p = ebf.recognition.feature_distribution(belief, pl[:, u, :])
        assert math.isclose(p.sum(), 1) and (p >= 0).all()
        q = ebf.recognition.feature_plausibility(belief, pl[:, u, :])
        assert np.all((q >= 0) & (q <= 1 + 1e-12))
        ps = ebf.recognition.feature_distribution_sampled(belief, pl[:, u, :], 30, np.random.default_rng(u))
        assert math.isclose(ps.sum(), 1) and (ps >= 0).all()
    g = ebf.recognition.expected_gain_sampled(belief, pl[:, 0, :], 20, np.random.default_rng(1))
    assert math.isfinite(g) and g <= math.log2(max(n, 1)) + 1e-9
    Fz = ebf.Frame(range(Z))
    conds = [ebf.recognition.idm(Fz, data.draw(st.lists(st.integers(0, 5), min_size=Z, max_size=Z))) for _ in range(n)]
    pe = ebf.recognition.feature_distribution_exact(belief, conds)
    assert math.isclose(pe.sum(), 1) and (pe >= -1e-12).all()
    performed = data.draw(st.lists(st.integers(0, A - 1), unique=True, max_size=A - 1))
    u = ebf.recognition.choose_action(closed, performed)
    assert u not in performed and closed[u] == max(closed[v] for v in range(A) if v not in performed)
    if A >= 2:
        agr = ebf.recognition.ranking_agreement(closed, exact)
        assert -1 - 1e-12 <= agr["spearman"] <= 1 + 1e-12 and agr["regret"] >= -1e-12


@fuzz
@given(bad=st.sampled_from(BAD_VALUES + ["x", None, True]))
def test_information_gain_rejects_invalid_models(bad):
    vac = ebf.MassFunction.vacuous(ebf.Frame(range(2)), exact=False)
    pl_u = np.full((2, 2), 0.5, dtype=object)
    pl_u[0, 1] = bad
    if isinstance(bad, float) and 0 <= bad <= 1:
        return
    for fn in (ebf.recognition.feature_plausibility, ebf.recognition.feature_distribution, ebf.recognition.expected_gain):
        _rejects(fn, vac, pl_u)
    _rejects(ebf.recognition.feature_distribution_sampled, vac, np.full((2, 2), 0.5), 0, np.random.default_rng(0))
    _rejects(ebf.recognition.expected_gain_sampled, vac, pl_u, 10, np.random.default_rng(0))
    _rejects(ebf.recognition.gbt_expected_gain, np.zeros(2), np.full((2, 1, 2), 2.0))
    _rejects(ebf.recognition.choose_action, [0.1, 0.2], [0, 1])
    _rejects(ebf.recognition.choose_action, [0.1, np.nan])
    _rejects(ebf.recognition.choose_action, [0.1, 0.2], [5])
    _rejects(ebf.recognition.ranking_agreement, [1.0], [1.0])
    _rejects(ebf.recognition.feature_distribution_exact, vac, [])


# --------------------------------------------------------------------------------------------
# the recognition loop and its evaluation (Sect. 5.5)
# --------------------------------------------------------------------------------------------

def _problem(data, C=None, A=None, Z=None):
    C = C or data.draw(st.integers(1, 3))
    A = A or data.draw(st.integers(1, 4))
    Z = Z or data.draw(st.integers(1, 4))
    counts = np.array(data.draw(st.lists(st.integers(0, 6), min_size=C * A * Z, max_size=C * A * Z))).reshape(C, A, Z)
    method = data.draw(st.sampled_from(ebf.recognition.METHODS[1:]))  # never a 0 plausibility: no total conflict
    return ebf.recognition.sensorimotor_model(counts, method), counts


@settings(fuzz, max_examples=max(8, FUZZ_EXAMPLES // 3))
@given(data=st.data())
def test_recognition_loop_and_batches_are_consistent(data):
    pl, counts = _problem(data)
    C, A, Z = pl.shape
    assert np.all((pl >= 0) & (pl <= 1))
    N = data.draw(st.integers(1, 4))
    feats = np.array(data.draw(st.lists(st.integers(0, Z - 1), min_size=N * A, max_size=N * A))).reshape(N, A)
    order = data.draw(st.permutations(range(A)))
    for strategy in ebf.recognition.STRATEGIES:
        run = ebf.recognition.recognize(pl, feats[0], strategy=strategy, order=order, rng=np.random.default_rng(0),
                                        threshold=1.1)
        assert isinstance(run, ebf.recognition.RecognitionRun)
        assert np.allclose(run.pignistic.sum(axis=1), 1) and sorted(run.actions.tolist()) == list(range(A))
        assert np.all(run.entropy >= 0) and run.decision == int(np.argmax(run.pignistic[-1]))
        cur = ebf.recognition.recognition_curves(pl, feats, strategy=strategy, order=order, rng=np.random.default_rng(0))
        assert_no_nan(cur)
        assert np.allclose(cur["pignistic"].sum(-1), 1)
        if strategy != "random":
            assert np.allclose(cur["pignistic"][0], run.pignistic, atol=1e-12)
        dec, used = ebf.recognition.classify(pl, feats, strategy=strategy, order=order, threshold=0.8,
                                             rng=np.random.default_rng(0))
        assert np.all((0 <= dec) & (dec < C)) and np.all((0 <= used) & (used <= A))
    if C <= 3 and A <= 3:
        ex = ebf.recognition.recognize(pl, feats[0], inference="exact", threshold=1.1)
        cf = ebf.recognition.recognize(pl, feats[0], threshold=1.1)
        assert np.allclose(ex.pignistic, cf.pignistic, atol=1e-9)


@fuzz
@given(data=st.data(), bad=st.sampled_from(["greedy", None, 3, "fixed-order"]))
def test_recognition_loop_rejects_invalid_input(data, bad):
    pl, _ = _problem(data, C=2, A=3, Z=2)
    f = np.array([0, 1, 0])
    rng = np.random.default_rng(0)
    _rejects(ebf.recognition.recognize, pl, f, strategy=bad, rng=rng)
    _rejects(ebf.recognition.recognition_curves, pl, f[None], strategy=bad, rng=rng)
    _rejects(ebf.recognition.classify, pl, f[None], strategy=bad, rng=rng)
    _rejects(ebf.recognition.recognize, pl, f, inference=bad)
    _rejects(ebf.recognition.recognize, pl, [0, 5, 0])            # feature out of range
    _rejects(ebf.recognition.recognize, pl, [0, -1, 0])           # no wrap-around
    _rejects(ebf.recognition.recognize, pl, f, strategy="random")  # no rng
    _rejects(ebf.recognition.recognize, pl, f, strategy="fixed", order=[0, 0])
    nan_pl = pl.copy()
    nan_pl[0, 0, 0] = np.nan
    _rejects(ebf.recognition.recognize, nan_pl, f)
    _rejects(ebf.recognition.recognize, pl[0], f)
    _rejects(ebf.recognition.recognize, pl, lambda u: "z")
    _rejects(ebf.recognition.recognition_curves, pl, np.array([[0.5, 1, 0]]))
    _rejects(ebf.recognition.classify, pl, f[None], rng=None)
    _rejects(ebf.recognition.recognize, pl, f, max_actions=-1)
    _rejects(ebf.recognition.sensorimotor_model, np.full((2, 2, 2), np.nan))
    _rejects(ebf.recognition.sensorimotor_model, np.ones((2, 2, 2)), "bayes")
    _rejects(ebf.recognition.sensorimotor_model, "counts")


def _dataset(data, C=3, A=3, Z=4, per=4, P=6) -> ebf.recognition.RecognitionData:
    labels = np.repeat(np.arange(C), per)
    gf = np.array(data.draw(st.lists(st.integers(0, Z - 1), min_size=labels.size * P,
                                     max_size=labels.size * P))).reshape(labels.size, P)
    return ebf.recognition.RecognitionData(labels=labels, grid_features=gf, grid_actions=np.arange(P) % A,
                                           action_features=gf[:, :A], n_features=Z,
                                           action_descriptors=np.ones((labels.size, A, 2)))


@settings(fuzz, max_examples=max(5, FUZZ_EXAMPLES // 3))
@given(data=st.data())
def test_cross_validated_evaluation(data):
    ds = _dataset(data)
    k = data.draw(st.integers(2, 4))
    folds = ebf.recognition.stratified_folds(ds.labels, k, np.random.default_rng(0))
    for c in range(ds.n_classes):
        sizes = np.bincount(folds[ds.labels == c], minlength=k)
        assert sizes.max() - sizes.min() <= 1
    method = data.draw(st.sampled_from(ebf.recognition.METHODS))
    strategy = data.draw(st.sampled_from(ebf.recognition.STRATEGIES))
    K = data.draw(st.sampled_from([0, 1, 50]))
    correct = ebf.recognition.evaluate(ds, method, K, folds, np.random.default_rng(1), strategy=strategy)
    assert correct.dtype == bool and correct.shape == (ds.n_images,)
    cur = ebf.recognition.evaluate_curves(ds, method if method != "ml" else "idm", K, folds, np.random.default_rng(1),
                                          strategy=strategy, max_actions=2)
    assert cur["entropy"].shape == (ds.n_images, 3) and np.all(cur["entropy"] >= 0)
    counts = ebf.recognition.sensorimotor_histograms(ds.labels, ds.grid_features, ds.grid_actions, K,
                                                     np.random.default_rng(2), n_classes=3, n_actions=3, n_features=4)
    assert np.all(counts.sum(axis=(1, 2)) == K)
    d, se = ebf.paired_difference(correct, correct[::-1])
    assert abs(d) <= 1 and se >= 0
    X = ds.action_descriptors.reshape(ds.n_images, -1) + np.arange(ds.n_images)[:, None]
    assert np.array_equal(ebf.recognition.nearest_neighbour(X, ds.labels, X), ds.labels)
    rng = np.random.default_rng(0)
    _rejects(ebf.recognition.evaluate, {"labels": ds.labels}, method, K, folds, rng)
    _rejects(ebf.recognition.evaluate, ds, method, K, folds[:-1], rng)
    _rejects(ebf.recognition.evaluate, ds, method, -1, folds, rng)
    _rejects(ebf.recognition.evaluate, ds, "bayes", K, folds, rng)
    _rejects(ebf.recognition.evaluate, ds, method, K, np.zeros_like(folds), rng)
    _rejects(ebf.recognition.evaluate_curves, ds, method, K, np.zeros_like(folds), rng)
    _rejects(ebf.recognition.stratified_folds, ds.labels, 0, rng)
    _rejects(ebf.recognition.sensorimotor_histograms, ds.labels, ds.grid_features, ds.grid_actions, 5, rng,
             n_classes=2, n_actions=3, n_features=4)
    _rejects(ebf.recognition.nearest_neighbour, X, ds.labels, X[:, :1])
    _rejects(ebf.recognition.nearest_neighbour, np.full_like(X, np.nan), ds.labels, X)
    _rejects(ebf.paired_difference, [1.0], [0.0])
    _rejects(ebf.paired_difference, [1.0, np.nan], [0.0, 1.0])


@fuzz
@given(data=st.data(), field=st.sampled_from(["labels", "grid_features", "grid_actions", "action_features", "n_features"]),
       bad=st.sampled_from([-1, 99, 0.5, "x", None]))
def test_recognition_data_rejects_inconsistent_fields(data, field, bad):
    ds = _dataset(data)
    kw = {f: getattr(ds, f) for f in ("labels", "grid_features", "grid_actions", "action_features", "n_features")}
    value = kw[field]
    if isinstance(value, np.ndarray) and isinstance(bad, int):
        value = value.copy()
        value.flat[0] = bad
        kw[field] = value
    else:
        kw[field] = bad
    if field == "n_features" and isinstance(bad, int) and bad >= ds.n_features:
        assert ebf.recognition.RecognitionData(**kw).n_features == bad
        return
    if field == "labels" and bad == 99:  # a 100-class data set with empty classes is valid
        assert ebf.recognition.RecognitionData(**kw).n_classes == 100
        return
    _rejects(ebf.recognition.RecognitionData, **kw)


# --------------------------------------------------------------------------------------------
# plots (Agg backend): valid input draws, invalid input is refused
# --------------------------------------------------------------------------------------------

@settings(fuzz, max_examples=max(3, FUZZ_EXAMPLES // 8))
@given(data=st.data())
def test_plots_draw_valid_input_and_refuse_invalid_input(data):
    try:
        H = W = 40
        A = data.draw(st.integers(1, 4))
        pos = np.array(data.draw(st.lists(st.tuples(st.integers(8, 32), st.integers(8, 32)), min_size=A, max_size=A)))
        pl, _ = _problem(data, C=3, A=A, Z=3)
        run = ebf.recognition.recognize(pl, np.zeros(A, int), threshold=1.1)
        image = np.random.default_rng(0).random((H, W))
        g = ebf.plotting.gain_map((H, W), pos, run.gains[0])
        assert g.shape == (H, W) and np.all(g >= run.gains[0].min() - 1e-12) and np.all(g <= run.gains[0].max() + 1e-12)
        ebf.plotting.plot_recognition_step(image, pos, run, data.draw(st.integers(0, A - 1)), patch=16)
        ebf.plotting.plot_pignistic_history(run.pignistic, ["a", "b", "c"], 1)
        ebf.plotting.plot_histograms(np.ones((3, A, 3)), ["a", "b", "c"], [0, 2])
        x = np.array([1.0, 10.0, 100.0])
        ebf.plotting.plot_curves(x, {"a": [0.1, 0.5, 0.9]}, errors={"a": [0.01, 0.02, 0.0]}, chance=0.5, logx=True,
                                 legend=data.draw(st.sampled_from(["best", "outside", "none"])))
        F = ebf.Frame("abc")
        ebf.plotting.plot_construction_example([0.4, 0.4, 0.2], [3, 2, 0], {"IDM": ebf.recognition.idm(F, [3, 2, 0])}, F)
        imgs = (np.random.default_rng(1).random((3, H, W)) * 255).astype(np.uint8)
        gpos = np.array([[8, 8], [20, 20], [32, 24]])
        gf = np.array([[0, 1, 2], [1, 1, 0], [2, 0, 0]])
        axes = ebf.plotting.plot_feature_patches(imgs, gpos, gf, [0, 1, 7], np.random.default_rng(2), per_feature=2, patch=16)
        assert axes.shape == (3, 2)
        box = ebf.plotting.recognition_stepper(image, pos, run, ["a", "b", "c"], 0, patch=16)
        assert box is not None
        # invalid input
        _rejects(ebf.plotting.gain_map, (H, W), pos, np.full(A, np.nan))
        _rejects(ebf.plotting.gain_map, (H, W), pos[:, :1], run.gains[0])
        _rejects(ebf.plotting.gain_map, (H, W), pos, run.gains[0], sigma=0)
        _rejects(ebf.plotting.plot_recognition_step, image, pos, run, A + 5)
        _rejects(ebf.plotting.plot_recognition_step, image, pos, "run", 0)
        _rejects(ebf.plotting.plot_recognition_step, np.full((4, 4), np.nan), pos, run, 0)
        _rejects(ebf.plotting.plot_pignistic_history, run.pignistic, ["a"], 0)
        _rejects(ebf.plotting.plot_pignistic_history, run.pignistic, ["a", "b", "c"], 7)
        _rejects(ebf.plotting.plot_histograms, np.ones((3, A, 3)), ["a", "b", "c"], [5])
        _rejects(ebf.plotting.plot_curves, x, {"a": [0.1, 0.5]})
        _rejects(ebf.plotting.plot_curves, x, {"a": [0.1, 0.5, np.nan]})
        _rejects(ebf.plotting.plot_curves, [-1.0, 0.0, 1.0], {"a": [0.1, 0.5, 0.2]}, logx=True)
        _rejects(ebf.plotting.plot_curves, x, {"a": [0.1, 0.5, 0.2]}, legend="left")
        _rejects(ebf.plotting.plot_construction_example, [0.4, 0.6], [3, 2, 0], {}, F)
        _rejects(ebf.plotting.plot_construction_example, [0.4, 0.4, 0.2], [3, 2, 0], {"x": "m"}, F)
        _rejects(ebf.plotting.plot_feature_patches, imgs, gpos + 30, gf, [0], np.random.default_rng(0), patch=16)
        _rejects(ebf.plotting.plot_feature_patches, imgs, gpos, gf, [-1], np.random.default_rng(0), patch=16)
        _rejects(ebf.plotting.plot_feature_patches, imgs, gpos, gf, [0], None, patch=16)
        _rejects(ebf.plotting.recognition_stepper, image, pos, run, ["a"], 0)
    finally:
        plt.close("all")


# --------------------------------------------------------------------------------------------
# the data generators
# --------------------------------------------------------------------------------------------

@settings(fuzz, max_examples=max(5, FUZZ_EXAMPLES // 3))
@given(R_=st.integers(0, 3), V=st.integers(2, 5), seed=st.integers(0, 2 ** 31),
       shown=st.lists(st.integers(0, 40), min_size=1, max_size=4, unique=True))
def test_naive_bayes_generator(R_, V, seed, shown):
    rng = np.random.default_rng(seed)
    prior, lik = naive_bayes.random_models(R_, rng, n_values=V, n_features=3)
    assert prior.shape == (R_, 2) and lik.shape == (R_, 3, 2, V)
    assert np.allclose(prior.sum(-1), 1) and np.allclose(lik.sum(-1), 1)
    shown = sorted(shown)
    if R_:
        c = naive_bayes.sample_counts(lik, shown, rng)
        assert np.all(c.sum(-1) == np.array(shown)) and np.all(np.diff(c, axis=-2) >= 0)
        x, z = naive_bayes.sample_items(prior, lik, 3, rng)
        assert x.shape == (R_, 3) and z.shape == (R_, 3, 3) and z.max() < V
        hits = naive_bayes.accuracy_hits([("IDM", "idm", None)], shown, R_, rng, 2)
        assert hits["IDM"].shape == (len(shown), 2 * R_)
    res = naive_bayes.accuracy_curves([("ML", "ml", None)], shown, max(R_, 1), rng, items_per_model=2, workers=1)
    acc, se = res["ML"]
    assert np.all((0 <= acc) & (acc <= 1)) and np.all(se >= 0)
    _rejects(naive_bayes.random_models, -1, rng)
    _rejects(naive_bayes.random_models, 2, None)
    _rejects(naive_bayes.random_models, 2, rng, max_entropy_ratio=0.1)
    _rejects(naive_bayes.sample_counts, np.array([[0.5, 0.6]]), shown, rng)
    _rejects(naive_bayes.sample_counts, np.array([[0.5, 0.5]]), [3, 1], rng)
    _rejects(naive_bayes.sample_items, prior, lik[:, :, :1], 2, rng)
    _rejects(naive_bayes.accuracy_hits, [("IDM", "bayes", None)], shown, 1, rng)
    _rejects(naive_bayes.accuracy_curves, "idm", shown, 1, rng, workers=1)
    _rejects(naive_bayes.accuracy_curves, [("ML", "ml", None)], shown, 0, rng, workers=1)


@settings(fuzz, max_examples=max(2, FUZZ_EXAMPLES // 8))
@given(seed=st.integers(0, 2 ** 31), label=st.integers(0, 9))
def test_sensorimotor_generator(seed, label):
    rng = np.random.default_rng(seed)
    img = sensorimotor.render_image(label, rng, size=32)
    assert img.shape == (32, 32) and 0 <= img.min() and img.max() <= 1
    bank = sensorimotor.filter_bank(32)
    assert bank.shape == (8, 32, 32) and np.all(np.isfinite(bank))
    ds = sensorimotor.generate(1, seed=seed % 1000, size=48, patch=16, stride=4, n_features=5, n_actions=4,
                               codebook_samples=60, kmeans_iter=3)
    assert isinstance(ds, ebf.recognition.RecognitionData) and ds.n_images == 10 and ds.n_actions == 4
    blocks = np.ones((1, 9, 12, 12))
    d = sensorimotor.descriptors_at(blocks, np.array([[16, 16]]), patch=16, block=4)
    assert d.shape == (1, 1, 36) and np.all(np.isfinite(d))
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "d.npz")
        sensorimotor.save(ds, path)
        again = sensorimotor.load(path)
        assert np.array_equal(again.grid_features, ds.grid_features) and again.class_names == ds.class_names
        _rejects(sensorimotor.save, {"labels": 1}, path)
    _rejects(sensorimotor.render_image, 10, rng)
    _rejects(sensorimotor.render_image, True, rng)
    _rejects(sensorimotor.render_image, 1, None)
    _rejects(sensorimotor.render_image, 1, rng, size=0)
    _rejects(sensorimotor.filter_bank, 32, wavelengths=(1.0,))
    _rejects(sensorimotor.filter_bank, 32, wavelengths=(np.nan,))
    _rejects(sensorimotor.filter_bank, -3)
    _rejects(sensorimotor.descriptors_at, blocks, np.array([[15, 16]]), patch=16, block=4)
    _rejects(sensorimotor.descriptors_at, blocks, np.array([[4, 16]]), patch=16, block=4)  # patch leaves the image
    _rejects(sensorimotor.descriptors_at, np.full((1, 9, 12, 12), np.nan), np.array([[16, 16]]), patch=16, block=4)
    _rejects(sensorimotor.generate, 0)
    _rejects(sensorimotor.generate, 1, size=20, patch=32)
    _rejects(sensorimotor.generate, 1, codebook_samples=3)
