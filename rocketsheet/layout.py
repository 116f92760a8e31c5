"""Compatibility shim: the layout moved to :mod:`rocketsheet.sheets.layout`."""

from .sheets.layout import *  # noqa: F401,F403
from .sheets.layout import (COMPARISON_ROWS, COMPARISON_TITLE, FEHSKENS_MALEWICKI,  # noqa: F401
                            FIELD_LOG_HEADER_ROW, FIELD_LOG_STATS, FIELD_LOG_TITLE, FT, MPH,
                            NUMERICAL, NUMERICAL_TABLE, SHEETS, SIMPLIFIED, THRUST_ON, TOL,
                            WEB_NUMERICAL, WEB_TABLE, Cell, Column, SheetLayout, Table,
                            field_log_name)
