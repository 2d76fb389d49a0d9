"""The paper coupling of the wavelet-domain solution: Eqs. (30)-(33) of [1] as written.

Every column (scale) is independent (the approximation property Eq. 10): the transformed wheel
force enters the rail as ``N^T(x_j(b)) W[P_j](a, b)`` (Eq. 32), the rail under a wheel is
``N(x_j(b)) W[u_r](a, b)``, the static moving load is transformed exactly (Eq. 33) and
integrated once. Train and track-bridge are integrated block by block of columns; the
wavelet-domain rail motion under the wheels is kept for the next iterate. Driven by
:func:`ttb.solvers.wdomain.solve.solve_cwt`, whose set-up ``s`` (the bank, the lead-ins and
column blocks, the DOF maps) every function here receives.

References
----------
.. [1] Wu, Z.; Zhang, N.; Yao, J.; Poliakov, V. Wavelet Time-Frequency Analysis on Bridge
   Resonance in Train-Track-Bridge Interactive System. Appl. Sci. 2022, 12, 5929.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttb.solvers.wdomain.along_b import (
    icwt_sum,
    integrate,
    moving_points,
    project_points,
    transform,
)
from ttb.solvers.wdomain.moving_mass import integrate_moving_mass
from ttb.solvers.wdomain.padding import block_lead

__all__ = ["PaperState", "paper_iterate"]


def _wheels3(prob: Any, name: str) -> Any:
    """``m_w``, ``c_1`` or ``k_1`` to multiply (n_w, C, nb) single-precision wavelet-domain
    arrays: the scalar itself (all wheels alike), else float32 (n_w, 1, 1)."""
    v = getattr(prob, name)
    return v if np.ndim(v) == 0 else prob.per_wheel(name).astype(np.float32)[:, None, None]


def _wheel(prob: Any, name: str, j: int) -> float:
    """``m_w``, ``c_1`` or ``k_1`` of wheel ``j`` as a Python number."""
    v = getattr(prob, name)
    return v if np.ndim(v) == 0 else float(prob.per_wheel(name)[j])

#: Private switch: reuse the per-step contact data of the widest b-grid in the paper coupling
#: (measured: 3.3 s of the 9.9 s of an iteration at 100 scales, for 0.3 GB).
_CACHE_CONTACT = True


class PaperState:
    """Data of the paper coupling kept between iterates.

    ``point_all``: the moving points on the widest b-grid (the narrower blocks use its tail);
    ``static_rail``: the static moving load on the rail in time (Eq. 33); ``drive0``: the
    train's drive on the rigid rail (train DOFs, then the wheels); per block the wavelet-domain
    rail motion of the last iterate, ``wdrive = k_1 W[z_r] + c_1 W[z_r']`` and (lagged inertia)
    ``wacc = W[z_r'']``, record part; ``static``: the response to the static load
    (:func:`_paper_static`, computed in the first iterate); ``z``: the rail under the wheels.
    """

    def __init__(self, s: Any) -> None:
        prob = s.prob
        dt, V, nt, L_max, n_w = prob.dt, prob.speed, s.nt, s.L_max, prob.n_w
        k_1, c_1, W0 = prob.column("k_1"), prob.column("c_1"), prob.W
        x_b = prob.x_w[:, :1] + V * dt * (np.arange(L_max + nt)[None, :] - L_max)
        self.point_all = moving_points(prob.rail_interpolation, x_b)
        d_rec, N_rec = s.rec[:2]
        self.static_rail = project_points(d_rec, N_rec, np.broadcast_to(W0[:, None], (n_w, nt)),
                                    s.col_of, s.m_in)
        z_ir = prob.z_ir
        d0 = k_1 * (z_ir - z_ir[:, :1]) + c_1 * prob.zd_ir
        self.drive0 = np.concatenate([s.Tf @ d0, d0 + prob.column("m_w") * prob.zdd_ir])
        self.wdrive: list[NDArray | None] = [None] * len(s.blocks)
        self.wacc: list[NDArray | None] = [None] * len(s.blocks)
        self.static: dict[str, Any] | None = None
        self.z: NDArray | None = None


def _paper_block(s: Any, st: PaperState, bi: int, acc: dict[str, NDArray], sc_store: dict
                 ) -> None:
    """Train and track-bridge along b for block ``bi``; time-domain parts summed into ``acc``.

    The train's forcing is ``W[T d0] + T`` (the wavelet-domain rail motion of the last
    iterate), in single precision (the paper coupling's own error is 1e-1, not 1e-7); the wheel
    force ``W[P_susp] = c1 (W[T^T v] - W[z_w']) + k1 (W[T^T u] - W[z_w])`` with the wheelset
    inertia ``-m_w W[z_ir'']`` (and, lagged, ``-m_w W[z_r'']``) drives the track-bridge at
    the moving points (Eq. 32).
    """
    prob, static = s.prob, st.static
    k_1, c_1, m_w = (_wheels3(prob, k) for k in ("k_1", "c_1", "m_w"))
    n_w = prob.n_w
    n_tf = s.t_forced.size
    cols = s.blocks[bi]
    L_b, start = block_lead(s.lead, cols)
    w_b = s.bank.weights[cols]
    base = transform(st.drive0, s.bank, L_b, L_b, columns=cols,
                     dtype=np.complex64)  # (n_tf + n_w, C, nb)
    forcing = base[:n_tf]
    C_b, nb_b = forcing.shape[1:]
    wd = static["wdrive"][bi] if st.wdrive[bi] is None else static["wdrive"][bi] + st.wdrive[bi]
    forcing[:, :, L_b:] += (s.Tf @ wd.reshape(n_w, -1)).reshape(n_tf, C_b, nb_b - L_b)
    res = integrate(*s.train, prob.dt, prob.beta, prob.gamma, forcing_dofs=s.t_forced,
                    forcing=forcing, probes=s.train_probes, start=start, record_from=L_b,
                    icwt_weights=w_b, icwt_dofs=np.arange(prob.n_t))
    del forcing
    acc["train"] += res["icwt"][:, :, L_b:]
    if "car1" in s.keep:  # a copy, not a view of all probes
        s.store(sc_store, "car1", bi, res["probes"]["car1"][2].copy())
    Q = np.zeros((n_w, C_b, nb_b), np.complex64)
    for j in range(n_w):
        pj = res["probes"][f"wheel{j}"]
        Q[j, :, L_b:] = _wheel(prob, "c_1", j) * pj[1] + _wheel(prob, "k_1", j) * pj[0]
    del res, pj
    Q[:, :, L_b:] -= wd + base[n_tf:, :, L_b:]
    del wd, base
    if not s.implicit and st.wacc[bi] is not None:
        Q[:, :, L_b:] -= m_w * st.wacc[bi]
    acc["Fd"] += icwt_sum(w_b, Q[:, :, L_b:])
    point = tuple(np.ascontiguousarray(a_[:, s.L_max - L_b:]) for a_ in st.point_all)
    res = _track_paper(s, point, Q, start, L_b, w_b, contact=static["contact"])
    del Q, point
    acc["track"] += res["icwt"][:, :, L_b:]
    kin = res["kin"]
    acc["zkin"] += res["kin_icwt"]
    st.wdrive[bi] = k_1 * kin[0] + c_1 * kin[1]
    if not s.implicit:
        st.wacc[bi] = kin[2] + static["kin2"][bi]
    del kin
    for k in s.keep:
        if k in res["probes"]:
            s.store(sc_store, k, bi, res["probes"][k][::2] + static["probes"][k][bi])
    del res


def paper_iterate(s: Any, st: PaperState, sc_store: dict) -> tuple[NDArray, NDArray, NDArray]:
    """One iterate of the paper coupling; returns (wheel-rail forces, train, track ICWT)."""
    prob = s.prob
    nt, n_w = s.nt, prob.n_w
    acc = {"train": np.zeros((3, prob.n_t, nt)), "track": np.zeros((3, s.ic_track.size, nt)),
           "zkin": np.zeros((3, n_w, nt)), "Fd": np.zeros((n_w, nt))}
    if st.static is None:
        st.static = _paper_static(s, st.point_all, st.static_rail)
    for bi in range(len(s.blocks)):
        _paper_block(s, st, bi, acc, sc_store)
    acc["track"] += st.static["icwt"]
    acc["zkin"] += st.static["zkin"]
    st.z = acc["zkin"]
    # wheel-rail force history: W + ICWT of its transform (Eq. 3)
    F = prob.W[:, None] + acc["Fd"]
    if s.implicit:
        F = F - prob.column("m_w") * st.z[2]
    return F, acc["train"], acc["track"]


def _track_paper(s: Any, point, Q, start, L_b, w_b, forcing=None, forcing_dofs=None,
                 contact=None):
    """Track-bridge along b for one block of the paper coupling (moving points at x_j(b)).

    Keeps the wavelet-domain rail under the wheels that the next iterate needs (displacement
    and velocity, and the acceleration for the lagged inertia) in single precision, and its
    inverse transform streamed (``kin_icwt``).
    """
    prob = s.prob
    kw: dict[str, Any] = {"kin_components": (0, 1) if s.implicit else (0, 1, 2),
                          "kin_dtype": np.complex64, "kin_icwt": True}
    if forcing is not None:
        kw.update(forcing=forcing, forcing_dofs=forcing_dofs)
    if Q is not None:
        kw["point_forces"] = Q
    common = dict(point=point, probes=s.track_probes, kinematics=True, start=start,
                  record_from=L_b, icwt_weights=w_b, icwt_dofs=s.ic_track, V=prob.speed,
                  n_columns=start.size, damping_lowrank=s.lowrank)
    if s.implicit:
        if contact is not None:
            kw["contact"] = contact.tail(point[0].shape[1])
        m_w = prob.m_w if np.ndim(prob.m_w) == 0 else prob.per_wheel("m_w")
        return integrate_moving_mass(prob.M, prob.C, prob.K, prob.dt, prob.beta, prob.gamma,
                                     m_w=m_w, **common, **kw)
    return integrate(prob.M, prob.C, prob.K, prob.dt, prob.beta, prob.gamma, **common, **kw)


def _paper_static(s: Any, point_all, static_rail) -> dict[str, Any]:
    """Response of the paper coupling's track-bridge to the static moving load (Eq. 33).

    Transformed exactly and integrated once (the along-b system is linear and the static load
    does not change between iterates); every later iterate adds these parts. The blocks are
    taken widest first, so that the per-step contact data of the widest b-grid serve the
    others (``contact``).
    """
    prob, blocks, lead = s.prob, s.blocks, s.lead
    k_1, c_1 = _wheels3(prob, "k_1"), _wheels3(prob, "c_1")
    nbk = len(blocks)
    st: dict[str, Any] = {"wdrive": [None] * nbk, "kin2": [None] * nbk,
                          "icwt": np.zeros((3, s.ic_track.size, s.nt)),
                          "zkin": np.zeros((3, prob.n_w, s.nt)), "contact": None,
                          "probes": {k: [None] * nbk for k in s.track_probes if k in s.keep}}
    order = sorted(range(nbk), key=lambda b: -int(lead[blocks[b]].max()))
    for bi in order:
        cols = blocks[bi]
        L_b, start = block_lead(lead, cols)
        w_b = s.bank.weights[cols]
        Wf = transform(static_rail, s.bank, L_b, L_b, columns=cols)
        point = tuple(np.ascontiguousarray(a_[:, s.L_max - L_b:]) for a_ in point_all)
        res = _track_paper(s, point, None, start, L_b, w_b, forcing=Wf,
                           forcing_dofs=s.rail_dofs, contact=st["contact"])
        del Wf, point
        if st["contact"] is None:
            st["contact"] = res.get("contact") if _CACHE_CONTACT else None
        kin = res["kin"]
        st["icwt"] += res["icwt"][:, :, L_b:]
        st["zkin"] += res["kin_icwt"]
        st["wdrive"][bi] = k_1 * kin[0] + c_1 * kin[1]
        st["kin2"][bi] = None if s.implicit else kin[2]
        for k in st["probes"]:
            st["probes"][k][bi] = res["probes"][k][::2].copy()
        del res, kin
    return st
