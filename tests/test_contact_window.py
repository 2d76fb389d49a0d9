"""The contact window of the monolithic stepper: the base inverse where the wheels read it.

The Woodbury capacitance of a step needs ``G = S0^-1`` only between the rail (or deck) DOFs
under the wheels of that step. Large models keep just those entries (one banded solve per
contact DOF, ``n_c (2 cw + 1)`` numbers) instead of the dense ``n x n`` inverse; the entries
must be the dense inverse's, with and without the low-rank modal damping term, and the
memory must grow with the bridge's length, not its square.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import ttb
from ttb.crossing_model import build_model_crossing
from ttb.solvers import monolithic
from ttb.solvers._factor import base_inverse
from ttb.solvers.monolithic import Stepper


def _deck_model(n_spans: int, n_vehicles: int = 1, damping: str = "rayleigh") -> ttb.Model:
    span = ttb.Span(length=20.0, EI=1.0e10, mass=1.2e4, damping=0.02, n_elements=10)
    train = ttb.Train([ttb.SprungMass(mass=2e4, stiffness=2e6, damping=1e4)] * n_vehicles,
                      gaps=5.0)
    return ttb.Model(bridge=ttb.Bridge(spans=[span] * n_spans), train=train, track=None,
                     irregularity=None, damping=damping,
                     simulation=ttb.SimulationParams(dt=1e-3, t_after=0.2))


def _track_model(damping: str = "rayleigh") -> ttb.Model:
    p = ttb.as_published_parameters()
    span = ttb.Span(length=19.2, EI=p.bridge.EI_b, mass=p.bridge.m_b_per_length,
                    damping=0.02, n_elements=8)
    car = ttb.Car(dataclasses.replace(p.vehicle, n_v=1))
    return ttb.Model(bridge=ttb.Bridge(spans=[span, span], approach=19.2),
                     train=ttb.Train([car, car]), track=dataclasses.replace(p.track, l_r=76.8),
                     irregularity=p.irregularity, damping=damping, simulation=p.simulation)


def _large(monkeypatch) -> None:
    """Treat every model as large (the path of viaducts: no dense inverse)."""
    monkeypatch.setattr(monolithic, "_BANDED_CORRECTION_DOFS", 0)


@pytest.mark.parametrize("damping", ["rayleigh", "modal"])
@pytest.mark.parametrize("track", [False, True])
def test_window_holds_the_dense_inverse_between_contact_dofs(monkeypatch, track, damping):
    model = _track_model(damping) if track else _deck_model(3, 3, damping)
    prob = build_model_crossing(model, 200.0)
    _large(monkeypatch)
    st = Stepper(prob, "coupled")
    Gc, cidx, cw = st.contact_window()
    assert st._G is None  # built from banded solves alone
    used = np.flatnonzero(cidx >= 0)
    assert used.size > 8 and np.all(cidx[used] == np.arange(used.size))
    # the reference: the dense inverse of S_tb, with the Woodbury term of the modal damping
    G = base_inverse(st._base).copy()
    if damping == "modal":
        Y, H = st._lr[3:]
        G -= Y @ H @ Y.T
    c = np.arange(used.size)[:, None]
    c2 = c + np.arange(-cw, cw + 1)[None, :]
    ok = (c2 >= 0) & (c2 < used.size)
    ref = np.where(ok, G[used[c], used[np.clip(c2, 0, used.size - 1)]], 0.0)
    scale = np.abs(np.diag(G)).max()
    np.testing.assert_allclose(Gc, ref, rtol=0, atol=1e-12 * scale)
    # every pair of DOFs under the wheels of one step lies inside the window
    it = st._interp
    act = st.on[..., None] & (it.dofs >= 0)
    ci = np.where(act, cidx[np.where(act, it.dofs, used[0])], 0)
    spread = (np.where(act, ci, -1).max(axis=(0, 2)) - np.where(act, ci, 10**9).min(axis=(0, 2)))
    assert spread[act.any(axis=(0, 2))].max() == cw


@pytest.mark.parametrize("damping", ["rayleigh", "modal"])
def test_large_model_runs_without_a_dense_inverse(monkeypatch, damping):
    prob = build_model_crossing(_deck_model(3, 2, damping), 150.0)
    ref = Stepper(prob, "coupled").run(engine="numba")  # small: the dense rows
    _large(monkeypatch)
    st = Stepper(prob, "coupled")
    out = st.run(engine="numba")
    assert st._G is None and st._GT is None
    for key in ("a", "forces"):
        np.testing.assert_allclose(out[key], ref[key], rtol=0,
                                   atol=1e-9 * np.abs(ref[key]).max(), err_msg=key)


def test_window_memory_grows_with_the_bridge_not_its_square(monkeypatch):
    _large(monkeypatch)
    sizes = {}
    for n_spans in (2, 4, 8):
        st = Stepper(build_model_crossing(_deck_model(n_spans), 150.0), "coupled")
        Gc, cidx, cw = st.contact_window()
        sizes[n_spans] = (Gc.shape, st.n_tb)
    (s2, _), (s4, _), (s8, n8) = sizes[2], sizes[4], sizes[8]
    # one vehicle: the same window width at every length, rows in proportion to the deck
    assert s2[1] == s4[1] == s8[1] <= 9
    assert s8[0] == pytest.approx(4 * s2[0], rel=0.1)
    assert s8[0] * s8[1] < n8**2 / 20  # against the dense inverse's n^2 entries


def test_moving_forces_need_no_window(monkeypatch):
    # the force mode has no capacitance: nothing is solved for the window
    _large(monkeypatch)
    prob = build_model_crossing(_deck_model(2), 150.0)
    st = Stepper(prob, "force")
    st.run(forces=np.broadcast_to(prob.W[:, None], prob.x_w.shape).copy(), engine="numba")
    assert st._win is None and st._G is None
