"""Newmark along the translation ``b`` with the wheelset mass as a moving added mass (LTV).

The wavelet-domain track-bridge equation (Eq. 30 of [1], wheel-rail force of Eq. 32) for the
coefficients ``U_a(b) = W[u](a, b)`` of every scale ``a``, integrated along ``b`` by Newmark
(``beta``, ``gamma``) for all scales at once (scales are columns), with the wheelset mass kept
implicit on the track side as a moving added mass at ``x_w(b)``. For a wheel on the rail with
Hermite interpolation ``N(x_w)`` (Eq. 23) the rail acceleration under it carries the convective
terms of a moving point, ``z'' = N U'' + 2 V N_x U' + V^2 N_xx U`` (:mod:`ttb.crossing`,
"Convective kinematics"), so the system matrices at step ``b`` are

    M + m_w N^T N,    C + 2 V m_w N^T N_x,    K + V^2 m_w N^T N_xx

(sum over the wheels on the rail) and the load ``f + N^T Q`` with ``Q`` the wheel forces but
for the implicit ``-m_w z''`` -- the same arithmetic as
``Stepper(prob, "added_mass")`` of :mod:`ttb.solvers.monolithic`.

Algorithm
---------
Acceleration form of Newmark on the constant base ``S0 = M + gamma dt C + beta dt^2 K``
(one banded Cholesky factor for all columns and all steps). The moving mass adds
``sum_j N_j^T R_j`` to ``S0`` with ``R_j = m_w (N + 2 gamma dt V N_x + beta dt^2 V^2 N_xx)``,
a rank-``m`` term (``m`` wheels on the rail), solved by the Woodbury identity:

    y0 = S0^-1 r,   (I + R S0^-1 N^T) lambda = b - R y0,   a = y0 + S0^-1 N^T lambda,

``lambda_j = Q_j - m_w z_j''`` being the contact forces. A constant low-rank damping term ``U D
U^T`` (``damping_lowrank``) is carried the same way (``S0^-1`` above then stands for ``(S0 +
gamma dt U D U^T)^-1``, a second Woodbury step with the precomputed ``Y = S0^-1 U``). The
capacitance matrix depends on the step only, never on the column: it is formed and inverted once
per step, before the time loop, and applied to all columns
(:func:`ttb.solvers.wdomain._kernel.prepare_contact`, parallel over the steps; returned as
``out["contact"]`` so that a later call with the same ``point`` can skip it, and
``out["contact"].tail(nb)`` serves a b-grid that is a suffix of this one, e.g. a block with a
shorter lead-in). The correction ``S0^-1 N^T lambda`` is a second banded solve whose forward
sweep starts at the first contact DOF.

A column is identically zero before its start step ``start[s]``: its state before that step
is zero (``u = v = a = 0``) and ``start[s]`` is its first Newmark step, so the record equals a
run from rest on the data from ``start[s]`` on; no work is done on it before. With
``start = 0`` (default) the state before the first grid point is zero and the first grid point
is already a Newmark step (the b-grid starts in a lead-in where the forcing is negligible).

The time loop is the compiled engine :mod:`ttb.solvers.wdomain._kernel` shared with
:func:`ttb.solvers.wdomain.along_b.integrate` (numba, explicit SIMD vectors, no GIL): the columns
are
split into blocks balanced by their number of active steps, one thread per block, all of a
block's columns the lanes of one multi-right-hand-side sweep (layout, sweeps and tiling are
described there). ``m_w = 0`` is the LTI system driven by ``N^T Q`` (with average
acceleration the engine then takes its cheaper, algebraically equivalent incremental form).

References
----------
.. [1] Wu, Z.; Zhang, N.; Yao, J.; Poliakov, V. Wavelet Time-Frequency Analysis on Bridge
   Resonance in Train-Track-Bridge Interactive System. Appl. Sci. 2022, 12, 5929.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray

from ttb.errors import InstabilityError
from ttb.solvers.wdomain import _kernel as kern
from ttb.solvers.wdomain.along_b import kin_options

__all__ = ["integrate_moving_mass"]


def _int_array(x: Any, name: str, ndim: int) -> NDArray[np.int64]:
    a = np.asarray(x)
    if a.ndim != ndim or (a.size and not np.issubdtype(a.dtype, np.integer)):
        raise ValueError(f"{name} must be an integer array with {ndim} dimension(s), "
                         f"got dtype {a.dtype} and shape {a.shape}")
    return np.ascontiguousarray(a, dtype=np.int64)


def _complex3(x: Any, name: str, shape: tuple[int, int | None, int | None]) -> NDArray:
    """C-contiguous complex128 or (kept as is, no copy) complex64 array of that shape.

    Finiteness is checked by the kernel as it reads the values (no extra pass).
    """
    a = np.asarray(x)
    if a.ndim != 3 or a.shape[0] != shape[0] or any(
            s is not None and a.shape[i] != s for i, s in enumerate(shape)):
        want = ", ".join("?" if s is None else str(s) for s in shape)
        raise ValueError(f"{name} must have shape ({want}) [inputs, columns S, steps nb], "
                         f"got {a.shape}")
    if not (np.issubdtype(a.dtype, np.complexfloating) or np.issubdtype(a.dtype, np.floating)
            or np.issubdtype(a.dtype, np.integer)):
        raise ValueError(f"{name} must be numeric, got dtype {a.dtype}")
    single = a.dtype in (np.complex64, np.float32, np.float16)
    return np.ascontiguousarray(a, dtype=np.complex64 if single else np.complex128)


def _csr(A: Any, name: str, n: int | None) -> sp.csr_matrix:
    if A is None:
        if n is None:
            raise ValueError(f"{name} must be a square matrix, got None")
        return sp.csr_matrix((n, n))
    A = sp.csr_matrix(A, dtype=float)
    if A.shape[0] != A.shape[1] or (n is not None and A.shape[0] != n):
        raise ValueError(f"{name} must have shape ({n if n is not None else 'n'}, "
                         f"{n if n is not None else 'n'}), got {A.shape}")
    if not np.all(np.isfinite(A.data)):
        raise ValueError(f"{name} must be finite")
    return A


def _added_mass(m_w: Any) -> tuple[float | NDArray, float]:
    """``m_w`` validated: a finite number >= 0 or an (n_w,) array of them; and its maximum."""
    if np.ndim(m_w) == 0:
        if not isinstance(m_w, (int, float, np.integer, np.floating)) or not math.isfinite(m_w):
            raise ValueError(f"m_w must be a finite real number, got {m_w!r}")
        if m_w < 0:
            raise ValueError(f"m_w must be >= 0, got {m_w!r}")
        return float(m_w), float(m_w)
    a = np.asarray(m_w)
    if a.ndim != 1 or not np.issubdtype(a.dtype, np.number) or np.iscomplexobj(a):
        raise ValueError(f"m_w must be a number or a 1-D array of per-wheel masses, got "
                         f"{m_w!r}")
    a = a.astype(float)
    if not np.all(np.isfinite(a)) or (a.size and a.min() < 0):
        raise ValueError(f"m_w must be finite and >= 0 (kg), got {m_w!r}")
    return a, float(a.max()) if a.size else 0.0


def integrate_moving_mass(
    M: Any,
    C: Any,
    K: Any,
    dt: float,
    beta: float = 0.25,
    gamma: float = 0.5,
    *,
    forcing_dofs: ArrayLike | None = None,
    forcing: ArrayLike | None = None,
    point: tuple[ArrayLike, ArrayLike, ArrayLike, ArrayLike] | None = None,
    point_forces: ArrayLike | None = None,
    probes: Mapping[str, tuple[ArrayLike, ArrayLike]] | None = None,
    kinematics: bool = False,
    icwt_weights: ArrayLike | None = None,
    icwt_dofs: ArrayLike | None = None,
    start: ArrayLike | None = None,
    m_w: float | ArrayLike = 0.0,
    V: float = 0.0,
    record_from: int = 0,
    n_columns: int | None = None,
    workers: int | None = None,
    kin_components: Sequence[int] = (0, 1, 2),
    kin_dtype: Any = np.complex128,
    kin_icwt: bool = False,
    contact: Any = None,
    damping_lowrank: tuple[ArrayLike, ArrayLike, ArrayLike] | None = None,
) -> dict[str, Any]:
    """Newmark along ``b`` of ``S`` wavelet-domain columns with a moving added mass.

    Integrates, for every column ``s`` (a scale), from rest,

        (M + m_w N^T N) U'' + (C + 2 V m_w N^T N_x) U' + (K + V^2 m_w N^T N_xx) U
            = E_f F_s(b) + N^T Q_s(b)

    on the uniform b-grid of step ``dt`` (Eq. 30 of [1] with the wheel-rail force of Eq. 32
    applied as ``N^T Q``, the wheelset inertia implicit; see the module docstring).

    Parameters
    ----------
    M, C, K : sparse or dense (n, n)
        Track-bridge mass, damping (``None``: zero) and stiffness; ``S0 = M + gamma dt C +
        beta dt^2 K`` must be symmetric positive definite and banded.
    dt : float
        Step of the b-grid (s), > 0.
    beta, gamma : float
        Newmark parameters (``beta >= 0``, ``gamma >= 0``).
    forcing_dofs : int (m_in,), optional
        DOFs of the dense forcing.
    forcing : complex (m_in, S, nb), optional
        Wavelet-domain force at ``forcing_dofs``; complex64 is used as is (no copy).
    point : tuple (dofs, N, N_x, N_xx), each (n_w, nb, 4), optional
        Rail interpolation at the wheel positions ``x_w(b)`` (dof -1: none; a wheel without
        any DOF is off the rail). Needed by ``point_forces``, ``m_w > 0`` and ``kinematics``.
    point_forces : complex (n_w, S, nb), optional
        Wheel forces ``Q`` applied as ``N^T Q`` (Eq. 32), i.e. everything but the implicit
        ``-m_w z''`` (in the time-domain analogue: ``W - m_w z_ir'' +`` suspension force);
        complex64 is used as is.
    probes : dict name -> (dofs (k,), weights (k,)), optional
        Signals ``weights @ U[dofs]``; ``out["probes"][name]`` complex (3, S, nb - record_from):
        disp, vel, acc.
    kinematics : bool
        Also return ``out["kin"]`` (len(kin_components), n_w, S, nb - record_from): the rail
        under each wheel, component 0 ``N U``, 1 ``N U' + V N_x U``, 2 ``N U'' + 2 V N_x U' +
        V^2 N_xx U`` (zero off the rail).
    icwt_weights : complex (S,), optional, with icwt_dofs : int (k,)
        Streamed real sums ``Re(sum_s w_s U[d, s])`` for u, v, a at the DOFs ``d``:
        ``out["icwt"]`` float (3, k, nb), without storing ``U``.
    start : int (S,), optional
        First step of each column (``0 <= start <= nb``); the column is zero before.
    m_w : float or (n_w,) array
        Moving added mass (kg), >= 0, one for all wheels or one per wheel (a train of
        different vehicles); 0 gives the LTI system driven by ``N^T Q``.
    V : float
        Speed of the wheels along the rail (m/s), for the convective terms.
    record_from : int
        First step stored in ``probes`` and ``kin`` (``0 <= record_from <= nb``); the ICWT
        sums cover all steps.
    n_columns : int, optional
        Number of columns ``S`` when neither ``forcing`` nor ``point_forces`` is given (the
        response is then zero; for interface symmetry with
        :func:`ttb.solvers.wdomain.along_b.integrate`).
    workers : int, optional
        Threads (column blocks); default ``min(os.cpu_count(), max(1, S // 2))`` (one column
        costs a thread about as much as two; on a loaded machine fewer threads may be faster).
    kin_components : sequence of distinct ints in (0, 1, 2)
        The components of ``out["kin"]``, in this order (default all three).
    kin_dtype : complex128 (default) or complex64
        dtype of ``out["kin"]``.
    kin_icwt : bool
        Also return ``out["kin_icwt"]`` float (3, n_w, nb - record_from): the streamed
        ``Re sum_s w_s`` (``icwt_weights``) of the three kinematic components of every wheel,
        whether or not ``kin`` is stored. Needs ``point`` and ``icwt_weights``.
    contact : optional
        ``out["contact"]`` of an earlier call with the same ``M, C, K, dt, beta, gamma``,
        ``point``, ``m_w`` and ``V``, or its ``.tail(nb)`` (the same b-grid without its first
        steps): the per-step contact data (active wheels, Woodbury rows, capacitance inverses)
        are then not recomputed. Only the scalars and sizes are checked, not ``point`` itself.
    damping_lowrank : (rows (k,), U (k, r), D (r, r)), optional
        A constant low-rank term ``U D U^T`` on the DOFs ``rows`` added to ``C`` (the deck's
        modal damping), carried exactly as in :func:`ttb.solvers.wdomain.along_b.integrate`;
        the capacitance matrices of the moving mass are then those of the full ``S``.

    Returns
    -------
    dict with ``"probes"`` (dict of complex (3, S, nb - record_from)), ``"kin"`` (or None),
    ``"kin_icwt"`` (or None), ``"icwt"`` (float (3, k, nb) or None), ``"names"`` (probe
    names), ``"icwt_dofs"``, ``"start"`` (S,), ``"S"``, ``"nb"``, ``"bandwidth"`` (half-bandwidth
    of ``S0``), ``"contact"`` (the contact data, None without ``point``).

    Raises
    ------
    ValueError
        Bad shapes or values (before any computation); a non-finite value of ``forcing`` or
        ``point_forces`` (from a column's start on) is detected as the kernel reads it.
    InstabilityError
        The state became non-finite or exploded (``|U| > 1e20``); ``diagnostics["step"]`` is
        the first such step.
    """
    # ------------------------------------------------------------ validation
    for name, val in (("dt", dt), ("beta", beta), ("gamma", gamma), ("V", V)):
        if not isinstance(val, (int, float, np.integer, np.floating)) or not math.isfinite(val):
            raise ValueError(f"{name} must be a finite real number, got {val!r}")
    dt, beta, gamma, V = float(dt), float(beta), float(gamma), float(V)
    m_w, mw_max = _added_mass(m_w)
    if dt <= 0:
        raise ValueError(f"dt must be > 0, got {dt!r}")
    if beta < 0 or gamma < 0:
        raise ValueError(f"beta and gamma must be >= 0, got beta={beta!r}, gamma={gamma!r}")
    Kc = _csr(K, "K", None)
    n = Kc.shape[0]
    Mc = _csr(M, "M", n)
    Cc = _csr(C, "C", n)
    if (forcing is None) != (forcing_dofs is None):
        raise ValueError("forcing and forcing_dofs must be given together")
    if (point_forces is not None or mw_max > 0 or kinematics or kin_icwt) and point is None:
        raise ValueError("point (dofs, N, N_x, N_xx) is required with point_forces, m_w > 0, "
                         "kinematics=True or kin_icwt=True")
    if (icwt_weights is None) != (icwt_dofs is None):
        raise ValueError("icwt_weights and icwt_dofs must be given together")
    if kin_icwt and icwt_weights is None:
        raise ValueError("kin_icwt=True needs icwt_weights (and icwt_dofs, possibly empty)")
    comps, kdt = kin_options(kinematics, kin_components, kin_dtype, kin_icwt)
    if forcing is None and point_forces is None and (n_columns is None or point is None):
        raise ValueError("give forcing (with forcing_dofs) and/or point_forces (they set the "
                         "number of columns S and of steps nb), or n_columns with point")
    S = nb = None
    F = Q = None
    if forcing is not None:
        fd = _int_array(forcing_dofs, "forcing_dofs", 1)
        if fd.size and (fd.min() < 0 or fd.max() >= n):
            raise ValueError(f"forcing_dofs must lie in [0, {n}), got range "
                             f"[{fd.min()}, {fd.max()}]")
        F = _complex3(forcing, "forcing", (fd.size, None, None))
        S, nb = F.shape[1], F.shape[2]
    else:
        fd = np.zeros(0, dtype=np.int64)
    if point is not None:
        if not isinstance(point, (tuple, list)) or len(point) != 4:
            raise ValueError("point must be a tuple (dofs, N, N_x, N_xx)")
        pdof = _int_array(point[0], "point[0] (dofs)", 3)
        if pdof.shape[2] != 4 or (nb is not None and pdof.shape[1] != nb):
            want = "nb" if nb is None else str(nb)
            raise ValueError(f"point arrays must have shape (n_w, {want}, 4), got {pdof.shape}")
        if pdof.size and (pdof.min() < -1 or pdof.max() >= n):
            raise ValueError(f"point dofs must lie in [-1, {n}), got range "
                             f"[{pdof.min()}, {pdof.max()}]")
        pw_ = []
        for i, nm in ((1, "N"), (2, "N_x"), (3, "N_xx")):
            a = np.ascontiguousarray(point[i], dtype=float)
            if a.shape != pdof.shape:
                raise ValueError(f"point[{i}] ({nm}) must have shape {pdof.shape}, got {a.shape}")
            if not np.all(np.isfinite(a)):
                raise ValueError(f"point[{i}] ({nm}) must be finite")
            pw_.append(a)
        n_w = pdof.shape[0]
        nb = pdof.shape[1] if nb is None else nb
    else:
        n_w = 0
    if np.ndim(m_w) and np.shape(m_w) != (n_w,):
        raise ValueError(f"m_w must be a number or one per wheel, shape ({n_w},), got shape "
                         f"{np.shape(m_w)}")
    if point_forces is not None:
        Q = _complex3(point_forces, "point_forces", (n_w, S, nb))
        S = Q.shape[1] if S is None else S
    if S is None:
        if not isinstance(n_columns, (int, np.integer)) or n_columns < 1:
            raise ValueError(f"n_columns must be a positive integer, got {n_columns!r}")
        S = int(n_columns)
    if not isinstance(record_from, (int, np.integer)) or not 0 <= record_from <= nb:
        raise ValueError(f"record_from must be an integer in [0, {nb}], got {record_from!r}")
    record_from = int(record_from)
    if S == 0 or nb == 0:
        raise ValueError(f"need at least one column and one step, got S={S}, nb={nb}")
    if start is None:
        st = np.zeros(S, dtype=np.int64)
    else:
        st = _int_array(start, "start", 1)
        if st.shape != (S,) or st.min() < 0 or st.max() > nb:
            raise ValueError(f"start must have shape ({S},) with values in [0, {nb}], got "
                             f"shape {st.shape}" + (f", range [{st.min()}, {st.max()}]"
                                                     if st.size else ""))
    probes = {} if probes is None else dict(probes)
    pnames = list(probes)
    pptr, pidx, pwts = [0], [], []
    for nm in pnames:
        try:
            d, w = probes[nm]
        except (TypeError, ValueError):
            raise ValueError(f"probes[{nm!r}] must be a pair (dofs, weights)") from None
        d = _int_array(d, f"probes[{nm!r}] dofs", 1)
        w = np.asarray(w, dtype=float)
        if w.shape != d.shape or not np.all(np.isfinite(w)):
            raise ValueError(f"probes[{nm!r}] weights must be finite with shape {d.shape}, "
                             f"got {w.shape}")
        if d.size and (d.min() < 0 or d.max() >= n):
            raise ValueError(f"probes[{nm!r}] dofs must lie in [0, {n}), got range "
                             f"[{d.min()}, {d.max()}]")
        pidx += d.tolist()
        pwts += w.tolist()
        pptr.append(len(pidx))
    csr = (np.array(pptr, np.int64), np.array(pidx, np.int64), np.array(pwts, float))
    if icwt_dofs is not None:
        idofs = _int_array(icwt_dofs, "icwt_dofs", 1)
        if idofs.size and (idofs.min() < 0 or idofs.max() >= n):
            raise ValueError(f"icwt_dofs must lie in [0, {n}), got range "
                             f"[{idofs.min()}, {idofs.max()}]")
        iwc = np.asarray(icwt_weights)
        if iwc.shape != (S,) or not np.all(np.isfinite(iwc)):
            raise ValueError(f"icwt_weights must be finite with shape ({S},), got {iwc.shape}")
    else:
        idofs = np.zeros(0, dtype=np.int64)
        iwc = None
    if workers is not None and int(workers) < 1:
        raise ValueError(f"workers must be >= 1, got {workers!r}")

    # ------------------------------------------------------------ constant base
    S0 = sp.csr_matrix(Mc + (gamma * dt) * Cc + (beta * dt**2) * Kc)
    if abs(S0 - S0.T).max() > 1e-12 * max(abs(S0).max(), 1e-300):
        raise ValueError("M + gamma dt C + beta dt^2 K must be symmetric")
    try:
        fac = kern.factor(Mc, Cc, Kc, dt, beta, gamma, damping_lowrank)
    except np.linalg.LinAlgError:
        raise ValueError("M + gamma dt C + beta dt^2 K must be positive definite") from None

    # ------------------------------------------------------------ contact data
    ct = None
    if point is not None and (Q is not None or mw_max > 0 or kinematics or kin_icwt):
        key = kern.contact_key(fac, dt, beta, gamma, V, m_w, n_w, nb)
        if contact is not None:
            if not isinstance(contact, kern.Contact) or contact.key != key:
                raise ValueError("contact does not match this call (it must be out['contact'] "
                                 "of a call with the same matrices, dt, beta, gamma, m_w, V "
                                 "and point, or its .tail(nb))")
            ct = contact
        else:
            ct = kern.prepare_contact(fac, pdof, pw_[0], pw_[1], pw_[2], dt, beta, gamma, V, m_w)

    # ------------------------------------------------------------ integration
    res = kern.run_columns(fac, dt, beta, gamma, S=S, nb=nb, forcing_dofs=fd, forcing=F,
                           contact=ct, point_forces=Q, implicit=mw_max > 0, V=V, probes=csr,
                           record_from=record_from, kin_components=comps, kin_dtype=kdt,
                           kin_icwt=bool(kin_icwt), icwt_weights=iwc, icwt_dofs=idofs,
                           start=st, workers=workers, threshold=1e20)
    if res["bad"] is not None:
        k = res["bad"][0]
        raise InstabilityError(
            f"integration along b blew up at step {k} of {nb} (non-finite or |U| > 1e20; "
            f"beta={beta}, gamma={gamma}, dt={dt}, m_w={m_w}, V={V})",
            step=int(k), column=int(res["bad"][1]), beta=beta, gamma=gamma, dt=dt, m_w=m_w,
            V=V)
    return {"probes": {nm: res["probes"][i] for i, nm in enumerate(pnames)},
            "kin": res["kin"], "kin_icwt": res["kin_icwt"], "icwt": res["icwt"],
            "icwt_dofs": idofs, "names": pnames, "start": st, "S": int(S), "nb": int(nb),
            "bandwidth": int(fac.bw), "contact": ct}
