"""The safe expression parser: exact numbers, the whitelist, located errors, bounded work."""

import pytest
import sympy

from fingerlike_cli.errors import SourceLocation
from fingerlike_cli.core import expr as expr_module
from fingerlike_cli.core.expr import (MAX_EXPANDED_TERMS, MAX_NUMBER_BITS, MAX_SYMBOLIC_EXPONENT,
                                      MAX_TREE_NODES, ExpressionError, Source, branch_variable,
                                      parse_equation, parse_expression, parse_number, size_problem,
                                      symbol)

NAMES = {n: symbol(n) for n in ("a", "b", "theta", "K", "R12p")}
a, b, theta, K = (NAMES[n] for n in ("a", "b", "theta", "K"))


def parse(text, **kwargs):
    return parse_expression(Source(text, SourceLocation("f.yaml", 3, 10)), NAMES, **kwargs)


def error_of(text, **kwargs):
    with pytest.raises(ExpressionError) as info:
        parse(text, **kwargs)
    (diagnostic,) = info.value.diagnostics
    return diagnostic.format()


@pytest.mark.parametrize("text, expected", [
    ("0.5", sympy.Rational(1, 2)),
    ("0.1", sympy.Rational(1, 10)),  # the decimal as written, not the binary double
    ("1e3", sympy.Integer(1000)),
    ("-1.5e-3", sympy.Rational(-3, 2000)),
    ("1000.5", sympy.Rational(2001, 2)),
    ("2**-2", sympy.Rational(1, 4)),
    ("a*b + K/2", a * b + K / 2),
    ("-(a - b)**2", -(a - b) ** 2),
    ("sin(theta)**2 + cos(theta)", sympy.sin(theta) ** 2 + sympy.cos(theta)),
    ("atan2(a, b) + sqrt(K) + exp(E) + log(pi)", sympy.atan2(a, b) + sympy.sqrt(K) + sympy.exp(sympy.E) + sympy.log(sympy.pi)),
    ("R12p*theta", NAMES["R12p"] * theta),
])
def test_values_are_exact(text, expected):
    assert parse(text) == expected


def test_symbols_are_real():
    assert parse("a").is_real


def test_parse_number_matches_the_decimal_text():
    assert parse_number("0.012") == sympy.Rational(12, 1000)
    assert parse_number("-2") == -2
    assert parse_number("+3.") == 3


def test_branch_references_and_own_branch():
    expr = parse("K*x(b1) + f()", branches={"b1": None, "b2": None}, own_branch="b2")
    assert expr == K * branch_variable("x", "b1") + branch_variable("f", "b2")


def test_law_equation_is_lhs_minus_rhs():
    law = parse_equation(Source("f() == K*x()", SourceLocation("f.yaml", 1, 1)), NAMES,
                         branches={"b": None}, own_branch="b")
    assert law == branch_variable("f", "b") - K * branch_variable("x", "b")


@pytest.mark.parametrize("text, message", [
    ("a.b", "f.yaml:3:10: error: attribute access (`.`) is not allowed in an expression"),
    ("a[0]", "f.yaml:3:10: error: subscripts (`[...]`) are not allowed in an expression"),
    ("lambda: 1", "f.yaml:3:10: error: `lambda` is not allowed in an expression"),
    ("__import__('os').system('ls')",
     "f.yaml:3:10: error: `__import__('os').system` cannot be called: only the whitelisted "
     "functions may be called: abs, acos, asin, atan, atan2, cos, cosh, exp, log, sign, sin, "
     "sinh, sqrt, tan, tanh"),
    ("open('x')", "f.yaml:3:10: error: `open` is not an allowed function; allowed: abs, acos, asin, "
     "atan, atan2, cos, cosh, exp, log, sign, sin, sinh, sqrt, tan, tanh"),
    ("'text'", "f.yaml:3:10: error: a string is not allowed in an expression"),
    ("1 + thetaa", "f.yaml:3:14: error: unknown name `thetaa` (did you mean `theta`?)"),
    ("sinn(a)", "f.yaml:3:10: error: `sinn` is not an allowed function (did you mean `sin`?); "
     "allowed: abs, acos, asin, atan, atan2, cos, cosh, exp, log, sign, sin, sinh, sqrt, tan, tanh"),
    ("a // b", "f.yaml:3:10: error: the operator `//` is not allowed (use + - * / ** and parentheses)"),
    ("a < b", "f.yaml:3:10: error: a comparison is not allowed here (only a `law` is written `lhs == rhs`)"),
    ("1/0", "f.yaml:3:10: error: division by zero in the expression"),
    ("log(0)", "f.yaml:3:10: error: `log(0)` is undefined or infinite"),
    ("sqrt(-1)", "f.yaml:3:10: error: `sqrt(-1)` is not a real number"),
    ("sin(a, b)", "f.yaml:3:10: error: `sin` takes 1 argument, not 2"),
    ("a +", "f.yaml:3:13: error: syntax error in the expression: invalid syntax"),
    ("x(b1)", "f.yaml:3:10: error: `x(...)` branch references are not allowed in the expression"),
    ("1e401", "f.yaml:3:10: error: the number `1e401` is too large to work with"),
    ("a**65", "f.yaml:3:10: error: the exponent 65 is too large (at most 64 in magnitude)"),
])
def test_rejected_with_a_located_message(text, message):
    assert error_of(text) == message


def test_unknown_branch_is_located_at_the_argument():
    assert error_of("2*x(b11)", branches={"b1": None}) == \
        "f.yaml:3:14: error: unknown branch `b11` (did you mean `b1`?)"


def test_forbidden_names_give_their_reason():
    message = error_of("F1 + a", forbidden={"F1": "the input `F1` may only appear in branch laws"})
    assert message == "f.yaml:3:10: error: the input `F1` may only appear in branch laws"


@pytest.mark.parametrize("text", [
    "9**9**9**9", "2**10**6", "10**(10**5)", "(10**900)**30", "9" * 5000,
    "(" * 300 + "a" + ")" * 300, "+".join(["a"] * 6000), "-" * 5000 + "a",
])
def test_hostile_input_is_refused_by_a_limit(text):
    with pytest.raises(ExpressionError):  # a limit of the parser's, before any big arithmetic
        parse(text)


def test_quoted_scalar_columns_point_into_the_text():
    from fingerlike_cli.network.loader import load_text
    from fingerlike_cli.core.expr import source_of

    tree = load_text('v: "1 + nosuch"\n', "q.yaml")
    with pytest.raises(ExpressionError) as info:
        parse_expression(source_of(tree.get("v")), NAMES)
    assert info.value.diagnostics[0].format() == "q.yaml:1:9: error: unknown name `nosuch`"


@pytest.mark.parametrize("text, message", [
    ("0x10*a", "f.yaml:3:10: error: write numbers in decimal: `0x10` is not allowed (no `0x`, "
     "`0o`, `0b` prefixes or `_` separators)"),
    ("a + 0o17", "f.yaml:3:14: error: write numbers in decimal: `0o17` is not allowed (no `0x`, "
     "`0o`, `0b` prefixes or `_` separators)"),
    ("0b101", "f.yaml:3:10: error: write numbers in decimal: `0b101` is not allowed (no `0x`, "
     "`0o`, `0b` prefixes or `_` separators)"),
    ("1_000", "f.yaml:3:10: error: write numbers in decimal: `1_000` is not allowed (no `0x`, "
     "`0o`, `0b` prefixes or `_` separators)"),
    ("1_000.5", "f.yaml:3:10: error: write numbers in decimal: `1_000.5` is not allowed (no "
     "`0x`, `0o`, `0b` prefixes or `_` separators)"),
])
def test_numbers_are_decimal(text, message):
    assert error_of(text) == message


def test_parse_number_refuses_separators():
    with pytest.raises(ExpressionError):
        parse_number("1_000")


@pytest.mark.parametrize("text, column, char", [
    ("\uff32" "1*theta", 10, "U+FF32"),  # fullwidth R: NFKC would make it R1
    ("2*\uff54heta", 12, "U+FF54"),  # fullwidth t
    ("K + the\u0442a", 17, "U+0442"),  # Cyrillic te
])
def test_look_alike_names_are_not_ascii_names(text, column, char):
    message = error_of(text)
    assert message.startswith(f"f.yaml:3:{column}: error: ")
    assert "is not an ASCII name" in message and char in message


def test_every_accepted_number_prints():
    """MAX_NUMBER_BITS keeps every number below Python's int -> str digit limit."""
    import sys

    limit = getattr(sys, "get_int_max_str_digits", lambda: 0)()
    assert limit == 0 or MAX_NUMBER_BITS * 0.30103 < limit
    for text in ("2**%d" % (MAX_NUMBER_BITS - 1), "9" * 3900, "-(%s)/7" % ("9" * 3900)):
        assert len(str(parse(text))) < 4300
    assert "too large" in error_of("2**%d" % MAX_NUMBER_BITS)


@pytest.mark.parametrize("text", [
    "10**4500*theta",  # a literal power beyond the bound
    "9" * 3000 + "*" + "9" * 3000,  # a product of accepted literals
    "(" + "9" * 3000 + "*theta)*" + "9" * 3000,  # a coefficient grown by arithmetic
])
def test_numbers_made_by_arithmetic_are_bounded(text):
    assert "too large to work with" in error_of(text)


def test_overflow_in_the_real_number_check_is_located():
    assert error_of("2*exp(exp(exp(exp(1e400))))") == \
        "f.yaml:3:20: error: `exp(exp(1e400))` is too large to work with"


@pytest.mark.parametrize("text, limit", [
    ("((theta + 1)**64)**64", f"the exponent 4096 is too large (at most {MAX_SYMBOLIC_EXPONENT}"),
    ("(theta + 1)**64*(theta + 1)**64", "the exponent 128 is too large"),
    ("(theta + a + b + K + R12p)**64", f"could have more than {MAX_EXPANDED_TERMS} terms"),
    ("(theta + a)**40*(theta + b)**40*(a + K)**40", f"more than {MAX_EXPANDED_TERMS} terms"),
])
def test_expansion_is_bounded(text, limit):
    assert limit in error_of(text)


def test_size_problem_counts_the_written_out_tree(monkeypatch):
    from fingerlike_cli.core import expr as module

    monkeypatch.setattr(module, "MAX_FUNCTION_DEPTH", 1000)  # the node count alone, here
    d = theta + 1
    for _ in range(40):  # a shared tree of 40 levels: 2**40 nodes written out
        d = sympy.sin(d) * sympy.cos(d)
    problem = size_problem(d)  # a string: a failing assert must not print the tree
    assert f"more than {MAX_TREE_NODES} parts" in problem
    assert size_problem(sympy.sin(theta) * a + 1) is None


def test_size_problem_bounds_nested_functions_and_denominators():
    from fingerlike_cli.core.expr import MAX_DENOMINATOR_TERMS, MAX_FUNCTION_DEPTH

    d = theta
    for _ in range(MAX_FUNCTION_DEPTH):
        d = sympy.sin(d)
    assert size_problem(d) is None
    problem = size_problem(sympy.cos(d))
    assert f"nests functions more than {MAX_FUNCTION_DEPTH} deep" in problem
    assert size_problem((theta + a)**-60) is None  # 61 terms multiplied out
    problem = size_problem((theta + a + b)**-24)  # C(26, 2) = 325 terms
    assert f"could have more than {MAX_DENOMINATOR_TERMS} terms" in problem


def test_size_bounds_are_the_documented_ones():
    assert (MAX_EXPANDED_TERMS, MAX_TREE_NODES, MAX_NUMBER_BITS) == (10_000, 100_000, 13_000)
    assert expr_module._terms_of_power(5, 64, 10**9) == 814385  # C(68, 4)
    assert expr_module._terms_of_power(2, 64, 10**9) == 65
