"""ASCII-art maps."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from navlab.core.errors import InvalidOption, MapFormatError
from navlab.core.grid import GridMap
from navlab.io import (
    format_ascii,
    load_map,
    parse_ascii,
    parse_ascii_with_markers,
    read_ascii,
    read_ascii_markers,
    save_map,
    write_ascii,
)

DATA = Path(__file__).resolve().parents[1] / "data"


def error(text: str) -> MapFormatError:
    with pytest.raises(MapFormatError) as info:
        parse_ascii(text, "room.txt")
    return info.value


def test_character_classes() -> None:
    g = parse_ascii(". 0_SG#@Xx1TOW\n")
    assert g.occupancy.tolist() == [[False] * 6 + [True] * 8]


def test_trailing_spaces_are_free_cells() -> None:
    g = parse_ascii("#  \n#..\r\n")
    assert g.shape == (2, 3)
    assert g.occupancy.tolist() == [[True, False, False], [True, False, False]]


def test_comments_and_outer_empty_lines_are_skipped() -> None:
    g = parse_ascii("\n; top\n\n.#\n; middle\n#.\n\n\n; end\n")
    assert g.occupancy.tolist() == [[False, True], [True, False]]


def test_fixture_with_markers() -> None:
    grid, start, goal = read_ascii_markers(DATA / "room.txt")
    assert grid.name == "room" and grid.shape == (4, 6)
    assert start == (1, 1) and goal == (4, 2)
    assert grid.is_free(start) and grid.is_free(goal)
    assert grid.is_free((3, 1)) and grid.is_free((4, 1))  # spaces
    assert not grid.is_free((3, 2))
    assert np.array_equal(read_ascii(DATA / "room.txt").occupancy, grid.occupancy)


def test_markers_absent() -> None:
    assert parse_ascii_with_markers("..\n").start is None


# ------------------------------------------------------------ error messages
def test_bad_character_counts_comment_lines() -> None:
    e = error("; comment\n...\n.?.\n")
    assert str(e) == "room.txt:3: unexpected character '?' at column 2"


def test_tab_is_not_a_cell() -> None:
    assert "unexpected character '\\t' at column 1" in str(error("\t.\n"))


def test_wrong_row_width() -> None:
    e = error("; c\n...\n....\n")
    assert str(e) == "room.txt:3: a row of width 4; rows must all have width 3 (as on line 2)"


def test_empty_line_between_rows() -> None:
    e = error("..\n\n..\n")
    assert e.line == 2 and "an empty line between map rows" in str(e)


def test_no_rows() -> None:
    assert "no map rows" in str(error("; only a comment\n\n"))


def test_second_start_marker() -> None:
    e = error("S..\n..S\n")
    assert str(e) == (
        "room.txt:2: a second start 'S' marker at column 3 (the first is on line 1, column 1)"
    )


def test_marker_on_a_wall_cannot_be_written(tmp_path: Path) -> None:
    with pytest.raises(InvalidOption, match="not a free cell"):
        write_ascii(GridMap.from_occupancy([[1, 0]]), tmp_path / "a.txt", start=(0, 0))
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------- writing
def test_writer_with_markers() -> None:
    g = GridMap.from_occupancy([[0, 1], [0, 0]])
    text = format_ascii(g, start=(0, 0), goal=(1, 1))
    assert text == "S#\n.G\n"
    m = parse_ascii_with_markers(text)
    assert (m.start, m.goal) == ((0, 0), (1, 1))
    assert np.array_equal(m.grid.occupancy, g.occupancy)


@settings(max_examples=40, deadline=None)
@given(
    arrays(np.bool_, st.tuples(st.integers(1, 12), st.integers(1, 12))),
    st.sampled_from([".txt", ".ascii"]),
)
def test_round_trip_random(occ: np.ndarray, suffix: str) -> None:
    g = GridMap.from_occupancy(occ)
    assert np.array_equal(parse_ascii(format_ascii(g)).occupancy, occ)
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / f"r{suffix}"
        save_map(g, p)
        back = load_map(p)
    assert np.array_equal(back.occupancy, occ)
    assert back.name == "r"
