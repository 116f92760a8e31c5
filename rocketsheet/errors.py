"""Exceptions of the library. Each message is one line a user can act on.

The CLI turns them into exit code 2 (a file or option that cannot be used).
"""


class RocketsheetError(Exception):
    """Base of the errors the CLI reports in one line."""


class OutputExists(RocketsheetError):
    """The output file exists and --force was not given."""


class UnreadableWorkbook(RocketsheetError):
    """The file cannot be read or evaluated as a workbook."""
