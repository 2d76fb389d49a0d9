"""Statistics of the response over random irregularity realisations (Monte Carlo).

Every figure of [1] rests on one realisation of the German irregularity. :func:`monte_carlo`
runs ``n_samples`` realisations per speed, batched as extra right-hand sides of one time loop
(:func:`ttb.simulate.simulate_batch`, exact for the linear contact of the model), and reduces
each to a few measures per realisation:

``energy``
    Eq. (5) energy ``sum a^2 dt`` of the mid-span deck acceleration, and ``energy_<lo>_<hi>``
    in each frequency band (Hz; Parseval, :func:`ttb.analysis.energy.band_energy`).
``peak_acc``
    max |deck acceleration at mid-span| (m/s^2).
``peak_force``
    max wheel-rail force over the wheels and the crossing (N, static load included).

Realisation ``k`` uses the seed :func:`realisation_seed` ``(seed, k)``, so any realisation can be
rerun alone: ``ttb.simulate(params, v, seed=mc.seeds[k])``.

References
----------
.. [1] Wu, Z.; Zhang, N.; Yao, J.; Poliakov, V. Appl. Sci. 2022, 12, 5929.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import warnings
import zipfile
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ttb.analysis.energy import band_energy, signal_energy
from ttb.model.system import Model
from ttb.params import Params, params_to_dict, recommended_parameters
from ttb.simulate import Result, simulate_batch
from ttb.simulate.options import progress_callback
from ttb.solvers.options import check_int

__all__ = ["MonteCarlo", "monte_carlo", "realisation_seed", "measures_of", "PERCENTILES"]

#: Percentiles (%) reported by :meth:`MonteCarlo.summary`.
PERCENTILES = (5.0, 50.0, 95.0)


def realisation_seed(seed: int, k: int) -> int:
    """Seed of realisation ``k`` of a Monte Carlo run started from ``seed`` (reproducible).

    ``numpy.random.SeedSequence([seed, k])``: independent streams for every ``k``, the same
    on every machine.
    """
    return int(np.random.SeedSequence([int(seed), int(k)]).generate_state(1)[0])


def _band_key(band: tuple[float, float]) -> str:
    lo, hi = band
    return f"energy_{lo:g}_{hi:g}"


def measures_of(r: Result, bands: Sequence[tuple[float, float]] = ((0.0, 15.0),),
                signal: str = "bridge_midspan_acc") -> dict[str, float]:
    """The per-realisation measures of one :class:`ttb.Result` (module docstring)."""
    x = r[signal]
    dt = float(r.t[1] - r.t[0])
    out = {"energy": float(signal_energy(x, dt)), "peak_acc": float(np.abs(x).max()),
           "peak_force": float(np.abs(r["wheel_rail_force"]).max())}
    for b in bands:
        out[_band_key(b)] = float(band_energy(x, dt, b))
    return out


@dataclass(frozen=True)
class MonteCarlo:
    """Measures of every realisation at every speed, and their statistics.

    Attributes
    ----------
    speeds_kmh : (n_speeds,) km/h
    seeds : (n_samples,) the seed of each realisation (the same at every speed)
    values : dict name -> (n_speeds, n_samples) array of the measure of each realisation
    model : the parameters (or the :class:`ttb.Model`) of the runs
    bands : the frequency bands (Hz) of the band energies
    info : the run settings (base seed, batch size, options)
    """

    speeds_kmh: NDArray
    seeds: NDArray
    values: dict[str, NDArray]
    model: Params | Model
    bands: tuple[tuple[float, float], ...] = ((0.0, 15.0),)
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(self.values)

    @property
    def n_samples(self) -> int:
        return int(self.seeds.size)

    def __getitem__(self, name: str) -> NDArray:
        try:
            return self.values[name]
        except KeyError:
            raise KeyError(f"{name!r}; available: {', '.join(self.names)}") from None

    def mean(self, name: str) -> NDArray:
        """(n_speeds,) mean over the realisations."""
        return self[name].mean(axis=1)

    def std(self, name: str) -> NDArray:
        """(n_speeds,) sample standard deviation (ddof = 1; 0 for one realisation)."""
        v = self[name]
        return v.std(axis=1, ddof=1) if v.shape[1] > 1 else np.zeros(v.shape[0])

    def sem(self, name: str) -> NDArray:
        """(n_speeds,) standard error of the mean, ``std / sqrt(n)``."""
        return self.std(name) / math.sqrt(self.n_samples)

    def percentile(self, name: str, q: float | ArrayLike) -> NDArray:
        """Percentile(s) ``q`` (%) over the realisations, shape ``q.shape + (n_speeds,)``."""
        return np.percentile(self[name], q, axis=1)

    def summary(self, name: str) -> dict[str, NDArray]:
        """Mean, std, sem and the :data:`PERCENTILES` of ``name`` per speed."""
        out = {"mean": self.mean(name), "std": self.std(name), "sem": self.sem(name)}
        for q, p in zip(PERCENTILES, self.percentile(name, PERCENTILES), strict=True):
            out[f"p{q:g}"] = p
        return out

    def running_mean(self, name: str, speed_index: int = 0) -> tuple[NDArray, NDArray]:
        """Mean and its standard error over the first ``n = 1 .. n_samples`` realisations."""
        v = self[name][speed_index]
        n = np.arange(1, v.size + 1)
        mean = np.cumsum(v) / n
        sq = np.cumsum(v * v)
        var = np.where(n > 1, (sq - n * mean**2) / np.maximum(n - 1, 1), 0.0)
        return mean, np.sqrt(np.maximum(var, 0.0) / n)

    def probability(self, name: str, predicate: Callable[[NDArray], NDArray]) -> NDArray:
        """(n_speeds,) fraction of realisations for which ``predicate(values)`` holds."""
        return np.mean(np.asarray(predicate(self[name]), dtype=bool), axis=1)


def monte_carlo(
    params: Params | Model | None = None,
    speeds_kmh: ArrayLike = (350.0,),
    n_samples: int = 64,
    seed: int = 0,
    batch: int = 32,
    bands: Sequence[tuple[float, float]] = ((0.0, 15.0),),
    progress: bool | Callable[[float], None] | None = None,
    executor: Executor | None = None,
    store: str | os.PathLike | None = None,
    threads: int | None = None,
    **options: Any,
) -> MonteCarlo:
    """Run ``n_samples`` irregularity realisations at every speed and keep their measures.

    Parameters
    ----------
    params : Params or Model, optional
        Default :func:`ttb.recommended_parameters` (the converged setting). Any
        :class:`ttb.Model` with vehicle dynamics and an irregularity (any bridge and train,
        with or without track).
    speeds_kmh : array_like
        Speeds (km/h), each in (0, 1000].
    n_samples : int
        Realisations per speed (the same seeds at every speed).
    seed : int
        Base seed; realisation k uses :func:`realisation_seed` ``(seed, k)``.
    batch : int
        Realisations per time loop (memory grows linearly with it); the loop integrates
        blocks of :data:`ttb.solvers.batch.BLOCK` (32) realisations, so a multiple of it
        wastes no work.
    bands : sequence of (lo, hi)
        Frequency bands (Hz) of the band energies.
    progress : bool or callable(fraction), optional
    executor : concurrent.futures.Executor, optional
        Runs the tasks, one per (speed, batch of realisations): a process pool, or a Dask
        cluster's ``client.get_executor()``. Default: in this process, one after another.
    store : path, optional
        Folder where every finished task writes its measures (one ``.npz`` per task, written
        atomically); a rerun reads the tasks found there instead of computing them, so an
        interrupted run resumes and a task retried after a lost worker is kept once.
    threads : int, optional
        Threads of each task's time loop (:func:`ttb.simulate.simulate_batch`): default one
        per core in this process, 1 with an ``executor`` (its workers fill the cores). The
        results do not depend on it.
    **options
        Options of :func:`ttb.simulate` (``dt``, ``t_end``, ...; monolithic interaction).

    Returns
    -------
    MonteCarlo

    Examples
    --------
    >>> import ttb
    >>> mc = ttb.monte_carlo(ttb.as_published_parameters(), [350.0], n_samples=3,
    ...                      t_end=3.0)
    >>> mc["peak_acc"].shape
    (1, 3)
    """
    params = recommended_parameters() if params is None else params
    if not isinstance(params, (Params, Model)):
        raise TypeError(f"params={params!r} must be a ttb.Params or a ttb.Model")
    speeds = np.atleast_1d(np.asarray(speeds_kmh, dtype=float))
    if speeds.ndim != 1 or speeds.size == 0:
        raise ValueError(f"speeds_kmh={speeds_kmh!r} must be a non-empty 1-D list of speeds")
    n_samples = check_int("n_samples", n_samples, 1, 100_000)
    seed = check_int("seed", seed, 0, 2**32 - 1)
    batch = check_int("batch", batch, 1, 4096)
    if threads is not None:
        threads = check_int("threads", threads, 1, 1024)
    elif executor is not None:
        threads = 1
    bands = tuple((float(lo), float(hi)) for lo, hi in bands)
    for lo, hi in bands:
        if not (0 <= lo < hi):
            raise ValueError(f"band ({lo}, {hi}) must satisfy 0 <= lo < hi (Hz)")
    seeds = np.array([realisation_seed(seed, k) for k in range(n_samples)], dtype=np.int64)
    show = progress_callback(progress, "monte_carlo")
    names = ("energy", "peak_acc", "peak_force") + tuple(_band_key(b) for b in bands)
    values = {k: np.full((speeds.size, n_samples), np.nan) for k in names}
    folder = None if store is None else Path(store)
    if folder is not None:
        folder.mkdir(parents=True, exist_ok=True)
    tasks = [(i, c0, [int(s) for s in seeds[c0:c0 + batch]])
             for i in range(speeds.size) for c0 in range(0, n_samples, batch)]
    args = [(params, float(speeds[i]), ch, bands, options,
             None if folder is None else str(folder / _task_name(params, speeds[i], ch,
                                                                   bands, options)), threads)
            for i, c0, ch in tasks]
    done = 0

    def put(task: tuple[int, int, list[int]], out: dict[str, NDArray]) -> None:
        nonlocal done
        i, c0, ch = task
        for k in names:
            values[k][i, c0:c0 + len(ch)] = out[k]
        done += 1
        if show is not None:
            show(done / len(tasks))

    if executor is None:
        for task, a in zip(tasks, args, strict=True):
            put(task, _run_task(*a))
    else:
        futures = {executor.submit(_run_task, *a): task for task, a in zip(tasks, args,
                                                                           strict=True)}
        for fut in as_completed(futures):
            put(futures[fut], fut.result())
    if any(np.isnan(v).any() for v in values.values()):  # pragma: no cover - defensive
        raise RuntimeError("monte_carlo: some realisations were not computed")
    info = {"seed": seed, "batch": batch, "options": dict(options), "tasks": len(tasks)}
    return MonteCarlo(speeds, seeds, values, params, bands, info)


def _task_name(params: Params | Model, speed: float, seeds: list[int], bands, options) -> str:
    desc = repr(params) if isinstance(params, Model) else params_to_dict(params)
    key = json.dumps([desc, float(speed), seeds, bands,
                      sorted((k, repr(v)) for k, v in options.items())], sort_keys=True)
    return f"mc_{float(speed):08.2f}_{hashlib.sha256(key.encode()).hexdigest()[:20]}.npz"


def _run_task(params: Params | Model, speed: float, seeds: list[int], bands, options,
              path: str | None, threads: int | None = None) -> dict[str, NDArray]:
    """One (speed, batch of seeds) task: its measures, read from or written to ``path``."""
    if path is not None and os.path.exists(path):
        try:
            with np.load(path) as z:
                out = {k: z[k].copy() for k in z.files}
            if all(v.shape == (len(seeds),) and np.all(np.isfinite(v)) for v in out.values()):
                return out
        except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
            pass  # damaged: recompute
        warnings.warn(f"monte_carlo: damaged task file {path} recomputed", stacklevel=2)
    rs = simulate_batch(params, speed, seeds=seeds, threads=threads, **options)
    ms = [measures_of(r, bands) for r in rs]
    out = {k: np.array([m[k] for m in ms]) for k in ms[0]}
    if path is not None:
        tmp = f"{path}.{os.getpid()}.tmp.npz"
        np.savez(tmp, **out)
        os.replace(tmp, path)  # atomic: a task retried elsewhere writes the same content
    return out
