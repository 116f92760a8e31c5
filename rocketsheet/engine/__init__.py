"""Spreadsheet evaluation with Excel's semantics (see core for the engines)."""

from .core import ENGINES, Evaluation, EvaluationError, evaluate, evaluate_fast, shape_key
from .values import Cycle, Unsupported, XlErr, excel_equal

__all__ = ["ENGINES", "Evaluation", "EvaluationError", "evaluate", "evaluate_fast",
           "shape_key", "Cycle", "Unsupported", "XlErr", "excel_equal"]
