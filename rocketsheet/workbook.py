"""Compatibility shim: the reader moved to rocketsheet.xlsx.reader (limits: xlsx.limits).

This module *is* that module (same object in sys.modules), so attribute patches made through
the old name still reach the code that runs.
"""

import sys

from .xlsx import reader as _reader

sys.modules[__name__] = _reader
