"""Benchmark: 64 irregularity realisations at 350 km/h, converged setting (0.64 m, 0.5 ms).

Rows, each timed in this run (wall clock and CPU time of this process):
``one simulate``        one monolithic crossing (the baseline of every ratio; best of 2);
``separate runs``       ``S`` crossings one after another (measured on 4, scaled to S);
``batched, batch=B``    :func:`ttb.simulate_batch` over the S seeds in batches of B, with the
                        share of its phases (irregularity series, compiled loop, the rest);
                        best of 2, as the baseline. The blocks of 32 realisations of a batch
                        run side by side on the cores; ``1 thread`` repeats the largest batch
                        on one core (its CPU time is the single-core cost).
Goal: the 64 realisations in at most 4 one-simulate times.

Run: .venv/bin/python benchmarks/bench_monte_carlo.py [S]
"""

from __future__ import annotations

import os
import sys
import time

import ttb
from ttb.simulate import simulate_batch

P = ttb.recommended_parameters()
V = 350.0


def _time(fn) -> tuple[float, float, object]:
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return time.perf_counter() - w, time.process_time() - c, out


def main() -> None:
    S = int(sys.argv[1]) if len(sys.argv) > 1 else 64
    load0 = os.getloadavg()[0]
    simulate_batch(P, V, seeds=[0, 1])  # warm-up: load the compiled loops
    ttb.simulate(P, V)
    ones = [_time(lambda: ttb.simulate(P, V))[:2] for _ in range(2)]
    one_w, one_c = min(o[0] for o in ones), min(o[1] for o in ones)
    w, c, _ = _time(lambda: [ttb.simulate(P, V, seed=s) for s in range(4)])
    rows = [("one simulate", one_w, one_c, ""), (f"separate runs (x{S})", w / 4 * S,
                                                  c / 4 * S, "")]
    cases = [(B, None) for B in (16, 32, 64) if B <= S] + [(min(64, S), 1)]
    for B, threads in cases:
        def run(B=B, threads=threads):
            return [simulate_batch(P, V, seeds=list(range(i, min(S, i + B))), threads=threads)
                    for i in range(0, S, B)]

        w, c, outs = min((_time(run) for _ in range(2)), key=lambda x: x[0])
        ph: dict[str, float] = {}
        for rs in outs:
            for k, v in rs[0].info["batch"]["phases"].items():
                ph[k] = ph.get(k, 0.0) + v
        tot = sum(ph.values())
        share = ", ".join(f"{k} {100 * v / tot:.0f} %" for k, v in ph.items())
        name = f"batched, batch={B} ({S} seeds)" + (", 1 thread" if threads == 1 else "")
        rows.append((name, w, c, share))
    print(f"{S} realisations, {V:.0f} km/h, l_re = {P.track.l_re} m, dt = {P.simulation.dt} s; "
          f"load average {load0:.2f} -> {os.getloadavg()[0]:.2f} (2 cores)")
    print(f"{'case':42s} {'wall (s)':>9s} {'CPU (s)':>8s} {'x one (wall)':>13s} "
          f"{'x one (CPU)':>12s}  phases (wall)")
    for name, w, c, share in rows:
        print(f"{name:42s} {w:9.2f} {c:8.2f} {w / one_w:13.2f} {c / one_c:12.2f}  {share}")


if __name__ == "__main__":
    main()
