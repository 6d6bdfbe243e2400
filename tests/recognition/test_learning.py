"""Belief functions from data (Sect. 5.4): closed forms, LP optimality, the Fig. 5.5 claims."""

from fractions import Fraction as Fr

import numpy as np
import pytest
from scipy.optimize import linprog

import ebf


FIG55 = np.array([3, 2, 0])  # Fig. 5.5: P* = (0.4, 0.4, 0.2), n = (3, 2, 0)


def test_ml_laplace_idm_closed_forms_exact():
    n = np.array([3, 2, 0])
    assert ebf.recognition.ml_estimate("abc", n).to_dict() == {1: Fr(3, 5), 2: Fr(2, 5)}
    lap = ebf.recognition.laplace("abc", n, s=1)
    assert [lap[x] for x in "abc"] == [Fr(4, 8), Fr(3, 8), Fr(1, 8)]  # (n_i + 1)/(n + 3)
    m = ebf.recognition.idm("abc", n, s=1)
    assert m["a"] == Fr(3, 6) and m["b"] == Fr(2, 6) and m["abc"] == Fr(1, 6)
    # bel/pl of singletons are Walley's bounds (5.21)-(5.22)
    assert m.bel("c") == 0 and m.pl("c") == Fr(1, 6) and m.pl("a") == Fr(4, 6)
    with pytest.raises(ebf.EBFError, match="at least one observation"):
        ebf.recognition.ml_estimate("abc", [0, 0, 0])
    assert ebf.recognition.idm("abc", [0, 0, 0]).is_vacuous


def test_goodman_intervals_contain_frequencies_and_shrink():
    n = np.array([30, 20, 0, 50])
    lo, up = ebf.recognition.goodman_intervals(n, 0.05)
    f = n / n.sum()
    assert np.all(lo <= f) and np.all(f <= up)
    lo2, up2 = ebf.recognition.goodman_intervals(10 * n, 0.05)
    assert np.all(up2 - lo2 < up - lo)
    # the thesis' reading (order 1 - alpha) gives narrower intervals than Goodman's 1 - alpha/d
    lot, upt = ebf.recognition.goodman_intervals(n, 0.05, quantile="thesis")
    assert np.all(upt - lot < up - lo)
    assert ebf.recognition.goodman_intervals([0, 0], 0.5)[1].tolist() == [1.0, 1.0]
    with pytest.raises(ebf.EBFError, match="quantile"):
        ebf.recognition.goodman_intervals(n, 0.05, quantile="bonferroni")


def _bel_dense(m):
    return m.to_dense("bel")


@pytest.mark.parametrize("counts", [[3, 2, 0], [5, 1, 1, 0], [2, 2, 2, 1, 0]])
def test_belmax_is_valid_and_optimal(counts):
    d = len(counts)
    frame = ebf.Frame("abcdef"[:d])
    m = ebf.recognition.belmax(frame, counts, alpha=0.5)
    assert m.is_normalized and abs(sum(m.masses) - 1) < 1e-12
    lo, up = ebf.recognition.goodman_intervals(np.array(counts), 0.5)
    Plow = ebf.recognition.lower_probabilities(lo, up)
    bel = _bel_dense(m)
    assert np.all(bel[1:-1] <= Plow[1:-1] + 1e-9)  # (5.31)
    # optimality against an independent formulation: variables b(X), constraints b ≤ P⁻ and
    # Möbius(b) ≥ 0, maximize Σ b
    size = 1 << d
    mob = np.zeros((size, size))
    for A in range(size):
        for B in range(size):
            if B & ~A == 0:
                mob[A, B] = (-1) ** bin(A ^ B).count("1")
    ub = np.concatenate((Plow[:-1], [1.0]))
    res = linprog(-np.ones(size), A_ub=-mob, b_ub=np.zeros(size), bounds=list(zip([0.0] * size, ub)),
                  A_eq=np.eye(size)[[0, size - 1]], b_eq=[0.0, 1.0], method="highs")
    assert res.status == 0
    assert abs(bel.sum() - (-res.fun)) < 1e-8


def test_belmax_ordered_equals_lp_restricted_to_intervals():
    counts = np.array([4, 1, 3, 0, 2])
    d = counts.size
    frame = ebf.Frame("abcde")
    star = ebf.recognition.belmax_ordered(frame, counts, alpha=0.3)
    lo, up = ebf.recognition.goodman_intervals(counts, 0.3)
    Plow = ebf.recognition.lower_probabilities(lo, up)
    intervals = [sum(1 << j for j in range(i, k + 1)) for i in range(d) for k in range(i, d)]
    X = np.arange(1, (1 << d) - 1)
    sub = np.array([[(A & ~x) == 0 for A in intervals] for x in X], dtype=float)
    cost = -np.array([2.0 ** (d - bin(A).count("1")) for A in intervals])
    res = linprog(cost, A_ub=sub, b_ub=Plow[X], A_eq=np.ones((1, len(intervals))), b_eq=[1.0], bounds=(0, None), method="highs")
    lp = ebf.MassFunction.from_arrays(frame, intervals, np.where(np.abs(res.x) < 1e-10, 0, res.x), normalize=True)
    assert star.isclose(lp, atol=1e-8)


def test_isopignistic_consonant_is_isopignistic_exactly():
    P = [Fr(1, 2), Fr(1, 3), Fr(1, 6)]
    m = ebf.recognition.isopignistic_consonant("abc", P)
    assert m.is_consonant and m.exact
    assert list(ebf.pignistic(m).values()) == P
    # poss(x_i) = Σ_k min(P_i, P_k): (1, 5/6, 1/2)
    assert [m.pl(x) for x in "abc"] == [1, Fr(5, 6), Fr(1, 2)]


def test_mcd_approx_dominates_mcd():
    for counts in ([3, 2, 0], [1, 0, 4, 2], [6, 6, 1, 0, 2]):
        frame = ebf.Frame("abcde"[: len(counts)])
        exact, approx = ebf.recognition.mcd(frame, counts, 0.5), ebf.recognition.mcd_approx(frame, counts, 0.5)
        for x in frame:
            assert approx.pl(x) >= exact.pl(x) - 1e-9  # (5.42) is an upper bound of (5.41)
        assert exact.is_consonant and approx.is_consonant


def test_fig_5_5_claims_hold_with_goodmans_quantile():
    F = ebf.Frame("abc")
    idm = ebf.recognition.idm(F, FIG55)
    assert idm["abc"] == Fr(1, 6)
    bm = ebf.recognition.belmax(F, FIG55, alpha=0.5)
    assert bm["abc"] > idm["abc"] and bm["ab"] > 0.01
    assert ebf.recognition.belmax_ordered(F, FIG55, alpha=0.5).isclose(bm, atol=1e-8)
    for m in (ebf.recognition.mcd(F, FIG55, 0.5), ebf.recognition.mcd_approx(F, FIG55, 0.5)):
        assert all(m[x] < 1e-12 for x in "abc")
    assert ebf.recognition.mcd(F, FIG55, 0.05).is_vacuous and ebf.recognition.mcd_approx(F, FIG55, 0.05).is_vacuous


def test_fig_5_5_belmax_claim_fails_with_the_thesis_quantile():
    """With order 1 − α (the thesis text) BelMax puts *less* on Θ than IDM: the claim breaks."""
    F = ebf.Frame("abc")
    bm = ebf.recognition.belmax(F, FIG55, alpha=0.5, quantile="thesis")
    assert bm["abc"] < Fr(1, 6)


@pytest.mark.parametrize("method", ["ml", "laplace", "idm", "belmax_ordered", "mcd_approx"])
def test_singleton_plausibilities_match_mass_functions(method):
    counts = np.array([5, 0, 2, 7, 1, 1])
    frame = ebf.Frame("abcdef")
    build = {"ml": ebf.recognition.ml_estimate, "laplace": ebf.recognition.laplace, "idm": ebf.recognition.idm,
             "belmax_ordered": lambda f, c: ebf.recognition.belmax_ordered(f, c, 0.5),
             "mcd_approx": lambda f, c: ebf.recognition.mcd_approx(f, c, 0.5)}[method]
    m = build(frame, counts)
    pl = ebf.recognition.singleton_plausibilities(method, counts, alpha=0.5)
    assert np.allclose(pl, [float(m.pl(x)) for x in frame], atol=1e-12)


def test_large_frame_ordered_methods():
    rng = np.random.default_rng(5)
    counts = rng.integers(0, 5, size=100)
    m = ebf.recognition.belmax_ordered(ebf.Frame(range(100)), counts, alpha=0.5)
    assert len(m) <= 100 * 101 // 2 and abs(sum(m.masses) - 1) < 1e-12
    pl = ebf.recognition.singleton_plausibilities("belmax_ordered", counts, alpha=0.5)
    assert np.allclose(pl[:5], [m.pl([x]) for x in range(5)], atol=1e-12)
    assert np.all(ebf.recognition.singleton_plausibilities("mcd_approx", counts, 0.5) <= 1)


@pytest.mark.parametrize("method", ["ml", "laplace", "idm", "belmax_ordered", "mcd_approx"])
def test_singleton_plausibilities_batched_equal_row_by_row(method):
    rng = np.random.default_rng(11)
    counts = rng.integers(0, 6, size=(3, 4, 7))
    counts[0, 0] = 0  # an empty row
    batch = ebf.recognition.singleton_plausibilities(method, counts, alpha=0.5, empty="uniform")
    for idx in np.ndindex(3, 4):
        row = counts[idx]
        if method == "ml" and row.sum() == 0:
            assert np.allclose(batch[idx], 1 / 7)
            continue
        assert np.allclose(batch[idx], ebf.recognition.singleton_plausibilities(method, row, alpha=0.5), atol=1e-12)
    lo, up = ebf.recognition.goodman_intervals(counts, 0.5)
    assert np.allclose(lo[1, 2], ebf.recognition.goodman_intervals(counts[1, 2], 0.5)[0])
    with pytest.raises(ebf.EBFError, match="empty"):
        ebf.recognition.singleton_plausibilities("ml", counts)


def test_belmax_ordered_plausibility_closed_form_on_random_counts():
    """pl(x_j) = 1 − P⁻(before j) − P⁻(after j), the telescoped (5.34), against the mass function."""
    rng = np.random.default_rng(12)
    for _ in range(40):
        d = int(rng.integers(1, 9))
        counts = rng.integers(0, 6, d) * (rng.random(d) < 0.7)
        alpha = float(rng.choice([0.05, 0.3, 0.5]))
        m = ebf.recognition.belmax_ordered(ebf.Frame(range(d)), counts, alpha=alpha)
        pl = ebf.recognition.singleton_plausibilities("belmax_ordered", counts, alpha=alpha)
        assert np.allclose(pl, [m.pl([x]) for x in range(d)], atol=1e-9)
        assert np.all(m.masses >= 0)


def test_isopignistic_consonant_reads_a_mapping_by_its_keys():
    """Issue 11: the keys were ignored and the values taken in dict order ("a" got 0.7)."""
    m = ebf.recognition.isopignistic_consonant("abc", {"c": 0.7, "a": 0.2, "b": 0.1})
    betp = ebf.pignistic_vector(m).astype(float)
    assert np.allclose(betp, [0.2, 0.1, 0.7])
    exact = ebf.recognition.isopignistic_consonant("abc", {"c": Fr(7, 10), "a": Fr(1, 5), "b": Fr(1, 10)})
    assert list(ebf.pignistic_vector(exact)) == [Fr(1, 5), Fr(1, 10), Fr(7, 10)]
    with pytest.raises(ebf.SubsetError):
        ebf.recognition.isopignistic_consonant("abc", {"d": 1.0})


def test_isopignistic_consonant_is_normalized_for_random_float_distributions():
    """Issue 11: the top possibility rounded to 1 ± 1 ulp: MassError or m(∅) = 1.1e-16 for ~1/3 of inputs."""
    rng = np.random.default_rng(0)
    for _ in range(300):
        d = int(rng.integers(2, 8))
        p = rng.dirichlet(np.ones(d))
        m = ebf.recognition.isopignistic_consonant(ebf.Frame(range(d)), p)
        assert 0 not in m.masks.tolist()  # no mass on ∅
        assert np.allclose(ebf.pignistic_vector(m).astype(float), p, atol=1e-12)
        assert ebf.recognition.possibility_of(p).max() == 1.0


def test_isopignistic_consonant_rejects_non_distributions():
    for bad in ([0.5, 0.6, 0.1], [np.nan, 0.5, 0.5], [-0.1, 0.6, 0.5], ["a", "b", "c"], [0.5, 0.5]):
        with pytest.raises(ebf.MassError):
            ebf.recognition.isopignistic_consonant("abc", bad)
