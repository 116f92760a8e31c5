"""Spreadsheet evaluation with Excel's semantics (see core for the engines)."""

from .core import ENGINES, Evaluation, evaluate, evaluate_fast
from .shapes import shape_key
from .values import XlErr, excel_equal

__all__ = ["ENGINES", "Evaluation", "evaluate", "evaluate_fast", "shape_key", "XlErr",
           "excel_equal"]
