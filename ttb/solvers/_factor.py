"""Factors of the constant bases of the monolithic stepper, computed once and reused.

The track-bridge block ``S_b = M + gamma dt C + beta dt^2 K`` (banded) and the train block of
:class:`ttb.solvers.monolithic.Stepper` do not depend on the speed: a sweep builds the same
matrices at every speed, so their factors are kept (by content) for the next crossing, with
what the stepper reads of the inverse: the dense ``S_b^-1`` of a small model
(:func:`base_inverse`) or, for a large one, its entries between the contact DOFs
(:func:`contact_inverse`). The
banded Cholesky factor is the compiled one of :func:`ttb.solvers._kernel.banded_cholesky`
(no threaded library call: on a machine whose cores are all busy, e.g. a process pool, a
threaded LAPACK call for this small band can take seconds).
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.linalg import cho_solve_banded, cholesky_banded

from ttb.model.track_bridge import to_banded

try:  # the compiled factor (optional: scipy's is the fallback)
    from ttb.solvers._kernel import banded_cholesky, banded_inverse, contact_window, solve_columns

    _HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    _HAVE_NUMBA = False

__all__ = ["base_factor", "base_inverse", "contact_numbering", "contact_inverse",
           "lowrank_window", "solve_base", "train_inverse", "time_major", "dense"]


def dense(A) -> NDArray:
    """``A`` as a dense float array (sparse or not)."""
    return A.toarray() if sp.issparse(A) else np.asarray(A, dtype=float)


def time_major(a: NDArray, dtype: Any = None) -> NDArray:
    """``a`` (n_w, nt[, 4]) as a contiguous (nt, n_w[, 4]) array: one step's data together."""
    return np.ascontiguousarray(np.swapaxes(a, 0, 1), dtype=dtype)


class _Base(NamedTuple):
    """Factor of the banded track-bridge base ``S_b = U^T U``."""

    ut: NDArray  # (n, b + 1), ut[j, b + i - j] = U[i, j]
    rdiag: NDArray  # 1 / diag(U)
    ks: NDArray  # envelope start of every row of ut
    cb: NDArray  # (b + 1, n), the upper banded form of scipy.linalg.cholesky_banded
    key: tuple  # the content key of S_b


# Factors of the constant bases, reused by every crossing with the same matrices (a sweep
# builds the same track-bridge at every speed): a few entries, none larger than the limit.
_CACHE: dict[tuple, Any] = {}
_CACHE_ENTRIES = 8
_CACHE_BYTES = 64 * 2**20


def _digest(*arrays: NDArray) -> str:
    h = hashlib.sha1()
    for a in arrays:
        a = np.ascontiguousarray(a)
        h.update(str((a.dtype, a.shape)).encode())
        h.update(a.tobytes())
    return h.hexdigest()


def _cached(key: tuple, build: Callable[[], Any], nbytes: int) -> Any:
    hit = _CACHE.get(key)
    if hit is not None:
        return hit
    value = build()
    if nbytes <= _CACHE_BYTES:
        while len(_CACHE) >= _CACHE_ENTRIES:
            _CACHE.pop(next(iter(_CACHE)))
        _CACHE[key] = value
    return value


def _readonly(*arrays: NDArray) -> None:
    for a in arrays:
        a.flags.writeable = False


def base_factor(S_tb: sp.csr_matrix) -> _Base:
    """Banded Cholesky factor of ``S_tb`` (cached by content).

    The compiled factor (:func:`ttb.solvers._kernel.banded_cholesky`) when numba is there:
    a threaded LAPACK call on a machine whose cores are all busy (a process pool) can take
    seconds for this small band; otherwise :func:`scipy.linalg.cholesky_banded`.
    """
    S = sp.csr_matrix(S_tb, copy=True)
    S.sum_duplicates()
    S.sort_indices()
    n = S.shape[0]
    key = ("base", n, _digest(S.indptr, S.indices, S.data))

    def build() -> _Base:
        ab = to_banded(S)
        b = ab.shape[0] - 1
        if _HAVE_NUMBA:
            ut, rdiag, ks, info = banded_cholesky(np.ascontiguousarray(ab))
            if info:
                raise np.linalg.LinAlgError(f"the track-bridge base matrix is not positive "
                                            f"definite (leading minor {info})")
            cb = np.ascontiguousarray(ut.T)
        else:  # pragma: no cover - numba is a dependency
            cb = cholesky_banded(ab, lower=False)
            ut = np.ascontiguousarray(cb.T)
            ut[np.arange(n)[:, None] + np.arange(b + 1)[None, :] < b] = 0.0
            rdiag = 1.0 / cb[-1]
            ks = np.zeros(n, dtype=np.int64)
        out = _Base(ut, rdiag, ks.astype(np.int64), cb, key)
        _readonly(*out[:4])
        return out

    return _cached(key, build, 8 * n * (2 * _half_bandwidth(S) + 3))


def _half_bandwidth(S: sp.csr_matrix) -> int:
    """Half-bandwidth of a sparse matrix (0: diagonal)."""
    S = sp.coo_matrix(S)
    return int(np.abs(S.row - S.col).max()) if S.nnz else 0


def base_inverse(base: _Base) -> NDArray:
    """Dense ``S_b^-1`` (n x n) from the factor (cached): for small models, whose compiled
    loop applies the contact correction through its rows, and the NumPy reference loop."""
    n = base.ut.shape[0]

    def build() -> NDArray:
        if _HAVE_NUMBA:
            G = banded_inverse(base.ut, base.rdiag, base.ks)
        else:  # pragma: no cover - numba is a dependency
            G = cho_solve_banded((base.cb, False), np.eye(n))
        _readonly(G)
        return G

    return _cached(("inverse",) + base.key, build, 8 * n * n)


def solve_base(base: _Base, B: NDArray) -> NDArray:
    """``S_b^-1 B`` for a few columns ``B`` (n, r) through the factor."""
    B = np.ascontiguousarray(B, dtype=float)
    if _HAVE_NUMBA:
        return solve_columns(base.ut, base.rdiag, base.ks, B)
    return cho_solve_banded((base.cb, False), B)  # pragma: no cover


def contact_numbering(dofs: NDArray, active: NDArray, n: int
                      ) -> tuple[NDArray, NDArray, int]:
    """The DOFs that can be under wheels and how far apart they are at one step.

    ``dofs`` (n_w, nt, 4) the DOFs under each wheel, ``active`` the same shape (the entries
    that count). Returns ``used`` (ascending), ``cidx`` (n,) their numbers (-1: not a contact
    DOF) and ``cw``, the widest spread of the numbers of the active entries of one step.
    """
    used = np.unique(dofs[active]).astype(np.int64)
    cidx = np.full(n, -1, dtype=np.int64)
    cidx[used] = np.arange(used.size)
    if used.size == 0:
        return used, cidx, 0
    ci = cidx[np.where(active, dofs, used[0])]
    hi = np.where(active, ci, -1).max(axis=(0, 2))
    lo = np.where(active, ci, used.size).min(axis=(0, 2))
    on = active.any(axis=(0, 2))
    return used, cidx, int((hi - lo)[on].max()) if on.any() else 0


def lowrank_window(Yc: NDArray, H: NDArray, cw: int) -> NDArray:
    """The window ``W[c, o] = Yc[c] H^T Yc[c + o - cw]^T`` (0 outside the rows) of the
    low-rank term ``Y H Y^T`` between contact DOFs, one diagonal at a time (no n_c x n_c
    array)."""
    nc = Yc.shape[0]
    Zc = Yc @ H.T
    out = np.zeros((nc, 2 * cw + 1))
    for o in range(2 * cw + 1):
        lo, hi = max(0, cw - o), min(nc, nc + cw - o)
        if lo < hi:
            out[lo:hi, o] = np.einsum("cr,cr->c", Zc[lo:hi], Yc[lo + o - cw:hi + o - cw])
    return out


def contact_inverse(base: _Base, used: NDArray, cw: int, G: NDArray | None = None,
                    lowrank: tuple[NDArray, NDArray] | None = None) -> NDArray:
    """``Gc[c, o] = G[used[c], used[c + o - cw]]``: the base inverse between the contact DOFs
    ``used`` (ascending) that can be under wheels at the same step, ``|c - c'| <= cw``.

    From the dense ``G`` when given (the same numbers), otherwise one banded solve per
    contact DOF: ``O(n_c n b)`` work and ``n_c (2 cw + 1)`` memory, no ``n x n`` array.
    ``lowrank = (Y, H)`` subtracts ``Y H Y^T`` (the Woodbury form of a low-rank damping
    term; ``G`` already includes it).
    """
    used = np.ascontiguousarray(used, dtype=np.int64)
    nc = used.size
    if G is not None:
        c = np.arange(nc)[:, None]
        c2 = c + np.arange(-cw, cw + 1)[None, :]
        ok = (c2 >= 0) & (c2 < nc)
        return np.where(ok, G[used[c], used[np.clip(c2, 0, max(nc - 1, 0))]], 0.0)

    def build() -> NDArray:
        if _HAVE_NUMBA:
            Gc = contact_window(base.ut, base.rdiag, base.ks, used, int(cw))
        else:  # pragma: no cover - numba is a dependency
            cols = cho_solve_banded((base.cb, False),
                                    np.eye(base.ut.shape[0])[:, used])[used]
            c = np.arange(nc)[:, None]
            c2 = c + np.arange(-cw, cw + 1)[None, :]
            ok = (c2 >= 0) & (c2 < nc)
            Gc = np.where(ok, 0.5 * (cols + cols.T)[c, np.clip(c2, 0, nc - 1)], 0.0)
        _readonly(Gc)
        return Gc

    Gc = _cached(("window", int(cw), _digest(used)) + base.key, build, 8 * nc * (2 * cw + 1))
    if lowrank is not None:
        Y, H = lowrank
        Gc = Gc - lowrank_window(np.ascontiguousarray(Y[used]), H, cw)
    return Gc


def train_inverse(Mt, Ct, Kt, dt: float, be: float, ga: float) -> NDArray:
    """``(M_t + gamma dt C_t + beta dt^2 K_t)^-1`` of the train block (dense, cached)."""
    S_t = dense(Mt) + ga * dt * dense(Ct) + be * dt**2 * dense(Kt)

    def build() -> NDArray:
        G = np.linalg.inv(S_t)
        _readonly(G)
        return G

    return _cached(("train", S_t.shape[0], _digest(S_t)), build, S_t.nbytes)
