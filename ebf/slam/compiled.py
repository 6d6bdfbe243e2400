"""The compiled form of one evidential FastSLAM correction (thesis Sect. 4.3–4.4, Eq. 4.19, 4.36, 4.41–4.65, Fig. 4.7).

Role: speed. :class:`ebf.slam.EvidentialFastSLAM` runs its correction step — cone geometry,
importance weight, inverse model, map update, copy-on-write of shared tiles — either through the
vectorised numpy kernels of :mod:`ebf.slam.cones`, :mod:`ebf.slam.sonar` and
:mod:`ebf.slam.gridmap` (``backend="numpy"``, the reference) or through the one loop over cones
below, compiled with numba (``backend="compiled"``, the default). The loop computes, cell by cell,
the same formulas in the same floating-point precision: float32 cone geometry as
:func:`ebf.slam.cone_geometry`, float64 masses, the closed form (4.47)–(4.49) of the weight, the
inverse model (4.54)–(4.65) with prefix and suffix products, and the rules of
:mod:`ebf.slam.gridmap`. It differs from the numpy form only in the order of a few sums (the
numpy reductions sum pairwise), i.e. by rounding; ``tests/slam/test_compiled.py`` compares the
two on every rule, and the numpy kernels are themselves checked against the recursion of Fig. 4.4,
the brute-force sum (4.44)–(4.45) and the GBT oracle of the inverse model.

Nothing here is public API (``__all__`` is empty): the filter calls :func:`correct_cones`, and the
functions trust their arguments, which the filter has checked.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__: list[str] = []

#: rule codes of :func:`correct_cones` (the names are those of :data:`ebf.slam.RULES`)
RULE_CODES = {"conjunctive": 0, "dempster": 1, "yager": 2, "dubois_prade": 3, "cautious": 4, "bayesian": 5}

#: status codes returned by :func:`correct_cones`
OK, TOTAL_CONFLICT, DOGMATIC, OVERFLOW, NOT_NORMALIZED = 0, 1, 2, 3, 4


@njit(cache=True)
def _normalized(o, f, t):
    """(o, f, t) / (1 − m(∅)) with 1 − m(∅) = o + f + t, as ``gridmap._normalize(..., "vacuous")``."""
    k = o + f + t
    if k > 1e-300:
        inv = 1.0 / k
        return o * inv, f * inv, t * inv
    if k > 0:
        return o / k, f / k, t / k
    return 0.0, 0.0, 1.0


@njit(cache=True)
def combine_cell(rule, e1, o1, f1, t1, o2, f2, t2, out):
    """Cell (e1, o1, f1, t1) combined with the new evidence (0, o2, f2, t2) by ``rule`` into ``out``.

    The formulas of ``ebf.slam.gridmap`` (conjunctive, Dempster, Yager, Dubois–Prade, cautious,
    Bayesian); returns a status code (OK or the failure the numpy rules raise for).
    """
    if rule == 5:                                           # Bayesian: pignistic inputs, then Dempster
        a, b, c = _normalized(o1, f1, t1)
        p = min(max(a + 0.5 * c, 0.0), 1.0)
        e1, o1, f1, t1 = 0.0, p, 1.0 - p, 0.0
        p = min(max(o2 + 0.5 * t2, 0.0), 1.0)
        o2, f2, t2 = p, 1.0 - p, 0.0
        rule = 1
    if rule == 4:                                           # cautious (closed form on the binary frame)
        if not (t1 > 0) or not (t2 > 0):
            return DOGMATIC
        qo1, qf1, qo2, qf2 = o1 + t1, f1 + t1, o2 + t2, f2 + t2
        we = min(qo1 * qf1 / t1, qo2 * qf2 / t2)
        wo = min(t1 / qo1, t2 / qo2)
        wf = min(t1 / qf1, t2 / qf2)
        if not math.isfinite(we):
            return OVERFLOW
        t = we * wo * wf
        o = we * wf * (1 - wo)
        f = we * wo * (1 - wf)
        e = max(1 - (o + f + t), 0.0)
        s = o + f + t + e
        out[0], out[1], out[2], out[3] = e / s, o / s, f / s, t / s
        return OK
    if rule == 3 and e1 > 0:
        return NOT_NORMALIZED
    o = o1 * (o2 + t2) + t1 * o2                             # conjunctive (Eq. 2.39–2.40), m2(∅) = 0
    f = f1 * (f2 + t2) + t1 * f2
    t = t1 * t2
    e = e1 + o1 * f2 + f1 * o2
    if rule == 0:
        out[0], out[1], out[2], out[3] = e, o, f, t
    elif rule == 2 or rule == 3:                            # Yager: the conflict goes to Θ
        out[0], out[1], out[2], out[3] = 0.0, o, f, t + e
    else:                                                   # Dempster: normalized
        k = o + f + t
        if not (k > 0):
            k1, k2 = o1 + f1 + t1, o2 + f2 + t2
            if k1 > 0 and k2 > 0:                           # underflow: recompute from normalized inputs
                a1, b1, c1 = _normalized(o1, f1, t1)
                a2, b2, c2 = _normalized(o2, f2, t2)
                o = a1 * (a2 + c2) + c1 * a2
                f = b1 * (b2 + c2) + c1 * b2
                t = c1 * c2
                k = o + f + t
            if not (k > 0):
                return TOTAL_CONFLICT
        if k > 1e-300:
            inv = 1.0 / k
            o, f, t = o * inv, f * inv, t * inv
        else:
            o, f, t = o / k, f / k, t / k
        out[0], out[1], out[2], out[3] = 0.0, o, f, t
    return OK


@njit(cache=True)
def correct_cones(start, poses, mounts, z, until, t_dx, t_dy, t_dr, t_dc, t_v, resolution, origin_x, origin_y,
                  H, W, tile, cell_tile, cell_offset, n_tiles, table, ref, pool, free, n_free_used, max_new_per_cone,
                  sigma_z, eps_r, z_max, pi_c, arc_prior, half_angle, border_start, border_rate, rule, log_w):
    """Weights (4.41)–(4.49) and map update (4.19) of the cones ``start`` … K·B − 1 (cone = k·B + b).

    Reads every cell of cone (k, b) from particle k's map (``table`` → ``pool``), adds the log of
    the beam's weight to ``log_w[k]``, and writes the combined cells back, copying a tile that other
    maps share first (a slot popped from ``free``; ``ref`` counts the maps per slot). Stops before
    a cone when fewer than ``max_new_per_cone`` free slots are left, so that the caller can grow
    the pool and resume.

    Returns
    -------
    (next_cone, n_free_used, status)
        ``next_cone`` = K·B when done; ``status`` is OK or the code of a rule's failure.
    """
    K, B = poses.shape[0], mounts.shape[0]
    n_bins, M = t_dx.shape
    f32 = np.float32
    T2 = tile * tile
    rho = resolution / math.sqrt(2.0) * (1 + 1e-6) + 1e-9
    half32 = f32(half_angle)
    # a cone narrower than a half-plane: |atan2(fy, fx)| <= h  <=>  fx > 0 and |fy| <= tan(h) fx; with
    # a relative margin of 1e-4 (far above float32 rounding) the tangent test decides alone, and
    # atan2 runs only near the border, or where the border discount (Fig. 4.7) needs the bearing
    narrow = half_angle < 1.5
    tan_lo = f32(math.tan(half_angle) * (1 - 1e-4)) if narrow else f32(0.0)
    tan_hi = f32(math.tan(half_angle) * (1 + 1e-4)) if narrow else f32(0.0)
    tan_border = f32(math.tan(border_start * half_angle) * (1 - 1e-4)) if narrow else f32(0.0)
    tiny32 = f32(1e-6)
    cell = np.empty(M, dtype=np.int64)
    dist = np.empty(M, dtype=np.float32)
    brg = np.empty(M, dtype=np.float32)
    entry_of = np.empty(M, dtype=np.int64)
    offset_of = np.empty(M, dtype=np.int64)
    l = np.empty(M)
    incl = np.empty(M)
    suffix = np.empty(M)
    log_om = np.empty(M)
    old = np.empty((M, 4))
    new = np.empty(4)
    for cone in range(start, K * B):
        if len(free) - n_free_used < max_new_per_cone:
            return cone, n_free_used, OK
        k, b = cone // B, cone % B
        x, y = poses[k, 0], poses[k, 1]
        axis = poses[k, 2] + mounts[b]
        zb = z[b]
        limit = min(until[b], z_max)
        limit32 = f32(limit)
        # -- the cone's cells (as cones.cone_geometry and cone_rows, float32 geometry) -------------
        c0 = np.int64(math.floor((x - origin_x) / resolution))
        r0 = np.int64(math.floor((y - origin_y) / resolution))
        h = np.int64(math.floor((axis + math.pi) * (n_bins / (2 * math.pi)))) % n_bins
        ex = f32(origin_x + (c0 + 0.5) * resolution - x)
        ey = f32(origin_y + (r0 + 0.5) * resolution - y)
        ca, sa = f32(math.cos(axis)), f32(math.sin(axis))
        n = 0
        reach = limit + rho + 1e-4
        for j in range(M):
            if t_v[h, j] > reach:
                break
            dx = t_dx[h, j] + ex
            dy = t_dy[h, j] + ey
            fx = dx * ca
            fx += dy * sa
            fy = dy * ca
            fy -= dx * sa
            # |bearing| <= half_angle, decided without atan2 where the margin is clear (narrow cones)
            afy = abs(fy)
            if narrow and (fx <= 0 or afy > fx * tan_hi):
                continue
            exact = not narrow or afy >= fx * tan_lo
            d = f32(math.sqrt(np.float64(dx) * dx + np.float64(dy) * dy))    # hypotf
            if not (d <= limit32 and d > tiny32):
                continue
            be = f32(0.0)
            if exact or afy >= fx * tan_border:
                be = math.atan2(fy, fx)
                if not abs(be) <= half32:
                    continue
            rr = r0 + t_dr[h, j]
            cc = c0 + t_dc[h, j]
            if rr < 0 or rr >= H or cc < 0 or cc >= W:
                continue
            # insertion into the distance order (stable: equal distances keep the table's order)
            i = n
            while i > 0 and dist[i - 1] > d:
                cell[i], dist[i], brg[i] = cell[i - 1], dist[i - 1], brg[i - 1]
                i -= 1
            cell[i], dist[i], brg[i] = rr * W + cc, d, be
            n += 1
        # -- read the cells, weight (4.42)–(4.49) on the normalized map (Sect. 4.4.2) --------------
        p = 0.0
        through = 1.0
        lsum = 0.0
        for i in range(n):
            entry = k * n_tiles + cell_tile[cell[i]]
            entry_of[i] = entry
            offset_of[i] = cell_offset[cell[i]]
            row = table[entry] * T2 + offset_of[i]
            e0, o0, f0, th0 = pool[row, 0], pool[row, 1], pool[row, 2], pool[row, 3]
            old[i, 0], old[i, 1], old[i, 2], old[i, 3] = e0, o0, f0, th0
            li = math.exp(-0.5 * ((zb - np.float64(dist[i])) / sigma_z) ** 2)      # (4.36)
            l[i] = li
            lsum += li
            if rule == 0 or rule == 4:                      # maps with conflict: normalized view
                no, nf, nt = _normalized(o0, f0, th0)
            else:
                no, nf, nt = o0, f0, th0
            a = (no + nt) * li
            bb = (nf + nt) - nt * li
            p += a * through
            through *= bb
        lmax = 1.0 if zb >= z_max else 0.0
        p += lmax * through
        p *= 1 - eps_r
        p += eps_r
        log_w[k] += math.log(p)                             # (4.41)
        # -- inverse model (4.54)–(4.65): prefix and suffix products of 1 − l ------------------------
        prod = 1.0
        for i in range(n):
            prod *= 1 - l[i]
            incl[i] = prod
        not_virt = 1 - lmax
        acc = 1.0
        for i in range(n - 1, -1, -1):
            suffix[i] = acc * not_virt
            acc *= 1 - l[i]
        one_minus_L = 1 - (prod if n > 0 else 1.0) * not_virt
        close = one_minus_L < 1e-2
        if close:                                           # 1 − Π(1 − l) by log1p/expm1 (cancellation)
            s = 0.0
            for i in range(n):
                log_om[i] = math.log1p(-l[i]) if l[i] < 1 else -math.inf
                s += log_om[i]
            one_minus_L = -math.expm1(s)
        eta = 1.0 / one_minus_L if one_minus_L > 1e-300 else 0.0      # (4.59)
        pi = pi_c / max(1.0, lsum) if arc_prior else pi_c
        tail = 0.0
        for i in range(n - 1, -1, -1):
            pl_c = eta * l[i]
            m_c = pl_c * suffix[i]
            if i > 0:
                m_c *= incl[i - 1]                          # (4.57)
            if close:
                rest = -math.expm1(tail)
                tail += log_om[i]
            else:
                rest = 1.0 - suffix[i]
            bel_c = incl[i] * rest * eta                    # (4.58)
            eta_e = (1 - eps_r) / ((1 - pl_c) * (-pi) + 1)  # (4.65)
            if brg[i] != 0:                                 # Fig. 4.7 (a bearing of 0: no discount, factor 1)
                x_b = (abs(np.float64(brg[i])) / half_angle - border_start) / (1 - border_start)
                eta_e *= 1 - border_rate * min(max(x_b, 0.0), 1.0)
            occ = (pl_c * pi + m_c * (1 - pi)) * eta_e      # (4.63), (4.54)
            fr = bel_c * eta_e * (1 - pi)                   # (4.64), (4.55)–(4.56)
            th = min(max(1 - occ - fr, 0.0), 1.0)
            status = combine_cell(rule, old[i, 0], old[i, 1], old[i, 2], old[i, 3], occ, fr, th, new)   # (4.19)
            if status != OK:
                return cone, n_free_used, status
            # copy on write: a tile other maps share is copied before this map writes it
            entry = entry_of[i]
            slot = table[entry]
            if ref[slot] > 1:
                fresh = free[n_free_used]
                n_free_used += 1
                pool[fresh * T2:(fresh + 1) * T2] = pool[slot * T2:(slot + 1) * T2]
                ref[slot] -= 1
                ref[fresh] = 1
                table[entry] = fresh
                slot = fresh
            row = slot * T2 + offset_of[i]
            pool[row, 0], pool[row, 1], pool[row, 2], pool[row, 3] = new[0], new[1], new[2], new[3]
    return K * B, n_free_used, OK
