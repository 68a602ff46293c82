"""MovingAI .scen reading and writing."""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from navlab.core.errors import InvalidOption, MapFormatError
from navlab.io import (
    Scenario,
    format_scenarios,
    parse_scenarios,
    read_scenarios,
    scenario_map_path,
    write_scenarios,
)

DATA = Path(__file__).resolve().parents[1] / "data"

ROW = "3\tarena.map\t49\t49\t1\t2\t30\t40\t12.34567890"


def error(text: str) -> MapFormatError:
    with pytest.raises(MapFormatError) as info:
        parse_scenarios(text, "bad.scen")
    return info.value


def test_parse_row() -> None:
    (s,) = parse_scenarios(f"version 1\n{ROW}\n")
    assert s == Scenario(3, "arena.map", 49, 49, (1, 2), (30, 40), 12.3456789)
    assert s.line == 2


def test_fixture_file() -> None:
    scen = read_scenarios(DATA / "tiny.map.scen")
    assert [(s.start, s.goal, s.line) for s in scen] == [((0, 0), (4, 3), 2), ((0, 3), (2, 2), 3)]
    assert scenario_map_path(DATA / "tiny.map.scen", scen[0]) == DATA / "tiny.map"


@pytest.mark.parametrize("head", ["version 1", "version 1.0", "version 1\r", "Version 1"])
def test_version_line_variants(head: str) -> None:
    assert len(parse_scenarios(f"{head}\n{ROW}\n")) == 1


def test_blank_lines_and_crlf_keep_real_line_numbers() -> None:
    scen = parse_scenarios(f"version 1\r\n\r\n{ROW}\r\n\n{ROW}")
    assert [s.line for s in scen] == [3, 5]


def test_whitespace_separated_rows_are_accepted() -> None:
    (s,) = parse_scenarios("version 1\n0 a.map 4 4 0 0 3 3 4.24264069\n")
    assert s.goal == (3, 3)


def test_line_is_not_compared() -> None:
    a = Scenario(0, "m.map", 4, 4, (0, 0), (1, 1), 1.0, line=7)
    assert a == Scenario(0, "m.map", 4, 4, (0, 0), (1, 1), 1.0)
    assert hash(a) == hash(Scenario(0, "m.map", 4, 4, (0, 0), (1, 1), 1.0))


# ------------------------------------------------------------ error messages
@pytest.mark.parametrize("text", ["", f"{ROW}\n", "version 2\n", "version\n"])
def test_bad_version_line(text: str) -> None:
    e = error(text)
    assert e.line == 1 and str(e).startswith("bad.scen:1: expected 'version 1'")


def test_wrong_field_count() -> None:
    e = error(f"version 1\n{ROW}\n0\ta.map\t4\t4\t1\t2\n")
    assert str(e) == (
        "bad.scen:3: expected 9 tab-separated fields "
        "(bucket map width height sx sy gx gy optimal), found 6"
    )


@pytest.mark.parametrize(
    ("row", "message"),
    [
        ("x\tm.map\t4\t4\t0\t0\t1\t1\t1.0", "bucket: expected an integer, got 'x'"),
        ("0\tm.map\t4\tfour\t0\t0\t1\t1\t1.0", "height: expected an integer, got 'four'"),
        ("0\tm.map\t0\t4\t0\t0\t1\t1\t1.0", "width: expected a positive integer, got 0"),
        ("0\tm.map\t4\t4\t0\t-1\t1\t1\t1.0", "sy: expected a non-negative integer, got -1"),
        ("0\tm.map\t4\t4\t0\t0\t1.5\t1\t1.0", "gx: expected an integer, got '1.5'"),
        ("0\tm.map\t4\t4\t4\t0\t1\t1\t1.0", "start 4,0 lies outside the 4x4 map"),
        ("0\tm.map\t4\t4\t0\t0\t1\t9\t1.0", "goal 1,9 lies outside the 4x4 map"),
        ("0\tm.map\t4\t4\t0\t0\t1\t1\tfar", "optimal: expected a non-negative number, got 'far'"),
        ("0\tm.map\t4\t4\t0\t0\t1\t1\tnan", "optimal: expected a non-negative number, got 'nan'"),
        ("0\tm.map\t4\t4\t0\t0\t1\t1\t-2", "optimal: expected a non-negative number, got '-2'"),
    ],
)
def test_bad_field(row: str, message: str) -> None:
    e = error(f"version 1\n\n{row}\n")
    assert str(e) == f"bad.scen:3: {message}"


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(MapFormatError, match="no such file"):
        read_scenarios(tmp_path / "none.scen")


def test_unwritable_map_name_touches_nothing(tmp_path: Path) -> None:
    target = tmp_path / "out.scen"
    with pytest.raises(InvalidOption, match="tab or newline"):
        write_scenarios(target, [Scenario(0, "a\tb.map", 4, 4, (0, 0), (1, 1), 1.0)])
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------- round trip
scenarios = st.builds(
    lambda b, name, w, h, fx, fy, optimal: Scenario(
        b, name, w, h, (int(fx[0] * w), int(fx[1] * h)), (int(fy[0] * w), int(fy[1] * h)),
        round(optimal, 8),
    ),
    st.integers(0, 1000),
    st.from_regex(r"[A-Za-z0-9_./-]{1,20}\.map", fullmatch=True),
    st.integers(1, 2000),
    st.integers(1, 2000),
    st.tuples(st.floats(0, 0.999), st.floats(0, 0.999)),
    st.tuples(st.floats(0, 0.999), st.floats(0, 0.999)),
    st.floats(0, 1e5),
)


@settings(max_examples=40, deadline=None)
@given(st.lists(scenarios, max_size=6))
def test_round_trip(items: list[Scenario]) -> None:
    assert parse_scenarios(format_scenarios(items)) == items
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "x.scen"
        write_scenarios(p, items)
        back = read_scenarios(p)
    assert back == items
    assert [s.line for s in back] == list(range(2, len(items) + 2))
