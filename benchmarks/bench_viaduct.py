"""Benchmark: the paper's track and train over viaducts of 1, 2, 5 and 10 spans of 25 m.

350 km/h, irregularity on, the converged setting (0.64 m rail elements, dt = 0.5 ms; 1 m deck
elements), approach track of about 25 m at both ends (rounded so that the rail holds a whole
number of elements). Monolithic Woodbury stepper with its compiled loop. The table gives the
DOFs, the steps, the wall time and the cost per step and per DOF, whose ratio to the one-span
row (measured in the same run) shows how the cost grows with the DOFs. JIT compilation is
excluded (one warm-up run).

Measured (2 shared CPUs, load average 1.9; the goal is 10 spans in <= 8 s)::

    spans   DOFs  steps  wall (s)  us/step ns/step/DOF ratio to 1 span
        1    450  13161      0.58     43.8       97.33            1.00
        2    617  13675      0.83     61.0       98.85            1.02
        5   1118  15216      1.75    115.1      102.98            1.06
       10   1953  17786      3.70    208.2      106.60            1.10

A second table times the stepper's set-up against the dense base inverse it no longer
forms: per span count, the CPU time and memory of the dense ``S_b^-1`` (n x n, the baseline,
computed here from the same factor) and of the contact window the capacitance reads
(:func:`ttb.solvers._factor.contact_inverse`), for the full train and for one car, up to 40
spans (the dense inverse is skipped beyond 20).

Run: .venv/bin/python benchmarks/bench_viaduct.py [repeats]
"""

import dataclasses
import math
import os
import statistics
import sys
import time

import ttb

SPANS = (1, 2, 5, 10)
L_SPAN = 25.0
SPEED = 350.0


def viaduct(n: int) -> ttb.Model:
    p = ttb.recommended_parameters()
    l_re = p.track.l_re
    l_r = l_re * math.ceil((n * L_SPAN + 2 * 25.0) / l_re - 1e-9)
    span = ttb.Span(length=L_SPAN, EI=p.bridge.EI_b, mass=p.bridge.m_b_per_length,
                    damping=p.bridge.xi_b, n_elements=25)
    bridge = ttb.Bridge(spans=[span] * n, approach=(l_r - n * L_SPAN) / 2)
    car = ttb.Car(dataclasses.replace(p.vehicle, n_v=1))
    return ttb.Model(bridge=bridge, train=ttb.Train([car] * p.vehicle.n_v),
                     track=dataclasses.replace(p.track, l_r=l_r), irregularity=p.irregularity,
                     simulation=p.simulation)


def main(repeats: int = 1) -> None:
    ttb.simulate(viaduct(1), SPEED, t_end=0.2)  # warm-up (JIT)
    rows = []
    for n in SPANS:
        m = viaduct(n)
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            r = ttb.simulate(m, SPEED)
            times.append(time.perf_counter() - t0)
        rows.append((n, r.info["n_dof"], r.t.size, statistics.median(times)))
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"{SPEED:g} km/h, spans of {L_SPAN:g} m, 2 CPUs shared; load average {load:.2f}")
    print(f"{'spans':>5} {'DOFs':>6} {'steps':>6} {'wall (s)':>9} {'us/step':>8} "
          f"{'ns/step/DOF':>11} {'ratio to 1 span':>15}")
    base = rows[0][3] / rows[0][2] / rows[0][1]
    for n, dof, steps, w in rows:
        per = w / steps / dof
        print(f"{n:>5} {dof:>6} {steps:>6} {w:>9.2f} {1e6 * w / steps:>8.1f} {1e9 * per:>11.2f} "
              f"{per / base:>15.2f}")


def _cpu(fn):
    t = time.process_time()
    out = fn()
    return time.process_time() - t, out


def setup_table() -> None:
    """Set-up of the stepper's inverse: dense baseline against the contact window."""
    from ttb.crossing_model import build_model_crossing
    from ttb.solvers import _factor
    from ttb.solvers.monolithic import Stepper

    print("\nset-up of the base inverse (CPU s, MB): dense S_b^-1 (baseline) | contact window")
    print(f"{'spans':>5} {'DOFs':>6} {'dense s':>8} {'dense MB':>9} {'train':>6} "
          f"{'window s':>9} {'window MB':>10} {'cw':>5} {'x dense (s)':>11} {'x dense (MB)':>12}")
    for n in (1, 2, 5, 10, 20, 40):
        for cars in (8, 1):
            m = viaduct(n)
            if cars == 1:
                m = dataclasses.replace(m, train=ttb.Train(list(m.train.vehicles[:1])))
            st = Stepper(build_model_crossing(m, SPEED), "coupled")
            n_tb = st.n_tb
            if cars == 8 and n <= 20:
                _factor._CACHE.clear()
                t_d, G = _cpu(lambda st=st: _factor.base_inverse(st._base))
                mb_d = G.nbytes / 2**20
                del G
            elif cars == 8:
                t_d = mb_d = float("nan")
            _factor._CACHE.clear()
            st._win = None
            t_w, (Gc, _, cw) = _cpu(st.contact_window)
            mb_w = Gc.nbytes / 2**20
            print(f"{n:>5} {n_tb:>6} {t_d:>8.3f} {mb_d:>9.1f} {cars:>6} {t_w:>9.3f} "
                  f"{mb_w:>10.2f} {cw:>5} {t_w / t_d:>11.3f} {mb_w / mb_d:>12.4f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 1)
    setup_table()
