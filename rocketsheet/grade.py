"""Compatibility shim: batch grading moved to rocketsheet.grading.batch.

This module *is* that module (same object in sys.modules), so attribute patches made through
the old name still reach the code that runs.
"""

import sys

from .grading import batch as _batch

sys.modules[__name__] = _batch
