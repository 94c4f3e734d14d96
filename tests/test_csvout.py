"""CSV output: exact round trip, atomic replacement, speed."""

from __future__ import annotations

import os

import numpy as np
import pytest

from trackforce.scenario import csvout
from trackforce.scenario.csvout import CsvStream, read_csv, write_csv


def test_round_trip_is_exact(tmp_path):
    rng = np.random.default_rng(1)
    cols = {
        "t": np.arange(7) * 0.001,
        "x": rng.normal(size=7) * 1e3,
        "tiny": np.array([5e-324, -0.0, 1e-300, 2.2250738585072014e-308, 0.1, 1 / 3, 2.0 / 3]),
        "huge": np.array([1.7976931348623157e308, -1e300, 1e22, 123456789.123456789, np.nan, np.inf, -np.inf]),
    }
    path = tmp_path / "out.csv"
    write_csv(cols, path)
    back = read_csv(path)
    assert list(back) == list(cols)
    for name, col in cols.items():
        np.testing.assert_array_equal(back[name], col)  # NaN == NaN here
        assert np.array_equal(np.signbit(back[name]), np.signbit(col))


def test_text_is_shortest_round_trip(tmp_path):
    path = tmp_path / "out.csv"
    write_csv({"t": np.array([0.0, 0.1, 0.30000000000000004]), "n": np.array([1, 2, 3]),
               "b": np.array([True, False, True])}, path)
    assert path.read_text() == "t,n,b\n0.0,1,1\n0.1,2,0\n0.30000000000000004,3,1\n"


def test_no_rows_writes_the_header(tmp_path):
    path = tmp_path / "out.csv"
    write_csv({"t": np.zeros(0), "x": np.zeros(0)}, path)
    assert path.read_text() == "t,x\n"


@pytest.mark.parametrize("cols, fragment", [
    ({"t": np.zeros(3), "x": np.zeros(2)}, "has 2 rows"),
    ({"t": np.zeros((3, 2))}, "must be 1-D"),
    ({"a,b": np.zeros(3)}, "cannot stand in a CSV header"),
    ({}, "no columns"),
])
def test_bad_columns_raise_and_write_nothing(tmp_path, cols, fragment):
    path = tmp_path / "out.csv"
    with pytest.raises(ValueError, match=fragment):
        write_csv(cols, path)
    assert os.listdir(tmp_path) == []


def test_failure_while_writing_leaves_old_file_and_no_temp(tmp_path, monkeypatch):
    path = tmp_path / "out.csv"
    path.write_text("old\n")

    def boom(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(csvout.os, "replace", boom)
    with pytest.raises(OSError):
        write_csv({"t": np.arange(3.0)}, path)
    assert path.read_text() == "old\n"
    assert os.listdir(tmp_path) == ["out.csv"]


def test_replaces_an_existing_file_with_ordinary_permissions(tmp_path):
    path = tmp_path / "out.csv"
    path.write_text("old\n")
    write_csv({"t": np.arange(2.0)}, path)
    assert path.read_text() == "t\n0.0\n1.0\n"
    mask = os.umask(0)
    os.umask(mask)
    assert (path.stat().st_mode & 0o777) == (0o666 & ~mask)
    assert os.listdir(tmp_path) == ["out.csv"]


def test_missing_folder_is_an_os_error(tmp_path):
    with pytest.raises(OSError):
        write_csv({"t": np.arange(2.0)}, tmp_path / "nope" / "out.csv")


def test_stream_matches_write_csv(tmp_path):
    rng = np.random.default_rng(0)
    cols = {f"c{i}": rng.normal(size=1001) for i in range(7)}
    write_csv(cols, tmp_path / "whole.csv")
    stream = CsvStream(tmp_path / "chunks.csv", list(cols))
    data = np.column_stack(list(cols.values()))
    for k in range(0, 1001, 300):
        stream.write(data[k:k + 300])
    stream.close()
    assert (tmp_path / "chunks.csv").read_text() == (tmp_path / "whole.csv").read_text()
