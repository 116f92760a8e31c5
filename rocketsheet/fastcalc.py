"""Compatibility shim: values and coercion now live in :mod:`rocketsheet.engine.values`."""

from .engine.schedule import Book, evaluate_on_demand, order, stored
from .engine.values import (DIV0, EXCEL_EQ_TOL, NA, NAME, NUM, REF, VALUE, Cycle, Range,
                            Unsupported, XlErr, excel_equal)

__all__ = ["Book", "evaluate_on_demand", "order", "stored", "DIV0", "EXCEL_EQ_TOL", "NA",
           "NAME", "NUM", "REF", "VALUE", "Cycle", "Range", "Unsupported", "XlErr",
           "excel_equal"]
