"""The values of a built workbook's formulas, computed by the fast engine before it is saved.

The builder's openpyxl workbook is handed to :mod:`rocketsheet.engine` as the reader would
have read it (constants, formulas, defined names), so the values cached in the file are the
fast engine's, computed by its own parser and compiler: no ``formulas`` import. A formula the
fast engine cannot compute on its own (it would fall back, or names a function no engine
knows, or reaches outside the file) is a bug in the builder and raises
:class:`FormulaSubsetError`.
"""

from __future__ import annotations

from pathlib import Path

from ..engine.address import cell_ref
from ..engine.core import evaluate_fast
from ..engine.parse import parse as _engine_parse
from ..errors import FormulaError, FormulaSubsetError, Unsupported
from ..xlsx.reader import WorkbookData
from ..xlsx.sheet import SheetData

#: The path of a workbook that exists only in memory (nothing is ever opened by that name).
BUILT = Path("<built workbook>")


def parse(text: str, row: int, col: int):
    """The fast engine's tree of ``text`` written at (row, col), or FormulaSubsetError when
    the fast engine would not compile it (a name it cannot resolve here, an array, ...)."""
    try:
        tree = _engine_parse(text)
    except FormulaError as e:
        raise FormulaSubsetError(f"={text.lstrip('=')}: {e}") from None
    if _has(tree, ("unsupported", "name", "external", "arr")):
        raise FormulaSubsetError(f"{text} is outside what the builder writes")
    return _relative(tree, row, col)


def _has(tree, kinds) -> bool:
    if not isinstance(tree, tuple) or not tree:
        return False
    if tree[0] in kinds:
        return True
    return any(_has(t, kinds) for t in tree[1:] if isinstance(t, tuple))


def _relative(tree, row: int, col: int):
    """Relative references as offsets from (row, col): equal trees for equal R1C1 shapes."""
    if not isinstance(tree, tuple) or not tree:
        return tree
    if tree[0] == "ref":
        _, sh, r1, c1, r2, c2, (ar1, ac1, ar2, ac2) = tree
        return ("ref", sh, r1 if ar1 else r1 - row, c1 if ac1 else c1 - col,
                r2 if ar2 else r2 - row, c2 if ac2 else c2 - col, (ar1, ac1, ar2, ac2))
    return tuple(_relative(t, row, col) if isinstance(t, tuple) else
                 [_relative(x, row, col) for x in t] if isinstance(t, list) else t
                 for t in tree)


def compute(constants: dict[str, dict], formulas: dict[str, dict],
            names: dict | None = None, local_names: dict | None = None) -> dict[str, dict]:
    """Every formula cell's value: ``{sheet: {(row, col): value}}``.

    ``constants`` maps each sheet to ``{(row, col): number, text or boolean}``; ``formulas``
    to ``{(row, col): "=..."}``; ``names`` defined names (upper case) to their text. Values
    are floats, text, booleans or :class:`rocketsheet.engine.values.XlErr`, as the fast
    engine computes them.
    """
    sheets = {}
    for title in dict.fromkeys([*constants, *formulas]):
        cs, fs = constants.get(title, {}), formulas.get(title, {})
        keys = [*cs, *fs]
        sheets[title] = SheetData(title, formulas=dict(fs), constants=dict(cs),
                                  max_row=max((r for r, _ in keys), default=0),
                                  max_col=max((c for _, c in keys), default=0))
    wb = WorkbookData(BUILT, sheets, dict(names or {}), local_names=dict(local_names or {}))
    try:
        ev = evaluate_fast(wb, fallback=False)
    except Unsupported as e:
        raise FormulaSubsetError(f"the fast engine cannot compute a built formula: {e}") \
            from None
    trouble = ev.unknown_cells or [f"{s}!{c}" for s, c, _ in ev.external_refs]
    values = {title: {key: ev.get(title, *key) for key in fs} for title, fs in formulas.items()}
    trouble += [f"{title}!{cell_ref(*key)}" for title, vs in values.items()
                for key, v in vs.items() if getattr(v, "code", None) == "#NAME?"]
    if trouble:     # an unknown function or name, or a reference outside the file
        raise FormulaSubsetError(f"{trouble[0]}: not computable inside the workbook")
    return values


def workbook_values(wb) -> dict[str, dict]:
    """The values of every formula cell of an openpyxl workbook as the builder made it."""
    constants: dict[str, dict] = {}
    formulas: dict[str, dict] = {}
    local: dict = {}
    for ws in wb.worksheets:
        cs, fs = {}, {}
        for (r, c), cell in ws._cells.items():
            v = cell.value
            if v is None:
                continue
            if isinstance(v, str) and v.startswith("=") and cell.data_type == "f":
                fs[(r, c)] = v
            elif isinstance(v, (bool, str)):
                cs[(r, c)] = v
            elif isinstance(v, (int, float)):
                cs[(r, c)] = float(v)
            else:
                raise FormulaSubsetError(f"{ws.title}!{cell_ref(r, c)}: a "
                                         f"{type(v).__name__}")
        constants[ws.title], formulas[ws.title] = cs, fs
        for name, dn in getattr(ws, "defined_names", {}).items():
            local[(ws.title, name.upper())] = dn.attr_text
    names = {name.upper(): dn.attr_text for name, dn in wb.defined_names.items()}
    return compute(constants, formulas, names, local)
