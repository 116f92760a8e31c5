"""Roster build speed: 30 teams' templates and keys against single builds, in the same run.

    .venv/bin/python benchmarks/bench_roster.py [--teams 30]

Prints the time of one `build` (key and template, the baseline), the time of the roster build
of N teams with keys, and the ratio of the roster build to N times the baseline.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from rocketsheet.sheets.builder import build_workbook, write_workbook
from rocketsheet.grading.roster import build_roster, parse_roster
from rocketsheet.model.presets import paper_scenario


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--teams", type=int, default=30)
    n = ap.parse_args().teams
    base = paper_scenario()
    text = "team,name,rest-mass\n" + "".join(f"t{i:02d},Team {i},{0.200 + 0.003 * i:.3f}\n"
                                             for i in range(1, n + 1))
    roster = parse_roster(text, base)
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        for student in (True, False):
            write_workbook(build_workbook(base, student=student),
                           Path(tmp) / f"single-{student}.xlsx")
        single = time.perf_counter() - t0
        t0 = time.perf_counter()
        build_roster(roster, Path(tmp) / "roster", b"benchmark-secret-0123456789", keys=True)
        total = time.perf_counter() - t0
    print(f"baseline: one template + one key in {single:.2f} s")
    print(f"roster: {n} templates + {n} keys in {total:.2f} s "
          f"({total / (2 * n):.3f} s per file); ratio to {n} x baseline: "
          f"{total / (n * single):.2f}")


if __name__ == "__main__":
    main()
