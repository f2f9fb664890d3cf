# This file is part of fisheyetri (Apache-2.0; see LICENSE at the root).
"""The PLY writer's point ids (fisheyetri.io._integer_ids): every id an integer that fits 32 bits,
by the rule int(str(p)) for each (an integer array taken whole)."""

import numpy as np
import pytest

from fisheyetri import io as ftio


def reference(point_ids):
    """The rule, one id at a time."""
    if point_ids is None or len(point_ids) == 0:
        return None
    try:
        ids = np.array([int(str(p)) for p in point_ids], dtype=np.int64)
    except (ValueError, OverflowError):
        return None
    if ids.min() < -(2**31) or ids.max() >= 2**31:
        return None
    return ids


CASES = {
    "decimal labels": ["3", "0", "17", "2147483647"],
    "signed labels": ["-5", "+7", "-2147483648", "-0"],
    "leading zeros": ["007", "0000"],
    "beyond 32 bits": ["1", "2147483648"],
    "below 32 bits": ["1", "-2147483649"],
    "beyond int64": ["1", "99999999999999999999"],
    "nineteen digits": ["1000000000000000000"],
    "spaces (int() accepts them)": [" 4", "5 ", "\t6\n"],
    "underscores (int() accepts them)": ["1_000", "2"],
    "non-ASCII digits (int() accepts them)": ["\u0663", "\uff11\uff12", "4"],
    "superscript (int() refuses it)": ["\u00b2"],
    "two signs": ["--5"],
    "sign and sign": ["+-5"],
    "sign alone": ["-"],
    "empty label": ["", "1"],
    "float labels": ["1.0", "2"],
    "hex label": ["0x10"],
    "numpy int64": np.array([1, 2, 3], dtype=np.int64),
    "numpy uint64 large": np.array([1, 2**63 + 5], dtype=np.uint64),
    "numpy int beyond 32 bits": np.array([1, 2**40], dtype=np.int64),
    "python ints": [1, 2, -3],
    "mixed ints and strings": [1, "2", "x"],
    "floats": [1.0, 2.0],
    "bools": [True, False],
    "bytes": [b"1", b"2"],
    "numpy bytes": np.array([b"12", b"-3"]),
    "None": None,
    "no ids": [],
    "objects": [object()],
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_integer_ids_agree_with_int_of_str_for_each_id(case):
    ids = CASES[case]
    got, want = ftio._integer_ids(ids), reference(ids)
    if want is None:
        assert got is None, got
    else:
        assert got is not None and got.dtype == np.int64
        np.testing.assert_array_equal(got, want)


def test_integer_ids_of_an_integer_array_are_the_array():
    ids = np.arange(-1000, 1000, dtype=np.int32)
    got = ftio._integer_ids(ids)
    assert got.dtype == np.int64
    np.testing.assert_array_equal(got, ids)
