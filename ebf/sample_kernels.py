"""Compiled loops of the compatible-sample draw (thesis Fig. 3.6, Eq. 3.37–3.44); role: speed.

:func:`ebf.samples.compatible_sample` and the importance-sampling inference of Chapter 5 (Fig. 5.3,
5.4) draw, for every row of a member table, the first included member c (one uniform number
against the cumulative sums of log(1 − l)) and then every later member independently with
probability l. These two loops are written here once more, cell by cell, for numba: they read the
same uniform numbers in the same order and make the same comparisons as the vectorised numpy form
in :mod:`ebf.samples` (kept there as the reference), so the draws are identical, bit for bit
(``tests/test_sample_kernels.py``).

Nothing here is public API (``__all__`` is empty); the functions trust their arguments.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__: list[str] = []


@njit(cache=True)
def first_members(rows, pl, cum, thresholds, E, sizes, c, ic, n_after):
    """Per row: c = the first member whose cumulative sum is below the row's threshold (0 if none).

    ``rows`` (n,) are table rows, ``pl`` their pairs within the bucket, ``cum``/``E`` the bucket's
    cumulative sums and members, ``thresholds`` log1p(u (e^S − 1)) per row, ``sizes`` the pairs'
    member counts; writes c, the element x_c and the number of members after c.
    """
    w = cum.shape[1]
    for i in range(rows.size):
        p = pl[i]
        thr = thresholds[i]
        cr = 0
        for j in range(w):
            if cum[p, j] < thr:
                cr = j
                break
        k = rows[i]
        c[k] = cr
        ic[k] = E[p, cr]
        n_after[k] = sizes[i] - cr - 1


@njit(cache=True)
def later_members(rows, pl, E, c, n_after, first_u, U, lik_flat, lik_base, N, out, pos):
    """Flat indices k·N + x of the members after c that enter (U < l(x)), appended to ``out`` from ``pos``.

    Row k uses the uniforms U[first_u[k]], U[first_u[k] + 1], … for its members after c, in order,
    and the likelihood ``lik_flat[lik_base[i] + x]``. Returns the new end of ``out``.
    """
    for i in range(rows.size):
        k = rows[i]
        p = pl[i]
        base = first_u[k]
        start = c[k] + 1
        for t in range(n_after[k]):
            x = E[p, start + t]
            if U[base + t] < lik_flat[lik_base[i] + x]:
                out[pos] = k * N + x
                pos += 1
    return pos
