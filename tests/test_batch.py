"""Batched irregularity realisations: column s of one time loop is a separate run with seed s.

The coupled model is linear in the irregularity (no loss of contact), so the realisations are
extra right-hand sides of one Woodbury stepper; a batch must reproduce separate runs to
round-off, signal by signal, for the paper's model and for any other (several spans,
different vehicles, with or without track).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import ttb
from ttb.crossing import build_crossing
from ttb.simulate import simulate_batch
from ttb.solvers.batch import BLOCK, probe_history, run_batch, series_from_histories

P = ttb.as_published_parameters()


def _assert_same(r, ref, names, tol=1e-9):
    assert r.t.shape == ref.t.shape
    for name in names:
        scale = np.abs(ref[name]).max()
        np.testing.assert_allclose(r[name], ref[name], rtol=0, atol=tol * scale, err_msg=name)


@pytest.fixture(scope="module")
def batch():
    return simulate_batch(P, 350.0, seeds=[0, 7, 123], t_end=3.5)


@pytest.mark.parametrize("index, seed", [(0, 0), (1, 7), (2, 123)])
def test_batched_realisation_equals_a_separate_run(batch, index, seed):
    r = batch[index]
    ref = ttb.simulate(P, 350.0, seed=seed, t_end=3.5)
    assert r.info["seed"] == seed and r.options.seed == seed
    assert r.names == ref.names
    _assert_same(r, ref, ref.names)
    np.testing.assert_allclose(r.vehicle_acc(3), ref.vehicle_acc(3), rtol=0,
                               atol=1e-9 * np.abs(ref.vehicle_acc(3)).max())
    skip = ("batch", "wall_time", "memory_estimate")
    assert {k: v for k, v in r.info.items() if k not in skip} == \
        {k: v for k, v in ref.info.items() if k not in skip}


def test_realisations_differ(batch):
    a = [r["bridge_midspan_acc"] for r in batch]
    assert np.abs(a[0] - a[1]).max() > 1e-3 * np.abs(a[0]).max()


def test_substeps_and_blocks_of_any_size():
    # one full block and a padded one; substeps sample the output grid
    seeds = list(range(BLOCK + 1))
    rs = simulate_batch(P, 350.0, seeds=seeds, t_end=2.5, substeps=2)
    for s in (0, BLOCK - 1, BLOCK):
        ref = ttb.simulate(P, 350.0, seed=s, t_end=2.5, substeps=2)
        _assert_same(rs[s], ref, ("bridge_midspan_acc", "car1_acc", "wheel_rail_force"))
    # the blocks integrated by one thread or side by side: the same arithmetic
    one = simulate_batch(P, 350.0, seeds=seeds, t_end=2.5, substeps=2, threads=1)
    for name in ("bridge_midspan_acc", "car1_acc", "wheel_rail_force", "rail_mid_acc"):
        for s in (0, BLOCK):
            assert np.array_equal(one[s][name], rs[s][name]), name
    assert np.array_equal(one[BLOCK].vehicle_acc(0), rs[BLOCK].vehicle_acc(0))
    with pytest.raises(ValueError, match="threads=0"):
        simulate_batch(P, 350.0, seeds=[0], threads=0)


def _general_model(track: bool) -> ttb.Model:
    p = ttb.as_published_parameters()
    span = ttb.Span(length=24.0, EI=p.bridge.EI_b, mass=p.bridge.m_b_per_length,
                    damping=0.02, n_elements=8)
    coach = ttb.SprungMass(mass=1.5e4, stiffness=3e6, damping=2e4, unsprung_mass=1.2e3)
    power = ttb.SprungMass(mass=2.4e4, stiffness=5e6, damping=4e4, unsprung_mass=2.0e3)
    vehicles = [power, coach]
    if track:  # a car: columns of T with two entries, next to the sprung masses' one
        vehicles.append(ttb.Car(dataclasses.replace(p.vehicle, n_v=1)))
    return ttb.Model(bridge=ttb.Bridge(spans=[span, span], approach=24.0),
                     train=ttb.Train(vehicles, gaps=3.0),
                     track=dataclasses.replace(p.track, l_r=96.0) if track else None,
                     irregularity=p.irregularity, simulation=p.simulation,
                     rail_probes=(30.0,) if track else ())


@pytest.mark.parametrize("track", [False, True])
def test_any_model_batched_equals_separate_runs(track):
    model = _general_model(track)
    assert model.as_params() is None
    rs = simulate_batch(model, 160.0, seeds=[3, 11])
    for r, seed in zip(rs, (3, 11), strict=True):
        ref = ttb.simulate(model, 160.0, seed=seed)
        assert r.names == ref.names
        _assert_same(r, ref, ref.names)
        np.testing.assert_allclose(r.vehicle_acc(1), ref.vehicle_acc(1), rtol=0,
                                   atol=1e-9 * np.abs(ref.vehicle_acc(1)).max())
    assert np.abs(rs[0]["bridge_midspan_acc"] - rs[1]["bridge_midspan_acc"]).max() > 0


def test_response_is_linear_in_the_irregularity():
    # columns: z, 2 z and a smooth rail; the irregularity part of the response doubles
    prob = build_crossing(P, 350.0, t_end=3.0)
    z = np.stack([prob.z_ir, 2 * prob.z_ir, 0 * prob.z_ir])
    zd = np.stack([prob.zd_ir, 2 * prob.zd_ir, 0 * prob.zd_ir])
    zdd = np.stack([prob.zdd_ir, 2 * prob.zdd_ir, 0 * prob.zdd_ir])
    loads, rows = series_from_histories(prob, z, zd, zdd)
    out = run_batch(prob, loads, rows, z[:, :, 0])
    d, w = prob.probes["rail_mid"]
    a = probe_history(out, d, w, 2)
    one, two = a[0] - a[2], a[1] - a[2]
    assert np.abs(one).max() > 1e-6
    np.testing.assert_allclose(two, 2 * one, rtol=0, atol=1e-9 * np.abs(two).max())
    F = out["forces"]
    np.testing.assert_allclose(F[1] - F[2], 2 * (F[0] - F[2]), rtol=0,
                               atol=1e-9 * np.abs(F[1] - F[2]).max())
    # the smooth column carries the static wheel load on average
    assert np.mean(F[2]) == pytest.approx(P.vehicle.static_wheel_load, rel=1e-2)


def test_batch_arguments_checked():
    with pytest.raises(ValueError, match="seeds must contain"):
        simulate_batch(P, 350.0, seeds=[])
    with pytest.raises(TypeError, match=r"seeds\[\]=True must be an integer"):
        simulate_batch(P, 350.0, seeds=[True])
    with pytest.raises(ValueError, match="method='iteration'"):
        simulate_batch(P, 350.0, seeds=[0], tol=1e-3)
    with pytest.raises(TypeError, match="params=3 must be a ttb.Params or a ttb.Model"):
        simulate_batch(3, 350.0, seeds=[0])
    smooth = dataclasses.replace(_general_model(False), irregularity=None)
    with pytest.raises(ValueError, match="no irregularity or no vehicle dynamics"):
        simulate_batch(smooth, 160.0, seeds=[0, 1])


def test_elimination_with_many_right_hand_sides():
    from ttb.solvers._linalg import lu_apply, lu_factor, lu_solve

    rng = np.random.default_rng(4)
    A = rng.normal(size=(7, 7))
    A[0, 0] = 0.0  # needs pivoting
    X = rng.normal(size=(7, 5))
    LU, piv, Y = A.copy(), np.zeros(7, dtype=np.int64), X.copy()
    lu_factor(LU, piv, 7)
    lu_apply(LU, piv, Y, 7)
    np.testing.assert_allclose(A @ Y, X, atol=1e-12)
    y = X[:, 2].copy()
    lu_solve(A.copy(), y, 7)  # one column: the same arithmetic
    assert np.array_equal(y, Y[:, 2])
