"""Copy detection's cost: `grade` of a class with copy detection against `--no-copies`, side by
side in the same run.

    .venv/bin/python benchmarks/bench_copies.py [--files 30] [--repeats 3] [--jobs 2]

The class is the first N honest files of tests/data/corpus20 (team workbooks saved by
LibreOffice or openpyxl, see its README). Each repeat runs both commands, alternating which goes
first, each into a fresh folder (nothing reused from an earlier run); the script prints each
time, the medians and their ratio (the goal: at most 1.2).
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

CORPUS = Path(__file__).resolve().parents[1] / "tests" / "data" / "corpus20" / "submissions"
CLI = Path(sys.executable).parent / "rocketsheet"


def run(folder: Path, out: Path, copies: bool, jobs: int) -> float:
    if out.exists():
        shutil.rmtree(out)
    out.mkdir()
    cmd = [str(CLI), "grade", str(folder), "-o", str(out / "grades.csv"), "--jobs", str(jobs)]
    if not copies:
        cmd.append("--no-copies")
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--files", type=int, default=30)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "class"
        folder.mkdir()
        honest = sorted(p for p in CORPUS.glob("t??.xlsx"))[:args.files]
        for p in honest:
            shutil.copy(p, folder / p.name)
        times: dict[bool, list[float]] = {True: [], False: []}
        for i in range(args.repeats):
            for copies in ((True, False) if i % 2 else (False, True)):
                t = run(folder, Path(tmp) / f"out-{copies}", copies, args.jobs)
                times[copies].append(t)
                print(f"repeat {i + 1}: {'copies   ' if copies else 'no copies'} {t:.2f} s")
    with_c, without = statistics.median(times[True]), statistics.median(times[False])
    print(f"{len(honest)} files, --jobs {args.jobs}: median {without:.2f} s without copy "
          f"detection, {with_c:.2f} s with it; ratio {with_c / without:.3f} (goal <= 1.2)")


if __name__ == "__main__":
    main()
