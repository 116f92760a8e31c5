"""Spreadsheet evaluation with Excel's semantics (see core for the engines)."""

from .core import ENGINES, Evaluation, evaluate, evaluate_fast, shape_key
from ..errors import EvaluationError
from ..errors import Cycle, Unsupported
from .values import XlErr, excel_equal

__all__ = ["ENGINES", "Evaluation", "EvaluationError", "evaluate", "evaluate_fast",
           "shape_key", "Cycle", "Unsupported", "XlErr", "excel_equal"]
