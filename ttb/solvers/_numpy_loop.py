"""The NumPy reference loop of the monolithic Woodbury stepper (``engine="numpy"``).

The arithmetic of the compiled loop (:mod:`ttb.solvers._kernel`) in vectorised chunks: the
time-only data of a chunk of steps (contact slots, weights, the capacitance inverses) are
formed together (:func:`prepare_chunk`), then every step is a handful of small dense products
with the dense base inverse ``G = S0^-1`` of :class:`ttb.solvers.monolithic.Stepper` (which
forms it on first use for a large model). A reference for tests and machines without numba.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttb.crossing import contact_coefficients, kinematic_weights, rail_kinematics

__all__ = ["prepare_chunk", "run_numpy", "CHUNK"]

#: Steps whose capacitance matrices are prepared together (memory ~ chunk * (2m)^2).
CHUNK = 256


def prepare_chunk(st: Any, k0: int, k1: int, forces: NDArray | None) -> dict[str, Any]:
    """Time-only data of steps ``k0..k1-1``: contact slots, weights, capacitance inverses."""
    p = st.prob
    ent = st.ent
    ks = np.arange(k0, k1)
    nc = ks.size
    m = int(st.on[:, k0:k1].sum(axis=0).max())
    out: dict[str, Any] = {"m": m}
    if m == 0:
        return out
    dt, be, ga, V = p.dt, p.beta, p.gamma, p.speed
    widx = st.first[ks][:, None] + np.arange(m)[None, :]  # (nc, m)
    inside = widx < p.n_w
    widx = np.where(inside, widx, 0)
    mw, c1, k1c = st._mw[widx], st._c1[widx], st._k1[widx]  # (nc, m)
    kk = ks[:, None]
    mask = inside & st.on[widx, kk]
    it = p.rail_interpolation(p.x_w[widx, kk])
    mk = mask[..., None]
    valid = mk & (it.dofs >= 0)
    N = np.where(valid, it.N, 0.0)
    Nx = np.where(valid, it.N_x, 0.0)
    Nxx = np.where(valid, it.N_xx, 0.0)
    D = np.full((nc, m, ent), st.dummy, dtype=np.int64)
    D[:, :, :4] = np.where(valid, it.dofs, st.dummy)
    if st.coupled:
        D[:, :, 4:] = np.where(mk, st.trows[widx], st.dummy)
        Tw = np.where(mk, st.tw[widx], 0.0)
    # implicit contact weights (acceleration form, S = M + gamma dt C + beta dt^2 K)
    zero = np.zeros_like(mw)
    if st.mode == "coupled":
        mw_i, c1_i, k1_i = mw, c1, k1c
    elif st.mode == "added_mass":
        mw_i, c1_i, k1_i = mw, zero, zero
    else:
        mw_i = c1_i = k1_i = zero
    kap = (ga * dt * c1_i + be * dt**2 * k1_i)[..., None]
    c1_e, k1_e = c1_i[..., None], k1_i[..., None]
    mw_i, c1_i, k1_i = mw_i[..., None], c1_e, k1_e
    w = kinematic_weights(N, Nx, Nxx, V)
    Au, Av, Aa = contact_coefficients(w, mw_i, c1_i, k1_i)
    Su, Sv, _ = contact_coefficients(w, 0.0, c1_i, k1_i)  # suspension part
    R = Aa + ga * dt * Av + be * dt**2 * Au
    nl = 2 if st.coupled else 1
    coef = np.zeros((nc, nl, 3, m, ent))
    Wsl = np.zeros((nc, nl, m, ent))
    Esl = np.zeros((nc, nl, m, ent))
    coef[:, 0, 0, :, :4], coef[:, 0, 1, :, :4], coef[:, 0, 2, :, :4] = -Av, -Au, -R
    Wsl[:, 0, :, :4] = R
    Esl[:, 0, :, :4] = N
    if st.coupled:
        Q = -(ga * dt * Sv + be * dt**2 * Su)
        coef[:, 0, 0, :, 4:], coef[:, 0, 1, :, 4:] = c1_e * Tw, k1_e * Tw
        coef[:, 0, 2, :, 4:] = kap * Tw
        coef[:, 1, 0, :, :4], coef[:, 1, 1, :, :4] = Sv, Su
        coef[:, 1, 2, :, :4] = -Q
        Wsl[:, 0, :, 4:] = -kap * Tw
        Wsl[:, 1, :, :4] = Q
        Esl[:, 1, :, 4:] = Tw
    # block-sparse per-step matrices: b = coefM @ gathered[v~, u~, y0], c = lambda @ EE
    O, C3, I, A = np.meshgrid(np.arange(nl), np.arange(3), np.arange(m), np.arange(ent),
                              indexing="ij")
    coefM = np.zeros((nc, nl * m, 3 * m * ent))
    coefM[:, O * m + I, C3 * m * ent + I * ent + A] = coef
    O2, I2, A2 = np.meshgrid(np.arange(nl), np.arange(m), np.arange(ent), indexing="ij")
    EE = np.zeros((nc, nl * m, m * ent))
    EE[:, O2 * m + I2, I2 * ent + A2] = Esl
    Dm = D.reshape(nc, m * ent)
    out.update(D=Dm, mask=mask, widx=widx, N=N, Nx=Nx, Nxx=Nxx, coefM=coefM, EE=EE)
    bias = np.zeros((nc, nl * m))
    if st.mode == "coupled":
        firr = (p.W[widx] - mw * p.zdd_ir[widx, kk] - c1 * p.zd_ir[widx, kk]
                - k1c * p.z_ir[widx, kk])
        bias[:, :m] = np.where(mask, firr, 0.0)
    else:
        bias[:, :m] = np.where(mask, forces[widx, kk], 0.0)
    out["bias"] = bias
    if st.mode != "force":
        G6 = st.G[Dm[:, :, None], Dm[:, None, :]].reshape(nc, m, ent, m, ent)
        # Cap[(o,i),(q,j)] = delta + sum_ab Wsl[o,i,a] G[i a, j b] E[q,j,b]
        tmp = np.einsum("koia,kiajb->koijb", Wsl, G6, optimize=True)
        cap = np.einsum("koijb,kqjb->koiqj", tmp, Esl, optimize=True)
        cap = cap.reshape(nc, nl * m, nl * m) + np.eye(nl * m)[None]
        out["capinv"] = np.linalg.inv(cap)
    return out


def run_numpy(st: Any, X: NDArray, forces: NDArray | None, record_kinematics: bool,
              store_all: bool, progress: Callable[[float], None] | None) -> dict[str, Any]:
    """Integrate the stepper ``st`` from the state ``X`` (3, n) over ``prob.t``; the output
    of :meth:`ttb.solvers.monolithic.Stepper.run`."""
    p = st.prob
    nt = p.t.size
    n, n_tb, n_t = st.n, st.n_tb, st.n_t
    dt, be, ga, V = p.dt, p.beta, p.gamma, p.speed
    tr = slice(n_tb + 1, n)
    coefP = np.array([[0.0, 1.0, dt * (1 - ga)],
                      [1.0, dt, dt**2 * (0.5 - be)]])
    PY = np.zeros((3, n))  # predictors v~, u~ and the base solution y0
    bu, bv = be * dt**2, ga * dt
    Bn = -(st.CK.T @ st.G.T).T  # y0 = Bn @ [v~; u~] + G f_t
    if st._lr is not None:  # the low-rank damping on v~: -G U D U^T
        rows, U, D = st._lr[:3]
        Bn[:, rows] -= (st.G[:, rows] @ U) @ D @ U.T
    Bn = np.ascontiguousarray(Bn)
    GtrT = np.ascontiguousarray(st.G[:, tr].T) if n_t else None
    pd_all = st._probe_dofs()
    rec = np.zeros((nt, 3, pd_all.size))
    F = np.zeros((nt, p.n_w))
    hist_t = np.zeros((nt, 3, n_t)) if n_t else None
    hist_all = np.zeros((nt, 3, n)) if store_all else None
    kin = np.zeros((3, nt, p.n_w)) if record_kinematics else None
    rec[0] = X[:, pd_all]
    if n_t:
        hist_t[0] = X[:, tr]
    if store_all:
        hist_all[0] = X
    a_new = np.zeros(n)
    k = 1
    while k < nt:
        k_end = min(nt, k + CHUNK)
        ch = prepare_chunk(st, k, k_end, forces)
        m = ch["m"]
        gf = GtrT.T @ st.f_t[k:k_end].T if n_t else None  # (n, nc)
        gf = np.ascontiguousarray(gf.T) if n_t else None
        if m:
            D, coefM, EE, bias = ch["D"], ch["coefM"], ch["EE"], ch["bias"]
            capinv = ch.get("capinv")
            widx, mask = ch["widx"], ch["mask"]
        for i in range(k_end - k):
            kk = k + i
            np.dot(coefP, X, out=PY[:2])
            np.dot(Bn, PY[:2].ravel(), out=PY[2])
            if n_t:
                PY[2] += gf[i]
            if m:
                b = coefM[i] @ PY[:, D[i]].ravel()
                b += bias[i]
                lam = capinv[i] @ b if capinv is not None else b
                np.dot(lam @ EE[i], st.GT[D[i]], out=a_new)
                a_new += PY[2]
                F[kk, widx[i]] = lam[:m] * mask[i]
            else:
                a_new[:] = PY[2]
            X[2] = a_new
            X[0] = PY[1] + bu * a_new
            X[1] = PY[0] + bv * a_new
            rec[kk] = X[:, pd_all]
            if n_t:
                hist_t[kk] = X[:, tr]
            if store_all:
                hist_all[kk] = X
            if record_kinematics and m:
                gx = X[:, D[i]].reshape(3, m, st.ent)[:, :, :4]
                kin[:, kk, widx[i]] = rail_kinematics(ch["N"][i], ch["Nx"][i],
                                                      ch["Nxx"][i], V, *gx)
        st._check(X, k_end - 1)
        if progress is not None:
            progress(k_end / nt)
        k = k_end
    if record_kinematics:
        kin = np.where(st.on[None], kin.transpose(0, 2, 1), 0.0)
    return {"probe_dofs": pd_all, "u": rec[:, 0], "v": rec[:, 1], "a": rec[:, 2],
            "forces": F.T.copy(), "on": st.on, "interp": st._interp,
            "train": None if hist_t is None else hist_t.transpose(1, 0, 2),
            "all": None if hist_all is None else hist_all.transpose(1, 0, 2),
            "kin": kin}
