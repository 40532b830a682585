"""The command line's shared edge checks (eosma.cli.io) and the joint-limit bounds of Chain."""

import argparse
import json
import math

import numpy as np
import pytest

from eosma.cli.io import (
    InputError,
    Parser,
    UsageError,
    distances,
    integer,
    json_numbers,
    json_text,
    read_json,
    real,
)
from eosma.kinematics import Chain
from eosma.kinematics.chain import MAX_EXTENT


def test_json_text_is_strict_json():
    text = json_text({"a": math.inf, "b": [np.nan, np.float64(-np.inf), np.int64(3)],
                      "c": np.array([1.5, np.nan]), "d": (1, "x")})
    assert json.loads(text, parse_constant=pytest.fail) == {
        "a": None, "b": [None, None, 3], "c": [1.5, None], "d": [1, "x"]}


def test_distances_do_not_overflow_or_warn():
    with np.errstate(all="raise"):
        d = distances(np.array([[1e308, 0, 0], [1.7e308] * 3, [3.0, 4.0, 0.0], [np.nan, 0, 0],
                                [np.inf, 0, 0], [0.0, 0.0, 0.0]]), np.zeros(3))
    assert d[0] == 1e308 and d[1] == np.inf and d[2] == 5.0
    assert np.isnan(d[3]) and d[4] == np.inf and d[5] == 0.0


@pytest.mark.parametrize("value, shape", [
    ([1, 2.5, None], (3,)), ([[1, 2], [3, 4]], (2, 2)), ([10**400, 0], (2,))])
def test_json_numbers_takes_numbers_and_null(value, shape):
    assert json_numbers(value).shape == shape


@pytest.mark.parametrize("value", [
    [True, 0, 0], ["1", 0], [[1, 2], [3]], [[[1]]], {"a": 1}, 3, [[1], 2], [{"x": 1}]])
def test_json_numbers_refuses_anything_else(value):
    assert json_numbers(value) is None


def test_read_json_maps_every_failure_to_one_input_error(tmp_path):
    cases = {"deep.json": "[" * 100000 + "]" * 100000, "bad.json": "{",
             "digits.json": "[1" + "0" * 5000 + "]"}
    for name, text in cases.items():
        (tmp_path / name).write_text(text)
    (tmp_path / "bytes.json").write_bytes(b"\xff\xfe")
    for name in [*cases, "bytes.json", "missing.json", "."]:
        with pytest.raises(InputError, match="--matrix-json"):
            read_json(tmp_path / name, "--matrix-json")


def test_option_types_name_their_domain():
    seed = integer(0, 9)
    assert seed("7") == 7
    for text, message in (("-1", "must be an integer in [0, 9], got -1"),
                          ("1.5", "needs an integer, got '1.5'")):
        with pytest.raises(argparse.ArgumentTypeError, match=message.replace("[", r"\[")):
            seed(text)
    number = real()
    assert number("-1e-05") == -1e-05
    for text in ("nan", "inf", "1e400", "", "x"):
        with pytest.raises(argparse.ArgumentTypeError):
            number(text)


def test_parser_reads_negative_exponents_as_values_and_errs_in_one_line():
    parser = Parser(prog="eosma x")
    parser.add_argument("--v", nargs="+", type=real())
    assert parser.parse_args(["--v", "-1e-05", "-2.5E+3", "-.5"]).v == [-1e-05, -2500.0, -0.5]
    with pytest.raises(UsageError, match=r"^eosma x: error: argument --v: must be a finite "
                                         r"number, got -inf \(see eosma x --help\)$"):
        parser.parse_args(["--v", "-inf"])


@pytest.mark.parametrize("lower, upper, message", [
    ([-1e308], [1e308], "beyond"), ([-np.inf], [0.0], "finite"), ([1.0], [-1.0], "above"),
    ([0.0], [2 * MAX_EXTENT], "beyond")])
def test_chain_refuses_limits_no_joint_has(lower, upper, message):
    frames = np.zeros((2, 3, 4))
    frames[:, :, :3] = np.eye(3)
    with pytest.raises(ValueError, match=rf"joint 1 \(j\): .*{message}"):
        Chain("x", frames, np.array([1]), lower, upper, joint_names=("j",))
