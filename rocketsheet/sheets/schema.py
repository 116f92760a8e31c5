"""What a sheet's layout is made of: labelled cells, time-step tables and sheets, as data.

:mod:`rocketsheet.sheets.layout` (the method sheets, the Field Log, Table 2) and
:mod:`rocketsheet.sheets.motor` (the curve Numerical sheet) are written in these terms, so the
builder, the validator and the tests read every sheet the same way.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..engine.address import col_index, col_letter, parse_ref


@dataclass(frozen=True)
class Cell:
    """One labelled cell: an input (blue) or a computed result (black, a live formula)."""

    key: str                    #: id on its sheet, used in formula templates
    ref: str                    #: address of the value, e.g. "B6"
    label: str                  #: the paper's label, written in column A (or ``label_ref``)
    kind: str                   #: "input", "result" or "text-input"
    name: str | None = None     #: workbook-level defined name
    formula: str | None = None  #: template for results
    unit: str = ""
    unit_ref: str | None = None
    number_format: str = "General"
    param: str | None = None    #: Inputs field an input comes from (via ``to_cell``)
    result: str | None = None   #: solver result attribute a result is checked against
    label_ref: str | None = None
    eq: str | None = None       #: Figure 22's equation label ("Eq 1")
    eq_ref: str | None = None
    aliases: tuple[str, ...] = ()  #: other labels a student might use

    @property
    def row(self) -> int:
        return parse_ref(self.ref)[0]

    @property
    def column(self) -> str:
        return col_letter(parse_ref(self.ref)[1])

    def label_cell(self) -> str:
        return self.label_ref or f"A{self.row}"


@dataclass(frozen=True)
class Column:
    """One column of a time-step table."""

    key: str
    header: str
    unit: str
    number_format: str
    first: str            #: formula template of row 0
    formula: str          #: formula template of rows n >= 1
    result: str | None    #: solver array attribute
    aliases: tuple[str, ...] = ()
    optional: bool = False  #: a student's table may leave it out (feet, step, mass, ...)


@dataclass(frozen=True)
class Table:
    header_row: int
    first_col: str
    columns: tuple[Column, ...]

    @property
    def first_row(self) -> int:
        return self.header_row + 1

    def col_letter(self, key: str) -> str:
        i = [c.key for c in self.columns].index(key)
        return col_letter(col_index(self.first_col) + i)


@dataclass(frozen=True)
class SheetLayout:
    title: str
    heading: str
    cells: tuple[Cell, ...]
    notes: tuple[tuple[str, str], ...] = ()      #: (ref, text) written as plain text
    table: Table | None = None
    #: The thrust cut-off the sheet's own figure fixes (Figure 31: "before"); None takes the
    #: inputs' ``thrust_cutoff``.
    cutoff: str | None = None

    def cell(self, key: str) -> Cell:
        for c in self.cells:
            if c.key == key:
                return c
        raise KeyError(key)

    def inputs(self) -> list[Cell]:
        return [c for c in self.cells if c.kind in ("input", "text-input")]

    def results(self) -> list[Cell]:
        return [c for c in self.cells if c.kind == "result"]


def input_cell(key, ref, label, param, unit="", fmt="0.00000", name=None, **kw) -> Cell:
    """An input (blue): ``param`` the Inputs field it shows; number format "@" a text input."""
    kind = "text-input" if fmt == "@" else "input"
    return Cell(key, ref, label, kind, name=name, unit=unit, number_format=fmt, param=param, **kw)


def result_cell(key, ref, label, formula, unit="", fmt="0.000", name=None, result=None,
                **kw) -> Cell:
    """A result (black): a live formula, checked against the solver's ``result``."""
    return Cell(key, ref, label, "result", name=name, formula=formula, unit=unit,
                number_format=fmt, result=result, **kw)
