"""The ``formulas`` package, the reference engine, behind one module: the only one that imports
``formulas`` (or its ``schedula`` and NumPy values).

Nothing here runs unless a formula shape is one the fast engine does not compile, or the
formulas engine is asked for: :func:`compile_formula` compiles one formula (fed, by
:mod:`rocketsheet.engine.reference`, with the fast engine's values, converted by
:func:`to_formulas` and :func:`grid`), :func:`excel_model` runs ``formulas.ExcelModel`` on a
whole file, and :func:`from_formulas` turns what formulas computes back into a cell value.
"""

from __future__ import annotations

import functools
import logging

from .values import VALUE, XlErr, excel_equal

# schedula, which formulas dispatches through, logs a function that fails with its traceback
# ("Failed DISPATCHING ... Traceback") on stderr; the failure is that cell's error, reported
# in our own notes, so its logs are not a user's to read
for _name in ("schedula", "formulas"):
    logging.getLogger(_name).setLevel(logging.CRITICAL + 1)


def compile_formula(text: str):
    """One formula compiled by the formulas package: (function, input reference texts).
    Raises ValueError when formulas cannot parse or compile it."""
    return _compile(text)


@functools.lru_cache(maxsize=2048)
def _compile(text: str):
    import formulas
    try:
        fn = formulas.Parser().ast(text)[1].compile()
    except Exception as e:   # formulas raises many kinds for what it cannot read
        raise ValueError(f"{type(e).__name__}: {str(e)[:80]}") from None
    return fn, list(fn.inputs)


def implements(name: str) -> bool:
    """Whether the formulas package has a working implementation of a function."""
    from formulas.functions import get_functions, not_implemented
    f = get_functions().get(name.upper())
    return f is not None and f is not not_implemented and \
        getattr(f, "__name__", "") != "not_implemented"


def error(code: str):
    """An Excel error value as formulas holds it."""
    from formulas.tokens.operand import XlError
    return XlError(code)


def to_formulas(v):
    """A cell value as formulas takes it as an input (a blank is its EMPTY marker)."""
    if v is None:
        import schedula
        return schedula.EMPTY
    if type(v) is XlErr:
        return error(v.code)
    return v


def grid(rows):
    """A range input: rows of cell values as formulas' array."""
    import numpy as np
    return np.array([[to_formulas(v) for v in row] for row in rows], dtype=object)


def from_formulas(v, origin=None):
    """What a compiled formula returned (a scalar, an array: its first element, an XlError,
    its EMPTY marker) as a cell value."""
    import numpy as np
    if isinstance(v, np.ndarray):
        v = v.ravel()[0] if v.size else None
    if type(v).__name__ == "XlError":
        return XlErr(str(v), origin)
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, float, np.integer, np.floating)):
        x = float(v)
        return x if x - x == 0 else XlErr("#NUM!", origin)
    if isinstance(v, str):
        return v
    if v is None or type(v).__name__ in ("Token", "EMPTY"):
        return 0.0
    return XlErr(VALUE, origin)


def solution_value(rng, origin=None):
    """One cell's value in an ExcelModel solution (its Ranges object, or a value)."""
    import numpy as np
    v = np.asarray(getattr(rng, "value", rng), dtype=object)
    return from_formulas(v.ravel()[0] if v.size else None, origin)


@functools.lru_cache(maxsize=1)
def install_excel_comparisons() -> None:
    """Make formulas' comparison operators compare numbers at 15 significant digits."""
    from formulas.functions import operators as ops

    def cmp(test):
        def f(x, y):
            (tx, vx), (ty, vy) = x, y
            if tx == ty == 0 and not isinstance(vx, bool) and not isinstance(vy, bool):
                a, b = float(vx), float(vy)
                eq = excel_equal(a, b)
                return test(eq, a < b and not eq)
            return test(x == y, x < y)
        return f

    tests = {
        "=": lambda eq, lt: eq, "<>": lambda eq, lt: not eq, "<": lambda eq, lt: lt,
        "<=": lambda eq, lt: lt or eq, ">": lambda eq, lt: not lt and not eq,
        ">=": lambda eq, lt: not lt,
    }
    for sym, test in tests.items():
        ops.LOGIC_OPERATORS[sym] = cmp(test)
        ops.OPERATORS[sym] = ops.logic_wrap(ops.LOGIC_OPERATORS[sym])


def excel_model(path):
    """formulas.ExcelModel's solution of a whole file, {reference text: value} (the caller
    has checked the file reaches nothing outside itself)."""
    import contextlib
    import os
    import warnings

    import formulas
    install_excel_comparisons()
    with warnings.catch_warnings(), open(os.devnull, "w") as devnull:
        warnings.simplefilter("ignore")
        with contextlib.redirect_stderr(devnull):
            model = formulas.ExcelModel().loads(str(path)).finish(circular=True)
            return model.calculate()
