"""Every exception class of rocketsheet.

Each :class:`RocketsheetError` says in one line what a user can act on: a file, an option or
inputs that cannot be used. The CLI turns them into exit code 2, and any other exception into
exit code 3 (a bug of ours). The :class:`ControlFlow` exceptions are raised and caught inside
rocketsheet to change course; none of them reaches a user.
"""

from __future__ import annotations

import re


class RocketsheetError(Exception):
    """Base of the errors the CLI reports in one line, with exit code 2."""


# ------------------------------------------------------------------------------------------
# Inputs and the model


class InvalidInputs(RocketsheetError):
    """The inputs describe no flight that the methods can compute.

    The message names each input as ``{field_name}`` in :attr:`template`; ``str()`` shows the
    field names (as a config file spells them), :meth:`naming` another spelling, e.g. the
    command-line options (``rocketsheet.model.params.cli_message``).
    """

    def __init__(self, template: str):
        self.template = template
        super().__init__(self.naming(lambda name: name))

    def naming(self, spell) -> str:
        """The message with each input named by ``spell(field_name)``."""
        return re.sub(r"\{\{|\}\}|\{(\w+)\}",
                      lambda m: spell(m.group(1)) if m.group(1) else m.group(0)[0], self.template)


class PresetError(RocketsheetError):
    """A preset or config file that cannot be used.

    ``inputs_error`` is the :class:`InvalidInputs` behind an override that was refused, so
    that the command line can name its own options.
    """

    def __init__(self, message: str, inputs_error: InvalidInputs | None = None):
        super().__init__(message)
        self.inputs_error = inputs_error


class NoSolution(RocketsheetError):
    """The model cannot fly these inputs: no apogee in reach, or no convergence."""


class MotorFileError(RocketsheetError):
    """A thrust-curve file or motor preset that cannot be used."""


class UnknownLaunch(RocketsheetError):
    """A launch to leave out that Table 1 does not have, or that the model never uses."""


# ------------------------------------------------------------------------------------------
# Formulas and their evaluation


class FormulaError(RocketsheetError):
    """Formula text that is not a valid formula, or past Excel's limits (message says)."""


class FormulaLimit(FormulaError):
    """Formula text past Excel's limits (length, nesting): no spreadsheet wrote it."""


class EvaluationError(RocketsheetError):
    """The workbook's formulas cannot be evaluated (one line says why)."""


# ------------------------------------------------------------------------------------------
# Files


class UnreadableWorkbook(RocketsheetError):
    """The file cannot be read or evaluated as a workbook."""


class OutputExists(RocketsheetError):
    """The output file exists and --force was not given."""


class CacheError(RocketsheetError):
    """The workbook's structure is not what the cached-value writer expects."""


class SheetNotFound(RocketsheetError):
    """The workbook has no sheet of that name."""


class LibreOfficeMissing(RocketsheetError):
    """LibreOffice (soffice) is not installed."""


class LibreOfficeFailed(RocketsheetError):
    """LibreOffice ran but did not convert a file."""


# ------------------------------------------------------------------------------------------
# Building a workbook


class TableTooLarge(RocketsheetError):
    """The time step asks for a table larger than `validate` reads."""


class FormulaSubsetError(RocketsheetError):
    """A built formula the fast engine cannot compute on its own (a bug in the builder)."""


# ------------------------------------------------------------------------------------------
# Grading


class RubricError(RocketsheetError):
    """The rubric or weights file cannot be used."""


class RosterError(RocketsheetError):
    """The roster cannot be used."""


class SecretError(RocketsheetError):
    """The course secret is missing or unusable."""


class GradeError(RocketsheetError):
    """The grading run cannot start."""


# ------------------------------------------------------------------------------------------
# Inside rocketsheet only


class ControlFlow(Exception):
    """Base of the exceptions raised and caught inside rocketsheet to change course."""


class Unsupported(ControlFlow):
    """A construct the fast engine does not compile; its cells go to the reference engine."""


class Cycle(ControlFlow):
    """A circular reference; ``cells`` lists the cells in the cycle."""

    def __init__(self, cells):
        super().__init__("circular reference")
        self.cells = cells


class NoFuse(ControlFlow):
    """A construct the fused arithmetic leaves to the compiled closures."""


class XmlRefused(ControlFlow):
    """An XML part declares a document type or entities (the reader refuses the file)."""


class SheetFallback(ControlFlow):
    """The regular-expression sheet reader met something only a real XML parser should read."""


class StopParsing(ControlFlow):
    """An XML walk has found what it looks for and ends before the end of the part."""


class NotElementwise(ControlFlow):
    """A dynamic array's formula that is not element by element: it stays a dynamic array."""


class UnresolvedReference(ControlFlow):
    """A structured reference that names nothing: its text becomes the error value ``code``."""

    def __init__(self, code: str = "#REF!"):
        super().__init__(code)
        self.code = code


class Terminated(SystemExit):
    """SIGTERM arrived: unwind (so every child is killed and the output is consistent).

    A SystemExit, not a ControlFlow: no ``except Exception`` on the way may stop it."""
