#!/usr/bin/env python3
"""The cost of one re-evaluation (engine.program.Program.rerun) against the first evaluation,
on the answer key at dt = 0.001 s: the grader re-runs each part on three other input sets, so
one re-run must cost at most a fifth of the first evaluation (issue 19).

Measured in this process, in CPU seconds (the steadier measure on a machine other work
shares), with the cyclic garbage collector off as in the grader's worker (grading.worker),
each the median of --runs runs: the first evaluation is
``evaluate(wb, "fast")`` of a freshly read workbook (reading excluded); a re-run changes the
drag coefficient (every drag, force, speed and height cell depends on it) and, separately,
every physical input at once (an input set as the grader draws one, dt kept), that input
set again as the grader asks for it (``want``: the speed and height columns and the apogee,
so the sheets that only read the table are not computed) and, separately, the time step
(every table cell depends on it: the worst case). Every re-run but the first changes other
cells than the one before it, so each pays for finding what to compute, as the grader's
first re-run of a part does. Prints the ratios; the ratios are the claim.

    python benchmarks/bench_rerun.py [--dt 0.001] [--runs 5]
"""

from __future__ import annotations

import argparse
import gc
import statistics
import tempfile
import time
from pathlib import Path

from rocketsheet.engine.core import evaluate
from rocketsheet.engine.program import Program
from rocketsheet.model.presets import resolve_scenario
from rocketsheet.sheets import layout
from rocketsheet.sheets.builder import build_workbook, write_workbook
from rocketsheet.xlsx.reader import read_workbook


def _cell(key: str):
    """(sheet, row, col) of a Numerical input, from the layout (the data the builder reads)."""
    from rocketsheet.engine.address import parse_ref
    r, c = parse_ref(layout.NUMERICAL.cell(key).ref)
    return (layout.NUMERICAL.title, r, c)


def _wanted(wb) -> list:
    """The cells the grader's re-run of the Numerical table asks for: its speed and height
    columns and its apogee (grading.behaviour.check_table), from the layout."""
    from rocketsheet.engine.address import col_index
    t = layout.NUMERICAL.table
    title = layout.NUMERICAL.title
    formulas = wb.sheets[title].formulas
    cols = [col_index(t.col_letter(k)) for k in ("speed", "height")]
    return [(title, r, c) for c in cols for r, c2 in sorted(formulas)
            if c2 == c and r >= t.first_row] + [_cell("apogee")]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dt", type=float, default=0.001)
    ap.add_argument("--runs", type=int, default=5)
    a = ap.parse_args()
    gc.disable()                   # as every validate and grade runs: in a worker without it
    scenario = resolve_scenario(None, None, {"dt_s": a.dt})
    with tempfile.TemporaryDirectory() as tmp:
        path = write_workbook(build_workbook(scenario), Path(tmp) / "key.xlsx")
        first, cd_runs, set_runs, want_runs, again_runs, dt_runs = [], [], [], [], [], []
        #: an input set as the grader draws one: every physical input moved, dt kept
        other = {"m_rest": 0.24, "payload": 0.012, "mp": 0.022, "diameter": 0.05,
                 "rho": 1.2, "g": 9.8, "cd": 0.9, "impulse": 17.5, "burn_time": 1.6}
        for k in range(a.runs):
            wb = read_workbook(path)
            t = time.process_time()
            ev = evaluate(wb, "fast")
            first.append(time.process_time() - t)
            prog = Program(wb, ev)
            prog.rerun({_cell("cd"): 0.9})        # the first re-run builds the indexes
            want = _wanted(wb)
            t = time.process_time()
            prog.rerun({_cell("cd"): 0.8 + 0.01 * k})
            cd_runs.append(time.process_time() - t)
            t = time.process_time()
            prog.rerun({_cell(key): v * (1 + 0.001 * k) for key, v in other.items()})
            set_runs.append(time.process_time() - t)
            t = time.process_time()
            prog.rerun({_cell(key): v * (1 - 0.001 * k) for key, v in other.items()},
                       want=want)
            want_runs.append(time.process_time() - t)
            t = time.process_time()          # the grader's next input set: the same cells
            prog.rerun({_cell(key): v * (1 + 0.002 * k) for key, v in other.items()},
                       want=want)
            again_runs.append(time.process_time() - t)
            t = time.process_time()
            prog.rerun({_cell("dt"): a.dt * 1.5})
            dt_runs.append(time.process_time() - t)
            n = wb.formula_count
    f, c, o, w, g, d = (statistics.median(x)
                        for x in (first, cd_runs, set_runs, want_runs, again_runs, dt_runs))
    print(f"answer key at dt = {a.dt:g} s: {n} formula cells, median of {a.runs} runs")
    print(f"first evaluation          {f:8.3f} s   1.00")
    print(f"re-run, Cd changed        {c:8.3f} s   {c / f:.2f}")
    print(f"re-run, an input set      {o:8.3f} s   {o / f:.2f}   (every dependent)")
    print(f"re-run, as the grader     {w:8.3f} s   {w / f:.2f}   (what the grader runs)")
    print(f"  its next input set      {g:8.3f} s   {g / f:.2f}   (the same cells: plan kept)")
    print(f"re-run, dt changed        {d:8.3f} s   {d / f:.2f}   (every cell again)")
    print(f"claim, an input set as the grader runs it at most 0.20 of the first: "
          f"{'met' if w / f <= 0.20 else 'NOT met'}")


if __name__ == "__main__":
    main()
