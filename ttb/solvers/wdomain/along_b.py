"""Newmark integration along the translation b, all scales at once (Eqs. 7, 9, 16, 30 of [1]).

For a linear time-invariant system ``M u'' + C u' + K u = F(t)`` the CWT is linear (Eq. 7) and
turns ``d/dt`` into ``d/db`` (Eq. 9), so each scale's coefficients ``U_a(b) = W[u](a, b)``
satisfy ``M U_a'' + C U_a' + K U_a = W[F](a, b)`` (Eq. 16 for the train, Eq. 30 for the track-
bridge). Discretely the CWT is a convolution and the Newmark recursion a causal LTI filter: the
two commute, so **Newmark along b of W[F] equals W of the Newmark response** to round-off,
provided the integration starts (from rest) where ``W[F]`` is negligible -- the lead-in of
:mod:`ttb.solvers.wdomain.padding`.

The scales are the columns of one complex right-hand side; one banded Cholesky factor of
``S0 = M + gamma dt C + beta dt^2 K`` serves all of them (a constant low-rank damping term
``U D U^T``, the deck's modal damping, rides on it by the Woodbury identity: the system stays
LTI, so the identity above holds with it), and the columns are integrated in
parallel by a compiled loop that keeps only the requested outputs (probes, the rail under the
wheels, a streamed inverse transform), never the (DOF x scale x b) state.

The filter bank used here is the CWT's (L1 normalisation, Eq. 2 with MATLAB's gain) **plus one
residual channel** ``R(w) = 1 - H(w)``, where ``H`` is the transfer function of the discrete
inverse transform (:func:`ttb.icwt`). The residual is a real signal (the content below the lowest
and above the highest scale, and the scale-sum ripple); it is integrated along b like a scale.
ICWT of the scales plus the residual column is then the identity: reconstruction is exact.

References
----------
.. [1] Wu, Z.; Zhang, N.; Yao, J.; Poliakov, V. Appl. Sci. 2022, 12, 5929.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.fft as sfft
import scipy.sparse as sp
from numpy.typing import NDArray

from ttb.crossing import rail_kinematics
from ttb.errors import InstabilityError
from ttb.solvers.wdomain import _kernel as kern
from ttb.wavelets import Bump, Wavelet, apply_filter_bank, filter_bank, scale_grid

__all__ = ["Bank", "make_bank", "residual_filter", "transform", "icwt_sum", "integrate",
           "kin_options", "moving_points", "project_points", "gather_points", "to_banded_upper"]


@dataclass(frozen=True, eq=False)
class Bank:
    """Scales of the wavelet-domain solution and their inverse-transform weights.

    Attributes
    ----------
    wavelet : Wavelet
    scales, freqs : (S,) ascending scales (s) / descending centre frequencies (Hz)
    voices_per_octave : int
    fs : float
        Sampling frequency 1/dt.
    residual : bool
        Whether a residual column (index S) completes the bank.
    weights : (S [+1],) complex
        ``x(b) = Re sum_s weights[s] W_s(b)`` (L1 columns: ``2 ln2 / (nv C_delta)``; residual 1).
    """

    wavelet: Wavelet
    scales: NDArray
    freqs: NDArray
    voices_per_octave: int
    fs: float
    residual: bool
    weights: NDArray

    @property
    def n_scales(self) -> int:
        return int(self.scales.size)

    @property
    def n_columns(self) -> int:
        return self.n_scales + int(self.residual)

    @property
    def dlog_scale(self) -> float:
        return math.log(2.0) / self.voices_per_octave


def make_bank(fs: float, freq_range: tuple[float, float] = (1.0, 100.0),
              n_scales: int | None = None,
              voices_per_octave: int | None = None, wavelet: Wavelet | None = None,
              residual: bool = True) -> Bank:
    """Log-spaced scales between ``freq_range`` (MATLAB grid, see :func:`ttb.wavelets.scale_grid`).

    Give ``n_scales`` (the voices per octave follow) or ``voices_per_octave``.
    """
    wavelet = Bump() if wavelet is None else wavelet
    f_lo, f_hi = (float(v) for v in freq_range)
    if not (0 < f_lo < f_hi <= fs / 2):
        raise ValueError(f"freq_range={freq_range!r} must satisfy 0 < f_lo < f_hi <= fs/2 = "
                         f"{fs / 2:g} Hz")
    if voices_per_octave is None:
        if n_scales is None:
            voices_per_octave = 10
        else:
            if not (isinstance(n_scales, int) and 2 <= n_scales <= 1000):
                raise ValueError(f"n_scales={n_scales!r} must be an integer in [2, 1000]")
            voices_per_octave = max(1, int(round((n_scales - 1) / math.log2(f_hi / f_lo))))
    if not (isinstance(voices_per_octave, int) and 1 <= voices_per_octave <= 64):
        raise ValueError(f"voices_per_octave={voices_per_octave!r} must be an integer in [1, 64]")
    scales, freqs = scale_grid(f_lo, f_hi, wavelet, voices_per_octave)
    if n_scales is not None:
        scales, freqs = scales[:n_scales], freqs[:n_scales]
    w = np.full(scales.size, 2.0 * math.log(2.0) / voices_per_octave / wavelet.C_delta,
                dtype=np.complex128)
    if residual:
        w = np.concatenate([w, [1.0 + 0j]])
    return Bank(wavelet, scales, freqs, int(voices_per_octave), float(fs), bool(residual), w)


def residual_filter(bank: Bank, n_fft: int) -> NDArray:
    """Transfer function of the bank's residual channel, ``R(w) = 1 - H(w)``.

    ``H = (ln2/nv / C_delta) sum_s Psi(a_s w)`` is the transfer function of the discrete
    inverse transform (Eq. 3 of [1]) over the bank's scales; filtering a signal by ``R`` gives
    the part of it that the scales do not reconstruct.

    Parameters
    ----------
    bank : Bank
    n_fft : int
        Length of the periodic (FFT) grid at the bank's sampling frequency.

    Returns
    -------
    ndarray, float (n_fft // 2 + 1,)
        ``R`` on the one-sided frequency grid of ``numpy.fft.rfftfreq(n_fft, 1 / bank.fs)``.
    """
    half = filter_bank(n_fft, bank.fs, bank.wavelet, scales=bank.scales, norm="l1",
                       onesided=True)
    H = (bank.dlog_scale / bank.wavelet.C_delta) * half.sum(axis=0)
    return 1.0 - H


def transform(x: NDArray, bank: Bank, n_lead: int, n_tail: int, columns=None,
              dtype=np.complex128) -> NDArray:
    """Wavelet-domain columns of real signals on the b-grid (lead-in, record).

    ``x`` (..., nt) is zero before the record and after it; the result ``(..., C, n_lead + nt)``
    holds the L1 CWT at the chosen columns (a contiguous range of bank indices; the residual
    column, if any, has index ``bank.n_scales``) for ``b`` from ``-n_lead dt`` to the record's
    end. The transform is a linear convolution: the periodic FFT length covers lead-in, record
    and ``n_tail`` zeros (>= the half-support of the block's widest wavelet), so nothing that
    matters wraps around. The scales go through the bank of :func:`ttb.cwt` (``boundary=
    "periodic"``; for the bump its exact pruned inverse FFTs), cropped to the b-grid as they
    are computed (no padded-length intermediate). ``dtype`` complex64 halves the memory
    (relative precision ~6e-8).
    """
    cdt = np.dtype(dtype)
    if cdt not in (np.complex64, np.complex128):
        raise ValueError(f"dtype={dtype!r} must be complex64 or complex128")
    rdt = "float32" if cdt == np.complex64 else "float64"
    x = np.asarray(x, dtype=float)
    nt = x.shape[-1]
    nb = n_lead + nt
    n_fft = sfft.next_fast_len(nb + n_tail, real=True)
    cols = np.arange(bank.n_columns) if columns is None else np.asarray(columns, dtype=int)
    if cols.size and (np.any(np.diff(cols) != 1) or cols[0] < 0
                      or cols[-1] >= bank.n_columns):
        raise ValueError(f"columns must be a contiguous range of bank indices in "
                         f"[0, {bank.n_columns})")
    xp = np.zeros(x.shape[:-1] + (n_fft,), dtype=rdt)
    xp[..., n_lead:nb] = x
    sc = cols[cols < bank.n_scales]
    parts = []
    if sc.size:
        W = apply_filter_bank(xp, bank.fs, bank.wavelet, bank.scales[sc], nb, dtype=cdt)
        parts.append(W.copy() if W.base is not None else W)  # not a view of the padded array
    if cols.size > sc.size:  # the residual column
        R = residual_filter(bank, n_fft)
        res = sfft.irfft(sfft.rfft(xp, axis=-1, workers=-1) * R, n=n_fft, axis=-1,
                         workers=-1)[..., None, :nb]
        parts.append(res.astype(cdt))
    if len(parts) == 1:
        return parts[0]
    return np.concatenate(parts, axis=-2)


def icwt_sum(weights: NDArray, W: NDArray) -> NDArray:
    """``Re sum_s w_s W[..., s, :]``: the inverse transform (Eq. 3) over the columns ``s``."""
    return np.real(np.einsum("s,...sk->...k", weights, W))


# ------------------------------------------------------------------------------------------
# moving points: the ``point`` data of :func:`integrate` and their time-domain counterparts
def moving_points(rail_interpolation, x: NDArray) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """``point = (dofs, N, N_x, N_xx)`` (each (n_w, nb, 4)) of points at abscissae ``x``.

    ``rail_interpolation`` maps ``x`` (n_w, nb) to the rail's Hermite interpolation (Eq. 23);
    a point off the rail gets DOFs -1 and zero weights.
    """
    it = rail_interpolation(x)
    valid = it.on_rail[..., None] & (it.dofs >= 0)
    dofs = np.where(valid, it.dofs, -1).astype(np.int64)
    N = np.where(valid, it.N, 0.0)
    Nx = np.where(valid, it.N_x, 0.0)
    Nxx = np.where(valid, it.N_xx, 0.0)
    return dofs, N, Nx, Nxx


def project_points(dofs: NDArray, N: NDArray, P: NDArray, rows_of: NDArray,
                   n_rows: int) -> NDArray:
    """Time-domain ``sum_j N_j^T(t) P_j(t)`` on the rows ``rows_of[dof]`` -> (n_rows, nt)."""
    n_w, nt, _ = dofs.shape
    F = np.zeros((n_rows, nt))
    ok = dofs >= 0
    t_idx = np.broadcast_to(np.arange(nt)[None, :, None], dofs.shape)
    np.add.at(F, (rows_of[dofs[ok]], t_idx[ok]), (N * P[:, :, None])[ok])
    return F


def gather_points(dofs: NDArray, N: NDArray, Nx: NDArray, Nxx: NDArray, u: NDArray,
                  v: NDArray, a: NDArray, col_of: NDArray, V: float
                  ) -> tuple[NDArray, NDArray, NDArray]:
    """Rail motion ``z, z', z''`` (n_w, nt) under moving points from time-domain rail DOFs.

    ``u, v, a`` (n_rows, nt) hold the DOFs at rows ``col_of[dof]``; the convective terms are
    those of :func:`ttb.crossing.rail_kinematics`.
    """
    n_w, nt, _ = dofs.shape
    ok = dofs >= 0
    rows = np.where(ok, col_of[np.maximum(dofs, 0)], 0)
    t_idx = np.broadcast_to(np.arange(nt)[None, :, None], dofs.shape)
    U, Vv, A = (np.where(ok, x[rows, t_idx], 0.0) for x in (u, v, a))
    return rail_kinematics(N, Nx, Nxx, V, U, Vv, A)


def to_banded_upper(A) -> NDArray:
    """Upper banded storage (scipy ``cholesky_banded`` layout) of a symmetric sparse matrix."""
    A = sp.coo_matrix(A)
    up = A.col >= A.row
    bw = int((A.col - A.row)[up].max()) if up.any() else 0
    ab = np.zeros((bw + 1, A.shape[0]))
    ab[bw + A.row[up] - A.col[up], A.col[up]] = A.data[up]
    return ab


def _csr_rows(probes: dict | None, n: int):
    names = list(probes) if probes else []
    ptr = [0]
    idx: list[int] = []
    w: list[float] = []
    for name in names:
        dofs, weights = probes[name]
        for d, wt in zip(np.atleast_1d(dofs), np.atleast_1d(weights), strict=True):
            if d >= 0:
                if d >= n:
                    raise ValueError(f"probe {name!r}: DOF {d} outside [0, {n})")
                idx.append(int(d))
                w.append(float(wt))
        ptr.append(len(idx))
    return names, np.array(ptr, np.int64), np.array(idx, np.int64), np.array(w, float)


def kin_options(kinematics: bool, kin_components: Sequence[int], kin_dtype: Any,
                kin_icwt: bool) -> tuple[tuple[int, ...] | None, np.dtype]:
    """Validated ``kin_components`` (None if ``kin`` is not stored) and ``kin_dtype``.

    Shared by :func:`integrate` and :func:`ttb.solvers.wdomain.moving_mass.integrate_moving_mass`:
    ``kin_components`` distinct values among (0, 1, 2), ``kin_dtype`` complex64 or complex128.
    """
    try:
        comps = tuple(int(c) for c in kin_components)
    except TypeError:
        raise ValueError(f"kin_components must be a sequence of 0, 1, 2, got "
                         f"{kin_components!r}") from None
    if not comps or len(set(comps)) != len(comps) or not set(comps) <= {0, 1, 2}:
        raise ValueError(f"kin_components must be distinct values among (0, 1, 2), got "
                         f"{kin_components!r}")
    kdt = np.dtype(kin_dtype)
    if kdt not in (np.complex64, np.complex128):
        raise ValueError(f"kin_dtype must be complex64 or complex128, got {kin_dtype!r}")
    return (comps if kinematics else None), kdt


def integrate(M, C, K, dt: float, beta: float = 0.25, gamma: float = 0.5, *,
              forcing_dofs=None, forcing=None, point=None, point_forces=None, probes=None,
              kinematics: bool = False, icwt_weights=None, icwt_dofs=None, start=None,
              record_from: int = 0, V: float = 0.0, n_columns: int | None = None,
              columns_per_group: int = 8, workers: int | None = None,
              kin_components=(0, 1, 2), kin_dtype=np.complex128,
              kin_icwt: bool = False, damping_lowrank=None) -> dict:
    """Newmark along b of ``M U'' + C U' + K U = W[F]`` for S complex columns, from rest.

    The compiled engine is :mod:`ttb.solvers.wdomain._kernel` (shared with
    :func:`ttb.solvers.wdomain.moving_mass.integrate_moving_mass`): one banded Cholesky factor of
    ``S0 = M + gamma dt C + beta dt^2 K``, all columns of a thread the SIMD lanes of one
    multi-right-hand-side sweep, one thread per block of columns.

    Parameters
    ----------
    M, C, K : sparse (n, n), symmetric, ``S0`` positive definite.
    dt, beta, gamma : step and Newmark parameters.
    forcing_dofs : (m,) int; forcing : (m, S, nb) complex
        Transformed force at those DOFs (complex64 is used as is, no copy).
    point : (dofs, N, N_x, N_xx), each (n_w, nb, 4); point_forces : (n_w, S, nb) complex
        Forces ``N^T Q`` at moving points (paper's Eq. 32); ``point`` also serves
        ``kinematics``.
    probes : dict name -> (dofs, weights)
        Outputs ``out["probes"][name]`` (3, S, nb - record_from): disp, vel, acc.
    kinematics : bool
        ``out["kin"]`` (len(kin_components), n_w, S, nb - record_from), components 0 ``N U``,
        1 ``N U' + V N_x U``, 2 ``N U'' + 2 V N_x U' + V^2 N_xx U`` at the points (Eq. 10
        applied to ``z = N u``).
    icwt_weights : (S,) complex; icwt_dofs : (k,) int
        ``out["icwt"]`` (3, k, nb): ``Re sum_s w_s U_s`` (the inverse transform, streamed).
    start : (S,) int
        First step of each column. A column is integrated from rest from the earliest
        ``start`` of its group of ``columns_per_group`` consecutive columns (it is zero before
        that step); ``columns_per_group=1`` gives every column its own start.
    record_from : int
        First step recorded in ``probes`` / ``kin``.
    columns_per_group : int
        Columns sharing the earliest start of their group (see ``start``), >= 1.
    workers : int, optional
        Threads (column blocks); default ``min(os.cpu_count(), max(1, S // 2))``.
    kin_components, kin_dtype, kin_icwt
        As in :func:`ttb.solvers.wdomain.moving_mass.integrate_moving_mass`: the stored components
        of
        ``kin`` and its dtype (complex128 or complex64); ``kin_icwt=True`` adds
        ``out["kin_icwt"]`` float (3, n_w, nb - record_from), the streamed ``Re sum_s w_s`` of
        the three kinematic components per point (needs ``point`` and ``icwt_weights``).
    damping_lowrank : (rows (k,), U (k, r), D (r, r)), optional
        A constant low-rank term ``U D U^T`` on the DOFs ``rows`` that completes the damping
        ``C`` (the deck's modal damping): the integrated system is ``M U'' + (C + C_l) U' +
        K U = W[F]``. It stays out of the banded factor; every step carries it exactly by the
        Woodbury identity (``S^-1 = S0^-1 - Y H Y^T``, ``Y = S0^-1 U``, ``H = E (I + U^T Y
        E)^-1``, ``E = gamma dt D``) and, in the standard form of the step, the history term
        ``-C_l v~``.

    Returns
    -------
    dict with "probes", "kin", "kin_icwt", "icwt", "names", "bandwidth".
    """
    def _c(a):  # complex64 kept as is, anything else complex128
        a = np.asarray(a)
        single = a.dtype in (np.complex64, np.float32)
        return np.ascontiguousarray(a, dtype=np.complex64 if single else np.complex128)

    M, C, K = (sp.csr_matrix(A) for A in (M, C, K))
    n = M.shape[0]
    if not (dt > 0 and math.isfinite(dt)):
        raise ValueError(f"dt={dt!r} must be a positive number (s)")
    comps, kdt = kin_options(kinematics, kin_components, kin_dtype, kin_icwt)
    if forcing is not None:
        forcing = _c(forcing)
        f_dofs = np.asarray(forcing_dofs, dtype=np.int64)
        if forcing.ndim != 3 or forcing.shape[0] != f_dofs.size:
            raise ValueError(f"forcing must have shape (len(forcing_dofs), S, nb); got "
                             f"{forcing.shape} for {f_dofs.size} DOFs")
        if f_dofs.size and (f_dofs.min() < 0 or f_dofs.max() >= n):
            raise ValueError(f"forcing_dofs must lie in [0, {n})")
        S, nb = forcing.shape[1:]
    else:
        f_dofs = np.zeros(0, np.int64)
        S = nb = None
    if point_forces is not None:
        point_forces = _c(point_forces)
        if point is None:
            raise ValueError("point_forces need point=(dofs, N, N_x, N_xx)")
        S2, nb2 = point_forces.shape[1:]
        if S is not None and (S2, nb2) != (S, nb):
            raise ValueError(f"point_forces shape {point_forces.shape} does not match forcing "
                             f"(S, nb) = {(S, nb)}")
        S, nb = S2, nb2
    if S is None:
        if n_columns is None or point is None:
            raise ValueError("give forcing and/or point_forces (or n_columns with point)")
        S, nb = int(n_columns), point[0].shape[1]
    if point is not None:
        p_dofs = np.ascontiguousarray(point[0], dtype=np.int64)
        p_N, p_Nx, p_Nxx = (np.ascontiguousarray(a, dtype=float) for a in point[1:])
        if p_dofs.shape[1] != nb:
            raise ValueError(f"point arrays must have nb = {nb} steps; got {p_dofs.shape}")
    if point_forces is not None and point_forces.shape[0] not in (0, p_dofs.shape[0]):
        raise ValueError("point_forces must have one row per point")
    if point_forces is not None and point_forces.shape[0] == 0:
        point_forces = None
    if (kinematics or kin_icwt) and point is None:
        raise ValueError("kinematics=True / kin_icwt=True needs point=(dofs, N, N_x, N_xx)")
    start = np.zeros(S, np.int64) if start is None else np.asarray(start, np.int64)
    if start.shape != (S,) or start.min() < 0 or start.max() > nb:
        raise ValueError(f"start must have shape ({S},) with values in [0, {nb}]")
    if not (0 <= record_from <= nb):
        raise ValueError(f"record_from={record_from!r} must lie in [0, {nb}]")
    cpg = int(columns_per_group)
    if cpg < 1:
        raise ValueError(f"columns_per_group={columns_per_group!r} must be >= 1")
    g = np.arange(S) // cpg
    eff = np.minimum.reduceat(start, np.arange(0, S, cpg))[g] if cpg > 1 else start
    names, pptr, pidx, pw = _csr_rows(probes, n)
    ic_dofs = np.zeros(0, np.int64) if icwt_dofs is None else np.asarray(icwt_dofs, np.int64)
    icw = None if icwt_weights is None else np.asarray(icwt_weights, np.complex128)
    if icw is not None and icw.shape != (S,):
        raise ValueError(f"icwt_weights must have shape ({S},)")
    if kin_icwt and icw is None:
        raise ValueError("kin_icwt=True needs icwt_weights")
    if workers is not None and int(workers) < 1:
        raise ValueError(f"workers={workers!r} must be >= 1")
    fac = kern.factor(M, C, K, dt, beta, gamma, damping_lowrank)
    ct = None
    if point is not None and (point_forces is not None or kinematics or kin_icwt):
        ct = kern.prepare_contact(fac, p_dofs, p_N, p_Nx, p_Nxx, dt, beta, gamma, V, 0.0)
    res = kern.run_columns(fac, float(dt), float(beta), float(gamma), S=S, nb=nb,
                           forcing_dofs=f_dofs, forcing=forcing, contact=ct,
                           point_forces=point_forces, implicit=False, V=float(V),
                           probes=(pptr, pidx, pw), record_from=int(record_from),
                           kin_components=comps, kin_dtype=kdt, kin_icwt=bool(kin_icwt),
                           icwt_weights=icw, icwt_dofs=ic_dofs, start=np.ascontiguousarray(eff),
                           workers=workers, threshold=1e150)
    if res["bad"] is not None:
        k, s = res["bad"]
        raise InstabilityError(f"integration along b blew up in column {s} at step {k}",
                               step=int(k), column=int(s))
    out = {"names": names, "probes": {nm: res["probes"][i] for i, nm in enumerate(names)},
           "kin": res["kin"], "kin_icwt": res["kin_icwt"],
           "icwt": res["icwt"] if ic_dofs.size else None, "bandwidth": fac.bw}
    return out
