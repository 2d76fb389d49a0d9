"""Any bridge and any train: closed forms and limits of the general crossing model.

Every reference is derived here: the modal series of a simply supported beam under moving
forces (each mode integrated in closed form), the limits of a sprung mass (stiffness to zero:
moving force; to infinity: moving mass), the energy balance of an undamped crossing, the
independence of simply supported spans, the frequencies of a two-span continuous beam, and the
paper's case through both entry points.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.optimize
import scipy.sparse as sp

import ttb
from ttb.crossing_model import build_model_crossing
from ttb.model.train_file import load_train, train_from_dict
from ttb.params import G
from ttb.solvers.monolithic import run_crossing
from ttb.sweep import cache_key

EI, MASS, L = 1.0e10, 1.2e4, 20.0


def _model(spans, train, dt=1e-3, t_after=0.5, continuous=False, **kw):
    return ttb.Model(bridge=ttb.Bridge(spans=spans, continuous=continuous), train=train,
                     track=None, irregularity=None,
                     simulation=ttb.SimulationParams(dt=dt, t_after=t_after), **kw)


# ------------------------------------------------------------------------------------------
# The example, verbatim
# ------------------------------------------------------------------------------------------
def test_example_runs_verbatim():
    span = ttb.Span(length=20.0, EI=1.0e10, mass=1.2e4, damping=0.01)
    bridge = ttb.Bridge(spans=[span, span, span])
    train = ttb.Train([ttb.SprungMass(mass=5000.0, stiffness=1.0e6)])
    model = ttb.Model(bridge=bridge, train=train, track=None, irregularity=None)
    r = ttb.simulate(model, speed_kmh=120.0)
    d, a, b = r.bridge_disp(x=30.0), r.bridge_acc(x=30.0), r.vehicle_acc(0)
    assert d.shape == a.shape == b.shape == r.t.shape
    assert r.t[0] == 0.0 and np.all(np.isfinite(d)) and np.all(np.isfinite(b))
    # the static deflection of the middle span under the vehicle's weight, P L^3 / (48 EI)
    P = 5000.0 * G
    assert 0.8 < d.max() / (P * 20.0**3 / (48 * 1.0e10)) < 1.3
    # the wheel stands at the bridge's start at t = 0: the wheel force starts at the weight
    assert r.wheel_force(0)[0] == pytest.approx(P)


# ------------------------------------------------------------------------------------------
# Moving forces against the modal series
# ------------------------------------------------------------------------------------------
def _mode_response(t, A, Om, w, z, t_on, t_off):
    """q'' + 2 z w q' + w^2 q = A sin(Om (t - t_on)) on [t_on, t_off], at rest before; exact."""
    wd = w * math.sqrt(1 - z * z)
    D = (w * w - Om * Om) ** 2 + (2 * z * w * Om) ** 2
    q = np.zeros_like(t)
    qd = np.zeros_like(t)
    s = t - t_on
    on = (s >= 0) & (t <= t_off)

    def forced(s):
        qp = A * ((w * w - Om * Om) * np.sin(Om * s) - 2 * z * w * Om * np.cos(Om * s)) / D
        qpd = A * Om * ((w * w - Om * Om) * np.cos(Om * s) + 2 * z * w * Om * np.sin(Om * s)) / D
        C1 = A * 2 * z * w * Om / D
        C2 = (z * w * C1 - A * (w * w - Om * Om) * Om / D) / wd
        e = np.exp(-z * w * s)
        qh = e * (C1 * np.cos(wd * s) + C2 * np.sin(wd * s))
        qhd = e * ((-z * w * C1 + wd * C2) * np.cos(wd * s) + (-z * w * C2 - wd * C1)
                   * np.sin(wd * s))
        return qp + qh, qpd + qhd

    q[on], qd[on] = forced(s[on])
    q1, v1 = forced(np.array([t_off - t_on]))
    after = t > t_off
    sa = t[after] - t_off
    e = np.exp(-z * w * sa)
    q[after] = e * (q1 * np.cos(wd * sa) + (v1 + z * w * q1) / wd * np.sin(wd * sa))
    return q


def _series(t, x, V, positions, loads, zeta_of, n_modes=15):
    """Deflection at x of a simply supported span under forces at V t - a_k (Fryba)."""
    w_out = np.zeros_like(t)
    for n in range(1, n_modes + 1):
        wn = (n * math.pi / L) ** 2 * math.sqrt(EI / MASS)
        Om = n * math.pi * V / L
        for a, P in zip(positions, loads, strict=True):
            t_on = a / V
            q = _mode_response(t, 2 * P / (MASS * L), Om, wn, zeta_of(wn), t_on, t_on + L / V)
            w_out += q * math.sin(n * math.pi * x / L)
    return w_out


def _rayleigh_zeta(r):
    alpha, beta = r.crossing.model.rayleigh[0]
    return lambda w: alpha / (2 * w) + beta * w / 2


@pytest.mark.parametrize("case", ["below", "resonance"])
def test_moving_forces_match_fryba_series(case):
    span = ttb.Span(length=L, EI=EI, mass=MASS, damping=0.02, n_elements=20)
    f1 = math.pi / (2 * L**2) * math.sqrt(EI / MASS)
    if case == "below":
        positions, loads = np.array([0.0]), np.array([1.0e5])
        V = 25.0
    else:  # ten equal forces d apart: resonance of mode 1 at V = f1 d
        d = 8.0
        positions, loads = np.arange(10) * d, np.full(10, 1.0e5)
        V = f1 * d
    train = ttb.Train.from_axles(positions, loads)
    r = ttb.simulate(_model([span], train, dt=2.5e-4), speed_kmh=V * 3.6)
    ref = _series(r.t, L / 2, V, positions, loads, _rayleigh_zeta(r))
    fe = r.bridge_disp(L / 2)
    assert np.max(np.abs(fe - ref)) < 5e-3 * np.max(np.abs(ref))
    assert np.allclose(r["bridge_midspan_disp"], fe, rtol=0, atol=1e-12 * np.abs(fe).max())
    # a quarter of the span: Hermite interpolation between nodes, not the nearest node
    fe_q = r.bridge_disp(L / 4 + 0.3)
    ref_q = _series(r.t, L / 4 + 0.3, V, positions, loads, _rayleigh_zeta(r))
    assert np.max(np.abs(fe_q - ref_q)) < 5e-3 * np.max(np.abs(ref_q))
    if case == "resonance":  # the free vibration left behind: far above that off resonance
        V_off = 0.75 * V
        t_off = np.arange(0.0, (positions[-1] + L) / V_off + 0.5, 2.5e-4)
        off = _series(t_off, L / 2, V_off, positions, loads, _rayleigh_zeta(r))
        left = np.abs(ref[r.t > (positions[-1] + L) / V]).max()
        assert left > 3 * np.abs(off[t_off > (positions[-1] + L) / V_off]).max()


# ------------------------------------------------------------------------------------------
# Sprung mass: limits and energy
# ------------------------------------------------------------------------------------------
SPAN = ttb.Span(length=L, EI=EI, mass=MASS, damping=0.0, n_elements=16)
V_SM = 30.0


def _deck(train, **kw):
    return ttb.simulate(_model([SPAN], train, **kw), speed_kmh=V_SM * 3.6).bridge_disp(L / 2)


def test_sprung_mass_soft_limit_is_the_moving_force():
    m = 2.0e4
    soft = _deck(ttb.Train([ttb.SprungMass(mass=m, stiffness=1e-3)]))
    force = _deck(ttb.Train([ttb.MovingForce(m * G)]))
    assert np.max(np.abs(soft - force)) < 1e-6 * np.max(np.abs(force))


def test_sprung_mass_stiff_limit_is_the_moving_mass():
    m = 2.0e4
    stiff = _deck(ttb.Train([ttb.SprungMass(mass=m, stiffness=1e12)]))
    # the moving mass: all of it unsprung (following the deck), a negligible body on top
    mass = _deck(ttb.Train([ttb.SprungMass(mass=1e-6 * m, stiffness=1.0, unsprung_mass=m)]))
    force = _deck(ttb.Train([ttb.MovingForce(m * G)]))
    scale = np.max(np.abs(mass))
    assert np.max(np.abs(stiff - mass)) < 2e-3 * scale
    assert np.max(np.abs(mass - force)) > 1e-2 * scale  # the inertia matters here


def test_undamped_crossing_energy_balance():
    """E = T + U_deck + U_spring; dE/dt = W z_w' - F V N_x u (z_w = N(V t) u, F = W + k (z_b
    - z_w)): the work of gravity on the wheel and of the contact force along the slope."""
    m, k = 2.0e4, 5.0e6
    model = _model([SPAN], ttb.Train([ttb.SprungMass(mass=m, stiffness=k)]), dt=2e-4)
    prob = build_model_crossing(model, V_SM * 3.6)
    out = run_crossing(prob)
    cols = np.searchsorted(out["probe_dofs"], prob.bridge_dofs)
    u, v = out["u"][:, cols], out["v"][:, cols]  # (nt, n)
    zb, zbd = out["train"][0][:, 0], out["train"][1][:, 0]
    it = prob.interp
    Nu = np.where(it.dofs[0] >= 0, it.N[0], 0.0)
    Nx = np.where(it.dofs[0] >= 0, it.N_x[0], 0.0)
    g = np.where(it.dofs[0] >= 0, it.dofs[0], 0)
    uw = np.take_along_axis(u, g, axis=1)
    zw = (Nu * uw).sum(1)
    slope = (Nx * uw).sum(1)
    M, K = prob.M, prob.K
    E = (0.5 * np.einsum("ti,ti->t", v, (M @ v.T).T) + 0.5 * np.einsum("ti,ti->t", u, (K @ u.T).T)
         + 0.5 * m * zbd**2 + 0.5 * k * (zb - zw) ** 2)
    W = prob.W[0]
    F = W + k * (zb - zw)
    p = F * prob.speed * slope
    work = np.concatenate([[0.0], np.cumsum(0.5 * (p[1:] + p[:-1]) * prob.dt)])
    balance = E - W * zw + work
    scale = np.max(np.abs(W * zw))
    assert np.max(np.abs(balance - balance[0])) < 2e-3 * scale
    assert np.max(np.abs(E - W * zw - (E - W * zw)[0])) > 1e-2 * scale  # the slope work counts


# ------------------------------------------------------------------------------------------
# Chains of spans
# ------------------------------------------------------------------------------------------
def test_independent_spans_answer_span_by_span():
    span = ttb.Span(length=L, EI=EI, mass=MASS, damping=0.02, n_elements=10)
    train = ttb.Train.from_axles([0.0, 3.0, 17.0, 20.0], 1.2e5)
    V = 20.0  # L / V = 1 s, a whole number of steps
    r = ttb.simulate(_model([span] * 3, train), speed_kmh=V * 3.6)
    shift = int(round(L / V / 1e-3))
    d1 = r.bridge_disp(L / 2)
    scale = np.abs(d1).max()
    for k in (1, 2):
        dk = r.bridge_disp(L / 2 + k * L)
        assert np.all(np.abs(dk[: k * shift]) < 1e-12 * scale)  # at rest before the entry
        n = r.t.size - k * shift
        assert np.max(np.abs(dk[k * shift:] - d1[:n])) < 1e-9 * scale
        a1, ak = r.bridge_acc(L / 2), r.bridge_acc(L / 2 + k * L)
        assert np.max(np.abs(ak[k * shift:] - a1[:n])) < 1e-8 * np.abs(a1).max()


def _clamped_pinned_lambda():
    return scipy.optimize.brentq(lambda x: math.tan(x) - math.tanh(x), 3.5, 4.5)


def test_two_continuous_spans_frequency_ratio_and_convergence():
    lam = _clamped_pinned_lambda()
    ratio = (lam / math.pi) ** 2
    assert ratio == pytest.approx(1.562, abs=5e-4)
    errs = []
    f_exact = [math.pi / (2 * L**2) * math.sqrt(EI / MASS) * q for q in (1.0, ratio)]
    for n_el in (2, 4, 8):
        span = ttb.Span(length=L, EI=EI, mass=MASS, damping=0.01, n_elements=n_el)
        f = ttb.bridge_frequencies(ttb.Bridge(spans=[span, span], continuous=True), 2).fe
        errs.append([abs(f[i] / f_exact[i] - 1) for i in range(2)])
    errs = np.array(errs)
    assert errs[-1].max() < 1e-4
    order = np.log2(errs[:-1] / errs[1:])
    assert np.all((order > 3.5) & (order < 4.6))  # the cubic Hermite element: h^4


def test_continuous_deck_crossing_is_continuous_over_the_pier():
    span = ttb.Span(length=L, EI=EI, mass=MASS, damping=0.02, n_elements=10)
    train = ttb.Train([ttb.SprungMass(mass=2e4, stiffness=2e6)])
    r = ttb.simulate(_model([span, span], train, continuous=True), speed_kmh=90.0)
    left, right = r.bridge_disp(L - 1e-6), r.bridge_disp(L + 1e-6)
    assert np.max(np.abs(left)) < 1e-9 and np.max(np.abs(right)) < 1e-9  # the pier
    # a load on span 1 lifts span 2 (hogging over the pier), unlike simply supported spans
    k_mid = np.argmax(r.bridge_disp(L / 2))
    assert r.bridge_disp(1.5 * L)[k_mid] < 0


# ------------------------------------------------------------------------------------------
# Any train through the same stepper
# ------------------------------------------------------------------------------------------
def test_mixed_train_compiled_and_numpy_loops_agree():
    span = ttb.Span(length=L, EI=EI, mass=MASS, damping=0.02, n_elements=10)
    car = ttb.Car(dataclasses.replace(ttb.VehicleParams(), n_v=1))
    train = ttb.Train([ttb.SprungMass(mass=1.5e4, stiffness=3e6, damping=2e4,
                                      unsprung_mass=1.0e3), car, ttb.MovingForce(1e5)],
                      gaps=[2.0, 1.0])
    model = _model([span, span], train)
    a = ttb.simulate(model, speed_kmh=150.0, engine="numba")
    b = ttb.simulate(model, speed_kmh=150.0, engine="numpy")
    for name in ("bridge_midspan_acc", "wheel_rail_force"):
        assert np.allclose(a[name], b[name], rtol=0, atol=1e-9 * np.abs(a[name]).max())
    assert np.allclose(a.vehicle_acc(1), b.vehicle_acc(1), atol=1e-9)
    with pytest.raises(ValueError, match="vehicle 2 has no body"):
        a.vehicle_acc(2)
    assert a.wheel_force(5).shape == a.t.shape  # wheels 0 (sprung), 1-4 (car), 5 (force)


def test_general_path_reproduces_the_paper_path():
    """Eight paper cars with vanishing gaps take the general assembly (per-wheel arrays, the
    train system of any vehicles); the paper's model takes the Params assembly."""
    p = ttb.as_published_parameters()
    paper = ttb.paper_model(p)
    train = ttb.Train(paper.train.vehicles, gaps=1e-300)
    general = dataclasses.replace(paper, train=train)
    assert general.as_params() is None and paper.as_params() is not None
    kw = dict(speed_kmh=300.0, t_end=3.0)
    a, b = ttb.simulate(general, **kw), ttb.simulate(paper, **kw)
    for name in ("bridge_midspan_acc", "rail_mid_acc", "car1_acc"):
        assert np.allclose(a[name], b[name], rtol=0, atol=1e-8 * np.abs(b[name]).max())


def test_paper_model_is_the_paper_case_bit_for_bit():
    kw = dict(speed_kmh=350.0, t_end=3.0)
    a = ttb.simulate(ttb.paper_model(), **kw)
    b = ttb.simulate(ttb.as_published_parameters(), **kw)
    assert ttb.paper_model().as_params() == ttb.as_published_parameters()
    for name in b.names:
        assert np.array_equal(a[name], b[name]), name
    # the named signals are aliases of the general probes
    assert np.array_equal(a.bridge_disp(16.0), a["bridge_midspan_disp"]) or np.allclose(
        a.bridge_disp(16.0), a["bridge_midspan_disp"], rtol=1e-13, atol=0)
    assert np.array_equal(a.vehicle_acc(0), a["car1_acc"])
    assert np.array_equal(a.wheel_force(3), a["wheel_rail_force"][3])


def test_declared_rail_and_sleeper_probes():
    m = dataclasses.replace(ttb.paper_model(), rail_probes=(16.0, 5.0), sleeper_probes=(16.0,))
    r = ttb.simulate(m, speed_kmh=300.0, t_end=2.5)
    assert np.array_equal(r.rail_acc(16.0), r["rail_mid_acc"])
    assert np.array_equal(r.sleeper_acc(16.0), r["sleeper_mid_acc"])
    assert r.rail_disp(5.0).shape == r.t.shape
    with pytest.raises(ValueError, match="not a declared rail probe"):
        r.rail_acc(7.0)


# ------------------------------------------------------------------------------------------
# Bad input: clear errors before any computation
# ------------------------------------------------------------------------------------------
def test_bad_input_names_the_parameter():
    with pytest.raises(ValueError, match="Span.length"):
        ttb.Span(length=0.0, EI=EI, mass=MASS, damping=0.01)
    with pytest.raises(ValueError, match="Train.vehicles"):
        ttb.Train([])
    with pytest.raises(ValueError, match=r"Train.gaps\[0\]"):
        ttb.Train([ttb.SprungMass(1e4, 1e6), ttb.SprungMass(1e4, 1e6)], gaps=[-1.0])
    with pytest.raises(TypeError, match="Model.bridge"):
        ttb.Model(bridge=SPAN, train=ttb.Train([ttb.MovingForce(1.0)]))
    with pytest.raises(ValueError, match="rail_probes"):
        dataclasses.replace(ttb.paper_model(), rail_probes=(500.0,))
    with pytest.raises(ValueError, match="track.l_r"):
        dataclasses.replace(ttb.paper_model(), bridge=ttb.Bridge(spans=[SPAN], approach=32.0))
    r = ttb.simulate(_model([SPAN], ttb.Train([ttb.MovingForce(1e5)]), t_after=0.0),
                     speed_kmh=200.0)
    with pytest.raises(ValueError, match=r"x=21\.0 m must lie on the bridge"):
        r.bridge_disp(21.0)
    with pytest.raises(ValueError, match=r"Model.damping='viscous' must be one of"):
        dataclasses.replace(_model([SPAN, SPAN], ttb.Train([ttb.SprungMass(1e4, 1e6)])),
                            damping="viscous")


def test_deck_matrices_are_banded_and_symmetric():
    span = ttb.Span(length=25.0, EI=EI, mass=MASS, damping=0.02)
    deck = build_model_crossing(_model([span] * 4, ttb.Train([ttb.MovingForce(1.0)])), 100.0)
    for A in (deck.M, deck.C, deck.K):
        coo = sp.coo_matrix(A)
        assert np.max(np.abs(coo.row - coo.col)) <= 3
        assert abs(A - A.T).max() <= 1e-9 * abs(A).max()


# ------------------------------------------------------------------------------------------
# The paper's track over any chain of spans
# ------------------------------------------------------------------------------------------
def test_track_viaduct_of_one_span_is_the_paper_track_bridge():
    from ttb.model.track_bridge import build_track_bridge
    from ttb.model.track_viaduct import build_track_viaduct

    p = ttb.as_published_parameters()
    m = ttb.paper_model(p)
    v, t = build_track_viaduct(m.bridge, m.track), build_track_bridge(p)
    for k in "MCK":
        A, B = getattr(v, k), getattr(t, k)
        assert abs(A - B).max() <= 1e-11 * abs(B).max(), k
    assert v.bandwidth == t.bandwidth


def test_track_over_two_spans_runs_and_the_second_span_answers_later():
    p = ttb.as_published_parameters()
    span = ttb.Span(length=32.0, EI=p.bridge.EI_b, mass=p.bridge.m_b_per_length, damping=0.03,
                    n_elements=10)
    bridge = ttb.Bridge(spans=[span, span], approach=32.0)
    car = ttb.Car(dataclasses.replace(p.vehicle, n_v=1))
    model = ttb.Model(bridge=bridge, train=ttb.Train([car, car]),
                      track=dataclasses.replace(p.track, l_r=128.0), irregularity=None,
                      simulation=p.simulation, rail_probes=(48.0,))
    r = ttb.simulate(model, speed_kmh=300.0)
    d1, d2 = r.bridge_disp(16.0), r.bridge_disp(48.0)
    V = 300.0 / 3.6
    t_in = (model.lead_in + 32.0) / V  # the first axle reaches span 2
    assert np.abs(d2[r.t < t_in - 0.3]).max() < 0.05 * np.abs(d2).max()
    assert np.abs(d1).max() == pytest.approx(np.abs(d2).max(), rel=0.2)
    assert np.all(np.isfinite(r.rail_acc(48.0)))


def test_iteration_converges_to_the_monolithic_answer_on_any_model():
    span = ttb.Span(length=L, EI=EI, mass=MASS, damping=0.02, n_elements=10)
    train = ttb.Train([ttb.SprungMass(mass=2e4, stiffness=2e6, damping=1e4, unsprung_mass=1e3),
                       ttb.SprungMass(mass=1e4, stiffness=1e6)], gaps=5.0)
    model = _model([span, span], train)
    a = ttb.simulate(model, speed_kmh=150.0)
    b = ttb.simulate(model, speed_kmh=150.0, method="iteration", tol=1e-10)
    assert b.info["iterations"] > 1
    for x in (L / 2, 1.5 * L):
        ref = a.bridge_acc(x)
        assert np.max(np.abs(b.bridge_acc(x) - ref)) < 1e-6 * np.abs(ref).max()
    assert np.max(np.abs(b.vehicle_acc(1) - a.vehicle_acc(1))) < 1e-6 * np.abs(
        a.vehicle_acc(1)).max()


def test_command_line_bridge_and_train_files(tmp_path, capsys):
    from ttb.cli import main

    (tmp_path / "bridge.toml").write_text(
        "[[span]]\nlength = 20.0\nEI = 1.0e10\nmass = 12000.0\ndamping = 0.01\n"
        "[[span]]\nlength = 20.0\nEI = 1.0e10\nmass = 12000.0\ndamping = 0.01\n")
    (tmp_path / "train.json").write_text(
        '{"vehicle": [{"type": "sprung_mass", "mass": 5000.0, "stiffness": 1.0e6},'
        ' {"type": "moving_force", "load": 1.0e5, "gap": 5.0}]}')
    out = tmp_path / "r.npz"
    argv = ["simulate", "--bridge", str(tmp_path / "bridge.toml"), "--train",
            str(tmp_path / "train.json"), "--no-track", "--speed", "150", "--no-progress",
            "--t-end", "0.5", "--out", str(out)]
    assert main(argv) == 0
    assert "no track" in capsys.readouterr().out
    data = np.load(out)
    assert data["wheel_rail_force"].shape[0] == 2
    train = load_train(tmp_path / "train.json")
    assert train.n_axles == 2 and train.gaps == (5.0,)
    with pytest.raises(SystemExit):
        main(argv[:-2] + ["--bridge", str(tmp_path / "missing.toml")])
    with pytest.raises(ValueError, match=r"vehicle\[0\].type='boat'"):
        train_from_dict({"vehicle": [{"type": "boat"}]})


def test_banded_contact_correction_equals_the_dense_rows(monkeypatch):
    from ttb.solvers import monolithic

    span = ttb.Span(length=L, EI=EI, mass=MASS, damping=0.02, n_elements=10)
    car = ttb.Car(dataclasses.replace(ttb.VehicleParams(), n_v=1))
    prob = build_model_crossing(_model([span, span], ttb.Train([car, car])), 200.0)
    outs = []
    for threshold in (10**9, 0):  # dense rows of the base inverse / the banded factor
        monkeypatch.setattr(monolithic, "_BANDED_CORRECTION_DOFS", threshold)
        outs.append(run_crossing(prob, engine="numba"))
    for key in ("a", "forces"):
        a, b = outs[0][key], outs[1][key]
        assert np.allclose(a, b, rtol=0, atol=1e-10 * np.abs(a).max()), key


def test_sweep_runs_any_model():
    span = ttb.Span(length=L, EI=EI, mass=MASS, damping=0.01, n_elements=10)
    m = _model([span, span], ttb.Train([ttb.SprungMass(5000.0, 1e6)] * 3, gaps=10.0))
    s = ttb.sweep(m, [100.0, 150.0], jobs=1, keep=["bridge_midspan_acc"])
    r = ttb.simulate(m, 150.0)
    assert np.array_equal(s.result(150.0)["bridge_midspan_acc"], r["bridge_midspan_acc"])
    assert cache_key(m, 150.0) != cache_key(
        dataclasses.replace(m, train=ttb.Train([ttb.SprungMass(5000.0, 1e6)])), 150.0)


@pytest.mark.parametrize("damping", ["rayleigh", "stiffness"])
def test_deck_damping_is_realised_as_documented(damping):
    import scipy.linalg

    from ttb.model.deck import DeckModel

    zeta = 0.02
    span = ttb.Span(length=L, EI=EI, mass=MASS, damping=zeta, n_elements=12)
    deck = DeckModel(ttb.Bridge(spans=[span, span]), damping)
    w2, phi = scipy.linalg.eigh(deck.K.toarray(), deck.M.toarray())
    w = np.sqrt(w2[:8])
    z = np.einsum("ik,ik->k", phi[:, :8], deck.C @ phi[:, :8]) / (2 * w)
    # two independent equal spans: modes come in pairs; mode 1 and the next distinct one
    assert z[0] == pytest.approx(zeta, rel=1e-9) and z[1] == pytest.approx(zeta, rel=1e-9)
    if damping == "rayleigh":
        assert z[2] == pytest.approx(zeta, rel=1e-6)  # the second distinct frequency
        assert np.all(z[4:] > zeta)
    else:
        assert np.allclose(z, zeta * w / w[0], rtol=1e-9)  # proportional to the frequency
    with pytest.raises(ValueError, match="Model.damping"):
        _model([span], ttb.Train([ttb.MovingForce(1.0)]), damping="viscous")
