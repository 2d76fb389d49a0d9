"""Compiled time loop of the coupled Woodbury stepper for many right-hand sides (numba).

The arithmetic of :func:`ttb.solvers._kernel.run_kernel` (coupled mode) with every state and
load carrying a trailing axis of irregularity realisations, split in two:

* :func:`prepare_contacts` forms what depends on time only, once per step for every
  realisation: the wheels on the rail, their contact weights and the LU factors of the
  capacitance matrix;
* :func:`advance_block` integrates one block of :data:`BLOCK` realisations over a range of
  steps: the predictors, the sparse history product, the base solve through the sparse
  Cholesky factor, the contact forces and their correction. Every quantity of a block is an
  explicit SIMD vector of its ``B`` lanes (:mod:`ttb.solvers.wdomain._simd`), contiguous in
  memory, so each sparse entry costs one vector load and one fused multiply-add for all the
  block's realisations (numba's loop vectoriser leaves such loops scalar).

Before the first wheel reaches the rail the track is exactly at rest and only the train is
stepped. The irregularity loads are read from :class:`ttb.model.irregularity.WheelSeries`
grid values through each wheel's stencil. See :mod:`ttb.solvers.batch`.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ttb.solvers._kernel import _BLOWUP, _capacitance, _coefficients, _weights
from ttb.solvers._linalg import lu_factor
from ttb.solvers.wdomain._simd import (
    uget,
    vabs,
    vadd,
    vfma,
    vhmax,
    vhsum,
    vload,
    vmax,
    vmul,
    vsplat32,
    vstore,
    vsub,
)

#: Realisations per block: the lanes of one explicit SIMD vector (four AVX2 registers).
BLOCK = 32
_W = BLOCK
_splat = vsplat32


@njit(cache=True, nogil=True)
def prepare_contacts(k0, k1, dt, beta, gamma, V, mw_a, c1_a, k1_a, on, dofs, Nw, Nxw, Nxxw,
                     trows, tw, dummy, Gc, cidx, cw, Gt, t0, mcount, slots, D, cf, Esl, LU,
                     piv):
    """Contact data of steps ``k0..k1-1`` (row ``kk = k - k0`` of every output).

    ``mcount[kk]`` wheels on the rail, ``slots[kk, :m]`` which; per slot and entry ``e``
    (4 rail DOFs, then the rows of the wheel's column of T) the DOF ``D``, the factors ``cf``
    of ``(v~, u~, y0)`` at that DOF in the two contact equations, the force directions
    ``Esl``; ``LU, piv`` the factors of ``I + W G E`` (``G`` read from the contact window
    ``Gc, cidx, cw`` and the train block ``Gt`` from row ``t0``).
    """
    n_w = on.shape[0]
    n_T = trows.shape[1]
    ent = 4 + n_T
    bu = beta * dt * dt
    bv = gamma * dt
    Ds = np.zeros((n_w, ent), dtype=np.int64)
    Wsl = np.zeros((2, n_w, ent))
    Es = np.zeros((2, n_w, ent))
    capm = np.zeros((2 * n_w, 2 * n_w))
    hv = np.zeros(4)
    for k in range(k0, k1):
        kk = k - k0
        m = 0
        for j in range(n_w):
            if on[j, k]:
                slots[kk, m] = j
                m += 1
        mcount[kk] = m
        if m == 0:
            continue
        for s_ in range(m):
            j = slots[kk, s_]
            c1_i = c1_a[j]
            k1_i = k1_a[j]
            kap = bv * c1_i + bu * k1_i
            for a in range(4):  # the rail DOFs under the wheel
                Ds[s_, a] = dummy if dofs[j, k, a] < 0 else dofs[j, k, a]
                w = _weights(Nw[j, k, a], Nxw[j, k, a], Nxxw[j, k, a], V)
                # wheel force: -(Au u + Av v + Aa a); suspension part Su u + Sv v
                Au, Av, Aa = _coefficients(w, mw_a[j], c1_i, k1_i)
                Su, Sv, _ = _coefficients(w, 0.0, c1_i, k1_i)
                cf[kk, s_, a, 0], cf[kk, s_, a, 1] = -Av, -Au
                cf[kk, s_, a, 3], cf[kk, s_, a, 4] = Sv, Su
                Wsl[0, s_, a] = Aa + bv * Av + bu * Au  # R: the implicit part
                Wsl[1, s_, a] = -(bv * Sv + bu * Su)  # Q
                cf[kk, s_, a, 2], cf[kk, s_, a, 5] = -Wsl[0, s_, a], -Wsl[1, s_, a]
                Es[0, s_, a] = Nw[j, k, a]
                Es[1, s_, a] = 0.0
            for a in range(n_T):
                e = 4 + a
                Tw = tw[j, a]
                Ds[s_, e] = trows[j, a]
                cf[kk, s_, e, 0] = c1_i * Tw
                cf[kk, s_, e, 1] = k1_i * Tw
                cf[kk, s_, e, 2] = kap * Tw
                for q in range(3, 6):
                    cf[kk, s_, e, q] = 0.0
                Wsl[0, s_, e] = -kap * Tw
                Es[0, s_, e] = 0.0
                Wsl[1, s_, e] = 0.0
                Es[1, s_, e] = Tw
            for e in range(ent):
                D[kk, s_, e] = Ds[s_, e]
                Esl[kk, 0, s_, e] = Es[0, s_, e]
                Esl[kk, 1, s_, e] = Es[1, s_, e]
        _capacitance(Gc, cidx, cw, Gt, t0, Ds, Wsl, Es, m, True, n_T, capm, hv)
        nm = 2 * m
        for i in range(nm):
            capm[i, i] += 1.0
            for c in range(nm):
                LU[kk, i, c] = capm[i, c]
        lu_factor(LU[kk], piv[kk], nm)


@njit(inline="always")
def _csr_dot(ptr, idx, dat, i, src, off):
    """``sum_p dat[p] src[off + idx[p]]`` over row ``i`` (a block vector; one chain, so the
    wide vector and its operand stay in registers)."""
    a = _splat(0.0)
    for p in range(ptr[i], ptr[i + 1]):
        a = vfma(vload(src, (off + uget(idx, p)) * _W, a), uget(dat, p), a)
    return a


@njit(inline="always")
def _cholesky_solve(uc_ptr, uc_idx, uc_dat, ur_ptr, ur_idx, ur_dat, rdiag, n_tb, R):
    """Solve U^T U X = R[:n_tb] in place. ``uc`` holds U's strictly upper part by columns and
    ``ur`` by rows, each entry scaled by ``-1 / U[j, j]`` of its row j of the sweep: then
    ``x_j = R_j / U[j, j] + sum scaled entries x_i``, one chain of fused multiply-adds whose
    last term is the row just solved (the only one it waits for)."""
    z = _splat(0.0)
    for j in range(n_tb):  # forward: y_j = (r_j - sum_i U[i, j] y_i) / U[j, j]
        y = vmul(vload(R, j * _W, z), uget(rdiag, j))
        for p in range(uc_ptr[j], uc_ptr[j + 1]):  # rows ascending: the newest last
            y = vfma(vload(R, uget(uc_idx, p) * _W, z), uget(uc_dat, p), y)
        vstore(R, j * _W, y)
    for j in range(n_tb - 1, -1, -1):  # back: x_j = (y_j - sum_k U[j, k] x_k) / U[j, j]
        x = vmul(vload(R, j * _W, z), uget(rdiag, j))
        for p in range(ur_ptr[j + 1] - 1, ur_ptr[j] - 1, -1):  # columns descending
            x = vfma(vload(R, uget(ur_idx, p) * _W, z), uget(ur_dat, p), x)
        vstore(R, j * _W, x)


@njit(inline="always")
def _train_solve(gt_ptr, gt_idx, gt_dat, n_t, t0, rt, dst):
    """``dst[t0 + i] = sum_j Gt[i, j] rt[j]``: the inverse of the train block (sparse)."""
    for i in range(n_t):
        vstore(dst, (t0 + i) * _W, _csr_dot(gt_ptr, gt_idx, gt_dat, i, rt, 0))


@njit(inline="always")
def _stencil(gs, start, taps):
    """``sum_i taps[i] gs[start + i]`` (a wheel's irregularity load, block vectors)."""
    a = _splat(0.0)
    for i in range(taps.shape[0]):
        a = vfma(vload(gs, (start + i) * _W, a), taps[i], a)
    return a


@njit(inline="always")
def _unpack(buf, nq, nk, dst, nt, k0):
    """Records of ``nk`` steps, step-major in ``buf`` (nk, nq, B), into ``dst`` (B, nq, nt)
    from step ``k0``: each realisation's history contiguous (read in order, written along
    ``B`` short runs)."""
    for q in range(nq):
        for kk in range(nk):
            src = (kk * nq + q) * _W
            for i in range(_W):
                dst[(i * nq + q) * nt + k0 + kk] = buf[src + i]


@njit(inline="always")
def _lu_apply(A, piv, bv, nm):
    """:func:`ttb.solvers._linalg.lu_apply` on block vectors ``bv[c * B : (c + 1) * B]``."""
    z = _splat(0.0)
    for c in range(nm):
        p = piv[c]
        x = vload(bv, p * _W, z)
        if p != c:
            vstore(bv, p * _W, vload(bv, c * _W, z))
            vstore(bv, c * _W, x)
        for i in range(c + 1, nm):
            f = A[i, c]
            if f != 0.0:
                vstore(bv, i * _W, vfma(x, -f, vload(bv, i * _W, z)))
    for c in range(nm - 1, -1, -1):
        x = vload(bv, c * _W, z)
        for q in range(c + 1, nm):
            x = vfma(vload(bv, q * _W, z), -A[c, q], x)
        vstore(bv, c * _W, vmul(x, 1.0 / A[c, c]))


@njit(cache=True, nogil=True)
def advance_block(X, k0, k1, k_on, dt, beta, gamma, ck_ptr, ck_idx, ck_dat, uc_ptr, uc_idx,
                  uc_dat, ur_ptr, ur_idx, ur_dat, rdiag, n_tb, gt_ptr, gt_idx, gt_dat, t0,
                  mcount, slots, D, cf, Esl, LU, piv, c1_a, k1_a, W, gs, n_g, gbase, gtaps,
                  stride, qrows, on, trows, tw, dummy, pd, tpd, rec, rect, F, Z, y0, cor, rt,
                  qb, bv, recb, rectb, Fb):
    """Integrate steps ``k0..k1-1`` of one block of :data:`BLOCK` realisations; -1, or
    ``k1 - 1`` if the state has blown up by then.

    Every block array is flat, entry ``i`` the vector ``[i * B, (i + 1) * B)`` of the
    block's lanes: the state ``X`` (rows u, v, a of ``n`` entries each), the irregularity
    grid ``gs`` (n_c rows of ``n_g`` nodes). The records are realisation-major (lane ``l``'s
    history contiguous): ``rec`` (B, 3, n_probe, nt) at the DOFs ``pd``, ``rect`` (B, n_tpd,
    nt) accelerations at the state rows ``tpd`` and ``F`` (B, n_w, nt) the wheel-rail forces
    (Eq. 18 on rigid ground); the steps of the range are gathered step-major in ``recb,
    rectb, Fb`` and unpacked at its end. The scratch: ``Z`` [v~; u~], ``y0``, ``cor``,
    ``rt``, ``qb`` (W minus each wheel's load), ``bv`` (the contact right-hand sides).
    The contact data of step ``k`` are row ``k - k0`` of :func:`prepare_contacts`' outputs;
    wheel ``j``'s loads ``k_1 z + c_1 z'`` and ``k_1 z + c_1 z' + m_w z''`` are the
    stencils ``gtaps[j]`` over the rows ``qrows[j]`` of ``gs`` from node ``gbase[j] + stride
    k``. Steps before ``k_on`` (no wheel on the rail yet) step the train alone.
    """
    n = X.size // (3 * _W)
    n_w = on.shape[0]
    n_t = n - t0
    n_T = trows.shape[1]
    ent = 4 + n_T
    n_pd = pd.size
    n_tpd = tpd.size
    nt = on.shape[1]
    bu = beta * dt * dt
    bv_ = gamma * dt
    cv = dt * (1.0 - gamma)
    cu = dt * dt * (0.5 - beta)
    z = _splat(0.0)
    U0, V0, A0 = 0, n * _W, 2 * n * _W
    for k in range(k0, k1):
        kk = k - k0
        lo = t0 if k < k_on else 0  # the track rows stay exactly zero until then
        for i in range(lo, n):
            a_ = vload(X, A0 + i * _W, z)
            v_ = vload(X, V0 + i * _W, z)
            vstore(Z, i * _W, vfma(a_, cv, v_))
            vstore(Z, (n + i) * _W, vfma(a_, cu, vfma(v_, dt, vload(X, U0 + i * _W, z))))
        for i in range(lo, n):  # y0 = -[C K] [v~; u~]
            vstore(y0, i * _W, vmul(_csr_dot(ck_ptr, ck_idx, ck_dat, i, Z, 0), -1.0))
        for i in range(n_t):
            vstore(rt, i * _W, vload(y0, (t0 + i) * _W, z))
        for j in range(n_w):  # irregularity loads: T (k_1 z + c_1 z') on the train
            g0 = gbase[j] + stride * k
            q1 = _stencil(gs, qrows[j, 0] * n_g + g0, gtaps[j])
            for a in range(n_T):
                r = trows[j, a] - t0
                vstore(rt, r * _W, vfma(q1, tw[j, a], vload(rt, r * _W, z)))
            q2 = _stencil(gs, qrows[j, 1] * n_g + g0, gtaps[j])
            vstore(qb, j * _W, vsub(_splat(W[j]), q2))
        if lo == 0:
            _cholesky_solve(uc_ptr, uc_idx, uc_dat, ur_ptr, ur_idx, ur_dat, rdiag, n_tb, y0)
            vstore(y0, dummy * _W, z)
        _train_solve(gt_ptr, gt_idx, gt_dat, n_t, t0, rt, y0)
        for i in range(lo, n):
            vstore(X, A0 + i * _W, vload(y0, i * _W, z))
        m = mcount[kk]
        if m > 0:
            for s_ in range(m):
                j = slots[kk, s_]
                for q in range(2):  # the two contact equations, one accumulator each
                    b = vload(qb, j * _W, z) if q == 0 else z
                    for e in range(ent):
                        d = D[kk, s_, e] * _W
                        b = vfma(vload(Z, d, z), cf[kk, s_, e, 3 * q], b)
                        b = vfma(vload(Z, n * _W + d, z), cf[kk, s_, e, 3 * q + 1], b)
                        b = vfma(vload(y0, d, z), cf[kk, s_, e, 3 * q + 2], b)
                    vstore(bv, (q * m + s_) * _W, b)
            _lu_apply(LU[kk], piv[kk], bv, 2 * m)  # the contact forces lambda
            for i in range(n):
                vstore(cor, i * _W, z)
            for s_ in range(m):
                vstore(Fb, (kk * n_w + slots[kk, s_]) * _W, vload(bv, s_ * _W, z))
                for e in range(ent):  # rail entries carry lambda_0, train entries lambda_1
                    d = D[kk, s_, e] * _W
                    q = 0 if e < 4 else 1
                    vstore(cor, d, vfma(vload(bv, (q * m + s_) * _W, z), Esl[kk, q, s_, e],
                                        vload(cor, d, z)))
            # a = y0 + S0^-1 (sum lambda E): the sparse factor and the train block
            for i in range(n_t):
                vstore(rt, i * _W, vload(cor, (t0 + i) * _W, z))
            _cholesky_solve(uc_ptr, uc_idx, uc_dat, ur_ptr, ur_idx, ur_dat, rdiag, n_tb, cor)
            vstore(cor, dummy * _W, z)
            _train_solve(gt_ptr, gt_idx, gt_dat, n_t, t0, rt, cor)
            for i in range(n):
                o = A0 + i * _W
                vstore(X, o, vadd(vload(X, o, z), vload(cor, i * _W, z)))
        for i in range(lo, n):
            a_ = vload(X, A0 + i * _W, z)
            vstore(X, U0 + i * _W, vfma(a_, bu, vload(Z, (n + i) * _W, z)))
            vstore(X, V0 + i * _W, vfma(a_, bv_, vload(Z, i * _W, z)))
        for j in range(n_w):  # wheels on rigid ground: Eq. 18 with the train's motion
            if not on[j, k]:
                acc = vload(qb, j * _W, z)
                for a in range(n_T):
                    r = trows[j, a] * _W
                    acc = vfma(vload(X, U0 + r, z), k1_a[j] * tw[j, a], acc)
                    acc = vfma(vload(X, V0 + r, z), c1_a[j] * tw[j, a], acc)
                vstore(Fb, (kk * n_w + j) * _W, acc)
        for r in range(3):
            for c in range(n_pd):
                vstore(recb, ((kk * 3 + r) * n_pd + c) * _W, vload(X, (r * n + pd[c]) * _W, z))
        for c in range(n_tpd):
            vstore(rectb, (kk * n_tpd + c) * _W, vload(X, A0 + tpd[c] * _W, z))
    nk = k1 - k0
    _unpack(recb, 3 * n_pd, nk, rec, nt, k0)
    _unpack(rectb, n_tpd, nk, rect, nt, k0)
    _unpack(Fb, n_w, nk, F, nt, k0)
    # blow-up check at the end of the range (a state that explodes stays so)
    big = z
    chk = z  # a * 0 summed: NaN as soon as an acceleration is not finite
    for i in range(n):
        big = vmax(big, vabs(vload(X, U0 + i * _W, z)))
        chk = vfma(vload(X, A0 + i * _W, z), 0.0, chk)
    if not (vhsum(chk) == 0.0) or vhmax(big) > _BLOWUP:
        return k1 - 1
    return -1
