"""The compiled engine of the Newmark integration along b (all columns of a block at once).

Used by :func:`ttb.solvers.wdomain.along_b.integrate` (LTI) and
:func:`ttb.solvers.wdomain.moving_mass.integrate_moving_mass` (LTI or with a moving added mass); it
replaces the former ``_lti_kernel`` and ``_mm_kernel``, which duplicated their banded sweeps.

Problem
-------
For ``S`` complex columns (wavelet scales), from rest at a per-column first step ``start[s]``,
average-acceleration (or any ``beta, gamma``) Newmark on a uniform grid of step ``dt``::

    S0 a_{k+1} = f_{k+1} - C v~ - K u~,      S0 = M + gamma dt C + beta dt^2 K,
    v~ = v_k + (1 - gamma) dt a_k,           u~ = u_k + dt v_k + (1/2 - beta) dt^2 a_k,
    v_{k+1} = v~ + gamma dt a_{k+1},         u_{k+1} = u~ + beta dt^2 a_{k+1},

with one banded Cholesky factor ``S0 = U^T U`` for all columns and steps. Where ``beta = gamma /
2`` (average acceleration: 1/4, 1/2) and the system is LTI, the algebraically equivalent
*incremental form* is used (``INCREMENTAL``): the equilibrium of the previous step
``M a_k + C v_k + K u_k = f_k`` turns the right-hand side into

    S0 (a_{k+1} + rho a_k) = f_{k+1} - f_k + (1 + rho) M a_k - dt K v_k,   rho = (1 - gamma)/gamma,

then ``v += gamma dt x``, ``u += dt v_old + beta dt^2 x``, ``a = x - rho a_old`` (``x`` the
solution): products with ``M`` and ``K`` (11.7 entries per row of the as-published track)
instead of ``C`` and ``K`` (18.8), and no predictor. The equilibrium defect it does not correct
is a round-off random walk: the results agree with the standard form to ~1e-13 relative over
the 26 000 steps of the longest block. The moving added mass
(``implicit``) adds a rank-``m`` term per step, solved by the Woodbury identity (see
:mod:`ttb.solvers.wdomain.moving_mass`): ``y0 = S0^-1 r``, ``lambda = capinv (b - R y0)``,
``a = y0 + S0^-1 N^T lambda``; the step-only data (active wheels, weights, capacitance inverses)
are prepared once per call, in parallel over the steps (:func:`prepare_contact`), and can be
reused by a later call (:class:`Contact`). A constant low-rank damping term ``C_l = U D U^T``
(the deck's modal damping, ``factor(..., lowrank=(rows, U, D))``) stays out of the banded
factor: every solve ends with the Woodbury step ``x = y - Y H U^T y`` (``Y = S0^-1 U`` and the
small ``H`` precomputed), and the standard form adds ``-C_l v~`` to the right-hand side (the
incremental form has no damping term in it). Without the term the kernel is compiled without
it (``lowrank=None``).

Layout
------
A thread integrates a block of ``L`` columns; column ``l`` is the pair of real lanes ``2 l``
(real part) and ``2 l + 1`` (imaginary part), since every matrix is real. The state is one flat
array ``X`` of three planes ``u, v, a``, each ``n`` rows of ``Ws`` lanes (row stride a multiple of
8 lanes); row ``i`` of plane ``p`` starts at ``(p n + i) Ws``. Columns are sorted by start: the
active ones are a prefix, and only the first ``w = lane_width(2 x active)`` lanes are computed at
a step -- chunks of 32 lanes, the rest padded to one chunk of 4, 8, 16 or 32 lanes (the inactive
lanes stay exactly zero, since no load reaches them).

Every inner loop runs over the *entries of a matrix row* with the chunk's partial sums held in
SIMD registers (explicit vectors of 32, 16, 8 and 4 lanes, :mod:`ttb.solvers.wdomain._simd`; 32
lanes are
four AVX-512 registers): per entry one index and one coefficient load and one fused multiply-add
per register, two independent partial sums, no stores, no alias checks. The helpers take raw
data pointers, so no array (and no reference counting) crosses the inlined calls.

Sweeps per step (two passes over the state)
-------------------------------------------
1. forward, row ``i`` = 0 .. n-1: predictor of row ``i + h`` (``h`` the half-bandwidth of
   ``C``, ``K``), then ``r_i = f_i - sum_j C_ij v~_j - K_ij u~_j`` (the union pattern of ``C`` and
   ``K``, CSR entries of the two planes) and forward substitution
   ``y_i = (r_i - sum U_ji y_j) / U_ii`` over the envelope of column ``i`` of the factor, the
   ``y`` overwriting the (already consumed) old acceleration of row ``i`` (incremental form:
   ``u_i += dt v_i``, the entries of ``M`` and ``K`` on the old ``a``, ``v``, ``y`` in a fourth
   plane);
2. backward, row ``j`` = n-1 .. 0: back substitution over the envelope of row ``j``, corrector of
   row ``j``, blow-up bookkeeping (max ``|u|``, non-finite ``a``) and, for the rows of
   ``icwt_dofs``, the streamed inverse transform while the row is in registers.
In both substitutions the term of the previous row -- the loop-carried dependency -- is added
last, after the scaling, with a pre-scaled coefficient (one fused multiply-add on the critical
path). Exact zeros of the factor outside its envelope (skyline) are skipped: 42 % of the band of
the as-published track. With the moving mass and wheels on the rail the backward pass leaves
``y0``, the Woodbury correction is formed (``m x m`` per lane) and a second solve of
``N^T lambda`` (forward from the first contact DOF) ends with the corrector.

Data tiles
----------
Forcing ``(m, S, nb)`` and point forces ``(n_w, S, nb)`` (complex128 or complex64, read as they
are) are copied tile by tile (``TILE`` steps, all columns of the block) into step-major lane
buffers: one contiguous run of ``TILE`` values per (input, column) instead of ``m S`` strided
streams per step; the copy also checks that the values are finite. Probes and the inverse
transforms are gathered per tile likewise and written out (the ICWT sums into this block's own
accumulator) at the end of the tile; the wheel kinematics (large: up to 3 x n_w x S values per
step) go from a one-wheel scratch straight to the output.

Threads
-------
:func:`run_columns` splits the columns into ``workers`` blocks (default
``min(cpu_count, max(1, S // 2))``: two columns cost a thread about as much as one) balanced by
their active steps (longest-processing-time first) and runs one :func:`run_block` per thread
(numba, no GIL). A thread's cost per step hardly falls below that of a 4-lane chunk, so few
columns per call are inefficient: the work of a column is its lead-in plus the record whatever
the block's lead-in, so calls with more columns (larger blocks) are cheaper per column-step.
On a loaded machine (the other core busy) one thread can be faster than two.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import scipy.sparse as sp
from numba import njit
from numpy.typing import NDArray
from scipy.linalg import cho_solve_banded, cholesky_banded

from ttb.solvers._factor import contact_numbering, lowrank_window
from ttb.solvers.wdomain._simd import (
    pgetf,
    pgeti,
    pload,
    pload2d,
    pload2s,
    pstore,
    pstore2s,
    uget,
    vabs,
    vadd,
    vfma,
    vfold,
    vhmax,
    vhsum,
    vmax,
    vmul,
    vsplat2,
    vsplat4,
    vsplat8,
    vsplat16,
    vsplat32,
    vsub,
)

__all__ = ["Factor", "Contact", "factor", "prepare_contact", "run_columns"]

TILE = 32  # steps per data tile
MIN_COLUMNS_PER_THREAD = 2  # default threads: min(cpu_count, S // 2) (at least 1)
INCREMENTAL = True  # use the incremental form of the LTI step where it applies


# ------------------------------------------------------------------------------------------
# set-up (Python)
def _banded_upper(A: sp.spmatrix) -> NDArray:
    A = sp.coo_matrix(A)
    up = A.col >= A.row
    bw = int((A.col - A.row)[up].max()) if up.any() else 0
    ab = np.zeros((bw + 1, A.shape[0]))
    np.add.at(ab, (bw + A.row[up] - A.col[up], A.col[up]), A.data[up])
    return ab


@dataclass(frozen=True, eq=False)
class Factor:
    """Banded Cholesky factor of ``S0`` and the row programs of the two sweeps.

    ``cb``: scipy upper banded factor (``S0 = U^T U``), ``bw`` its half-bandwidth. Forward row
    ``i``: ``fl[i bw + t] = -U[i - bw + t, i]`` for ``t`` in ``[flo[i], bw)``, scale ``dg[i] =
    1/U_ii``; backward row ``j``: ``bl[j bw + t] = -U[j, j + 1 + t]`` for ``t < bcnt[j]``. The
    coefficient of the previous row (the loop-carried term) pre-scaled: ``fl1[i] = fl[i bw + bw -
    1] dg[i]``, ``bl1[j] = bl[j bw] dg[j]`` (it is added last, after the scaling). ``C, K``
    entries of forward row ``i``: ``fe[i] .. fe[i+1]``, plane-row ``fj`` (``p n + j``, plane 0 for
    ``K`` on ``u~``, 1 for ``C`` on ``v~``), coefficient ``fc`` (negated); ``h`` the largest
    column offset ``j - i`` of those entries.

    ``incr`` (``beta = gamma / 2``, e.g. average acceleration): the incremental form applies,
    ``S0 (a_{k+1} + rho a_k) = f_{k+1} - f_k + (1 + rho) M a_k - dt K v_k`` with ``rho = (1 -
    gamma) / gamma`` (the equilibrium ``M a_k + C v_k + K u_k = f_k`` of the previous step
    substituted); its entries ``ie, ij, ic`` (plane 2: ``M`` on ``a``, plane 1: ``K`` on ``v``)
    are fewer than those of ``C`` and ``K``.
    """

    n: int
    bw: int
    cb: NDArray
    flo: NDArray
    fl: NDArray
    bcnt: NDArray
    bl: NDArray
    dg: NDArray
    fl1: NDArray
    bl1: NDArray
    fe: NDArray
    fj: NDArray
    fc: NDArray
    h: int
    incr: bool
    rho: float
    ie: NDArray
    ij: NDArray
    ic: NDArray
    lr_rows: NDArray
    lr_Ut: NDArray
    lr_D: NDArray
    lr_Y: NDArray
    lr_H: NDArray

    @property
    def rank(self) -> int:
        """Rank ``r`` of the low-rank damping term (0: none)."""
        return int(self.lr_Ut.shape[0])


def _lowrank_data(cb: NDArray, n: int, lowrank, dt: float, gamma: float
                  ) -> tuple[NDArray, NDArray, NDArray, NDArray, NDArray]:
    """``rows, U^T, D, Y = S0^-1 U, H = E (I + U^T Y E)^-1`` (``E = gamma dt D``) of the
    low-rank damping term ``U D U^T`` on ``rows`` (empty arrays if ``lowrank`` is None)."""
    if lowrank is None:
        return (np.zeros(0, np.int64), np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((n, 0)),
                np.zeros((0, 0)))
    rows, U, D = lowrank
    rows = np.ascontiguousarray(rows, dtype=np.int64)
    U = np.asarray(U, dtype=float)
    D = np.asarray(D, dtype=float)
    r = U.shape[1] if U.ndim == 2 else -1
    if rows.ndim != 1 or U.shape != (rows.size, r) or D.shape != (r, r):
        raise ValueError(f"damping_lowrank must be (rows (k,), U (k, r), D (r, r)); got shapes "
                         f"{rows.shape}, {U.shape}, {D.shape}")
    if rows.size and (rows.min() < 0 or rows.max() >= n or np.unique(rows).size != rows.size):
        raise ValueError(f"damping_lowrank rows must be distinct DOFs in [0, {n})")
    if not (np.all(np.isfinite(U)) and np.all(np.isfinite(D))):
        raise ValueError("damping_lowrank U and D must be finite")
    if np.abs(D - D.T).max(initial=0.0) > 1e-12 * np.abs(D).max(initial=0.0):
        raise ValueError("damping_lowrank D must be symmetric (the damping matrix is)")
    Uf = np.zeros((n, r))
    Uf[rows] = U
    Y = np.ascontiguousarray(cho_solve_banded((cb, False), Uf))
    E = (gamma * dt) * D
    H = E @ np.linalg.inv(np.eye(r) + (U.T @ Y[rows]) @ E)
    H = 0.5 * (H + H.T)
    return (rows, np.ascontiguousarray(U.T), np.ascontiguousarray(D), Y,
            np.ascontiguousarray(H))


def factor(M, C, K, dt: float, beta: float, gamma: float, lowrank=None) -> Factor:
    """Factor ``S0 = M + gamma dt C + beta dt^2 K`` (LinAlgError if not positive definite).

    ``lowrank = (rows, U, D)``: a constant low-rank damping term ``U D U^T`` on the DOFs
    ``rows`` completes ``C`` (the deck's modal damping); it stays out of the banded factor and
    is carried by the Woodbury identity (``S = S0 + gamma dt U D U^T``,
    ``S^-1 = S0^-1 - Y H Y^T``, ``Y = S0^-1 U``, ``H = E (I + U^T Y E)^-1``, ``E = gamma dt D``).
    """
    M, C, K = (sp.csr_matrix(A, dtype=float) for A in (M, C, K))
    n = M.shape[0]
    S0 = sp.csr_matrix(M + (gamma * dt) * C + (beta * dt * dt) * K)
    cb = cholesky_banded(_banded_upper(S0), lower=False)
    bw = cb.shape[0] - 1
    fl = np.zeros((n, max(bw, 1)))
    bl = np.zeros((n, max(bw, 1)))
    if bw:
        fl[:, :bw] = -cb[:bw].T  # fl[i, t] = -U[i - bw + t, i] = -cb[t, i]
        fl[np.arange(n)[:, None] + np.arange(bw)[None, :] < bw] = 0.0
        for t in range(bw):  # bl[j, t] = -U[j, j + 1 + t] = -cb[bw - 1 - t, j + 1 + t]
            bl[: n - 1 - t, t] = -cb[bw - 1 - t, t + 1:]
    if bw:
        nzf = fl[:, :bw] != 0
        flo = np.where(nzf.any(axis=1), np.argmax(nzf, axis=1), bw).astype(np.int64)
        nzb = bl[:, :bw] != 0
        bcnt = np.where(nzb.any(axis=1), bw - np.argmax(nzb[:, ::-1], axis=1),
                        0).astype(np.int64)
    else:  # a diagonal S0 (e.g. a train of independent one-DOF vehicles): no sweep terms
        flo = np.zeros(n, dtype=np.int64)
        bcnt = np.zeros(n, dtype=np.int64)
    pat = sp.csr_matrix((abs(C) + abs(K)) != 0)
    pat.sort_indices()
    rows = np.repeat(np.arange(n), np.diff(pat.indptr))
    cv = np.asarray(C[rows, pat.indices]).ravel() if pat.nnz else np.zeros(0)
    kv = np.asarray(K[rows, pat.indices]).ravel() if pat.nnz else np.zeros(0)
    # entries: (row, plane-row, coefficient), C on v~ (plane 1) and K on u~ (plane 0)
    fe, fj, fc = _program(n, rows, pat.indices, [(1, -cv), (0, -kv)])
    h = int(max(0, (pat.indices - rows).max())) if rows.size else 0
    # incremental form (beta = gamma / 2): (1 + rho) M on a (plane 2), -dt K on v (plane 1)
    incr = abs(beta - gamma / 2) <= 1e-14 * max(1.0, abs(beta)) and gamma > 0
    rho = (1.0 - gamma) / gamma if gamma > 0 else 0.0
    pmk = sp.csr_matrix((abs(M) + abs(K)) != 0)
    pmk.sort_indices()
    rmk = np.repeat(np.arange(n), np.diff(pmk.indptr))
    mv = np.asarray(M[rmk, pmk.indices]).ravel() if pmk.nnz else np.zeros(0)
    kv2 = np.asarray(K[rmk, pmk.indices]).ravel() if pmk.nnz else np.zeros(0)
    ie, ij, ic = _program(n, rmk, pmk.indices, [(2, (1.0 + rho) * mv), (1, -dt * kv2)])
    dg = 1.0 / cb[-1]
    lr = _lowrank_data(cb, n, lowrank, dt, gamma)
    return Factor(n, bw, cb, flo, np.ascontiguousarray(fl.ravel()), bcnt,
                  np.ascontiguousarray(bl.ravel()), dg, fl[:, max(bw, 1) - 1] * dg,
                  bl[:, 0] * dg, fe, fj, fc, h, bool(incr), float(rho), ie, ij, ic, *lr)


def _program(n, rows, cols, planes):
    """CSR row program: for each (plane, values) the entries ``(row, plane n + col, value)``
    (exact zeros dropped), sorted by row, then column, then plane order."""
    r = np.concatenate([rows] * len(planes))
    j = np.concatenate([p * n + cols for p, _ in planes]).astype(np.int64)
    c = np.concatenate([v for _, v in planes]).astype(float)
    key = np.concatenate([len(planes) * cols + i for i in range(len(planes))])
    keep = c != 0
    r, j, c, key = r[keep], j[keep], c[keep], key[keep]
    order = np.lexsort((key, r))
    r, j, c = r[order], j[order], c[order]
    fe = np.zeros(n + 1, np.int64)
    np.add.at(fe, r + 1, 1)
    return np.cumsum(fe), j, np.ascontiguousarray(c)


@dataclass(frozen=True, eq=False)
class Contact:
    """Step-only data of the wheels on the rail (see :func:`prepare_contact`).

    Depends on ``point``, ``m_w``, ``V``, ``dt``, ``beta``, ``gamma`` and ``S0`` only (not on the
    forces). ``key`` records the scalars and sizes it was made for; :meth:`tail` gives the data of
    the last ``nb`` steps (a b-grid that is a suffix of this one: a block with a shorter lead-in).
    """

    key: tuple
    mk: NDArray
    wid: NDArray
    D: NDArray
    N: NDArray
    Nx: NDArray
    Nxx: NDArray
    R: NDArray
    Av: NDArray
    Au: NDArray
    capinv: NDArray
    dmin: NDArray

    @property
    def nb(self) -> int:
        return int(self.mk.size)

    def tail(self, nb: int) -> Contact:
        """The contact data of the last ``nb`` steps."""
        if not (0 < nb <= self.nb):
            raise ValueError(f"nb={nb!r} must lie in [1, {self.nb}]")
        k0 = self.nb - nb
        cap = self.capinv[k0:] if self.capinv.shape[0] == self.nb else self.capinv
        key = self.key[:-1] + (nb,)
        return Contact(key, self.mk[k0:], self.wid[k0:], self.D[k0:], self.N[k0:],
                       self.Nx[k0:], self.Nxx[k0:], self.R[k0:], self.Av[k0:], self.Au[k0:],
                       cap, self.dmin[k0:])


def _mass_key(m_w) -> float | tuple[float, ...]:
    """``m_w`` in a contact key: the scalar, or the per-wheel masses as a tuple."""
    return float(m_w) if np.ndim(m_w) == 0 else tuple(float(v) for v in np.ravel(m_w))


def contact_key(fac: Factor, dt, beta, gamma, V, m_w, n_w, nb) -> tuple:
    # the low-rank damping term changes the capacitance inverses: its rank and a checksum
    nk = (fac.n, fac.rank, float(np.abs(fac.lr_H).sum())) if fac.rank else fac.n
    return (nk, float(dt), float(beta), float(gamma), float(V), _mass_key(m_w),
            int(n_w), int(nb))


def _contact_window(fac: Factor, used: NDArray, cw: int) -> NDArray:
    """``S^-1`` between the contact DOFs that can be under wheels at the same step:
    ``Gc[c, o] = (S^-1 e_{used[c]})[used[c + o - cw]]`` (:func:`contact_numbering`), from
    banded solves of blocks of columns: ``n_c (2 cw + 1)`` numbers, no ``n x n_c`` array.
    ``S^-1 = S0^-1 - Y H Y^T`` with the low-rank damping."""
    nc, n = used.size, fac.n
    off = np.arange(-cw, cw + 1)
    Gc = np.zeros((nc, 2 * cw + 1))
    blk = max(1, min(nc, 2**22 // max(n, 1)))  # columns solved together (~32 MB)
    for c0 in range(0, nc, blk):
        c = np.arange(c0, min(nc, c0 + blk))
        E = np.zeros((n, c.size))
        E[used[c], np.arange(c.size)] = 1.0
        X = cho_solve_banded((fac.cb, False), E)
        c2 = c[:, None] + off[None, :]
        ok = (c2 >= 0) & (c2 < nc)
        rows = used[np.clip(c2, 0, nc - 1)]
        Gc[c] = np.where(ok, X[rows, np.arange(c.size)[:, None]], 0.0)
    if fac.rank:  # S^-1 = S0^-1 - Y H Y^T (the low-rank damping term)
        Gc -= lowrank_window(fac.lr_Y[used], fac.lr_H, cw)
    return np.ascontiguousarray(Gc)


def prepare_contact(fac: Factor, dofs, N, Nx, Nxx, dt, beta, gamma, V, m_w) -> Contact:
    """Active wheels per step, their interpolation, Woodbury rows and capacitance inverses.

    ``m_w``: the moving added mass (kg), one for all wheels or one per wheel (n_w,).
    """
    dofs = np.ascontiguousarray(dofs, dtype=np.int64)
    n_w, nb, _ = dofs.shape
    mw = np.ascontiguousarray(np.broadcast_to(np.asarray(m_w, dtype=float), (n_w,)))
    implicit = bool(np.any(mw > 0))
    n = fac.n
    used, cidx, cw = contact_numbering(dofs, dofs >= 0, n)
    if implicit and used.size:
        Gc = _contact_window(fac, used, cw)
    else:
        Gc, cw = np.zeros((1, 1)), 0
    mk = _count_active(dofs)
    mx = max(1, int(mk.max())) if mk.size else 1
    wid = np.zeros((nb, mx), dtype=np.int64)
    D = np.zeros((nb, mx, 4), dtype=np.int64)
    W = np.zeros((6, nb, mx, 4))  # N, Nx, Nxx, R, Av, Au
    capinv = np.zeros((nb if implicit else 1, mx, mx))
    dmin = np.full(nb, n, dtype=np.int64)
    args = (dofs, np.ascontiguousarray(N, dtype=float), np.ascontiguousarray(Nx, dtype=float),
            np.ascontiguousarray(Nxx, dtype=float), Gc, cidx, int(cw), float(dt), float(beta),
            float(gamma), float(V), mw, implicit, wid, D, W, capinv, dmin)
    # plain threads over step ranges (nogil), not numba's parallel layer: safe when the
    # integrators themselves are called from several threads
    workers = min(os.cpu_count() or 1, max(1, nb // 2048))
    edges = np.linspace(0, nb, workers + 1).astype(np.int64)
    if workers == 1:
        _contact_data(0, nb, *args)
    else:
        with ThreadPoolExecutor(max_workers=workers) as ex:
            list(ex.map(lambda i: _contact_data(edges[i], edges[i + 1], *args), range(workers)))
    return Contact(contact_key(fac, dt, beta, gamma, V, m_w, n_w, nb), mk, wid, D, W[0], W[1],
                   W[2], W[3], W[4], W[5], capinv, dmin)


@njit(cache=True, nogil=True)
def _count_active(dofs):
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
    return mk


@njit(cache=True, nogil=True)
def _contact_data(k_lo, k_hi, dofs, Nw, Nxw, Nxxw, Gc, cidx, cw, dt, beta, gamma, V, mw_w,
                  implicit, wid, D, W, capinv, dmin):
    """Steps ``k_lo .. k_hi - 1``: wid, D, weights ``W = (N, Nx, Nxx, R, Av, Au)``, capinv, dmin.

    An entry without DOF is redirected to a valid DOF of the same wheel with zero weights.
    ``capinv[k] = (I + R G N^T)^-1`` with ``G = S0^-1`` at the contact DOFs, read from the
    window ``Gc, cidx, cw`` of :func:`_contact_window` (``implicit``: some ``mw_w[j] > 0``;
    ``mw_w`` (n_w,) the added mass of each wheel).
    """
    n_w = dofs.shape[0]
    N, Nx, Nxx, R, Av, Au = W[0], W[1], W[2], W[3], W[4], W[5]
    bu = beta * dt * dt
    for k in range(k_lo, k_hi):
        m = 0
        for j in range(n_w):
            d0 = -1
            for a in range(4):
                if dofs[j, k, a] >= 0:
                    d0 = dofs[j, k, a]
                    break
            if d0 < 0:
                continue
            wid[k, m] = j
            mw = mw_w[j]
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
                dmin[k] = min(dmin[k], d)
                N[k, m, a] = n_
                Nx[k, m, a] = nx
                Nxx[k, m, a] = nxx
                R[k, m, a] = (mw * n_ + 2.0 * gamma * dt * V * mw * nx
                              + bu * mw * V * V * nxx)
                Av[k, m, a] = 2.0 * V * mw * nx
                Au[k, m, a] = mw * V * V * nxx
            m += 1
        if implicit and m > 0:
            cap = np.zeros((m, m))
            for i in range(m):
                for j in range(m):
                    s = 0.0
                    for a in range(4):
                        ra = R[k, i, a]
                        if ra != 0.0:
                            da = cidx[D[k, i, a]]
                            for b in range(4):
                                s += ra * Gc[da, cidx[D[k, j, b]] - da + cw] * N[k, j, b]
                    cap[i, j] = s + (1.0 if i == j else 0.0)
            capinv[k, :m, :m] = np.linalg.inv(cap)


# ------------------------------------------------------------------------------------------
# lane-chunk helpers. They take raw data pointers (``arr.ctypes.data``) and element offsets, so
# that no array -- and no reference counting -- crosses the (inlined) call; ``Z`` is a zero
# vector whose type sets the width (16, 8 or 4 lanes). Sums over the entries of a row use four
# independent partial sums (four dependency chains hide the latency of the fused multiply-add).
_INL = dict(cache=True, nogil=True, inline="always")


@njit(**_INL)
def _predict(pX, pu, pv, pa, Z, dt, c_u, c_v):
    a = pload(pX, pa, Z)
    v = pload(pX, pv, Z)
    pstore(pX, pu, vfma(a, c_u, vfma(v, dt, pload(pX, pu, Z))))
    pstore(pX, pv, vfma(a, c_v, v))


@njit(**_INL)
def _band(pX, Z, s0, s1, o, Ws, pc, c0, t0, t1):
    """Add ``sum_t pc[c0 + t] X[o + t Ws]`` (t in [t0, t1)) into two partial sums."""
    t = t0
    while t + 2 <= t1:
        s0 = vfma(pload(pX, o + t * Ws, Z), pgetf(pc, c0 + t), s0)
        s1 = vfma(pload(pX, o + (t + 1) * Ws, Z), pgetf(pc, c0 + t + 1), s1)
        t += 2
    if t < t1:
        s0 = vfma(pload(pX, o + t * Ws, Z), pgetf(pc, c0 + t), s0)
    return s0, s1


@njit(**_INL)
def _band1(pX, Z, s0, o, Ws, pc, c0, t0, t1):
    """``s0 + sum_t pc[c0 + t] X[o + t Ws]`` (t in [t0, t1)), one chain."""
    for t in range(t0, t1):
        s0 = vfma(pload(pX, o + t * Ws, Z), pgetf(pc, c0 + t), s0)
    return s0


@njit(**_INL)
def _forcing_rows(pFt, pRb, Z, q0, pfnext, ptq, qs, tch, pr, incr, dq):
    """Forcing of one row from the tile (its step difference in the incremental form), plus
    the row's extra right-hand side ``Rb`` where ``tch``: the start of a first-sweep sum."""
    s0 = Z
    q = q0
    while q >= 0:
        o = q * qs + ptq
        s0 = vadd(s0, pload(pFt, o, Z))
        if incr:
            s0 = vsub(s0, pload(pFt, o - dq, Z))
        q = pgeti(pfnext, q)
    if tch:
        s0 = vadd(s0, pload(pRb, pr, Z))
    return s0


@njit(**_INL)
def _forward(pX, pFt, pRb, Z, q0, pfnext, ptq, qs, tch, pr, e0, e1, pfo, pfc, b, pf, lo, bw,
             Ws, pfl, fli, d, c1, pa, incr, dq):
    """Row of the first sweep: ``y = (f + Rb - C v~ - K u~ - sum U_ji y_j) / U_ii``.

    Incremental form (``incr``): ``f`` is the difference of the forcing at this step and at the
    previous one (``dq`` elements back in the tile) and the entries are those of ``M`` and ``K``
    on the old ``a`` and ``v``. The term of the previous row ``y_{i-1}`` (the loop-carried
    dependency) comes last, after the scaling, with the pre-scaled coefficient ``c1``: one fused
    multiply-add on the critical path.
    """
    s0 = _forcing_rows(pFt, pRb, Z, q0, pfnext, ptq, qs, tch, pr, incr, dq)
    s1 = Z
    e = e0
    while e + 2 <= e1:
        s0 = vfma(pload(pX, pgeti(pfo, e) + b, Z), pgetf(pfc, e), s0)
        s1 = vfma(pload(pX, pgeti(pfo, e + 1) + b, Z), pgetf(pfc, e + 1), s1)
        e += 2
    if e < e1:
        s0 = vfma(pload(pX, pgeti(pfo, e) + b, Z), pgetf(pfc, e), s0)
    s0, s1 = _band(pX, Z, s0, s1, pf, Ws, pfl, fli, lo, bw - 1)
    y = vmul(vadd(s0, s1), d)
    if lo < bw:
        y = vfma(pload(pX, pa - Ws, Z), c1, y)
    pstore(pX, pa, y)


@njit(**_INL)
def _forward4(pX, pFt, pRb, Z, q0, pfnext, ptq, qs, tch, pr, e0, e1, pfo, pfc, b, pf, lo, bw,
             Ws, pfl, fli, d, c1, pa, incr, dq):
    """``_forward`` with four partial sums (narrow chunks: latency rather than throughput).

    Row of the first sweep: ``y = (f + Rb - C v~ - K u~ - sum U_ji y_j) / U_ii``.

    Incremental form (``incr``): ``f`` is the difference of the forcing at this step and at the
    previous one (``dq`` elements back in the tile) and the entries are those of ``M`` and ``K``
    on the old ``a`` and ``v``. The term of the previous row ``y_{i-1}`` (the loop-carried
    dependency) comes last, after the scaling, with the pre-scaled coefficient ``c1``: one fused
    multiply-add on the critical path.
    """
    s0 = _forcing_rows(pFt, pRb, Z, q0, pfnext, ptq, qs, tch, pr, incr, dq)
    s1 = Z
    s2 = Z
    s3 = Z
    e = e0
    while e + 4 <= e1:
        s0 = vfma(pload(pX, pgeti(pfo, e) + b, Z), pgetf(pfc, e), s0)
        s1 = vfma(pload(pX, pgeti(pfo, e + 1) + b, Z), pgetf(pfc, e + 1), s1)
        s2 = vfma(pload(pX, pgeti(pfo, e + 2) + b, Z), pgetf(pfc, e + 2), s2)
        s3 = vfma(pload(pX, pgeti(pfo, e + 3) + b, Z), pgetf(pfc, e + 3), s3)
        e += 4
    while e < e1:
        s0 = vfma(pload(pX, pgeti(pfo, e) + b, Z), pgetf(pfc, e), s0)
        e += 1
    s2, s3 = _band(pX, Z, s2, s3, pf, Ws, pfl, fli, lo, bw - 1)
    y = vmul(vadd(vadd(s0, s1), vadd(s2, s3)), d)
    if lo < bw:
        y = vfma(pload(pX, pa - Ws, Z), c1, y)
    pstore(pX, pa, y)


@njit(**_INL)
def _backward(pX, Z, cnt, pa, Ws, pbl, blj, d, c1):
    """Row of the back substitution ``x = (y - sum U_jt x_t) / U_jj`` (in place, returned)."""
    x = vmul(_band1(pX, Z, pload(pX, pa, Z), pa + Ws, Ws, pbl, blj, 1, cnt), d)
    if cnt > 0:
        x = vfma(pload(pX, pa + Ws, Z), c1, x)
    pstore(pX, pa, x)
    return x


@njit(**_INL)
def _finish(pX, x, Z, pu, pv, pa, incr, rho, bu, bv, big, chk, icw, piwv, b, su, sv, sa):
    """Corrector of one row chunk (``a = x``; incremental form: ``a = x - rho a_old`` at
    ``pa``); max |u|, the non-finite test ``sum (a - a)`` and, if ``icw``, the row's ICWT partial
    sums ``sum_lanes w u`` (v, a)."""
    u = vfma(x, bu, pload(pX, pu, Z))
    pstore(pX, pu, u)
    v = vfma(x, bv, pload(pX, pv, Z))
    pstore(pX, pv, v)
    a = x
    if incr:
        a = vfma(pload(pX, pa, Z), -rho, x)
        pstore(pX, pa, a)
    if icw:
        wv = pload(piwv, b, Z)
        su = vfma(u, wv, su)
        sv = vfma(v, wv, sv)
        sa = vfma(a, wv, sa)
    return vmax(big, vabs(u)), vadd(chk, vsub(a, a)), su, sv, sa


@njit(**_INL)
def _zero(p, o, w, Z32, Z4):
    """``((double*) p)[o : o + w] = 0`` (``w`` a multiple of 4)."""
    b = 0
    while b + 32 <= w:
        pstore(p, o + b, Z32)
        b += 32
    while b < w:
        pstore(p, o + b, Z4)
        b += 4


@njit(**_INL)
def _preu(pX, pu, pv, Z, dt):
    """Incremental form: ``u += dt v`` (old v) in the first sweep."""
    pstore(pX, pu, vfma(pload(pX, pv, Z), dt, pload(pX, pu, Z)))


@njit(**_INL)
def _forward2(pR2, Z, lo, bw, pf, Ws, pfl, fli, d, c1, pi):
    y = vmul(_band1(pR2, Z, pload(pR2, pi, Z), pf, Ws, pfl, fli, lo, bw - 1), d)
    if lo < bw:
        y = vfma(pload(pR2, pi - Ws, Z), c1, y)
    pstore(pR2, pi, y)


@njit(**_INL)
def _backward2(pX, pR2, Z, cnt, pj, Ws, pbl, blj, d, c1, pa):
    """Back substitution of the Woodbury correction, then ``a = y0 + correction``."""
    x2 = vmul(_band1(pR2, Z, pload(pR2, pj, Z), pj + Ws, Ws, pbl, blj, 1, cnt), d)
    if cnt > 0:
        x2 = vfma(pload(pR2, pj + Ws, Z), c1, x2)
    pstore(pR2, pj, x2)
    x = vadd(pload(pX, pa, Z), x2)
    pstore(pX, pa, x)
    return x


@njit(**_INL)
def _ev(pX, pQt, pev, Z, has_q, pq, pe, oU, oV, oA, Ws, b, pD, pAv, pAu, pRw, kb):
    """``e = Q - Av v~ - Au u~ - R y0`` of one wheel (entries ``kb .. kb + 3``)."""
    e = pload(pQt, pq, Z) if has_q else Z
    for a in range(4):
        o = pgeti(pD, kb + a) * Ws + b
        fa = pgetf(pAv, kb + a)
        fu = pgetf(pAu, kb + a)
        fr = pgetf(pRw, kb + a)
        if fa != 0.0:
            e = vfma(pload(pX, oV + o, Z), -fa, e)
        if fu != 0.0:
            e = vfma(pload(pX, oU + o, Z), -fu, e)
        if fr != 0.0:
            e = vfma(pload(pX, oA + o, Z), -fr, e)
    pstore(pev, pe, e)


@njit(**_INL)
def _lam(pev, pR2, Z, m, Ws, b, pcap, cb_, pD, pN, kb, keep, pL, pl):
    """``lambda = capinv e`` of one wheel, scattered as ``N^T lambda`` into the RHS ``R2``
    (``keep``: also stored at ``pL[pl]``)."""
    l0 = Z
    l1 = Z
    j = 0
    while j + 2 <= m:
        l0 = vfma(pload(pev, j * Ws + b, Z), pgetf(pcap, cb_ + j), l0)
        l1 = vfma(pload(pev, (j + 1) * Ws + b, Z), pgetf(pcap, cb_ + j + 1), l1)
        j += 2
    if j < m:
        l0 = vfma(pload(pev, j * Ws + b, Z), pgetf(pcap, cb_ + j), l0)
    lam = vadd(l0, l1)
    if keep:
        pstore(pL, pl, lam)
    for a in range(4):
        f = pgetf(pN, kb + a)
        if f != 0.0:
            o = pgeti(pD, kb + a) * Ws + b
            pstore(pR2, o, vfma(lam, f, pload(pR2, o, Z)))


@njit(**_INL)
def _scatter(pRb, pQt, Z, pq, Ws, b, pD, pN, kb, sg):
    """``Rb += sg N^T Q`` of one wheel."""
    g = pload(pQt, pq, Z)
    for a in range(4):
        f = sg * pgetf(pN, kb + a)
        if f != 0.0:
            o = pgeti(pD, kb + a) * Ws + b
            pstore(pRb, o, vfma(g, f, pload(pRb, o, Z)))


@njit(**_INL)
def _probe(pX, pPt, Z, p0, p1, ppidx, ppw, po, Ws, pout):
    s = Z
    for q in range(p0, p1):
        s = vfma(pload(pX, po + pgeti(ppidx, q) * Ws, Z), pgetf(ppw, q), s)
    pstore(pPt, pout, s)


@njit(**_INL)
def _kin(pX, pKt, piwv, Z, oU, oV, oA, Ws, b, pD, pN, pNx, pNxx, V, kb, store, pk0, pk1, pk2,
         a0, a1, a2):
    """Rail under one wheel: ``N u``, ``N v + V N_x u``, ``N a + 2 V N_x v + V^2 N_xx u``."""
    z0 = Z
    z1 = Z
    z2 = Z
    for a in range(4):
        o = pgeti(pD, kb + a) * Ws + b
        f = pgetf(pN, kb + a)
        fx = pgetf(pNx, kb + a)
        fxx = pgetf(pNxx, kb + a)
        u = pload(pX, oU + o, Z)
        v = pload(pX, oV + o, Z)
        z0 = vfma(u, f, z0)
        z1 = vfma(u, V * fx, vfma(v, f, z1))
        z2 = vfma(u, V * V * fxx, vfma(v, 2.0 * V * fx, vfma(pload(pX, oA + o, Z), f, z2)))
    if store:
        pstore(pKt, pk0, z0)
        pstore(pKt, pk1, z1)
        pstore(pKt, pk2, z2)
    w = pload(piwv, b, Z)
    return vfma(z0, w, a0), vfma(z1, w, a1), vfma(z2, w, a2)


# ---- the constant low-rank damping term ``C_l = U D U^T`` on the rows ``rows`` (``lro[i] =
# rows[i] Ws``, ``Ut = U^T`` (r, k)); scratch ``LW``: the projection (r rows of ``Ws`` lanes),
# then its product with a small matrix (r rows)
@njit(**_INL)
def _lr_dot(pX, Z, o, o2, c2, plro, nr, pUt, q):
    """``sum_i Ut[q, i] (X[lro_i + o] + c2 X[lro_i + o2])`` (``c2 = 0``: the first term only)."""
    s0 = Z
    s1 = Z
    base = q * nr
    i = 0
    while i + 2 <= nr:
        r0 = pgeti(plro, i)
        r1 = pgeti(plro, i + 1)
        x0 = pload(pX, r0 + o, Z)
        x1 = pload(pX, r1 + o, Z)
        if c2 != 0.0:
            x0 = vfma(pload(pX, r0 + o2, Z), c2, x0)
            x1 = vfma(pload(pX, r1 + o2, Z), c2, x1)
        s0 = vfma(x0, pgetf(pUt, base + i), s0)
        s1 = vfma(x1, pgetf(pUt, base + i + 1), s1)
        i += 2
    if i < nr:
        r0 = pgeti(plro, i)
        x0 = pload(pX, r0 + o, Z)
        if c2 != 0.0:
            x0 = vfma(pload(pX, r0 + o2, Z), c2, x0)
        s0 = vfma(x0, pgetf(pUt, base + i), s0)
    return vadd(s0, s1)


@njit(**_INL)
def _lr_mat(pW, Z, r, pA, b, Ws):
    """``LW[r + q] = sum_p A[q, p] LW[p]`` (lanes ``b ..``)."""
    for q in range(r):
        s = Z
        for p_ in range(r):
            s = vfma(pload(pW, p_ * Ws + b, Z), pgetf(pA, q * r + p_), s)
        pstore(pW, (r + q) * Ws + b, s)


@njit(**_INL)
def _lr_project1(pX, pW, Z, o, o2, c2, plro, nr, pUt, r, pA, b, Ws):
    for q in range(r):
        pstore(pW, q * Ws + b, _lr_dot(pX, Z, o + b, o2 + b, c2, plro, nr, pUt, q))
    _lr_mat(pW, Z, r, pA, b, Ws)


@njit(cache=True, nogil=True)
def _lr_project(pX, pW, o, o2, c2, plro, nr, pUt, r, pA, Ws, w):
    """``LW[r:] = A U^T (X[o + rows] + c2 X[o2 + rows])`` on the first ``w`` lanes."""
    b = 0
    Z32 = vsplat32(0.0)
    while b + 32 <= w:
        _lr_project1(pX, pW, Z32, o, o2, c2, plro, nr, pUt, r, pA, b, Ws)
        b += 32
    if b + 16 <= w:
        _lr_project1(pX, pW, vsplat16(0.0), o, o2, c2, plro, nr, pUt, r, pA, b, Ws)
        b += 16
    if b + 8 <= w:
        _lr_project1(pX, pW, vsplat8(0.0), o, o2, c2, plro, nr, pUt, r, pA, b, Ws)
        b += 8
    if b < w:
        _lr_project1(pX, pW, vsplat4(0.0), o, o2, c2, plro, nr, pUt, r, pA, b, Ws)


@njit(**_INL)
def _lr_history1(pRb, pW, Z, plro, nr, pUt, r, b, Ws):
    for i in range(nr):
        o = pgeti(plro, i) + b
        s = pload(pRb, o, Z)
        for q in range(r):
            s = vfma(pload(pW, (r + q) * Ws + b, Z), -pgetf(pUt, q * nr + i), s)
        pstore(pRb, o, s)


@njit(cache=True, nogil=True)
def _lr_history(pRb, pW, plro, nr, pUt, r, Ws, w):
    """``Rb[rows] -= U LW[r:]``: the term ``-C_l v~`` of the right-hand side."""
    b = 0
    while b + 32 <= w:
        _lr_history1(pRb, pW, vsplat32(0.0), plro, nr, pUt, r, b, Ws)
        b += 32
    if b + 16 <= w:
        _lr_history1(pRb, pW, vsplat16(0.0), plro, nr, pUt, r, b, Ws)
        b += 16
    if b + 8 <= w:
        _lr_history1(pRb, pW, vsplat8(0.0), plro, nr, pUt, r, b, Ws)
        b += 8
    if b < w:
        _lr_history1(pRb, pW, vsplat4(0.0), plro, nr, pUt, r, b, Ws)


@njit(**_INL)
def _lr_sub(pX, Z, pa, pY, yo, r, pW, b, Ws):
    """``x = X[pa] - sum_q Y[yo + q] LW[r + q]``, stored at ``pa`` and returned."""
    x = pload(pX, pa, Z)
    for q in range(r):
        x = vfma(pload(pW, (r + q) * Ws + b, Z), -pgetf(pY, yo + q), x)
    pstore(pX, pa, x)
    return x


@njit(cache=True, nogil=True)
def _lr_correct(pX, pW, o, pY, r, n, Ws, w):
    """``X[o + j] -= Y[j] LW[r:]`` for every row ``j`` (``S0^-1 r`` -> ``S^-1 r``)."""
    for j in range(n):
        pa = o + j * Ws
        b = 0
        while b + 32 <= w:
            _lr_sub(pX, vsplat32(0.0), pa + b, pY, j * r, r, pW, b, Ws)
            b += 32
        if b + 16 <= w:
            _lr_sub(pX, vsplat16(0.0), pa + b, pY, j * r, r, pW, b, Ws)
            b += 16
        if b + 8 <= w:
            _lr_sub(pX, vsplat8(0.0), pa + b, pY, j * r, r, pW, b, Ws)
            b += 8
        if b < w:
            _lr_sub(pX, vsplat4(0.0), pa + b, pY, j * r, r, pW, b, Ws)


@njit(**_INL)
def _lr_contact1(pL, pW, Z, m, kb0, pD, pN, pY, r, pH, b, Ws):
    for q in range(r):
        s = Z
        for i in range(m):
            lam = pload(pL, i * Ws + b, Z)
            kb = kb0 + 4 * i
            for a in range(4):
                f = pgetf(pN, kb + a)
                if f != 0.0:
                    s = vfma(lam, f * pgetf(pY, pgeti(pD, kb + a) * r + q), s)
        pstore(pW, q * Ws + b, s)
    _lr_mat(pW, Z, r, pH, b, Ws)


@njit(cache=True, nogil=True)
def _lr_contact(pL, pW, m, kb0, pD, pN, pY, r, pH, Ws, w):
    """``LW[r:] = H U^T S0^-1 N^T lambda = H sum_j (N_j Y)^T lambda_j`` of the contact forces
    ``lambda`` (``pL``: one row of lanes per wheel; entries from ``kb0``, 4 per wheel)."""
    b = 0
    while b + 32 <= w:
        _lr_contact1(pL, pW, vsplat32(0.0), m, kb0, pD, pN, pY, r, pH, b, Ws)
        b += 32
    if b + 16 <= w:
        _lr_contact1(pL, pW, vsplat16(0.0), m, kb0, pD, pN, pY, r, pH, b, Ws)
        b += 16
    if b + 8 <= w:
        _lr_contact1(pL, pW, vsplat8(0.0), m, kb0, pD, pN, pY, r, pH, b, Ws)
        b += 8
    if b < w:
        _lr_contact1(pL, pW, vsplat4(0.0), m, kb0, pD, pN, pY, r, pH, b, Ws)


@njit(**_INL)
def _lanesum(a32, a16, a8, a4):
    """Sum of all lanes of the four chunk accumulators (folded to 4 lanes, then a tree)."""
    return vhsum(vadd(vfold(vadd(vfold(vadd(vfold(a32), a16)), a8)), a4))


@njit(cache=True, nogil=True)
def _load_tile(pF, f32, m, S, nb, cols, starts, L, k0, k1, T, Ws, pFt):
    """``Ft[(t m + q) Ws + 2 l (+1)] = F[q, cols[l], k0 + t]`` (zero before the column's start).

    ``pF``: data pointer of the complex (m, S, nb) input (complex64 if ``f32``), ``pFt`` of the
    tile. Returns ``sum (x - x)`` over the values read: 0 if they are all finite (NaN otherwise).
    """
    Z2 = vsplat2(0.0)
    chk = Z2
    for q in range(m):
        for l_ in range(L):
            st = starts[l_]
            if st >= k1:
                break
            src = (q * S + cols[l_]) * nb * 2
            o = q * Ws + 2 * l_
            step = m * Ws
            for _k in range(k0, min(st, k1)):
                pstore(pFt, o, Z2)
                o += step
            for k in range(max(k0, st), k1):
                v = pload2s(pF, src + 2 * k) if f32 else pload2d(pF, src + 2 * k)
                chk = vadd(chk, vsub(v, v))
                pstore(pFt, o, v)
                o += step
    return vhsum(chk)


@njit(cache=True, nogil=True)
def lane_width(lanes):
    """Computed lanes for ``lanes`` real lanes: 32-lane chunks, the rest padded to 4, 8, 16 or
    32 lanes (one vector: per matrix entry one index and one coefficient load serve the whole
    chunk, so one wide chunk is cheaper than several narrow ones)."""
    r = lanes % 32
    p = 0 if r == 0 else (4 if r <= 4 else (8 if r <= 8 else (16 if r <= 16 else 32)))
    return lanes - r + p


@njit(cache=True, nogil=True)
def _flush_probes(pPt, cols, starts, L, P, S, nrec, k0, klo, k1, rec0, T, Ws, pout):
    """Probe tile (P, 3, T, Ws) -> complex output (P, 3, S, nrec) (data pointer ``pout``)."""
    Z2 = vsplat2(0.0)
    for p in range(P):
        for r in range(3):
            for l_ in range(L):
                if starts[l_] >= k1:
                    break
                src = ((p * 3 + r) * T - k0) * Ws + 2 * l_
                dst = ((p * 3 + r) * S + cols[l_]) * nrec * 2 - 2 * rec0
                for k in range(klo, k1):
                    pstore(pout, dst + 2 * k, pload(pPt, src + k * Ws, Z2))


@njit(cache=True, nogil=True)
def _put_kin(pKt, act, colo, kslot, n_w, S, nrec, j, kk, Ws, pK, k32):
    """Stored components of one wheel's kinematics (scratch ``(3, Ws)``) -> output
    (nk, n_w, S, nrec) complex128 or complex64 (data pointer ``pK``) at record step ``kk``."""
    Z2 = vsplat2(0.0)
    for c in range(3):
        sl = kslot[c]
        if sl < 0:
            continue
        base = (sl * n_w + j) * S * nrec * 2 + 2 * kk
        for l_ in range(act):
            v = pload(pKt, c * Ws + 2 * l_, Z2)
            if k32:
                pstore2s(pK, base + colo[l_], v)
            else:
                pstore(pK, base + colo[l_], v)


@njit(cache=True, nogil=True)
def run_block(cols, starts, nb, Ws, T, scheme, program, forcing, points, loads, probes, kin,
              icwt, lowrank):
    """Integrate the columns ``cols`` (sorted by ``starts``) of one block over the b-grid.

    ``Ws`` lanes per row of the state, ``T`` steps per data tile; the other arguments are the
    tuples :class:`Scheme` (``dt, beta, gamma, V, thr``), :class:`Program` (the factor's row
    programs, see :class:`Factor`), :class:`Forcing`, :class:`Points`, :class:`Loads`,
    :class:`Probes`, :class:`Kinematics`, :class:`Icwt` and :class:`LowRank`, whose fields are:

    ``F64``/``F32``: float view (m, S, 2 nb) of the forcing at the DOFs listed by ``frow``
    (``frow[dof]``: first forcing row of that DOF or -1, ``fnext[q]``: next row of the same DOF);
    the one selected by ``f32`` is read (the other may be empty); likewise the point forces
    ``Q64``/``Q32`` (n_w, S, 2 nb). Point data per step: ``mk[k]`` wheels on the rail, their
    index ``wid``, DOFs ``D``, weights ``N, Nx, Nxx``, Woodbury rows ``Rw`` and history weights
    ``Av, Au``, capacitance inverse ``capinv``, first contact DOF ``dmin`` (``implicit``: moving
    mass; otherwise ``N^T Q`` is applied as a load). Outputs from step ``rec0`` on: probes (CSR
    ``pptr, pidx, pw``) into ``out_p`` (P, 3, S, 2 nrec); kinematics component ``c`` into
    ``K64``/``K32`` (nk, n_w, S, 2 nrec) at slot ``kslot[c]`` (-1: not stored), their ICWT into
    ``out_ki`` (3, n_w, nrec) if ``kin_icwt``. Streamed ICWT (weights ``iw`` (S, 2)) at
    ``idofs`` into this block's ``out_i`` (3, k, nb), every step. Low-rank damping term
    ``U D U^T`` on ``rows`` (``Ut = U^T``, ``Y = S0^-1 U``, ``H``, see :func:`factor`), or
    ``lowrank=None`` (a separately compiled version without it, as fast as before the term
    existed): after the banded solve the Woodbury step ``x = y - Y H U^T y`` precedes the
    corrector, the standard form adds ``-U D U^T v~`` to the right-hand side, and with the
    moving mass ``y0`` and the correction ``S0^-1 N^T lambda`` each get that step (the second
    from ``U^T S0^-1 N^T lambda = (N Y)^T lambda``). Returns ``(step, column)`` of
    the first blow-up (non-finite ``a`` or ``|u| >= thr``), ``(-2, k)`` / ``(-3, k)`` if a
    forcing / point-force value read for the tile from step ``k`` is not finite, else
    ``(-1, -1)``.
    """
    dt, beta, gamma, V, thr = scheme
    n, h, bw, fe, fj, fc, flo, fl, bcnt, bl, dg, fl1, bl1, incr, rho, ie, ij, icf = program
    frow, fnext, F64, F32, f32 = forcing
    implicit, n_w, mk, wid, D, N, Nx, Nxx, Rw, Av, Au, capinv, dmin = points
    has_q, Q64, Q32, q32 = loads
    rec0, pptr, pidx, pw, out_p = probes
    kslot, K64, K32, k32, kin_icwt, out_ki = kin
    iw, idofs, out_i = icwt
    if lowrank is None:  # no term (a caller of its own): pruned at compile time
        r_lr = 0
        lr_rows = np.zeros(0, dtype=np.int64)
        lr_Ut = np.zeros((0, 0))
        lr_D = np.zeros((0, 0))
        lr_Y = np.zeros((0, 0))
        lr_H = np.zeros((0, 0))
    else:
        r_lr, lr_rows, lr_Ut, lr_D, lr_Y, lr_H = lowrank
    lr = r_lr > 0
    nr = lr_rows.size
    lr_hist = lr and not incr  # the standard form carries -C_l v~ (the incremental form no C)
    L = cols.size
    if L == 0 or starts[0] >= nb:
        return -1, -1
    W4 = lane_width(2 * L)
    nI = idofs.size
    P = pptr.size - 1
    m_in = F64.shape[0] if not f32 else F32.shape[0]
    S_ = iw.shape[0]
    nrec = nb - rec0
    pF = F32.ctypes.data if f32 else F64.ctypes.data
    pQ = Q32.ctypes.data if q32 else Q64.ctypes.data
    icslot = np.full(n, -1, dtype=np.int64)
    for q in range(nI):
        icslot[idofs[q]] = q
    want_kin = kslot.max() >= 0
    n_k = want_kin or kin_icwt
    mx = wid.shape[1]
    X = np.zeros((4 if incr else 3) * n * Ws + 16)
    R2 = np.zeros(n * Ws + 16 if implicit else 16)
    Rb = np.zeros(n * Ws + 16 if ((has_q and not implicit) or lr_hist) else 16)
    LW = np.zeros(2 * r_lr * Ws + 16)
    Lam = np.zeros(mx * Ws + 16 if (implicit and lr) else 16)
    lro = np.empty(max(1, nr), dtype=np.int64)
    for i in range(nr):
        lro[i] = lr_rows[i] * Ws
    touched = np.zeros(n, dtype=np.uint8)
    ev = np.zeros(mx * Ws + 16 if implicit else 16)
    Ft = np.zeros(max(1, m_in) * (T + 1) * Ws + 16)  # steps k0 - 1 .. k1 - 1
    Qt = np.zeros(max(1, n_w) * (T + 1) * Ws + 16 if has_q else 16)
    Pt = np.zeros(max(1, P) * 3 * T * Ws + 16)
    Kt = np.zeros(3 * Ws + 16)  # kinematics of one wheel (scratch)
    colo = np.empty(L, dtype=np.int64)
    for l_ in range(L):
        colo[l_] = cols[l_] * nrec * 2
    kf = np.zeros(max(1, n_w) * T, dtype=np.uint8)
    KI = np.zeros(T * 3 * max(1, n_w))
    It = np.zeros(T * 3 * max(1, nI))
    iwv = np.zeros(Ws + 16)
    for l_ in range(L):
        iwv[2 * l_] = iw[cols[l_], 0]
        iwv[2 * l_ + 1] = -iw[cols[l_], 1]
    if incr:  # entries of the incremental form (M on a, K on v; no predictor)
        pe_, pj_, pc_ = ie, ij, icf
    else:
        pe_, pj_, pc_ = fe, fj, fc
    fo = np.empty(max(1, pj_.size), dtype=np.int64)
    for e in range(pj_.size):
        fo[e] = pj_[e] * Ws
    hh = 0 if incr else h
    pX = X.ctypes.data
    pR2 = R2.ctypes.data
    pRb = Rb.ctypes.data
    pev = ev.ctypes.data
    pW = LW.ctypes.data
    pL = Lam.ctypes.data
    plro = lro.ctypes.data
    pUt = lr_Ut.ctypes.data
    pDl = lr_D.ctypes.data
    pY = lr_Y.ctypes.data
    pH = lr_H.ctypes.data
    pFt = Ft.ctypes.data
    pQt = Qt.ctypes.data
    pPt = Pt.ctypes.data
    pKt = Kt.ctypes.data
    piwv = iwv.ctypes.data
    pfo = fo.ctypes.data
    pfc = pc_.ctypes.data
    pfl = fl.ctypes.data
    pbl = bl.ctypes.data
    pfnext = fnext.ctypes.data
    pD = D.ctypes.data
    pN = N.ctypes.data
    pNx = Nx.ctypes.data
    pNxx = Nxx.ctypes.data
    pAv = Av.ctypes.data
    pAu = Au.ctypes.data
    pRw = Rw.ctypes.data
    pcap = capinv.ctypes.data
    ppidx = pidx.ctypes.data
    ppw = pw.ctypes.data
    Z32 = vsplat32(0.0)
    Z16 = vsplat16(0.0)
    Z8 = vsplat8(0.0)
    Z4 = vsplat4(0.0)
    bu = beta * dt * dt
    bv = gamma * dt
    c_v = dt * (1.0 - gamma)
    c_u = dt * dt * (0.5 - beta)
    oU = 0
    oV = n * Ws
    oA = 2 * n * Ws
    oY = 3 * n * Ws if incr else oA  # first sweep's y (incremental form: its own plane)
    qs = Ws
    dqf = m_in * Ws
    act = 0
    for k0 in range(starts[0], nb, T):
        k1 = min(nb, k0 + T)
        if m_in:
            if f32:
                fchk = _load_tile(pF, True, m_in, S_, nb, cols, starts, L, k0 - 1, k1, T, Ws, pFt)
            else:
                fchk = _load_tile(pF, False, m_in, S_, nb, cols, starts, L, k0 - 1, k1, T, Ws, pFt)
            if not (fchk == 0.0):
                return -2, k0  # non-finite forcing
        if has_q:
            if q32:
                fchk = _load_tile(pQ, True, n_w, S_, nb, cols, starts, L, k0 - 1, k1, T, Ws, pQt)
            else:
                fchk = _load_tile(pQ, False, n_w, S_, nb, cols, starts, L, k0 - 1, k1, T, Ws, pQt)
            if not (fchk == 0.0):
                return -3, k0  # non-finite point forces
        for k in range(k0, k1):
            t = k - k0
            ptf = (t + 1) * m_in * Ws  # this step's row of the forcing tile
            while act < L and starts[act] <= k:
                act += 1
            w = min(W4, lane_width(2 * act))
            m = mk[k]
            if m > 0 and has_q and not implicit:  # r += N^T Q (moving loads)
                for i in range(m):
                    pq = wid[k, i] * Ws + (t + 1) * n_w * Ws
                    kb = (k * mx + i) * 4
                    b = 0
                    while b + 32 <= w:
                        _scatter(pRb, pQt, Z32, pq + b, Ws, b, pD, pN, kb, 1.0)
                        b += 32
                    while b + 16 <= w:
                        _scatter(pRb, pQt, Z16, pq + b, Ws, b, pD, pN, kb, 1.0)
                        b += 16
                    if b + 8 <= w:
                        _scatter(pRb, pQt, Z8, pq + b, Ws, b, pD, pN, kb, 1.0)
                        b += 8
                    if b < w:
                        _scatter(pRb, pQt, Z4, pq + b, Ws, b, pD, pN, kb, 1.0)
                    for a in range(4):
                        if N[k, i, a] != 0.0:
                            touched[D[k, i, a]] = 1
            if incr and k > 0 and mk[k - 1] > 0 and has_q and not implicit:
                for i in range(mk[k - 1]):  # incremental form: minus last step's N^T Q
                    pq = wid[k - 1, i] * Ws + t * n_w * Ws
                    kb = ((k - 1) * mx + i) * 4
                    b = 0
                    while b + 32 <= w:
                        _scatter(pRb, pQt, Z32, pq + b, Ws, b, pD, pN, kb, -1.0)
                        b += 32
                    while b + 16 <= w:
                        _scatter(pRb, pQt, Z16, pq + b, Ws, b, pD, pN, kb, -1.0)
                        b += 16
                    if b + 8 <= w:
                        _scatter(pRb, pQt, Z8, pq + b, Ws, b, pD, pN, kb, -1.0)
                        b += 8
                    if b < w:
                        _scatter(pRb, pQt, Z4, pq + b, Ws, b, pD, pN, kb, -1.0)
                    for a in range(4):
                        if N[k - 1, i, a] != 0.0:
                            touched[D[k - 1, i, a]] = 1
            if lr_hist:  # r -= C_l v~ = U D U^T (v + (1 - gamma) dt a) on the rows (old state)
                _lr_project(pX, pW, oV, oA, c_v, plro, nr, pUt, r_lr, pDl, Ws, w)
                _lr_history(pRb, pW, plro, nr, pUt, r_lr, Ws, w)
                for i in range(nr):
                    touched[lr_rows[i]] = 1
            # ---- forward sweep: predictor (row i + h), r = f - C v~ - K u~, U^T y = r
            #      (incremental form: u += dt v, r = df + (1 + rho) M a - dt K v)
            for i in range(-hh, n):
                ip = i + hh
                if incr:
                    pu = oU + i * Ws
                    pv = oV + i * Ws
                    b = 0
                    while b + 32 <= w:
                        _preu(pX, pu + b, pv + b, Z32, dt)
                        b += 32
                    if b + 16 <= w:
                        _preu(pX, pu + b, pv + b, Z16, dt)
                        b += 16
                    if b + 8 <= w:
                        _preu(pX, pu + b, pv + b, Z8, dt)
                        b += 8
                    if b < w:
                        _preu(pX, pu + b, pv + b, Z4, dt)
                elif ip < n:
                    pu = oU + ip * Ws
                    pv = oV + ip * Ws
                    pa = oA + ip * Ws
                    b = 0
                    while b + 32 <= w:
                        _predict(pX, pu + b, pv + b, pa + b, Z32, dt, c_u, c_v)
                        b += 32
                    if b + 16 <= w:
                        _predict(pX, pu + b, pv + b, pa + b, Z16, dt, c_u, c_v)
                        b += 16
                    if b + 8 <= w:
                        _predict(pX, pu + b, pv + b, pa + b, Z8, dt, c_u, c_v)
                        b += 8
                    if b < w:
                        _predict(pX, pu + b, pv + b, pa + b, Z4, dt, c_u, c_v)
                if i < 0:
                    continue
                q0 = uget(frow, i)
                tch = touched[i] != 0
                e0 = uget(pe_, i)
                e1 = uget(pe_, i + 1)
                lo = uget(flo, i)
                pf = oY + (i - bw) * Ws
                fli = i * bw
                d = uget(dg, i)
                c1 = uget(fl1, i)
                pa = oY + i * Ws
                pr = i * Ws
                b = 0
                while b + 32 <= w:
                    _forward(pX, pFt, pRb, Z32, q0, pfnext, ptf + b, qs, tch, pr + b, e0, e1, pfo,
                             pfc, b, pf + b, lo, bw, Ws, pfl, fli, d, c1, pa + b, incr, dqf)
                    b += 32
                while b + 16 <= w:
                    _forward(pX, pFt, pRb, Z16, q0, pfnext, ptf + b, qs, tch, pr + b, e0, e1, pfo,
                             pfc, b, pf + b, lo, bw, Ws, pfl, fli, d, c1, pa + b, incr, dqf)
                    b += 16
                if b + 8 <= w:
                    _forward4(pX, pFt, pRb, Z8, q0, pfnext, ptf + b, qs, tch, pr + b, e0, e1, pfo,
                             pfc, b, pf + b, lo, bw, Ws, pfl, fli, d, c1, pa + b, incr, dqf)
                    b += 8
                if b < w:
                    _forward4(pX, pFt, pRb, Z4, q0, pfnext, ptf + b, qs, tch, pr + b, e0, e1, pfo,
                             pfc, b, pf + b, lo, bw, Ws, pfl, fli, d, c1, pa + b, incr, dqf)
                if tch:
                    _zero(pRb, pr, w, Z32, Z4)
                    touched[i] = 0
            # ---- backward sweep: U x = y, the corrector and the streamed ICWT of the row
            big32 = Z32
            chk32 = Z32
            big16 = Z16
            chk16 = Z16
            big8 = Z8
            chk8 = Z8
            big4 = Z4
            chk4 = Z4
            wood = implicit and m > 0
            defer = wood or lr  # the corrector follows a Woodbury step
            for j in range(n - 1, -1, -1):
                cnt = uget(bcnt, j)
                blj = j * bw
                d = uget(dg, j)
                c1 = uget(bl1, j)
                pa = oY + j * Ws
                pA = oA + j * Ws
                pu = oU + j * Ws
                pv = oV + j * Ws
                ic = uget(icslot, j)
                icw = ic >= 0 and not defer
                su32, sv32, sa32 = Z32, Z32, Z32
                su16, sv16, sa16 = Z16, Z16, Z16
                su8, sv8, sa8 = Z8, Z8, Z8
                su4, sv4, sa4 = Z4, Z4, Z4
                b = 0
                while b + 32 <= w:
                    x32 = _backward(pX, Z32, cnt, pa + b, Ws, pbl, blj, d, c1)
                    if not defer:
                        big32, chk32, su32, sv32, sa32 = _finish(
                            pX, x32, Z32, pu + b, pv + b, pA + b, incr, rho, bu, bv, big32, chk32,
                            icw, piwv, b, su32, sv32, sa32)
                    b += 32
                if b + 16 <= w:
                    x16 = _backward(pX, Z16, cnt, pa + b, Ws, pbl, blj, d, c1)
                    if not defer:
                        big16, chk16, su16, sv16, sa16 = _finish(
                            pX, x16, Z16, pu + b, pv + b, pA + b, incr, rho, bu, bv, big16, chk16,
                            icw, piwv, b, su16, sv16, sa16)
                    b += 16
                if b + 8 <= w:
                    x8 = _backward(pX, Z8, cnt, pa + b, Ws, pbl, blj, d, c1)
                    if not defer:
                        big8, chk8, su8, sv8, sa8 = _finish(
                            pX, x8, Z8, pu + b, pv + b, pA + b, incr, rho, bu, bv, big8, chk8,
                            icw, piwv, b, su8, sv8, sa8)
                    b += 8
                if b < w:
                    x4 = _backward(pX, Z4, cnt, pa + b, Ws, pbl, blj, d, c1)
                    if not defer:
                        big4, chk4, su4, sv4, sa4 = _finish(
                            pX, x4, Z4, pu + b, pv + b, pA + b, incr, rho, bu, bv, big4, chk4,
                            icw, piwv, b, su4, sv4, sa4)
                if icw:
                    pi_ = t * 3 * nI + ic
                    It[pi_] = _lanesum(su32, su16, su8, su4)
                    It[pi_ + nI] = _lanesum(sv32, sv16, sv8, sv4)
                    It[pi_ + 2 * nI] = _lanesum(sa32, sa16, sa8, sa4)
            if wood and lr:  # y0 = S^-1 r: the low-rank Woodbury step on S0^-1 r
                _lr_project(pX, pW, oA, 0, 0.0, plro, nr, pUt, r_lr, pH, Ws, w)
                _lr_correct(pX, pW, oA, pY, r_lr, n, Ws, w)
            elif lr:
                # ---- low-rank Woodbury step x = y - Y H U^T y, then the corrector and the
                #      streamed ICWT of the row
                _lr_project(pX, pW, oY, 0, 0.0, plro, nr, pUt, r_lr, pH, Ws, w)
                for j in range(n):
                    pa = oY + j * Ws
                    pA = oA + j * Ws
                    pu = oU + j * Ws
                    pv = oV + j * Ws
                    yo = j * r_lr
                    ic = uget(icslot, j)
                    icw = ic >= 0
                    su32, sv32, sa32 = Z32, Z32, Z32
                    su16, sv16, sa16 = Z16, Z16, Z16
                    su8, sv8, sa8 = Z8, Z8, Z8
                    su4, sv4, sa4 = Z4, Z4, Z4
                    b = 0
                    while b + 32 <= w:
                        x32 = _lr_sub(pX, Z32, pa + b, pY, yo, r_lr, pW, b, Ws)
                        big32, chk32, su32, sv32, sa32 = _finish(
                            pX, x32, Z32, pu + b, pv + b, pA + b, incr, rho, bu, bv, big32, chk32,
                            icw, piwv, b, su32, sv32, sa32)
                        b += 32
                    if b + 16 <= w:
                        x16 = _lr_sub(pX, Z16, pa + b, pY, yo, r_lr, pW, b, Ws)
                        big16, chk16, su16, sv16, sa16 = _finish(
                            pX, x16, Z16, pu + b, pv + b, pA + b, incr, rho, bu, bv, big16, chk16,
                            icw, piwv, b, su16, sv16, sa16)
                        b += 16
                    if b + 8 <= w:
                        x8 = _lr_sub(pX, Z8, pa + b, pY, yo, r_lr, pW, b, Ws)
                        big8, chk8, su8, sv8, sa8 = _finish(
                            pX, x8, Z8, pu + b, pv + b, pA + b, incr, rho, bu, bv, big8, chk8,
                            icw, piwv, b, su8, sv8, sa8)
                        b += 8
                    if b < w:
                        x4 = _lr_sub(pX, Z4, pa + b, pY, yo, r_lr, pW, b, Ws)
                        big4, chk4, su4, sv4, sa4 = _finish(
                            pX, x4, Z4, pu + b, pv + b, pA + b, incr, rho, bu, bv, big4, chk4,
                            icw, piwv, b, su4, sv4, sa4)
                    if icw:
                        pi_ = t * 3 * nI + ic
                        It[pi_] = _lanesum(su32, su16, su8, su4)
                        It[pi_ + nI] = _lanesum(sv32, sv16, sv8, sv4)
                        It[pi_ + 2 * nI] = _lanesum(sa32, sa16, sa8, sa4)
            if wood:
                # ---- Woodbury: e = Q - Av v~ - Au u~ - R y0, lambda = capinv e,
                #      a = y0 + S0^-1 N^T lambda
                for i in range(m):
                    pq = wid[k, i] * Ws + (t + 1) * n_w * Ws
                    pe = i * Ws
                    kb = (k * mx + i) * 4
                    b = 0
                    while b + 32 <= w:
                        _ev(pX, pQt, pev, Z32, has_q, pq + b, pe + b, oU, oV, oA, Ws, b, pD, pAv,
                            pAu, pRw, kb)
                        b += 32
                    while b + 16 <= w:
                        _ev(pX, pQt, pev, Z16, has_q, pq + b, pe + b, oU, oV, oA, Ws, b, pD, pAv,
                            pAu, pRw, kb)
                        b += 16
                    if b + 8 <= w:
                        _ev(pX, pQt, pev, Z8, has_q, pq + b, pe + b, oU, oV, oA, Ws, b, pD, pAv,
                            pAu, pRw, kb)
                        b += 8
                    if b < w:
                        _ev(pX, pQt, pev, Z4, has_q, pq + b, pe + b, oU, oV, oA, Ws, b, pD, pAv,
                            pAu, pRw, kb)
                for i in range(m):
                    kb = (k * mx + i) * 4
                    cb_ = (k * mx + i) * mx
                    pe = i * Ws
                    b = 0
                    while b + 32 <= w:
                        _lam(pev, pR2, Z32, m, Ws, b, pcap, cb_, pD, pN, kb, lr, pL, pe + b)
                        b += 32
                    while b + 16 <= w:
                        _lam(pev, pR2, Z16, m, Ws, b, pcap, cb_, pD, pN, kb, lr, pL, pe + b)
                        b += 16
                    if b + 8 <= w:
                        _lam(pev, pR2, Z8, m, Ws, b, pcap, cb_, pD, pN, kb, lr, pL, pe + b)
                        b += 8
                    if b < w:
                        _lam(pev, pR2, Z4, m, Ws, b, pcap, cb_, pD, pN, kb, lr, pL, pe + b)
                if lr:  # U^T S0^-1 N^T lambda, for the low-rank step on the correction
                    _lr_contact(pL, pW, m, k * mx * 4, pD, pN, pY, r_lr, pH, Ws, w)
                for i in range(dmin[k], n):
                    lo = uget(flo, i)
                    pf = (i - bw) * Ws
                    fli = i * bw
                    d = uget(dg, i)
                    c1 = uget(fl1, i)
                    pi = i * Ws
                    b = 0
                    while b + 32 <= w:
                        _forward2(pR2, Z32, lo, bw, pf + b, Ws, pfl, fli, d, c1, pi + b)
                        b += 32
                    while b + 16 <= w:
                        _forward2(pR2, Z16, lo, bw, pf + b, Ws, pfl, fli, d, c1, pi + b)
                        b += 16
                    if b + 8 <= w:
                        _forward2(pR2, Z8, lo, bw, pf + b, Ws, pfl, fli, d, c1, pi + b)
                        b += 8
                    if b < w:
                        _forward2(pR2, Z4, lo, bw, pf + b, Ws, pfl, fli, d, c1, pi + b)
                for j in range(n - 1, -1, -1):
                    cnt = uget(bcnt, j)
                    blj = j * bw
                    d = uget(dg, j)
                    c1 = uget(bl1, j)
                    pa = oA + j * Ws
                    pA = pa
                    pu = oU + j * Ws
                    pv = oV + j * Ws
                    pj = j * Ws
                    ic = uget(icslot, j)
                    icw = ic >= 0
                    su32, sv32, sa32 = Z32, Z32, Z32
                    su16, sv16, sa16 = Z16, Z16, Z16
                    su8, sv8, sa8 = Z8, Z8, Z8
                    su4, sv4, sa4 = Z4, Z4, Z4
                    b = 0
                    while b + 32 <= w:
                        x32 = _backward2(pX, pR2, Z32, cnt, pj + b, Ws, pbl, blj, d, c1, pa + b)
                        if lr:
                            x32 = _lr_sub(pX, Z32, pa + b, pY, j * r_lr, r_lr, pW, b, Ws)
                        big32, chk32, su32, sv32, sa32 = _finish(
                            pX, x32, Z32, pu + b, pv + b, pA + b, incr, rho, bu, bv, big32, chk32,
                            icw, piwv, b, su32, sv32, sa32)
                        b += 32
                    if b + 16 <= w:
                        x16 = _backward2(pX, pR2, Z16, cnt, pj + b, Ws, pbl, blj, d, c1, pa + b)
                        if lr:
                            x16 = _lr_sub(pX, Z16, pa + b, pY, j * r_lr, r_lr, pW, b, Ws)
                        big16, chk16, su16, sv16, sa16 = _finish(
                            pX, x16, Z16, pu + b, pv + b, pA + b, incr, rho, bu, bv, big16, chk16,
                            icw, piwv, b, su16, sv16, sa16)
                        b += 16
                    if b + 8 <= w:
                        x8 = _backward2(pX, pR2, Z8, cnt, pj + b, Ws, pbl, blj, d, c1, pa + b)
                        if lr:
                            x8 = _lr_sub(pX, Z8, pa + b, pY, j * r_lr, r_lr, pW, b, Ws)
                        big8, chk8, su8, sv8, sa8 = _finish(
                            pX, x8, Z8, pu + b, pv + b, pA + b, incr, rho, bu, bv, big8, chk8,
                            icw, piwv, b, su8, sv8, sa8)
                        b += 8
                    if b < w:
                        x4 = _backward2(pX, pR2, Z4, cnt, pj + b, Ws, pbl, blj, d, c1, pa + b)
                        if lr:
                            x4 = _lr_sub(pX, Z4, pa + b, pY, j * r_lr, r_lr, pW, b, Ws)
                        big4, chk4, su4, sv4, sa4 = _finish(
                            pX, x4, Z4, pu + b, pv + b, pA + b, incr, rho, bu, bv, big4, chk4,
                            icw, piwv, b, su4, sv4, sa4)
                    if icw:
                        pi_ = t * 3 * nI + ic
                        It[pi_] = _lanesum(su32, su16, su8, su4)
                        It[pi_ + nI] = _lanesum(sv32, sv16, sv8, sv4)
                        It[pi_ + 2 * nI] = _lanesum(sa32, sa16, sa8, sa4)
                    jz = j + bw + 1
                    if jz < n:
                        _zero(pR2, jz * Ws, w, Z32, Z4)
                for j in range(min(bw + 1, n)):
                    _zero(pR2, j * Ws, w, Z32, Z4)
            big = max(max(vhmax(big32), vhmax(big16)), max(vhmax(big8), vhmax(big4)))
            chk = _lanesum(chk32, chk16, chk8, chk4)
            if not (big < thr) or not (chk == 0.0):
                for c in range(w):
                    for i in range(n):
                        x = X[oA + i * Ws + c]
                        if not (abs(X[oU + i * Ws + c]) < thr) or not (x - x == 0.0):
                            return k, cols[c // 2]
                return k, cols[0]
            # ---- outputs
            if k >= rec0:
                for p in range(P):
                    p0 = pptr[p]
                    p1 = pptr[p + 1]
                    for r in range(3):
                        po = r * n * Ws
                        pout = ((p * 3 + r) * T + t) * Ws
                        b = 0
                        while b + 32 <= w:
                            _probe(pX, pPt, Z32, p0, p1, ppidx, ppw, po + b, Ws, pout + b)
                            b += 32
                        while b + 16 <= w:
                            _probe(pX, pPt, Z16, p0, p1, ppidx, ppw, po + b, Ws, pout + b)
                            b += 16
                        if b + 8 <= w:
                            _probe(pX, pPt, Z8, p0, p1, ppidx, ppw, po + b, Ws, pout + b)
                            b += 8
                        if b < w:
                            _probe(pX, pPt, Z4, p0, p1, ppidx, ppw, po + b, Ws, pout + b)
                if n_k:
                    for i in range(m):
                        j = wid[k, i]
                        kf[j * T + t] = 1
                        kb = (k * mx + i) * 4
                        pk0 = 0
                        pk1 = Ws
                        pk2 = 2 * Ws
                        a32 = (Z32, Z32, Z32)
                        a16 = (Z16, Z16, Z16)
                        a8 = (Z8, Z8, Z8)
                        a4 = (Z4, Z4, Z4)
                        b = 0
                        while b + 32 <= w:
                            a32 = _kin(pX, pKt, piwv, Z32, oU, oV, oA, Ws, b, pD, pN, pNx, pNxx,
                                       V, kb, want_kin, pk0 + b, pk1 + b, pk2 + b, a32[0],
                                       a32[1], a32[2])
                            b += 32
                        while b + 16 <= w:
                            a16 = _kin(pX, pKt, piwv, Z16, oU, oV, oA, Ws, b, pD, pN, pNx, pNxx,
                                       V, kb, want_kin, pk0 + b, pk1 + b, pk2 + b, a16[0],
                                       a16[1], a16[2])
                            b += 16
                        if b + 8 <= w:
                            a8 = _kin(pX, pKt, piwv, Z8, oU, oV, oA, Ws, b, pD, pN, pNx, pNxx,
                                      V, kb, want_kin, pk0 + b, pk1 + b, pk2 + b, a8[0], a8[1],
                                      a8[2])
                            b += 8
                        if b < w:
                            a4 = _kin(pX, pKt, piwv, Z4, oU, oV, oA, Ws, b, pD, pN, pNx, pNxx,
                                      V, kb, want_kin, pk0 + b, pk1 + b, pk2 + b, a4[0], a4[1],
                                      a4[2])
                        if kin_icwt:
                            for c in range(3):
                                KI[(t * 3 + c) * n_w + j] = _lanesum(a32[c], a16[c], a8[c],
                                                                     a4[c])
                        if want_kin:  # straight from the one-wheel scratch to the output
                            _put_kin(pKt, act, colo, kslot, n_w, S_, nrec, j, k - rec0, Ws,
                                     K32.ctypes.data if k32 else K64.ctypes.data, k32)
        # ---- end of tile: write out
        klo = max(k0, rec0)
        if k1 > klo:
            _flush_probes(pPt, cols, starts, L, P, S_, nrec, k0, klo, k1, rec0, T, Ws,
                          out_p.ctypes.data)
            if kin_icwt:
                for k in range(klo, k1):
                    t = k - k0
                    for j in range(n_w):
                        if kf[j * T + t]:
                            for c in range(3):
                                out_ki[c, j, k - rec0] = KI[(t * 3 + c) * n_w + j]
        for r in range(3):
            for q in range(nI):
                for k in range(k0, k1):
                    out_i[r, q, k] += It[((k - k0) * 3 + r) * nI + q]
        for c in range(kf.size):
            kf[c] = 0
    return -1, -1


# ------------------------------------------------------------------------------------------
# driver (Python): blocks of columns, one thread each
class Scheme(NamedTuple):
    """Step, Newmark parameters, wheel speed and blow-up threshold of :func:`run_block`."""

    dt: float
    beta: float
    gamma: float
    V: float
    thr: float


class Program(NamedTuple):
    """The factor's row programs (fields of :class:`Factor`; ``incr``: incremental form used,
    ``icf`` its coefficients ``Factor.ic``)."""

    n: int
    h: int
    bw: int
    fe: NDArray
    fj: NDArray
    fc: NDArray
    flo: NDArray
    fl: NDArray
    bcnt: NDArray
    bl: NDArray
    dg: NDArray
    fl1: NDArray
    bl1: NDArray
    incr: bool
    rho: float
    ie: NDArray
    ij: NDArray
    icf: NDArray


class LowRank(NamedTuple):
    """The constant low-rank damping term (:class:`Factor`'s ``lr_*``; ``r = 0``: none)."""

    r: int
    rows: NDArray
    Ut: NDArray
    D: NDArray
    Y: NDArray
    H: NDArray


class Forcing(NamedTuple):
    """Forcing rows per DOF (``frow``, ``fnext``) and its float views (``f32``: read ``F32``)."""

    frow: NDArray
    fnext: NDArray
    F64: NDArray
    F32: NDArray
    f32: bool


class Points(NamedTuple):
    """Per-step contact data of :class:`Contact` (``implicit``: moving added mass)."""

    implicit: bool
    n_w: int
    mk: NDArray
    wid: NDArray
    D: NDArray
    N: NDArray
    Nx: NDArray
    Nxx: NDArray
    Rw: NDArray
    Av: NDArray
    Au: NDArray
    capinv: NDArray
    dmin: NDArray


class Loads(NamedTuple):
    """Point forces ``N^T Q`` (``has_q``) as float views (``q32``: read ``Q32``)."""

    has_q: bool
    Q64: NDArray
    Q32: NDArray
    q32: bool


class Probes(NamedTuple):
    """Probe rows (CSR ``pptr, pidx, pw``), first recorded step ``rec0`` and the output."""

    rec0: int
    pptr: NDArray
    pidx: NDArray
    pw: NDArray
    out_p: NDArray


class Kinematics(NamedTuple):
    """Stored kinematic components (``kslot``), their outputs and the streamed ICWT flag."""

    kslot: NDArray
    K64: NDArray
    K32: NDArray
    k32: bool
    kin_icwt: bool
    out_ki: NDArray


class Icwt(NamedTuple):
    """Streamed inverse transform: weights ``iw`` (S, 2), DOFs ``idofs`` and the output."""

    iw: NDArray
    idofs: NDArray
    out_i: NDArray


def _float_view(a: NDArray | None, ndim: int) -> tuple[NDArray, NDArray, bool]:
    """(float64 view, float32 view, is32) of a complex array (the unused one empty)."""
    e64 = np.zeros((0,) + (1,) * (ndim - 2) + (2,))
    e32 = np.zeros((0,) + (1,) * (ndim - 2) + (2,), np.float32)
    if a is None:
        return e64, e32, False
    if a.dtype == np.complex64:
        return e64, a.view(np.float32), True
    return a.view(np.float64), e32, False


def _blocks(work: NDArray, workers: int) -> list[list[int]]:
    """Longest-processing-time-first assignment of columns (by active steps) to blocks."""
    order = np.argsort(-work, kind="stable")
    load = np.zeros(workers)
    blocks: list[list[int]] = [[] for _ in range(workers)]
    for s in order:
        b = int(np.argmin(load))
        blocks[b].append(int(s))
        load[b] += work[s]
    return [b for b in blocks if b]


def run_columns(fac: Factor, dt: float, beta: float, gamma: float, *, S: int, nb: int,
                forcing_dofs: NDArray, forcing: NDArray | None, contact: Contact | None,
                point_forces: NDArray | None, implicit: bool, V: float,
                probes: tuple[NDArray, NDArray, NDArray], record_from: int,
                kin_components: tuple[int, ...] | None, kin_dtype, kin_icwt: bool,
                icwt_weights: NDArray | None, icwt_dofs: NDArray, start: NDArray,
                workers: int | None, threshold: float) -> dict:
    """Integrate all columns (validated inputs) and gather the outputs.

    ``forcing (m, S, nb)`` / ``point_forces (n_w, S, nb)``: complex128 or complex64, C-contiguous.
    ``probes``: CSR ``(ptr, idx, w)``. ``kin_components``: the stored components (None: no
    ``kin``). Returns a dict with ``probes`` complex (P, 3, S, nrec), ``kin`` (len(kin_components),
    n_w, S, nrec) of ``kin_dtype`` or None, ``kin_icwt`` float (3, n_w, nrec) or None, ``icwt``
    float (3, k, nb) or None, and ``bad``: (step, column) of the first blow-up or None.
    Raises ValueError if a forcing or point-force value that is used is not finite (checked as
    the data are read, tile by tile).
    """
    n = fac.n
    nrec = nb - record_from
    fd = np.ascontiguousarray(forcing_dofs, dtype=np.int64)
    frow = np.full(n, -1, np.int64)
    fnext = np.full(max(1, fd.size), -1, np.int64)
    for q in range(fd.size - 1, -1, -1):  # first row of each DOF, then the chain
        fnext[q] = frow[fd[q]]
        frow[fd[q]] = q
    F64, F32, f32 = _float_view(forcing, 3)
    Q64, Q32, q32 = _float_view(point_forces, 3)
    has_q = point_forces is not None
    if contact is not None:
        c = contact
        mk, wid, D, N, Nx, Nxx, R, Av, Au, cap, dmin = (c.mk, c.wid, c.D, c.N, c.Nx, c.Nxx, c.R,
                                                        c.Av, c.Au, c.capinv, c.dmin)
        n_w = int(c.key[6])
    else:
        z3i = np.zeros((1, 1, 4), np.int64)
        z3 = np.zeros((1, 1, 4))
        mk = np.zeros(nb, np.int64)
        wid, D, N, Nx, Nxx, R, Av, Au = np.zeros((1, 1), np.int64), z3i, z3, z3, z3, z3, z3, z3
        cap, dmin = np.zeros((1, 1, 1)), np.full(nb, n, np.int64)
        n_w = 0 if point_forces is None else point_forces.shape[0]
    pptr, pidx, pw = probes
    P = pptr.size - 1
    out_p = np.zeros((P, 3, S, nrec), np.complex128)
    kslot = np.full(3, -1, np.int64)
    kin = None
    K64 = np.zeros((1, 1, 1, 2))
    K32 = np.zeros((1, 1, 1, 2), np.float32)
    k32 = False
    if kin_components is not None:
        for i, comp in enumerate(kin_components):
            kslot[comp] = i
        kin = np.zeros((len(kin_components), n_w, S, nrec), kin_dtype)
        if kin.dtype == np.complex64:
            K32, k32 = kin.view(np.float32), True
        else:
            K64 = kin.view(np.float64)
    idofs = np.ascontiguousarray(icwt_dofs, dtype=np.int64)
    iw = np.zeros((S, 2))
    if icwt_weights is not None:
        iw[:, 0] = np.real(icwt_weights)
        iw[:, 1] = np.imag(icwt_weights)
    if workers is None:  # two columns cost a thread about as much as one
        workers = min(os.cpu_count() or 1, max(1, S // MIN_COLUMNS_PER_THREAD))
    blocks = _blocks(nb - start, min(int(workers), S))
    ipart = [np.zeros((3, idofs.size, nb if idofs.size else 0)) for _ in blocks]
    kpart = [np.zeros((3, n_w, nrec) if kin_icwt else (3, 0, 0)) for _ in blocks]

    scheme = Scheme(float(dt), float(beta), float(gamma), float(V), float(threshold))
    program = Program(n, fac.h, fac.bw, fac.fe, fac.fj, fac.fc, fac.flo, fac.fl, fac.bcnt, fac.bl,
                      fac.dg, fac.fl1, fac.bl1, bool(fac.incr and not implicit and INCREMENTAL),
                      fac.rho, fac.ie, fac.ij, fac.ic)
    forc = Forcing(frow, fnext, F64, F32, f32)
    points = Points(bool(implicit), int(n_w), mk, wid, D, N, Nx, Nxx, R, Av, Au, cap, dmin)
    loads = Loads(has_q, Q64, Q32, q32)
    # always the same types (rank 0: empty arrays): one compiled version, the term's passes
    # skipped at run time when there is none
    lowrank = LowRank(fac.rank, fac.lr_rows, fac.lr_Ut, fac.lr_D, fac.lr_Y, fac.lr_H)
    out_p64 = out_p.view(np.float64)

    def run(ib: int):
        cols = np.array(sorted(blocks[ib], key=lambda s: (start[s], s)), dtype=np.int64)
        Ws = ((lane_width(2 * cols.size) + 7) // 8) * 8
        return run_block(cols, np.ascontiguousarray(start[cols]), nb, Ws, TILE, scheme, program,
                         forc, points, loads, Probes(record_from, pptr, pidx, pw, out_p64),
                         Kinematics(kslot, K64, K32, k32, kin_icwt, kpart[ib]),
                         Icwt(iw, idofs, ipart[ib]), lowrank)

    if len(blocks) == 1:
        res = [run(0)]
    else:
        with ThreadPoolExecutor(max_workers=len(blocks)) as ex:
            res = list(ex.map(run, range(len(blocks))))
    for code, name in ((-2, "forcing"), (-3, "point_forces")):
        hit = [r[1] for r in res if r[0] == code]
        if hit:
            raise ValueError(f"{name} must be finite (non-finite value from step {min(hit)} on)")
    bad = [r for r in res if r[0] >= 0]
    icwt = None
    if idofs.size:
        icwt = ipart[0]
        for p in ipart[1:]:
            icwt += p
    ki = None
    if kin_icwt:
        ki = kpart[0]
        for p in kpart[1:]:
            ki += p
    return {"probes": out_p, "kin": kin, "kin_icwt": ki, "icwt": icwt,
            "bad": min(bad) if bad else None}
