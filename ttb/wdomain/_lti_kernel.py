"""Compiled Newmark loop along b for many complex columns (scales) of an LTI system.

Columns are independent (the system is time invariant). They are processed in groups of
``cpg`` columns whose real and imaginary parts form ``L = 2 cpg`` contiguous lanes: every matrix
coefficient is loaded once per step and applied to all lanes (a multi-right-hand-side
sweep the compiler vectorises). Groups run in parallel threads from the earliest start of their
columns; the streamed inverse transform is accumulated per group.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange

_BLOWUP = 1e150


@njit(cache=True, nogil=True, parallel=True, fastmath=True)
def lti_kernel(nb, dt, beta, gamma, ck_ptr, ck_idx, ck_dat, n, ut, rdiag, gstart, cpg,
               f_dofs, forcing, p_dofs, p_N, p_Q, probe_ptr, probe_idx, probe_w, rec0,
               rec_probe, kin_N, kin_Nx, kin_Nxx, kin_dofs, V, rec_kin, icw, ic_dofs,
               icwt_out, status):
    """Integrate every column group from rest at ``gstart[g]`` to ``nb - 1``.

    ``ck_*``: CSR of ``[C K]`` (n x 2n); ``ut, rdiag``: transposed banded Cholesky factor of
    ``S0`` (see :mod:`ttb.coupling._kernel`); forcing ``forcing[i, s, k]`` at DOF
    ``f_dofs[i]``; point forces ``p_Q[j, s, k]`` through ``N = p_N[j, k, :]`` at
    ``p_dofs[j, k, :]``; probes (CSR rows over DOFs) recorded from step ``rec0`` into
    ``rec_probe[q, c, s, k - rec0]``; wheel kinematics into ``rec_kin[c, j, s, k - rec0]``;
    streamed ``Re(sum_s icw[s] U_s)`` at ``ic_dofs`` into ``icwt_out[g, c, i, k]``.
    """
    S = icw.size
    n_groups = gstart.size
    L = 2 * cpg
    bw = ut.shape[1] - 1
    m_in = f_dofs.size
    n_w = p_dofs.shape[0]
    n_pr = probe_ptr.size - 1
    n_kw = kin_dofs.shape[0]
    n_ic = ic_dofs.size
    bu = beta * dt * dt
    bv = gamma * dt
    c_u = dt * dt * (0.5 - beta)
    c_v = dt * (1.0 - gamma)
    for g in prange(n_groups):
        s0 = g * cpg
        nc = min(cpg, S - s0)
        u = np.zeros((n, L))
        v = np.zeros((n, L))
        a = np.zeros((n, L))
        zv = np.zeros((n, L))
        zu = np.zeros((n, L))
        rp = np.zeros((n + bw, L))
        acc = np.zeros(L)
        for k in range(gstart[g], nb):
            for i in range(n):
                for ll in range(L):
                    zv[i, ll] = v[i, ll] + c_v * a[i, ll]
                    zu[i, ll] = u[i, ll] + dt * v[i, ll] + c_u * a[i, ll]
            for i in range(n):
                for ll in range(L):
                    acc[ll] = 0.0
                for p in range(ck_ptr[i], ck_ptr[i + 1]):
                    col = ck_idx[p]
                    cf = ck_dat[p]
                    if col < n:
                        for ll in range(L):
                            acc[ll] -= cf * zv[col, ll]
                    else:
                        cc = col - n
                        for ll in range(L):
                            acc[ll] -= cf * zu[cc, ll]
                for ll in range(L):
                    rp[bw + i, ll] = acc[ll]
            for i in range(m_in):
                d = f_dofs[i]
                for c in range(nc):
                    f = forcing[i, s0 + c, k]
                    rp[bw + d, 2 * c] += f.real
                    rp[bw + d, 2 * c + 1] += f.imag
            for j in range(n_w):
                for c4 in range(4):
                    d = p_dofs[j, k, c4]
                    if d >= 0:
                        N = p_N[j, k, c4]
                        for c in range(nc):
                            q = p_Q[j, s0 + c, k]
                            rp[bw + d, 2 * c] += N * q.real
                            rp[bw + d, 2 * c + 1] += N * q.imag
            # banded solve S0 a = r  (U^T U a = r), r in rp[bw:]
            for j in range(n):
                for ll in range(L):
                    acc[ll] = 0.0
                for c4 in range(bw):
                    w = ut[j, c4]
                    for ll in range(L):
                        acc[ll] += w * rp[j + c4, ll]
                rd = rdiag[j]
                for ll in range(L):
                    rp[bw + j, ll] = (rp[bw + j, ll] - acc[ll]) * rd
            for j in range(n - 1, -1, -1):
                rd = rdiag[j]
                for ll in range(L):
                    rp[bw + j, ll] *= rd
                for c4 in range(bw):
                    w = ut[j, c4]
                    for ll in range(L):
                        rp[j + c4, ll] -= w * rp[bw + j, ll]
            big = 0.0
            for j in range(n):
                for ll in range(L):
                    aj = rp[bw + j, ll]
                    a[j, ll] = aj
                    uj = zu[j, ll] + bu * aj
                    u[j, ll] = uj
                    v[j, ll] = zv[j, ll] + bv * aj
                    big = max(big, abs(uj))
            for j in range(bw):
                for ll in range(L):
                    rp[j, ll] = 0.0
            if not (big < _BLOWUP):
                status[g] = k
                break
            if k >= rec0:
                kk = k - rec0
                for q in range(n_pr):
                    for c in range(nc):
                        su = 0.0j
                        sv = 0.0j
                        sa = 0.0j
                        for p in range(probe_ptr[q], probe_ptr[q + 1]):
                            d = probe_idx[p]
                            w = probe_w[p]
                            su += w * (u[d, 2 * c] + 1j * u[d, 2 * c + 1])
                            sv += w * (v[d, 2 * c] + 1j * v[d, 2 * c + 1])
                            sa += w * (a[d, 2 * c] + 1j * a[d, 2 * c + 1])
                        rec_probe[q, 0, s0 + c, kk] = su
                        rec_probe[q, 1, s0 + c, kk] = sv
                        rec_probe[q, 2, s0 + c, kk] = sa
                for j in range(n_kw):
                    for c in range(nc):
                        z0 = 0.0j
                        z1 = 0.0j
                        z2 = 0.0j
                        for c4 in range(4):
                            d = kin_dofs[j, k, c4]
                            if d >= 0:
                                N = kin_N[j, k, c4]
                                Nx = kin_Nx[j, k, c4]
                                Nxx = kin_Nxx[j, k, c4]
                                uu = u[d, 2 * c] + 1j * u[d, 2 * c + 1]
                                vv = v[d, 2 * c] + 1j * v[d, 2 * c + 1]
                                aa = a[d, 2 * c] + 1j * a[d, 2 * c + 1]
                                z0 += N * uu
                                z1 += N * vv + V * Nx * uu
                                z2 += N * aa + 2.0 * V * Nx * vv + V * V * Nxx * uu
                        rec_kin[0, j, s0 + c, kk] = z0
                        rec_kin[1, j, s0 + c, kk] = z1
                        rec_kin[2, j, s0 + c, kk] = z2
            for i in range(n_ic):
                d = ic_dofs[i]
                s_u = 0.0
                s_v = 0.0
                s_a = 0.0
                for c in range(nc):
                    wr = icw[s0 + c].real
                    wi = icw[s0 + c].imag
                    s_u += wr * u[d, 2 * c] - wi * u[d, 2 * c + 1]
                    s_v += wr * v[d, 2 * c] - wi * v[d, 2 * c + 1]
                    s_a += wr * a[d, 2 * c] - wi * a[d, 2 * c + 1]
                icwt_out[g, 0, i, k] += s_u
                icwt_out[g, 1, i, k] += s_v
                icwt_out[g, 2, i, k] += s_a
