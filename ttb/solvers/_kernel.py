"""Compiled time loop of the Woodbury Newmark stepper (numba), see :mod:`ttb.solvers.monolithic`.

Same arithmetic as the pure-NumPy loop of :meth:`ttb.solvers.monolithic.Stepper.run`
(``engine="numpy"``), step by step, with the contact quantities formed inline instead of in
vectorised chunks and the base solve ``S0 y0 = r`` done by a banded Cholesky factor of the
track-bridge block (half-bandwidth ``b``: ``O(n b)`` per step) and the dense inverse of the
small train block. Compiled once and cached on disk (``cache=True``). The contact weights are
those of :func:`ttb.crossing.kinematic_weights` and :func:`ttb.crossing.contact_coefficients`,
compiled here for scalars.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ttb.crossing import contact_coefficients, kinematic_weights
from ttb.solvers._linalg import lu_solve as _lu_solve

_BLOWUP = 10.0
_weights = njit(inline="always")(kinematic_weights)
_coefficients = njit(inline="always")(contact_coefficients)


@njit(cache=True, nogil=True)
def banded_cholesky(ab):
    """Cholesky factor ``S = U^T U`` of a symmetric positive definite banded matrix.

    ``ab`` is the upper banded form of :func:`scipy.linalg.cholesky_banded`
    (``ab[b + i - j, j] = S[i, j]``). Returns ``ut`` (n, b + 1) with ``ut[j, b + i - j] =
    U[i, j]`` (zero for ``i < 0``), ``rdiag = 1 / diag(U)``, the envelope ``ks`` (the first
    entry of each row of ``ut`` that can be non-zero: the factor keeps the profile of ``S``,
    so the solves skip exact zeros only) and ``info`` (0, or ``j + 1`` if the leading minor
    of order ``j + 1`` is not positive). Compiled: no threaded library call per factor.
    """
    b = ab.shape[0] - 1
    n = ab.shape[1]
    ut = np.zeros((n, b + 1))
    rdiag = np.zeros(n)
    ks = np.full(n, b, dtype=np.int64)
    for j in range(n):
        k0 = b
        for k in range(max(0, b - j), b):
            if ab[k, j] != 0.0:
                k0 = k
                break
        ks[j] = k0
    for j in range(n):
        for k in range(ks[j], b):  # U[i, j], i = j - b + k, from the envelope of column j
            i = j - b + k
            s = ab[k, j]
            lo = max(ks[j], ks[i] - (j - i))  # U[l, i] U[l, j] over l >= both envelopes
            for q in range(lo, k):  # l = j - b + q
                s -= ut[i, q + (j - i)] * ut[j, q]
            ut[j, k] = s * rdiag[i]
        s = ab[b, j]
        for q in range(ks[j], b):
            s -= ut[j, q] * ut[j, q]
        if not s > 0.0:
            return ut, rdiag, ks, j + 1
        d = np.sqrt(s)
        ut[j, b] = d
        rdiag[j] = 1.0 / d
    return ut, rdiag, ks, 0


@njit(cache=True, nogil=True, fastmath=True)
def _profile_solve(ut, rdiag, ks, r, n_tb, rp):
    """Solve ``U^T U x = r`` in place (``r[:n_tb]``) with the factor of
    :func:`banded_cholesky`, each row from its envelope start ``ks[j]`` (``O(profile)``).

    ``rp`` is a work vector of ``n_tb + b``.
    """
    b = ut.shape[1] - 1
    for j in range(n_tb):
        rp[b + j] = r[j]
    for j in range(n_tb):  # forward: U^T y = r (dot form)
        s = 0.0
        for k in range(ks[j], b):
            s += ut[j, k] * rp[j + k]
        rp[b + j] = (rp[b + j] - s) * rdiag[j]
    for j in range(n_tb - 1, -1, -1):  # back: U x = y (column / axpy form)
        xj = rp[b + j] * rdiag[j]
        rp[b + j] = xj
        for k in range(ks[j], b):
            rp[j + k] -= ut[j, k] * xj
    for j in range(n_tb):
        r[j] = rp[b + j]


@njit(cache=True, nogil=True)
def banded_inverse(ut, rdiag, ks):
    """Dense inverse ``(U^T U)^-1`` from the factor of :func:`banded_cholesky` (one profile
    solve per column; the result is symmetrised)."""
    n = ut.shape[0]
    b = ut.shape[1] - 1
    G = np.zeros((n, n))
    rp = np.zeros(n + b)
    col = np.zeros(n)
    for j in range(n):
        for i in range(n):
            col[i] = 0.0
        col[j] = 1.0
        _profile_solve(ut, rdiag, ks, col, n, rp)
        for i in range(n):
            G[i, j] = col[i]
    for i in range(n):
        for j in range(i + 1, n):
            g = 0.5 * (G[i, j] + G[j, i])
            G[i, j] = g
            G[j, i] = g
    return G


@njit(cache=True, nogil=True)
def contact_window(ut, rdiag, ks, used, cw):
    """Entries ``G[used[c], used[c + o - cw]]`` of ``G = (U^T U)^-1`` as ``Gc[c, o]``
    (``|o - cw| <= cw``; outside the range of ``used``: 0), from one profile solve per column
    ``used[c]``, symmetrised as :func:`banded_inverse` does (``O(n_c n b)``, no ``n x n``
    array)."""
    n = ut.shape[0]
    b = ut.shape[1] - 1
    nc = used.size
    R = np.zeros((nc, 2 * cw + 1))
    rp = np.zeros(n + b)
    col = np.zeros(n)
    for c in range(nc):
        for i in range(n):
            col[i] = 0.0
        col[used[c]] = 1.0
        _profile_solve(ut, rdiag, ks, col, n, rp)
        for o in range(2 * cw + 1):
            c2 = c + o - cw
            if 0 <= c2 < nc:
                R[c, o] = col[used[c2]]
    Gc = np.zeros((nc, 2 * cw + 1))
    for c in range(nc):
        for o in range(2 * cw + 1):
            c2 = c + o - cw
            if 0 <= c2 < nc:
                Gc[c, o] = R[c, o] if o == cw else 0.5 * (R[c, o] + R[c2, 2 * cw - o])
    return Gc


@njit(cache=True, nogil=True)
def solve_columns(ut, rdiag, ks, B):
    """``(U^T U)^-1 B`` column by column (profile solves), ``B`` (n, r) unchanged."""
    n = ut.shape[0]
    b = ut.shape[1] - 1
    X = np.zeros(B.shape)
    rp = np.zeros(n + b)
    col = np.zeros(n)
    for q in range(B.shape[1]):
        for i in range(n):
            col[i] = B[i, q]
        _profile_solve(ut, rdiag, ks, col, n, rp)
        for i in range(n):
            X[i, q] = col[i]
    return X


@njit(inline="always")
def _gw(Gc, cidx, cw, i, j):
    """``G[i, j]`` of the track-bridge base inverse from its contact window (0 unless both
    are contact DOFs)."""
    ci = cidx[i]
    cj = cidx[j]
    if ci < 0 or cj < 0:
        return 0.0
    return Gc[ci, cj - ci + cw]


@njit(inline="always")
def _gt(Gt, t0, i, j):
    """``G[i, j]`` of the train block (0 unless both are train DOFs)."""
    if i < t0 or j < t0:
        return 0.0
    return Gt[i - t0, j - t0]


@njit(cache=True, nogil=True)
def newmark_small(Gt, c_ptr, c_idx, c_dat, k_ptr, k_idx, k_dat, F, dt, beta, gamma, U):
    """Acceleration-form Newmark of a small constant system (the train alone on rigid ground).

    ``a_k = G (F_k - C v~ - K u~)`` with ``G = (M + gamma dt C + beta dt^2 K)^-1`` (dense) and
    C, K in CSR arrays: the arithmetic of the train block of :func:`run_kernel`. ``F``
    (nt, n); ``U`` (nt, 3, n) holds the initial ``u, v, a`` in ``U[0]`` and receives the rest.
    """
    nt, n = F.shape
    bu = beta * dt * dt
    bv = gamma * dt
    pv = np.zeros(n)
    pu = np.zeros(n)
    r = np.zeros(n)
    for k in range(1, nt):
        for i in range(n):
            ai = U[k - 1, 2, i]
            pv[i] = U[k - 1, 1, i] + dt * (1.0 - gamma) * ai
            pu[i] = U[k - 1, 0, i] + dt * U[k - 1, 1, i] + dt * dt * (0.5 - beta) * ai
        for i in range(n):
            s = 0.0
            for p in range(c_ptr[i], c_ptr[i + 1]):
                s -= c_dat[p] * pv[c_idx[p]]
            for p in range(k_ptr[i], k_ptr[i + 1]):
                s -= k_dat[p] * pu[k_idx[p]]
            r[i] = s + F[k, i]
        for i in range(n):
            s = 0.0
            for j in range(n):
                s += Gt[i, j] * r[j]
            U[k, 2, i] = s
            U[k, 0, i] = pu[i] + bu * s
            U[k, 1, i] = pv[i] + bv * s


@njit(cache=True, nogil=True)
def _lowrank_coefficients(x, rows, U, A, w, g):
    """``g = A U^T x[rows]`` (``w``: work array of the projection)."""
    r = U.shape[1]
    for q in range(r):
        s = 0.0
        for i in range(rows.size):
            s += U[i, q] * x[rows[i]]
        w[q] = s
    for q in range(r):
        s = 0.0
        for p in range(r):
            s += A[q, p] * w[p]
        g[q] = s


@njit(cache=True, nogil=True)
def _lowrank_history(y, PV, rows, U, D, w, g):
    """``y[rows] -= U D U^T PV[rows]``: the constant low-rank damping term on the predictor."""
    _lowrank_coefficients(PV, rows, U, D, w, g)
    r = U.shape[1]
    for i in range(rows.size):
        s = 0.0
        for q in range(r):
            s += U[i, q] * g[q]
        y[rows[i]] -= s


@njit(cache=True, nogil=True)
def _lowrank_solve(y, rows, U, Y, H, n_tb, w, g):
    """Woodbury step of the base solve: ``y[:n_tb] -= Y H U^T y[rows]`` turns ``S_b^-1 r``
    into ``(S_b + U E U^T)^-1 r`` (``Y = S_b^-1 U``, ``H = E (I + U^T Y E)^-1``)."""
    _lowrank_coefficients(y, rows, U, H, w, g)
    r = U.shape[1]
    for i in range(n_tb):
        s = 0.0
        for q in range(r):
            s += Y[i, q] * g[q]
        y[i] -= s


@njit(cache=True, nogil=True)
def _capacitance(Gc, cidx, cw, Gt, t0, D, Wsl, Esl, m, coupled, n_T, capm, hv):
    """Capacitance ``W G E`` (without the identity) of the ``m`` wheels of one step.

    G is block diagonal (track | train): its track part is read from the contact window
    ``Gc, cidx, cw`` (:func:`contact_window`), its train part from ``Gt`` (rows from ``t0``).
    With g = G[rail_i, rail_j] (4 x 4) and h = g N_j:  [0i,0j] = R_i h, [1i,0j] = Q_i h,
    [0i,1j] = -kap Tw_i G[tr_i, tr_j] Tw_j, [1i,1j] = 0.
    """
    for s2 in range(m):
        for s_ in range(m):
            for a in range(4):
                da = D[s_, a]
                t_ = 0.0
                for bb in range(4):
                    t_ += _gw(Gc, cidx, cw, da, D[s2, bb]) * Esl[0, s2, bb]
                hv[a] = t_
            acc0 = 0.0
            acc1 = 0.0
            for a in range(4):
                acc0 += Wsl[0, s_, a] * hv[a]
                if coupled:
                    acc1 += Wsl[1, s_, a] * hv[a]
            capm[s_, s2] = acc0
            if coupled:
                capm[m + s_, s2] = acc1
                acc = 0.0
                for a in range(n_T):
                    da = D[s_, 4 + a]
                    for bb in range(n_T):
                        acc += (Wsl[0, s_, 4 + a] * _gt(Gt, t0, da, D[s2, 4 + bb])
                                * Esl[1, s2, 4 + bb])
                capm[s_, m + s2] = acc
                capm[m + s_, m + s2] = 0.0


@njit(cache=True, nogil=True)
def run_kernel(X, nt, dt, beta, gamma, V, coupled, mw_a, c1_a, k1_a, implicit,
               ck_ptr, ck_idx, ck_dat, ut, rdiag, ks, n_tb, Gt, gt_lo, gt_hi, t0, G, Gc,
               cidx, cw, f_t,
               on, dofs, Nw, Nxw, Nxxw, bias0, trows, tw, dummy,
               pd, rec, F, hist_t, store_all, hist_all, record_kin, kin, banded_corr,
               lr_rows, lr_U, lr_D, lr_Y, lr_H):
    """Integrate steps 1..nt-1 from the state X (3, n); returns -1 or the blow-up step.

    Per-step arrays are time-major, so that one step's data are contiguous: ``on, bias0``
    (nt, n_w), the links ``dofs, Nw, Nxw, Nxxw`` (nt, n_w, 4), ``f_t`` (nt, n_t).
    ``mw_a, c1_a, k1_a`` (n_w,): the implicit wheel coefficients of each wheel; ``implicit``:
    any of them is non-zero; ``trows, tw`` (n_w, n_T): rows and weights of the columns of T;
    ``banded_corr``: apply the contact correction through the banded factor (``O(n b)``)
    instead of rows of the dense base inverse (``O(n)`` per contact entry; large models).
    ``gt_lo, gt_hi`` (n_t,): the columns ``gt_lo[i] <= j < gt_hi[i]`` outside which row ``i``
    of the train block ``Gt`` is zero (one block per vehicle). ``Gc, cidx, cw``: the
    track-bridge base inverse between contact DOFs (:func:`contact_window`), all the
    capacitance reads; ``G`` the dense base inverse, read only when ``banded_corr`` is
    false. ``ut, rdiag, ks``: the factor
    of :func:`banded_cholesky` of the banded part ``S_b`` of the track-bridge block.
    ``lr_*``: a constant low-rank damping term ``C_l = U D U^T`` on the rows ``lr_rows``
    (modal damping of the deck; ``r = 0`` columns: none), with ``Y = S_b^-1 U`` and ``H`` of
    the Woodbury identity (``G`` then holds the full inverse).
    """
    n = X.shape[1]
    n_w = on.shape[1]
    n_t = Gt.shape[0]
    n_T = trows.shape[1] if coupled else 0
    ent = 4 + n_T
    nl = 2 if coupled else 1
    bu = beta * dt * dt
    bv = gamma * dt
    Z = np.zeros(2 * n)  # [v~; u~], the predictors
    PV = Z[:n]
    PU = Z[n:]
    rp = np.zeros(n_tb + ut.shape[1])
    y0 = np.zeros(n)
    rt = np.zeros(max(n_t, 1))
    slots = np.zeros(n_w, dtype=np.int64)
    D = np.zeros((n_w, ent), dtype=np.int64)
    Wsl = np.zeros((2, n_w, ent))
    Esl = np.zeros((2, n_w, ent))
    bvec = np.zeros(2 * n_w)
    capm = np.zeros((2 * n_w, 2 * n_w))
    cs = np.zeros((n_w, n_w))  # Schur complement of the coupled capacitance
    lam_e = np.zeros((n_w, ent))  # sum_q lambda_q E_q per slot and entry
    hv = np.zeros(4)
    lam = np.zeros(2 * n_w)
    rc = np.zeros(n)
    n_lr = lr_U.shape[1]
    lw = np.zeros(max(n_lr, 1))
    lg = np.zeros(max(n_lr, 1))
    for k in range(1, nt):
        for i in range(n):
            ai = X[2, i]
            PV[i] = X[1, i] + dt * (1.0 - gamma) * ai
            PU[i] = X[0, i] + dt * X[1, i] + dt * dt * (0.5 - beta) * ai
        # r = f - [C K] [v~; u~]  (sparse rows), then y0 = S0^-1 r
        for i in range(n):
            s = 0.0
            for p in range(ck_ptr[i], ck_ptr[i + 1]):
                s -= ck_dat[p] * Z[ck_idx[p]]
            y0[i] = s
        if n_lr:
            _lowrank_history(y0, PV, lr_rows, lr_U, lr_D, lw, lg)
        for i in range(n_t):
            rt[i] = y0[t0 + i] + f_t[k, i]
        _profile_solve(ut, rdiag, ks, y0, n_tb, rp)
        if n_lr:
            _lowrank_solve(y0, lr_rows, lr_U, lr_Y, lr_H, n_tb, lw, lg)
        y0[dummy] = 0.0
        for i in range(n_t):
            s = 0.0
            for j in range(gt_lo[i], gt_hi[i]):
                s += Gt[i, j] * rt[j]
            y0[t0 + i] = s
        # wheels on the rail at this step
        m = 0
        for j in range(n_w):
            if on[k, j]:
                slots[m] = j
                m += 1
        for i in range(n):
            X[2, i] = y0[i]
        if m > 0:
            nm = nl * m
            for s_ in range(m):
                j = slots[s_]
                mw_i = mw_a[j]
                c1_i = c1_a[j]
                k1_i = k1_a[j]
                kap = gamma * dt * c1_i + beta * dt * dt * k1_i
                b0 = bias0[k, j]
                b1 = 0.0
                for a in range(4):
                    d = dofs[k, j, a]
                    d = dummy if d < 0 else d
                    D[s_, a] = d
                    N = Nw[k, j, a]
                    w = _weights(N, Nxw[k, j, a], Nxxw[k, j, a], V)
                    Au, Av, Aa = _coefficients(w, mw_i, c1_i, k1_i)
                    R = Aa + bv * Av + bu * Au
                    b0 += -Av * PV[d] - Au * PU[d] - R * y0[d]
                    Wsl[0, s_, a] = R
                    Esl[0, s_, a] = N
                    if coupled:
                        Su, Sv, _ = _coefficients(w, 0.0, c1_i, k1_i)  # suspension part
                        Q = -(bv * Sv + bu * Su)
                        b1 += Sv * PV[d] + Su * PU[d] - Q * y0[d]
                        Wsl[1, s_, a] = Q
                        Esl[1, s_, a] = 0.0
                if coupled:
                    for a in range(n_T):
                        d = trows[j, a]
                        Tw = tw[j, a]
                        D[s_, 4 + a] = d
                        b0 += c1_i * Tw * PV[d] + k1_i * Tw * PU[d] + kap * Tw * y0[d]
                        Wsl[0, s_, 4 + a] = -kap * Tw
                        Esl[0, s_, 4 + a] = 0.0
                        Wsl[1, s_, 4 + a] = 0.0
                        Esl[1, s_, 4 + a] = Tw
                bvec[s_] = b0
                if coupled:
                    bvec[m + s_] = b1
            if implicit and coupled:
                # [[I + P, B], [Q, I]] [l0; l1] = [b0; b1]: eliminate l1 = b1 - Q l0 and solve
                # the m x m Schur complement (I + P - B Q) l0 = b0 - B b1 (B: per car)
                _capacitance(Gc, cidx, cw, Gt, t0, D, Wsl, Esl, m, coupled, n_T, capm, hv)
                for i in range(m):
                    for j in range(m):
                        cs[i, j] = capm[i, j]
                    cs[i, i] += 1.0
                    s = bvec[i]
                    for q in range(m):
                        bq = capm[i, m + q]
                        if bq != 0.0:
                            s -= bq * bvec[m + q]
                            for j in range(m):
                                cs[i, j] -= bq * capm[m + q, j]
                    lam[i] = s
                _lu_solve(cs, lam, m)
                for i in range(m):
                    s = bvec[m + i]
                    for j in range(m):
                        s -= capm[m + i, j] * lam[j]
                    lam[m + i] = s
            elif implicit:
                _capacitance(Gc, cidx, cw, Gt, t0, D, Wsl, Esl, m, coupled, n_T, capm, hv)
                for i in range(nm):
                    capm[i, i] += 1.0
                    lam[i] = bvec[i]
                _lu_solve(capm, lam, nm)
            else:
                for i in range(nm):
                    lam[i] = bvec[i]
            for s_ in range(m):
                F[k, slots[s_]] = lam[s_]
                for a in range(ent):
                    e = lam[s_] * Esl[0, s_, a]
                    if coupled:
                        e += lam[m + s_] * Esl[1, s_, a]
                    lam_e[s_, a] = e
            if banded_corr:
                # a = y0 + S0^-1 (sum lambda E): the banded factor and the train inverse
                for i in range(n):
                    rc[i] = 0.0
                for s_ in range(m):
                    for a in range(ent):
                        rc[D[s_, a]] += lam_e[s_, a]
                _profile_solve(ut, rdiag, ks, rc, n_tb, rp)
                if n_lr:
                    _lowrank_solve(rc, lr_rows, lr_U, lr_Y, lr_H, n_tb, lw, lg)
                for i in range(n_tb):
                    X[2, i] += rc[i]
                for i in range(n_t):
                    s = 0.0
                    for j in range(gt_lo[i], gt_hi[i]):
                        s += Gt[i, j] * rc[t0 + j]
                    X[2, t0 + i] += s
            else:
                # a = y0 + G (sum lambda E): rows of the precomputed base inverse (symmetric)
                for s_ in range(m):
                    for a in range(ent):
                        e = lam_e[s_, a]
                        d = D[s_, a]
                        if e != 0.0 and d != dummy:
                            # G is block diagonal: a track row is zero on the train, a train
                            # row zero outside its own vehicle's block (gt_lo..gt_hi)
                            i0, i1 = (0, n_tb) if d < n_tb else (t0 + gt_lo[d - t0],
                                                                 t0 + gt_hi[d - t0])
                            for i in range(i0, i1):
                                X[2, i] += e * G[d, i]
        big = 0.0
        finite = True
        for i in range(n):
            ai = X[2, i]
            X[0, i] = PU[i] + bu * ai
            X[1, i] = PV[i] + bv * ai
            ui = abs(X[0, i])
            if ui > big:
                big = ui
            if not (abs(ai) < 1e300):
                finite = False
        for c in range(pd.size):
            rec[k, 0, c] = X[0, pd[c]]
            rec[k, 1, c] = X[1, pd[c]]
            rec[k, 2, c] = X[2, pd[c]]
        for i in range(n_t):
            hist_t[k, 0, i] = X[0, t0 + i]
            hist_t[k, 1, i] = X[1, t0 + i]
            hist_t[k, 2, i] = X[2, t0 + i]
        if store_all:
            for i in range(n):
                hist_all[k, 0, i] = X[0, i]
                hist_all[k, 1, i] = X[1, i]
                hist_all[k, 2, i] = X[2, i]
        if record_kin:
            for s_ in range(m):
                j = slots[s_]
                z0 = 0.0
                z1 = 0.0
                z2 = 0.0
                for a in range(4):
                    d = D[s_, a]
                    w = _weights(Nw[k, j, a], Nxw[k, j, a], Nxxw[k, j, a], V)
                    z0 += w[0][0] * X[0, d]
                    z1 += w[1][0] * X[0, d] + w[1][1] * X[1, d]
                    z2 += w[2][0] * X[0, d] + w[2][1] * X[1, d] + w[2][2] * X[2, d]
                kin[0, k, j] = z0
                kin[1, k, j] = z1
                kin[2, k, j] = z2
        if not finite or big > _BLOWUP:
            return k
    return -1
