"""Evidential grid maps (ebf.gridmap): every vectorised rule against ebf's general rule per cell."""

import numpy as np
import pytest

import ebf


RNG_SEED = 404


def random_cells(rng, n, normalized=False, dogmatic_frac=0.0):
    """Random cells from a Dirichlet, with some exact zeros to hit the edge cases."""
    m = rng.dirichlet([0.7, 0.7, 0.7, 0.7], size=n)
    zero = rng.random((n, 4)) < 0.15
    zero[:, ebf.slam.THETA] &= rng.random(n) < dogmatic_frac  # keep Θ unless asked for dogmatic cells
    m = np.where(zero, 0.0, m)
    if normalized:
        m[:, ebf.slam.EMPTY] = 0.0
    m[m.sum(1) == 0, ebf.slam.THETA] = 1.0
    return m / m.sum(1, keepdims=True)


def per_cell(rule, m1, m2):
    return np.array([ebf.slam.cell_from_mass_function(rule(ebf.slam.cell_to_mass_function(a), ebf.slam.cell_to_mass_function(b)))
                     for a, b in zip(m1, m2)])


@pytest.mark.parametrize("rule, vec, normalized", [
    (ebf.conjunctive, ebf.slam.conjunctive_cells, False),
    (ebf.dempster, ebf.slam.dempster_cells, True),
    (ebf.yager, ebf.slam.yager_cells, False),
    (ebf.dubois_prade, ebf.slam.dubois_prade_cells, True),
    (ebf.cautious, ebf.slam.cautious_cells, False),
])
def test_vectorised_rule_equals_general_rule(rule, vec, normalized):
    rng = np.random.default_rng(RNG_SEED)
    m1, m2 = random_cells(rng, 300, normalized), random_cells(rng, 300, normalized)
    if rule is ebf.dempster:  # Dempster on unnormalized inputs too, where no total conflict occurs
        m1 = random_cells(rng, 300, False)
    got = vec(m1, m2)
    want = per_cell(rule, m1, m2)
    np.testing.assert_allclose(got, want, atol=1e-12)
    np.testing.assert_allclose(got.sum(-1), 1.0, atol=1e-12)
    assert got.min() >= 0


def test_yager_equals_dubois_prade_on_the_binary_frame():
    rng = np.random.default_rng(1)
    m1, m2 = random_cells(rng, 200, True), random_cells(rng, 200, True)
    np.testing.assert_allclose(per_cell(ebf.yager, m1, m2), per_cell(ebf.dubois_prade, m1, m2), atol=1e-14)
    np.testing.assert_array_equal(ebf.slam.combine_cells(m1, m2, "dubois_prade"), ebf.slam.yager_cells(m1, m2))


def test_dubois_prade_refuses_unnormalized_cells():
    m = np.array([[0.2, 0.3, 0.1, 0.4]])
    with pytest.raises(ebf.MassError, match="normalized"):
        ebf.slam.dubois_prade_cells(m, m)


def test_bayesian_update_is_pignistic_then_dempster():
    rng = np.random.default_rng(2)
    m1, m2 = random_cells(rng, 200, False), random_cells(rng, 200, False)
    want = []
    for a, b in zip(m1, m2):
        pa = ebf.pignistic(ebf.slam.cell_to_mass_function(a))
        pb = ebf.pignistic(ebf.slam.cell_to_mass_function(b))
        want.append(ebf.slam.cell_from_mass_function(ebf.dempster(ebf.MassFunction.bayesian(ebf.slam.FRAME, pa),
                                                           ebf.MassFunction.bayesian(ebf.slam.FRAME, pb))))
    got = ebf.slam.bayesian_cells(m1, m2)
    np.testing.assert_allclose(got, np.array(want), atol=1e-12)
    assert np.all(got[:, [ebf.slam.EMPTY, ebf.slam.THETA]] == 0)  # Bayesian cells carry no ignorance, no conflict


def test_cautious_edge_cases_do_not_fail():
    # weights equal to 1 (m(o) = 0), vacuous cells, conflicting cells, nearly dogmatic cells, and
    # cells where w = m(Θ)/q(o) sits at 1 up to rounding: all must give valid masses
    cells = np.array([
        [0.0, 0.0, 0.0, 1.0],
        [0.0, 0.0, 0.6, 0.4],
        [0.3, 0.0, 0.0, 0.7],
        [0.0, 1e-17, 0.5, 0.5 - 1e-17],
        [0.0, 0.5, 0.5 - 1e-300, 1e-300],
        [0.9, 0.05, 0.04, 0.01],
    ])
    for other in cells:
        got = ebf.slam.cautious_cells(cells, np.broadcast_to(other, cells.shape))
        assert np.all(np.isfinite(got)) and got.min() >= 0
        np.testing.assert_allclose(got.sum(-1), 1.0, atol=1e-12)
    # idempotence, the defining property of the cautious rule
    np.testing.assert_allclose(ebf.slam.cautious_cells(cells, cells), cells, atol=1e-12)
    # against the general rule on the same edge cases (ebf.cautious works in weight space too)
    for other in cells[:3]:
        want = per_cell(ebf.cautious, cells[:4], np.broadcast_to(other, (4, 4)))
        np.testing.assert_allclose(ebf.slam.cautious_cells(cells[:4], np.broadcast_to(other, (4, 4))), want, atol=1e-12)
    # the vacuous cell is neutral for separable cells (all weights <= 1, e.g. simple cells), but not
    # for a cell with both {o} and {¬o} focal: its w(∅) > 1 is cut to 1 and conflict appears
    vac = ebf.slam.vacuous_map(3)
    simple = np.array([[0, 0.3, 0, 0.7], [0, 0, 0.6, 0.4], [0.2, 0.3, 0, 0.5]])
    np.testing.assert_allclose(ebf.slam.cautious_cells(simple, vac), simple, atol=1e-12)
    both = np.array([[0, 0.5, 0.4, 0.1]])
    got = ebf.slam.cautious_cells(both, ebf.slam.vacuous_map(1))
    np.testing.assert_allclose(got, per_cell(ebf.cautious, both, ebf.slam.vacuous_map(1)), atol=1e-12)
    # W = (1, 1/6, 1/5): m(Θ) = 1/30, m(o) = 1/6, m(¬o) = 2/15, m(∅) = 2/3
    np.testing.assert_allclose(got, [[2 / 3, 1 / 6, 2 / 15, 1 / 30]], atol=1e-12)


def test_cautious_refuses_dogmatic_cells_with_a_message():
    with pytest.raises(ebf.DogmaticError, match="non-dogmatic"):
        ebf.slam.cautious_cells(np.array([[0, 0.5, 0.5, 0]]), ebf.slam.vacuous_map(1))


def test_dempster_total_conflict():
    a, b = np.array([[0, 1.0, 0, 0]]), np.array([[0, 0, 1.0, 0]])
    with pytest.raises(ebf.TotalConflictError):
        ebf.slam.dempster_cells(a, b)
    np.testing.assert_array_equal(ebf.slam.dempster_cells(a, b, on_total_conflict="vacuous"), ebf.slam.vacuous_map(1))
    np.testing.assert_array_equal(ebf.slam.conjunctive_cells(a, b), [[1.0, 0, 0, 0]])


def test_vacuous_prior_and_views():
    m = ebf.slam.vacuous_map((3, 5))
    assert m.shape == (3, 5, 4) and np.all(m[..., ebf.slam.THETA] == 1)
    np.testing.assert_array_equal(ebf.slam.pignistic_occupancy(m), 0.5)
    np.testing.assert_array_equal(ebf.slam.map_to_rgb(m), np.broadcast_to([0, 0, 1.0], (3, 5, 3)))
    rng = np.random.default_rng(3)
    cells = random_cells(rng, 100)
    n = ebf.slam.normalized_cells(cells)
    for c, nc in zip(cells, n):
        mf = ebf.slam.cell_to_mass_function(c)
        np.testing.assert_allclose(nc, ebf.slam.cell_from_mass_function(mf.normalize()), atol=1e-12)
        assert ebf.slam.pignistic_occupancy(c[None])[0] == pytest.approx(ebf.pignistic(mf)["o"], abs=1e-12)
    rgb = ebf.slam.map_to_rgb(cells)
    np.testing.assert_allclose(rgb.sum(-1), 1 - cells[:, ebf.slam.EMPTY], atol=1e-12)  # black = conflict
    np.testing.assert_array_equal(ebf.slam.map_to_rgb(np.array([[1.0, 0, 0, 0]])), [[0, 0, 0]])
    # conjunctive then normalize equals Dempster (why both rules localize identically, Sect. 4.5)
    c2 = random_cells(rng, 100)
    np.testing.assert_allclose(ebf.slam.normalized_cells(ebf.slam.conjunctive_cells(cells, c2)),
                               ebf.slam.dempster_cells(ebf.slam.normalized_cells(cells), c2), atol=1e-12)


def test_bad_input_messages():
    with pytest.raises(ebf.MassError, match="sum to 1"):
        ebf.slam.check_cells([[0.5, 0.5, 0.5, 0.0]])
    with pytest.raises(ebf.ShapeError, match="length 4"):
        ebf.slam.check_cells(np.zeros((2, 3)))
    with pytest.raises(ebf.OptionError, match="unknown rule='average'"):
        ebf.slam.combine_cells(ebf.slam.vacuous_map(1), ebf.slam.vacuous_map(1), "average")
    with pytest.raises(ebf.ShapeError, match="shape"):
        ebf.slam.GridSpec((0, 3), 0.1)


def test_grid_spec_geometry():
    g = ebf.slam.GridSpec((4, 6), 0.5, origin=(-1.0, 2.0))
    r, c = g.cell_of(np.array([[-1.0, 2.0], [1.74, 3.9]]))
    np.testing.assert_array_equal(r, [0, 3])
    np.testing.assert_array_equal(c, [0, 5])
    x, y = g.centers()
    assert x[0, 0] == -0.75 and y[0, 0] == 2.25 and x.shape == (4, 6)
    assert g.extent == (-1.0, 2.0, 2.0, 4.0)


def test_repeated_updates_stay_normalized_and_conjunctive_matches_dempster():
    """Many conflicting updates: Dempster's rule keeps its cells summing to 1 (dividing by 1 − m(∅)
    would amplify rounding at every step), and the normalized conjunctive cell equals Dempster's
    even when m(∅) is within rounding of 1 (the SLAM maps of thesis footnote 6)."""
    d = c = np.array([[0.0, 0.9, 0.05, 0.05]])
    evidence = np.array([[0.0, 0.3, 0.5, 0.2], [0.0, 0.6, 0.2, 0.2], [0.0, 0.05, 0.75, 0.2]])
    for i in range(300):
        d = ebf.slam.dempster_cells(d, evidence[i % 3][None])
        c = ebf.slam.conjunctive_cells(c, evidence[i % 3][None])
        assert abs(d.sum() - 1) < 1e-13
    assert 0 < c[0, 1:].sum() < 1e-30 and 1 - c[0, ebf.slam.EMPTY] < 1e-15   # 1 − m(∅) is all rounding, the masses are not
    np.testing.assert_allclose(ebf.slam.normalized_cells(c), d, rtol=1e-10, atol=0)


# -- issue 11: no silent wrong answer from bad cells --------------------------------------------------

BAD_CELLS = {
    "NaN": [[0.0, np.nan, 0.5, 0.5]],
    "sum 2": [[0.0, 1.0, 0.5, 0.5]],
    "negative": [[0.0, -0.5, 0.5, 1.0]],
    "inf": [[0.0, np.inf, 0.0, 0.0]],
}


@pytest.mark.parametrize("kind", sorted(BAD_CELLS))
@pytest.mark.parametrize("rule", ebf.slam.RULES)
def test_combine_cells_refuses_invalid_cells(kind, rule):
    """Issue 11: combine_cells accepted NaN cells and cells summing to 2 (check_cells was not called)."""
    bad, good = np.array(BAD_CELLS[kind]), ebf.slam.vacuous_map(1)
    for args in ((bad, good), (good, bad)):
        with pytest.raises(ebf.MassError):
            ebf.slam.combine_cells(*args, rule)
        with pytest.raises(ebf.MassError):
            ebf.slam.combine_channels(tuple(args[0].T), tuple(args[1].T), rule)


@pytest.mark.parametrize("fn", [ebf.slam.normalized_cells, ebf.slam.pignistic_occupancy, ebf.slam.pignistic_cells,
                                ebf.slam.plausibility_cells, ebf.slam.map_to_rgb])
def test_views_refuse_invalid_cells(fn):
    for bad in BAD_CELLS.values():
        with pytest.raises(ebf.MassError):
            fn(np.array(bad))
    with pytest.raises(ebf.ShapeError):
        fn(np.array([["a", "b", "c", "d"]]))
    with pytest.raises(ebf.MassError):
        ebf.slam.normalize_channels(tuple(np.array(BAD_CELLS["sum 2"]).T), "vacuous")


def test_options_and_shapes_are_named_errors():
    m = ebf.slam.vacuous_map(2)
    with pytest.raises(ebf.OptionError):
        ebf.slam.normalized_cells(m, "ignore")
    with pytest.raises(ebf.OptionError):
        ebf.slam.combine_channels(tuple(m.T), tuple(m.T), "mean")
    with pytest.raises(ebf.ShapeError, match="broadcast"):
        ebf.slam.combine_cells(ebf.slam.vacuous_map(3), m)
    with pytest.raises(ebf.ShapeError):
        ebf.slam.combine_cells(m > 0, m)                      # booleans are not masses
    with pytest.raises(ebf.FrameMismatchError):
        ebf.slam.cell_from_mass_function(ebf.MassFunction.vacuous(ebf.Frame("ab")))
    with pytest.raises(ebf.MassError, match="normalized"):
        ebf.slam.combine_cells([[0.2, 0.3, 0.1, 0.4]], m[:1], "dubois_prade")   # was silently Yager's rule


def test_dempster_on_underflowing_products_is_not_a_total_conflict():
    """Inputs whose m(∅) is within rounding of 1: the conjunctive products underflow to 0, which read
    as total conflict; Dempster's rule equals the rule on the normalized inputs, (0, 1, 0, 0) here."""
    a = np.array([[1.0, 1e-200, 0.0, 0.0]])          # sums to 1 in floating point; normalized: m(o) = 1
    b = np.array([[1.0, 0.0, 0.0, 1e-200]])          # normalized: vacuous
    np.testing.assert_array_equal(ebf.slam.dempster_cells(a, b), [[0.0, 1.0, 0.0, 0.0]])
    np.testing.assert_array_equal(ebf.slam.dempster_cells(a, b, "vacuous"), [[0.0, 1.0, 0.0, 0.0]])
    # subnormal 1 − m(∅): normalized by division, not reported as total conflict
    c = np.array([[1.0, 3e-310, 1e-310, 0.0]])
    np.testing.assert_allclose(ebf.slam.normalized_cells(c, "raise"), [[0.0, 0.75, 0.25, 0.0]], rtol=1e-9)
    # a real total conflict still is one
    with pytest.raises(ebf.TotalConflictError):
        ebf.slam.dempster_cells([[0, 1.0, 0, 0]], [[0, 0, 1.0, 0]])


def test_cautious_weight_overflow_is_an_accuracy_error():
    tiny = np.array([[0.0, 0.5, 0.5 - 1e-320, 1e-320]])     # w(∅) = q(o) q(¬o) / m(Θ) overflows
    with pytest.raises(ebf.AccuracyError):
        ebf.slam.cautious_cells(tiny, tiny)


def test_channel_checks_on_columns_of_one_array_and_on_separate_arrays_agree():
    """The channel check has a fast path for the columns of one (..., 4) array (the SLAM filter's
    layout) and a general one; both accept the same valid cells and refuse the same invalid ones."""
    rng = np.random.default_rng(11)
    good = random_cells(rng, 50)
    for m in [good] + [np.vstack([good, bad]) for bad in BAD_CELLS.values()]:
        views = tuple(m[:, i] for i in range(4))                  # columns of one array: fast path
        copies = tuple(np.ascontiguousarray(c) for c in views)     # separate arrays: general path
        outcomes = []
        for chan in (views, copies):
            try:
                outcomes.append(np.stack(ebf.slam.normalize_channels(chan, "vacuous"), -1))
            except ebf.EBFError as err:
                outcomes.append(type(err))
        if isinstance(outcomes[0], type):
            assert outcomes[0] is outcomes[1] is ebf.MassError
        else:
            np.testing.assert_array_equal(outcomes[0], outcomes[1])
    # a reversed or shifted set of columns is not mistaken for the (..., 4) layout
    m = np.vstack([good, BAD_CELLS["negative"]])
    with pytest.raises(ebf.MassError):
        ebf.slam.combine_channels(tuple(m[:, i] for i in (3, 2, 1, 0)), tuple(good[:1].T), "conjunctive")


def test_trusted_channels_skip_the_check_and_give_the_same_result():
    """check=False is for maps the caller built itself: same result on valid cells, no check."""
    rng = np.random.default_rng(12)
    a, b = random_cells(rng, 40), random_cells(rng, 40)
    ca, cb = tuple(a.T), tuple(b.T)
    for rule in ("conjunctive", "dempster", "cautious"):
        want = np.stack(ebf.slam.combine_channels(ca, cb, rule), -1)
        for check in ((False, True), (True, False), False):
            np.testing.assert_array_equal(np.stack(ebf.slam.combine_channels(ca, cb, rule, check=check), -1), want)
    np.testing.assert_array_equal(np.stack(ebf.slam.normalize_channels(ca, "vacuous", check=False), -1),
                                  ebf.slam.normalized_cells(a))
    bad = tuple(np.array(BAD_CELLS["sum 2"]).T)
    with pytest.raises(ebf.MassError):                      # the checked side is still checked
        ebf.slam.combine_channels(tuple(x[:1] for x in ca), bad, "conjunctive", check=(False, True))
    with pytest.raises(ebf.ShapeError):
        ebf.slam.combine_channels(ca, tuple(x[:3] for x in cb), "conjunctive", check=False)
