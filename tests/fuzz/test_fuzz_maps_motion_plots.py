"""Fuzz: grid maps, motion model, cone geometry and the plot helpers (Chapter 4 maps, Chapter 2 figures).

Valid random cells (masses from 1e-300 to 1, exact zeros, unnormalized and dogmatic cells): every
vectorised rule agrees with ebf's general rule on the cells as MassFunctions
(:func:`ebf.slam.cell_to_mass_function`), or both raise the same error class, and every result
is a valid cell. Invalid input (NaN, inf, negative masses, sums of 2, wrong shapes and dtypes,
strings, bools, unknown options, wrong types) gives an ``ebf.EBFError`` subclass, never another
exception or NaN. Motion: g (Eq. 4.24) turns then drives, samples without noise are g, the
density is a positive finite Gaussian; cones: every returned cell lies inside its cone and the
grid, sorted by distance. Plots (Agg backend) draw the values they are given.
"""

from __future__ import annotations

import importlib
import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from conftest import FUZZ_EXAMPLES, assert_no_nan, call_rejecting, fuzz  # noqa: E402
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from strategies import mass_functions  # noqa: E402

import ebf  # noqa: E402
from ebf import plotting, slam  # noqa: E402

COVERS = {
    # ebf.slam.gridmap
    "ebf.slam.GridSpec", "ebf.slam.vacuous_map", "ebf.slam.bayesian_prior_map", "ebf.slam.check_cells",
    "ebf.slam.cell_from_mass_function", "ebf.slam.cell_to_mass_function", "ebf.slam.combine_cells",
    "ebf.slam.combine_channels", "ebf.slam.conjunctive_cells", "ebf.slam.dempster_cells", "ebf.slam.yager_cells",
    "ebf.slam.dubois_prade_cells", "ebf.slam.cautious_cells", "ebf.slam.bayesian_cells", "ebf.slam.normalized_cells",
    "ebf.slam.normalize_channels", "ebf.slam.pignistic_occupancy", "ebf.slam.pignistic_cells",
    "ebf.slam.plausibility_cells", "ebf.slam.map_to_rgb",
    # ebf.slam.motion
    "ebf.slam.MotionModel", "ebf.slam.motion_g", "ebf.slam.sample_motion", "ebf.slam.sample_motion_sequence", "ebf.slam.sample_paths",
    "ebf.slam.motion_density", "ebf.slam.wrap_angle",
    # ebf.slam.cones
    "ebf.slam.Cones", "ebf.slam.ConeGeometry", "ebf.slam.eight_sonar_mounts", "ebf.slam.checked_mounts",
    "ebf.slam.candidate_widths", "ebf.slam.candidate_table", "ebf.slam.CandidateTable", "ebf.slam.cone_geometry", "ebf.slam.cone_rows", "ebf.slam.sonar_cones",
    # ebf.plotting.slam
    "ebf.plotting.plot_map_components", "ebf.plotting.plot_rgb_map", "ebf.plotting.plot_occupancy",
    # ebf.plotting.belief
    "ebf.plotting.subset_label", "ebf.plotting.subsets_by_size", "ebf.plotting.contributing_sets",
    "ebf.plotting.draw_subsets", "ebf.plotting.plot_representations", "ebf.plotting.plot_grouped_bars",
    "ebf.plotting.plot_masses", "ebf.plotting.plot_belief_intervals", "ebf.plotting.format_value",
    "ebf.plotting.html_table", "ebf.plotting.uncertainty_summary", "ebf.plotting.figure_png",
    "ebf.plotting.mass_explorer",
}

MODULES = ("ebf.slam.gridmap", "ebf.slam.motion", "ebf.slam.cones", "ebf.plotting.slam", "ebf.plotting.belief")
E, O, F, T = slam.EMPTY, slam.OCC, slam.FREE, slam.THETA


def test_covers_exactly_the_public_callables_of_these_modules():
    """COVERS is exactly what tests/fuzz/test_fuzz_coverage.py expects from the five modules."""
    from test_fuzz_coverage import public_callables

    ours = set()
    for name in public_callables():
        prefix, _, attr = name.rpartition(".")
        if prefix in ("ebf.slam", "ebf.plotting"):
            obj = getattr(importlib.import_module(prefix), attr)
            if obj.__module__ in MODULES:
                ours.add(name)
    assert ours == COVERS, (sorted(ours - COVERS), sorted(COVERS - ours))


# -- strategies -----------------------------------------------------------------------------------

_MASS = st.one_of(st.just(0.0), st.just(1.0), st.sampled_from([1e-300, 1e-100, 1e-12, 0.5]),
                  st.floats(1e-6, 1.0), st.floats(1e-300, 1.0))


@st.composite
def cell_arrays(draw, n: int | None = None, *, normalized: bool = False, dogmatic: bool = True,
                moderate: bool = False) -> np.ndarray:
    """(n, 4) arrays of valid cells; ``moderate``: masses 0 or in [1e-6, 1] (for oracle comparisons)."""
    n = draw(st.integers(1, 6)) if n is None else n
    mass = st.one_of(st.just(0.0), st.floats(1e-6, 1.0)) if moderate else _MASS
    rows = []
    for _ in range(n):
        w = np.array(draw(st.lists(mass, min_size=4, max_size=4)))
        if normalized:
            w[E] = 0.0
        if not dogmatic and w[T] == 0:
            w[T] = draw(st.floats(1e-6, 1.0) if moderate else st.sampled_from([1e-300, 1e-9, 0.3, 1.0]))
        if w.sum() == 0:
            w[T] = 1.0
        rows.append(w / w.sum())
    return np.array(rows)


def _bad_cells(draw_cells: np.ndarray, kind: str):
    m = draw_cells.copy()
    if kind == "nan":
        m[0, 1] = np.nan
    elif kind == "inf":
        m[0, 2] = np.inf
    elif kind == "negative":
        m[0] = [0.0, -0.5, 0.5, 1.0]
    elif kind == "sum2":
        m[0] = [0.0, 1.0, 0.5, 0.5]
    elif kind == "shape":
        return m[:, :3]
    elif kind == "scalar":
        return 0.5
    elif kind == "string":
        return m.astype(str)
    elif kind == "bool":
        return m > 0
    elif kind == "complex":
        return m + 1j
    elif kind == "ragged":
        return [[0, 0, 0, 1], [0, 1]]
    elif kind == "object":
        return np.array([object()] * 4)
    return m


BAD_KINDS = ["nan", "inf", "negative", "sum2", "shape", "scalar", "string", "bool", "complex", "ragged", "object"]


def _general(rule: str, a: ebf.MassFunction, b: ebf.MassFunction) -> ebf.MassFunction:
    if rule == "bayesian":
        # a cell in total conflict has no pignistic transform; the map treats it as vacuous (normalized_cells)
        pa, pb = (ebf.pignistic(x) if x[0] < 1 else {"o": 0.5, "¬o": 0.5} for x in (a, b))
        return ebf.dempster(ebf.MassFunction.bayesian(slam.FRAME, pa), ebf.MassFunction.bayesian(slam.FRAME, pb))
    return {"conjunctive": ebf.conjunctive, "dempster": ebf.dempster, "yager": ebf.yager,
            "dubois_prade": ebf.dubois_prade, "cautious": ebf.cautious}[rule](a, b)


_NAMED = {"conjunctive": slam.conjunctive_cells, "dempster": slam.dempster_cells, "yager": slam.yager_cells,
          "dubois_prade": slam.dubois_prade_cells, "cautious": slam.cautious_cells, "bayesian": slam.bayesian_cells}


def _assert_valid_cells(m: np.ndarray) -> None:
    assert_no_nan(m)
    assert m.shape[-1] == 4 and m.min() >= 0
    np.testing.assert_allclose(m.sum(-1), 1.0, atol=1e-9)


# -- grid maps: the rules against ebf's general rules ----------------------------------------------

@fuzz
@given(st.sampled_from(slam.RULES), st.data())
def test_rules_agree_with_the_general_rules(rule, data):
    normalized = rule == "dubois_prade"
    m1 = data.draw(cell_arrays(normalized=normalized, moderate=True))
    m2 = data.draw(cell_arrays(len(m1), normalized=normalized, moderate=True))
    want, want_err = [], None
    for a, b in zip(m1, m2):
        try:
            want.append(slam.cell_from_mass_function(_general(rule, slam.cell_to_mass_function(a),
                                                              slam.cell_to_mass_function(b))))
        except ebf.EBFError as err:
            want_err = type(err)
    for fn in (lambda: slam.combine_cells(m1, m2, rule), lambda: _NAMED[rule](m1, m2),
               lambda: np.stack(slam.combine_channels(tuple(m1.T), tuple(m2.T), rule), -1)):
        ok, got = call_rejecting(fn)
        if want_err is not None:
            assert not ok and isinstance(got, want_err), (rule, m1, m2, got)
            continue
        assert ok, (rule, m1, m2, got)
        _assert_valid_cells(got)
        np.testing.assert_allclose(got, np.array(want), atol=1e-9)


@fuzz
@given(st.sampled_from(slam.RULES), st.data())
def test_rules_on_extreme_cells_give_valid_cells_or_a_named_error(rule, data):
    """Masses down to 1e-300 and exact zeros: a valid cell, or TotalConflict/Dogmatic/Accuracy/Mass errors."""
    normalized = rule == "dubois_prade"
    m1 = data.draw(cell_arrays(normalized=normalized))
    m2 = data.draw(cell_arrays(len(m1), normalized=normalized))
    ok, got = call_rejecting(slam.combine_cells, m1, m2, rule)
    if ok:
        _assert_valid_cells(got)
    else:
        assert isinstance(got, (ebf.TotalConflictError, ebf.DogmaticError, ebf.AccuracyError)), got
        if isinstance(got, ebf.DogmaticError):
            assert rule == "cautious" and (np.any(m1[:, T] == 0) or np.any(m2[:, T] == 0))
        if isinstance(got, ebf.TotalConflictError):
            assert rule in ("dempster", "bayesian")


@fuzz
@given(cell_arrays(), st.booleans())
def test_views_agree_with_the_mass_function(m, raise_on_total):
    option = "raise" if raise_on_total else "vacuous"
    checked = slam.check_cells(m)
    assert checked.dtype == float and np.array_equal(checked, m)
    totals = m[:, O] + m[:, F] + m[:, T] == 0
    ok, n = call_rejecting(slam.normalized_cells, m, option)
    assert ok != (raise_on_total and totals.any())
    if not ok:
        return
    _assert_valid_cells(n)
    chan = np.stack(slam.normalize_channels(tuple(m.T), option), -1)
    np.testing.assert_allclose(chan, n, atol=1e-15)
    p = slam.pignistic_occupancy(m, option)
    pc = slam.pignistic_cells(m, option)
    _assert_valid_cells(pc)
    np.testing.assert_array_equal(pc[:, O], p)
    pl_o, pl_f = slam.plausibility_cells(m)
    rgb = slam.map_to_rgb(m)
    assert rgb.shape == (len(m), 3) and rgb.min() >= 0 and rgb.max() <= 1
    for i, cell in enumerate(m):
        mf = slam.cell_to_mass_function(cell)
        np.testing.assert_allclose(slam.cell_from_mass_function(mf), cell, atol=0)
        assert pl_o[i] == pytest.approx(mf.pl("o"), abs=1e-12) and pl_f[i] == pytest.approx(mf.pl(["¬o"]), abs=1e-12)
        if totals[i]:
            np.testing.assert_array_equal(n[i], [0, 0, 0, 1])
            assert p[i] == 0.5
            continue
        if mf[0] < 1 - 1e-6:   # normalize() of the general class needs 1 − m(∅) above rounding
            np.testing.assert_allclose(n[i], slam.cell_from_mass_function(mf.normalize()), atol=1e-9)
            assert p[i] == pytest.approx(ebf.pignistic(mf)["o"], abs=1e-9)


@fuzz
@given(st.one_of(st.integers(0, 5), st.tuples(st.integers(0, 4), st.integers(0, 4))), st.floats(0, 1))
def test_prior_maps_are_valid(shape, p):
    v = slam.vacuous_map(shape)
    b = slam.bayesian_prior_map(shape, p)
    dims = (shape,) if isinstance(shape, int) else shape
    assert v.shape == b.shape == dims + (4,)
    if v.size:
        _assert_valid_cells(v.reshape(-1, 4))
        _assert_valid_cells(b.reshape(-1, 4))
        assert np.all(b[..., O] == p) and np.all(v[..., T] == 1)


@fuzz
@given(cell_arrays(), st.sampled_from(BAD_KINDS), st.sampled_from(slam.RULES), st.integers(0, 1))
def test_invalid_cells_are_refused_everywhere(m, kind, rule, side):
    bad = _bad_cells(m, kind)
    pair = (bad, m) if side == 0 else (m, bad)
    calls = [
        (slam.check_cells, (bad,)), (slam.combine_cells, (*pair, rule)), (_NAMED[rule], pair),
        (slam.normalized_cells, (bad,)), (slam.pignistic_occupancy, (bad,)), (slam.pignistic_cells, (bad,)),
        (slam.plausibility_cells, (bad,)), (slam.map_to_rgb, (bad,)), (slam.cell_to_mass_function, (bad,)),
    ]
    if kind not in ("scalar", "ragged", "object", "shape"):
        arr = np.asarray(bad)
        chan = tuple(arr[..., i] for i in range(4))
        calls += [(slam.combine_channels, ((chan, tuple(m.T))[side], (tuple(m.T), chan)[side], rule)),
                  (slam.normalize_channels, (chan, "vacuous"))]
    for fn, args in calls:
        ok, err = call_rejecting(fn, *args)
        assert not ok, (fn.__name__, kind, err)


@fuzz
@given(cell_arrays(), st.one_of(st.sampled_from(["", "avg", "Dempster", "conjunctive ", "RAISE", "vacuous\n"]),
                                st.integers(-3, 3), st.none(), st.booleans()))
def test_unknown_options_are_option_errors(m, option):
    for fn, args in ((slam.combine_cells, (m, m, option)), (slam.combine_channels, (tuple(m.T), tuple(m.T), option)),
                     (slam.normalized_cells, (m, option)), (slam.dempster_cells, (m, m, option)),
                     (slam.pignistic_occupancy, (m, option)), (slam.normalize_channels, (tuple(m.T), option))):
        if option in slam.RULES or option in ("raise", "vacuous"):
            continue
        ok, err = call_rejecting(fn, *args)
        assert not ok and isinstance(err, ebf.OptionError), (fn.__name__, option, err)


def test_shape_mismatch_and_wrong_types():
    a, b = slam.vacuous_map(3), slam.vacuous_map(2)
    for fn in (slam.combine_cells, slam.conjunctive_cells, slam.cautious_cells):
        assert isinstance(call_rejecting(fn, a, b)[1], ebf.ShapeError)
    assert isinstance(call_rejecting(slam.combine_channels, (0, 0, 0), (0, 0, 0, 1))[1], ebf.ShapeError)
    assert isinstance(call_rejecting(slam.combine_channels, 5, (0, 0, 0, 1))[1], ebf.ShapeError)
    for bad in (3, "m", None, ebf.MassFunction.vacuous(ebf.Frame("ab"))):
        assert not call_rejecting(slam.cell_from_mass_function, bad)[0]
    for shape in (-1, (2, -1), 2.5, "ab", (True, 2), None, (2 ** 20, 2 ** 20)):
        assert not call_rejecting(slam.vacuous_map, shape)[0]
        assert not call_rejecting(slam.bayesian_prior_map, shape)[0]
    for p in (-0.1, 1.5, np.nan, np.inf, "0.5", True, None):
        assert not call_rejecting(slam.bayesian_prior_map, 2, p)[0]


# -- GridSpec ------------------------------------------------------------------------------------------

@fuzz
@given(st.integers(1, 30), st.integers(1, 30), st.floats(1e-3, 10), st.floats(-1e3, 1e3), st.floats(-1e3, 1e3))
def test_grid_spec_cells_contain_their_centres(h, w, res, x0, y0):
    g = slam.GridSpec((h, w), res, (x0, y0))
    assert g.n_cells == h * w and g.shape == (h, w)
    x, y = g.centers()
    r, c = g.cell_of(np.stack((x, y), -1))
    np.testing.assert_array_equal(r, np.arange(h)[:, None] + 0 * c)
    np.testing.assert_array_equal(c, np.arange(w)[None, :] + 0 * r)
    ext = g.extent
    assert ext[0] == x0 and ext[2] == y0 and ext[1] > ext[0] and ext[3] > ext[2]


@fuzz
@given(st.sampled_from([((0, 3), 0.1), ((3,), 0.1), ((2, 2, 2), 0.1), ((2.5, 3), 0.1), (("a", 3), 0.1), ((2, 3), 0.0),
                        ((2, 3), -1.0), ((2, 3), np.nan), ((2, 3), np.inf), ((2, 3), "0.1"), ((2, 3), True),
                        (None, 0.1), (5, 0.1)]), st.sampled_from([(0.0, 0.0), (np.nan, 0.0), (1.0,), "xy", (np.inf, 1)]))
def test_grid_spec_refuses_bad_geometry(spec, origin):
    shape, res = spec
    ok, err = call_rejecting(slam.GridSpec, shape, res, origin)
    assert not ok, (shape, res, origin)
    g = slam.GridSpec((3, 4), 0.5)
    for pts in ([np.nan, 0.0], [1.0], [[1e300, 0.0]], "ab", [True, False]):
        assert not call_rejecting(g.cell_of, pts)[0]


# -- motion ----------------------------------------------------------------------------------------------

_FIN = st.floats(-50, 50)
poses = st.lists(st.tuples(_FIN, _FIN, st.floats(-7, 7)), min_size=1, max_size=5).map(np.array)
controls = st.tuples(st.floats(-2, 2), st.floats(-3, 3)).map(np.array)
dts = st.one_of(st.just(0.0), st.floats(1e-6, 2.0))
models = st.builds(slam.MotionModel, st.floats(0, 0.5), st.floats(0, 0.5), st.floats(0, 0.5))


@fuzz
@given(poses, controls, dts, models, st.integers(0, 2 ** 32 - 1))
def test_motion_identities(x, u, dt, model, seed):
    g = slam.motion_g(x, u, dt)
    assert g.shape == x.shape
    np.testing.assert_allclose(g[:, 2], x[:, 2] + u[1] * dt, atol=1e-12)             # turn by ωΔt (4.24)
    np.testing.assert_allclose(np.hypot(*(g[:, :2] - x[:, :2]).T), abs(u[0]) * dt, atol=1e-9)  # then drive vΔt
    s = slam.sample_motion(x, u, dt, model, np.random.default_rng(seed))
    assert s.shape == x.shape and np.all(np.isfinite(s))
    still = slam.sample_motion(x, u, dt, slam.MotionModel(0, 0, 0), np.random.default_rng(seed))
    np.testing.assert_array_equal(still, g)                                           # no noise: x_t = g
    cov = model.covariance(dt)
    np.testing.assert_allclose(np.diag(cov), np.array([model.sigma_x, model.sigma_y, model.sigma_phi]) ** 2 * dt)
    w = slam.wrap_angle(s[:, 2])
    assert np.all((w >= -np.pi) & (w < np.pi))
    np.testing.assert_allclose(np.cos(w), np.cos(s[:, 2]), atol=1e-9)
    if dt > 0 and min(model.sigma_x, model.sigma_y, model.sigma_phi) > 1e-3:
        d = slam.motion_density(s, x, u, dt, model)
        peak = slam.motion_density(g, x, u, dt, model)
        assert np.all(np.isfinite(d)) and np.all(d >= 0) and np.all(d <= peak * (1 + 1e-12))
    paths = slam.sample_paths(x[0], np.tile(u, (3, 1)), dt, model, 2, np.random.default_rng(seed))
    assert paths.shape == (4, 2, 3) and np.array_equal(paths[0], np.tile(x[0], (2, 1)))
    seq = slam.sample_motion_sequence(np.tile(x[0], (2, 1)), np.tile(u, (3, 1)), dt, model, np.random.default_rng(seed))
    loop, r = np.tile(x[0], (2, 1)), np.random.default_rng(seed)
    for _ in range(3):
        loop = slam.sample_motion(loop, u, dt, model, r)
    assert np.array_equal(seq, loop)


BAD_POSES = [np.array([[np.nan, 0, 0]]), np.array([[0, np.inf, 0]]), np.zeros((2, 2)), np.zeros(0), "pose",
             np.array([[True, False, True]]), np.array([[1j, 0, 0]]), None]
BAD_CONTROLS = [np.zeros((2, 3)), np.zeros(3), np.array([np.nan, 0]), np.array([0, -np.inf]), "u",
                np.array([True, False]), None, np.zeros((4, 2))]
BAD_DTS = [-0.1, np.nan, np.inf, "0.1", None, True, -1e-300]


@fuzz
@given(st.sampled_from(BAD_POSES), st.sampled_from(BAD_CONTROLS), st.sampled_from(BAD_DTS), poses, controls)
def test_motion_refuses_bad_input(bad_x, bad_u, bad_dt, x, u):
    rng = np.random.default_rng(0)
    model = slam.MotionModel()
    x = np.tile(x, (3, 1))[:3]            # three poses: (4, 2) controls must not broadcast against them
    for args in ((bad_x, u, 0.1), (x, bad_u, 0.1), (x, u, bad_dt)):
        for fn, extra in ((slam.motion_g, ()), (slam.sample_motion, (model, rng))):
            ok, err = call_rejecting(fn, *args, *extra)
            assert not ok, (fn.__name__, args, err)
        ok, err = call_rejecting(slam.motion_density, x, *args, model)
        assert not ok, ("motion_density", args, err)
    for bad in (None, 1, "rng", np.random.RandomState(0)):
        assert isinstance(call_rejecting(slam.sample_motion, x, u, 0.1, model, bad)[1], ebf.RandomStateError)
    for bad_model in (None, "model", (0.1, 0.1, 0.1)):
        assert not call_rejecting(slam.sample_motion, x, u, 0.1, bad_model, rng)[0]
        assert not call_rejecting(slam.sample_paths, x[0], np.zeros((2, 2)), 0.1, bad_model, 2, rng)[0]
    for bad_sigma in (-1.0, np.nan, np.inf, "0.1", None, True):
        assert not call_rejecting(slam.MotionModel, bad_sigma)[0]
        assert not call_rejecting(slam.MotionModel, 0.1, 0.1, bad_sigma)[0]
    assert not call_rejecting(model.covariance, bad_dt)[0]
    for n in (0, -1, 2.5, True, "2", None):
        assert not call_rejecting(slam.sample_paths, x[0], np.zeros((2, 2)), 0.1, model, n, rng)[0]
    path_cases = [(bad_x, np.zeros((2, 2))), (x[0], np.zeros((2, 3))), (x[0], np.zeros(2))]
    if np.shape(bad_u) != (4, 2):             # four zero controls are a valid (T, 2) sequence of controls
        path_cases.append((x[0], bad_u))
    for start, us in path_cases:
        assert not call_rejecting(slam.sample_paths, start, us, 0.1, model, 2, rng)[0]
        assert not call_rejecting(slam.sample_motion_sequence, np.atleast_2d(start) if isinstance(start, np.ndarray) else start,
                                  us, 0.1, model, rng)[0]
    assert not call_rejecting(slam.sample_motion_sequence, x, np.zeros((2, 2)), bad_dt, model, rng)[0]
    assert not call_rejecting(slam.sample_motion_sequence, x, np.zeros((2, 2)), 0.1, None, rng)[0]
    assert isinstance(call_rejecting(slam.sample_motion_sequence, x, np.zeros((2, 2)), 0.1, model, "rng")[1],
                      ebf.RandomStateError)
    assert not call_rejecting(slam.sample_paths, x[0], np.zeros((2, 2)), bad_dt, model, 2, rng)[0]
    for a in (np.nan, [0.0, np.inf], "a", None, [True]):
        assert not call_rejecting(slam.wrap_angle, a)[0]
    # the density does not exist without noise
    assert not call_rejecting(slam.motion_density, x, x, u, 0.0, model)[0]
    assert not call_rejecting(slam.motion_density, x, x, u, 0.1, slam.MotionModel(0, 0.1, 0.1))[0]


# -- cones -------------------------------------------------------------------------------------------------

GRID = slam.GridSpec((24, 30), 0.2, (-1.0, -2.0))
SONAR = slam.SonarModel(z_max=2.0)


@fuzz
@given(st.lists(st.tuples(st.floats(-2, 6), st.floats(-3, 4), st.floats(-7, 7)), min_size=1, max_size=3),
       st.integers(1, 8), st.floats(-np.pi, np.pi), st.one_of(st.none(), st.floats(0, 3)))
def test_cones_hold_the_cells_of_their_cones(pose_list, n_mounts, offset, max_range):
    pose_arr = np.array(pose_list)
    mounts = slam.checked_mounts(offset + np.arange(n_mounts) * 2 * np.pi / n_mounts, SONAR)
    assert np.all((mounts >= -np.pi) & (mounts < np.pi))
    cones = slam.sonar_cones(pose_arr, mounts, GRID, SONAR, max_range)
    assert isinstance(cones, slam.Cones)
    reach = SONAR.z_max if max_range is None else min(SONAR.z_max, max_range)
    X, Y = GRID.centers()
    for k, (x, y, phi) in enumerate(pose_arr):
        for b, mnt in enumerate(mounts):
            v = cones.valid[k, b]
            cells = cones.cells[k, b][v]
            assert len(set(cells.tolist())) == len(cells) and np.all((cells >= 0) & (cells < GRID.n_cells))
            d = np.hypot(X.ravel()[cells] - x, Y.ravel()[cells] - y)
            np.testing.assert_allclose(cones.mu[k, b][v], d, atol=1e-5)
            assert np.all(d <= reach + 1e-5) and np.all(np.diff(cones.mu[k, b][v]) >= 0)
            assert np.all(np.abs(cones.bearing[k, b][v]) <= SONAR.half_angle + 1e-5)
            assert np.all(cones.mu[k, b][~v] == np.inf)
    # the fast kernels give the same cones
    axis = (pose_arr[:, 2:3] + mounts[None, :]).ravel()
    limit = np.full(axis.size, reach)
    geom = slam.cone_geometry(np.repeat(pose_arr[:, 0], n_mounts), np.repeat(pose_arr[:, 1], n_mounts), axis, limit,
                              GRID, SONAR)
    assert isinstance(geom, slam.ConeGeometry)
    cells, mu, _, valid = slam.cone_rows(geom, cones.cells.shape[-1])
    np.testing.assert_array_equal(cells.reshape(cones.cells.shape), cones.cells)
    np.testing.assert_array_equal(valid.reshape(cones.valid.shape), cones.valid)
    widths = slam.candidate_widths(GRID.resolution, SONAR.z_max, SONAR.half_angle)
    assert np.all(np.diff(widths) >= 0) and widths[0] >= 1
    table = slam.candidate_table(GRID.resolution, SONAR.z_max, SONAR.half_angle)
    assert isinstance(table, slam.CandidateTable) and table.dx.shape == table.distance.shape
    assert np.all(np.diff(table.distance, axis=1) >= -1e-6)        # each row in distance order


@fuzz
@given(st.sampled_from([np.array([[np.nan, 0, 0]]), np.array([[0, 0, np.inf]]), np.zeros((2, 2)), np.zeros((1, 4)),
                        "poses", np.array([[1e300, 0, 0]]), np.array([[True, True, True]])]),
       st.sampled_from([[np.nan], [], [0.0, 0.1], [0.0, np.inf], "m", [[0.0, np.pi]]]),
       st.sampled_from([-1.0, np.nan, np.inf, np.zeros(5), "r"]))
def test_cones_refuse_bad_input(bad_poses, bad_mounts, bad_range):
    good = np.array([[0.5, 0.5, 0.0]])
    mounts = slam.eight_sonar_mounts()
    assert mounts.shape == (8,)
    for args in ((bad_poses, mounts, GRID, SONAR), (good, bad_mounts, GRID, SONAR), (good, mounts, "grid", SONAR),
                 (good, mounts, GRID, None), (good, mounts, GRID, SONAR, bad_range)):
        ok, err = call_rejecting(slam.sonar_cones, *args)
        if np.shape(bad_mounts) == (1, 2) and args[1] is bad_mounts:   # two opposite mounts are fine
            continue
        assert not ok, (args, err)
    assert not call_rejecting(slam.checked_mounts, [0.0, 0.1], SONAR)[0]        # overlapping cones
    assert not call_rejecting(slam.checked_mounts, mounts, "sonar")[0]
    n = np.zeros(2)
    for x, y, a, lim in ((np.array([np.nan, 0]), n, n, n + 1), (n, n, np.array([0, np.inf]), n + 1),
                         (n, n, n, np.array([-1.0, 1.0])), (n, n[:1], n, n), (np.zeros((2, 2)), n, n, n)):
        assert not call_rejecting(slam.cone_geometry, x, y, a, lim, GRID, SONAR)[0]
    geom = slam.cone_geometry(n + 0.5, n + 0.5, n, n + 1, GRID, SONAR)
    for w in (0, -1, 2.5, "3", None, True):
        assert not call_rejecting(slam.cone_rows, geom, w)[0]
    broken = geom._replace(order=geom.order + 10 ** 6)
    for g in (broken, geom._replace(n_in=geom.n_in[:1]), "geom", (1, 2, 3, 4, 5)):
        assert not call_rejecting(slam.cone_rows, g, 3)[0]
    for res, z, h in ((0.0, 1.0, 0.3), (0.1, np.nan, 0.3), (0.1, 1.0, 4.0), (1e-6, 5.0, 0.3), ("a", 1.0, 0.3)):
        assert not call_rejecting(slam.candidate_widths, res, z, h)[0]
        assert not call_rejecting(slam.candidate_table, res, z, h)[0]


# -- plots of maps ---------------------------------------------------------------------------------------
#: drawing costs tens of milliseconds per figure: the plot tests run fewer examples
plot_fuzz = settings(fuzz, max_examples=min(FUZZ_EXAMPLES, 10) if FUZZ_EXAMPLES < 100 else FUZZ_EXAMPLES // 4)


@plot_fuzz
@given(st.integers(1, 6), st.integers(1, 6), st.data())
def test_map_plots_draw_the_masses(h, w, data):
    grid = slam.GridSpec((h, w), 0.5)
    m = data.draw(cell_arrays(h * w)).reshape(h, w, 4)
    path = np.array(data.draw(st.lists(st.tuples(st.floats(0, 3), st.floats(0, 3)), min_size=1, max_size=4)))
    fig, axs = plt.subplots(1, 4)
    try:
        panels = plotting.plot_map_components(axs, m, grid, path, label="x")
        for ax, comp in zip(panels, (O, F, T, E)):
            np.testing.assert_array_equal(ax.images[0].get_array(), m[..., comp])
        assert len(panels[0].lines) == 1
        ax = plotting.plot_rgb_map(axs[1], m, grid, "rgb", path)
        np.testing.assert_array_equal(ax.images[-1].get_array(), slam.map_to_rgb(m))
        ax = plotting.plot_occupancy(axs[2], m, grid, "occ")
        np.testing.assert_array_equal(ax.images[-1].get_array(), slam.pignistic_occupancy(m))
        for bad in (_bad_cells(m.reshape(-1, 4), "nan").reshape(h, w, 4), m[..., :3], m.reshape(-1, 4)[:0],
                    np.zeros((h + 1, w, 4))):
            for fn, args in ((plotting.plot_map_components, (axs, bad, grid)), (plotting.plot_rgb_map, (axs[0], bad, grid)),
                             (plotting.plot_occupancy, (axs[0], bad, grid))):
                assert not call_rejecting(fn, *args)[0]
        for bad_path in (np.array([[np.nan, 0.0]]), np.zeros(3), "path"):
            assert not call_rejecting(plotting.plot_rgb_map, axs[0], m, grid, "t", bad_path)[0]
            assert not call_rejecting(plotting.plot_map_components, axs, m, grid, bad_path)[0]
        assert not call_rejecting(plotting.plot_map_components, axs[:3], m, grid)[0]
        assert not call_rejecting(plotting.plot_rgb_map, "ax", m, grid)[0]
        assert not call_rejecting(plotting.plot_occupancy, axs[0], m, (h, w))[0]
    finally:
        plt.close(fig)


# -- plots of mass functions -----------------------------------------------------------------------------

small_masses = mass_functions(max_size=4)


@plot_fuzz
@given(small_masses, st.data())
def test_belief_plots_draw_the_values(m, data):
    frame = m.frame
    order = plotting.subsets_by_size(frame)
    assert sorted(order) == list(range(1 << frame.n)) and order[0] == 0
    a = data.draw(st.integers(0, frame.full))
    label = plotting.subset_label(frame, a)
    assert label == ("∅" if a == 0 else "".join(frame.members(a)))
    for rep in plotting.REPRESENTATIONS:
        sets = plotting.contributing_sets(frame, a, rep)
        total = sum(float(m[b]) for b in sets)
        value = float(m[a]) if rep == "m" else float(getattr(m, rep)(a))
        assert total == pytest.approx(value, abs=1e-12)
    fig, ax = plt.subplots()
    try:
        ax = plotting.plot_masses(m, ax, subsets="all")
        heights = [p.get_height() for p in ax.patches]
        assert heights == pytest.approx([float(m[x]) for x in order], abs=1e-12)
        ax.cla()
        plotting.plot_belief_intervals(m, ax, subsets="nonempty", betp=m.is_normalized)
        ax.cla()
        patches = plotting.draw_subsets(ax, frame, plotting.contributing_sets(frame, a, "pl"), masses=m,
                                        target=a or None, layout="hasse", include_empty=True)
        assert set(patches) == set(range(1 << frame.n))
        assert plotting.figure_png(fig, dpi=20).startswith(b"\x89PNG")
        if frame.n <= 3:
            f2, axes = plotting.plot_representations(m, a, ("m", "pl"), layout="hasse")
            assert len(axes) == 2
            plt.close(f2)
        cats = [plotting.subset_label(frame, x) for x in order]
        ax.cla()
        plotting.plot_grouped_bars(cats, {"m": [m[x] for x in order], "pl": [m.pl(x) for x in order]}, ax,
                                   colors=["red", "#00ff00"])
        assert len(ax.patches) == 2 * len(order)
    finally:
        plt.close(fig)
    html = plotting.html_table(["A", "m(A)"], [(plotting.subset_label(frame, x), m[x]) for x in order]).data
    assert html.count("<tr>") == len(order) + 1
    if m.is_normalized:
        summary = plotting.uncertainty_summary(m)
        assert_no_nan(summary)
        assert (summary["H"] is None) == (not m.is_bayesian)
        assert summary["GH"] <= summary["AU"] + 1e-9 and summary["AU"] <= summary["HL(Θ)"] + 1e-9
    for x in (m[a], float(m[a]), np.nan, np.inf, None, True, "s"):
        assert isinstance(plotting.format_value(x), str)


@plot_fuzz
@given(small_masses, st.sampled_from(["mass", "", "BEL", None, 3]),
       st.sampled_from([[np.nan], [np.inf], ["x"], [None], [1j]]))
def test_belief_plots_refuse_bad_input(m, bad_option, bad_values):
    frame = m.frame
    other = ebf.MassFunction.vacuous(ebf.Frame("wxyz"[: max(1, (frame.n % 4) + 1)] if frame.n != 4 else "vw"))
    fig, ax = plt.subplots()
    try:
        calls = [
            (plotting.contributing_sets, (frame, 0, bad_option), {}),
            (plotting.plot_masses, (m, ax), {"representation": bad_option}),
            (plotting.plot_masses, (m, ax), {"unknown_keyword": 1}),
            (plotting.plot_masses, ({"a": m, "b": other}, ax), {}),
            (plotting.plot_masses, ([], ax), {}),
            (plotting.plot_masses, ("m", ax), {}),
            (plotting.plot_masses, (m, ax), {"subsets": ["nope-label"]}),
            (plotting.plot_belief_intervals, (m, "ax"), {}),
            (plotting.draw_subsets, (ax, frame), {"layout": bad_option}),
            (plotting.draw_subsets, (ax, frame), {"masses": other}),
            (plotting.draw_subsets, (ax, frame), {"color": "not-a-colour"}),
            (plotting.draw_subsets, ("ax", frame), {}),
            (plotting.draw_subsets, (ax, "abcdef"), {}),
            (plotting.plot_representations, (m,), {"representations": (bad_option,)}),
            (plotting.plot_representations, ("abcdefg",), {}),
            (plotting.plot_grouped_bars, (["a"], {"s": bad_values}, ax), {}),
            (plotting.plot_grouped_bars, (["a", "b"], {"s": [1.0]}, ax), {}),
            (plotting.plot_grouped_bars, (["a"], {}, ax), {}),
            (plotting.plot_grouped_bars, (["a"], {"s": [1.0]}, ax), {"width": 0}),
            (plotting.plot_grouped_bars, (["a"], {"s": [1.0]}, ax), {"colors": ["nocolour"]}),
            (plotting.subsets_by_size, ("abcdefghijk",), {}),
            (plotting.subset_label, (frame, 1 << frame.n), {}),
            (plotting.subset_label, (frame, 2.5), {}),
            (plotting.subset_label, (123, 1), {}),
            (plotting.format_value, (0.5, -1), {}),
            (plotting.format_value, (0.5, 40), {}),
            (plotting.html_table, (["a", "b"], [[1]]), {}),
            (plotting.html_table, (["a"], [5]), {}),
            (plotting.uncertainty_summary, ("m",), {}),
            (plotting.uncertainty_summary, (m,), {"base": 1}),
            (plotting.uncertainty_summary, (m,), {"base": np.nan}),
            (plotting.figure_png, ("fig",), {}),
            (plotting.figure_png, (fig,), {"dpi": 0}),
            (plotting.mass_explorer, ("abcde",), {}),
            (plotting.mass_explorer, ("ab",), {"weights": {"a": -1}}),
            (plotting.mass_explorer, ("ab",), {"weights": {"a": np.nan}}),
            (plotting.mass_explorer, ("ab",), {"step": 0}),
        ]
        for fn, args, kwargs in calls:
            ok, err = call_rejecting(fn, *args, **kwargs)
            assert not ok, (fn.__name__, args, kwargs, err)
    finally:
        plt.close("all")


@settings(fuzz, max_examples=min(FUZZ_EXAMPLES, 4))
@given(st.dictionaries(st.sampled_from(["a", "b", "ab"]), st.floats(0, 3), min_size=1))
def test_mass_explorer_shows_the_normalized_weights(weights):
    pytest.importorskip("ipywidgets")
    ex = plotting.mass_explorer("ab", weights=weights, step=0.1)
    total = sum(weights.values())
    if total == 0:
        assert ex.mass_function is None
        return
    want = {k: v / total for k, v in weights.items() if v > 0}
    assert ex.mass_function.isclose(ebf.MassFunction(ebf.Frame("ab"), want))
    assert math.isclose(sum(float(v) for v in ex.mass_function.masses), 1.0)
    plt.close("all")
