"""Compiled loops of the moving-mass integrator along b, see :mod:`ttb.wdomain.moving_mass`.

Real arithmetic throughout: a complex column (one scale) is two real columns (its real and
imaginary parts, interleaved as in NumPy's float view of a complex array), since every
matrix of the system is real. The state of a block of ``L`` scales is ``X (3, n, 2 L)``
(rows ``u, v, a``), the columns innermost so that every inner loop is a contiguous
vectorisable sweep over the columns.

The per-step contact data (active wheels, their interpolation weights, the capacitance
inverse of the Woodbury update) depend on the step only, not on the column: they are
prepared once by :func:`prepare_contact` and shared by all columns and all threads.
"""

from __future__ import annotations

import numpy as np
from numba import njit

# |u| beyond which a column is declared exploding (wavelet coefficients of displacements).
_BLOWUP = 1e20

_FM = {"contract"}  # allow fused multiply-add, keep IEEE semantics for NaN/inf checks


@njit(cache=True, nogil=True, fastmath=_FM)
def banded_solve_many(lf, lb, rdiag, R, w):
    """Solve ``U^T U X = R`` in place for the columns ``R[:, :w]``.

    ``U`` is the upper banded Cholesky factor (half-bandwidth ``b``) of ``S0 = U^T U``:
    ``lf[j, kk] = U[j - b + kk, j]`` (``kk < b``, zero where ``j - b + kk < 0``: the transposed
    layout of :mod:`ttb.coupling._kernel`), ``lb[j, t] = U[j, j + 1 + t]`` (zero beyond
    ``n``), ``rdiag = 1 / diag(U)``. Both sweeps are in dot form, four band entries at a time:
    every inner loop is a contiguous sweep over the ``w`` columns of one row of ``R``.
    """
    n = R.shape[0]
    b = lf.shape[1]
    for j in range(n):  # forward: U^T y = r
        kk = b - j if j < b else 0
        rj = R[j]
        while kk + 4 <= b:
            i = j - b + kk
            f0 = lf[j, kk]
            f1 = lf[j, kk + 1]
            f2 = lf[j, kk + 2]
            f3 = lf[j, kk + 3]
            r0 = R[i]
            r1 = R[i + 1]
            r2 = R[i + 2]
            r3 = R[i + 3]
            for c in range(w):
                rj[c] -= f0 * r0[c] + f1 * r1[c] + f2 * r2[c] + f3 * r3[c]
            kk += 4
        while kk < b:
            f0 = lf[j, kk]
            r0 = R[j - b + kk]
            for c in range(w):
                rj[c] -= f0 * r0[c]
            kk += 1
        d = rdiag[j]
        for c in range(w):
            rj[c] *= d
    for j in range(n - 1, -1, -1):  # back: U x = y
        tm = n - 1 - j
        if tm > b:
            tm = b
        rj = R[j]
        t = 0
        while t + 4 <= tm:
            f0 = lb[j, t]
            f1 = lb[j, t + 1]
            f2 = lb[j, t + 2]
            f3 = lb[j, t + 3]
            r0 = R[j + 1 + t]
            r1 = R[j + 2 + t]
            r2 = R[j + 3 + t]
            r3 = R[j + 4 + t]
            for c in range(w):
                rj[c] -= f0 * r0[c] + f1 * r1[c] + f2 * r2[c] + f3 * r3[c]
            t += 4
        while t < tm:
            f0 = lb[j, t]
            r0 = R[j + 1 + t]
            for c in range(w):
                rj[c] -= f0 * r0[c]
            t += 1
        d = rdiag[j]
        for c in range(w):
            rj[c] *= d


@njit(cache=True, nogil=True)
def prepare_contact(dofs, Nw, Nxw, Nxxw, Gc, cidx, dt, beta, gamma, V, mw):
    """Step-only contact data of the moving added mass.

    Parameters
    ----------
    dofs, Nw, Nxw, Nxxw : (n_w, nb, 4)
        Rail interpolation under every wheel (dof -1: none, weight ignored).
    Gc : (n, n_c)
        Columns of ``S0^-1`` at the contact DOFs (``cidx[dof]`` is the column of ``dof``);
        unused (may be empty) when ``mw == 0``.

    Returns
    -------
    mk (nb,) number of active wheels; wid (nb, mx) their indices; D (nb, mx, 4) DOFs (an
    entry without DOF is redirected to a valid DOF of the same wheel with zero weights);
    N, Nx, Nxx (nb, mx, 4); R, Av, Au (nb, mx, 4) the Woodbury row (acceleration form) and
    the history weights of ``v~, u~``; capinv (nb, mx, mx) the inverse capacitance
    ``(I + R G N^T)^-1``; nu (nb,) number of distinct contact DOFs; uc (nb, 4 mx) their
    columns in ``Gc``; umap (nb, mx, 4) the slot in ``uc`` of each entry.
    """
    n_w, nb, _ = dofs.shape
    mk = np.zeros(nb, dtype=np.int64)
    for k in range(nb):
        c = 0
        for j in range(n_w):
            for a in range(4):
                if dofs[j, k, a] >= 0:
                    c += 1
                    break
        mk[k] = c
    mx = max(1, int(mk.max()))
    wid = np.zeros((nb, mx), dtype=np.int64)
    D = np.zeros((nb, mx, 4), dtype=np.int64)
    N = np.zeros((nb, mx, 4))
    Nx = np.zeros((nb, mx, 4))
    Nxx = np.zeros((nb, mx, 4))
    R = np.zeros((nb, mx, 4))
    Av = np.zeros((nb, mx, 4))
    Au = np.zeros((nb, mx, 4))
    implicit = mw != 0.0
    capinv = np.zeros((nb if implicit else 1, mx, mx))
    nu = np.zeros(nb, dtype=np.int64)
    uc = np.zeros((nb, 4 * mx), dtype=np.int64)
    udof = np.zeros(4 * mx, dtype=np.int64)
    umap = np.zeros((nb, mx, 4), dtype=np.int64)
    bu = beta * dt * dt
    cap = np.zeros((mx, mx))
    for k in range(nb):
        m = 0
        nuk = 0
        for j in range(n_w):
            d0 = -1
            for a in range(4):
                if dofs[j, k, a] >= 0:
                    d0 = dofs[j, k, a]
                    break
            if d0 < 0:
                continue
            wid[k, m] = j
            for a in range(4):
                d = dofs[j, k, a]
                if d >= 0:
                    n_ = Nw[j, k, a]
                    nx = Nxw[j, k, a]
                    nxx = Nxxw[j, k, a]
                else:
                    d = d0
                    n_ = 0.0
                    nx = 0.0
                    nxx = 0.0
                D[k, m, a] = d
                N[k, m, a] = n_
                Nx[k, m, a] = nx
                Nxx[k, m, a] = nxx
                R[k, m, a] = (mw * n_ + 2.0 * gamma * dt * V * mw * nx
                              + bu * mw * V * V * nxx)
                Av[k, m, a] = 2.0 * V * mw * nx
                Au[k, m, a] = mw * V * V * nxx
                slot = -1
                for u in range(nuk):
                    if udof[u] == d:
                        slot = u
                        break
                if slot < 0:
                    slot = nuk
                    udof[nuk] = d
                    uc[k, nuk] = cidx[d]
                    nuk += 1
                umap[k, m, a] = slot
            m += 1
        nu[k] = nuk
        if implicit and m > 0:
            # cap[i, j] = delta_ij + sum_ab R[i, a] G[D_ia, D_jb] N[j, b]
            for i in range(m):
                for j in range(m):
                    s = 0.0
                    for a in range(4):
                        ra = R[k, i, a]
                        if ra != 0.0:
                            da = D[k, i, a]
                            for b in range(4):
                                s += ra * Gc[da, cidx[D[k, j, b]]] * N[k, j, b]
                    cap[i, j] = s + (1.0 if i == j else 0.0)
            capinv[k, :m, :m] = np.linalg.inv(cap[:m, :m])
    return mk, wid, D, N, Nx, Nxx, R, Av, Au, capinv, nu, uc, umap


@njit(cache=True, nogil=True, fastmath=_FM)
def run_block(cols, starts, nb, dt, beta, gamma, V, implicit, crossover,
              rp, ci, cv, kv, lf, lb, rdiag,
              fd, fv, has_forcing, Qv, has_q, has_point,
              mk, wid, D, N, Nx, Nxx, R, Av, Au, capinv, nu, uc, umap, Gc,
              pdofs, pw, pk, rec0, out_p,
              want_kin, out_kin,
              iw, idofs, out_i):
    """Integrate the columns ``cols`` (sorted by ``starts``) over the b-grid.

    ``fv, Qv`` are float views (..., S, 2 nb) of the complex forcing and point forces,
    ``out_p (P, 3, S, 2 (nb - rec0))`` and ``out_kin (3, n_w, S, 2 (nb - rec0))`` float views
    of the complex outputs from step ``rec0`` on (columns of this block only are written),
    ``out_i (3, k, nb)`` this block's part of the streamed ICWT sums, ``iw (S, 2)`` the real
    and imaginary ICWT weights.
    Returns ``-1``, or the first step at which the state became non-finite or exploded.
    """
    n = rp.size - 1
    L = cols.size
    W = 2 * L
    X = np.zeros((3, n, W))
    Rb = np.zeros((n, W))
    R2 = np.zeros((n, W))
    mx = wid.shape[1]
    lam = np.zeros((mx, W))
    ev = np.zeros((mx, W))
    eu = np.zeros((uc.shape[1], W))
    bu = beta * dt * dt
    bv = gamma * dt
    c_v = dt * (1.0 - gamma)
    c_u = dt * dt * (0.5 - beta)
    n_in = fd.size
    P = pk.size
    n_i = idofs.size
    act = 0
    for k in range(nb):
        while act < L and starts[act] <= k:
            act += 1
        if act == 0:
            continue
        w = 2 * act
        # predictors in place: X[0] = u~, X[1] = v~
        for i in range(n):
            for c in range(w):
                a = X[2, i, c]
                X[0, i, c] += dt * X[1, i, c] + c_u * a
                X[1, i, c] += c_v * a
        # r = f - C v~ - K u~
        for i in range(n):
            ri = Rb[i]
            for c in range(w):
                ri[c] = 0.0
            p = rp[i]
            while p + 2 <= rp[i + 1]:
                c0 = cv[p]
                k0 = kv[p]
                c1 = cv[p + 1]
                k1 = kv[p + 1]
                v0 = X[1, ci[p]]
                u0 = X[0, ci[p]]
                v1 = X[1, ci[p + 1]]
                u1 = X[0, ci[p + 1]]
                for c in range(w):
                    ri[c] -= c0 * v0[c] + k0 * u0[c] + c1 * v1[c] + k1 * u1[c]
                p += 2
            if p < rp[i + 1]:
                c0 = cv[p]
                k0 = kv[p]
                v0 = X[1, ci[p]]
                u0 = X[0, ci[p]]
                for c in range(w):
                    ri[c] -= c0 * v0[c] + k0 * u0[c]
        if has_forcing:
            for q in range(n_in):
                d = fd[q]
                for l_ in range(act):
                    s = cols[l_]
                    Rb[d, 2 * l_] += fv[q, s, 2 * k]
                    Rb[d, 2 * l_ + 1] += fv[q, s, 2 * k + 1]
        m = mk[k] if has_point else 0
        # b = Q - Av v~ - Au u~ (the contact force but for the implicit part - R a)
        for i in range(m):
            j = wid[k, i]
            if has_q:
                for l_ in range(act):
                    s = cols[l_]
                    ev[i, 2 * l_] = Qv[j, s, 2 * k]
                    ev[i, 2 * l_ + 1] = Qv[j, s, 2 * k + 1]
            else:
                for c in range(w):
                    ev[i, c] = 0.0
            if implicit:
                for a in range(4):
                    d = D[k, i, a]
                    fa = Av[k, i, a]
                    fu = Au[k, i, a]
                    if fa != 0.0 or fu != 0.0:
                        for c in range(w):
                            ev[i, c] -= fa * X[1, d, c] + fu * X[0, d, c]
        if m > 0 and not implicit:
            # moving forces only: r += N^T Q before the one solve
            for i in range(m):
                for a in range(4):
                    d = D[k, i, a]
                    f = N[k, i, a]
                    if f != 0.0:
                        for c in range(w):
                            Rb[d, c] += f * ev[i, c]
        banded_solve_many(lf, lb, rdiag, Rb, w)  # y0 = S0^-1 r
        if m > 0 and implicit:
            # e = b - R y0,  lambda = capinv e,  a = y0 + S0^-1 N^T lambda
            for i in range(m):
                for a in range(4):
                    d = D[k, i, a]
                    f = R[k, i, a]
                    if f != 0.0:
                        for c in range(w):
                            ev[i, c] -= f * Rb[d, c]
            for i in range(m):
                for c in range(w):
                    lam[i, c] = 0.0
                for j in range(m):
                    g = capinv[k, i, j]
                    for c in range(w):
                        lam[i, c] += g * ev[j, c]
            nuk = nu[k]
            if nuk < crossover:  # rows of the base inverse at the contact DOFs
                for u in range(nuk):
                    for c in range(w):
                        eu[u, c] = 0.0
                for i in range(m):
                    for a in range(4):
                        f = N[k, i, a]
                        if f != 0.0:
                            u = umap[k, i, a]
                            for c in range(w):
                                eu[u, c] += f * lam[i, c]
                for i in range(n):
                    ri = Rb[i]
                    u = 0
                    while u + 4 <= nuk:
                        g0 = Gc[i, uc[k, u]]
                        g1 = Gc[i, uc[k, u + 1]]
                        g2 = Gc[i, uc[k, u + 2]]
                        g3 = Gc[i, uc[k, u + 3]]
                        e0 = eu[u]
                        e1 = eu[u + 1]
                        e2 = eu[u + 2]
                        e3 = eu[u + 3]
                        for c in range(w):
                            ri[c] += g0 * e0[c] + g1 * e1[c] + g2 * e2[c] + g3 * e3[c]
                        u += 4
                    while u < nuk:
                        g0 = Gc[i, uc[k, u]]
                        e0 = eu[u]
                        for c in range(w):
                            ri[c] += g0 * e0[c]
                        u += 1
            else:  # a second banded solve
                for i in range(n):
                    for c in range(w):
                        R2[i, c] = 0.0
                for i in range(m):
                    for a in range(4):
                        d = D[k, i, a]
                        f = N[k, i, a]
                        if f != 0.0:
                            for c in range(w):
                                R2[d, c] += f * lam[i, c]
                banded_solve_many(lf, lb, rdiag, R2, w)
                for i in range(n):
                    for c in range(w):
                        Rb[i, c] += R2[i, c]
        # correctors
        big = 0.0
        finite = True
        for i in range(n):
            for c in range(w):
                a = Rb[i, c]
                X[2, i, c] = a
                u = X[0, i, c] + bu * a
                X[0, i, c] = u
                X[1, i, c] += bv * a
                if abs(u) > big:
                    big = abs(u)
                if not (abs(a) < 1e300):
                    finite = False
        if not finite or not (big < _BLOWUP):
            return k
        # outputs
        kr = 2 * (k - rec0)
        for p in range(P if k >= rec0 else 0):
            for r in range(3):
                for l_ in range(act):
                    s = cols[l_]
                    zr = 0.0
                    zi = 0.0
                    for q in range(pk[p]):
                        d = pdofs[p, q]
                        f = pw[p, q]
                        zr += f * X[r, d, 2 * l_]
                        zi += f * X[r, d, 2 * l_ + 1]
                    out_p[p, r, s, kr] = zr
                    out_p[p, r, s, kr + 1] = zi
        if want_kin and k >= rec0:
            for i in range(m):
                j = wid[k, i]
                for l_ in range(act):
                    s = cols[l_]
                    for h in range(2):
                        c = 2 * l_ + h
                        z0 = 0.0
                        z1 = 0.0
                        z2 = 0.0
                        for a in range(4):
                            d = D[k, i, a]
                            f = N[k, i, a]
                            fx = Nx[k, i, a]
                            fxx = Nxx[k, i, a]
                            z0 += f * X[0, d, c]
                            z1 += f * X[1, d, c] + V * fx * X[0, d, c]
                            z2 += (f * X[2, d, c] + 2.0 * V * fx * X[1, d, c]
                                   + V * V * fxx * X[0, d, c])
                        out_kin[0, j, s, kr + h] = z0
                        out_kin[1, j, s, kr + h] = z1
                        out_kin[2, j, s, kr + h] = z2
        for q in range(n_i):
            d = idofs[q]
            for r in range(3):
                acc = 0.0
                for l_ in range(act):
                    s = cols[l_]
                    acc += iw[s, 0] * X[r, d, 2 * l_] - iw[s, 1] * X[r, d, 2 * l_ + 1]
                out_i[r, q, k] += acc
    return -1
