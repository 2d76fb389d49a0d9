"""The wavelet-domain solution (method="cwt") on any model: any chain of spans, with the paper's
track or with the wheels on the deck, under a train of different vehicles.

The exact coupling's fixed point is the monolithic answer up to the lead-in tolerance of the
integration along b (with the residual column the inverse transform is the identity), so the
reference of every test is the monolithic solution of the same model; the per-wheel moving
added mass of the along-b integration is checked against an invariant of its own (two wheels
at one point act as one wheel carrying both masses).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from wdomain_reference import car, compare_cwt, rel

import ttb
from ttb.crossing_model import build_model_crossing
from ttb.solvers.wdomain.along_b import moving_points
from ttb.solvers.wdomain.moving_mass import integrate_moving_mass
from ttb.solvers.wdomain.solve import CwtOptions, solve_cwt

EI, MASS = 1.0e10, 1.2e4
#: a bank that keeps the along-b integration short (lead-in ~11 s at the lowest scale, bump)
BANK = dict(freq_range=(4.0, 60.0))


def _track_model(continuous: bool = False) -> ttb.Model:
    """Two 10 m spans under the paper's track (2 m rail elements, 5 m of approach track on
    either side) and two different cars."""
    span = ttb.Span(length=10.0, EI=EI, mass=MASS, damping=0.02, n_elements=4)
    bridge = ttb.Bridge(spans=[span, span], approach=5.0, continuous=continuous)
    track = dataclasses.replace(ttb.TrackParams(), l_r=30.0, l_re=2.0)
    train = ttb.Train([car(), car(m_c=5.5e4, m_w=1.6e3, k_1=1.4e6, c_1=3.0e4, d_2=7.5, l_v=20.0)])
    return ttb.Model(bridge=bridge, train=train, track=track, irregularity=None,
                     simulation=ttb.SimulationParams(t_after=0.3))


def _deck_model(train: ttb.Train, continuous: bool = True, **sim) -> ttb.Model:
    """Two 10 m spans, the wheels on the deck (no track)."""
    span = ttb.Span(length=10.0, EI=EI, mass=MASS, damping=0.02, n_elements=5)
    return ttb.Model(bridge=ttb.Bridge(spans=[span, span], continuous=continuous), train=train,
                     track=None, irregularity=None,
                     simulation=ttb.SimulationParams(t_after=0.3, **sim))


MIXED = ttb.Train([ttb.SprungMass(mass=1.5e4, stiffness=3e6, damping=2e4, unsprung_mass=1e3),
                   car(), ttb.MovingForce(1e5)], gaps=[2.0, 1.0])


# ------------------------------------------------------------------------------------------
# the paper's track over two spans, two different cars
# ------------------------------------------------------------------------------------------
def test_exact_coupling_on_a_two_span_viaduct_is_the_monolithic_answer():
    model = _track_model()
    assert model.as_params() is None  # the general assembly, not the paper's
    mono, r, err = compare_cwt(model, 300.0, (5.0, 15.0), (0, 1), freq_range=(5.0, 50.0))
    for k, v in err.items():  # measured: 1e-7 to 7e-6
        assert v < 1e-4, (k, v)
    assert r.info["converged"] and r.info["coupling"] == "exact"
    assert rel(r["rail_mid_acc"], mono["rail_mid_acc"]) < 1e-4
    # the second car is heavier: its wheel forces are not the first car's
    F = r["wheel_rail_force"]
    assert F[4:].max() > 1.1 * F[:4].max()
    # the wavelet-domain solution itself is returned as the scalogram
    assert r.scalogram("bridge_midspan_acc").coefs.shape[1] == r.t.size


# ------------------------------------------------------------------------------------------
# the wheels on the deck: a continuous two-span deck under a mixed train
# ------------------------------------------------------------------------------------------
def test_exact_coupling_on_a_deck_under_a_mixed_train_is_the_monolithic_answer():
    model = _deck_model(MIXED)
    mono, r, err = compare_cwt(model, 150.0, (5.0, 15.0), (0, 1), **BANK)
    for k, v in err.items():  # measured: 1e-7 to 7e-6
        assert v < 1e-4, (k, v)
    # the first axle stands on the first support at t = 0 (no lead-in without track)
    assert r.crossing.x_w[0, 0] == 0.0
    with pytest.raises(ValueError, match="vehicle 2 has no body"):
        r.vehicle_acc(2)
    assert np.array_equal(r.vehicle_acc(0), r["car1_acc"])


def test_exact_coupling_under_sprung_masses_only_on_simply_supported_spans():
    # independent one-DOF vehicles: the train's S0 is diagonal (no band at all)
    train = ttb.Train([ttb.SprungMass(mass=2e4, stiffness=2e6, damping=1e4, unsprung_mass=1e3),
                       ttb.SprungMass(mass=1e4, stiffness=1e6)], gaps=5.0)
    mono, r, err = compare_cwt(_deck_model(train, continuous=False), 150.0, (5.0, 15.0), (0, 1),
                            **BANK)
    for k, v in err.items():  # measured: 1e-7 to 4e-6
        assert v < 1e-4, (k, v)


def test_a_smooth_crossing_without_unsprung_mass_converges():
    # the vehicle: no irregularity and no unsprung mass, so the rigid-deck iterate
    # carries the static load only; the change of the wheel force is measured against the
    # first iterate with a dynamic force
    train = ttb.Train([ttb.SprungMass(mass=5000.0, stiffness=1.0e6)])
    mono, r, err = compare_cwt(_deck_model(train, continuous=False), 120.0, (5.0, 15.0), (0,),
                            **BANK)
    h = r.info["residual_history"]
    assert r.info["converged"] and h[0] == pytest.approx(1.0) and h[-1] < 1e-4
    for k, v in err.items():
        assert v < 1e-4, (k, v)


# ------------------------------------------------------------------------------------------
# the per-wheel moving added mass of the along-b integration
# ------------------------------------------------------------------------------------------
def test_per_wheel_added_mass_two_wheels_at_one_point_act_as_one():
    model = _deck_model(ttb.Train([ttb.MovingForce(1e5)]))
    prob = build_model_crossing(model, 100.0, t_end=0.4)
    nb = prob.t.size
    x = 5.0 + prob.speed * (prob.t - 0.2)
    one = moving_points(prob.rail_interpolation, x[None])
    two = tuple(np.concatenate([a, a]) for a in one)
    rng = np.random.default_rng(0)
    Q = (rng.standard_normal((1, 3, nb)) + 1j * rng.standard_normal((1, 3, nb))) * 1e4
    probe = {"mid": prob.probes["bridge_midspan"]}
    kw = dict(probes=probe, V=prob.speed, kinematics=True)
    a = integrate_moving_mass(prob.M, prob.C, prob.K, prob.dt, point=one, point_forces=Q,
                              m_w=3000.0, **kw)
    b = integrate_moving_mass(prob.M, prob.C, prob.K, prob.dt, point=two,
                              point_forces=np.concatenate([0.25 * Q, 0.75 * Q]),
                              m_w=np.array([1000.0, 2000.0]), **kw)
    pa, pb = a["probes"]["mid"], b["probes"]["mid"]
    assert np.abs(pa - pb).max() < 1e-9 * np.abs(pa).max()
    assert np.abs(b["kin"][:, 0] - b["kin"][:, 1]).max() < 1e-12 * np.abs(b["kin"]).max()
    # equal per-wheel masses are the scalar mass, to the last bit
    c = integrate_moving_mass(prob.M, prob.C, prob.K, prob.dt, point=two,
                              point_forces=np.concatenate([Q, Q]), m_w=np.full(2, 1500.0), **kw)
    d = integrate_moving_mass(prob.M, prob.C, prob.K, prob.dt, point=two,
                              point_forces=np.concatenate([Q, Q]), m_w=1500.0, **kw)
    assert np.array_equal(c["probes"]["mid"], d["probes"]["mid"])
    with pytest.raises(ValueError, match="m_w must be finite and >= 0"):
        integrate_moving_mass(prob.M, prob.C, prob.K, prob.dt, point=two, point_forces=Q.repeat(
            2, axis=0), m_w=np.array([1.0, -1.0]), **kw)
    with pytest.raises(ValueError, match=r"m_w must be a number or one per wheel, shape \(2,\)"):
        integrate_moving_mass(prob.M, prob.C, prob.K, prob.dt, point=two, point_forces=Q.repeat(
            2, axis=0), m_w=np.ones(3), **kw)


def test_paper_coupling_on_a_deck_under_a_mixed_train():
    """Eqs. (30)-(33) as written, the per-wheel masses in the moving added mass at x_j(b): with
    the residual column it converges to the monolithic answer within the error of the
    approximation property Eq. (10) (small for this slow train); without it the quasi-static
    deflection is missed."""
    model = _deck_model(MIXED)
    mono = ttb.simulate(model, 150.0)
    r = ttb.simulate(model, 150.0, method="cwt", coupling="paper", residual=True, **BANK)
    assert r.info["coupling"] == "paper" and r.info["converged"]
    assert "moving added mass" in r.info["inertia_treatment"]
    for x in (5.0, 15.0):  # measured: 1e-7 (deflection), 1e-6 (acceleration)
        assert rel(r.bridge_disp(x), mono.bridge_disp(x)) < 1e-4
        assert rel(r.bridge_acc(x), mono.bridge_acc(x)) < 1e-4
    assert rel(r.vehicle_acc(1), mono.vehicle_acc(1)) < 1e-4
    bare = ttb.simulate(model, 150.0, method="cwt", coupling="paper", criterion="paper_energy",
                        **BANK)
    assert rel(bare.bridge_disp(5.0), mono.bridge_disp(5.0)) > 0.3


# ------------------------------------------------------------------------------------------
# what is refused, before any long computation (and what no longer is)
# ------------------------------------------------------------------------------------------
def test_a_wheel_loading_the_rail_at_the_start_is_refused():
    model = _track_model()
    model = dataclasses.replace(model, simulation=dataclasses.replace(model.simulation,
                                                                      lead_in=2.0))
    # the first axle stands on the approach track, 3 m from the rail's start, at t = 0
    with pytest.raises(ValueError, match=r"off the rail at t = 0 .*3\.00 m further back "
                                         r"\(increase simulation.lead_in"):
        ttb.simulate(model, 300.0, method="cwt", **BANK)


def test_general_model_cwt_options_are_validated():
    model = _deck_model(MIXED)
    with pytest.raises(ValueError, match="coupling='approx' must be one of"):
        ttb.simulate(model, 150.0, method="cwt", coupling="approx")
    with pytest.raises(ValueError, match=r"freq_range=\(1\.0, 900\.0\) must satisfy"):
        ttb.simulate(model, 150.0, method="cwt", freq_range=(1.0, 900.0))
    prob = build_model_crossing(_deck_model(ttb.Train([ttb.MovingForce(1e5)])), 150.0)
    with pytest.raises(ValueError, match="needs a train with dynamics"):
        solve_cwt(prob, prob.model, CwtOptions())


def test_modal_deck_damping_is_carried_by_the_along_b_integration():
    # the modal term is low-rank on the banded C: the along-b integration carries it by
    # Woodbury, so the exact coupling is again the monolithic answer with the same damping
    model = dataclasses.replace(_deck_model(MIXED), damping="modal")
    mono, r, err = compare_cwt(model, 150.0, (5.0, 15.0), (0, 1), **BANK)
    for k, v in err.items():  # measured: 1e-8 to 1e-6
        assert v < 1e-4, (k, v)
    # ... and not the Rayleigh-damped one
    ray = ttb.simulate(dataclasses.replace(model, damping="rayleigh"), 150.0)
    assert rel(r.bridge_acc(15.0), ray.bridge_acc(15.0)) > 100 * err["acc@15"]
