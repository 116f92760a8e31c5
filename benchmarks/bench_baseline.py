#!/usr/bin/env python3
"""`rocketsheet validate` of the answer key against an earlier build and LibreOffice, side by
side in one run: the speed claims of grading a workbook as a program (issue 19).

    python benchmarks/bench_baseline.py --baseline /path/to/old/venv/bin/rocketsheet
        [--runs 5] [--dt 0.05 0.001] [--no-libreoffice]

For each dt the answer key is built once, then these commands run interleaved (one run of
each in turn, after an untimed warm-up of each, so that a change in the machine's load falls
on all of them alike), each the median of --runs runs, whole process, Python start-up
included:

* `rocketsheet validate KEY` of this checkout;
* the same command of the ``--baseline`` build (another install of rocketsheet: the claim at
  dt 0.05 is at most 1.3 times its time);
* LibreOffice's recalculation of the same file (`soffice --convert-to xlsx`, every formula
  recalculated: the claim at dt 0.001 is at most half its time).

An earlier build for ``--baseline`` or ``--also``: ``bash benchmarks/old_build.sh REV DIR``
(not ``PYTHONPATH=tree``, which an editable install of this checkout overrides).

Prints wall and CPU seconds (user + system of the process and its children: the steadier
measure on a machine other work shares) and the ratios. The seconds belong to this machine
and this run; the ratios are the claim.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_eval import ENV, lo_profile, side_by_side  # noqa: E402

#: (dt, the ratio claimed against the baseline build, against LibreOffice)
CLAIMS = {0.05: ("baseline", 1.3), 0.001: ("libreoffice", 0.5)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--baseline", required=True,
                    help="the `rocketsheet` executable of the earlier build")
    ap.add_argument("--also", action="append", default=[], metavar="NAME=EXE",
                    help="another build to time alongside (e.g. the commit before a change)")
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--dt", type=float, nargs="*", default=[0.05, 0.001])
    ap.add_argument("--no-libreoffice", action="store_true")
    args = ap.parse_args()
    exe = str(Path(sys.executable).parent / "rocketsheet")
    soffice = None if args.no_libreoffice else shutil.which("soffice")
    work = Path(tempfile.mkdtemp(prefix="rocketsheet-baseline-"))
    ENV["PYTHONPYCACHEPREFIX"] = str(work / "pycache")
    profile = lo_profile(work) if soffice else None
    try:
        for dt in args.dt:
            key = work / f"key_dt{dt:g}.xlsx"
            subprocess.run([exe, "build", "--dt", f"{dt:g}", "-o", str(key)], check=True,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            # no time limit of validate's own: on a loaded machine a whole run at dt 0.001
            # may pass its default 60 s, and the benchmark is about the ratio
            limit = ["--timeout", "3600"]
            cmds = {"this build": [exe, "validate", str(key), *limit],
                    "baseline": [args.baseline, "validate", str(key), *limit]}
            for extra in args.also:
                name, _, other = extra.partition("=")
                cmds[name] = [other, "validate", str(key), *limit]
            if soffice:
                cmds["libreoffice"] = [soffice, f"-env:UserInstallation={profile}",
                                       "--headless", "--norestore", "--convert-to", "xlsx",
                                       "--outdir", str(work / "lo-out"), str(key)]
            got = side_by_side(cmds, args.runs)
            print(f"answer key, dt = {dt:g} s (median of {args.runs} runs)")
            mine = got["this build"]
            for name, m in got.items():
                if m is None:
                    print(f"  {name:12s} failed")
                    continue
                ratio = "" if name == "this build" or mine is None else (
                    f"   this build / {name}: {mine['seconds'] / m['seconds']:.2f} wall, "
                    f"{mine['cpu_s'] / m['cpu_s']:.2f} CPU")
                print(f"  {name:12s} {m['seconds']:6.2f} s wall {m['cpu_s']:6.2f} s CPU{ratio}")
            claim = CLAIMS.get(dt)
            if claim and got.get(claim[0]) and mine:
                r = mine["cpu_s"] / got[claim[0]]["cpu_s"]
                print(f"  claim: at most {claim[1]} x {claim[0]} (CPU): "
                      f"{r:.2f}, {'met' if r <= claim[1] else 'NOT met'}")
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
