"""Compatibility shim: the engine now lives in :mod:`rocketsheet.engine`."""

from .engine import ENGINES, Evaluation, EvaluationError, evaluate, evaluate_fast, shape_key
from .engine.parse import MAX_DEPTH, MAX_FORMULA_CHARS, parse
from .engine.values import Cycle, Unsupported, XlErr, excel_equal


def evaluate_formulas(wb) -> Evaluation:
    """formulas.ExcelModel on the whole file (inside the file guard)."""
    return evaluate(wb, "formulas")


__all__ = ["ENGINES", "Evaluation", "EvaluationError", "evaluate", "evaluate_fast",
           "evaluate_formulas", "shape_key", "parse", "Cycle", "Unsupported", "XlErr",
           "excel_equal", "MAX_DEPTH", "MAX_FORMULA_CHARS"]
