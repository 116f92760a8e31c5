"""A student-style workbook at dt = 0.01 using POWER, IFERROR, ROUNDUP,
_xlfn.STDEV.S and & is evaluated by the fast engine for every cell (nothing falls back to
formulas.ExcelModel) and validates; its apogee is REFERENCE.md's 114.244 m at dt = 0.01.
(The time is measured side by side by benchmarks/bench_eval.py, not asserted here.)"""

from __future__ import annotations

import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

from bench_eval import student_style  # noqa: E402

from rocketsheet.engine import evaluate  # noqa: E402
from rocketsheet.grading import validate_workbook  # noqa: E402
from rocketsheet.xlsx.reader import read_workbook  # noqa: E402


def test_student_functions_need_no_fallback(tmp_path):
    path = student_style(tmp_path / "student.xlsx", 0.01, functions=True)
    wb = read_workbook(path)
    texts = " ".join(t for s in wb.sheets.values() for t in s.formulas.values())
    for used in ("POWER(", "IFERROR(", "ROUNDUP(", "_xlfn.STDEV.S(", '"&'):
        assert used in texts
    ev = evaluate(wb, "auto")
    assert ev.engine == "fast" and ev.fallback_cells == [] and ev.unknown_cells == []
    assert not ev.fell_back
    from rocketsheet.grading import Rubric
    rep = validate_workbook(wb, ev, rubric=Rubric(("numerical",)))   # its one method
    assert rep.passed, [c.message for c in rep.checks if not c.passed]
    assert round(ev.get("Numerical", 1, 5), 3) == 114.244        # REFERENCE.md, dt = 0.01
    assert ev.get("Numerical", 2, 7) == f"Apogee: {round(ev.get('Numerical', 1, 5), 1)} m"
    speeds = [ev.get("Numerical", r, 6) for r in range(16, 16 + 601)]
    assert abs(ev.get("Numerical", 1, 7) - statistics.stdev(speeds)) < 1e-9
