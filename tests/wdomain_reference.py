"""Shared pieces of the wavelet-domain tests: a random banded test system with moving points,
an independent column-by-column Newmark, the paper's car on its own, and cwt against the
monolithic solution of the same model."""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.sparse as sp

import ttb


def rel(a, b) -> float:
    """Relative L2 difference of ``a`` from ``b``."""
    return float(np.linalg.norm(a - b) / np.linalg.norm(b))


def banded_spd(rng, n: int, bw: int, scale: float, shift: float) -> sp.csr_matrix:
    """``scale B B^T + shift I`` with ``B`` lower banded (half-bandwidth ``bw``), random."""
    B = sp.diags([rng.uniform(0.2, 1.0, n - d) for d in range(bw + 1)],
                 [-d for d in range(bw + 1)], format="csr")
    return (scale * (B @ B.T) + shift * sp.eye(n)).tocsr()


def random_system(rng, n: int = 30):
    """Banded SPD mass, damping and stiffness (half-bandwidths 1, 2-3, 3) of ``n`` DOFs."""
    M = banded_spd(rng, n, 1, 1.0, 1.0)
    K = banded_spd(rng, n, 3, 4e5, 1e5)
    C = (0.2 * M + 1e-4 * K + banded_spd(rng, n, 2, 5.0, 0.0)).tocsr()
    return M, C, K


def moving_points(n: int, n_w: int, nb: int, dof_lo: int = 4):
    """``n_w`` moving points over ``nb`` steps: 4 consecutive DOFs each, some steps off the
    rail (DOF -1), smooth weights ``N, N_x, N_xx``."""
    k = np.arange(nb)
    first = dof_lo + (k[None, :] // 40 + 3 * np.arange(n_w)[:, None]) % (n - dof_lo - 4)
    dofs = first[..., None] + np.arange(4)[None, None, :]
    ph = (k[None, :] % 40) / 40.0
    N = np.stack([1 - ph, ph, 0.3 * ph * (1 - ph), -0.2 * ph * (1 - ph)], -1)
    Nx = np.gradient(N, axis=1) / 0.1
    Nxx = np.gradient(Nx, axis=1) / 0.1
    off = (k[None, :] + 17 * np.arange(n_w)[:, None]) % 90 < 15  # the point off the rail
    z = np.where(off[..., None], 0.0, 1.0)
    return np.where(off[..., None], -1, dofs).astype(np.int64), N * z, Nx * z, Nxx * z


def moving_load_case(n: int, seed: int = 13):
    """Five columns over 150 steps, staggered starts, forcing at DOFs 1 and 20 and three
    moving points with random complex point forces: ``point, Q, fd, F, Fd, start`` (``F`` at
    the DOFs ``fd``, ``Fd`` the same on every DOF)."""
    rng = np.random.default_rng(seed)
    S, nb, n_w = 5, 150, 3
    point = moving_points(n, n_w, nb)

    def rand_c(shape):
        return rng.standard_normal(shape) + 1j * rng.standard_normal(shape)

    Q = rand_c((n_w, S, nb)) * 1e3
    fd = np.array([1, 20])
    F = rand_c((fd.size, S, nb)) * 1e2
    start = np.array([0, 10, 10, 33, 70])
    Fd = np.zeros((n, S, nb), complex)
    np.add.at(Fd, fd, F)
    return point, Q, fd, F, Fd, start


def columnwise_newmark(M, C, K, F, start, dt, beta, gamma, point=None, Q=None, m_w=0.0,
                       V=0.0):
    """Newmark of every column ``F[:, s, :]`` from rest at step ``start[s]`` with dense
    complex solves, a moving mass ``m_w`` at ``point = (dofs, N, N_x, N_xx)`` (speed ``V``)
    in the matrices and the point forces ``Q`` (n_w, S, nb): (3, n, S, nb) ``u, v, a``."""
    M, C, K = (A.toarray() if sp.issparse(A) else np.asarray(A) for A in (M, C, K))
    n, S, nb = M.shape[0], F.shape[1], F.shape[2]
    X = np.zeros((3, n, S, nb), complex)
    for s in range(S):
        u, v, a = (np.zeros(n, complex) for _ in range(3))
        for k in range(start[s], nb):
            Mk, Ck, Kk, f = M.copy(), C.copy(), K.copy(), F[:, s, k].copy()
            if point is not None:
                dofs, N, Nx, Nxx = point
                for j in range(dofs.shape[0]):
                    ok = dofs[j, k] >= 0
                    if not ok.any():
                        continue
                    d = dofs[j, k][ok]
                    n_, nx, nxx = N[j, k][ok], Nx[j, k][ok], Nxx[j, k][ok]
                    Mk[np.ix_(d, d)] += m_w * np.outer(n_, n_)
                    Ck[np.ix_(d, d)] += 2 * V * m_w * np.outer(n_, nx)
                    Kk[np.ix_(d, d)] += V * V * m_w * np.outer(n_, nxx)
                    if Q is not None:
                        f[d] += n_ * Q[j, s, k]
            zu = u + dt * v + (0.5 - beta) * dt**2 * a
            zv = v + (1 - gamma) * dt * a
            a = np.linalg.solve(Mk + gamma * dt * Ck + beta * dt**2 * Kk, f - Ck @ zv - Kk @ zu)
            u = zu + beta * dt**2 * a
            v = zv + gamma * dt * a
            X[:, :, s, k] = u, v, a
    return X


def car(**kw) -> ttb.Car:
    """One of the paper's cars, with parameters changed by ``kw``."""
    return ttb.Car(dataclasses.replace(ttb.VehicleParams(), n_v=1, **kw))


def compare_cwt(model, speed_kmh, xs, vehicles, **cwt):
    """``method="cwt"`` against the monolithic run of the same model: rel. L2 of the deck's
    deflection and acceleration at ``xs``, the bodies of ``vehicles`` and the wheel forces."""
    mono = ttb.simulate(model, speed_kmh)
    r = ttb.simulate(model, speed_kmh, method="cwt", **cwt)
    err = {}
    for x in xs:
        err[f"disp@{x:g}"] = rel(r.bridge_disp(x), mono.bridge_disp(x))
        err[f"acc@{x:g}"] = rel(r.bridge_acc(x), mono.bridge_acc(x))
    for i in vehicles:
        err[f"vehicle{i}"] = rel(r.vehicle_acc(i), mono.vehicle_acc(i))
    err["wheel_force"] = rel(r["wheel_rail_force"], mono["wheel_rail_force"])
    return mono, r, err
