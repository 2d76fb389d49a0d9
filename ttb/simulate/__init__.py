"""Public entry point: :func:`simulate` a train crossing the track-bridge, and :class:`Result`.

Sign convention: every vertical displacement, velocity, acceleration and force is positive
DOWNWARD (gravity along +z, Eq. 18 of [1]); the train moves towards +x; ``t = 0`` is the start
of the simulation, when the first wheelset is ``lead_in`` (default one train length,
``n_v l_v``) before the bridge, so it reaches the bridge at ``t_0 = 8 l_v / V``. Track-bridge
displacements are measured from the unloaded static equilibrium; the train's from its static
equilibrium on rigid level wheels. Wheels before and after the modelled rail ride the
irregularity on rigid ground.

Signals of :class:`Result` (each an array over ``Result.t``)
------------------------------------------------------------
``bridge_midspan_disp`` (m), ``bridge_midspan_acc`` (m/s^2)
    Deck at mid-span.
``rail_mid_acc``, ``sleeper_mid_acc`` (m/s^2)
    Rail above mid-span; the sleeper nearest mid-span.
``car1_acc`` (m/s^2)
    Bounce acceleration of the first car body.
``excitation_midspan`` (N)
    **Definition chosen here** (the paper does not define it): the wheel-rail force vector
    ``F_r = T_r F`` (Eq. 18) projected on the rail node above bridge mid-span, i.e. the
    vertical-DOF entry of ``sum_j N(x_j)^T F_j`` at that node (the node exists for the paper's
    3.2 m mesh and every finer mesh that divides 16 m). It is a train of pulses of width ``2
    l_re / V``, whose spectrum holds the loading orders ``n V / l_v``, and whose size does not
    depend on speed -- the two properties Section 3.3 states.
``ballast_force_midspan`` (N)
    The other candidate: the force the ballast under the sleeper nearest mid-span passes into
    the deck (dynamic part plus the static share of the train is *not* included: measured
    from the unloaded equilibrium, i.e. total force minus the track's own weight).
``wheel_rail_force`` (n_wheels, nt) (N)
    Force of each wheel on the rail, static load included.

References
----------
.. [1] Wu, Z.; Zhang, N.; Yao, J.; Poliakov, V. Appl. Sci. 2022, 12, 5929.
"""

from __future__ import annotations

import dataclasses
import os
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ttb.crossing import Crossing
from ttb.crossing_model import (
    bridge_origin,
    build_model_crossing,
    declare_probes,
    model_t_end,
    record_states,
)
from ttb.model.irregularity import irregularity_many, wheel_series
from ttb.model.system import Model
from ttb.params import Params, recommended_parameters
from ttb.simulate.options import (
    LOADS,
    METHODS,
    Options,
    _as_list,
    _crossing_for,
    _run_params,
    progress_callback,
    resolve_options,
)
from ttb.simulate.result import SIGNALS, Result, _signals, _wheel_forces_full
from ttb.solvers.batch import load_combinations, probe_history, run_batch
from ttb.solvers.guards import (
    COURANT_MAX,
    FORCE_LIMIT,
    AccuracyWarning,
    available_memory,
    check_accuracy,
    check_forces,
    check_size,
    substeps_for,
)
from ttb.solvers.iteration import solve_iteration
from ttb.solvers.monolithic import Stepper, run_crossing
from ttb.solvers.options import check_int
from ttb.solvers.wdomain.solve import solve_cwt

_EXCITATION = "F_r (Eq. 18) at the rail node above mid-span (vertical DOF)"

__all__ = ["simulate", "simulate_many", "simulate_batch", "Result", "Options", "resolve_options",
           "SIGNALS",
           "METHODS", "LOADS", "COURANT_MAX", "FORCE_LIMIT", "substeps_for", "AccuracyWarning"]


def simulate(
    params: Params | None = None,
    speed_kmh: float = 350.0,
    method: str = "monolithic",
    loads: str = "interaction",
    irregularity: bool = True,
    seed: int = 0,
    progress: bool | Callable[[float], None] | None = None,
    **options: Any,
) -> Result:
    """Simulate a train crossing the track-bridge (Sections 2.2-2.4 of [1]).

    Parameters
    ----------
    params : Params or Model, optional
        Model parameters; default :func:`ttb.recommended_parameters` (the converged setting:
        0.64 m rail elements, 0.5 ms). The paper's 3.2 m setting is
        :func:`ttb.as_published_parameters`. A :class:`ttb.Model` describes any bridge and
        train (with the paper's track or without track); the paper's kind of model (a track
        over one span under identical cars, e.g. :func:`ttb.paper_model`) runs exactly as its
        :class:`ttb.Params`; every method runs any other model, with any ``damping`` (the
        modal term of ``damping="modal"`` also in the wavelet domain of ``"cwt"``).
    speed_kmh : float
        Train speed (km/h), in (0, 1000].
    method : {"monolithic", "iteration", "cwt"}
        ``"monolithic"``: train and track-bridge solved together every step (the reference).
        ``"iteration"``: the intersystem iteration of Fig. 4 (whole histories exchanged, rigid
        track first); options of :class:`ttb.solvers.options.IterationOptions`.
        ``"cwt"``: the same iteration in the wavelet domain (Section 2.4: both subsystems
        integrated along b for all scales, time histories by ICWT); options of
        :class:`ttb.solvers.wdomain.solve.CwtOptions`. ``Result.scalogram(name)`` returns the
        wavelet-domain solution.
    loads : {"interaction", "moving_force"}
        ``"moving_force"``: constant loads ``(m_w + m_b/2 + m_c/4) g`` at the wheel positions,
        no vehicle dynamics (irregularity ignored).
    irregularity : bool
        Apply the German-PSD irregularity (Eqs. 34-36) under the wheels.
    seed : int
        Seed of the irregularity phases (``>= 0``).
    progress : bool or callable(fraction), optional
        Report the progress of the time loop.
    **options
        Fields of :class:`ttb.solvers.options.RunOptions` (``dt``, ``l_re``, ``t_end``,
        ``newmark``, ``substeps``, ``engine``, ``track``, ``store``, ``wheelset_inertia``),
        of the method's options, or whole objects ``run=``, ``iteration=``, ``cwt=``.

    Returns
    -------
    Result
        Signals, the model, the options and the crossing.

    Raises
    ------
    ValueError, TypeError
        Bad argument or option (before any computation).
    MemoryError
        The run cannot fit in the available memory (before any computation).
    ttb.ConvergenceError
        The iteration diverged or did not reach ``tol`` within ``max_iter``.
    ttb.InstabilityError
        The time integration blew up, or produced wheel forces beyond :data:`FORCE_LIMIT`
        times the static load.

    Warns
    -----
    AccuracyWarning
        The time step cannot resolve the first bridge frequency (recorded in
        ``info["accuracy"]``).

    Examples
    --------
    >>> import ttb
    >>> r = ttb.simulate(ttb.as_published_parameters(), 350.0, loads="moving_force",
    ...                  t_end=0.5)
    >>> r.options.run.t_end, r.model.track.l_re
    (0.5, 3.2)
    """
    o = resolve_options(method, loads, speed_kmh, irregularity, seed, **options)
    params = recommended_parameters() if params is None else params
    desc = None
    if isinstance(params, Model):
        desc = params
        p = params.as_params()
        if p is None:
            return _simulate_model(params, o, progress_callback(progress))
        params = p
    if not isinstance(params, Params):
        raise TypeError(f"params={params!r} must be a ttb.Params or a ttb.Model")
    prog = progress_callback(progress)
    t0 = time.perf_counter()
    params = _run_params(params, o.run)
    n_sub, courant = substeps_for(params, o.speed_kmh, o.run.newmark, o.run.substeps,
                                  o.run.track)
    size = check_size(params, o.run, o.speed_kmh, n_sub)
    accuracy = check_accuracy(params)
    prob = _crossing_for(params, o, n_sub)
    if desc is not None:
        if desc.rail_probes or desc.sleeper_probes:
            declare_probes(desc, prob.model, prob.probes)
        prob = dataclasses.replace(prob, description=desc)
    info = _info(o, prob, params.simulation.dt, n_sub, courant,
                 wheelset_inertia=o.run.wheelset_inertia, irregularity=o.irregularity,
                 seed=o.seed, accuracy=accuracy, **size, excitation_definition=_EXCITATION)
    store_all = o.run.store == "all"
    scal: dict[str, Any] = {}
    if o.loads == "moving_force":
        forces = np.broadcast_to(prob.W[:, None], prob.x_w.shape).copy()
        out = Stepper(prob, "force").run(forces=forces, store_all=store_all, progress=prog,
                                         engine=o.run.engine)
        F = forces
        info.update(iterations=0, residual_history=[], converged=True)
    elif o.method == "cwt":
        out, F, c_info, scal = solve_cwt(prob, prob.model, o.cwt, progress=prog)
        info.update(c_info)
    elif o.method == "monolithic":
        out = run_crossing(prob, store_all, prog, o.run.engine)
        F = _wheel_forces_full(prob, out)
        info.update(iterations=0, residual_history=[], converged=True)
    else:
        it = o.iteration
        out, F, it_info = solve_iteration(prob, form=it.form, criterion=it.criterion,
                                          tol=it.tol, max_iter=it.max_iter,
                                          relaxation=it.relaxation, store_all=store_all,
                                          progress=prog, engine=o.run.engine)
        info.update(it_info)
    check_forces(F, prob.W, prob.t, o.speed_kmh, info)
    signals = _signals(prob, prob.model, out, F, o.run.track, o.loads == "interaction")
    states = out["all"] if store_all else None
    probes = record_states(prob, out) if "probe_dofs" in out else None
    t = prob.t
    if n_sub > 1:  # sample the substepped solution on the requested grid
        signals = {k: v[..., ::n_sub].copy() for k, v in signals.items()}
        if probes:
            probes = {k: (v if k == "bridge_dofs" else
                          v[::n_sub].copy() if k != "vehicle_acc" else v[:, ::n_sub].copy())
                      for k, v in probes.items()}
        t = prob.t[::n_sub].copy()
        if states is not None:
            states = states[:, ::n_sub].copy()
    if store_all:
        info["states"] = states
    info["wall_time"] = time.perf_counter() - t0
    if n_sub > 1:
        scal = {k: dataclasses.replace(W, coefs=W.coefs[..., ::n_sub].copy(), fs=W.fs / n_sub,
                                       coi=W.coi[::n_sub], signal=W.signal[::n_sub])
                for k, W in scal.items()}
    return Result(t, signals, info, scal, model=params if desc is None else desc, options=o,
                  _crossing=prob, states=probes)


def simulate_batch(
    params: Params | Model | None = None,
    speed_kmh: float = 350.0,
    seeds: Sequence[int] = (0,),
    progress: bool | Callable[[float], None] | None = None,
    threads: int | None = None,
    **options: Any,
) -> list[Result]:
    """Monolithic interaction crossings for several irregularity seeds in one time loop.

    The coupled model is linear in the irregularity, so the realisations are extra
    right-hand sides of one stepper (:func:`ttb.solvers.batch.run_batch`): one factorisation
    and one contact update per step for all of them. ``Result`` ``s`` equals
    ``simulate(params, speed_kmh, seed=seeds[s], **options)`` to round-off.

    Parameters
    ----------
    params : Params or Model, optional
        As :func:`simulate`: any :class:`ttb.Model` with vehicle dynamics and an
        irregularity (any bridge and train, with or without track).
    speed_kmh, progress, **options
        As :func:`simulate` (``method="monolithic"``, ``loads="interaction"``, irregularity on).
    seeds : sequence of int
        One realisation per seed.
    threads : int, optional
        Threads that integrate the blocks of :data:`ttb.solvers.batch.BLOCK` realisations side
        by side (default: one per usable core; give 1 inside a pool of worker processes that
        already fill the cores). The results do not depend on it.

    Returns
    -------
    list of Result, in the order of ``seeds``; they keep the signals (and the vehicles' body
    accelerations), not the deck's state histories.
    """
    seeds = [check_int("seeds[]", s, 0, 2**32 - 1) for s in _as_list("seeds", seeds)]
    if threads is not None:
        threads = check_int("threads", threads, 1, 1024)
    o = resolve_options("monolithic", "interaction", speed_kmh, True, seeds[0], **options)
    if o.run.store != "signals":
        raise ValueError(f"store={o.run.store!r}: simulate_batch keeps signals only")
    params = recommended_parameters() if params is None else params
    if not isinstance(params, (Params, Model)):
        raise TypeError(f"params={params!r} must be a ttb.Params or a ttb.Model")
    prog = progress_callback(progress)
    t0 = time.perf_counter()
    setup = _batch_setup(params, o, len(seeds))
    t1 = time.perf_counter()
    prob, irr, x0 = setup["prob"], setup["irregularity"], setup["x0"]
    if irr is None or prob.Mt is None:
        raise ValueError("simulate_batch varies the irregularity under vehicles with "
                         "dynamics: this model has no irregularity or no vehicle dynamics "
                         "(its response does not depend on the seed); use simulate")
    combos, rows = load_combinations(prob)
    loads = wheel_series(irr, seeds, prob.dt, prob.t.size, float(prob.speed), x0, prob.offsets,
                         combos)
    z0 = irregularity_many(irr, seeds, x0 - prob.offsets)
    t2 = time.perf_counter()
    first = 0 if prob.body_dofs is None or prob.body_dofs[0] < 0 else int(prob.body_dofs[0])
    bodies = np.asarray([] if prob.body_dofs is None else prob.body_dofs, dtype=np.int64)
    tdofs = np.unique(np.concatenate([[first], bodies[bodies >= 0]])).astype(np.int64)
    out = run_batch(prob, loads, rows, z0, train_dofs=tdofs,
                    at_rest_start=setup["at_rest_start"], progress=prog, threads=threads)
    t3 = time.perf_counter()
    sig = _batch_signals(prob, out, setup["track"], first)
    F = out["forces"]
    W0 = float(np.max(np.abs(prob.W)))
    fb = out["forces"]
    lim = FORCE_LIMIT * W0
    suspect = not (fb.max() <= lim and fb.min() >= -lim)  # NaN: suspect (no |F| copy)
    wall = time.perf_counter() - t0
    phases: dict[str, float] = {}  # wall time (s) of each phase, filled at the end
    n_sub = setup["substeps"]
    t = prob.t[::n_sub].copy()
    vehicle_acc = _vehicle_acc(prob, out)
    results = []
    for s, seed in enumerate(seeds):
        info = _info(o, prob, setup["dt"], n_sub, setup["courant"], **setup["extra"],
                     irregularity=True, seed=seed, iterations=0, residual_history=[],
                     converged=True,
                     batch={"size": len(seeds), "index": s, "phases": phases},
                     wall_time=wall / len(seeds))
        if suspect:
            check_forces(F[s], prob.W, prob.t, o.speed_kmh, info)
        sig_s = {k: v[s][..., ::n_sub] for k, v in sig.items()}
        states = {"vehicle_acc": vehicle_acc[s][:, ::n_sub]}
        results.append(Result(t, sig_s, info, model=setup["model"],
                              options=dataclasses.replace(o, seed=seed), states=states))
    phases.update({"set-up": t1 - t0, "irregularity": t2 - t1, "loop": t3 - t2,
                   "signals": time.perf_counter() - t3})
    return results


def _batch_setup(params: Params | Model, o: Options, n_seeds: int) -> dict[str, Any]:
    """The smooth crossing of a batch and what its results report (as :func:`simulate`)."""
    desc = params if isinstance(params, Model) else None
    smooth = dataclasses.replace(o, irregularity=False)
    p = params.as_params() if desc is not None else params
    if p is None:  # a model other than the paper's kind
        model, prob = _model_crossing(params, o, False)
        V = o.speed_kmh / 3.6
        return {"prob": prob, "irregularity": model.irregularity, "substeps": 1,
                "x0": bridge_origin(model) - model.lead_in, "dt": prob.dt,
                "courant": float(V * prob.dt / _min_element(model)), "extra": {},
                "track": model.track is not None, "at_rest_start": True, "model": model}
    p = _run_params(p, o.run)
    n_sub, courant = substeps_for(p, o.speed_kmh, o.run.newmark, o.run.substeps, o.run.track)
    size = check_size(p, o.run, o.speed_kmh, n_sub)
    nt = size["n_steps"]
    n_w = len(p.vehicle.wheel_offsets)
    # forces, probe and body histories, loads and signals of every realisation
    size["memory_estimate"] += 8.0 * n_seeds * nt * (n_w + 48)
    avail = available_memory()
    if avail is not None and size["memory_estimate"] > 0.8 * avail:
        raise MemoryError(f"the batch of {n_seeds} realisations would need about "
                          f"{size['memory_estimate'] / 2**30:.1f} GiB and "
                          f"{avail / 2**30:.1f} GiB are available: use fewer seeds per batch")
    prob = _crossing_for(p, smooth, n_sub)
    if desc is not None:
        if desc.rail_probes or desc.sleeper_probes:
            declare_probes(desc, prob.model, prob.probes)
        prob = dataclasses.replace(prob, description=desc)
    extra = {"wheelset_inertia": o.run.wheelset_inertia, "accuracy": check_accuracy(p),
             **size, "excitation_definition": _EXCITATION}
    return {"prob": prob, "irregularity": p.irregularity, "substeps": n_sub,
            "x0": -prob.params.lead_in + prob.params.bridge.x_b, "dt": p.simulation.dt,
            "courant": courant, "extra": extra, "track": o.run.track, "at_rest_start": False,
            "model": p if desc is None else desc}


def _batch_signals(prob: Crossing, out: dict[str, Any], track: bool, first: int
                   ) -> dict[str, NDArray]:
    """The signals of :func:`simulate` for every realisation of a batch, (S, ...) each."""
    def probe(name: str, row: int) -> NDArray:
        d, w = prob.probes[name]
        return probe_history(out, d, w, row)

    F = out["forces"]
    s: dict[str, Any] = {"bridge_midspan_disp": probe("bridge_midspan", 0),
         "bridge_midspan_acc": probe("bridge_midspan", 2)}
    if track:
        s["rail_mid_acc"] = probe("rail_mid", 2)
        s["sleeper_mid_acc"] = probe("sleeper_mid", 2)
        bf = prob.model.ballast_force_midspan
        s["ballast_force_midspan"] = (probe_history(out, bf.dofs, bf.weights_u, 0)
                                      + probe_history(out, bf.dofs, bf.weights_v, 1))
        m = prob.model
        dof = int(m.rail_dofs[int(np.argmin(np.abs(m.rail_x - m.x_mid))), 0])
        it = out["interp"]
        w = np.where(it.dofs == dof, it.N, 0.0).sum(-1)  # F_r at the node: (n_w, nt)
        s["excitation_midspan"] = np.einsum("jk,sjk->sk", w, F)
    c = int(np.searchsorted(out["train_dofs"], first))
    s["car1_acc"] = out["train_acc"][:, c]
    for name in prob.probes:
        if "@" in name:
            s[f"{name}_disp"] = probe(name, 0)
            s[f"{name}_acc"] = probe(name, 2)
    s["wheel_rail_force"] = F
    return s


def _vehicle_acc(prob: Crossing, out: dict[str, Any]) -> NDArray:
    """(S, n_vehicles, nt) body accelerations of every realisation (NaN: no body)."""
    b = np.asarray([0] if prob.body_dofs is None else prob.body_dofs)
    S, nt = out["S"], prob.t.size
    acc = np.full((S, b.size, nt), np.nan)
    ok = b >= 0
    cols = np.searchsorted(out["train_dofs"], b[ok])
    acc[:, ok] = out["train_acc"][:, cols]
    return acc


def _simulate_model(model: Model, o: Options, prog) -> Result:
    """:func:`simulate` for a :class:`Model` that is not of the paper's kind."""
    run = o.run
    t0 = time.perf_counter()
    V = o.speed_kmh / 3.6
    model, prob = _model_crossing(model, o, o.irregularity)
    info = _info(o, prob, prob.dt, 1, float(V * prob.dt / _min_element(model)),
                 irregularity=o.irregularity and model.irregularity is not None, seed=o.seed,
                 iterations=0, residual_history=[], converged=True)
    if o.loads == "moving_force" or prob.Mt is None:
        forces = np.broadcast_to(prob.W[:, None], prob.x_w.shape).copy()
        out = Stepper(prob, "force").run(forces=forces, progress=prog, engine=run.engine)
        F = forces
    elif o.method == "iteration":
        it = o.iteration
        out, F, it_info = solve_iteration(prob, form=it.form, criterion=it.criterion,
                                          tol=it.tol, max_iter=it.max_iter,
                                          relaxation=it.relaxation, progress=prog,
                                          engine=run.engine)
        info.update(it_info)
    elif o.method == "cwt":  # the wavelet-domain solution, any bridge and train, track or none
        out, F, c_info, scal = solve_cwt(prob, prob.model, o.cwt, progress=prog,
                                         record_deck=True)
        info.update(c_info)
        check_forces(F, prob.W, prob.t, o.speed_kmh, info)
        signals = _signals(prob, prob.model, out, F, model.track is not None, True)
        info["wall_time"] = time.perf_counter() - t0
        return Result(prob.t, signals, info, scal, model=model, options=o, _crossing=prob,
                      states=record_states(prob, out))
    else:
        out = run_crossing(prob, False, prog, run.engine)
        F = _wheel_forces_full(prob, out, at_rest_start=True)
    check_forces(F, prob.W, prob.t, o.speed_kmh, info)
    track = model.track is not None
    signals = _signals(prob, prob.model, out, F, track, prob.Mt is not None)
    info["wall_time"] = time.perf_counter() - t0
    return Result(prob.t, signals, info, {}, model=model, options=o, _crossing=prob,
                  states=record_states(prob, out))


def _model_crossing(model: Model, o: Options, irregularity: bool) -> tuple[Model, Crossing]:
    """The run's model (``dt``, ``l_re`` options applied) and its crossing."""
    run = o.run
    if run.substeps not in ("auto", 1) or run.store == "all":
        raise ValueError("substeps and store='all' are available for the paper's kind of model "
                         "only")
    if run.dt is not None:
        model = dataclasses.replace(model, simulation=dataclasses.replace(model.simulation,
                                                                          dt=run.dt))
    if run.l_re is not None:
        if model.track is None:
            raise ValueError("l_re (rail element length) needs a model with a track")
        model = dataclasses.replace(model, track=dataclasses.replace(model.track, l_re=run.l_re))
    t_end = run.t_end if run.t_end is not None else model_t_end(model, o.speed_kmh / 3.6)
    nt = int(round(t_end / model.simulation.dt)) + 1
    if nt < 2:
        raise ValueError(f"t_end={t_end!r} s must be at least one time step "
                         f"dt={model.simulation.dt!r} s")
    return model, build_model_crossing(model, o.speed_kmh, o.loads, irregularity, o.seed,
                                       t_end, run.newmark)


def _info(o: Options, prob: Crossing, dt: float, n_sub: int, courant: float,
          **extra: Any) -> dict[str, Any]:
    """The ``info`` of a Result: the run's settings and sizes, then ``extra``."""
    info: dict[str, Any] = {"method": o.method, "loads": o.loads, "speed_kmh": o.speed_kmh,
                            "dt": dt, "substeps": n_sub, "dt_integration": prob.dt,
                            "courant": courant, "newmark": (prob.beta, prob.gamma)}
    if "wheelset_inertia" in extra:
        info["wheelset_inertia"] = extra.pop("wheelset_inertia")
    info.update(n_dof=prob.n_tb + prob.n_t, n_dof_track=prob.n_tb, n_dof_train=prob.n_t)
    info.update(extra)
    return info


def _min_element(model: Model) -> float:
    le = min(s.length / s.n_el for s in model.bridge.spans)
    return min(le, model.track.l_re) if model.track is not None else le


def simulate_many(
    params: Params | None = None,
    speeds_kmh: Sequence[float] = (350.0,),
    workers: int | None = None,
    **kwargs: Any,
) -> list[Result]:
    """:func:`simulate` at several speeds (a speed sweep), runs spread over threads.

    The compiled time loop releases the GIL, so ``workers`` threads (default: the number of
    CPUs) integrate different speeds at the same time; every other argument is passed to
    :func:`simulate` unchanged. All speeds and options are validated before any run.

    Returns
    -------
    list of Result, in the order of ``speeds_kmh``.
    """
    speeds = list(speeds_kmh)
    if not speeds:
        raise ValueError("speeds_kmh must contain at least one speed")
    opts = {k: v for k, v in kwargs.items() if k != "progress"}
    for v in speeds:
        resolve_options(speed_kmh=v, **opts)
    if workers is None:
        workers = os.cpu_count() or 1
    if not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers={workers!r} must be an integer >= 1")
    if workers == 1 or len(speeds) == 1:
        return [simulate(params, v, **kwargs) for v in speeds]
    with ThreadPoolExecutor(max_workers=min(workers, len(speeds))) as ex:
        return list(ex.map(lambda v: simulate(params, v, **kwargs), speeds))
