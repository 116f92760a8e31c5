#!/usr/bin/env python3
"""Time `rocketsheet flights --monte-carlo N` against a one-sample-at-a-time baseline.

    python benchmarks/bench_montecarlo.py [--samples 10000] [--runs 3]

For each model (the closed form; the Estes D12 thrust curve) it times the vectorised
``monte_carlo`` for N samples (median of --runs, in this process) and a baseline that predicts
the same draws one sample at a time with the same model code (scalar calls; the curve baseline
runs a subset and is scaled to N). The ratio is the claim; the seconds belong to this machine.
It also checks that two runs with the same seed agree to the last digit.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from rocketsheet.model.flights import FlightModel, monte_carlo
from rocketsheet.model.motors import preset_motor
from rocketsheet.model.presets import load_preset


def _median_time(fn, runs: int) -> tuple[float, object]:
    times, out = [], None
    for _ in range(runs):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=10_000)
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    p = load_preset("figure23")
    print(f"N = {args.samples}, median of {args.runs} runs")
    print(f"{'model':<28}{'vectorised':>12}{'one at a time':>16}{'ratio':>9}  reproducible")
    for label, model, subset in (("closed form (numerical)", FlightModel(p), args.samples),
                                 ("thrust curve Estes_D12", FlightModel(
                                     p, motor=preset_motor("Estes_D12")), 50)):
        vec_s, mc = _median_time(lambda: monte_carlo(model, args.samples, 1), args.runs)
        again = monte_carlo(model, args.samples, 1)
        same = np.array_equal(mc.apogee_m, again.apogee_m) and mc.mean_m == again.mean_m
        rng = np.random.default_rng(1)
        mass = rng.normal(0.2397, 0.0058, subset)
        bt = rng.normal(2.153, 0.202, subset)
        factor = rng.normal(1.0, 0.03, subset)
        cd = rng.uniform(0.77, 0.95, subset)

        def one_at_a_time():
            return [model.predict(mass[i], bt[i], cd[i], factor[i])["apogee_m"]
                    for i in range(subset)]
        base_s, _ = _median_time(one_at_a_time, 1 if subset < args.samples else args.runs)
        base_s *= args.samples / subset
        scaled = "" if subset == args.samples else f" (from {subset})"
        print(f"{label:<28}{vec_s:>11.3f}s{base_s:>15.2f}s{base_s / vec_s:>8.0f}x  "
              f"{'yes' if same else 'NO'}{scaled}")


if __name__ == "__main__":
    main()
