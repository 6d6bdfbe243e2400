"""Shared set-up of the fuzz suite (tests/fuzz): hypothesis budgets and the invalid-input oracle.

Every ``test_fuzz_*.py`` module declares ``COVERS``, the set of qualified public names it exercises
(e.g. ``"ebf.dempster"``, ``"ebf.slam.EvidentialFastSLAM"``, ``"data_generators.tracking.simulate"``);
``test_fuzz_coverage.py`` checks that together they cover every public function and class of
``ebf`` and ``data_generators``.

Budgets: by default each fuzz test runs ``FUZZ_EXAMPLES`` examples (the suite's CI share stays
under a minute); ``EBF_FUZZ_LONG=1`` runs the long profile (many more examples).
"""

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

import ebf

LONG = os.environ.get("EBF_FUZZ_LONG") == "1"
FUZZ_EXAMPLES = 400 if LONG else 25

fuzz = settings(max_examples=FUZZ_EXAMPLES, deadline=None, derandomize=not LONG,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much])


@pytest.fixture(autouse=True)
def _in_a_scratch_directory(tmp_path, monkeypatch):
    """Fuzzed file arguments (a garbage path such as "a") must not write into the repository."""
    monkeypatch.chdir(tmp_path)


def call_rejecting(fn, *args, **kwargs):
    """Call ``fn`` on (possibly invalid) input: it must return, or raise an ``ebf.EBFError`` subclass.

    Returns ``(True, result)`` or ``(False, error)``. Any other exception propagates and fails the test.
    """
    try:
        return True, fn(*args, **kwargs)
    except ebf.EBFError as err:
        assert str(err), f"{type(err).__name__} without a message"
        return False, err


def assert_no_nan(value, where: str = "result"):
    """No NaN anywhere in a float, an array, a MassFunction's masses, or a tuple/list/dict of those."""
    if isinstance(value, ebf.MassFunction):
        value = value.masses.astype(float)
    if isinstance(value, dict):
        for k, v in value.items():
            assert_no_nan(v, f"{where}[{k!r}]")
        return
    if isinstance(value, (list, tuple)):
        for i, v in enumerate(value):
            assert_no_nan(v, f"{where}[{i}]")
        return
    if isinstance(value, (float, np.floating)):
        assert not math.isnan(value), f"{where} is NaN"
    elif isinstance(value, np.ndarray) and value.dtype.kind in "fc":
        assert not np.isnan(value).any(), f"{where} contains NaN"
