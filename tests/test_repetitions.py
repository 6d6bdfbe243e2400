"""ebf.run_repetitions: the same results, in the same order, whatever executes the runs."""

from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from functools import partial

import numpy as np
import pytest

import ebf


def _one_run(seed: int, K: int) -> float:
    """A seeded Monte-Carlo 'experiment': a run's result depends only on its arguments."""
    rng = np.random.default_rng(seed)
    m = ebf.MassFunction("abc", {"a": 0.5, "bc": 0.3, "abc": 0.2})
    return float(ebf.sample_focal_sets(m, K, rng).sum())


RUNS = [(seed, 500) for seed in range(6)]


def test_serial_process_and_thread_pools_agree():
    serial = ebf.run_repetitions(_one_run, RUNS, workers=1)
    assert serial == [_one_run(*r) for r in RUNS]
    assert len(set(serial)) > 1  # the runs differ, so an order mix-up would show
    with ThreadPoolExecutor(2) as pool:
        assert ebf.run_repetitions(_one_run, RUNS, pool) == serial
    with ProcessPoolExecutor(2) as pool:
        assert ebf.run_repetitions(_one_run, RUNS, pool) == serial
    assert ebf.run_repetitions(_one_run, RUNS, workers=2) == serial  # the default pool
    assert ebf.run_repetitions(partial(_one_run, K=500), [(s,) for s in range(6)], workers=1) == serial


def test_executor_is_left_open_and_errors_propagate():
    with ThreadPoolExecutor(1) as pool:
        ebf.run_repetitions(_one_run, RUNS[:2], pool)
        assert pool.submit(lambda: 1).result() == 1  # not shut down by run_repetitions
        with pytest.raises(ebf.EBFError):
            ebf.run_repetitions(_one_run, [(0, -1)], pool)  # a run's own error reaches the caller


@pytest.mark.parametrize("kwargs, match", [
    (dict(fn=3, runs=[]), "callable"),
    (dict(fn=_one_run, runs=[], workers=0), "positive integer"),
    (dict(fn=_one_run, runs=[], workers=True), "positive integer"),
    (dict(fn=_one_run, runs=[], executor=object()), "Executor"),
])
def test_bad_arguments(kwargs, match):
    with pytest.raises(ebf.OptionError, match=match):
        ebf.run_repetitions(**kwargs)


@pytest.mark.parametrize("runs", [5, [5], "ab", [(1,), None]])
def test_runs_that_are_not_argument_tuples_raise_shape_error(runs):
    """Once a bare TypeError from tuple(5) inside the list comprehension."""
    with pytest.raises(ebf.ShapeError, match="runs"):
        ebf.run_repetitions(pow, runs, workers=1)


def test_executor_and_workers_are_exclusive():
    with ThreadPoolExecutor(1) as pool, pytest.raises(ebf.OptionError, match="not both"):
        ebf.run_repetitions(_one_run, RUNS, pool, workers=2)


def test_default_workers_is_positive():
    assert ebf.default_workers() >= 1
