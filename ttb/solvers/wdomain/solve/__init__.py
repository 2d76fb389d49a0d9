"""The train-track-bridge system solved in the wavelet domain (Section 2.4, Eqs. 16, 30-33, 35).

Both subsystems are integrated along the translation b for all scales at once
(:func:`ttb.solvers.wdomain.along_b.integrate`); they exchange the wheel-rail forces and the rail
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
    ``"implicit"``, ``coupling="paper"``: the wheelset mass rides with the rail as a moving
    added mass at ``x_j(b)`` inside the along-b integration (:mod:`ttb.solvers.wdomain.moving_mass`,
    Eq. 10 as everything else in that coupling); only the suspension force is exchanged.
    ``"implicit"``, ``coupling="exact"``: the rail force carries the exact inertia of the
    current iterate, ``-m_w (z_ir'' + z_r'')``, and each iterate ends with a Newton step on it:
    the residual ``r = z~ - z`` of the rail under the wheels (``z~`` from the along-b solution)
    obeys ``(I + m_w H d^2/dt^2) delta = r`` with ``H`` the track's force-to-contact operator,
    whose solution ``delta = r + e``, ``e = H[-m_w (r'' + e'')]``, is the time-domain track
    with the moving added mass (:class:`ttb.solvers.monolithic.Stepper`, ``"added_mass"``)
    under the point forces ``-m_w r''``. Since that operator equals the along-b one (the two
    commute with the transform), the step removes the inertia coupling whole; what is left is
    the train-track exchange of the suspension force, a contraction (about 5x per iterate).
    The fixed point is the wavelet-domain solution itself (``delta = 0`` there). Anderson
    mixing (``anderson``, default depth 8 for this combination, on the time-domain interface
    only) saves an iterate or two. Measured (as-published model, 2-100 Hz, 6 voices,
    350 km/h): 6 iterations to 1e-4, bridge mid-span acceleration within 2e-5 of the
    monolithic answer.

Any model: nothing here depends on the layout of the crossing. The track-bridge is any LTI
system along b (the paper's track over any chain of spans, or the deck alone with the wheels on
it; any deck damping, the modal term of ``damping="modal"`` carried by Woodbury on the banded
factor), the train any block of vehicles with a projector ``T`` whose columns have any number
of non-zeros, and ``m_w, c_1, k_1`` are per wheel (the paper coupling's moving added mass too).

The integration along b starts from rest, so every wheel must be off the rail at ``t = 0``, or
stand where it loads no DOF (the first axle on the first support of a deck without track)
(checked). The static moving load of the paper coupling is transformed and integrated once
(the along-b system is linear); its parts are added to every iterate.

Layout: :func:`solve_cwt` builds the fixed set-up once (bank, lead-ins, column blocks, DOF
maps), runs one iterate per coupling (the exact coupling here, the paper coupling in
:mod:`ttb.solvers.wdomain.solve.paper`), keeps the convergence bookkeeping and assembles the
outputs.
"""

from __future__ import annotations

import math
import numbers
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from ttb.errors import ConvergenceError
from ttb.solvers.monolithic import Stepper, damping_lowrank
from ttb.solvers.options import check_bool, check_number
from ttb.solvers.wdomain.along_b import (
    Bank,
    gather_points,
    integrate,
    make_bank,
    moving_points,
    project_points,
    transform,
)
from ttb.solvers.wdomain.padding import (
    block_lead,
    column_blocks,
    envelope_half_width,
    lead_in_steps,
)
from ttb.solvers.wdomain.solve.paper import PaperState, paper_iterate
from ttb.wavelets import CWT, Wavelet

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
    block_bytes: float = 512e6
    anderson: int | None = None  # default: 8 for exact coupling with implicit inertia
    divergence_factor: float = 1e3

    def validate(self) -> CwtOptions:
        if self.coupling not in COUPLINGS:
            raise ValueError(f"coupling={self.coupling!r} must be one of {COUPLINGS}")
        if self.inertia not in INERTIAS:
            raise ValueError(f"inertia={self.inertia!r} must be one of {INERTIAS}")
        if self.criterion not in ("strict", "paper_energy"):
            raise ValueError(f"criterion={self.criterion!r} must be 'strict' or 'paper_energy'")
        if isinstance(self.tol, bool) or not (isinstance(self.tol, numbers.Real)
                                              and 0 < self.tol < 1):
            raise ValueError(f"tol={self.tol!r} must lie in (0, 1)")
        if self.residual is not None:
            check_bool("residual", self.residual)
        check_number("lead_tol", self.lead_tol, 0.0, 1.0, lo_open=True, hi_open=True)
        if not (isinstance(self.max_iter, int) and 1 <= self.max_iter <= 1000):
            raise ValueError(f"max_iter={self.max_iter!r} must be an integer in [1, 1000]")
        if self.anderson is not None and not (isinstance(self.anderson, int)
                                                and 0 <= self.anderson <= 50):
            raise ValueError(f"anderson={self.anderson!r} must be None or an integer in [0, 50]")
        if not (self.block_bytes >= 1e6):
            raise ValueError(f"block_bytes={self.block_bytes!r} must be >= 1e6")
        return self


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
# set-up: everything an iterate needs that does not change between iterates
@dataclass(frozen=True, eq=False)
class _Setup:
    """The fixed data of one wavelet-domain solution (built by :func:`_setup`).

    ``rec``: ``(dofs, N, N_x, N_xx)`` (n_w, nt, 4) of the wheels on the record grid (zero and
    -1 off the rail); ``col_of[dof]``: row of a rail DOF in the time-domain rail arrays;
    ``ic_track`` the track DOFs of the streamed inverse transform, ``ic_col[dof]`` their row;
    ``t_forced`` the train DOFs the wheels drive, ``Tf`` those rows of ``T``; ``u_static`` the
    train's quasi-static start on the irregularity under its wheels at ``t = 0``; ``lowrank``
    the constant low-rank damping term ``(rows, U, D)`` of the track-bridge (``damping=
    "modal"``) or None, carried by the along-b integration of the track-bridge.
    """

    prob: Any
    coupling: str
    implicit: bool
    residual: bool
    bank: Bank
    lead: NDArray
    blocks: list[NDArray]
    keep: tuple[str, ...]
    rec: tuple[NDArray, NDArray, NDArray, NDArray]
    on: NDArray
    rail_dofs: NDArray
    col_of: NDArray
    probe_dofs: NDArray
    ic_track: NDArray
    ic_col: NDArray
    T: Any
    train: tuple[Any, Any, Any]
    t_forced: NDArray
    Tf: Any
    train_probes: dict[str, tuple[NDArray, NDArray]]
    track_probes: dict[str, tuple[NDArray, NDArray]]
    u_static: NDArray
    lowrank: tuple[NDArray, NDArray, NDArray] | None

    @property
    def nt(self) -> int:
        return int(self.prob.t.size)

    @property
    def L_max(self) -> int:
        return int(self.lead.max())

    @property
    def m_in(self) -> int:
        return int(self.rail_dofs.size)

    def store(self, sc_store: dict[str, list], k: str, bi: int, value: NDArray) -> None:
        """Keep block ``bi``'s wavelet-domain signal ``k`` for the scalograms."""
        sc_store.setdefault(k, [None] * len(self.blocks))[bi] = value


def _first_body(prob) -> int:
    """Train DOF of the first vehicle's body bounce (the ``car1`` signal; 0 without a body)."""
    b = prob.body_dofs
    return 0 if b is None or len(b) == 0 or b[0] < 0 else int(b[0])


def _setup(prob, model, opts: CwtOptions, keep: tuple[str, ...],
           record_deck: bool = False) -> _Setup:
    """Bank, lead-ins and column blocks, the wheels on the record grid, the DOF maps.

    ``record_deck``: the deck DOFs (``prob.bridge_dofs``) are also recovered in time (for
    ``Result.bridge_disp(x)`` etc.).
    """
    coupling = opts.coupling
    residual = (coupling == "exact") if opts.residual is None else bool(opts.residual)
    dt, nt, n_w, n_tb = prob.dt, prob.t.size, prob.n_w, prob.n_tb
    bank = bank_for(opts, dt)
    lead = lead_in_steps(bank.wavelet, bank.scales, dt, opts.lead_tol)
    if residual:
        lead = np.append(lead, lead.max())
    rec = moving_points(prob.rail_interpolation, prob.x_w)
    d_rec = rec[0]
    on = d_rec.max(-1) >= 0
    # a wheel may stand on the rail (deck) at t = 0 only where it loads no DOF (a fixed support,
    # e.g. the first axle at the bridge's start without track): the force history is then zero
    # up to t = 0 and the structure at rest, as the integration from rest assumes
    loaded = on[:, 0] & (np.abs(rec[1][:, 0]).max(-1) > 0)
    if loaded.any():
        x_start = float(np.min(model.rail_x)) if hasattr(model, "rail_x") else 0.0
        back = float(prob.x_w[:, 0].max() - x_start)
        raise ValueError(
            f"method='cwt' integrates along b from rest, so every wheel must be off the rail at "
            f"t = 0 (or stand on a fixed support); {int(loaded.sum())} wheel(s) are on it: start "
            f"the train more than {back:.2f} m further back (increase simulation.lead_in by "
            f"that much)")
    rail_dofs = np.unique(d_rec[d_rec >= 0])
    if rail_dofs.size == 0:
        raise ValueError("no wheel reaches the rail in this record (t_end too short)")
    m_in = rail_dofs.size
    col_of = np.full(n_tb, -1, np.int64)
    col_of[rail_dofs] = np.arange(m_in)
    # output DOFs of the track (probes) and of the train
    bf = getattr(model, "ballast_force_midspan", None)
    extra = [] if bf is None else [bf.dofs]
    if record_deck and prob.bridge_dofs is not None:
        extra.append(np.asarray(prob.bridge_dofs, dtype=np.int64))
    probe_dofs = np.unique(np.concatenate([np.atleast_1d(d) for d, _ in prob.probes.values()]
                                          + extra))
    probe_dofs = probe_dofs[probe_dofs >= 0]
    ic_track = np.union1d(rail_dofs, probe_dofs) if coupling == "exact" else probe_dofs
    ic_col = np.full(n_tb, -1, np.int64)
    ic_col[ic_track] = np.arange(ic_track.size)
    T = sp.csr_matrix(prob.T)
    trows, tw = prob.train_columns()
    t_forced = np.unique(trows[tw != 0])
    train_probes = {f"wheel{j}": (trows[j], tw[j]) for j in range(n_w)} if coupling == "paper" \
        else {}
    train_probes["car1"] = (np.array([_first_body(prob)]), np.array([1.0]))
    track_probes = {k: prob.probes[k] for k in ("bridge_midspan", "rail_mid", "sleeper_mid")
                    if k in prob.probes}
    # column blocks: the arrays alive during one block, per column and b-step (bytes)
    n_tf = t_forced.size
    per_step = (16 * max(n_tf, m_in) if coupling == "exact"
                else 8 * (n_tf + n_w) + 48 * (n_w + 1) + 24 * n_w)
    blocks = column_blocks(lead, nt, per_step, opts.block_bytes)
    return _Setup(prob=prob, coupling=coupling, implicit=opts.inertia == "implicit",
                  residual=residual, bank=bank, lead=lead, blocks=blocks, keep=keep, rec=rec,
                  on=on, rail_dofs=rail_dofs, col_of=col_of, probe_dofs=probe_dofs,
                  ic_track=ic_track, ic_col=ic_col, T=T,
                  train=tuple(sp.csr_matrix(A) for A in (prob.Mt, prob.Ct, prob.Kt)),
                  t_forced=t_forced, Tf=T[t_forced], train_probes=train_probes,
                  track_probes=track_probes, u_static=prob.initial_state()[n_tb:],
                  lowrank=damping_lowrank(prob))


def _anderson_depth(opts: CwtOptions) -> int:
    """Depth of the Anderson mixing (exact coupling only; default 8 with implicit inertia)."""
    if opts.coupling != "exact":
        return 0
    if opts.anderson is None:
        return 8 if opts.inertia == "implicit" else 0
    return int(opts.anderson)


# ------------------------------------------------------------------------------------------
# exact coupling: LTI subsystems along b, the moving contact in the time domain
class _Exact:
    """Interface of the exact coupling between iterates: the rail under the wheels in time
    (``z``: displacement, velocity, acceleration, each (n_w, nt)), its Anderson mixer and the
    time-domain track with the moving added mass of the Newton step (implicit inertia)."""

    def __init__(self, s: _Setup, opts: CwtOptions) -> None:
        depth = _anderson_depth(opts)
        self.mixer = _Anderson(depth) if depth else None
        self.stepper = Stepper(s.prob, "added_mass") if s.implicit else None
        n_w, nt = s.prob.n_w, s.nt
        self.z = [np.zeros((n_w, nt)), np.zeros((n_w, nt)), np.zeros((n_w, nt))]


def _exact_train(s: _Setup, z_w: NDArray, zd_w: NDArray, sc_store: dict) -> NDArray:
    """Train along b, block by block, on the wheel motion ``z_w, z_w'``; (3, n_t, nt) in time.

    The drive is the deviation from the initial wheel position: the train starts in
    quasi-static equilibrium on ``z_w(0)`` (as the time-domain solvers), whose constant response
    ``u_static`` is added after the inverse transform; the force on the train's DOFs is
    projected in time (``W[T d] = T W[d]``) and transformed.
    """
    prob = s.prob
    ut_t = np.zeros((3, prob.n_t, s.nt))
    drive = s.Tf @ (prob.column("k_1") * (z_w - z_w[:, :1]) + prob.column("c_1") * zd_w)
    for bi, cols in enumerate(s.blocks):
        L_b, start = block_lead(s.lead, cols)
        forcing = transform(drive, s.bank, L_b, L_b, columns=cols)  # (n_tf, C, nb)
        res = integrate(*s.train, prob.dt, prob.beta, prob.gamma, forcing_dofs=s.t_forced,
                        forcing=forcing, probes=s.train_probes, start=start, record_from=L_b,
                        icwt_weights=s.bank.weights[cols], icwt_dofs=np.arange(prob.n_t))
        del forcing
        ut_t += res["icwt"][:, :, L_b:]
        if "car1" in s.keep:  # a copy, not a view of all probes
            s.store(sc_store, "car1", bi, res["probes"]["car1"][2].copy())
        del res
    ut_t[0] += s.u_static[:, None]
    return ut_t


def _exact_track(s: _Setup, F_rail: NDArray, sc_store: dict) -> NDArray:
    """Track-bridge (LTI) along b, block by block, under the rail forces ``F_rail`` (m_in, nt)
    given in time; the streamed inverse transform at ``ic_track`` (3, k, nt)."""
    prob = s.prob
    ic_out = np.zeros((3, s.ic_track.size, s.nt))
    for bi, cols in enumerate(s.blocks):
        L_b, start = block_lead(s.lead, cols)
        Wf = transform(F_rail, s.bank, L_b, L_b, columns=cols)
        res = integrate(prob.M, prob.C, prob.K, prob.dt, prob.beta, prob.gamma,
                        forcing_dofs=s.rail_dofs, forcing=Wf, probes=s.track_probes,
                        start=start, record_from=L_b, icwt_weights=s.bank.weights[cols],
                        icwt_dofs=s.ic_track, damping_lowrank=s.lowrank)
        del Wf
        ic_out += res["icwt"][:, :, L_b:]
        for k in s.keep:
            if k in res["probes"]:
                s.store(sc_store, k, bi, res["probes"][k][::2].copy())  # disp, acc
        del res
    return ic_out


def _newton_inertia(s: _Setup, stepper: Stepper, g: list[NDArray], zrdd: NDArray
                    ) -> list[NDArray]:
    """Newton step on the wheelset inertia: the rail under the wheels ``g`` corrected.

    The residual ``r = z~ - z`` of the rail under the wheels satisfies ``(I + m_w H d2/dt2)
    delta = r``; its solution ``delta = r + e``, ``e = H[-m_w (r'' + e'')]``, is the track with
    the moving added mass (time domain, exact) under the point forces ``-m_w r''``.
    """
    r2 = np.where(s.on, g[2] - zrdd, 0.0)
    e = stepper.run(forces=-s.prob.column("m_w") * r2, record_kinematics=True)["kin"]
    return [g[c] + e[c] for c in range(3)]


def _exact_iterate(s: _Setup, st: _Exact, sc_store: dict) -> tuple[NDArray, NDArray, NDArray]:
    """One iterate of the exact coupling; returns (wheel-rail forces, train, track ICWT)."""
    prob = s.prob
    k_1, c_1, m_w = (prob.column(k) for k in ("k_1", "c_1", "m_w"))
    W0 = prob.W
    zr, zrd, zrdd = st.z
    z_w = prob.z_ir + zr
    zd_w = prob.zd_ir + zrd
    ut_t = _exact_train(s, z_w, zd_w, sc_store)
    zb, zbd = s.T.T @ ut_t[0], s.T.T @ ut_t[1]
    susp = c_1 * (zbd - zd_w) + k_1 * (zb - z_w)
    # the wheel-rail forces with the wheelset inertia of the current iterate, projected on the
    # rail in time (exact), then transformed
    d_rec, N_rec = s.rec[:2]
    F_rail = project_points(d_rec, N_rec, W0[:, None] + susp - m_w * (prob.zdd_ir + zrdd), s.col_of,
                      s.m_in)
    ic_out = _exact_track(s, F_rail, sc_store)
    # rail under the wheels (time domain, convective terms included)
    u_r, v_r, a_r = (ic_out[c][s.ic_col[s.rail_dofs]] for c in range(3))
    g = list(gather_points(*s.rec, u_r, v_r, a_r, s.col_of, prob.speed))
    if s.implicit:
        g = _newton_inertia(s, st.stepper, g, zrdd)
    F = W0[:, None] + susp - m_w * (prob.zdd_ir + g[2])
    st.z = st.mixer.step([zr, zrd, zrdd], g) if st.mixer is not None else g
    return F, ut_t, ic_out


# ------------------------------------------------------------------------------------------
# convergence bookkeeping and outputs
class _Convergence:
    """Eq. 5 energy of the wheel-rail force and its strict relative change, per iterate."""

    def __init__(self, opts: CwtOptions, W0: NDArray, dt: float) -> None:
        self.opts, self.W0, self.dt = opts, W0, dt
        self.history: list[float] = []
        self.energy_history: list[float] = []
        self.times: list[float] = []
        self.F_prev: NDArray | None = None
        self.E_prev = self.scale = None
        self.converged = False

    def _label(self) -> str:
        return (f"wavelet-domain iteration ({self.opts.coupling} coupling, "
                f"{self.opts.inertia} inertia)")

    def update(self, F: NDArray, it_: int, t_it: float,
               progress: Callable[[float], None] | None) -> bool:
        """Record iterate ``it_`` (started at ``t_it``); True once converged.

        Raises ConvergenceError if ``F`` is not finite or the change grew by
        ``divergence_factor``.
        """
        opts, W0 = self.opts, self.W0
        E = float(np.sum((F - W0[:, None]) ** 2) * self.dt)
        self.energy_history.append(E)
        dyn = float(np.linalg.norm(F - W0[:, None]))
        if self.scale is None or self.scale <= 1e-12 * np.linalg.norm(W0) * math.sqrt(F.shape[1]):
            # the dynamic force of the first iterate with any: without irregularity and without
            # unsprung mass the rigid-track iterate carries the static loads only
            self.scale = max(dyn, 1e-300)
        if self.F_prev is not None:
            r = float(np.linalg.norm(F - self.F_prev) / self.scale)
            self.history.append(r)
            e_change = abs(E - self.E_prev) / max(self.E_prev, 1e-300)
        else:
            r = e_change = math.inf
        self.times.append(time.perf_counter() - t_it)
        if progress is not None:
            progress(it_ / opts.max_iter)
        h = self.history
        if not np.all(np.isfinite(F)) or (len(h) >= 2 and h[-1] > opts.divergence_factor * h[0]):
            raise ConvergenceError(
                f"{self._label()} diverges: relative change of the wheel-rail force grew from "
                f"{h[0]:.3e} to {h[-1]:.3e} in {it_} iterations", h)
        if opts.criterion == "strict" and r < opts.tol:
            self.converged = True
        if opts.criterion == "paper_energy" and e_change < PAPER_ENERGY_TOL:
            self.converged = True
        self.F_prev, self.E_prev = F, E
        return self.converged

    def require(self) -> None:
        """Raise ConvergenceError unless the criterion was met."""
        if not self.converged:
            last = self.history[-1] if self.history else math.inf
            raise ConvergenceError(
                f"{self._label()} did not reach the {self.opts.criterion} criterion in "
                f"{self.opts.max_iter} iterations (last relative change {last:.3e})",
                self.history)


def _outputs(s: _Setup, ic_out: NDArray, ut_t: NDArray) -> dict[str, Any]:
    """Track probes and train in the layout of the time-domain steppers."""
    pcols = s.ic_col[s.probe_dofs]
    return {"probe_dofs": s.probe_dofs, "u": ic_out[0][pcols].T, "v": ic_out[1][pcols].T,
            "a": ic_out[2][pcols].T, "train": np.transpose(ut_t, (0, 2, 1)),
            "interp": s.prob.rail_interpolation(s.prob.x_w), "on": s.on}


def _scalograms(s: _Setup, sc_store: dict[str, list]) -> dict[str, CWT]:
    """The kept wavelet-domain signals (record only) as L1 CWTs of the bank's scales."""
    bank, nt = s.bank, s.nt
    scal: dict[str, CWT] = {}
    for k, parts in sc_store.items():
        if any(p is None for p in parts):
            continue
        if k == "car1":
            arr = np.concatenate(parts, axis=0)
            names = {"car1_acc": arr}
        else:
            arr = np.concatenate(parts, axis=1)  # (disp/acc, C, nt)
            names = {f"{k}_disp": arr[0], f"{k}_acc": arr[1]}
        for nm, coefs in names.items():
            scal[nm] = CWT(coefs=coefs[: bank.n_scales], freqs=bank.freqs, scales=bank.scales,
                           fs=bank.fs, coi=np.zeros(nt), wavelet=bank.wavelet, norm="l1",
                           voices_per_octave=bank.voices_per_octave, boundary="periodic",
                           signal=np.zeros(nt))
    return scal


def _info(s: _Setup, opts: CwtOptions, conv: _Convergence, it_: int, t_start: float
          ) -> dict[str, Any]:
    bank, lead, wav = s.bank, s.lead, s.bank.wavelet
    return {"iterations": it_, "residual_history": conv.history,
            "energy_history": conv.energy_history, "converged": conv.converged,
            "coupling": opts.coupling, "inertia": opts.inertia,
            "inertia_treatment": _INERTIA_TREATMENT[(opts.coupling, opts.inertia)],
            "criterion": opts.criterion, "tol": opts.tol, "iteration_times": conv.times,
            "anderson_depth": _anderson_depth(opts),
            "wavelet": wav.name, "n_scales": bank.n_scales,
            "voices_per_octave": bank.voices_per_octave,
            "freq_range": (float(bank.freqs[-1]), float(bank.freqs[0])),
            "residual_column": s.residual, "lead_tol": opts.lead_tol,
            "lead_in_s": float(lead.max() * s.prob.dt), "lead_in_steps": int(lead.max()),
            "lead_in_rule": f"{envelope_half_width(wav, opts.lead_tol):.1f} x scale "
                            f"(envelope < {opts.lead_tol:g} of its peak)",
            "column_steps": int(np.sum(lead + s.nt)),
            "blocks": len(s.blocks), "wall_time_cwt": time.perf_counter() - t_start}


_INERTIA_TREATMENT = {
    ("exact", "implicit"): "exact inertia of the current iterate in the rail force; Newton "
                           "step with the time-domain moving added mass on the residual",
    ("exact", "lagged"): "inertia of the previous iterate in the rail force (Eq. 18)",
    ("paper", "implicit"): "moving added mass at x_j(b) inside the along-b integration",
    ("paper", "lagged"): "W[z_w''] of the previous iterate in the wheel force (Eq. 18)",
}


# ------------------------------------------------------------------------------------------
def solve_cwt(prob, model, opts: CwtOptions, progress: Callable[[float], None] | None = None,
              keep: tuple[str, ...] = ("bridge_midspan", "rail_mid", "sleeper_mid", "car1"),
              record_deck: bool = False,
              ) -> tuple[dict[str, Any], NDArray, dict[str, Any], dict[str, CWT]]:
    """Wavelet-domain intersystem iteration; returns (out, wheel forces, info, scalograms).

    ``out`` has the layout of the time-domain steppers (``probe_dofs``, ``u``, ``v``, ``a``,
    ``train``, ``interp``, ``on``) so that the simulation front end forms the same named
    signals. ``scalograms`` holds the wavelet-domain solution itself (L1 CWT, record only) at
    the probes in ``keep`` (acceleration; "bridge_midspan_disp" for the displacement).

    Any crossing: the track-bridge of any chain of spans or the bare deck (the wheels on the
    deck), any train (the columns of ``T`` of any length, per-wheel ``m_w, c_1, k_1``).
    ``record_deck`` also recovers the deck DOFs ``prob.bridge_dofs`` in time (``out["u"]`` etc.
    then cover them, for the deck probes at any ``x``).

    The deck's damping may be any of ``Model.damping``: the modal term (``damping="modal"``,
    constant and low-rank on the banded ``C``) is carried exactly by the along-b integration
    of the track-bridge (Woodbury on its banded factor), so the system stays LTI and the
    exact coupling's fixed point is still the monolithic answer with the same damping.

    Raises
    ------
    ValueError
        The crossing has no train dynamics, a wheel loads the rail at ``t = 0`` or none
        reaches it.
    ConvergenceError
        The iteration diverges or does not meet the criterion in ``max_iter`` iterates.
    """
    opts = opts.validate()
    if prob.Mt is None or prob.n_t == 0:
        raise ValueError("method='cwt' solves the train-track interaction: the crossing needs a "
                         "train with dynamics (Mt, Ct, Kt, T); moving forces alone need no "
                         "iteration")
    t_start = time.perf_counter()
    s = _setup(prob, model, opts, keep, record_deck)
    if s.coupling == "exact":
        state: _Exact | PaperState = _Exact(s, opts)
        iterate = _exact_iterate
    else:
        state = PaperState(s)
        iterate = paper_iterate
    conv = _Convergence(opts, prob.W, prob.dt)
    sc_store: dict[str, list] = {}
    for it_ in range(1, opts.max_iter + 1):
        t_it = time.perf_counter()
        F, ut_t, ic_out = iterate(s, state, sc_store)
        if conv.update(F, it_, t_it, progress):
            break
    conv.require()
    return (_outputs(s, ic_out, ut_t), F, _info(s, opts, conv, it_, t_start),
            _scalograms(s, sc_store))


def bank_for(opts: CwtOptions, dt: float) -> Bank:
    """The bank a run with these options uses (for the book)."""
    return make_bank(1.0 / dt, opts.freq_range, n_scales=opts.n_scales,
                     voices_per_octave=None if opts.n_scales else opts.voices_per_octave,
                     wavelet=opts.wavelet,
                     residual=(opts.coupling == "exact") if opts.residual is None
                     else opts.residual)
