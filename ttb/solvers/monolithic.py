"""Monolithic (fully coupled) Newmark solver of the train-track-bridge system.

The reference solution: train (Eq. 11 of [1]) and track-bridge (Eq. 17) are advanced together
at every Newmark step, the wheels following the rail (``z_w = z_ir + N(x_w) u_r``) with the
convective kinematics

    z_w'  = N u_r' + V N_x u_r + z_ir'
    z_w'' = N u_r'' + 2 V N_x u_r' + V^2 N_xx u_r + z_ir''

and the wheel force on the rail (Eq. 18, minus sign of the inertia restored)

    F_j = -m_w z_w'' + c_1 (T^T u_t' - z_w') + k_1 (T^T u_t - z_w) + (m_w + m_b/2 + m_c/4) g .

Substituting, the coupled matrices are the constant block diagonal ``diag(M, M_t)`` etc. plus,
for every wheel j on the rail, rank-one terms in the rail DOFs under it (moving mass
``m_w N^T N``, damping ``N^T (c_1 N + 2 V m_w N_x)``, stiffness
``N^T (k_1 N + c_1 V N_x + m_w V^2 N_xx)``) and the rail-train couplings through the column
``T_j`` of the train projector. Wheels off the modelled rail ride ``z_ir`` on rigid ground.

Algorithm (acceleration form of Newmark, ``S = M + gamma dt C + beta dt^2 K``)
--------------------------------------------------------------------------------
``S(t) = S0 + U(t) W(t)`` with ``S0 = diag(S_tb, S_t)`` constant and ``U W`` of rank
``<= 2 m`` (``m`` wheels on the rail): ``U = [N_j^T ; 0 | 0 ; T_j]``. With ``G = S0^{-1}``
the Woodbury identity gives

    a = y0 + Z lambda,   y0 = G r,   Z = G U,   (I + W Z) lambda = f_c - W y0

where ``lambda`` are the true contact forces at the new step (``lambda_1`` the wheel-rail
forces, ``lambda_2`` the rail-motion forces on the bogies) and ``f_c`` their predictor part.
The capacitance matrices ``I + W Z`` depend on time only (wheel positions), not on the state,
so they are built and inverted in vectorised chunks before the steps that use them; a step is
then a handful of small BLAS calls on preallocated buffers: one sparse product for the
history terms, one dense ``G`` product, gathers at the contact DOFs, a ``2m x 2m`` product and
a rank-``6m`` correction.

``y0`` and the correction ``Z lambda`` are banded solves (small models: rows of a dense ``G``,
a few hundred DOFs). The capacitance reads ``G`` only between the DOFs under the wheels of
one step: large models keep just those entries, the *contact window* (one banded solve per
contact DOF, ``n_c (2 cw + 1)`` numbers, ``cw`` the spread of the DOFs under the train; no
``n x n`` array), so memory and set-up grow with the bridge's length and the cost per step
is linear in the DOFs. The factor of ``S_tb`` and the window do not depend on the speed and
are reused between crossings (:mod:`ttb.solvers._factor`).

A deck with modal damping (``damping="modal"``) adds a constant low-rank term ``C_l = U D U^T``
to the banded ``C`` (:func:`damping_lowrank`); it stays out of the banded factor:
``S_tb = S_b + gamma dt C_l`` is inverted by the Woodbury identity with ``Y = S_b^-1 U`` and a
small ``r x r`` matrix precomputed once, and ``C_l v~`` joins the history terms (``O(n r)``
per step, no dense matrix in the banded path).

The same stepper, with the train dropped, solves the track under prescribed wheel forces
(``mode="force"``: moving forces, the paper's iteration) or with the wheelset mass kept as an
implicit moving added mass (``mode="added_mass"``: the convergent iteration).

References
----------
.. [1] Wu, Z.; Zhang, N.; Yao, J.; Poliakov, V. Appl. Sci. 2022, 12, 5929.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from ttb.crossing import Crossing
from ttb.errors import InstabilityError
from ttb.model.track_bridge import RailInterpolation
from ttb.solvers._factor import (
    base_factor,
    base_inverse,
    contact_inverse,
    contact_numbering,
    solve_base,
    time_major,
    train_inverse,
)
from ttb.solvers._numpy_loop import run_numpy
from ttb.solvers.coupled import coupled_matrices, damping_lowrank
from ttb.solvers.newmark import newmark_constant

try:  # the compiled time loop (optional: the NumPy loop is the fallback)
    import numba  # noqa: F401

    _HAVE_NUMBA = True
except ImportError:  # pragma: no cover
    _HAVE_NUMBA = False

__all__ = ["Stepper", "coupled_matrices", "run_crossing", "damping_lowrank", "MODES"]

MODES = ("coupled", "added_mass", "force")

# |u| (m or rad) beyond which a state is declared exploding.
_BLOWUP = 10.0
# Track-bridge DOFs from which the compiled loop applies the contact correction through the
# banded factor rather than rows of the dense base inverse (viaducts; the paper's model keeps
# the dense rows, and its arithmetic).
_BANDED_CORRECTION_DOFS = 1000


def _row_ranges(A: NDArray) -> tuple[NDArray, NDArray]:
    """First and one-past-last column of the non-zeros of every row of ``A`` (0, 0: none)."""
    if A.size == 0:
        return np.zeros(A.shape[0], np.int64), np.zeros(A.shape[0], np.int64)
    nz = A != 0.0
    lo = np.where(nz.any(axis=1), np.argmax(nz, axis=1), 0)
    hi = np.where(nz.any(axis=1), A.shape[1] - np.argmax(nz[:, ::-1], axis=1), 0)
    return lo.astype(np.int64), hi.astype(np.int64)


class Stepper:
    """Woodbury Newmark stepper on a constant base (see module docstring).

    Parameters
    ----------
    prob : Crossing
    mode : {"coupled", "added_mass", "force"}
        ``"coupled"``: train and track together (needs the train matrices). ``"added_mass"``:
        track only, wheelset mass with its convective terms implicit, the rest of the wheel
        force given. ``"force"``: track only, wheel forces given.
    """

    def __init__(self, prob: Crossing, mode: str = "coupled",
                 interp: RailInterpolation | None = None) -> None:
        if mode not in MODES:
            raise ValueError(f"mode={mode!r} must be one of {', '.join(map(repr, MODES))}")
        if mode == "coupled" and prob.Mt is None:
            raise ValueError("mode='coupled' needs the train matrices (Mt, Ct, Kt, T)")
        self.prob = prob
        self.mode = mode
        p = prob
        dt, be, ga = p.dt, p.beta, p.gamma
        self.coupled = mode == "coupled"
        n_tb = p.n_tb
        n_t = p.n_t if self.coupled else 0
        self.n_tb, self.n_t = n_tb, n_t
        self.dummy = n_tb  # index of an always-zero slot in the state vector
        n = n_tb + 1 + n_t
        self.n = n
        # constant base: S0 = blockdiag(S_tb, 1, S_t); its inverse G = S0^-1 is dense only
        # for small models (the compiled loop then corrects through rows of G)
        S_tb = sp.csr_matrix(p.M + ga * dt * p.C + be * dt**2 * p.K)
        base = base_factor(S_tb)  # S_tb = U^T U, banded (the same for every speed: cached)
        self._base = base
        self._ut, self._rdiag, self._ks = base.ut, base.rdiag, base.ks
        self._cb = base.cb
        self.dense = n_tb < _BANDED_CORRECTION_DOFS
        Gb = base_inverse(base) if self.dense else None
        self._lr = None
        lr = damping_lowrank(p)
        if lr is not None:
            # S_tb = S_b + U E U^T (E = gamma dt D): Woodbury, S_tb^-1 = S_b^-1 - Y H Y^T with
            # Y = S_b^-1 U and H = E (I + U^T Y E)^-1, precomputed once
            rows, U, D = (np.ascontiguousarray(a) for a in lr)
            E = ga * dt * D
            if Gb is not None:
                Y = np.ascontiguousarray(Gb[:, rows] @ U)
            else:
                Uf = np.zeros((n_tb, U.shape[1]))
                Uf[rows] = U
                Y = solve_base(base, Uf)
            H = E @ np.linalg.inv(np.eye(D.shape[0]) + (U.T @ Y[rows]) @ E)
            H = 0.5 * (H + H.T)
            self._lr = (rows.astype(np.int64), U, D, Y, H)
        self.Gt = (train_inverse(p.Mt, p.Ct, p.Kt, dt, be, ga) if n_t
                   else np.zeros((0, 0)))
        self._G = self._GT = self._win = None
        if self.dense:
            self._dense_inverse(Gb)
        Cs = [sp.csr_matrix(p.C), sp.csr_matrix((1, 1))]
        Ks = [sp.csr_matrix(p.K), sp.csr_matrix((1, 1))]
        if n_t:
            Cs.append(sp.csr_matrix(p.Ct))
            Ks.append(sp.csr_matrix(p.Kt))
        self.CK = sp.hstack([sp.block_diag(Cs), sp.block_diag(Ks)], format="csr")
        # wheels on the rail: slots (fixed count m per step)
        # (n_w, nt[, 4]) for the compiled loop: the crossing's own (computed once per crossing)
        self._interp = p.interp if interp is None else interp
        on = self._interp.on_rail
        counts = on.sum(axis=0)
        self.m = max(1, int(counts.max()))
        first = np.where(counts > 0, np.argmax(on, axis=0), 0)
        self.first = first
        self.on = on
        if n_t:
            self.trows, self.tw = p.train_columns()
            self.trows = self.trows + n_tb + 1
            zirf = (p.per_wheel("k_1")[:, None] * p.z_ir + p.per_wheel("c_1")[:, None] * p.zd_ir)
            self.f_t = np.ascontiguousarray((sp.csr_matrix(p.T) @ zirf).T)  # (nt, n_t)
        self.n_T = self.trows.shape[1] if n_t else 0
        self.ent = 4 + self.n_T
        self._mw, self._c1, self._k1 = (p.per_wheel(k_) for k_ in ("m_w", "c_1", "k_1"))
        bd = p.bridge_dofs
        self.record = np.zeros(0, np.int64) if bd is None else np.asarray(bd, dtype=np.int64)

    def _dense_inverse(self, Gb: NDArray | None = None) -> NDArray:
        """The dense ``G = S0^-1`` (n x n): built at set-up for small models, on demand (the
        NumPy reference loop) for large ones."""
        if self._G is None:
            n_tb, n = self.n_tb, self.n
            G = np.zeros((n, n))
            G[:n_tb, :n_tb] = base_inverse(self._base) if Gb is None else Gb
            if self._lr is not None:
                Y, H = self._lr[3:]
                G[:n_tb, :n_tb] -= Y @ H @ Y.T
            G[n_tb + 1:, n_tb + 1:] = self.Gt
            self._G = G
        return self._G

    @property
    def G(self) -> NDArray:
        """Dense base inverse ``S0^-1`` (n x n; formed on first use for large models)."""
        return self._dense_inverse()

    @property
    def GT(self) -> NDArray:
        if self._GT is None:
            self._GT = np.ascontiguousarray(self.G.T)
        return self._GT

    def contact_window(self) -> tuple[NDArray, NDArray, int]:
        """``Gc, cidx, cw``: the track-bridge block of ``S0^-1`` between the DOFs that can be
        under wheels at the same step (:func:`ttb.solvers._factor.contact_inverse`): what the
        capacitance reads. ``cidx`` (n,) numbers the contact DOFs (-1: none); ``cw`` is the
        widest spread of those numbers under the wheels of one step."""
        if self._win is None:
            it = self._interp
            used, cidx, cw = contact_numbering(it.dofs, self.on[..., None] & (it.dofs >= 0),
                                               self.n)
            if used.size == 0:
                Gc = np.zeros((1, 1))
            elif self.dense:
                Gc = contact_inverse(self._base, used, cw, G=self.G[:self.n_tb, :self.n_tb])
            else:
                Gc = contact_inverse(self._base, used, cw,
                                     lowrank=None if self._lr is None else self._lr[3:])
            self._win = (np.ascontiguousarray(Gc), cidx, cw)
        return self._win

    def _lowrank_args(self) -> tuple[NDArray, ...]:
        """``rows, U, D, Y, H`` of the constant low-rank damping term (empty: none)."""
        if self._lr is None:
            return (np.zeros(0, np.int64), np.zeros((0, 0)), np.zeros((0, 0)),
                    np.zeros((self.n_tb, 0)), np.zeros((0, 0)))
        return self._lr

    # ------------------------------------------------------------------ time loop
    def run(
        self,
        forces: NDArray | None = None,
        u0: NDArray | None = None,
        v0: NDArray | None = None,
        record_kinematics: bool = False,
        store_all: bool = False,
        progress: Callable[[float], None] | None = None,
        engine: str = "auto",
    ) -> dict[str, Any]:
        """Integrate over ``prob.t``.

        Parameters
        ----------
        forces : (n_w, nt), modes "force"/"added_mass"
            Given wheel forces on the rail (N): the whole force in ``"force"`` mode; in
            ``"added_mass"`` mode everything except ``-m_w`` times the rail part of ``z_w''``
            (so it must contain ``W - m_w z_ir'' +`` the suspension force).
        u0, v0 : initial state ``[u_tb, u_t]`` (default rest).
        record_kinematics : record the rail displacement, velocity and acceleration under each
            wheel (convective terms included) for every step, ``out["kin"]`` (3, n_w, nt).
        store_all : keep the whole state history (memory 3 n nt).
        engine : {"auto", "numba", "numpy"}
            ``"numba"``: the compiled loop of :mod:`ttb.solvers._kernel` (banded Cholesky
            base solve, contact terms formed inline); ``"numpy"``: the vectorised-chunk loop
            of :mod:`ttb.solvers._numpy_loop` (reference, same arithmetic up to round-off).
            ``"auto"``: numba if importable.

        Returns
        -------
        dict with probe histories ``u, v, a`` (nt, n_probe_dofs) at ``probe_dofs``,
        ``forces`` (n_w, nt) contact forces of wheels on the rail (0 elsewhere), ``on``
        (n_w, nt), ``train`` (3, nt, n_t) train states, ``all``, ``kin``.
        """
        p = self.prob
        nt = p.t.size
        n, n_tb, n_t = self.n, self.n_tb, self.n_t
        if self.mode != "coupled":
            if forces is None or forces.shape != (p.n_w, nt):
                raise ValueError(f"forces must have shape ({p.n_w}, {nt}) in mode {self.mode!r}")
        X = np.zeros((3, n))  # rows u, v, a
        tr = slice(n_tb + 1, n)
        if u0 is not None:
            X[0, :n_tb] = u0[:n_tb]
            X[0, tr] = u0[n_tb:n_tb + n_t]
        if v0 is not None:
            X[1, :n_tb] = v0[:n_tb]
            X[1, tr] = v0[n_tb:n_tb + n_t]
        X[2] = self._initial_acceleration(X, forces)
        if engine not in ("auto", "numba", "numpy"):
            raise ValueError(f"engine={engine!r} must be 'auto', 'numba' or 'numpy'")
        if engine == "auto":
            engine = "numba" if _HAVE_NUMBA else "numpy"
        if engine == "numba":
            return self._run_numba(X, forces, record_kinematics, store_all, progress)
        return run_numpy(self, X, forces, record_kinematics, store_all, progress)

    def _links_time_major(self) -> tuple[NDArray, ...]:
        """``on, dofs, N, N_x, N_xx`` in the compiled loop's time-major layout, made once per
        stepper (an iteration runs the same stepper many times)."""
        if getattr(self, "_links_tm", None) is None:
            it = self._interp
            self._links_tm = (time_major(self.on), time_major(it.dofs, np.int64),
                              time_major(it.N), time_major(it.N_x), time_major(it.N_xx))
        return self._links_tm

    def _run_numba(self, X: NDArray, forces: NDArray | None, record_kinematics: bool,
                   store_all: bool, progress: Callable[[float], None] | None
                   ) -> dict[str, Any]:
        from ttb.solvers._kernel import run_kernel

        p = self.prob
        nt = p.t.size
        n, n_tb, n_t = self.n, self.n_tb, self.n_t
        zero = np.zeros(p.n_w)
        if self.mode == "coupled":
            mw_i, c1_i, k1_i = self._mw, self._c1, self._k1
        elif self.mode == "added_mass":
            mw_i, c1_i, k1_i = self._mw, zero, zero
        else:
            mw_i = c1_i = k1_i = zero
        implicit = bool(np.any(mw_i != 0.0) or np.any(c1_i != 0.0) or np.any(k1_i != 0.0))
        t0 = n_tb + 1
        Gt = np.ascontiguousarray(self.Gt)
        if implicit:
            Gc, cidx, cw = self.contact_window()
        else:  # no capacitance: nothing reads the window
            Gc, cidx, cw = np.zeros((1, 1)), np.full(n, -1, dtype=np.int64), 0
        f_t = self.f_t if n_t else np.zeros((nt, 0))
        if self.mode == "coupled":
            bias0 = (p.W[:, None] - self._mw[:, None] * p.zdd_ir - self._c1[:, None] * p.zd_ir
                     - self._k1[:, None] * p.z_ir)
        else:
            bias0 = forces
        bias0 = np.where(self.on.T, bias0.T, 0.0).T
        trows = self.trows if n_t else np.zeros((p.n_w, 0), dtype=np.int64)
        tw = self.tw if n_t else np.zeros((p.n_w, 0))
        pd_all = self._probe_dofs()
        rec = np.zeros((nt, 3, pd_all.size))
        F = np.zeros((nt, p.n_w))
        hist_t = np.zeros((nt, 3, n_t))
        hist_all = np.zeros((nt if store_all else 1, 3, n))
        kin = np.zeros((3, nt if record_kinematics else 1, p.n_w))
        rec[0] = X[:, pd_all]
        hist_t[0] = X[:, t0:]
        hist_all[0] = X
        CK = self.CK
        X = np.ascontiguousarray(X)
        bad = run_kernel(X, nt, p.dt, p.beta, p.gamma, float(p.speed), self.coupled,
                         np.ascontiguousarray(mw_i, dtype=float),
                         np.ascontiguousarray(c1_i, dtype=float),
                         np.ascontiguousarray(k1_i, dtype=float), implicit,
                         CK.indptr.astype(np.int64), CK.indices.astype(np.int64),
                         CK.data.astype(float), self._ut, self._rdiag, self._ks, n_tb, Gt,
                         *_row_ranges(Gt), t0, self.G if self.dense else np.zeros((1, 1)),
                         Gc, cidx, cw,
                         f_t, *self._links_time_major(), time_major(bias0), trows.astype(np.int64),
                         np.ascontiguousarray(tw, dtype=float), self.dummy,
                         pd_all.astype(np.int64), rec, F, hist_t,
                         store_all, hist_all, record_kinematics, kin,
                         not self.dense, *self._lowrank_args())
        if bad >= 0:
            self._check(X, bad)
        if progress is not None:
            progress(1.0)
        if record_kinematics:
            kin = np.where(self.on[None], kin.transpose(0, 2, 1), 0.0)
        else:
            kin = None
        return {"probe_dofs": pd_all, "u": rec[:, 0], "v": rec[:, 1], "a": rec[:, 2],
                "forces": F.T.copy(), "on": self.on, "interp": self._interp,
                "train": hist_t.transpose(1, 0, 2) if n_t else None,
                "all": hist_all.transpose(1, 0, 2) if store_all else None,
                "kin": kin}

    def _probe_dofs(self) -> NDArray[np.int64]:
        """DOFs recorded at every step: the probes' and the bridge deck's."""
        d = [np.asarray(d, dtype=np.int64) for d, _ in self.prob.probes.values()]
        d.append(self.record)
        return np.unique(np.concatenate(d)).astype(np.int64)

    def _initial_acceleration(self, X: NDArray, forces: NDArray | None) -> NDArray:
        p = self.prob
        n_tb = self.n_tb
        if self.coupled:
            M, C, K, f = coupled_matrices(p, 0)
        else:
            sub = Crossing(p.M, p.C, p.K, p.rail_interpolation, p.t, p.speed,
                           p.x_w, p.z_ir, p.zd_ir, p.zdd_ir, p.W,
                           p.m_w if self.mode == "added_mass" else 0.0, 0.0, 0.0,
                           model=p.model)
            M, C, K, f = coupled_matrices(sub, 0)
            it = p.rail_interpolation(p.x_w[:, 0])
            ok = it.dofs >= 0
            f = f.copy()
            np.add.at(f, it.dofs[ok], (it.N * forces[:, :1])[ok])
        u = np.concatenate([X[0, :n_tb], X[0, n_tb + 1:]])
        v = np.concatenate([X[1, :n_tb], X[1, n_tb + 1:]])
        a = spla.spsolve(sp.csc_matrix(M), f - C @ v - K @ u)
        out = np.zeros(self.n)
        out[:n_tb] = a[:n_tb]
        out[n_tb + 1:] = a[n_tb:]
        return out

    def _check(self, X: NDArray, k: int) -> None:
        if not np.all(np.isfinite(X)) or np.max(np.abs(X[0])) > _BLOWUP:
            raise InstabilityError(
                f"time integration blew up by step {k} (t = {self.prob.t[k]:.4f} s): "
                f"max |u| = {np.max(np.abs(X[0])):.3e}, max |a| = {np.max(np.abs(X[2])):.3e}",
                step=k, time=float(self.prob.t[k]), max_u=float(np.max(np.abs(X[0]))),
                max_a=float(np.max(np.abs(X[2]))), mode=self.mode,
                beta=self.prob.beta, gamma=self.prob.gamma, speed=self.prob.speed)


def _train_alone(prob: Crossing, Ft: NDArray, u0: NDArray, engine: str
                 ) -> tuple[NDArray, NDArray, NDArray]:
    """The train on rigid ground under ``Ft`` (n_t, nt) from ``u0`` at rest: ``u, v, a``
    (n_t, nt); the compiled loop (the coupled stepper's arithmetic) or
    :func:`ttb.solvers.newmark.newmark_constant`."""
    if engine == "numpy" or not _HAVE_NUMBA:
        return newmark_constant(prob.Mt, prob.Ct, prob.Kt, Ft, prob.dt, u0=u0, beta=prob.beta,
                                gamma=prob.gamma)
    from ttb.solvers._kernel import newmark_small

    dt, be, ga = prob.dt, prob.beta, prob.gamma
    Mt, Ct, Kt = (sp.csr_matrix(a) for a in (prob.Mt, prob.Ct, prob.Kt))
    U = np.zeros((Ft.shape[1], 3, u0.size))
    U[0, 0] = u0
    U[0, 2] = np.linalg.solve(Mt.toarray(), Ft[:, 0] - Kt @ u0)
    F = np.ascontiguousarray(Ft.T)
    newmark_small(train_inverse(Mt, Ct, Kt, dt, be, ga), Ct.indptr.astype(np.int64),
                  Ct.indices.astype(np.int64), Ct.data.astype(float),
                  Kt.indptr.astype(np.int64), Kt.indices.astype(np.int64),
                  Kt.data.astype(float), F, dt, be, ga, U)
    return U[:, 0].T, U[:, 1].T, U[:, 2].T


def _links_on_the_rail(prob: Crossing) -> RailInterpolation:
    """``prob.interp``, evaluated only over the steps at which a wheel can be on the rail.

    The wheels keep their order along the rail (``x_j = x_front + V t - d_j``) and a point is
    on the rail on one interval of abscissae, so every step with a wheel on the rail lies
    between the front wheel's first and the rear wheel's last; before and after, every link
    is the off-rail one, which is checked to be the same at the first and the last step and
    copied. The result is stored as the crossing's own links (its cached ``interp``).
    Anything else (a parked train, wheels out of order) evaluates every step.
    """
    if "interp" in prob.__dict__:
        return prob.interp
    x = prob.x_w
    nt = x.shape[1]
    jf, jr = int(np.argmax(x[:, 0])), int(np.argmin(x[:, 0]))
    if not (prob.speed > 0 and np.all(x[jf] >= x) and np.all(x >= x[jr]) and nt > 2):
        return prob.interp
    front = prob.rail_interpolation(x[jf]).on_rail
    rear = prob.rail_interpolation(x[jr]).on_rail
    if not (front.any() and rear.any()):
        return prob.interp
    ka, kb = int(np.argmax(front)), nt - int(np.argmax(rear[::-1]))
    ends = prob.rail_interpolation(x[:, [0, nt - 1]])
    if ka < 1 or kb > nt - 1 or ends.on_rail.any() or not all(
            np.array_equal(a[:, 0], a[:, 1]) for a in ends):
        return prob.interp
    mid = prob.rail_interpolation(x[:, ka:kb].T)  # time-major, as the compiled loop reads it
    parts = []
    for a_end, a_mid in zip(ends, mid, strict=True):
        full = np.empty((nt,) + a_mid.shape[1:], dtype=a_mid.dtype)
        full[:ka] = a_end[:, 0]
        full[ka:kb] = a_mid
        full[kb:] = a_end[:, 1]
        parts.append(np.swapaxes(full, 0, 1))  # (n_w, nt[, 4]) views
    out = RailInterpolation(*parts)
    prob.__dict__["interp"] = out  # the value Crossing.interp computes (its cache)
    return out


def run_crossing(prob: Crossing, store_all: bool = False, progress=None,
                 engine: str = "auto", skip_idle: bool = True) -> dict[str, Any]:
    """Monolithic crossing; until the first wheel reaches the rail the track is exactly at rest.

    With ``skip_idle`` the steps before that are integrated for the train alone (on rigid
    ground, Eq. 11 with ``z_w = z_ir``: the same arithmetic as the coupled stepper, whose track
    block stays zero), and the coupled stepper starts from that state: identical results to
    round-off, 20-33 % fewer track steps in a crossing.
    """
    u0 = prob.initial_state()
    it = _links_on_the_rail(prob) if skip_idle and not store_all else prob.interp
    on = it.on_rail
    any_on = on.any(axis=0)
    k0 = int(np.argmax(any_on)) - 1 if any_on.any() else prob.t.size - 1
    if not skip_idle or store_all or k0 < 100 or k0 > prob.t.size - 3:
        return Stepper(prob, "coupled").run(u0=u0, store_all=store_all, progress=progress,
                                            engine=engine)
    n_tb = prob.n_tb
    T = sp.csr_matrix(prob.T)
    sl = slice(0, k0 + 1)
    k1, c1 = prob.k_1, prob.c_1
    if not prob.uniform_wheels:
        k1, c1 = prob.per_wheel("k_1")[:, None], prob.per_wheel("c_1")[:, None]
    Ft = T @ (k1 * prob.z_ir[:, sl] + c1 * prob.zd_ir[:, sl])
    ut, vt, at = _train_alone(prob, Ft, u0[n_tb:], engine)
    p2 = prob.window(k0)
    it2 = RailInterpolation(*(a[:, k0:] for a in it))  # the window's links: a slice
    z = np.zeros(n_tb)
    out = Stepper(p2, "coupled", interp=it2).run(u0=np.concatenate([z, ut[:, -1]]),
                                     v0=np.concatenate([z, vt[:, -1]]), progress=progress,
                                     engine=engine)
    npd = out["u"].shape[1]
    pad = np.zeros((k0, npd))
    full = {"probe_dofs": out["probe_dofs"], "all": None, "kin": None,
            "u": np.vstack([pad, out["u"]]), "v": np.vstack([pad, out["v"]]),
            "a": np.vstack([pad, out["a"]]),
            "forces": np.hstack([np.zeros((prob.n_w, k0)), out["forces"]]), "on": on,
            "interp": it,
            "train": np.concatenate([np.stack([ut.T, vt.T, at.T])[:, :k0], out["train"]],
                                    axis=1)}
    return full
