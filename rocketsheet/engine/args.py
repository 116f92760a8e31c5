"""How a function's arguments reach its body: the one place the coercion rules are applied.

A registered function (:mod:`rocketsheet.engine.functions.registry`) names a kind for each
argument. The compiler evaluates the argument as the kind's :data:`MODE` says (one value, a
reference, an array), and the closure :func:`caller` makes coerces it by the rules of
:mod:`rocketsheet.engine.values` before the body runs, so a body is only its arithmetic:

``number``, ``text``, ``logical``
    one value, coerced; an error value is returned before the body runs;
``value``
    one value as it is (a one-cell reference is its value); an error is returned;
``criterion``
    one value as ``value`` evaluates it (a range meets the formula's row or column), its
    error value included (COUNTIF's criterion: an error matches the cells holding it);
``any``
    one value as it is, errors included (ISERROR, ISNUMBER, N, TYPE); a one-cell reference
    is its value, a larger one #VALUE! (no intersection with the formula's row);
``ref``
    a reference as a :class:`~rocketsheet.engine.values.Range`, or a value; nothing coerced
    (COUNT, INDEX, MATCH, ...: the body reads the range);
``array``
    evaluated as an array (SUMPRODUCT): ranges and operators element by element;
``numbers``
    the numbers of the argument as Excel's aggregate functions take them (:func:`numbers`);
    as the last kind of a variadic function, of all the remaining arguments as one list;
``numbers_a``
    the same, with text in a reference as 0 and TRUE/FALSE as 1/0 (AVERAGEA, STDEVA, VARA);
``logicals``
    the logical values of the remaining arguments, as one list (AND, OR, XOR).

The one-value kinds are checked first, in argument order; then the lists, whose first error
value is the result.
"""

from __future__ import annotations

from .values import VALUE, Array, Range, XlErr, scalar, text_to_number, to_bool, to_number, to_text

#: Kinds of one value each, and the kinds that turn arguments into a list.
SCALAR_KINDS = ("number", "text", "logical", "value")
LIST_KINDS = ("numbers", "numbers_a", "logicals")
KINDS = SCALAR_KINDS + ("criterion", "any", "ref", "array") + LIST_KINDS

#: How the compiler evaluates an argument of each kind.
MODE = {"number": "value", "text": "value", "logical": "value", "value": "value",
        "criterion": "value",
        "any": "ref", "ref": "ref", "array": "array", "numbers": "ref", "numbers_a": "ref",
        "logicals": "ref"}


# ------------------------------------------------------------------------------------------
# One value.


def _value(v):
    return scalar(v) if type(v) is Range else v


def _c_number(v):
    if type(v) is float:
        return v
    return to_number(_value(v))


def _c_text(v):
    return to_text(_value(v))


def _c_logical(v):
    return to_bool(_value(v))


def _c_raw(v):
    return v


COERCE = {"number": _c_number, "text": _c_text, "logical": _c_logical, "value": _value,
          "criterion": _value,
          "any": _value, "ref": _c_raw, "array": _c_raw, "numbers": _c_raw,
          "numbers_a": _c_raw, "logicals": _c_raw}
#: The kinds whose error value is the function's result before the body runs.
STOPS_AT_ERROR = SCALAR_KINDS


# ------------------------------------------------------------------------------------------
# Lists.


def numbers(args, *, refs_text_as_zero: bool = False, refs_bools: bool = False):
    """The numbers of the arguments, as Excel's aggregate functions take them, or an XlErr.

    A direct argument counts when it is a number, a logical value or numeric text (other
    text is #VALUE!); in a reference only numbers count (text, blanks and logical values are
    skipped), unless the ``A`` variants ask for text as 0 and TRUE/FALSE as 1/0."""
    out = []
    append = out.append
    for a in args:
        t = type(a)
        if t is Range:
            for v in a.values():
                tv = type(v)
                if tv is float:
                    append(v)
                elif tv is XlErr:
                    return v
                elif tv is int:
                    append(float(v))
                elif tv is bool:
                    if refs_bools:
                        append(1.0 if v else 0.0)
                elif tv is str and refs_text_as_zero:
                    append(0.0)
        elif t is float:
            append(a)
        elif t is XlErr:
            return a
        elif a is None:
            append(0.0)
        elif t is str:
            x = text_to_number(a)
            if type(x) is XlErr:
                return x
            append(x)
        elif t is bool or t is int:
            append(float(a))
        elif t is Array:
            for row in a.rows:
                for v in row:
                    if type(v) is XlErr:
                        return v
                    if type(v) is float:
                        append(v)
        else:
            return XlErr(VALUE)
    return out


def numbers_a(args):
    return numbers(args, refs_text_as_zero=True, refs_bools=True)


def logicals(args):
    """Logical values of the arguments: in references numbers and TRUE/FALSE count (text and
    blanks are skipped); direct text must be TRUE or FALSE; none at all is #VALUE!."""
    out = []
    for a in args:
        if type(a) is Range:
            for v in a.values():
                t = type(v)
                if t is XlErr:
                    return v
                if t is bool:
                    out.append(v)
                elif t is float:
                    out.append(v != 0)
        else:
            b = to_bool(a)
            if type(b) is XlErr:
                return b
            out.append(b)
    return out if out else XlErr(VALUE)


COLLECT = {"numbers": numbers, "numbers_a": numbers_a, "logicals": logicals}


# ------------------------------------------------------------------------------------------
# The call.


def caller(spec, compiled: list, ctx_fn=None):
    """The closure ``f(dr, dc)`` calling ``spec.impl`` on the compiled arguments, each coerced
    by its kind; ``ctx_fn(dr, dc)``, when given, is the Context passed first."""
    impl = spec.impl
    n = len(compiled)
    kinds = [spec.kind(i) for i in range(n)]
    # a variadic function whose last kind is a list: the arguments from there on are one list
    tail = len(spec.kinds) - 1 if (spec.max_args is None and spec.kinds and
                                   spec.kinds[-1] in LIST_KINDS) else n
    tail = min(tail, n)
    head, group = compiled[:tail], compiled[tail:]
    if ctx_fn is None and not head and group:
        collect = COLLECT[spec.kinds[-1]]
        if n == 1:
            a0 = compiled[0]

            def one_list(dr, dc):
                xs = collect([a0(dr, dc)])
                return xs if type(xs) is XlErr else impl(xs)
            return one_list

        def all_list(dr, dc):
            xs = collect([a(dr, dc) for a in compiled])
            return xs if type(xs) is XlErr else impl(xs)
        return all_list
    if ctx_fn is None and n == 1 and kinds[0] == "number":
        a0 = compiled[0]

        def f1(dr, dc):
            x = a0(dr, dc)
            if type(x) is not float:
                x = to_number(_value(x))
                if type(x) is XlErr:
                    return x
            return impl(x)
        return f1
    if ctx_fn is None and all(k in ("ref", "array") for k in kinds):
        if n == 1:
            a0 = compiled[0]
            return lambda dr, dc: impl(a0(dr, dc))
        return lambda dr, dc: impl(*[a(dr, dc) for a in compiled])
    pairs = [(a, COERCE[k], k in STOPS_AT_ERROR) for a, k in zip(head, kinds)]
    lists = [(i, COLLECT[k]) for i, k in enumerate(kinds[:tail]) if k in LIST_KINDS]
    collect_group = COLLECT[spec.kinds[-1]] if group else None

    def f(dr, dc):
        vals = []
        for a, c, check in pairs:
            v = c(a(dr, dc))
            if check and type(v) is XlErr:
                return v
            vals.append(v)
        if collect_group is not None:
            rest = [a(dr, dc) for a in group]
        for i, collect in lists:
            xs = collect([vals[i]])
            if type(xs) is XlErr:
                return xs
            vals[i] = xs
        if collect_group is not None:
            xs = collect_group(rest)
            if type(xs) is XlErr:
                return xs
            vals.append(xs)
        if ctx_fn is not None:
            return impl(ctx_fn(dr, dc), *vals)
        return impl(*vals)
    return f


def elementwise_one(spec, n: int):
    """``spec.impl`` of ``n`` single values, each coerced by its kind (the function applied
    to each element of array arguments)."""
    coerce = [COERCE[spec.kind(i)] for i in range(n)]
    stops = [spec.kind(i) in STOPS_AT_ERROR for i in range(n)]
    impl = spec.impl

    def one(*vals):
        out = []
        for v, c, stop in zip(vals, coerce, stops):
            v = c(v)
            if stop and type(v) is XlErr:
                return v
            out.append(v)
        return impl(*out)
    return one
