"""Compatibility shim: cell finding now lives in :mod:`rocketsheet.grading.locate` and
:mod:`rocketsheet.grading.table`."""

from .grading.locate import Found, Labels, normalise, words
from .grading.table import FoundTable, locate_table
from .engine.address import cell_ref

__all__ = ["Found", "FoundTable", "Labels", "normalise", "words", "cell_ref", "locate_table"]
