"""The shared boundary checks (basebot_plan._checks): what is a number, bounds, types, iterables.

Every module's public functions call these, so each rule is pinned here once, table-driven: the
rejected inputs must raise ParameterError naming the argument (and never crash while describing the
value), and the accepted ones must come back unchanged in value.
"""

import math
from fractions import Fraction

import numpy as np
import pytest

from basebot_plan import ParameterError
from basebot_plan._checks import (
    MAX_HEADING_RAD,
    MAX_POSITION_IN,
    _describe,
    finite_array,
    finite_scalar,
    instance_of,
    integer_in,
    items,
    nonnegative_scalar,
    numeric_array,
    optional_instance,
    params_or_default,
    pose_vector,
    positive_array,
    positive_scalar,
)
from basebot_plan.params import ShooterParams

NOT_NUMBERS = [
    ("str", "10", "str"),
    ("bytes", b"10", "bytes"),
    ("bool", True, "bool"),
    ("bool list", [True, False], "bool"),
    ("bool array", np.array([True]), "bool"),
    ("complex", 1 + 0j, "complex"),
    ("complex array", np.array([1j, 2.0]), "complex"),
    ("str array", np.array(["1", "2"]), "str"),
    ("ragged", [1, [2, 3]], "rectangular"),
    ("ragged object array", np.array([1, [2, 3]], dtype=object), "object"),
    ("None", None, "object"),
    ("None in a list", [1.0, None], "object"),
    ("dict", {"a": 1}, "object"),
    ("object", object(), "object"),
    ("datetime", np.array(["2025-01-01"], dtype="datetime64[D]"), "datetime"),
]


@pytest.mark.parametrize(("case", "value", "word"), NOT_NUMBERS, ids=[c[0] for c in NOT_NUMBERS])
@pytest.mark.parametrize("check", [finite_array, positive_array])
def test_arrays_refuse_what_is_not_numbers(check, case, value, word):
    with pytest.raises(ParameterError, match="^distance_ft must be ") as info:
        check(value, "distance_ft")
    assert word in str(info.value)


VALID_NUMBERS = [
    ("int", 3, 3.0),
    ("numpy int", np.int32(3), 3.0),
    ("numpy uint", np.uint8(3), 3.0),
    ("float32", np.float32(2.5), 2.5),
    ("int list", [1, 2], [1.0, 2.0]),
    ("int64 array", np.array([1, 2], dtype=np.int64), [1.0, 2.0]),
    ("mixed list", [1, 2.5], [1.0, 2.5]),
    ("fractions", [Fraction(1, 2), Fraction(3, 2)], [0.5, 1.5]),
    ("big int", [10**20], [1e20]),
    ("nested", [[1, 2], [3, 4]], [[1.0, 2.0], [3.0, 4.0]]),
]


@pytest.mark.parametrize(("case", "value", "expected"), VALID_NUMBERS, ids=[c[0] for c in VALID_NUMBERS])
def test_arrays_accept_every_kind_of_real_number(case, value, expected):
    arr = positive_array(value, "x")
    assert arr.dtype == np.float64
    np.testing.assert_array_equal(arr, np.asarray(expected, dtype=float))


@pytest.mark.parametrize(
    "value", ["1", b"1", True, np.bool_(True), 1j, None, [1.0], np.array([1.0]), object()], ids=repr
)
def test_scalars_refuse_what_is_not_one_number(value):
    with pytest.raises(ParameterError, match="^x must be a number, got "):
        finite_scalar(value, "x")


@pytest.mark.parametrize("value", [3, np.int64(3), np.float32(3.0), Fraction(3, 1), 3.0])
def test_scalars_accept_every_real_number(value):
    assert finite_scalar(value, "x") == 3.0
    assert type(finite_scalar(value, "x")) is float


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, 10**400])
def test_scalars_refuse_non_finite(value):
    with pytest.raises(ParameterError, match="^x must be finite"):
        finite_scalar(value, "x")


def test_an_int_beyond_the_float_range_in_an_array_is_not_finite():
    with pytest.raises(ParameterError, match="^x must be finite"):
        finite_array([10**400], "x")


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: finite_array([1.0, -5.0], "x", max_abs=2.0), "x must be within [-2, 2], got -5"),
        (lambda: finite_scalar(-5.0, "x", max_abs=2.0), "x must be within [-2, 2], got -5"),
        (lambda: positive_array([1.0, 5.0], "x", max_abs=2.0), "x must be <= 2, got 5"),
        (lambda: positive_scalar(5.0, "x", max_abs=2.0), "x must be <= 2, got 5"),
        (lambda: nonnegative_scalar(5.0, "x", max_abs=2.0), "x must be <= 2, got 5"),
        (lambda: pose_vector([2e6, 0.0, 0.0], "p"), "p x_in, y_in must be within [-1e+06, 1e+06], got 2e+06"),
        (lambda: pose_vector([0.0, 0.0, 2e3], "p"), "p heading_rad must be within [-1000, 1000], got 2000"),
    ],
)
def test_magnitude_bounds_name_the_argument_and_the_bound(call, message):
    with pytest.raises(ParameterError) as info:
        call()
    assert str(info.value) == message


def test_bounds_are_inclusive():
    assert finite_scalar(-2.0, "x", max_abs=2.0) == -2.0
    assert positive_scalar(2.0, "x", max_abs=2.0) == 2.0
    pose = pose_vector([MAX_POSITION_IN, -MAX_POSITION_IN, MAX_HEADING_RAD], "p")
    np.testing.assert_array_equal(pose, [MAX_POSITION_IN, -MAX_POSITION_IN, MAX_HEADING_RAD])


@pytest.mark.parametrize("value", [2.0, True, "3", None, np.float64(3.0)], ids=repr)
def test_integer_in_refuses_non_integers(value):
    with pytest.raises(ParameterError, match=r"^n must be an integer in \[2, 9\], got "):
        integer_in(value, "n", 2, 9)


@pytest.mark.parametrize("value", [1, 10, -(10**30), 10**30])
def test_integer_in_refuses_out_of_range(value):
    with pytest.raises(ParameterError, match=rf"^n must be an integer in \[2, 9\], got {value}$"):
        integer_in(value, "n", 2, 9)


def test_integer_in_accepts_numpy_integers():
    assert integer_in(np.int64(5), "n", 2, 9) == 5
    assert type(integer_in(np.int64(5), "n", 2, 9)) is int


def test_type_checks_name_the_argument_the_type_and_the_hint():
    with pytest.raises(ParameterError) as info:
        instance_of("blue", ShooterParams, "shooter", "build one with ShooterParams()")
    assert (
        str(info.value) == "shooter must be a ShooterParams, got str 'blue'; build one with ShooterParams()"
    )
    with pytest.raises(ParameterError, match="^shooter must be a ShooterParams or None, got int 3$"):
        optional_instance(3, ShooterParams, "shooter")
    with pytest.raises(ParameterError, match="^shooter must be a ShooterParams or None, got list"):
        params_or_default([], ShooterParams, "shooter")
    assert optional_instance(None, ShooterParams, "shooter") is None
    assert params_or_default(None, ShooterParams, "shooter") == ShooterParams()


def test_items_reads_any_iterable_once():
    assert items([1, 2], "xs", "numbers") == (1, 2)
    assert items((x for x in [1, 2]), "xs", "numbers") == (1, 2)
    rows = items(np.arange(6.0).reshape(3, 2), "xs", "rows")
    assert len(rows) == 3 and rows[1].tolist() == [2.0, 3.0]
    assert items((), "xs", "numbers") == ()


@pytest.mark.parametrize("value", [None, 2.5, 3, "abc", b"ab", np.array(1.0)], ids=repr)
def test_items_refuses_what_is_not_a_collection(value):
    with pytest.raises(ParameterError, match="^keep_out must be a sequence of circles, got "):
        items(value, "keep_out", "circles")


class _BadRepr:
    def __repr__(self):
        raise RuntimeError("no repr")


@pytest.mark.parametrize(
    "value", [[1, [2, 3]], _BadRepr(), np.zeros((100, 3)), list(range(100)), "x" * 1000], ids=type
)
def test_describe_never_raises_and_stays_short(value):
    text = _describe(value)
    assert isinstance(text, str) and len(text) < 120


def test_numeric_array_refuses_what_is_not_numbers_but_keeps_nan():
    # the shape comes first for callers such as make_path, which then name the bad row themselves
    np.testing.assert_array_equal(numeric_array([[1, 2.5], [math.nan, Fraction(1, 2)]], "x").shape, (2, 2))
    for value, what in (([1.0 + 2j], "complex"), ([True], "bool"), (["1"], "str"), (None, "object")):
        with pytest.raises(ParameterError, match=f"^x must be numeric .*{what}"):
            numeric_array(value, "x")
