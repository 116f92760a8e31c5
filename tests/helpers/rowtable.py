"""A time-step table written row by row from one formula per column, as a team fills a
formula down: the tests that lay out a table of their own say only what each column
computes."""

from __future__ import annotations


def fill_down(ws, first: int, rows: int, columns: dict) -> int:
    """Write ``rows`` rows from row ``first``: ``columns`` maps a column letter to its
    formula (``{r}`` this row, ``{q}`` the row before, ``{i}`` the row's index from 0), or to
    (first row's value or formula, formula) where the first row differs, or to a function of the row's
    index giving its value (a step number). Returns the last row."""
    for i in range(rows):
        r = first + i
        for col, spec in columns.items():
            if callable(spec):
                ws[f"{col}{r}"] = spec(i)
                continue
            seed, formula = spec if isinstance(spec, tuple) else (None, spec)
            text = seed if i == 0 and seed is not None else formula
            ws[f"{col}{r}"] = text.format(r=r, q=r - 1, i=i) if isinstance(text, str) else text
    return first + rows - 1


def labelled(ws, rows, first: int = 1) -> None:
    """(label, value) pairs down columns A and B from row ``first``: a team's inputs and
    results block."""
    for r, (label, v) in enumerate(rows, start=first):
        ws.cell(r, 1, label)
        ws.cell(r, 2, v)
