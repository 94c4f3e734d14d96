"""Benchmark of ``trackforce sweep`` (issue 16's performance goals), all figures in one process.

    PYTHONPATH=. python tools/bench_sweep.py [--cases 64] [--duration 10] [--rounds 5] [--ray]

Prints, for a sweep of CASES cases of a DURATION s step steer (the paper vehicle, friction x
steer ratio): the wall time of the local backend with 1 thread, 2 threads and 2 processes, and
with --ray a local Ray instance of 2 CPUs (after its start-up); and the per-case overhead
(building and compiling the model, ``RunResult.compile_time``) against the stepping time.
ROUNDS rounds each time the three local backends one after the other; the times are medians
over the rounds and the speed-ups medians of the per-round ratios (as ``trackforce bench``: a
shared machine changes speed by 2x within seconds, so a ratio of two lone timings swings).
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def base(duration: float) -> dict:
    return {"run": {"duration": duration}, "vehicle": {"model": "paper"},
            "input": {"time": [0.0, 1.0, 3.0, 3.2, duration],
                      "right": [0.0, 5.56, 5.56, 4.5, 4.5], "left": [0.0, 5.56, 5.56, 5.56, 5.56]}}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=64)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--ray", action="store_true")
    ap.add_argument("--verbose", action="store_true", help="every round's times")
    args = ap.parse_args()

    from trackforce.scenario import runner
    from trackforce.sweep import load_cases, run_sweep

    n = args.cases
    grid = {"terrain.friction": np.linspace(0.5, 0.9, n // 8).round(4).tolist(),
            "input.scale_left": np.linspace(1.0, 1.3, 8).round(4).tolist()}
    run_sweep(base(args.duration), {"terrain.friction": [0.9]})          # kernels loaded before timing
    local = (("local, 1 thread", dict(jobs=1)), ("local, 2 threads", dict(jobs=2)),
             ("local, 2 processes", dict(jobs=2, workers="processes")))
    rounds = {label: [] for label, _ in local}
    for _ in range(args.rounds):
        for label, kw in local:
            t0 = time.perf_counter()
            run_sweep(base(args.duration), grid, **kw)
            rounds[label].append(time.perf_counter() - t0)
    one = np.array(rounds["local, 1 thread"])
    if args.verbose:
        for label, t in rounds.items():
            print(label, " ".join(f"{v:.2f}" for v in t))
    times = {label: float(np.median(t)) for label, t in rounds.items()}
    speedup = {label: float(np.median(one / np.array(t))) for label, t in rounds.items()}
    if args.ray:
        import ray
        t0 = time.perf_counter()
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
        start = time.perf_counter() - t0
        run_sweep(base(args.duration), {"terrain.friction": [0.9]}, backend="ray")  # workers warm
        t0 = time.perf_counter()
        run_sweep(base(args.duration), grid, backend="ray")
        times["ray local, 2 CPUs"] = time.perf_counter() - t0
        print(f"ray start-up: {start:.1f} s")
    _, cases, _ = load_cases(base(args.duration), {"terrain.friction": [0.7]})
    results = [runner.run_scenario(cases[0].scenario, keep=False) for _ in range(3)]
    build = np.median([r.compile_time for r in results])
    step = np.median([r.wall_time for r in results])
    for label, t in times.items():
        ratio = speedup.get(label, times["local, 1 thread"] / t)
        print(f"{label:22s} {t:7.2f} s  ({ratio:.2f}x one thread, {1e3 * t / n:.0f} ms per case)")
    print(f"per case: build + compile {1e3 * build:.0f} ms, stepping {1e3 * step:.0f} ms "
          f"({100 * build / step:.0f} % overhead)")


if __name__ == "__main__":
    main()
