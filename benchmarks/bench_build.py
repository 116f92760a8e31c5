#!/usr/bin/env python3
"""How long `rocketsheet build` takes, whole process, and where the time goes.

    python benchmarks/bench_build.py [--runs 5] [--dt 0.05 0.01]

For each dt: the median wall time of `rocketsheet build --dt DT -o FILE --force` as a whole
process (Python start-up included), beside the median of a bare `python -c "import openpyxl,
numpy"` start-up measured in the same run (the floor any build pays), and in-process the
seconds of each step: laying out the sheets, computing the cached values, saving, writing the
cached values. The seconds belong to this machine and this run.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def _whole_process(cmd: list[str], runs: int) -> float:
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def _steps(dt: float, out: Path) -> dict[str, float]:
    from rocketsheet.model.presets import resolve_scenario
    from rocketsheet.sheets.builder import build_workbook
    from rocketsheet.sheets.values import workbook_values
    from rocketsheet.xlsx.cache import write_cached_values
    scenario = resolve_scenario(overrides={"dt_s": dt})
    t0 = time.perf_counter()
    wb = build_workbook(scenario)
    t1 = time.perf_counter()
    values = workbook_values(wb)
    t2 = time.perf_counter()
    wb.save(out)
    t3 = time.perf_counter()
    n = write_cached_values(out, values)
    t4 = time.perf_counter()
    return {"layout": t1 - t0, "values": t2 - t1, "save": t3 - t2, "cache": t4 - t3,
            "cells": n}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--dt", type=float, nargs="*", default=[0.05, 0.01])
    args = ap.parse_args()
    exe = shutil.which("rocketsheet") or str(Path(sys.executable).parent / "rocketsheet")
    floor = _whole_process([sys.executable, "-c", "import openpyxl, numpy"], args.runs)
    print(f"Python start-up with openpyxl and numpy: {floor:.2f} s (median of {args.runs})")
    print("| dt (s) | formula cells | whole `build` | layout | values | save | cache write |"
          " build / start-up |")
    print("|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as d:
        for dt in args.dt:
            out = Path(d) / f"k{dt}.xlsx"
            whole = _whole_process([exe, "build", "--dt", f"{dt:g}", "-o", str(out),
                                    "--force"], args.runs)
            s = _steps(dt, Path(d) / f"s{dt}.xlsx")
            print(f"| {dt:g} | {s['cells']} | {whole:.2f} s | {s['layout']:.2f} s | "
                  f"{s['values']:.2f} s | {s['save']:.2f} s | {s['cache']:.2f} s | "
                  f"{whole / floor:.1f}x |")


if __name__ == "__main__":
    main()
