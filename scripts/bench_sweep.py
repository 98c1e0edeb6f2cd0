#!/usr/bin/env python3
"""Benchmark of `oculomotor-fmu sweep` on a local Dask cluster: coupled saccades per second
with 1 and 2 worker processes, and the fixed start-up cost (cluster, scatter of the FMUs,
first instances), measured side by side in one run, with the in-process master (no Dask) as
the baseline.

Each configuration runs sweeps of N_SMALL and N_LARGE saccades (the default 0.5 s at a
0.1 ms step); the rate is (N_LARGE - N_SMALL) / (T_LARGE - T_SMALL) and the start-up cost
T_SMALL - N_SMALL / rate. The configurations are interleaved over ROUNDS rounds and the
medians printed. Not a test: the figures depend on the machine and its load.

  .venv/bin/python scripts/bench_sweep.py [--fmu-dir target/fmu] [--rounds 3]
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from oculomotor_fmu.fmus import FmuFiles, default_stop_time
from oculomotor_fmu.master import CoupledSaccade
from oculomotor_fmu.parameters import ParameterSpace
from oculomotor_fmu.sweep import parse_grid, run_sweep

N_SMALL, N_LARGE = 4, 24
STEP = 1e-4


def amplitudes(n: int) -> str:
    return ",".join(str(1 + (k % 40)) for k in range(n))


def timed_sweep(fmus: FmuFiles, n: int, workers: int, stop: float) -> float:
    grid = parse_grid(ParameterSpace.of(fmus), amplitudes(n), [])
    started = time.perf_counter()
    rows = run_sweep(fmus, grid, stop, STEP, workers=workers, progress=False)
    elapsed = time.perf_counter() - started
    assert len(rows) == n and not any(r["error"] for r in rows)
    return elapsed


def in_process_rate(fmus: FmuFiles, n: int, stop: float) -> float:
    master = CoupledSaccade(fmus)
    try:
        started = time.perf_counter()
        for k in range(n):
            master.run(float(1 + k % 40), stop_time=stop, step_size=STEP)
        return n / (time.perf_counter() - started)
    finally:
        master.close()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fmu-dir", type=Path, default=Path("target") / "fmu")
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    fmus = FmuFiles.at(args.fmu_dir)
    stop = default_stop_time(fmus.eye)

    results: dict[str, list[tuple[float, float]]] = {"1 worker": [], "2 workers": []}
    baseline = []
    for _ in range(args.rounds):
        baseline.append(in_process_rate(fmus, N_SMALL * 2, stop))
        for label, workers in (("1 worker", 1), ("2 workers", 2)):
            small = timed_sweep(fmus, N_SMALL, workers, stop)
            large = timed_sweep(fmus, N_LARGE, workers, stop)
            rate = (N_LARGE - N_SMALL) / (large - small)
            results[label].append((rate, small - N_SMALL / rate))

    base = statistics.median(baseline)
    print(f"coupled saccades of {stop:g} s at a {STEP:g} s step, median of {args.rounds} rounds "
          f"(sweeps of {N_SMALL} and {N_LARGE} saccades each):")
    print(f"  in-process master, no Dask:   {base:6.1f} saccades/s")
    one = statistics.median(r for r, _ in results["1 worker"])
    for label, runs in results.items():
        rate = statistics.median(r for r, _ in runs)
        startup = statistics.median(s for _, s in runs)
        print(f"  local cluster, {label:<9}:   {rate:6.1f} saccades/s "
              f"({rate / base:4.2f} x in-process, {rate / one:4.2f} x 1 worker), "
              f"fixed start-up {startup:4.2f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
