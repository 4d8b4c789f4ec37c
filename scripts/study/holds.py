"""A search's `holds:` condition: a small expression over a point's stats, parsed with Python's
`ast` and evaluated by walking the tree (never `eval`).

Grammar (a subset of Python's expression syntax):

    condition := or-expr
    or-expr   := and-expr ('or' and-expr)*          and-expr := not-expr ('and' not-expr)*
    not-expr  := 'not' not-expr | comparison
    comparison:= sum (('==' | '!=' | '<' | '<=' | '>' | '>=') sum)*     (chains: 0 <= x < 10)
    sum       := term (('+' | '-') term)*           term := factor (('*' | '/') factor)*
    factor    := ('-' | '+') factor | '(' condition ')' | NUMBER | STRING | true | false | STAT
    STAT      := NAME ('.' NAME | '[' INTEGER ']')*  (a flattened stat: `underruns`, `output_fps`,
                 `bram_blocks.fits_device`, `bank_utilisation[0]` = `bank_utilisation.0`)

A stat's name is the key `collect.flat_stats` gives it (a results.csv column).  The whole
condition must give true or false (a bare boolean stat such as `multipliers.fits_device` is one).
A name the run's stats do not have, a group of stats used as one, a null, a comparison of text
with a number, or a division by zero is a `HoldsError` naming it.
"""

import ast
import difflib
import operator
import warnings

DEFAULT = "underruns == 0"
MAX_CHARS = 500

_COMPARE = {ast.Eq: operator.eq, ast.NotEq: operator.ne, ast.Lt: operator.lt, ast.LtE: operator.le,
            ast.Gt: operator.gt, ast.GtE: operator.ge}
_ARITH = {ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul, ast.Div: operator.truediv}
_ALLOWED = (ast.Expression, ast.Compare, ast.BoolOp, ast.UnaryOp, ast.BinOp, ast.Constant, ast.Name,
            ast.Attribute, ast.Subscript, ast.Load, ast.And, ast.Or, ast.Not, ast.USub, ast.UAdd,
            *_COMPARE, *_ARITH)
_WORDS = {"true": True, "false": False}


class HoldsError(Exception):
    pass


def parse(text):
    """The condition's tree; ValueError (one line) for anything outside the grammar."""
    if not isinstance(text, str) or not text.strip():
        raise ValueError(f"'holds' must be a condition over the point's stats such as '{DEFAULT}', not {text!r}")
    if len(text) > MAX_CHARS:
        raise ValueError(f"'holds' is longer than {MAX_CHARS} characters")
    src = " ".join(text.split())
    try:
        with warnings.catch_warnings():  # (Python's SyntaxWarning on '1e', '0x': the error below says it)
            warnings.simplefilter("ignore")
            tree = ast.parse(src, mode="eval")
    except (SyntaxError, ValueError, RecursionError, MemoryError) as e:
        raise ValueError(f"'holds: {src}' does not parse ({type(e).__name__}: {' '.join(str(getattr(e, 'msg', e)).split())}); "
                         f"a condition such as '{DEFAULT}' or 'output_fps >= 50 and not torn_frames > 0'")
    for node in ast.walk(tree):
        if not isinstance(node, _ALLOWED):
            raise ValueError(f"'holds: {src}': {type(node).__name__} is not allowed (comparisons, and/or/not, "
                             "numbers, stat names, + - * /)")
        if isinstance(node, ast.Constant) and not isinstance(node.value, (int, float, str)):
            raise ValueError(f"'holds: {src}': constant {node.value!r} is not allowed")
        if isinstance(node, ast.Subscript) and not (isinstance(node.slice, ast.Constant) and
                                                    isinstance(node.slice.value, int) and
                                                    not isinstance(node.slice.value, bool)):
            raise ValueError(f"'holds: {src}': only a whole-number index is allowed (bank_utilisation[0])")
        if isinstance(node, (ast.Attribute, ast.Subscript)):
            _dotted(node, src)  # a stat's name: NAME.NAME[0]..., not (1 + 2).x
    top = tree.body
    if isinstance(top, ast.BinOp) or isinstance(top, ast.UnaryOp) and not isinstance(top.op, ast.Not) or \
            isinstance(top, ast.Constant) and not isinstance(top.value, bool):
        raise ValueError(f"'holds: {src}' is a value, not a condition: compare it (e.g. '{DEFAULT}')")
    return tree


def _dotted(node, src=""):
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        return _dotted(node.value, src) + "." + node.attr
    if isinstance(node, ast.Subscript):
        return _dotted(node.value, src) + "." + str(node.slice.value)
    raise ValueError(f"'holds: {src}': a stat's name is NAME(.NAME or [INDEX])..., not an expression")


def names(tree):
    """The stats a condition reads, in order."""
    out = []

    def visit(node):
        if isinstance(node, (ast.Name, ast.Attribute, ast.Subscript)):
            n = _dotted(node)
            if n not in out and n not in _WORDS:
                out.append(n)
            return
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(tree)
    return out


def lookup(stats, name):
    if name in stats:
        value = stats[name]
        if value is None:
            raise HoldsError(f"stat '{name}' is null in this run")
        return value
    if name in _WORDS:
        return _WORDS[name]
    inside = sorted(k for k in stats if k.startswith(name + "."))
    if inside:
        raise HoldsError(f"'{name}' is a group of stats, not one ({', '.join(inside[:4])}{', ...' if len(inside) > 4 else ''})")
    near = difflib.get_close_matches(name, list(stats), n=3)
    hint = f" (did you mean {', '.join(near)}?)" if near else ""
    raise HoldsError(f"the run has no stat '{name}'{hint}: a results.csv column name such as underruns, output_fps")


def _number(v, what):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise HoldsError(f"{what} needs numbers, not {v!r}")
    return v


def _eval(node, stats):
    if isinstance(node, ast.Expression):
        return _eval(node.body, stats)
    if isinstance(node, ast.Constant):
        return node.value
    if isinstance(node, (ast.Name, ast.Attribute, ast.Subscript)):
        return lookup(stats, _dotted(node))
    if isinstance(node, ast.BoolOp):
        want_and = isinstance(node.op, ast.And)
        for v in node.values:
            r = _truth(_eval(v, stats), "and" if want_and else "or")
            if r != want_and:
                return r
        return want_and
    if isinstance(node, ast.UnaryOp):
        v = _eval(node.operand, stats)
        if isinstance(node.op, ast.Not):
            return not _truth(v, "not")
        v = _number(v, "unary -/+")
        return -v if isinstance(node.op, ast.USub) else +v
    if isinstance(node, ast.BinOp):
        a, b = _number(_eval(node.left, stats), "+ - * /"), _number(_eval(node.right, stats), "+ - * /")
        if isinstance(node.op, ast.Div) and b == 0:
            raise HoldsError("division by zero")
        return _ARITH[type(node.op)](a, b)
    if isinstance(node, ast.Compare):
        left = _eval(node.left, stats)
        for op, right_node in zip(node.ops, node.comparators):
            right = _eval(right_node, stats)
            if isinstance(left, str) or isinstance(right, str):
                if not (isinstance(left, str) and isinstance(right, str) and isinstance(op, (ast.Eq, ast.NotEq))):
                    raise HoldsError(f"cannot compare {left!r} with {right!r} (text only with == or !=)")
            if not _COMPARE[type(op)](left, right):
                return False
            left = right
        return True
    raise HoldsError(f"{type(node).__name__} is not allowed")  # (parse refused it already)


def _truth(v, what):
    if not isinstance(v, bool):
        raise HoldsError(f"'{what}' needs true or false, not {v!r}: compare it")
    return v


def evaluate(tree, stats):
    """True or False for a run's flattened stats; HoldsError naming what is wrong."""
    v = _eval(tree, stats)
    if not isinstance(v, bool):
        raise HoldsError(f"the condition gives {v!r}, not true or false: compare it (e.g. '{DEFAULT}')")
    return v


def show(tree, stats):
    """The values of the stats a condition reads, for a reason: 'underruns = 1440'."""
    parts = []
    for n in names(tree):
        parts.append(f"{n} = {stats[n]!r}" if n in stats else f"{n} missing")
    return ", ".join(parts)
