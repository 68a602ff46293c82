"""MovingAI .map reading and writing, on hand-made text and the real benchmark maps."""

from __future__ import annotations

import os
import tempfile
from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from navlab.core.errors import MapFormatError
from navlab.core.grid import GridMap
from navlab.io import (
    format_movingai,
    load_map,
    parse_movingai,
    read_movingai,
    read_scenarios,
    save_map,
    write_movingai,
)

DATA = Path(__file__).resolve().parents[1] / "data"

HEADER = "type octile\nheight {h}\nwidth {w}\nmap\n"


def shared_movingai() -> Path | None:
    """The folder of the shared MovingAI benchmark files, or None when absent."""
    candidates = []
    env = os.environ.get("NAVLAB_SHARED")
    if env:
        candidates += [Path(env) / "data" / "movingai", Path(env)]
    candidates.append(Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "movingai")
    for c in candidates:
        if c.is_dir() and any(c.glob("*.map")):
            return c.resolve()
    return None


@pytest.fixture(scope="module")
def movingai_dir() -> Path:
    d = shared_movingai()
    if d is None:
        pytest.skip(
            "the shared MovingAI files are absent: looked in ../shared/data/movingai beside "
            "the repo and in $NAVLAB_SHARED (set it to the folder holding data/movingai)"
        )
    return d


# width x height, from /work/shared/data/movingai/SOURCES.md
REAL_MAPS = {
    "arena.map": (49, 49),
    "brc000d.map": (257, 261),
    "den312d.map": (65, 81),
    "orz900d.map": (1491, 656),
    "maze512-1-9.map": (512, 512),
    "random512-40-5.map": (512, 512),
    "64room_005.map": (512, 512),
    "Berlin_0_256.map": (256, 256),
    "random-32-32-20.map": (32, 32),
    "room-32-32-4.map": (32, 32),
    "maze-32-32-2.map": (32, 32),
}


def mai(rows: list[str], h: int | None = None, w: int | None = None) -> str:
    h = len(rows) if h is None else h
    w = len(rows[0]) if w is None else w
    return HEADER.format(h=h, w=w) + "".join(r + "\n" for r in rows)


def error(text: str, path: str = "bad.map") -> MapFormatError:
    with pytest.raises(MapFormatError) as info:
        parse_movingai(text, path)
    return info.value


# ---------------------------------------------------------------- parsing
def test_terrain_classes_follow_gppc() -> None:
    g = parse_movingai(mai([".GS@OTW"]))
    assert g.occupancy.tolist() == [[False, False, False, True, True, True, True]]


def test_rows_are_y_and_columns_are_x() -> None:
    g = parse_movingai(mai(["....", "...@", "...."]))
    assert (g.width, g.height) == (4, 3)
    assert not g.is_free((3, 1))
    assert g.occupancy[1, 3]
    assert g.occupancy.sum() == 1
    assert g.resolution is None
    assert g.origin == (0.0, 0.0, 0.0)


def test_crlf_without_final_newline() -> None:
    text = "type octile\r\nheight 2\r\nwidth 2\r\nmap\r\n.@\r\n@."
    assert parse_movingai(text).occupancy.tolist() == [[False, True], [True, False]]


def test_trailing_blank_lines_are_fine() -> None:
    g = parse_movingai(mai([".@"]) + "\n\r\n   \n")
    assert g.shape == (1, 2)


def test_width_and_height_in_either_order() -> None:
    g = parse_movingai("type octile\nwidth 3\nheight 1\nmap\n..@\n")
    assert g.shape == (1, 3)


def test_fixture_file_and_name() -> None:
    g = read_movingai(DATA / "tiny.map")
    assert g.name == "tiny"
    assert (g.width, g.height) == (5, 4)
    assert int(g.occupancy.sum()) == 5
    assert not g.is_free((3, 1))  # the T
    assert g.is_free((2, 2))  # the G


# ------------------------------------------------------------ error messages
def test_empty_file() -> None:
    e = error("")
    assert e.path == "bad.map" and e.line == 1
    assert "empty" in str(e)


def test_bad_type_line() -> None:
    e = error("tipe octile\nheight 1\nwidth 1\nmap\n.\n")
    assert str(e) == "bad.map:1: expected 'type octile', got 'tipe octile'"


def test_missing_height_line() -> None:
    e = error("type octile\nwidth 3\nmap\n...\n")
    assert str(e).startswith("bad.map:3: expected 'height H', got 'map'")


def test_header_cut_short() -> None:
    e = error("type octile\nheight 2\n")
    assert e.line == 3
    assert "expected 'width W'" in str(e) and "file ends" in str(e)


@pytest.mark.parametrize("value", ["abc", "0", "-3", "2.5"])
def test_height_not_a_positive_integer(value: str) -> None:
    e = error(f"type octile\nheight {value}\nwidth 1\nmap\n.\n")
    assert str(e) == f"bad.map:2: height must be a positive integer, got {value!r}"


def test_width_not_a_positive_integer() -> None:
    e = error("type octile\nheight 1\nwidth x\nmap\n.\n")
    assert str(e) == "bad.map:3: width must be a positive integer, got 'x'"


def test_missing_map_line() -> None:
    e = error("type octile\nheight 1\nwidth 1\nmaps\n.\n")
    assert str(e) == "bad.map:4: expected 'map', got 'maps'"


def test_bad_character_names_line_and_column() -> None:
    rows = ["............"] * 5
    rows[2] = "...........x"
    e = error(mai(rows))
    assert str(e) == "bad.map:7: unexpected character 'x' at column 12"


def test_space_is_not_terrain() -> None:
    e = error(mai(["..", ". "]))
    assert str(e) == "bad.map:6: unexpected character ' ' at column 2"


def test_wrong_row_width() -> None:
    e = error(mai(["...", "..", "..."]))
    assert str(e) == "bad.map:6: row has 2 characters, expected width 3"


def test_first_error_in_file_order_wins() -> None:
    e = error(mai(["..x", "..", "..."]))
    assert e.line == 5 and "unexpected character 'x'" in str(e)


def test_too_few_rows() -> None:
    e = error(mai(["...", "..."], h=4))
    assert e.line == 7
    assert "expected 4 map rows, found 2" in str(e)


def test_too_many_rows() -> None:
    e = error(mai(["...", "...", "..."], h=2))
    assert e.line == 7
    assert "expected 2 map rows, found more" in str(e)


def test_not_utf8_names_the_line(tmp_path: Path) -> None:
    p = tmp_path / "bin.map"
    p.write_bytes(b"type octile\nheight 1\nwidth 1\nmap\n\xff\n")
    with pytest.raises(MapFormatError) as info:
        read_movingai(p)
    assert str(info.value).startswith(f"{p}:5: not a text file")


# ---------------------------------------------------------------- writing
def test_writer_format() -> None:
    g = GridMap.from_occupancy([[0, 1, 0], [1, 1, 0]])
    assert format_movingai(g) == "type octile\nheight 2\nwidth 3\nmap\n.@.\n@@.\n"


@settings(max_examples=40, deadline=None)
@given(arrays(np.bool_, st.tuples(st.integers(1, 12), st.integers(1, 12))))
def test_round_trip_random(occ: np.ndarray) -> None:
    g = GridMap.from_occupancy(occ)
    assert np.array_equal(parse_movingai(format_movingai(g)).occupancy, occ)
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "r.map"
        save_map(g, p)
        back = load_map(p)
    assert np.array_equal(back.occupancy, occ)
    assert back.name == "r"


def test_write_then_read_file(tmp_path: Path) -> None:
    g = read_movingai(DATA / "tiny.map")
    write_movingai(g, tmp_path / "copy.map")
    assert np.array_equal(read_movingai(tmp_path / "copy.map").occupancy, g.occupancy)


# ------------------------------------------------------- the real benchmark maps
@pytest.mark.parametrize("name", sorted(REAL_MAPS))
def test_real_map_size_and_cell_counts(movingai_dir: Path, name: str) -> None:
    path = movingai_dir / name
    g = load_map(path)
    assert (g.width, g.height) == REAL_MAPS[name]
    assert g.name == name.removesuffix(".map")
    # independent count of the passable characters in the raw rows
    rows = path.read_bytes().decode("ascii").replace("\r", "").split("\n")[4 : 4 + g.height]
    free = sum(r.count(".") + r.count("G") + r.count("S") for r in rows)
    assert int(g.free.sum()) == free
    assert int(g.occupancy.sum()) == g.width * g.height - free


def test_arena_counts(movingai_dir: Path) -> None:
    g = load_map(movingai_dir / "arena.map")
    assert g.shape == (49, 49)
    assert int(g.free.sum()) == 2054
    assert not g.is_free((0, 0))  # the border is trees


def test_the_single_tree_of_random_32(movingai_dir: Path) -> None:
    # SOURCES.md: one 'T' at x=30, y=17 (0-based); it must be blocked at [17, 30]
    path = movingai_dir / "random-32-32-20.map"
    rows = path.read_text().splitlines()[4:]
    assert rows[17][30] == "T"
    assert load_map(path).occupancy[17, 30]


def test_every_scenario_lands_on_free_cells(movingai_dir: Path) -> None:
    by_map = defaultdict(list)
    for scen in sorted(movingai_dir.glob("*.scen")):
        for s in read_scenarios(scen):
            by_map[s.map].append(s)
    assert set(by_map) == set(REAL_MAPS)
    for name, problems in by_map.items():
        g = load_map(movingai_dir / name)
        assert {(s.width, s.height) for s in problems} == {(g.width, g.height)}, name
        ends = np.array([(*s.start, *s.goal) for s in problems])
        assert not g.occupancy[ends[:, 1], ends[:, 0]].any(), f"a start on an obstacle in {name}"
        assert not g.occupancy[ends[:, 3], ends[:, 2]].any(), f"a goal on an obstacle in {name}"


def test_berlin_is_crlf_without_final_newline(movingai_dir: Path) -> None:
    raw = (movingai_dir / "Berlin_0_256.map").read_bytes()
    assert b"\r\n" in raw and not raw.endswith(b"\n")
    assert load_map(movingai_dir / "Berlin_0_256.map").shape == (256, 256)
