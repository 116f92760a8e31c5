"""Copy detection's cost: `grade` of a class with copy detection against `--no-copies`, side by
side in the same run.

    .venv/bin/python benchmarks/bench_copies.py [--files 30] [--repeats 3] [--jobs 2]

The class is the first N honest files of tests/data/corpus20 (team workbooks saved by
LibreOffice or openpyxl, see its README). Each repeat runs both commands, alternating which goes
first, each into a fresh folder (nothing reused from an earlier run); the script prints each
time, the medians and their ratio (the goal: at most 1.2), in wall time and in CPU time (the
command's and its workers': the fairer measure on a machine other work shares).
"""

from __future__ import annotations

import argparse
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CORPUS = Path(__file__).resolve().parents[1] / "tests" / "data" / "corpus20" / "submissions"
CLI = Path(sys.executable).parent / "rocketsheet"


def run(folder: Path, out: Path, copies: bool, jobs: int) -> tuple[float, float]:
    """(wall seconds, CPU seconds of the command and its workers)."""
    if out.exists():
        shutil.rmtree(out)
    out.mkdir()
    cmd = [str(CLI), "grade", str(folder), "-o", str(out / "grades.csv"), "--jobs", str(jobs)]
    if not copies:
        cmd.append("--no-copies")
    t0, c0 = time.perf_counter(), resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(cmd, check=True, capture_output=True)
    c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (time.perf_counter() - t0,
            (c1.ru_utime - c0.ru_utime) + (c1.ru_stime - c0.ru_stime))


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
        cpu: dict[bool, list[float]] = {True: [], False: []}
        for i in range(args.repeats):
            for copies in ((True, False) if i % 2 else (False, True)):
                t, c = run(folder, Path(tmp) / f"out-{copies}", copies, args.jobs)
                times[copies].append(t)
                cpu[copies].append(c)
                print(f"repeat {i + 1}: {'copies   ' if copies else 'no copies'} {t:.2f} s "
                      f"({c:.2f} s of CPU)", flush=True)
    for what, d in (("wall", times), ("CPU", cpu)):
        with_c, without = statistics.median(d[True]), statistics.median(d[False])
        print(f"{len(honest)} files, --jobs {args.jobs}, {what} time: median {without:.2f} s "
              f"without copy detection, {with_c:.2f} s with it; ratio "
              f"{with_c / without:.3f} (goal <= 1.2)")


if __name__ == "__main__":
    main()
