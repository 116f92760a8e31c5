#!/usr/bin/env python3
"""Side-by-side timing: the fast engine, formulas.ExcelModel and LibreOffice.

Builds the workbooks, then for each one measures whole-process wall time and peak memory of
  * `rocketsheet validate FILE --engine fast`   (Python start-up included), its runs
    interleaved with LibreOffice's,
  * `rocketsheet validate FILE --engine formulas` (formulas.ExcelModel),
  * LibreOffice headless recalculation (`soffice --convert-to xlsx`, forced recalculation),
each the median of --runs runs, and a batch: `rocketsheet grade` of 30 dt = 0.05 submissions.
Prints a table of ratios against the fast engine. Every figure is measured in this run, on
this machine: the ratios are the claim, not the seconds.

    python benchmarks/bench_eval.py            # everything (ExcelModel at dt=0.001: minutes)
    python benchmarks/bench_eval.py --quick    # ExcelModel only where it takes seconds

Each time is the median of the runs (after one untimed warm-up run of each command), as
wall time and as CPU time (user + system of the process and its children): on a machine
shared with other work the CPU times are the steadier comparison. Python's bytecode is
cached (in the run's temporary folder), as for an installed package.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

MEASURE = r"""
import json, resource, subprocess, sys, time
t = time.monotonic()
limit = float(sys.argv[1])
try:
    p = subprocess.run(sys.argv[2:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                       timeout=limit)
except subprocess.TimeoutExpired:
    print(json.dumps({"rc": "timeout", "seconds": limit, "maxrss_mb": 0,
                      "err": f"stopped after {limit:g} s"}))
    raise SystemExit
ru = resource.getrusage(resource.RUSAGE_CHILDREN)
print(json.dumps({"rc": p.returncode, "seconds": time.monotonic() - t,
                  "cpu_s": ru.ru_utime + ru.ru_stime,
                  "maxrss_mb": ru.ru_maxrss / 1024,
                  "err": p.stderr.decode()[-300:]}))
"""


#: The environment of every timed process: Python's bytecode cached, as in an installed
#: package (pip compiles it; an environment with PYTHONDONTWRITEBYTECODE would recompile our
#: modules in every run), in a folder of this run (set in main).
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def side_by_side(cmds: dict, runs: int) -> dict:
    """``measure`` of each command, their runs interleaved (one run of each in turn), so that
    a change in the machine's load falls on all of them alike. name -> result."""
    out: dict = {}
    for name, cmd in cmds.items():
        subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=ENV)
    parts: dict = {name: [] for name in cmds}
    for _ in range(runs):
        for name, cmd in cmds.items():
            if name in out:
                continue                       # failed already
            r = measure(cmd, 1, warm=False)
            if r is None:
                out[name] = None
            else:
                parts[name].append(r)
    for name, rs in parts.items():
        if name not in out:
            out[name] = {"seconds": statistics.median(r["seconds"] for r in rs),
                         "cpu_s": statistics.median(r["cpu_s"] for r in rs),
                         "maxrss_mb": max(r["maxrss_mb"] for r in rs), "runs": runs}
    return out


def measure(cmd: list[str], runs: int, limit_s: float = 3600, warm: bool = True
            ) -> dict | None:
    """Median wall time and peak RSS of a whole process over ``runs`` runs, after one
    untimed run (bytecode written, LibreOffice's profile used once) when ``warm`` (None:
    failed or stopped after ``limit_s``)."""
    if warm:
        try:
            subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                           env=ENV, timeout=limit_s)
        except subprocess.TimeoutExpired:
            pass
    results = []
    for _ in range(runs):
        out = subprocess.run([sys.executable, "-c", MEASURE, str(limit_s), *cmd],
                             capture_output=True, text=True, env=ENV)
        r = json.loads(out.stdout)
        if r["rc"] == "timeout":
            return {"seconds": limit_s, "maxrss_mb": 0, "runs": 1, "stopped": True}
        if r["rc"] not in (0, 1):
            print(f"  {Path(cmd[0]).name} {' '.join(cmd[1:2])}... failed: "
                  f"{r['err'].strip().splitlines()[-1] if r['err'].strip() else r['rc']}",
                  file=sys.stderr)
            return None
        results.append(r)
    return {"seconds": statistics.median(r["seconds"] for r in results),
            "cpu_s": statistics.median(r["cpu_s"] for r in results),
            "maxrss_mb": max(r["maxrss_mb"] for r in results), "runs": runs}


def student_style(path: Path, dt: float, end_s: float = 6.0, functions: bool = False) -> Path:
    """A plain numerical sheet as a student writes it: 7 formula columns, rows to ``end_s``,
    the time column as 'previous + dt', parameters in named cells of column B.

    ``functions``: the drag squares the speed with POWER, the acceleration is guarded by
    IFERROR, and there are ROUNDUP, _xlfn.STDEV.S and "text" & number cells (each of these
    is a function a fast engine may lack, which would send its cells to formulas.ExcelModel)."""
    from openpyxl import Workbook
    wb = Workbook()
    ws = wb.active
    ws.title = "Numerical"
    params = [("Launch mass (kg)", 0.246), ("Mass after burnout (kg)", 0.225),
              ("Area (m^2)", 0.0020428206229968), ("rho (air density)", 1.22),
              ("Gravity Acceleration", 9.81), ("C (drag coefficient)", 0.95),
              ("Deltat", dt), ("Engine impulse", 17.0), ("Burn time", 1.65)]
    for i, (label, value) in enumerate(params, start=1):
        ws.cell(i, 1, label)
        ws.cell(i, 2, value)
    ws["A10"], ws["B10"] = "Thrust (N)", "=B8/B9"
    ws["D1"] = "Apogee (m)"
    head = ["Time (s)", "Thrust (N)", "Drag (N)", "Net force (N)", "Acceleration (m/s^2)",
            "Speed (m/s)", "Height (m)"]
    top = 15
    for j, h in enumerate(head, start=1):
        ws.cell(top, j, h)
    n = int(round(end_s / dt)) + 1
    first, last = top + 1, top + n
    for k in range(n):
        r = first + k
        p = r - 1
        ws[f"A{r}"] = 0 if k == 0 else f"=A{p}+$B$7"
        ws[f"B{r}"] = f"=IF(A{r}<=$B$9,$B$10,0)"
        if functions:
            ws[f"C{r}"] = 0 if k == 0 else f"=-0.5*$B$6*$B$4*$B$3*POWER(F{p},2)"
            ws[f"E{r}"] = f"=IFERROR(D{r}/IF(B{r}>0,$B$1,$B$2),0)"
            ws[f"H{r}"] = f"=ROUNDUP(G{r},2)"
        else:
            ws[f"C{r}"] = 0 if k == 0 else f"=-0.5*$B$6*$B$4*$B$3*F{p}^2"
            ws[f"E{r}"] = f"=D{r}/IF(B{r}>0,$B$1,$B$2)"
        ws[f"D{r}"] = f"=B{r}-IF(B{r}>0,$B$1,$B$2)*$B$5+C{r}"
        ws[f"F{r}"] = 0 if k == 0 else f"=F{p}+E{r}*$B$7"
        ws[f"G{r}"] = 0 if k == 0 else f"=G{p}+F{r}*$B$7"
    ws["E1"] = f"=MAX(G{first}:G{last})"
    if functions:
        ws["G1"] = f"=_xlfn.STDEV.S(F{first}:F{last})"
        ws["G2"] = '="Apogee: "&ROUND(E1,1)&" m"'
    wb.save(path)
    return path


def lo_profile(folder: Path) -> str:
    from rocketsheet.xlsx.libreoffice import _RECALC_ALWAYS
    user = folder / "lo-profile" / "user"
    user.mkdir(parents=True, exist_ok=True)
    (user / "registrymodifications.xcu").write_text(_RECALC_ALWAYS)
    return (folder / "lo-profile").as_uri()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--quick", action="store_true",
                    help="formulas.ExcelModel at dt = 0.05 only")
    ap.add_argument("--full", action="store_true",
                    help="also formulas.ExcelModel on the dt = 0.001 key (far over 30 min)")
    ap.add_argument("--json", type=Path, help="also write the results here")
    ap.add_argument("--formulas-limit", type=float, default=900,
                    help="stop one formulas.ExcelModel run after this many seconds")
    ap.add_argument("--only", metavar="TEXT",
                    help="only the workbooks whose label contains TEXT (e.g. 'key, dt = 0.001'), "
                         "and no batch")
    args = ap.parse_args()
    exe = shutil.which("rocketsheet") or str(Path(sys.executable).parent / "rocketsheet")
    soffice = shutil.which("soffice")
    work = Path(tempfile.mkdtemp(prefix="rocketsheet-bench-"))
    ENV["PYTHONPYCACHEPREFIX"] = str(work / "pycache")
    profile = lo_profile(work) if soffice else None
    books = []
    for dt in (0.05, 0.01, 0.001):
        if args.only and f"dt = {dt}" not in args.only and "dt" in args.only:
            continue
        key = work / f"key_dt{dt}.xlsx"
        subprocess.run([exe, "build", "--dt", str(dt), "-o", str(key)], check=True,
                       stdout=subprocess.DEVNULL)
        books.append((f"key, dt = {dt}", key, dt))
        books.append((f"student-style, dt = {dt}", student_style(work / f"student_dt{dt}.xlsx",
                                                                dt), dt))
        if dt == 0.01:
            books.append(("student, POWER IFERROR ROUNDUP STDEV.S &, dt = 0.01",
                          student_style(work / "functions_dt0.01.xlsx", dt, functions=True),
                          dt))
    from rocketsheet.engine.core import evaluate
    from rocketsheet.xlsx.reader import read_workbook
    rows = []
    if args.only:
        books = [b for b in books if args.only in b[0]]
    for label, path, dt in books:
        cells = read_workbook(path).formula_count
        row = {"workbook": label, "formula_cells": cells}
        cmds = {"fast": [exe, "validate", str(path), "--engine", "fast"]}
        if soffice:
            cmds["libreoffice"] = [soffice, f"-env:UserInstallation={profile}", "--headless",
                                   "--norestore", "--convert-to", "xlsx", "--outdir",
                                   str(work / "lo-out"), str(path)]
        row.update(side_by_side(cmds, args.runs))
        # formulas.ExcelModel: 3 runs where a run takes seconds, 1 where it takes minutes
        slow = dt == 0.001 or (dt == 0.01 and label.startswith("key"))
        skip = (args.quick and dt < 0.05) or (dt == 0.001 and label.startswith("key")
                                              and not args.full)
        if not skip:
            row["formulas"] = measure([exe, "validate", str(path), "--engine", "formulas"],
                                      1 if slow else args.runs, args.formulas_limit,
                                      warm=not slow)
        else:
            row["formulas_skipped"] = True
        ev = evaluate(read_workbook(path), "fast")     # the engines agree (differential test)
        row["engine"] = ev.engine
        rows.append(row)
        print(_line(row), flush=True)
    # batch: 30 dt = 0.05 student-style submissions, graded on all cores
    batch = None
    if not args.only:
        subs = work / "class"
        subs.mkdir()
        for i in range(30):
            student_style(subs / f"team{i:02d}.xlsx", 0.05)
        batch = measure([exe, "grade", str(subs), "-o", str(work / "grades.csv"),
                         "--regrade"], args.runs)
    result = {"machine": machine(), "rows": rows, "batch_30_dt0.05": batch}
    print()
    print(table(result))
    if args.json:
        args.json.write_text(json.dumps(result, indent=2))
    shutil.rmtree(work, ignore_errors=True)


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    lo = ""
    if shutil.which("soffice"):
        lo = subprocess.run(["soffice", "--version"], capture_output=True, text=True).stdout
    return (f"{cpu}, {os.cpu_count()} CPUs, Python {platform.python_version()}, "
            f"{lo.strip() or 'no LibreOffice'}")


def _fmt(m: dict | None) -> str:
    if m and m.get("stopped"):
        return f"stopped after {m['seconds']:.0f} s"
    if m is None:
        return "failed"
    return f"{m['seconds']:.2f} s ({m.get('cpu_s', 0):.2f} s CPU) / {m['maxrss_mb']:.0f} MB"


def _ratio(a: dict | None, b: dict | None, key: str = "seconds") -> str:
    if not a or not b or not b.get(key):
        return "-"
    return f"{'> ' if a.get('stopped') else ''}{a[key] / b[key]:.1f}x"


def _share(a: dict | None, b: dict | None, key: str) -> str:
    """a's time as a fraction of b's (fast engine / LibreOffice)."""
    if not a or not b or not b.get(key):
        return "-"
    return f"{a[key] / b[key]:.2f}"


def _fmt_formulas(row) -> str:
    if row.get("formulas_skipped"):
        return "not run"
    m = row.get("formulas")
    return _fmt(m) + (" (1 run)" if m and m["runs"] == 1 else "")


def _line(row) -> str:
    return (f"{row['workbook']:<26} {row['formula_cells']:>7} cells  fast {_fmt(row['fast'])}"
            f"  formulas {_fmt_formulas(row)}  LibreOffice {_fmt(row.get('libreoffice'))}")


def table(result: dict) -> str:
    lines = [f"Machine: {result['machine']}", "",
             "| workbook | formula cells | fast engine (whole process) | formulas.ExcelModel "
             "| LibreOffice recalculation | ExcelModel / fast | LibreOffice / fast "
             "| fast / LibreOffice, wall | fast / LibreOffice, CPU |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in result["rows"]:
        lo = r.get("libreoffice")
        lines.append(f"| {r['workbook']} | {r['formula_cells']} | {_fmt(r['fast'])} | "
                     f"{_fmt_formulas(r)} | {_fmt(lo)} | "
                     f"{_ratio(r.get('formulas'), r['fast'])} | "
                     f"{_ratio(lo, r['fast'])} | {_share(r['fast'], lo, 'seconds')} | "
                     f"{_share(r['fast'], lo, 'cpu_s')} |")
    b = result["batch_30_dt0.05"]
    if b is None:
        return "\n".join(lines)
    lines += ["", f"Batch: `rocketsheet grade` of 30 student-style dt = 0.05 workbooks on "
              f"{os.cpu_count()} cores: {b['seconds']:.2f} s (median of {b['runs']})."]
    return "\n".join(lines)


if __name__ == "__main__":
    main()
