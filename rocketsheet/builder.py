"""Compatibility shim: the builder moved to :mod:`rocketsheet.sheets.builder`."""

from .sheets.builder import *  # noqa: F401,F403
from .sheets.builder import (build_workbook, cell_names, field_log_position,  # noqa: F401
                             table_rows, write_workbook)
