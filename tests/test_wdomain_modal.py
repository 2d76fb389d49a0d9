"""The wavelet-domain solution (method="cwt") with the deck's modal damping (damping="modal").

The modal term ``C_l = U D U^T`` is constant and low-rank on the banded ``C``: the track-bridge
stays LTI, so Newmark along b of ``W[F]`` with the whole damping ``C + C_l`` is still ``W`` of
the time-domain Newmark response. The along-b engine carries the term by the Woodbury identity
on its banded factor (and, in the standard form of the step, the history term ``-C_l v~``);
checked here against a column-by-column Newmark with the assembled damping, against the CWT of
the time-domain response of a modally damped track-bridge, and end to end against the
monolithic solution with the same damping.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from wdomain_reference import (
    car,
    columnwise_newmark,
    compare_cwt,
    moving_load_case,
    moving_points,
    random_system,
    rel,
)

import ttb
from ttb.crossing_model import build_model_crossing
from ttb.model.deck import with_lowrank
from ttb.solvers.monolithic import damping_lowrank
from ttb.solvers.newmark import newmark_constant
from ttb.solvers.wdomain.along_b import integrate, make_bank, transform
from ttb.solvers.wdomain.moving_mass import integrate_moving_mass
from ttb.solvers.wdomain.padding import lead_in_steps
from ttb.wavelets import Morlet

DT = 1e-3
EI, MASS = 1.0e10, 1.2e4
BANK = dict(freq_range=(4.0, 60.0))


def _maxrel(a, b) -> float:
    return float(np.abs(a - b).max() / np.abs(b).max())


def _rand_c(rng, shape):
    return rng.standard_normal(shape) + 1j * rng.standard_normal(shape)


# ------------------------------------------------------------------------------------------
# the engine: a random banded system with a low-rank damping term
# ------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def system():
    """n = 30, half-bandwidth 3, and a rank-3 term on 7 scattered rows (positive core)."""
    rng = np.random.default_rng(7)
    M, C, K = random_system(rng)
    rows = np.array([3, 5, 8, 11, 12, 20, 25])
    U = rng.standard_normal((rows.size, 3))
    D = np.diag([30.0, 10.0, 50.0])
    return M, C, K, (rows, U, D)


def _reference(M, C, K, F, start, beta, gamma, point=None, Q=None, m_w=0.0, V=0.0):
    return columnwise_newmark(M, C, K, F, start, DT, beta, gamma, point, Q, m_w, V)


def _dense(M, C, K, lowrank):
    return M.toarray(), with_lowrank(C, lowrank).toarray(), K.toarray()


@pytest.mark.parametrize("beta,gamma", [(0.25, 0.5), (0.3025, 0.6)])
def test_engine_with_the_low_rank_term_equals_columnwise_newmark(system, beta, gamma):
    """Average acceleration takes the incremental form (no damping in its right-hand side, the
    term in the solve only), (0.3025, 0.6) the standard one (also the history ``-C_l v~``)."""
    M, C, K, lr = system
    rng = np.random.default_rng(11)
    n, S, nb = M.shape[0], 9, 140
    fd = np.array([2, 9, 9, 15, 22, 28])
    F = _rand_c(rng, (fd.size, S, nb)) * 1e3
    start = rng.integers(0, 50, S)
    Fd = np.zeros((n, S, nb), complex)
    np.add.at(Fd, fd, F)
    ref = _reference(*_dense(M, C, K, lr), Fd, start, beta, gamma)
    banded = _reference(*_dense(M, C, K, None), Fd, start, beta, gamma)
    w = _rand_c(rng, S)
    idofs = np.array([0, 5, 12, 29])
    probes = {"one": ([12], [1.0]), "two": ([3, 20], [0.5, -2.0])}
    kw = dict(forcing_dofs=fd, forcing=F, probes=probes, icwt_weights=w, icwt_dofs=idofs,
              start=start, damping_lowrank=lr)
    out = integrate(M, C, K, DT, beta, gamma, columns_per_group=1, workers=2, **kw)
    mm = integrate_moving_mass(M, C, K, DT, beta, gamma, **kw)
    for name, (d, wt) in probes.items():
        want = np.einsum("q,rqsk->rsk", np.asarray(wt), ref[:, d])
        assert _maxrel(out["probes"][name], want) < 1e-12, name
        assert _maxrel(mm["probes"][name], want) < 1e-12, name
    assert _maxrel(out["icwt"], np.real(np.einsum("s,rqsk->rqk", w, ref[:, idofs]))) < 1e-12
    # the term is not negligible here: without it the answer is another one
    assert _maxrel(banded[:, 12], ref[:, 12]) > 1e-2


@pytest.mark.parametrize("beta,gamma", [(0.25, 0.5), (0.3025, 0.6)])
@pytest.mark.parametrize("m_w", [0.0, 3.0])
def test_moving_loads_and_moving_mass_with_the_low_rank_term(system, beta, gamma, m_w):
    """The point forces ``N^T Q`` (m_w = 0) and the moving added mass, whose capacitance
    matrices and second solve are then those of the whole ``S`` (two Woodbury steps)."""
    M, C, K, lr = system
    n, V = M.shape[0], 40.0
    point, Q, fd, F, Fd, start = moving_load_case(n)
    nb = Fd.shape[2]
    ref = _reference(*_dense(M, C, K, lr), Fd, start, beta, gamma, point=point, Q=Q,
                     m_w=m_w, V=V)
    out = integrate_moving_mass(M, C, K, DT, beta, gamma, forcing_dofs=fd, forcing=F,
                                point=point, point_forces=Q, kinematics=True, m_w=m_w, V=V,
                                start=start, probes={"p": ([7], [1.0])}, damping_lowrank=lr)
    assert _maxrel(out["probes"]["p"], ref[:, 7]) < 1e-11
    dofs, N, Nx, Nxx = point
    D = np.maximum(dofs, 0)
    kt = np.arange(nb)[None, :, None]
    g = [np.where((dofs >= 0)[..., None], np.moveaxis(ref[c], 1, 2)[D, kt], 0.0)
         for c in range(3)]  # (n_w, nb, 4, S)
    Nv, Nxv, Nxxv = (a[..., None] for a in (N, Nx, Nxx))
    z = [(Nv * g[0]).sum(2), (Nv * g[1] + V * Nxv * g[0]).sum(2),
         (Nv * g[2] + 2 * V * Nxv * g[1] + V**2 * Nxxv * g[0]).sum(2)]
    for c in range(3):
        assert _maxrel(out["kin"][c], z[c].transpose(0, 2, 1)) < 1e-11, c


def test_a_zero_low_rank_term_is_the_banded_path_to_the_last_bit(system):
    """``D = 0``: the Woodbury steps and the history term add exact zeros."""
    M, C, K, (rows, U, D) = system
    rng = np.random.default_rng(17)
    n, S, nb, n_w = M.shape[0], 6, 120, 2
    fd = np.array([4, 17])
    F = _rand_c(rng, (fd.size, S, nb))
    point = moving_points(n, n_w, nb)
    Q = _rand_c(rng, (n_w, S, nb))
    w = _rand_c(rng, S)
    zero = (rows, U, np.zeros_like(D))
    for beta, gamma in ((0.25, 0.5), (0.3025, 0.6)):
        kw = dict(forcing_dofs=fd, forcing=F, probes={"p": ([7, 21], [1.0, 0.5])},
                  icwt_weights=w, icwt_dofs=np.array([3, 11]))
        a, b = (integrate(M, C, K, DT, beta, gamma, damping_lowrank=x, **kw)
                for x in (None, zero))
        assert np.array_equal(a["probes"]["p"], b["probes"]["p"])
        assert np.array_equal(a["icwt"], b["icwt"])
        for m_w in (0.0, 2.0):
            a, b = (integrate_moving_mass(M, C, K, DT, beta, gamma, point=point,
                                          point_forces=Q, m_w=m_w, V=30.0, kinematics=True,
                                          damping_lowrank=x, **kw) for x in (None, zero))
            assert np.array_equal(a["probes"]["p"], b["probes"]["p"]), (beta, m_w)
            assert np.array_equal(a["kin"], b["kin"]), (beta, m_w)
            assert np.array_equal(a["icwt"], b["icwt"]), (beta, m_w)


def test_bad_low_rank_term_is_refused(system):
    M, C, K, (rows, U, D) = system
    F = np.ones((1, 2, 10), complex)
    kw = dict(forcing_dofs=[3], forcing=F)
    with pytest.raises(ValueError, match=r"damping_lowrank must be \(rows \(k,\), U \(k, r\)"):
        integrate(M, C, K, DT, damping_lowrank=(rows, U[:-1], D), **kw)
    with pytest.raises(ValueError, match=r"damping_lowrank rows must be distinct DOFs in "
                                         r"\[0, 30\)"):
        integrate(M, C, K, DT, damping_lowrank=(rows + 10, U, D), **kw)
    with pytest.raises(ValueError, match="damping_lowrank D must be symmetric"):
        integrate(M, C, K, DT, damping_lowrank=(rows, U, D + np.triu(np.ones_like(D), 1)), **kw)


# ------------------------------------------------------------------------------------------
# the identity the engine rests on, on a modally damped track-bridge
# ------------------------------------------------------------------------------------------
def _span(length=10.0, n_el=4):
    return ttb.Span(length=length, EI=EI, mass=MASS, damping=0.02, n_elements=n_el)


def _track_model() -> ttb.Model:
    """Two simply supported 10 m spans under the paper's track, two different cars."""
    bridge = ttb.Bridge(spans=[_span(), _span()], approach=5.0)
    track = dataclasses.replace(ttb.TrackParams(), l_r=30.0, l_re=2.0)
    train = ttb.Train([car(), car(m_c=5.5e4, m_w=1.6e3, k_1=1.4e6, c_1=3.0e4, d_2=7.5,
                                    l_v=20.0)])
    return ttb.Model(bridge=bridge, train=train, track=track, irregularity=None,
                     simulation=ttb.SimulationParams(t_after=0.3), damping="modal")


def _deck_model(train: ttb.Train) -> ttb.Model:
    """Two simply supported 10 m spans, the wheels on the deck (no track)."""
    return ttb.Model(bridge=ttb.Bridge(spans=[_span(n_el=5), _span(n_el=5)]), train=train,
                     track=None, irregularity=None,
                     simulation=ttb.SimulationParams(t_after=0.3), damping="modal")


MIXED = ttb.Train([ttb.SprungMass(mass=1.5e4, stiffness=3e6, damping=2e4, unsprung_mass=1e3),
                   car(), ttb.MovingForce(1e5)], gaps=[2.0, 1.0])


def test_newmark_along_b_with_modal_damping_is_the_cwt_of_the_newmark_response():
    """A force on the rail over the first span; the deck's mid-span response. Morlet bank,
    lead-in to 1e-9 of the envelope: the two sides agree to that level."""
    prob = build_model_crossing(_track_model(), 300.0)
    lr = damping_lowrank(prob)
    assert lr is not None and lr[1].shape[1] >= 2
    M, C, K, dt = prob.M, prob.C, prob.K, prob.dt
    n, nt = M.shape[0], 800
    rng = np.random.default_rng(1)
    d_in = prob.model.probe("rail_mid")[0][:1]
    f = np.zeros(nt)
    f[100:600] = rng.standard_normal(500) * np.hanning(500) * 1e4
    wav = Morlet()
    bank = make_bank(1 / dt, (5.0, 80.0), voices_per_octave=4, wavelet=wav)
    lead = lead_in_steps(wav, bank.scales, dt, 1e-9)
    L = int(lead.max())
    Fw = transform(f[None], bank, L, L)
    Ft = np.zeros((n, L + nt + L))
    Ft[d_in[0], L:L + nt] = f
    u = newmark_constant(M, with_lowrank(C, lr), K, Ft, dt)[0]
    pd, pw = prob.probes["bridge_midspan"]
    y = pw @ u[pd]
    ref = transform(y[None, L:], bank, L, 0)[0][:, :L + nt]
    start = np.append(L - lead, 0)
    kw = dict(forcing_dofs=d_in, forcing=Fw, probes={"bm": (pd, pw)}, start=start,
              record_from=L, icwt_weights=bank.weights, icwt_dofs=pd)
    out = integrate(M, C, K, dt, damping_lowrank=lr, **kw)
    U = out["probes"]["bm"][0]
    assert _maxrel(U, ref[:, L:]) < 1e-8
    # scales + residual column: the inverse transform is the identity
    assert _maxrel(pw @ out["icwt"][0][:, L:], y[L:L + nt]) < 1e-8
    # the modal term matters at this level: the banded C alone is another system
    banded = integrate(M, C, K, dt, **kw)["probes"]["bm"][0]
    assert _maxrel(banded, ref[:, L:]) > 1e3 * _maxrel(U, ref[:, L:])


# ------------------------------------------------------------------------------------------
# end to end: method="cwt" with damping="modal" is the monolithic answer with that damping
# ------------------------------------------------------------------------------------------
def test_exact_coupling_on_a_modally_damped_viaduct_under_the_track():
    model = _track_model()
    mono, r, err = compare_cwt(model, 300.0, (5.0, 15.0), (0, 1), freq_range=(5.0, 50.0))
    for k, v in err.items():  # measured: 5e-8 to 3e-6
        assert v < 1e-5, (k, v)
    assert r.info["converged"] and r.info["coupling"] == "exact"
    ray = ttb.simulate(dataclasses.replace(model, damping="rayleigh"), 300.0)
    assert rel(ray.bridge_acc(5.0), mono.bridge_acc(5.0)) > 100 * err["acc@5"]


def test_exact_coupling_on_a_modally_damped_deck_under_a_mixed_train():
    model = _deck_model(MIXED)
    mono, r, err = compare_cwt(model, 150.0, (5.0, 15.0), (0, 1), **BANK)
    for k, v in err.items():  # measured: 8e-9 to 6e-7
        assert v < 1e-5, (k, v)
    ray = ttb.simulate(dataclasses.replace(model, damping="rayleigh"), 150.0)
    assert rel(ray.bridge_acc(5.0), mono.bridge_acc(5.0)) > 100 * err["acc@5"]


def test_paper_coupling_on_a_modally_damped_deck():
    """The moving added mass at x_j(b) on the modally damped deck (Woodbury on both terms):
    with the residual column the paper coupling converges to the monolithic answer within the
    error of Eq. (10), as with Rayleigh damping."""
    model = _deck_model(MIXED)
    mono = ttb.simulate(model, 150.0)
    r = ttb.simulate(model, 150.0, method="cwt", coupling="paper", residual=True, **BANK)
    assert r.info["converged"] and "moving added mass" in r.info["inertia_treatment"]
    for x in (5.0, 15.0):  # measured: 1e-6 (acceleration)
        assert rel(r.bridge_disp(x), mono.bridge_disp(x)) < 1e-4
        assert rel(r.bridge_acc(x), mono.bridge_acc(x)) < 1e-4
    assert rel(r.vehicle_acc(1), mono.vehicle_acc(1)) < 1e-4
