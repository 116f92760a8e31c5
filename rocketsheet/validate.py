"""Compatibility shim: the validator now lives in :mod:`rocketsheet.grading`."""

from .evaluate import EvaluationError
from .grading import (ABS_TOL, DEFAULT_WEIGHTS, REL_TOL, SCHEME_REL_TOL, Check, Report,
                      Tolerances, fmt, validate, validate_workbook)
from .grading.diagnose import DIAGNOSIS_REL_TOL

__all__ = ["validate", "validate_workbook", "Report", "Check", "Tolerances", "DEFAULT_WEIGHTS",
           "EvaluationError", "fmt", "REL_TOL", "ABS_TOL", "SCHEME_REL_TOL",
           "DIAGNOSIS_REL_TOL"]
