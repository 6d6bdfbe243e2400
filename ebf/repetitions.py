"""Independent repetitions of an experiment, run through a standard ``concurrent.futures.Executor``.

The book repeats runs that do not depend on each other — SLAM runs × rules (Fig. 4.13), filter runs
(Fig. 3.8, 3.12), recognition folds (Fig. 5.6, 5.11). :func:`run_repetitions` maps a function over
such runs with any executor that has ``map``: by default a process pool over the local cores, or a
thread pool, or ``dask.distributed.Client(...).get_executor()`` for a cluster. Each run carries its
own seed in its arguments, so the results are identical to the serial run, whatever executes them.
No scheduler of our own: ordering, pickling and failures are the executor's.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor
from typing import Any

import numpy as np

from .errors import OptionError, ShapeError
from .validation import as_finite_array

__all__ = ["run_repetitions", "default_workers", "paired_difference"]


def default_workers() -> int:
    """Number of worker processes of the default pool: the cores this process may use.

    Returns
    -------
    int
        ``len(os.sched_getaffinity(0))`` where available, else ``os.cpu_count()`` (at least 1).
    """
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def _argument_tuples(runs: Any) -> list[tuple]:
    if isinstance(runs, (str, bytes)) or not isinstance(runs, Iterable):
        raise ShapeError(f"runs must be an iterable of argument tuples, one per run, got {type(runs).__name__}")
    try:
        runs = list(runs)
    except TypeError:  # a 0-d array
        raise ShapeError(f"runs must be an iterable of argument tuples, one per run, got {runs!r}") from None
    out = []
    for i, r in enumerate(runs):
        try:
            args = None if isinstance(r, (str, bytes)) else tuple(r)  # a string is one argument, not a tuple
        except TypeError:
            args = None
        if args is None:
            raise ShapeError(f"runs[{i}] must be a tuple of fn's arguments (e.g. (seed,)), got {r!r}")
        out.append(args)
    return out


def _call(fn: Callable[..., Any], args: Sequence[Any]) -> Any:
    return fn(*args)


def run_repetitions(fn: Callable[..., Any], runs: Iterable[Sequence[Any]], executor: Executor | None = None, *,
                    workers: int | None = None) -> list[Any]:
    """``[fn(*args) for args in runs]``, with the calls spread over an executor.

    Parameters
    ----------
    fn : callable
        The experiment of one run. With a process pool it must be picklable (a module-level function
        of ``ebf`` or ``data_generators``, or a ``functools.partial`` of one).
    runs : iterable of argument tuples
        One tuple per run; put each run's seed (or its ``numpy.random.Generator``) in it, so that a
        run's result does not depend on which worker computes it or in which order.
    executor : concurrent.futures.Executor, optional
        Anything with ``Executor.map``: a ``ProcessPoolExecutor``, a ``ThreadPoolExecutor``, or
        ``dask.distributed.Client(...).get_executor()``. The caller keeps ownership (it is not shut
        down). Default: a process pool of ``workers`` processes, created and shut down here.
    workers : int, optional
        Size of the default pool (default :func:`default_workers`); ``workers=1`` runs the calls
        serially in this process, without a pool.

    Returns
    -------
    list
        The results, in the order of ``runs``.

    Raises
    ------
    OptionError
        If ``fn`` is not callable, ``executor`` has no ``map``, ``workers`` is not a positive
        integer, or both ``executor`` and ``workers`` are given.
    ShapeError
        If ``runs`` is not an iterable of argument sequences.

    Examples
    --------
    >>> from concurrent.futures import ThreadPoolExecutor
    >>> with ThreadPoolExecutor(2) as pool:
    ...     run_repetitions(pow, [(2, 3), (3, 2)], pool)
    [8, 9]
    >>> run_repetitions(pow, [(2, 3), (3, 2)], workers=1)
    [8, 9]
    """
    if not callable(fn):
        raise OptionError(f"fn must be callable, got {type(fn).__name__}")
    if executor is not None and workers is not None:
        raise OptionError("pass either an executor or a number of workers for the default pool, not both")
    if workers is not None and (isinstance(workers, (bool, np.bool_)) or not isinstance(workers, (int, np.integer))
                                or workers < 1):
        raise OptionError(f"workers must be a positive integer, got {workers!r}")
    if executor is not None and not callable(getattr(executor, "map", None)):
        raise OptionError(f"executor must be a concurrent.futures.Executor (with .map), got {type(executor).__name__}")
    runs = _argument_tuples(runs)
    if executor is not None:
        return list(executor.map(_call, [fn] * len(runs), runs))
    n = default_workers() if workers is None else workers
    if n == 1 or len(runs) <= 1:
        return [fn(*r) for r in runs]
    with ProcessPoolExecutor(max_workers=min(n, len(runs))) as pool:
        return list(pool.map(_call, [fn] * len(runs), runs))


def _scores(a: Any) -> np.ndarray:
    arr = np.asarray(a)
    return arr.astype(float) if arr.dtype == bool else arr  # correctness as 0/1


def paired_difference(a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray) -> tuple[float, float]:
    """Mean of a − b over paired items and its standard error (the spread of the per-item differences).

    Used to compare two methods on the same runs or test items (Fig. 4.13, 5.11–5.13): the per-item differences
    remove the variation between items that both methods share.

    Parameters
    ----------
    a, b : arrays (N,)
        Per-item scores (e.g. correctness as 0/1) of two methods on the same N ≥ 2 items.

    Returns
    -------
    (mean, se) : floats
        mean(a − b) and std(a − b, ddof=1) / √N.

    Raises
    ------
    ShapeError
        Shapes differ, fewer than 2 items, or non-finite entries.

    Examples
    --------
    >>> paired_difference([1, 1, 0, 1], [0, 1, 0, 0])
    (0.5, 0.2886751345948129)
    """
    x = as_finite_array(_scores(a), "a", ndim=1)
    y = as_finite_array(_scores(b), "b", ndim=1)
    if x.shape != y.shape or x.size < 2:
        raise ShapeError(f"a and b must be paired scores of the same N >= 2 items, got shapes {x.shape} and {y.shape}")
    d = x - y
    return float(d.mean()), float(d.std(ddof=1) / np.sqrt(d.size))
