"""The library's front door from Python: numbers of every kind, errors that speak Python."""

import fractions

import numpy as np
import pytest
import sympy

from fingerlike_cli import api
from fingerlike_cli.errors import EvaluationError, UsageError

EXAMPLE1 = dict(R1=0.01, R2=0.012, R2p=0.001, K=100, L1=0.2, L2=0.2)


@pytest.fixture(scope="module")
def example1():
    return api.solve("example1")


def by_hand(theta, R1, R2, R2p, **_):
    """Equation (7) of the memo: G = [-R1, R2 + 2 R2' θ], S = 0."""
    return [[-R1, R2 + 2 * R2p * theta]]


@pytest.mark.parametrize("number", [np.float64, np.float32, float, sympy.Float])
def test_evaluate_takes_any_real_number(example1, number):
    values = {k: number(v) for k, v in EXAMPLE1.items()}
    result = api.evaluate(example1, theta=number(0.5), **values)
    np.testing.assert_allclose(result["G"], by_hand(0.5, **EXAMPLE1), rtol=1e-15)
    assert result["S"] == [0.0]


def test_integers_and_fractions_stay_exact(example1):
    result = api.evaluate(example1, theta=np.int64(2), R1=1, R2=fractions.Fraction(1, 3),
                          R2p=sympy.Rational(1, 7), K=1, L1=1, L2=1)
    assert result["G"] == [[-1.0, float(sympy.Rational(1, 3) + sympy.Rational(4, 7))]]


def test_a_float32_is_taken_at_what_it_prints():
    from fingerlike_cli.core.numeric import exact_number

    assert exact_number(np.float32(0.1)) == sympy.Rational(1, 10) == exact_number(np.float64(0.1))


@pytest.mark.parametrize("bad", [float("nan"), np.inf, sympy.oo, 1j, "0.5", True,
                                 sympy.Symbol("x")])
def test_what_is_not_a_finite_real_number_is_refused(example1, bad):
    with pytest.raises(UsageError, match="the value of `theta` must be a"):
        api.evaluate(example1, theta=bad, **EXAMPLE1)


def test_an_unknown_name_is_refused_as_on_the_command_line(example1):
    with pytest.raises(UsageError, match="`thta` is not a configuration variable or parameter "
                                         "of `example1` \\(did you mean `theta`\\?\\)"):
        api.evaluate(example1, thta=0.5, **EXAMPLE1)


def test_a_missing_value_is_told_in_pythons_terms(example1):
    with pytest.raises(EvaluationError) as info:
        api.evaluate(example1, theta=0.5)
    (diagnostic,) = info.value.diagnostics
    assert "--at" not in diagnostic.format()
    assert diagnostic.message == ("no value for `R1` (parameter), `R2` (parameter), `R2p` "
                                  "(parameter): give it a `value` in `parameters`, or one when "
                                  "calling (R1=...)")
