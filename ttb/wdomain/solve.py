"""The train-track-bridge system solved in the wavelet domain (Section 2.4, Eqs. 16, 30-33, 35).

Both subsystems are integrated along the translation b for all scales at once
(:func:`ttb.wdomain.along_b.integrate`); they exchange the wheel-rail forces and the rail
motion under the wheels in the intersystem iteration of Fig. 4, starting from a rigid track.

``coupling="paper"`` -- Eqs. (30)-(33) as written
    The moving-contact operations are applied in the wavelet domain with the approximation
    property Eq. (10): the transformed wheel force enters the rail as ``N^T(x_j(b)) W[P_j](a, b)``
    (Eq. 32), the rail under a wheel is ``N(x_j(b)) W[u_r](a, b)``; the static moving load is
    transformed exactly (Eq. 33); the irregularity under each wheel is the transform of its own
    history (equal to the translation of the first wheel's, Eq. 35). No residual column: the
    time histories are the discrete ICWT (Eq. 3) of the scales.
``coupling="exact"``
    Every step is exact: each LTI subsystem is integrated along b, and the time-varying
    contact projection -- which Eq. (10) does not represent -- is applied in the time domain,
    where it is exact: the train's response is recovered by the (streamed) ICWT, the contact
    forces ``sum_j N_j^T(t) P_j(t)`` are formed in time and transformed, the rail motion under
    each wheel is read from the ICWT of the rail with its convective terms. With the residual
    column of the bank the ICWT is the identity, so the fixed point is the monolithic answer
    (up to the lead-in tolerance).

``inertia``
    ``"lagged"``: the wheelset inertia ``-m_w z_w''`` of the previous iterate is part of the
    exchanged force (Eq. 18 as written): the partitioned added-mass scheme that diverges.
    ``"implicit"``: the wheelset mass rides with the rail as a moving added mass inside the
    along-b integration (:mod:`ttb.wdomain.moving_mass`); only the suspension force is
    exchanged. With ``coupling="paper"`` the moving mass is applied at ``x_j(b)`` (Eq. 10, as
    everything else); with ``coupling="exact"`` the difference between that and the exact
    time-domain inertia is carried to the next iterate (defect correction), so the fixed point
    is still exact. That plain defect correction has one unstable mode (growth about 6.5 per
    iteration, measured at 350 km/h); Anderson mixing of depth 8 (``anderson``, default for
    this combination) removes it: 4 iterations to 1e-4, bridge mid-span acceleration within
    1.4 % of the monolithic answer (as-published model, 2-100 Hz, 6 voices).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from ttb.errors import ConvergenceError
from ttb.wavelets import CWT, Wavelet
from ttb.wdomain.along_b import Bank, integrate, make_bank, transform
from ttb.wdomain.padding import envelope_half_width, lead_in_steps

__all__ = ["CwtOptions", "solve_cwt", "PAPER_ENERGY_TOL"]

PAPER_ENERGY_TOL = 0.10
COUPLINGS = ("paper", "exact")
INERTIAS = ("implicit", "lagged")


@dataclass(frozen=True)
class CwtOptions:
    """Settings of the wavelet-domain solution (all recorded in ``Result.info``)."""

    coupling: str = "exact"
    inertia: str = "implicit"
    wavelet: Wavelet | None = None
    freq_range: tuple[float, float] = (1.0, 100.0)
    n_scales: int | None = None
    voices_per_octave: int | None = 10
    residual: bool | None = None  # default: True for "exact", False for "paper"
    lead_tol: float = 1e-3
    criterion: str = "strict"
    tol: float = 1e-4
    max_iter: int = 40
    block_bytes: float = 256e6
    anderson: int | None = None  # default: 8 for exact coupling with implicit inertia
    divergence_factor: float = 1e3

    def validate(self) -> CwtOptions:
        if self.coupling not in COUPLINGS:
            raise ValueError(f"coupling={self.coupling!r} must be one of {COUPLINGS}")
        if self.inertia not in INERTIAS:
            raise ValueError(f"inertia={self.inertia!r} must be one of {INERTIAS}")
        if self.criterion not in ("strict", "paper_energy"):
            raise ValueError(f"criterion={self.criterion!r} must be 'strict' or 'paper_energy'")
        if not (0 < self.tol < 1):
            raise ValueError(f"tol={self.tol!r} must lie in (0, 1)")
        if not (isinstance(self.max_iter, int) and 1 <= self.max_iter <= 1000):
            raise ValueError(f"max_iter={self.max_iter!r} must be an integer in [1, 1000]")
        if self.anderson is not None and not (isinstance(self.anderson, int)
                                                and 0 <= self.anderson <= 50):
            raise ValueError(f"anderson={self.anderson!r} must be None or an integer in [0, 50]")
        if not (self.block_bytes >= 1e6):
            raise ValueError(f"block_bytes={self.block_bytes!r} must be >= 1e6")
        return self


# ------------------------------------------------------------------------------------------
def _columns_blocks(lead: NDArray, nt: int, m_in: int, budget: float) -> list[NDArray]:
    """Consecutive column blocks whose forcing array (m_in, C_b, L_b + nt) fits the budget."""
    blocks: list[NDArray] = []
    cur: list[int] = []
    for c in range(lead.size):
        trial = cur + [c]
        L_b = int(lead[trial].max())
        if cur and m_in * len(trial) * (L_b + nt) * 16 > budget:
            blocks.append(np.array(cur))
            cur = [c]
        else:
            cur = trial
    if cur:
        blocks.append(np.array(cur))
    return blocks


def _interp_on(model_interp, x: NDArray):
    it = model_interp(x)
    valid = it.on_rail[..., None] & (it.dofs >= 0)
    dofs = np.where(valid, it.dofs, -1).astype(np.int64)
    N = np.where(valid, it.N, 0.0)
    Nx = np.where(valid, it.N_x, 0.0)
    Nxx = np.where(valid, it.N_xx, 0.0)
    return dofs, N, Nx, Nxx


def _project(dofs, N, P, rows_of: NDArray, n_rows: int) -> NDArray:
    """Time-domain ``sum_j N_j^T(t) P_j(t)`` on the rows ``rows_of[dof]`` -> (n_rows, nt)."""
    n_w, nt, _ = dofs.shape
    F = np.zeros((n_rows, nt))
    ok = dofs >= 0
    t_idx = np.broadcast_to(np.arange(nt)[None, :, None], dofs.shape)
    np.add.at(F, (rows_of[dofs[ok]], t_idx[ok]), (N * P[:, :, None])[ok])
    return F


def _gather(dofs, N, Nx, Nxx, u, v, a, col_of, V):
    """Rail under each wheel from time-domain rail DOFs ``u, v, a`` (n_rows, nt)."""
    n_w, nt, _ = dofs.shape
    ok = dofs >= 0
    rows = np.where(ok, col_of[np.maximum(dofs, 0)], 0)
    t_idx = np.broadcast_to(np.arange(nt)[None, :, None], dofs.shape)
    U, Vv, A = (np.where(ok, x[rows, t_idx], 0.0) for x in (u, v, a))
    z = (N * U).sum(-1)
    zd = (N * Vv + V * Nx * U).sum(-1)
    zdd = (N * A + 2 * V * Nx * Vv + V * V * Nxx * U).sum(-1)
    return z, zd, zdd


class _Anderson:
    """Anderson (type II) mixing of a fixed-point iteration ``x <- G(x)`` over a list of arrays.

    Keeps the last ``depth`` differences of ``G(x)`` and of ``f = G(x) - x``; the next iterate
    is ``G(x_k) - sum_i gamma_i dG_i`` with ``gamma`` minimising ``|f_k - sum_i gamma_i dF_i|``
    (for a linear map: GMRES-like, so a few unstable modes of the plain iteration are removed).
    """

    def __init__(self, depth: int) -> None:
        self.depth = depth
        self.g_prev: list[NDArray] | None = None
        self.f_prev: list[NDArray] | None = None
        self.dG: list[list[NDArray]] = []
        self.dF: list[list[NDArray]] = []

    @staticmethod
    def _dot(a: list[NDArray], b: list[NDArray]) -> float:
        return float(sum(np.vdot(x, y).real for x, y in zip(a, b, strict=True)))

    def step(self, x: list[NDArray], g: list[NDArray]) -> list[NDArray]:
        f = [gi - xi for gi, xi in zip(g, x, strict=True)]
        if self.g_prev is not None:
            self.dG.append([a - b for a, b in zip(g, self.g_prev, strict=True)])
            self.dF.append([a - b for a, b in zip(f, self.f_prev, strict=True)])
            if len(self.dG) > self.depth:
                self.dG.pop(0)
                self.dF.pop(0)
        self.g_prev, self.f_prev = g, f
        m = len(self.dF)
        if m == 0:
            return g
        A = np.array([[self._dot(self.dF[i], self.dF[j]) for j in range(m)] for i in range(m)])
        rhs = np.array([self._dot(self.dF[i], f) for i in range(m)])
        A += 1e-12 * np.trace(A) * np.eye(m)
        gam = np.linalg.solve(A, rhs)
        out = [gi.copy() for gi in g]
        for i in range(m):
            for o, d in zip(out, self.dG[i], strict=True):
                o -= (gam[i] * d).astype(o.dtype)
        return out


# ------------------------------------------------------------------------------------------
def solve_cwt(prob, model, opts: CwtOptions, progress: Callable[[float], None] | None = None,
              keep: tuple[str, ...] = ("bridge_midspan", "rail_mid", "sleeper_mid", "car1"),
              ) -> tuple[dict[str, Any], NDArray, dict[str, Any], dict[str, CWT]]:
    """Wavelet-domain intersystem iteration; returns (out, wheel forces, info, scalograms).

    ``out`` has the layout of the time-domain steppers (``probe_dofs``, ``u``, ``v``, ``a``,
    ``train``, ``interp``, ``on``) so that :func:`ttb.simulate._signals` forms the same named
    signals. ``scalograms`` holds the wavelet-domain solution itself (L1 CWT, record only) at
    the probes in ``keep`` (acceleration; "bridge_midspan_disp" for the displacement).
    """
    opts = opts.validate()
    t_start = time.perf_counter()
    coupling, inertia = opts.coupling, opts.inertia
    residual = (coupling == "exact") if opts.residual is None else bool(opts.residual)
    dt, V, nt = prob.dt, prob.speed, prob.t.size
    beta, gamma = prob.beta, prob.gamma
    bank = make_bank(1.0 / dt, opts.freq_range, n_scales=opts.n_scales,
                     voices_per_octave=None if opts.n_scales else opts.voices_per_octave,
                     wavelet=opts.wavelet, residual=residual)
    wav = bank.wavelet
    lead = lead_in_steps(wav, bank.scales, dt, opts.lead_tol)
    if residual:
        lead = np.append(lead, lead.max())
    n_tail = int(lead.max())
    n_w = prob.n_w
    # contact on the record grid and on the widest b-grid
    x_rec = prob.x_w
    d_rec, N_rec, Nx_rec, Nxx_rec = _interp_on(prob.rail_interpolation, x_rec)
    rail_dofs = np.unique(d_rec[d_rec >= 0])
    if rail_dofs.size == 0:
        raise ValueError("no wheel reaches the rail in this record (t_end too short)")
    m_in = rail_dofs.size
    n_tb = prob.n_tb
    col_of = np.full(n_tb, -1, np.int64)
    col_of[rail_dofs] = np.arange(m_in)
    # output DOFs of the track (probes) and of the train
    probe_dofs = np.unique(np.concatenate([np.atleast_1d(d) for d, _ in prob.probes.values()]
                                          + [model.ballast_force_midspan.dofs]))
    probe_dofs = probe_dofs[probe_dofs >= 0]
    ic_track = np.union1d(rail_dofs, probe_dofs)
    ic_col = np.full(n_tb, -1, np.int64)
    ic_col[ic_track] = np.arange(ic_track.size)
    T = sp.csr_matrix(prob.T)
    trows, tw = prob.train_columns()
    n_t = prob.n_t
    Mt, Ct, Kt = (sp.csr_matrix(A) for A in (prob.Mt, prob.Ct, prob.Kt))
    t_forced = np.unique(trows[tw != 0])
    Tf = T[t_forced]  # (n_tf, n_w)
    train_probes = {f"wheel{j}": (trows[j], tw[j]) for j in range(n_w)} if coupling == "paper" \
        else {}
    train_probes["car1"] = (np.array([0]), np.array([1.0]))
    track_probes = {k: prob.probes[k] for k in ("bridge_midspan", "rail_mid", "sleeper_mid")
                    if k in prob.probes}
    blocks = _columns_blocks(lead, nt, max(m_in, n_w), opts.block_bytes)
    m_w = prob.m_w
    W0 = prob.W
    # irregularity and static load (inputs that do not change)
    z_ir, zd_ir, zdd_ir = prob.z_ir, prob.zd_ir, prob.zdd_ir
    static_rail = _project(d_rec, N_rec, np.broadcast_to(W0[:, None], (n_w, nt)), col_of, m_in)
    from ttb.simulate import _train_initial

    u_static = _train_initial(prob)[n_tb:]
    # iteration state (time domain): rail under the wheels
    zr = np.zeros((n_w, nt))
    zrd = np.zeros((n_w, nt))
    zrdd = np.zeros((n_w, nt))
    # paper coupling: wavelet-domain rail under the wheels per block (record part)
    wkin: list[NDArray | None] = [None] * len(blocks)
    history: list[float] = []
    energy_history: list[float] = []
    times: list[float] = []
    F_prev = E_prev = scale = None
    converged = False
    sc_store: dict[str, list] = {}
    depth = (8 if (coupling == "exact" and inertia == "implicit") else 0) \
        if opts.anderson is None else int(opts.anderson)
    mixer = _Anderson(depth) if depth and coupling == "exact" else None
    for it_ in range(1, opts.max_iter + 1):
        t_it = time.perf_counter()
        last = False
        # ---------------- train, along b, block by block
        ut_t = np.zeros((3, n_t, nt))
        susp = np.zeros((n_w, nt))
        wP = [None] * len(blocks)  # paper: W-domain dynamic wheel force per block
        z_w = z_ir + zr
        zd_w = zd_ir + zrd
        for bi, cols in enumerate(blocks):
            L_b = int(lead[cols].max())
            start = L_b - lead[cols]
            if coupling == "exact":
                # the deviation from the initial wheel position: the train starts in quasi-
                # static equilibrium on z_w(0) (as the time-domain solvers), whose constant
                # response u_static is added after the inverse transform
                drive = prob.k_1 * (z_w - z_w[:, :1]) + prob.c_1 * zd_w
                Wd = transform(drive, bank, L_b, n_tail, columns=cols)  # (n_w, C, nb)
            else:
                Wz = transform(z_ir - z_ir[:, :1], bank, L_b, n_tail, columns=cols)
                Wzd = transform(zd_ir, bank, L_b, n_tail, columns=cols)
                if wkin[bi] is not None:
                    Wz[:, :, L_b:] += wkin[bi][0]
                    Wzd[:, :, L_b:] += wkin[bi][1]
                Wd = prob.k_1 * Wz + prob.c_1 * Wzd
            C_b, nb_b = Wd.shape[1:]
            forcing = (Tf @ Wd.reshape(n_w, -1)).reshape(t_forced.size, C_b, nb_b)
            w_ic = bank.weights[cols]
            res = integrate(Mt, Ct, Kt, dt, beta, gamma, forcing_dofs=t_forced,
                            forcing=forcing, probes=train_probes, start=start,
                            record_from=L_b, icwt_weights=w_ic,
                            icwt_dofs=np.arange(n_t))
            ut_t += res["icwt"][:, :, L_b:]
            if coupling == "paper":
                # W[P_susp] = c1 (W[T^T v] - W[z_w']) + k1 (W[T^T u] - W[z_w])  (record part)
                Wu = np.stack([res["probes"][f"wheel{j}"][0] for j in range(n_w)])
                Wv = np.stack([res["probes"][f"wheel{j}"][1] for j in range(n_w)])
                Pd = prob.c_1 * (Wv - Wzd[:, :, L_b:]) + prob.k_1 * (Wu - Wz[:, :, L_b:])
                Wzdd = transform(zdd_ir, bank, L_b, n_tail, columns=cols)[:, :, L_b:]
                if inertia == "lagged" and wkin[bi] is not None:
                    Wzdd = Wzdd + wkin[bi][2]
                Pd = Pd - m_w * Wzdd
                wP[bi] = Pd
            if "car1" in keep:
                sc_store.setdefault("car1", [None] * len(blocks))[bi] = res["probes"]["car1"][2]
        ut_t[0] += u_static[:, None]
        zb = T.T @ ut_t[0]
        zbd = T.T @ ut_t[1]
        susp = prob.c_1 * (zbd - zd_w) + prob.k_1 * (zb - z_w)
        # ---------------- track-bridge, along b, block by block
        implicit = inertia == "implicit"
        if coupling == "exact":
            P_given = W0[:, None] + susp - m_w * zdd_ir - m_w * zrdd  # exact inertia (lagged)
            F_rail = _project(d_rec, N_rec, P_given, col_of, m_in)
        ic_out = np.zeros((3, ic_track.size, nt))
        new_wkin: list[NDArray | None] = [None] * len(blocks)
        need_kin = coupling == "paper" or implicit
        for bi, cols in enumerate(blocks):
            L_b = int(lead[cols].max())
            start = L_b - lead[cols]
            nb_b = L_b + nt
            x_b = x_rec[:, :1] + V * dt * (np.arange(nb_b)[None, :] - L_b)
            point = _interp_on(prob.rail_interpolation, x_b)
            kw: dict[str, Any] = {"forcing_dofs": rail_dofs}
            Q = np.zeros((n_w, cols.size, nb_b), np.complex128)
            if coupling == "exact":
                kw["forcing"] = transform(F_rail, bank, L_b, n_tail, columns=cols)
                if implicit and wkin[bi] is not None:
                    # defect correction: the implicit moving mass acts at x_j(b) (Eq. 10);
                    # add back its lagged value so that the fixed point keeps only the exact
                    # (time-domain) inertia in F_rail
                    Q[:, :, L_b:] = m_w * wkin[bi][2]
            else:
                kw["forcing"] = transform(static_rail, bank, L_b, n_tail, columns=cols)
                Q[:, :, L_b:] = wP[bi]
            kw["point_forces"] = Q
            if implicit:
                from ttb.wdomain.moving_mass import integrate_moving_mass

                res = integrate_moving_mass(
                    prob.M, prob.C, prob.K, dt, beta, gamma, point=point, probes=track_probes,
                    kinematics=need_kin, start=start, record_from=L_b,
                    icwt_weights=bank.weights[cols], icwt_dofs=ic_track, V=V, m_w=m_w, **kw)
            else:
                res = integrate(prob.M, prob.C, prob.K, dt, beta, gamma, point=point,
                                probes=track_probes, kinematics=need_kin, start=start,
                                record_from=L_b, icwt_weights=bank.weights[cols],
                                icwt_dofs=ic_track, V=V, **kw)
            ic_out += res["icwt"][:, :, L_b:]
            if need_kin:
                new_wkin[bi] = res["kin"].astype(np.complex64)
            for k in keep:
                if k in res["probes"]:
                    sc_store.setdefault(k, [None] * len(blocks))[bi] = res["probes"][k]
        old_wkin, wkin = wkin, new_wkin
        # rail under the wheels, time domain
        if coupling == "exact":
            u_r, v_r, a_r = (ic_out[c][ic_col[rail_dofs]] for c in range(3))
            x_old = [zr, zrd, zrdd]
            zr, zrd, zrdd = _gather(d_rec, N_rec, Nx_rec, Nxx_rec, u_r, v_r, a_r, col_of, V)
            F = W0[:, None] + susp - m_w * (zdd_ir + zrdd)
            if mixer is not None:
                # the iterate is the rail under the wheels (and, with the implicit moving
                # mass, its wavelet-domain acceleration of the defect correction)
                g = [zr, zrd, zrdd]
                if implicit:
                    x_old += [(wk[2] if wk is not None else np.zeros_like(nw[2]))
                              for wk, nw in zip(old_wkin, wkin, strict=True)]
                    g += [nw[2].copy() for nw in wkin]
                x_new = mixer.step(x_old, g)
                zr, zrd, zrdd = x_new[:3]
                for bi in range(len(x_new) - 3):
                    wkin[bi][2] = x_new[3 + bi]
        else:
            # paper: wheel-rail force history = W + ICWT of its transform (Eq. 3)
            def icwt(parts):  # Eq. 3 over the blocks: Re sum_s w_s W_s
                return np.real(sum(np.einsum("s,jsk->jk", bank.weights[cols], p)
                                   for cols, p in zip(blocks, parts, strict=True)))

            zr, zrd, zrdd = (icwt([wk[c] for wk in wkin]) for c in range(3))
            F = W0[:, None] + icwt(wP)
            if inertia == "implicit":
                F = F - m_w * zrdd
        # ---------------- convergence (Eq. 5 energy of the wheel-rail force, and strict)
        E = float(np.sum((F - W0[:, None]) ** 2) * dt)
        energy_history.append(E)
        if scale is None:
            scale = max(float(np.linalg.norm(F - W0[:, None])), 1e-300)
        if F_prev is not None:
            r = float(np.linalg.norm(F - F_prev) / scale)
            history.append(r)
            e_change = abs(E - E_prev) / max(E_prev, 1e-300)
        else:
            r = e_change = math.inf
        times.append(time.perf_counter() - t_it)
        if progress is not None:
            progress(it_ / opts.max_iter)
        if not np.all(np.isfinite(F)) or (len(history) >= 2 and history[-1]
                                          > opts.divergence_factor * history[0]):
            raise ConvergenceError(
                f"wavelet-domain iteration ({coupling} coupling, {inertia} inertia) diverges: "
                f"relative change of the wheel-rail force grew from {history[0]:.3e} to "
                f"{history[-1]:.3e} in {it_} iterations", history)
        if opts.criterion == "strict" and r < opts.tol:
            converged = True
        if opts.criterion == "paper_energy" and e_change < PAPER_ENERGY_TOL:
            converged = True
        F_prev, E_prev = F, E
        if converged or last:
            break
    if not converged:
        raise ConvergenceError(
            f"wavelet-domain iteration ({coupling} coupling, {inertia} inertia) did not reach "
            f"the {opts.criterion} criterion in {opts.max_iter} iterations (last relative "
            f"change {history[-1] if history else math.inf:.3e})", history)
    # ---------------- outputs in the layout of the time-domain steppers
    pcols = ic_col[probe_dofs]
    out = {"probe_dofs": probe_dofs, "u": ic_out[0][pcols].T, "v": ic_out[1][pcols].T,
           "a": ic_out[2][pcols].T, "train": np.transpose(ut_t, (0, 2, 1)),
           "interp": prob.rail_interpolation(prob.x_w), "on": d_rec.max(-1) >= 0}
    scal: dict[str, CWT] = {}
    freqs = bank.freqs
    for k, parts in sc_store.items():
        if any(p is None for p in parts):
            continue
        if k == "car1":
            arr = np.concatenate(parts, axis=0)
            names = {"car1_acc": arr}
        else:
            arr = np.concatenate(parts, axis=1)  # (3, C, nt)
            names = {f"{k}_disp": arr[0], f"{k}_acc": arr[2]}
        for nm, coefs in names.items():
            c = coefs[: bank.n_scales]
            scal[nm] = CWT(coefs=c, freqs=freqs, scales=bank.scales, fs=bank.fs,
                           coi=np.zeros(nt), wavelet=wav, norm="l1",
                           voices_per_octave=bank.voices_per_octave, boundary="periodic",
                           signal=np.zeros(nt))
    info = {"iterations": it_, "residual_history": history, "energy_history": energy_history,
            "converged": converged, "coupling": coupling, "inertia": inertia,
            "criterion": opts.criterion, "tol": opts.tol, "iteration_times": times,
            "anderson_depth": depth,
            "wavelet": wav.name, "n_scales": bank.n_scales,
            "voices_per_octave": bank.voices_per_octave,
            "freq_range": (float(bank.freqs[-1]), float(bank.freqs[0])),
            "residual_column": residual, "lead_tol": opts.lead_tol,
            "lead_in_s": float(lead.max() * dt), "lead_in_steps": int(lead.max()),
            "lead_in_rule": f"{envelope_half_width(wav, opts.lead_tol):.1f} x scale "
                            f"(envelope < {opts.lead_tol:g} of its peak)",
            "blocks": len(blocks), "wall_time_cwt": time.perf_counter() - t_start}
    return out, F, info, scal


def bank_for(opts: CwtOptions, dt: float) -> Bank:
    """The bank a run with these options uses (for the book)."""
    return make_bank(1.0 / dt, opts.freq_range, n_scales=opts.n_scales,
                     voices_per_octave=None if opts.n_scales else opts.voices_per_octave,
                     wavelet=opts.wavelet,
                     residual=(opts.coupling == "exact") if opts.residual is None
                     else opts.residual)
