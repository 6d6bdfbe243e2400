"""The compiled row loops of the compatible-sample draw (ebf.sample_kernels) against the numpy reference.

Both read the same uniform numbers in the same order and make the same comparisons, so every draw
must be identical, in the dense and the index-pair outputs, for one shared likelihood vector and
for one row per sample, through the sparse and the dense branch.
"""

import numpy as np
import pytest

from ebf import samples


def _case(seed, N, K, F, density):
    rng = np.random.default_rng(seed)
    D = max(1, K // 3)
    unique = rng.random((D, N)) < density
    unique[np.arange(D), rng.integers(N, size=D)] = True           # no empty sample
    lik = rng.random((F, N)) * rng.choice([0.02, 0.3, 1.0], size=(F, 1))
    lik[:, 0] = np.where(rng.random(F) < 0.3, 1.0, lik[:, 0])        # certain elements too
    lik = np.clip(lik + 1e-3, 0, 1)
    rows = rng.integers(D, size=K)
    which = rng.integers(F, size=K)
    return unique, lik, rows, which


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("shared", [True, False])
def test_compiled_draw_equals_the_numpy_draw(seed, shared):
    N = [3, 10, 40, 200][seed % 4]
    unique, lik, rows, which = _case(seed, N, 300 + 50 * seed, 1 if shared else 7, [0.05, 0.3, 0.8][seed % 3])
    if shared:
        table = samples.MemberTable.shared(unique, lik[0], rows)
        lik = lik[:1]
    else:
        d, f = np.unique(np.stack((rows, which)), axis=1)
        pair = {(a, b): p for p, (a, b) in enumerate(zip(d, f))}
        row_pair = np.array([pair[(a, b)] for a, b in zip(rows, which)])
        with np.errstate(divide="ignore"):            # log(1 − 1) = −inf for certain elements
            table = samples.MemberTable(unique, np.log1p(-lik), d, f, row_pair)
    for dense in (True, False):
        got = samples._draw_compatible(table, unique, lik, np.random.default_rng(seed), dense=dense)
        want = samples._draw_compatible_numpy(table, unique, lik, np.random.default_rng(seed), dense=dense)
        if dense:
            assert got.dtype == bool and np.array_equal(got, want)
        else:
            assert np.array_equal(got[0], want[0]) and np.array_equal(got[1], want[1])   # the same order, too
