"""The compiled along-b engine (ttb.solvers.wdomain._kernel) against an independent column-by-column
NumPy Newmark, and the output options of integrate / integrate_moving_mass."""

from __future__ import annotations

import numpy as np
import pytest
from wdomain_reference import (
    columnwise_newmark,
    moving_load_case,
    moving_points,
    random_system,
)

from ttb.errors import InstabilityError
from ttb.solvers.wdomain._kernel import lane_width
from ttb.solvers.wdomain.along_b import integrate
from ttb.solvers.wdomain.moving_mass import integrate_moving_mass

DT, BETA, GAMMA = 1e-3, 0.25, 0.5


@pytest.fixture(scope="module")
def system():
    """Random banded SPD system, n = 30, half-bandwidth 3 (mass, damping, stiffness)."""
    return random_system(np.random.default_rng(7))


def _rand_c(rng, shape):
    return rng.standard_normal(shape) + 1j * rng.standard_normal(shape)


def _points(rng, n, n_w, nb, dof_lo=4):
    return moving_points(n, n_w, nb, dof_lo)


def _reference(M, C, K, F, start, point=None, Q=None, m_w=0.0, V=0.0, beta=BETA, gamma=GAMMA):
    return columnwise_newmark(M, C, K, F, start, DT, beta, gamma, point, Q, m_w, V)


def _rel(a, b):
    return np.max(np.abs(a - b)) / np.max(np.abs(b))


@pytest.fixture(scope="module")
def case(system):
    """19 columns (lanes 38 -> one 32-lane chunk and a 4-lane chunk per block, or 20 lanes ->
    a padded 32-lane chunk in each of two blocks), staggered starts, forcing at 6 DOFs."""
    M, C, K = system
    rng = np.random.default_rng(11)
    n, S, nb = M.shape[0], 19, 160
    fd = np.array([2, 9, 9, 15, 22, 28])  # DOF 9 twice: both rows add
    F = _rand_c(rng, (fd.size, S, nb)) * 1e3
    start = rng.integers(0, 60, S)
    start[3] = nb  # a column that never starts
    Fd = np.zeros((n, S, nb), complex)
    np.add.at(Fd, fd, F)
    ref = _reference(M, C, K, Fd, start)
    return M, C, K, fd, F, start, ref


@pytest.mark.parametrize("workers,beta,gamma", [(1, BETA, GAMMA), (2, BETA, GAMMA),
                                                (3, BETA, GAMMA), (2, 0.3025, 0.6)])
def test_engine_equals_columnwise_newmark(case, workers, beta, gamma):
    """Average acceleration takes the incremental form, (0.3025, 0.6) the standard one."""
    M, C, K, fd, F, start, ref = case
    if beta != BETA:
        Fd = np.zeros((M.shape[0],) + F.shape[1:], complex)
        np.add.at(Fd, fd, F)
        ref = _reference(M, C, K, Fd, start, beta=beta, gamma=gamma)
    S = F.shape[1]
    rng = np.random.default_rng(12)
    w = _rand_c(rng, S)
    idofs = np.array([0, 5, 9, 29])
    probes = {"one": ([9], [1.0]), "two": ([3, 17], [0.5, -2.0])}
    rec0 = 40
    out = integrate_moving_mass(M, C, K, DT, beta, gamma, forcing_dofs=fd, forcing=F,
                                probes=probes, icwt_weights=w, icwt_dofs=idofs, start=start,
                                record_from=rec0, workers=workers)
    for name, (d, wt) in probes.items():
        want = np.einsum("q,rqsk->rsk", np.asarray(wt), ref[:, d])[..., rec0:]
        assert _rel(out["probes"][name], want) <= 1e-12, name
    icwt = np.real(np.einsum("s,rqsk->rqk", w, ref[:, idofs]))
    assert _rel(out["icwt"], icwt) <= 1e-12
    # columns are zero before their start (and the one that never starts stays zero)
    P = out["probes"]["one"]
    for s in range(S):
        assert np.all(P[:, s, : max(0, start[s] - rec0)] == 0)
    # integrate (LTI entry point) with exact per-column starts: the same engine
    lti = integrate(M, C, K, DT, beta, gamma, forcing_dofs=fd, forcing=F, probes=probes,
                    icwt_weights=w, icwt_dofs=idofs, start=start, record_from=rec0,
                    columns_per_group=1, workers=workers)
    assert _rel(lti["icwt"], icwt) <= 1e-12
    assert _rel(lti["probes"]["two"], out["probes"]["two"]) <= 1e-13


def test_group_start_of_integrate(case):
    """integrate starts every column at the earliest start of its group of columns_per_group."""
    M, C, K, fd, F, start, _ = case
    kw = dict(forcing_dofs=fd, forcing=F, probes={"p": ([9], [1.0])})
    grouped = integrate(M, C, K, DT, BETA, GAMMA, start=start, columns_per_group=4, **kw)
    g = np.minimum.reduceat(start, np.arange(0, start.size, 4))[np.arange(start.size) // 4]
    exact = integrate(M, C, K, DT, BETA, GAMMA, start=g, columns_per_group=1, **kw)
    assert np.array_equal(grouped["probes"]["p"], exact["probes"]["p"])


def test_moving_loads_and_moving_mass_equal_reference(system):
    M, C, K = system
    n = M.shape[0]
    point, Q, fd, F, Fd, start = moving_load_case(n)
    nb = Fd.shape[2]
    V, m_w = 40.0, 3.0
    for mass in (0.0, m_w):
        ref = _reference(M, C, K, Fd, start, point=point, Q=Q, m_w=mass, V=V)
        out = integrate_moving_mass(M, C, K, DT, BETA, GAMMA, forcing_dofs=fd, forcing=F,
                                    point=point, point_forces=Q, kinematics=True, m_w=mass,
                                    V=V, start=start, probes={"p": ([7], [1.0])}, workers=2)
        assert _rel(out["probes"]["p"], ref[:, 7]) <= 1e-11, mass
        dofs, N, Nx, Nxx = point
        D = np.maximum(dofs, 0)
        kt = np.arange(nb)[None, :, None]
        g = [np.where((dofs >= 0)[..., None], x[D, kt], 0.0) for x in
             (np.moveaxis(ref[c], 1, 2) for c in range(3))]  # (n_w, nb, 4, S)
        Nv, Nxv, Nxxv = (a[..., None] for a in (N, Nx, Nxx))
        z = [(Nv * g[0]).sum(2), (Nv * g[1] + V * Nxv * g[0]).sum(2),
             (Nv * g[2] + 2 * V * Nxv * g[1] + V**2 * Nxxv * g[0]).sum(2)]
        for c in range(3):
            assert _rel(out["kin"][c], z[c].transpose(0, 2, 1)) <= 1e-11, (mass, c)
    lti = integrate(M, C, K, DT, BETA, GAMMA, forcing_dofs=fd, forcing=F, point=point,
                    point_forces=Q, kinematics=True, V=V, start=start, columns_per_group=1)
    ref0 = integrate_moving_mass(M, C, K, DT, BETA, GAMMA, forcing_dofs=fd, forcing=F,
                                 point=point, point_forces=Q, kinematics=True, V=V, start=start)
    assert _rel(lti["kin"], ref0["kin"]) <= 1e-13


def test_kinematics_options(system):
    M, C, K = system
    rng = np.random.default_rng(14)
    n, S, nb, n_w = M.shape[0], 6, 120, 3
    point = _points(rng, n, n_w, nb)
    Q = _rand_c(rng, (n_w, S, nb)) * 1e3
    w = _rand_c(rng, S)
    kw = dict(point=point, point_forces=Q, m_w=2.0, V=30.0, record_from=20, icwt_weights=w,
              icwt_dofs=[3], start=np.arange(S) * 7)
    full = integrate_moving_mass(M, C, K, DT, BETA, GAMMA, kinematics=True, **kw)
    kin = full["kin"]
    assert kin.shape == (3, n_w, S, nb - 20) and kin.dtype == np.complex128
    part = integrate_moving_mass(M, C, K, DT, BETA, GAMMA, kinematics=True, kin_icwt=True,
                                 kin_components=(2, 0), kin_dtype=np.complex64,
                                 contact=full["contact"], **kw)
    assert part["kin"].shape == (2, n_w, S, nb - 20) and part["kin"].dtype == np.complex64
    assert np.array_equal(part["kin"][0], kin[2].astype(np.complex64))
    assert np.array_equal(part["kin"][1], kin[0].astype(np.complex64))
    # the streamed inverse transform of the kinematics is the ICWT of the stored complex128 kin
    want = np.real(np.einsum("s,cjsk->cjk", w, kin))
    assert part["kin_icwt"].shape == (3, n_w, nb - 20)
    assert _rel(part["kin_icwt"], want) <= 1e-13
    only = integrate_moving_mass(M, C, K, DT, BETA, GAMMA, kin_icwt=True, **kw)
    assert only["kin"] is None and np.array_equal(only["kin_icwt"], part["kin_icwt"])
    assert np.all(only["kin_icwt"][:, (point[0] < 0).all(-1)[:, 20:]] == 0)  # off the rail
    lti = integrate(M, C, K, DT, BETA, GAMMA, point=point, point_forces=Q, V=30.0,
                    kinematics=True, kin_components=(1,), kin_icwt=True, icwt_weights=w,
                    icwt_dofs=[3], record_from=20, start=kw["start"], columns_per_group=1)
    ref = integrate_moving_mass(M, C, K, DT, BETA, GAMMA, **dict(kw, m_w=0.0),
                                kinematics=True)
    assert np.array_equal(lti["kin"][0], ref["kin"][1])
    assert _rel(lti["kin_icwt"], np.real(np.einsum("s,cjsk->cjk", w, ref["kin"]))) <= 1e-13
    for bad, msg in (((), r"kin_components"), ((0, 0), r"kin_components"), ((3,), r"kin_comp")):
        with pytest.raises(ValueError, match=msg):
            integrate_moving_mass(M, C, K, DT, kinematics=True, kin_components=bad, **kw)
    with pytest.raises(ValueError, match=r"kin_dtype"):
        integrate_moving_mass(M, C, K, DT, kinematics=True, kin_dtype=np.float64, **kw)
    with pytest.raises(ValueError, match=r"kin_icwt=True needs icwt_weights"):
        integrate_moving_mass(M, C, K, DT, point=point, point_forces=Q, kin_icwt=True)


def test_complex64_inputs(system):
    """complex64 forcing is read as is: the same as complex128 holding the same values,
    within single precision of the complex128 original."""
    M, C, K = system
    rng = np.random.default_rng(15)
    n, S, nb, n_w = M.shape[0], 4, 100, 2
    point = _points(rng, n, n_w, nb)
    fd = np.array([4, 11])
    F = _rand_c(rng, (fd.size, S, nb)) * 1e3
    Q = _rand_c(rng, (n_w, S, nb)) * 1e3
    kw = dict(forcing_dofs=fd, point=point, probes={"p": ([11], [1.0])}, m_w=1.0, V=10.0,
              kinematics=True)
    F32, Q32 = F.astype(np.complex64), Q.astype(np.complex64)
    single = integrate_moving_mass(M, C, K, DT, forcing=F32, point_forces=Q32, **kw)
    same = integrate_moving_mass(M, C, K, DT, forcing=F32.astype(complex),
                                 point_forces=Q32.astype(complex), **kw)
    double = integrate_moving_mass(M, C, K, DT, forcing=F, point_forces=Q, **kw)
    assert np.array_equal(single["probes"]["p"], same["probes"]["p"])
    assert np.array_equal(single["kin"], same["kin"])
    assert 0 < _rel(single["probes"]["p"], double["probes"]["p"]) <= 1e-6
    lti32 = integrate(M, C, K, DT, forcing_dofs=fd, forcing=F32, probes={"p": ([11], [1.0])})
    lti64 = integrate(M, C, K, DT, forcing_dofs=fd, forcing=F32.astype(complex),
                      probes={"p": ([11], [1.0])})
    assert np.array_equal(lti32["probes"]["p"], lti64["probes"]["p"])
    bad = F32.copy()
    bad[1, 2, 50] = np.nan
    with pytest.raises(ValueError, match=r"forcing must be finite"):
        integrate_moving_mass(M, C, K, DT, forcing=bad, point_forces=Q32, **kw)


def test_contact_reuse_and_tail(system):
    M, C, K = system
    rng = np.random.default_rng(16)
    n, S, nb, n_w, cut = M.shape[0], 3, 120, 3, 30
    point = _points(rng, n, n_w, nb)
    Q = _rand_c(rng, (n_w, S, nb)) * 1e3
    kw = dict(m_w=2.0, V=20.0, kinematics=True, probes={"p": ([5], [1.0])})
    first = integrate_moving_mass(M, C, K, DT, point=point, point_forces=Q, **kw)
    again = integrate_moving_mass(M, C, K, DT, point=point, point_forces=Q,
                                  contact=first["contact"], **kw)
    assert np.array_equal(first["kin"], again["kin"])
    tail_pt = tuple(a[:, cut:] for a in point)
    fresh = integrate_moving_mass(M, C, K, DT, point=tail_pt, point_forces=Q[:, :, cut:], **kw)
    reused = integrate_moving_mass(M, C, K, DT, point=tail_pt, point_forces=Q[:, :, cut:],
                                   contact=first["contact"].tail(nb - cut), **kw)
    assert np.array_equal(fresh["kin"], reused["kin"])
    with pytest.raises(ValueError, match=r"contact does not match"):
        integrate_moving_mass(M, C, K, DT, point=point, point_forces=Q,
                              contact=first["contact"], **dict(kw, V=21.0))


def test_instability_names_step_and_column(system):
    M, C, K = system
    F = np.zeros((1, 3, 200), complex)
    F[0, 1, 40:] = 1e30  # |U| ~ 1e25 > 1e20 (the threshold of integrate_moving_mass)
    with pytest.raises(InstabilityError, match=r"blew up at step") as exc:
        integrate_moving_mass(M, C, K, DT, forcing_dofs=[3], forcing=F)
    assert exc.value.diagnostics["column"] == 1 and 40 <= exc.value.diagnostics["step"] < 200
    G = np.zeros((1, 3, 200), complex)
    G[0, 2, 10:] = np.inf
    with pytest.raises(ValueError, match=r"forcing must be finite"):
        integrate(M, C, K, DT, forcing_dofs=[3], forcing=G)
    # explicit Newmark (beta = 0) far above its stability limit (omega dt ~ 14 > 2)
    with pytest.raises(InstabilityError, match=r"blew up in column 0 at step") as exc:
        integrate(M, C, K, 10 * DT, 0.0, 0.5, forcing_dofs=[3],
                  forcing=np.full((1, 1, 400), 1e5, complex))
    assert exc.value.diagnostics["step"] < 400


def test_lane_width():
    assert [lane_width(x) for x in (2, 4, 6, 10, 18, 26, 34, 64, 66)] == \
        [4, 4, 8, 16, 32, 32, 36, 64, 68]
