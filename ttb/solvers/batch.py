"""Many irregularity realisations of one crossing in one time loop (batched right-hand sides).

The coupled system is linear in the irregularity: at one speed every realisation has the same
time-varying matrices (wheel positions, contact links, the Woodbury capacitance of each step),
and the irregularity enters only the loads, through ``W - m_w z_ir'' - c_1 z_ir' - k_1 z_ir`` on
the rail under each wheel and ``T (k_1 z_ir + c_1 z_ir')`` on the train (Eqs. 11, 18 of [1]).
The realisations are therefore extra right-hand-side columns of the monolithic Woodbury
stepper of :mod:`ttb.solvers.monolithic`: one factorisation, one capacitance factorisation
per step, and every per-step product done for a block of columns at once, in the compiled
loops of :mod:`ttb.solvers._kernel_batch` (blocks of :data:`BLOCK` realisations: a batch is
cheapest as a multiple of it). Any crossing with a train runs so: wheels with their
own ``m_w, c_1, k_1``, columns of ``T`` of any length, any bridge, with or without track.

**Linearity assumption.** The wheels never leave the rail and the contact is linear (the
model of [1]); then column ``s`` of a batch equals a separate run with realisation ``s`` to
round-off (a test asserts it). A nonlinear contact (loss of contact, Hertz) would break it and
must fall back to separate runs.

References
----------
.. [1] Wu, Z.; Zhang, N.; Yao, J.; Poliakov, V. Appl. Sci. 2022, 12, 5929.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from ttb.crossing import Crossing
from ttb.errors import InstabilityError
from ttb.model.irregularity import WheelSeries
from ttb.solvers._kernel_batch import BLOCK, advance_block, prepare_contacts
from ttb.solvers.monolithic import Stepper, coupled_matrices

__all__ = ["run_batch", "load_combinations", "series_from_histories", "probe_history",
           "BLOCK"]

# steps whose contact data are prepared together
_CHUNK = 256


def load_combinations(prob: Crossing) -> tuple[NDArray, NDArray]:
    """The irregularity loads each wheel needs, as combinations of ``(z, z', z'')``.

    Returns ``combos`` (n_c, 3): for every distinct ``(k_1, c_1, m_w)`` of the wheels,
    ``k_1 z + c_1 z'`` (the suspension load on the train) and ``k_1 z + c_1 z' + m_w z''``
    (its part of the wheel-rail force, Eq. 18); ``rows`` (n_w, 2): the two of each wheel.
    """
    wheels = np.stack([prob.per_wheel(k) for k in ("k_1", "c_1", "m_w")], axis=1)
    kinds, inv = np.unique(wheels, axis=0, return_inverse=True)
    combos = np.zeros((2 * len(kinds), 3))
    combos[0::2, :2] = kinds[:, :2]
    combos[1::2] = kinds
    rows = np.stack([2 * inv.ravel(), 2 * inv.ravel() + 1], axis=1).astype(np.int64)
    return combos, rows


def series_from_histories(prob: Crossing, z_ir: NDArray, zd_ir: NDArray,
                          zdd_ir: NDArray) -> tuple[WheelSeries, NDArray]:
    """Given histories (S, n_w, nt) of ``z_ir`` and its time derivatives as the loads of
    :func:`run_batch` (one grid row per wheel, no interpolation), and their ``rows``."""
    z_ir, zd_ir, zdd_ir = (np.asarray(a, dtype=float) for a in (z_ir, zd_ir, zdd_ir))
    S, n_w, nt = z_ir.shape
    k1, c1, mw = (prob.per_wheel(k)[None, :, None] for k in ("k_1", "c_1", "m_w"))
    q1 = k1 * z_ir + c1 * zd_ir
    q = np.stack([q1, q1 + mw * zdd_ir], axis=1).reshape(S, 2, n_w * nt)
    base = np.arange(n_w, dtype=np.int64) * nt
    rows = np.tile(np.array([0, 1], dtype=np.int64), (n_w, 1))
    return WheelSeries(values=q, base=base, taps=np.ones((n_w, 1)), stride=1,
                       error_bound=0.0), rows


def _upper_csc(cb: NDArray) -> tuple[NDArray, NDArray, NDArray]:
    """Strictly upper part of the banded Cholesky factor ``U`` (LAPACK upper form
    ``cb[b + i - j, j] = U[i, j]``) by columns, exact zeros dropped."""
    b, n = cb.shape[0] - 1, cb.shape[1]
    i = np.arange(n)[None, :] + np.arange(-b, 0)[:, None]  # row of cb[r, j], r < b
    vals = cb[:b]
    keep = (i >= 0) & (vals != 0.0)
    j = np.broadcast_to(np.arange(n)[None, :], i.shape)
    order = np.lexsort((i[keep], j[keep]))  # by column, rows ascending
    rows, cols, data = i[keep][order], j[keep][order], vals[keep][order]
    ptr = np.zeros(n + 1, dtype=np.int64)
    np.add.at(ptr, cols + 1, 1)
    return np.cumsum(ptr), rows.astype(np.int64), np.ascontiguousarray(data)


def _csr(A) -> tuple[NDArray, NDArray, NDArray]:
    A = sp.csr_matrix(A)
    A.eliminate_zeros()
    return A.indptr.astype(np.int64), A.indices.astype(np.int64), A.data.astype(float)


def run_batch(
    prob: Crossing,
    loads: WheelSeries,
    rows: NDArray,
    z0: NDArray,
    train_dofs: NDArray | None = None,
    at_rest_start: bool = False,
    progress: Callable[[float], None] | None = None,
    threads: int | None = None,
) -> dict[str, Any]:
    """Integrate the coupled crossing for ``S`` irregularity realisations at once.

    Parameters
    ----------
    prob : Crossing
        The crossing (train matrices required); its own ``z_ir`` is not used.
    loads : WheelSeries
        Realisation ``s``'s loads of wheel ``j``: rows ``rows[j]`` of ``loads.values[s]``,
        ``k_1 z + c_1 z'`` then ``k_1 z + c_1 z' + m_w z''`` (:func:`load_combinations`).
    rows : (n_w, 2) int
    z0 : (S, n_w)
        ``z_ir`` under each wheel at ``t = 0`` (the train's quasi-static initial state).
    train_dofs : array of int, optional
        Train DOFs whose acceleration is recorded (default the bodies', ``prob.body_dofs``).
    at_rest_start : bool
        A wheel on the rail at ``t = 0`` reports the force of Eq. 18 with the rail at rest.
    progress : callable(fraction), optional
    threads : int, optional
        Threads that integrate the blocks of :data:`BLOCK` realisations side by side (the
        compiled loop releases the GIL). Default: one per block, at most one per core this
        process may use; 1 inside a pool of worker processes that already fill the cores.

    Returns
    -------
    dict with ``probe_dofs``; ``rec`` (S, 3, n_probe_dofs, nt) ``u, v, a`` at the probe DOFs
    (:func:`probe_history`); ``train_dofs`` and ``train_acc`` (S, n, nt) the accelerations
    at them; ``forces`` (S, n_w, nt) the wheel-rail forces (N, static load included);
    ``on`` (n_w, nt); ``interp`` the contact links; ``S``. Each realisation's histories are
    contiguous.
    """
    z0 = np.atleast_2d(np.asarray(z0, dtype=float))
    S = z0.shape[0]
    nt, n_w = prob.t.size, prob.n_w
    vals = loads.values
    if vals.ndim != 3 or vals.shape[0] != S or z0.shape != (S, n_w) \
            or rows.shape != (n_w, 2) or loads.base.shape != (n_w,):
        raise ValueError(f"loads ({vals.shape}), rows ({rows.shape}) and z0 ({z0.shape}) must "
                         f"describe the same S realisations of {n_w} wheels")
    if prob.Mt is None:
        raise ValueError("the batched loop needs the train matrices (Mt, Ct, Kt, T): without "
                         "vehicle dynamics the irregularity does not act")
    st = Stepper(prob, "coupled")
    if getattr(st, "_lr", None) is not None:
        raise ValueError("the batched loop has no low-rank (modal) deck damping term: run "
                         "simulate once per seed")
    n, n_tb, t0 = st.n, st.n_tb, st.n_tb + 1
    on = np.ascontiguousarray(st.on)
    any_on = on.any(axis=0)
    k_on = int(np.argmax(any_on)) if any_on.any() else nt  # the first wheel on the rail
    mw, c1, k1 = st._mw, st._c1, st._k1
    W = np.asarray(prob.W, dtype=float)
    T = sp.csr_matrix(prob.T)
    # loads at t = 0 through the same stencils as the loop
    q0 = np.stack([np.einsum("ji,sji->sj", loads.taps,
                             vals[:, rows[:, c][:, None],
                                  loads.base[:, None] + np.arange(loads.taps.shape[1])])
                   for c in (0, 1)])  # (2, S, n_w)
    X0 = _initial_state(prob, st, T, z0, q0[0], q0[1], k1)
    pd = _probe_dofs(prob)
    tpd = np.asarray(prob.body_dofs if train_dofs is None else train_dofs, dtype=np.int64)
    tpd = tpd[tpd >= 0]
    B = BLOCK  # columns integrated together (their working set stays in the core's cache)
    nb = -(-S // B)
    Sp = nb * B
    pad = Sp - S
    X = np.ascontiguousarray(np.pad(X0, ((0, 0), (0, 0), (0, pad))).reshape(3, n, nb, B)
                             .transpose(2, 0, 1, 3))
    gs = np.pad(vals, ((0, pad), (0, 0), (0, 0))).reshape(nb, B, *vals.shape[1:])
    gs = np.ascontiguousarray(gs.transpose(0, 2, 3, 1))  # (nb, n_c, n_g, B)
    # records, realisation-major (each realisation's histories contiguous): step 0 here,
    # every later step written by the loop
    rec = np.empty((Sp, 3, pd.size, nt))
    rect = np.empty((Sp, tpd.size, nt))
    F = np.empty((Sp, n_w, nt))
    X0p = np.pad(X0, ((0, 0), (0, 0), (0, pad)))  # (3, n, Sp)
    rec[:, :, :, 0] = X0p[:, pd].transpose(2, 0, 1)
    rect[:, :, 0] = X0p[2, t0 + tpd].T
    F0 = W[None, :] - q0[1] + k1[None, :] * (T.T @ X0[0, t0:]).T
    if not at_rest_start:
        F0 = np.where(on[None, :, 0], 0.0, F0)
    F[:, :, 0] = np.pad(F0, ((0, pad), (0, 0)))
    # constant operators
    uc = _upper_csc(st._cb)
    rdiag = 1.0 / st._cb[-1]
    Ur = sp.csc_matrix((uc[2], uc[1], uc[0]), shape=(n_tb, n_tb)).tocsr()
    # entries scaled by -1 / U[j, j] of the row j they update (see _cholesky_solve)
    uc = (uc[0], uc[1], -uc[2] * np.repeat(rdiag, np.diff(uc[0])))
    ur = (Ur.indptr.astype(np.int64), Ur.indices.astype(np.int64),
          -Ur.data * np.repeat(rdiag, np.diff(Ur.indptr)))
    gt_ptr, gt_idx, gt_dat = _csr(st.Gt)
    Gc, cidx, cw = st.contact_window()
    CK = st.CK
    ck = (CK.indptr.astype(np.int64), CK.indices.astype(np.int64), CK.data.astype(float))
    it = st._interp
    dofs = np.ascontiguousarray(it.dofs, dtype=np.int64)
    Nw, Nx, Nxx = (np.ascontiguousarray(a, dtype=float) for a in (it.N, it.N_x, it.N_xx))
    trows, tw = st.trows.astype(np.int64), np.ascontiguousarray(st.tw, dtype=float)
    ent = 4 + trows.shape[1]
    m_max = max(1, int(on.sum(axis=0).max()))
    ch = min(_CHUNK, nt)
    mcount = np.zeros(ch, dtype=np.int64)
    slots = np.zeros((ch, m_max), dtype=np.int64)
    D = np.zeros((ch, m_max, ent), dtype=np.int64)
    cf = np.zeros((ch, m_max, ent, 6))
    Esl = np.zeros((ch, 2, m_max, ent))
    LU = np.zeros((ch, 2 * m_max, 2 * m_max))
    piv = np.zeros((ch, 2 * m_max), dtype=np.int64)
    n_th = _threads(threads, nb)
    # scratch of each thread: [v~; u~], y0, the correction, the train rows, the wheel loads,
    # the contact right-hand sides and the records of a chunk (step-major)
    scratch = [(np.zeros(2 * n * B), np.zeros(n * B), np.zeros(n * B), np.zeros(n * B),
                np.zeros(n_w * B), np.zeros(2 * m_max * B), np.zeros(ch * 3 * pd.size * B),
                np.zeros(ch * tpd.size * B), np.zeros(ch * n_w * B)) for _ in range(n_th)]
    Xf, gsf = X.reshape(nb, -1), gs.reshape(nb, -1)
    recf, rectf, Ff = rec.reshape(nb, -1), rect.reshape(nb, -1), F.reshape(nb, -1)
    n_g = vals.shape[2]
    taps = np.ascontiguousarray(loads.taps, dtype=float)
    base = np.ascontiguousarray(loads.base, dtype=np.int64)
    rows = np.ascontiguousarray(rows, dtype=np.int64)
    mw_a, c1_a, k1_a = (np.ascontiguousarray(a, dtype=float) for a in (mw, c1, k1))
    args = (prob.dt, prob.beta, prob.gamma, *ck, *uc, *ur, rdiag, n_tb, gt_ptr, gt_idx, gt_dat,
            t0, mcount, slots, D, cf, Esl, LU, piv, c1_a, k1_a, W)
    tail = (n_g, base, taps, int(loads.stride), rows, on, trows, tw, st.dummy, pd, t0 + tpd)

    def advance(b: int, k: int, k_end: int, sc: tuple) -> int:
        return advance_block(Xf[b], k, k_end, k_on, *args, gsf[b], *tail, recf[b], rectf[b],
                             Ff[b], *sc)

    pool = ThreadPoolExecutor(max_workers=n_th) if n_th > 1 else None
    try:
        k = 1
        while k < nt:
            k_end = min(nt, k + ch)
            prepare_contacts(k, k_end, prob.dt, prob.beta, prob.gamma, float(prob.speed), mw_a,
                             c1_a, k1_a, on, dofs, Nw, Nx, Nxx, trows, tw, st.dummy, Gc,
                             cidx, cw, st.Gt, t0,
                             mcount, slots, D, cf, Esl, LU, piv)
            if pool is None:
                bads = [(b, advance(b, k, k_end, scratch[0])) for b in range(nb)]
            else:  # the blocks of a chunk on the cores, each thread with its own scratch
                groups = pool.map(lambda i, k=k, k_end=k_end: [
                    (b, advance(b, k, k_end, scratch[i])) for b in range(i, nb, n_th)],
                    range(n_th))
                bads = sorted(x for group in groups for x in group)
            for b, bad in bads:
                if bad >= 0:
                    u = np.abs(X[b, 0]).max()
                    raise InstabilityError(
                        f"batched time integration blew up by step {bad} (t = "
                        f"{prob.t[bad]:.4f} s): max |u| = {u:.3e}", step=int(bad),
                        time=float(prob.t[bad]), speed=prob.speed, samples=S)
            if progress is not None:
                progress(k_end / nt)
            k = k_end
    finally:
        if pool is not None:
            pool.shutdown()
    return {"probe_dofs": pd, "rec": rec[:S], "S": S, "train_dofs": tpd,
            "train_acc": rect[:S], "forces": F[:S], "on": on, "interp": it}


def probe_history(out: dict[str, Any], dofs: NDArray, weights: NDArray, row: int
                  ) -> NDArray:
    """``sum_c weights[c] X[row, dofs[c]]`` over time for every realisation, (S, nt)
    (``row`` 0, 1, 2: displacement, velocity, acceleration)."""
    cols = np.searchsorted(out["probe_dofs"], np.asarray(dofs))
    rec = out["rec"][:, row]  # (S, n_probe_dofs, nt)
    h = np.zeros((rec.shape[0], rec.shape[2]))
    for c, w in zip(cols, np.asarray(weights, dtype=float), strict=True):  # one axpy each
        if w != 0.0:
            h += w * rec[:, c]
    return h


def _threads(threads: int | None, n_blocks: int) -> int:
    """Threads for ``n_blocks`` blocks: ``threads`` or one per usable core (at most one per
    block)."""
    if threads is None:
        try:
            cores = len(os.sched_getaffinity(0))
        except AttributeError:  # pragma: no cover - not on Linux
            cores = os.cpu_count() or 1
        threads = cores
    return max(1, min(int(threads), n_blocks))


def _probe_dofs(prob: Crossing) -> NDArray:
    probe_d = [np.asarray(d) for d, _ in prob.probes.values()]
    return (np.unique(np.concatenate(probe_d)).astype(np.int64) if probe_d
            else np.zeros(0, np.int64))


def _initial_state(prob: Crossing, st: Stepper, T, z0: NDArray, q1: NDArray, q2: NDArray,
                   k1: NDArray) -> NDArray:
    """``[u, v, a]`` (3, n, S) at t = 0: track at rest, train quasi-static on ``z_ir(0)``,
    accelerations from the equilibrium of each realisation (one factorisation for all)."""
    S = z0.shape[0]
    n_tb, t0 = st.n_tb, st.n_tb + 1
    X = np.zeros((3, st.n, S))
    rhs_t = T @ (k1[:, None] * z0.T)  # (n_t, S)
    X[0, t0:] = spla.splu(sp.csc_matrix(prob.Kt)).solve(np.ascontiguousarray(rhs_t))
    M, _, K, f = coupled_matrices(prob, 0)  # prob carries no irregularity: f = W terms
    rhs = np.repeat(f[:, None], S, axis=1)
    rhs[n_tb:] += T @ q1.T
    on0 = st.on[:, 0]
    if on0.any():
        it = st._interp
        for j in np.flatnonzero(on0):
            ok = it.dofs[j, 0] >= 0
            np.add.at(rhs, it.dofs[j, 0][ok], -it.N[j, 0][ok][:, None] * q2[:, j][None, :])
    u = np.concatenate([X[0, :n_tb], X[0, t0:]])
    a = spla.splu(sp.csc_matrix(M)).solve(np.ascontiguousarray(rhs - K @ u))
    X[2, :n_tb] = a[:n_tb]
    X[2, t0:] = a[n_tb:]
    return X
